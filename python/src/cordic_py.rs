//! `agr_golden.Cordic`: the 3D redundant CORDIC.

use golden::cordic::AnglePorts;
use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use golden::cordic::{CordicConfig, CordicInput};
use golden::interp::InterpConfig;

use crate::common::*;

/// The 3D redundant CORDIC of the paper (section 4): raw binary angles in (A bits, full scale
/// pi), raw Q1.(W-1) components out, bit-exact with the generated RTL.
///
/// `Cordic(preset="paper")`, `Cordic(width=16)` (faithful, the rest derived),
/// `Cordic(preset="paper", rom_iterations=4)`: the flags of `agr generate cordic`.
#[pyclass(module = "agr_golden", frozen)]
#[derive(Clone)]
pub struct Cordic {
    pub(crate) core: golden::cordic::Cordic,
}

impl Cordic {
    fn from_cfg(cfg: CordicConfig) -> PyResult<Cordic> {
        Ok(Cordic { core: golden::cordic::Cordic::new(cfg).map_err(config_err)? })
    }

    /// A raw output word: within the W-bit two's complement range.
    fn check_output(&self, name: &str, v: i64) -> PyResult<()> {
        let half = 1i64 << (self.core.config().width - 1);
        if !(-half..half).contains(&v) {
            return Err(InputError::new_err(format!("invalid input `{name}`: {v} is outside the {}-bit output range {}..={}", self.core.config().width, -half, half - 1)));
        }
        Ok(())
    }

    /// Raw angle arrays of the same length, each pair in the core's ranges.
    fn angle_arrays<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>, phi: &Bound<'py, PyAny>) -> PyResult<(Vec<i64>, Vec<i64>)> {
        let t: PyReadonlyArray1<'py, i64> = int_array(py, "theta", theta, 1)?.extract()?;
        let p: PyReadonlyArray1<'py, i64> = int_array(py, "phi", phi, 1)?.extract()?;
        let (t, p) = (t.as_array().to_vec(), p.as_array().to_vec());
        if t.len() != p.len() {
            return Err(InputError::new_err(format!("invalid input `phi`: {} values for {} thetas", p.len(), t.len())));
        }
        for k in 0..t.len() {
            self.core.check_input(t[k], p[k], self.core.config().iterations).map_err(|e| InputError::new_err(format!("vector {k}: {e}")))?;
        }
        Ok((t, p))
    }

    fn iters(&self, iters: Option<u32>) -> PyResult<u32> {
        let it = iters.unwrap_or(self.core.config().iterations);
        self.core.check_input(0, 0, it).map_err(input_err)?;
        Ok(it)
    }
}


/// Vectors per chunk of a batch call (Ctrl-C is honoured between chunks).
const BATCH_CHUNK: usize = 1 << 16;

/// `iters` of a batch: one count for all, or one per vector.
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

    /// W: output bits (x, y, z are Q1.(W-1)).
    #[getter]
    fn width(&self) -> u32 {
        self.core.config().width
    }

    /// A: bits of a raw angle (full scale pi).
    #[getter]
    fn angle_bits(&self) -> u32 {
        self.core.config().angle_bits
    }

    /// N: the most iterations (of each 2D core, for the cascade).
    #[getter]
    fn iterations(&self) -> u32 {
        self.core.config().iterations
    }

    /// R: the iterations the first-iterations ROM holds.
    #[getter]
    fn rom_iterations(&self) -> u32 {
        self.core.config().rom_iterations
    }

    /// The runtime iteration modes the core is meant for.
    #[getter]
    fn modes(&self) -> Vec<u32> {
        self.core.config().modes.clone()
    }

    /// Largest raw elevation (pi/2).
    #[getter]
    fn phi_max(&self) -> i64 {
        self.core.phi_max_raw()
    }

    /// One vector: raw (x, y, z) of raw angles at `iters` iterations (default N). Any input
    /// the core does not take raises InputError naming it.
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval(&self, theta: &Bound<'_, PyAny>, phi: &Bound<'_, PyAny>, iters: Option<&Bound<'_, PyAny>>) -> PyResult<(i64, i64, i64)> {
        let (theta, phi) = (int_arg("theta", theta)?, int_arg("phi", phi)?);
        let it = match iters {
            Some(i) => count_arg("iters", i)?,
            None => self.core.config().iterations,
        };
        let [x, y, z] = self.core.eval(theta, phi, it).map_err(input_err)?;
        Ok((x, y, z))
    }

    /// The core's `err` output for raw angles: True when phi is beyond +-pi/2 and the core
    /// folds or clamps it (always False for a core built with phi_range="unchecked", which has
    /// no err port).
    fn err(&self, theta: &Bound<'_, PyAny>, phi: &Bound<'_, PyAny>) -> PyResult<bool> {
        let (theta, phi) = (int_arg("theta", theta)?, int_arg("phi", phi)?);
        self.core.check_angles(theta, phi).map_err(input_err)?;
        Ok(self.core.range_input(theta, phi).2)
    }

    /// Many vectors: theta, phi (integer arrays of any integer dtype, or lists, of the same
    /// length) and iters (one int for all, or an array); returns an (n, 3) int64 array of raw
    /// x, y, z, bit-identical to `eval` one at a time. Every input is checked first (the error
    /// names the index).
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval_batch<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>, phi: &Bound<'py, PyAny>, iters: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let theta: PyReadonlyArray1<'py, i64> = int_array(py, "theta", theta, 1)?.extract()?;
        let phi: PyReadonlyArray1<'py, i64> = int_array(py, "phi", phi, 1)?.extract()?;
        let iters = match iters {
            None => None,
            Some(i) if i.hasattr("__len__")? => Some(Iters::Each(int_array(py, "iters", i, 1)?.extract()?)),
            Some(i) => Some(Iters::One(count_arg("iters", i)?)),
        };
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
        // In chunks, without the GIL; between chunks a pending Ctrl-C (KeyboardInterrupt)
        // ends the call.
        let mut flat: Vec<i64> = Vec::with_capacity(3 * n);
        let mut out = Vec::new();
        for chunk in inputs.chunks(BATCH_CHUNK) {
            py.detach(|| core.emulate_batch(chunk, &mut out));
            flat.extend(out.iter().flatten());
            py.check_signals()?;
        }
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
        let [x, y, z] = golden::cordic::reference::port_reference(&self.core, theta, phi);
        Ok((x, y, z))
    }

    /// Largest component error, in output ulps, of a raw result against the reference; a
    /// result word outside the output's W bits or an angle outside its range raises
    /// InputError.
    fn error_ulps(&self, out: (i64, i64, i64), theta: i64, phi: i64) -> PyResult<f64> {
        self.core.check_input(theta, phi, self.core.config().iterations).map_err(input_err)?;
        for (name, v) in [("x", out.0), ("y", out.1), ("z", out.2)] {
            self.check_output(name, v)?;
        }
        Ok(golden::cordic::reference::port_error_ulps(&self.core, [out.0, out.1, out.2], theta, phi))
    }

    /// The standard hard cases, named: (name, theta, phi, iters) at every iteration count
    /// R..=N (the angle wrap, the coarse-rotation boundary, the poles, results of +-1, ...).
    fn hard_cases(&self) -> Vec<(String, i64, i64, u32)> {
        golden::cordic::cases::hard_cases(&self.core).into_iter().map(|c| (c.name, c.input.theta, c.input.phi, c.input.iters)).collect()
    }

    /// Radians to raw azimuths, elementwise: a float array (or list) in, an int64 array out.
    fn theta_to_raw_batch<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, numpy::PyArray1<i64>>> {
        let v = float_values(py, "theta", theta)?;
        let out: PyResult<Vec<i64>> = v.iter().enumerate().map(|(k, &t)| self.core.theta_to_raw(t).map_err(|e| InputError::new_err(format!("value {k}: {e}")))).collect();
        Ok(numpy::ndarray::Array1::from(out?).into_pyarray(py))
    }

    /// Radians to raw elevations, elementwise (each within [-pi/2, pi/2]).
    fn phi_to_raw_batch<'py>(&self, py: Python<'py>, phi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, numpy::PyArray1<i64>>> {
        let v = float_values(py, "phi", phi)?;
        let out: PyResult<Vec<i64>> = v.iter().enumerate().map(|(k, &p)| self.core.phi_to_raw(p).map_err(|e| InputError::new_err(format!("value {k}: {e}")))).collect();
        Ok(numpy::ndarray::Array1::from(out?).into_pyarray(py))
    }

    /// The f64 reference of many raw angle pairs: an (n, 3) float array of unit vectors.
    fn reference_batch<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>, phi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (t, p) = self.angle_arrays(py, theta, phi)?;
        let flat: Vec<f64> = t.iter().zip(&p).flat_map(|(&t, &p)| golden::cordic::reference::port_reference(&self.core, t, p)).collect();
        Ok(Array2::from_shape_vec((t.len(), 3), flat).expect("n x 3 values").into_pyarray(py))
    }

    /// The largest component error, in output ulps, of each raw result (an (n, 3) integer
    /// array) against the reference at its raw angles: an n float array.
    fn error_ulps_batch<'py>(&self, py: Python<'py>, out: &Bound<'py, PyAny>, theta: &Bound<'py, PyAny>, phi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let (t, p) = self.angle_arrays(py, theta, phi)?;
        let o: numpy::PyReadonlyArray2<'py, i64> = int_array(py, "out", out, 2)?.extract()?;
        let o = o.as_array();
        if o.shape() != [t.len(), 3] {
            return Err(InputError::new_err(format!("invalid input `out`: shape {:?}, not ({}, 3)", o.shape(), t.len())));
        }
        let mut e = Vec::with_capacity(t.len());
        for k in 0..t.len() {
            for (c, name) in ["x", "y", "z"].into_iter().enumerate() {
                self.check_output(name, o[[k, c]]).map_err(|err| InputError::new_err(format!("vector {k}: {err}")))?;
            }
            e.push(golden::cordic::reference::port_error_ulps(&self.core, [o[[k, 0]], o[[k, 1]], o[[k, 2]]], t[k], p[k]));
        }
        Ok(numpy::ndarray::Array1::from(e).into_pyarray(py))
    }

    /// Radians to the raw azimuth (rounded, wrapped into [-pi, pi)).
    fn theta_to_raw(&self, theta: f64) -> PyResult<i64> {
        self.core.theta_to_raw(theta).map_err(input_err)
    }

    /// Radians to the raw elevation (rounded; must be within [-pi/2, pi/2]).
    fn phi_to_raw(&self, phi: f64) -> PyResult<i64> {
        self.core.phi_to_raw(phi).map_err(input_err)
    }

    /// A raw angle in radians.
    fn raw_to_radians(&self, raw: i64) -> f64 {
        self.core.raw_to_radians(raw)
    }

    /// A raw output component as a real number; a word outside the output's W bits raises
    /// InputError.
    fn output_value(&self, raw: i64) -> PyResult<f64> {
        self.check_output("raw", raw)?;
        Ok(self.core.output_value(raw))
    }

    /// Pickling: the object rebuilt from its configuration.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cls = py.get_type::<Self>();
        let args = pyo3::types::PyTuple::new(py, [self.config(py)?])?;
        
        Ok(pyo3::types::PyTuple::new(py, [cls.getattr("from_config")?, args.into_any()])?.into_any())
    }

    /// Equal: the same configuration.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<Self>() {
            Ok(o) => o.get().core.config() == self.core.config(),
            Err(_) => false,
        }
    }

    /// The configuration's hash, as a number (equal objects hash equal).
    fn __hash__(&self) -> u64 {
        u64::from_str_radix(&self.core.config().hash(), 16).unwrap_or(0)
    }

    fn __repr__(&self) -> String {
        let c = self.core.config();
        format!("Cordic(width={}, iterations={}, rom_iterations={}, adder={:?}, hash={})", c.width, c.iterations, c.rom_iterations, c.adder.name(), c.hash())
    }
}
