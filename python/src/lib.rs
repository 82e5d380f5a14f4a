//! `agr_golden`: agr's bit-accurate golden models as a Python module (PyO3, built into a wheel
//! by maturin), for cocotb testbenches, notebooks and scripts.
//!
//! Every class wraps the model of the `golden` crate that agr's own vectors come from, built
//! from the same parameters: the keyword arguments are the command line's flags (`width=16`
//! is `--width 16`, `preset="paper"` is `--preset paper`), resolved and validated by the same
//! code, or a generated package's `params.json` (`from_package`), so that a testbench checks
//! the RTL against the model of exactly the configuration it was generated from.
//!
//! - [`Cordic`]: the 3D redundant CORDIC (`eval`, `eval_batch` on numpy arrays, `bound`, the
//!   named hard cases, the f64 reference).
//! - [`Interp`]: the vector interpolator (polar conversion, span set-up, the DDA's angles, the
//!   vectors of a span).
//! - [`TextureFilter`]: the bilinear/trilinear filter with the paper's MAC reductions, with
//!   its operation counters.
//!
//! Configuration errors raise `agr_golden.ConfigError`, inputs the core does not accept
//! `agr_golden.InputError` (both `ValueError`s), with agr's own messages naming the parameter
//! or field.

use std::path::{Path, PathBuf};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray3};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use golden::cordic::{CordicConfig, CordicInput, CordicParams};
use golden::interp::{InterpConfig, Polar, Span};
use golden::texture::{FilterCounters, FilterUnit, Quad, TextureParams};

create_exception!(agr_golden, ConfigError, PyValueError, "A configuration agr does not accept; the message names the parameter.");
create_exception!(agr_golden, InputError, PyValueError, "An input the core does not accept; the message names the field.");

fn config_err(e: golden::ConfigError) -> PyErr {
    ConfigError::new_err(e.to_string())
}

fn input_err(e: golden::InputError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A Rust value as the Python value of its JSON (dicts, lists, numbers, strings).
fn to_py<'py, T: Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let s = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (s,))
}

/// A Python value (a dict as in params.json) as a Rust configuration.
fn from_py<T: DeserializeOwned>(py: Python<'_>, what: &str, v: &Bound<'_, PyAny>) -> PyResult<T> {
    let s: String = py.import("json")?.call_method1("dumps", (v,))?.extract()?;
    serde_json::from_str(&s).map_err(|e| ConfigError::new_err(format!("invalid {what}: {e}")))
}

/// The configuration of a generated package: `params.json` in `dir`, whose `core` must be one
/// of `cores`; returns its `config`.
fn package_config<T: DeserializeOwned>(dir: &Path, cores: &[&str]) -> PyResult<T> {
    let path = dir.join("params.json");
    let text = std::fs::read_to_string(&path).map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| ConfigError::new_err(format!("{}:{}: {e}", path.display(), e.line())))?;
    let core = v.get("core").and_then(|c| c.as_str()).unwrap_or("");
    if !cores.contains(&core) {
        return Err(ConfigError::new_err(format!("{}: the package is a `{core}` core, not {}", path.display(), cores.join(" or "))));
    }
    let config = v.get("config").ok_or_else(|| ConfigError::new_err(format!("{}: no `config`", path.display())))?;
    serde_json::from_value(config.clone()).map_err(|e| ConfigError::new_err(format!("{}: `config`: {e}", path.display())))
}

/// Keyword arguments as a configuration's parameters (`CordicParams`, `TextureParams`): the
/// command line's flag names with `_` for `-`, deserialized by the parameters' own serde
/// definition (an unknown keyword or a value of the wrong type is an error naming it).
fn params_of<T: DeserializeOwned>(py: Python<'_>, preset: Option<&str>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<T> {
    let json = py.import("json")?;
    let mut map = serde_json::Map::new();
    if let Some(p) = preset {
        map.insert("preset".into(), serde_json::Value::String(p.into()));
    }
    for (k, v) in kwargs.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        let text: String = json.call_method1("dumps", (v,))?.extract()?;
        let value = serde_json::from_str(&text).map_err(|e| ConfigError::new_err(format!("invalid parameter `{key}`: {e}")))?;
        map.insert(key.replace('_', "-"), value);
    }
    serde_path_to_error::deserialize(serde_json::Value::Object(map)).map_err(|e| {
        let at = e.path().to_string();
        let mut msg = e.into_inner().to_string();
        if msg.starts_with("unknown field") {
            // The fields as Python spells them.
            msg = msg.replace('-', "_");
        }
        ConfigError::new_err(if at == "." { format!("invalid parameters: {msg}") } else { format!("invalid parameter `{}`: {msg}", at.replace('-', "_")) })
    })
}

/// A CORDIC configuration from `agr generate cordic`'s flags as keywords.
fn cordic_config(py: Python<'_>, preset: Option<&str>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<CordicConfig> {
    let p: CordicParams = params_of(py, preset, kwargs)?;
    if p.preset.is_none() && p.width.is_none() {
        return Err(ConfigError::new_err("give a preset or a width (as `agr` needs --preset or --width)"));
    }
    Ok(p.resolve().map_err(config_err)?.0)
}

/// The 3D redundant CORDIC of the paper (section 4): raw binary angles in (A bits, full scale
/// pi), raw Q1.(W-1) components out, bit-exact with the generated RTL.
///
/// `Cordic(preset="paper")`, `Cordic(width=16)` (faithful, the rest derived),
/// `Cordic(preset="paper", rom_iterations=4)`: the flags of `agr generate cordic`.
#[pyclass(module = "agr_golden", frozen)]
#[derive(Clone)]
pub struct Cordic {
    core: golden::cordic::Cordic,
}

impl Cordic {
    fn from_cfg(cfg: CordicConfig) -> PyResult<Cordic> {
        Ok(Cordic { core: golden::cordic::Cordic::new(cfg).map_err(config_err)? })
    }

    fn iters(&self, iters: Option<u32>) -> PyResult<u32> {
        let it = iters.unwrap_or(self.core.config().iterations);
        self.core.check_input(0, 0, it).map_err(input_err)?;
        Ok(it)
    }
}

/// `iters` of a batch: one count for all, or one per vector.
#[derive(FromPyObject)]
enum Iters<'py> {
    One(u32),
    Each(PyReadonlyArray1<'py, i64>),
}

#[pymethods]
impl Cordic {
    /// `Cordic(preset=None, **flags)`: `agr generate cordic`'s configuration flags as
    /// keywords (`width`, `iterations`, `guard_bits`, `angle_bits`, `angle_guard_bits`,
    /// `rom_iterations`, `adder`, `rounding`, `shift_rounding`, `modes`, `force_large_rom`).
    #[new]
    #[pyo3(signature = (preset=None, **flags))]
    fn new(py: Python<'_>, preset: Option<&str>, flags: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Cordic::from_cfg(cordic_config(py, preset, flags)?)
    }

    /// The core of a package `agr generate cordic` wrote (its params.json), or the CORDIC
    /// inside a vector-interpolator package.
    #[staticmethod]
    fn from_package(dir: PathBuf) -> PyResult<Self> {
        match package_config::<CordicConfig>(&dir, &["cordic"]) {
            Ok(c) => Cordic::from_cfg(c),
            Err(e) => match package_config::<InterpConfig>(&dir, &["vinterp"]) {
                Ok(i) => Cordic::from_cfg(i.cordic),
                Err(_) => Err(e),
            },
        }
    }

    /// The core of a configuration dict (params.json's `config`).
    #[staticmethod]
    fn from_config(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        Cordic::from_cfg(from_py(py, "CORDIC configuration", config)?)
    }

    /// Every parameter, as params.json's `config`.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.core.config())
    }

    /// The derived constants (F, state bits, ROM word bits, c1, c2, the elementary angles).
    #[getter]
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.core.derived_values())
    }

    /// (name, value) of every parameter, as the Verilog header lists them.
    #[getter]
    fn parameters(&self) -> Vec<(&'static str, String)> {
        self.core.config().parameters()
    }

    /// The stable hash of the configuration (params.json's `config_hash`).
    #[getter]
    fn config_hash(&self) -> String {
        self.core.config().hash()
    }

    #[getter]
    fn width(&self) -> u32 {
        self.core.config().width
    }

    #[getter]
    fn angle_bits(&self) -> u32 {
        self.core.config().angle_bits
    }

    #[getter]
    fn iterations(&self) -> u32 {
        self.core.config().iterations
    }

    #[getter]
    fn rom_iterations(&self) -> u32 {
        self.core.config().rom_iterations
    }

    #[getter]
    fn modes(&self) -> Vec<u32> {
        self.core.config().modes.clone()
    }

    /// Largest raw elevation (pi/2).
    #[getter]
    fn phi_max(&self) -> i64 {
        self.core.phi_max_raw()
    }

    /// One vector: raw (x, y, z) of raw angles at `iters` iterations (default N).
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval(&self, theta: i64, phi: i64, iters: Option<u32>) -> PyResult<(i64, i64, i64)> {
        let it = iters.unwrap_or(self.core.config().iterations);
        let [x, y, z] = self.core.eval(theta, phi, it).map_err(input_err)?;
        Ok((x, y, z))
    }

    /// Many vectors: int64 arrays theta, phi (same length) and iters (one int for all, or an
    /// array); returns an (n, 3) int64 array of raw x, y, z, bit-identical to `eval` one at a
    /// time. Every input is checked first (the error names the index).
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval_batch<'py>(&self, py: Python<'py>, theta: PyReadonlyArray1<'py, i64>, phi: PyReadonlyArray1<'py, i64>, iters: Option<Iters<'py>>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let t = theta.as_array();
        let p = phi.as_array();
        if t.len() != p.len() {
            return Err(InputError::new_err(format!("invalid input `phi`: {} values for {} thetas", p.len(), t.len())));
        }
        let n = t.len();
        let each: Option<Vec<i64>> = match &iters {
            Some(Iters::Each(a)) => {
                let a = a.as_array();
                if a.len() != n {
                    return Err(InputError::new_err(format!("invalid input `iters`: {} values for {n} vectors", a.len())));
                }
                Some(a.to_vec())
            }
            _ => None,
        };
        let one = match iters {
            Some(Iters::One(k)) => k,
            _ => self.core.config().iterations,
        };
        let mut inputs = Vec::with_capacity(n);
        for k in 0..n {
            let it = match &each {
                Some(v) => u32::try_from(v[k]).map_err(|_| InputError::new_err(format!("vector {k}: invalid input `iters`: {} is negative or too large", v[k])))?,
                None => one,
            };
            self.core.check_input(t[k], p[k], it).map_err(|e| InputError::new_err(format!("vector {k}: {e}")))?;
            inputs.push(CordicInput { theta: t[k], phi: p[k], iters: it });
        }
        let core = &self.core;
        let out = py.detach(|| {
            let mut out = Vec::with_capacity(n);
            core.emulate_batch(&inputs, &mut out);
            out
        });
        let flat: Vec<i64> = out.into_iter().flatten().collect();
        Ok(Array2::from_shape_vec((n, 3), flat).expect("n x 3 values").into_pyarray(py))
    }

    /// The stated error bound at `iters` iterations (default N): a dict with the bound in
    /// output ulps (`ulps`, `radians_ulps`) and its parts.
    #[pyo3(signature = (iters=None))]
    fn bound<'py>(&self, py: Python<'py>, iters: Option<u32>) -> PyResult<Bound<'py, PyAny>> {
        let it = self.iters(iters)?;
        to_py(py, &self.core.bound(it))
    }

    /// The f64 reference of raw angles: the unit vector (cos phi cos theta, cos phi sin
    /// theta, sin phi).
    fn reference(&self, theta: i64, phi: i64) -> PyResult<(f64, f64, f64)> {
        self.core.check_input(theta, phi, self.core.config().iterations).map_err(input_err)?;
        let [x, y, z] = golden::cordic::reference::unit_vector(self.core.raw_to_radians(theta), self.core.raw_to_radians(phi));
        Ok((x, y, z))
    }

    /// Largest component error, in output ulps, of a raw result against the reference.
    fn error_ulps(&self, out: (i64, i64, i64), theta: i64, phi: i64) -> f64 {
        golden::cordic::reference::error_ulps(&self.core, [out.0, out.1, out.2], self.core.raw_to_radians(theta), self.core.raw_to_radians(phi))
    }

    /// The standard hard cases, named: (name, theta, phi, iters) at every iteration count
    /// R..=N (the angle wrap, the coarse-rotation boundary, the poles, results of +-1, ...).
    fn hard_cases(&self) -> Vec<(String, i64, i64, u32)> {
        golden::cordic::cases::hard_cases(&self.core).into_iter().map(|c| (c.name, c.input.theta, c.input.phi, c.input.iters)).collect()
    }

    /// Radians to the raw azimuth (rounded, wrapped into [-pi, pi)).
    fn theta_to_raw(&self, theta: f64) -> PyResult<i64> {
        self.core.theta_to_raw(theta).map_err(input_err)
    }

    /// Radians to the raw elevation (rounded; must be within [-pi/2, pi/2]).
    fn phi_to_raw(&self, phi: f64) -> PyResult<i64> {
        self.core.phi_to_raw(phi).map_err(input_err)
    }

    fn raw_to_radians(&self, raw: i64) -> f64 {
        self.core.raw_to_radians(raw)
    }

    /// A raw output component as a real number.
    fn output_value(&self, raw: i64) -> f64 {
        self.core.output_value(raw)
    }

    fn __repr__(&self) -> String {
        let c = self.core.config();
        format!("Cordic(width={}, iterations={}, rom_iterations={}, adder={:?}, hash={})", c.width, c.iterations, c.rom_iterations, c.adder.name(), c.hash())
    }
}

/// The CORDIC vector interpolator (paper section 5): normals to polar angles, a span's DDA
/// over them, and the interpolated vectors through the pipelined CORDIC, bit-exact with the
/// generated `vinterp` RTL.
///
/// `Interp(preset="paper")`, `Interp(width=16, step_bits=10)`: the flags of
/// `agr generate vinterp`.
#[pyclass(module = "agr_golden", frozen)]
pub struct Interp {
    it: golden::interp::Interp,
}

impl Interp {
    fn from_cfg(cfg: InterpConfig) -> PyResult<Interp> {
        Ok(Interp { it: golden::interp::Interp::new(cfg).map_err(config_err)? })
    }

    fn span_of(&self, s: (i64, i64, i64, i64, u32)) -> PyResult<Span> {
        let span = Span { theta0: s.0, phi0: s.1, dtheta: s.2, dphi: s.3, steps: s.4 };
        self.it.check_span(&span).map_err(input_err)?;
        Ok(span)
    }
}

#[pymethods]
impl Interp {
    /// `Interp(preset=None, step_bits=12, dda_frac_bits=None, **flags)`: the CORDIC's flags as
    /// for `Cordic`, and the DDA's.
    #[new]
    #[pyo3(signature = (preset=None, step_bits=golden::interp::DEFAULT_STEP_BITS, dda_frac_bits=None, **flags))]
    fn new(py: Python<'_>, preset: Option<&str>, step_bits: u32, dda_frac_bits: Option<u32>, flags: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Interp::from_cfg(InterpConfig::with_dda(cordic_config(py, preset, flags)?, step_bits, dda_frac_bits))
    }

    /// The interpolator of a package `agr generate vinterp` wrote (its params.json).
    #[staticmethod]
    fn from_package(dir: PathBuf) -> PyResult<Self> {
        Interp::from_cfg(package_config(&dir, &["vinterp"])?)
    }

    /// Every parameter, as params.json's `config`.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.it.config())
    }

    /// The CORDIC the interpolator feeds.
    #[getter]
    fn cordic(&self) -> Cordic {
        Cordic { core: self.it.cordic().clone() }
    }

    /// Longest span (2^S - 1 steps).
    #[getter]
    fn max_steps(&self) -> u32 {
        self.it.max_steps()
    }

    /// Signed bits of the azimuth increment port.
    #[getter]
    fn dtheta_bits(&self) -> u32 {
        self.it.dtheta_bits()
    }

    /// Signed bits of the elevation increment port.
    #[getter]
    fn dphi_bits(&self) -> u32 {
        self.it.dphi_bits()
    }

    /// The stated bound (radians) on the direction error of `to_polar`.
    #[getter]
    fn polar_bound(&self) -> f64 {
        self.it.polar_bound()
    }

    /// A normal (x, y, z), finite and not zero, to raw polar angles: (theta, phi,
    /// azimuth_defined); at a pole theta is 0 and azimuth_defined False.
    fn to_polar(&self, n: (f64, f64, f64)) -> PyResult<(i64, i64, bool)> {
        let p = self.it.to_polar([n.0, n.1, n.2]).map_err(input_err)?;
        Ok((p.theta, p.phi, p.azimuth_defined))
    }

    /// The span of `steps` steps from polar a to polar b (the pole rule, the shorter way
    /// round, rounded increments): (theta0, phi0, dtheta, dphi, steps), the RTL's start ports.
    fn setup(&self, a: (i64, i64, bool), b: (i64, i64, bool), steps: u32) -> PyResult<(i64, i64, i64, i64, u32)> {
        let pa = Polar { theta: a.0, phi: a.1, azimuth_defined: a.2 };
        let pb = Polar { theta: b.0, phi: b.1, azimuth_defined: b.2 };
        for (name, p) in [("a", pa), ("b", pb)] {
            self.it.cordic().check_input(p.theta, p.phi, self.it.config().cordic.iterations).map_err(|e| InputError::new_err(format!("polar {name}: {e}")))?;
        }
        let s = self.it.setup(pa, pb, steps).map_err(input_err)?;
        Ok((s.theta0, s.phi0, s.dtheta, s.dphi, s.steps))
    }

    /// The raw angles (theta, phi) the DDA feeds the CORDIC at step k of a span.
    fn step_angles(&self, span: (i64, i64, i64, i64, u32), k: u32) -> PyResult<(i64, i64)> {
        let s = self.span_of(span)?;
        if k >= s.steps {
            return Err(InputError::new_err(format!("invalid input `k`: {k} is outside 0..{}", s.steps)));
        }
        Ok(self.it.step_angles(&s, k))
    }

    /// Every vector of a span (theta0, phi0, dtheta, dphi, steps) at `iters` CORDIC
    /// iterations (default N): a (steps, 3) int64 array of raw x, y, z, in order.
    #[pyo3(signature = (span, iters=None))]
    fn span<'py>(&self, py: Python<'py>, span: (i64, i64, i64, i64, u32), iters: Option<u32>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let s = self.span_of(span)?;
        let it = iters.unwrap_or(self.it.config().cordic.iterations);
        self.it.cordic().check_input(0, 0, it).map_err(input_err)?;
        let interp = &self.it;
        let out = py.detach(|| interp.emulate_span(&s, it));
        let n = out.len();
        let flat: Vec<i64> = out.into_iter().flatten().collect();
        Ok(Array2::from_shape_vec((n, 3), flat).expect("n x 3 values").into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        let c = self.it.config();
        format!("Interp(width={}, step_bits={}, dda_frac_bits={}, hash={})", c.cordic.width, c.step_bits, c.dda_frac_bits, c.hash())
    }
}

/// The texture filter unit (paper section 6): bilinear samples with the paper's weighted MACs
/// and their reductions (weight threshold, merged texels), or lerp8, and the trilinear blend,
/// bit-exact with the generated `texture` RTL. Texels are [texel][channel] (4 x 4, unused
/// channels 0), fractions raw F-bit integers.
///
/// `TextureFilter(preset="paper-reduced")`, `TextureFilter(arith="lerp8", texel_bits=10)`:
/// the flags of `agr generate texture`. `counters` adds up the operations of every call.
#[pyclass(module = "agr_golden")]
pub struct TextureFilter {
    unit: FilterUnit,
    counters: FilterCounters,
}

impl TextureFilter {
    fn from_cfg(cfg: golden::texture::FilterConfig) -> PyResult<TextureFilter> {
        Ok(TextureFilter { unit: FilterUnit::new(cfg).map_err(config_err)?, counters: FilterCounters::default() })
    }

    fn quad(&self, texels: [[u16; 4]; 4], xf: u32, yf: u32) -> PyResult<Quad> {
        let q = Quad { texels, xf, yf };
        self.unit.check_quad(&q).map_err(input_err)?;
        Ok(q)
    }

    /// Quads of a batch: an (n, 4, 4) array and n fractions each.
    fn quads(&self, texels: &PyReadonlyArray3<'_, i64>, xf: &PyReadonlyArray1<'_, i64>, yf: &PyReadonlyArray1<'_, i64>, which: &str) -> PyResult<Vec<Quad>> {
        let t = texels.as_array();
        let (xf, yf) = (xf.as_array(), yf.as_array());
        let n = t.shape()[0];
        if t.shape()[1] != 4 || t.shape()[2] != 4 {
            return Err(InputError::new_err(format!("invalid input `{which}`: shape {:?}, not (n, 4, 4)", t.shape())));
        }
        if xf.len() != n || yf.len() != n {
            return Err(InputError::new_err(format!("invalid input `xf`/`yf`: {} and {} values for {n} quads", xf.len(), yf.len())));
        }
        let narrow = |k: usize, name: &str, v: i64| -> PyResult<u32> { u32::try_from(v).map_err(|_| InputError::new_err(format!("sample {k}: invalid input `{name}`: {v} is negative or too large"))) };
        (0..n)
            .map(|k| {
                let mut q = [[0u16; 4]; 4];
                for i in 0..4 {
                    for c in 0..4 {
                        let v = t[[k, i, c]];
                        q[i][c] = u16::try_from(v).map_err(|_| InputError::new_err(format!("sample {k}: invalid input `{which}`: texel {i} channel {c} is {v}")))?;
                    }
                }
                let quad = Quad { texels: q, xf: narrow(k, "xf", xf[k])?, yf: narrow(k, "yf", yf[k])? };
                self.unit.check_quad(&quad).map_err(|e| InputError::new_err(format!("sample {k}: {e}")))?;
                Ok(quad)
            })
            .collect()
    }
}

fn texels_out(py: Python<'_>, out: Vec<[u16; 4]>) -> Bound<'_, PyArray2<i64>> {
    let n = out.len();
    let flat: Vec<i64> = out.into_iter().flatten().map(i64::from).collect();
    Array2::from_shape_vec((n, 4), flat).expect("n x 4 values").into_pyarray(py)
}

#[pymethods]
impl TextureFilter {
    /// `TextureFilter(preset=None, **flags)`: `agr generate texture`'s configuration flags as
    /// keywords (`arith`, `texel_bits`, `channels`, `frac_bits`, `k`, `msbs`).
    #[new]
    #[pyo3(signature = (preset=None, **flags))]
    fn new(py: Python<'_>, preset: Option<&str>, flags: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p: TextureParams = params_of(py, preset, flags)?;
        TextureFilter::from_cfg(p.resolve().map_err(config_err)?)
    }

    /// The unit of a package `agr generate texture` wrote (its params.json).
    #[staticmethod]
    fn from_package(dir: PathBuf) -> PyResult<Self> {
        TextureFilter::from_cfg(package_config(&dir, &["texture"])?)
    }

    /// Every parameter, as params.json's `config`.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.unit.config())
    }

    /// 2^F, the weight 1.0 of a fraction.
    #[getter]
    fn one(&self) -> u32 {
        self.unit.one()
    }

    /// 2^B - 1.
    #[getter]
    fn texel_max(&self) -> u16 {
        self.unit.texel_max()
    }

    #[getter]
    fn channels(&self) -> u32 {
        self.unit.config().channels
    }

    /// Worst-case error of a bilinear sample without reductions, texel units.
    #[getter]
    fn bilinear_bound(&self) -> f64 {
        self.unit.bilinear_bound()
    }

    /// Worst-case error of a trilinear sample without reductions, texel units.
    #[getter]
    fn trilinear_bound(&self) -> f64 {
        self.unit.trilinear_bound()
    }

    /// The bilinear weights W0..W3 (Eq. 12) in units of 2^-2F.
    fn weights(&self, xf: u32, yf: u32) -> PyResult<[u32; 4]> {
        self.unit.check_frac("xf", xf).map_err(input_err)?;
        self.unit.check_frac("yf", yf).map_err(input_err)?;
        Ok(self.unit.weights(xf, yf))
    }

    /// One bilinear sample: the filtered texel's 4 channels.
    fn bilinear(&mut self, texels: [[u16; 4]; 4], xf: u32, yf: u32) -> PyResult<[u16; 4]> {
        let q = self.quad(texels, xf, yf)?;
        self.counters.bilinear_samples += 1;
        Ok(self.unit.bilinear(&q, &mut self.counters))
    }

    /// One trilinear sample: level l's quad and level l + 1's, blended with the raw F-bit
    /// LOD fraction.
    #[allow(clippy::too_many_arguments)]
    fn trilinear(&mut self, texels_a: [[u16; 4]; 4], xf_a: u32, yf_a: u32, texels_b: [[u16; 4]; 4], xf_b: u32, yf_b: u32, lod_frac: u32) -> PyResult<[u16; 4]> {
        let qa = self.quad(texels_a, xf_a, yf_a)?;
        let qb = self.quad(texels_b, xf_b, yf_b)?;
        self.unit.check_frac("lod_frac", lod_frac).map_err(input_err)?;
        Ok(self.unit.trilinear(&qa, &qb, lod_frac, &mut self.counters))
    }

    /// Many bilinear samples: texels (n, 4, 4), xf and yf (n) int64 arrays; returns (n, 4).
    fn bilinear_batch<'py>(&mut self, py: Python<'py>, texels: PyReadonlyArray3<'py, i64>, xf: PyReadonlyArray1<'py, i64>, yf: PyReadonlyArray1<'py, i64>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let qs = self.quads(&texels, &xf, &yf, "texels")?;
        self.counters.bilinear_samples += qs.len() as u64;
        let out = qs.iter().map(|q| self.unit.bilinear(q, &mut self.counters)).collect();
        Ok(texels_out(py, out))
    }

    /// Many trilinear samples (the arrays of two bilinear batches and the LOD fractions);
    /// returns (n, 4).
    #[allow(clippy::too_many_arguments)]
    fn trilinear_batch<'py>(
        &mut self,
        py: Python<'py>,
        texels_a: PyReadonlyArray3<'py, i64>,
        xf_a: PyReadonlyArray1<'py, i64>,
        yf_a: PyReadonlyArray1<'py, i64>,
        texels_b: PyReadonlyArray3<'py, i64>,
        xf_b: PyReadonlyArray1<'py, i64>,
        yf_b: PyReadonlyArray1<'py, i64>,
        lod_frac: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let qa = self.quads(&texels_a, &xf_a, &yf_a, "texels_a")?;
        let qb = self.quads(&texels_b, &xf_b, &yf_b, "texels_b")?;
        let f = lod_frac.as_array();
        if qb.len() != qa.len() || f.len() != qa.len() {
            return Err(InputError::new_err(format!("invalid input: {} level-l quads, {} level-l+1 quads, {} LOD fractions", qa.len(), qb.len(), f.len())));
        }
        let mut fr = Vec::with_capacity(f.len());
        for (k, &v) in f.iter().enumerate() {
            let v = u32::try_from(v).map_err(|_| InputError::new_err(format!("sample {k}: invalid input `lod_frac`: {v}")))?;
            self.unit.check_frac("lod_frac", v).map_err(|e| InputError::new_err(format!("sample {k}: {e}")))?;
            fr.push(v);
        }
        let out = (0..qa.len()).map(|k| self.unit.trilinear(&qa[k], &qb[k], fr[k], &mut self.counters)).collect();
        Ok(texels_out(py, out))
    }

    /// The operations of every sample so far (bilinear units, MACs performed / skipped /
    /// merged, blends, lerps), as `agr report texture` counts them.
    #[getter]
    fn counters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.counters)
    }

    fn reset_counters(&mut self) {
        self.counters = FilterCounters::default();
    }

    fn __repr__(&self) -> String {
        let c = self.unit.config();
        format!("TextureFilter(arith={:?}, texel_bits={}, channels={}, frac_bits={}, k={}, msbs={})", c.arith.name(), c.texel_bits, c.channels, c.frac_bits, c.threshold(), c.merge_msbs)
    }
}

#[pymodule]
fn agr_golden(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Cordic>()?;
    m.add_class::<Interp>()?;
    m.add_class::<TextureFilter>()?;
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
