//! `agr_golden.Interp`: the vector interpolator.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use golden::interp::{InterpConfig, Polar, Span};

use crate::common::*;
use crate::cordic_py::Cordic;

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
    /// azimuth_defined); at a pole theta is 0 and azimuth_defined False. The normal is any
    /// sequence of three numbers (a tuple, a list, a numpy array).
    fn to_polar(&self, n: &Bound<'_, PyAny>) -> PyResult<(i64, i64, bool)> {
        let v: Vec<f64> = n.extract().or_else(|_| n.call_method0("tolist").and_then(|l| l.extract())).map_err(|_| InputError::new_err(format!("invalid input `normal`: three numbers are needed (got {})", n.repr().map(|r| r.to_string()).unwrap_or_default())))?;
        let n: [f64; 3] = v.as_slice().try_into().map_err(|_| InputError::new_err(format!("invalid input `normal`: three numbers are needed (got {})", v.len())))?;
        let p = self.it.to_polar(n).map_err(input_err)?;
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

    /// The interpolator of a configuration dict (params.json's `config`).
    #[staticmethod]
    fn from_config(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        Interp::from_cfg(from_py(py, "interpolator configuration", config)?)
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
            Ok(o) => o.get().it.config() == self.it.config(),
            Err(_) => false,
        }
    }

    /// The configuration's hash, as a number (equal objects hash equal).
    fn __hash__(&self) -> u64 {
        u64::from_str_radix(&self.it.config().hash(), 16).unwrap_or(0)
    }

    fn __repr__(&self) -> String {
        let c = self.it.config();
        format!("Interp(width={}, step_bits={}, dda_frac_bits={}, hash={})", c.cordic.width, c.step_bits, c.dda_frac_bits, c.hash())
    }
}
