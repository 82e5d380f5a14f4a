//! `agr_golden.Cascade`: the 2D-CORDIC cascade, the baseline the 3D CORDIC is compared with.

use golden::cordic::AnglePorts;
use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use golden::cascade::{CascadeConfig, CascadeParams};

use crate::common::*;

/// The conventional 3D rotation by two 2D rotation CORDICs in series, bit-exact with the RTL
/// `agr generate cordic2d-cascade` writes: raw binary angles in, raw Q1.(W-1) components out,
/// `iters` iterations in each 2D core (a cascade with runtime modes; N otherwise).
///
/// `Cascade(preset="paper")`, `Cascade(width=16)` (faithful, the rest derived),
/// `Cascade(width=16, modes=[8, 18])`: the flags of `agr generate cordic2d-cascade`.
#[pyclass(module = "agr_golden", frozen)]
#[derive(Clone)]
pub struct Cascade {
    core: golden::cascade::Cascade,
}

impl Cascade {
    fn from_cfg(cfg: CascadeConfig) -> PyResult<Cascade> {
        Ok(Cascade { core: golden::cascade::Cascade::new(cfg).map_err(config_err)? })
    }

    fn iters(&self, iters: Option<&Bound<'_, PyAny>>) -> PyResult<u32> {
        match iters {
            Some(i) => count_arg("iters", i),
            None => Ok(self.core.config().iterations),
        }
    }
}

#[pymethods]
impl Cascade {
    /// `Cascade(preset=None, **flags)`: `agr generate cordic2d-cascade`'s configuration flags
    /// as keywords (`width`, `iterations`, `guard_bits`, `angle_bits`, `angle_guard_bits`,
    /// `rounding`, `shift_rounding`, `modes`).
    #[new]
    #[pyo3(signature = (preset=None, **flags))]
    fn new(py: Python<'_>, preset: Option<&str>, flags: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p: CascadeParams = params_of(py, preset, flags)?;
        if p.rotation.preset.is_none() && p.rotation.width.is_none() {
            return Err(ConfigError::new_err("give a preset or a width (as `agr` needs --preset or --width)"));
        }
        Cascade::from_cfg(p.resolve().map_err(config_err)?.0)
    }

    /// The cascade of a package `agr generate cordic2d-cascade` wrote (its params.json).
    #[staticmethod]
    fn from_package(dir: PathBuf) -> PyResult<Self> {
        Cascade::from_cfg(package_config::<CascadeConfig>(&dir, &["cascade"])?)
    }

    /// The cascade of a configuration dict (params.json's `config`).
    #[staticmethod]
    fn from_config(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        Cascade::from_cfg(from_py(py, "cascade configuration", config)?)
    }

    /// Every parameter, as params.json's `config`.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.core.config())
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

    /// The runtime modes (N alone for a cascade without an `iters` input).
    #[getter]
    fn modes(&self) -> Vec<u32> {
        self.core.modes()
    }

    /// The cascade has an `iters` input.
    #[getter]
    fn has_iters(&self) -> bool {
        self.core.has_iters()
    }

    /// Largest raw elevation (pi/2).
    #[getter]
    fn phi_max(&self) -> i64 {
        self.core.phi_max_raw()
    }

    /// One vector: raw (x, y, z) of raw angles at `iters` iterations per core (default N).
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval(&self, theta: &Bound<'_, PyAny>, phi: &Bound<'_, PyAny>, iters: Option<&Bound<'_, PyAny>>) -> PyResult<(i64, i64, i64)> {
        let (theta, phi, it) = (int_arg("theta", theta)?, int_arg("phi", phi)?, self.iters(iters)?);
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

    /// Many vectors: theta, phi (integer arrays of any integer dtype, or lists) and iters (one
    /// count for all, or an array); an (n, 3) int64 array back, bit-identical to `eval`.
    #[pyo3(signature = (theta, phi, iters=None))]
    fn eval_batch<'py>(&self, py: Python<'py>, theta: &Bound<'py, PyAny>, phi: &Bound<'py, PyAny>, iters: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let theta: PyReadonlyArray1<'py, i64> = int_array(py, "theta", theta, 1)?.extract()?;
        let phi: PyReadonlyArray1<'py, i64> = int_array(py, "phi", phi, 1)?.extract()?;
        let (t, p) = (theta.as_array(), phi.as_array());
        if t.len() != p.len() {
            return Err(InputError::new_err(format!("invalid input `phi`: {} values for {} thetas", p.len(), t.len())));
        }
        let n = t.len();
        let each: Option<Vec<i64>> = match iters {
            Some(i) if i.hasattr("__len__")? => {
                let a: PyReadonlyArray1<'py, i64> = int_array(py, "iters", i, 1)?.extract()?;
                if a.as_array().len() != n {
                    return Err(InputError::new_err(format!("invalid input `iters`: {} values for {n} vectors", a.as_array().len())));
                }
                Some(a.as_array().to_vec())
            }
            _ => None,
        };
        let one = match iters {
            Some(i) if each.is_none() => count_arg("iters", i)?,
            _ => self.core.config().iterations,
        };
        let mut inputs = Vec::with_capacity(n);
        for k in 0..n {
            let it = match &each {
                Some(v) => u32::try_from(v[k]).map_err(|_| InputError::new_err(format!("vector {k}: invalid input `iters`: {} is negative or too large", v[k])))?,
                None => one,
            };
            self.core.check_input(t[k], p[k], it).map_err(|e| InputError::new_err(format!("vector {k}: {e}")))?;
            inputs.push((t[k], p[k], it));
        }
        let core = &self.core;
        // In chunks, without the GIL; a pending Ctrl-C ends the call between chunks.
        let mut flat: Vec<i64> = Vec::with_capacity(3 * n);
        for chunk in inputs.chunks(1 << 16) {
            let part: Vec<i64> = py.detach(|| chunk.iter().flat_map(|&(t, p, it)| core.emulate_at(t, p, it)).collect());
            flat.extend(part);
            py.check_signals()?;
        }
        Ok(Array2::from_shape_vec((n, 3), flat).expect("n x 3 values").into_pyarray(py))
    }

    /// The stated error bound at `iters` iterations per core (default N): a dict with the
    /// bound in output ulps (`ulps`, `radians_ulps`) and its parts.
    #[pyo3(signature = (iters=None))]
    fn bound<'py>(&self, py: Python<'py>, iters: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let it = self.iters(iters)?;
        self.core.check_input(0, 0, it).map_err(input_err)?;
        to_py(py, &self.core.bound_at(it))
    }

    /// Largest component error, in output ulps, at raw angles and `iters` against the f64 unit
    /// vector.
    #[pyo3(signature = (theta, phi, iters=None))]
    fn error_ulps(&self, theta: &Bound<'_, PyAny>, phi: &Bound<'_, PyAny>, iters: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
        let (theta, phi, it) = (int_arg("theta", theta)?, int_arg("phi", phi)?, self.iters(iters)?);
        self.core.check_input(theta, phi, it).map_err(input_err)?;
        Ok(self.core.error_ulps_at(theta, phi, it))
    }

    /// The standard hard cases, named: (name, theta, phi, iters) (at every count 1..=N and the
    /// `iters` values outside it for a cascade with modes).
    fn hard_cases(&self) -> Vec<(String, i64, i64, u32)> {
        self.core.hard_cases()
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

    /// A raw output component as a real number; a word outside the W bits raises InputError.
    fn output_value(&self, raw: i64) -> PyResult<f64> {
        let half = 1i64 << (self.core.config().width - 1);
        if !(-half..half).contains(&raw) {
            return Err(InputError::new_err(format!("invalid input `raw`: {raw} is outside the {}-bit output range", self.core.config().width)));
        }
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
        format!("Cascade(width={}, iterations={}, modes={:?}, hash={})", c.width, c.iterations, self.core.modes(), c.hash())
    }
}
