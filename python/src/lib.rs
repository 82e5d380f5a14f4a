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
//! - [`Cascade`]: the 2D-CORDIC cascade, the baseline (`eval`, `eval_batch`, `bound` per
//!   mode, the named hard cases, `error_ulps` against the f64 reference).
//! - [`Interp`]: the vector interpolator (polar conversion, span set-up, the DDA's angles, the
//!   vectors of a span).
//! - [`TextureFilter`]: the bilinear/trilinear filter with the paper's MAC reductions, with
//!   its operation counters.
//! - [`Sampler`]: the mip-chain sampler on a PNG texture (level of detail, addressing,
//!   bilinear or trilinear), as `agr eval sampler`.
//!
//! Configuration errors raise `agr_golden.ConfigError`, inputs the core does not accept
//! `agr_golden.InputError` (both `ValueError`s), with agr's own messages naming the parameter
//! or field.

use pyo3::prelude::*;

mod cascade_py;
mod common;
mod cordic_py;
mod interp_py;
mod sampler_py;
mod texture_py;

use cascade_py::Cascade;
use common::{ConfigError, InputError};
use cordic_py::Cordic;
use interp_py::Interp;
use sampler_py::Sampler;
use texture_py::TextureFilter;

/// agr's bit-accurate golden models, as the RTL agr generates computes: the 3D redundant CORDIC
/// (`Cordic`), the 2D-CORDIC cascade (`Cascade`), the vector interpolator (`Interp`) and the
/// dual bilinear texture filter (`TextureFilter`). Keyword arguments are `agr generate`'s flags
/// (`width=16` is `--width 16`), or `from_package(dir)` reads a package's params.json. Bad
/// configurations raise `ConfigError`, bad inputs `InputError` (both `ValueError`), naming the
/// parameter or the field. See docs/python.md.
#[pymodule]
fn agr_golden(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Cordic>()?;
    m.add_class::<Cascade>()?;
    m.add_class::<Interp>()?;
    m.add_class::<TextureFilter>()?;
    m.add_class::<Sampler>()?;
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
