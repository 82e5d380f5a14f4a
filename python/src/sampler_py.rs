//! `agr_golden.Sampler`: the mip-chain sampler on a texture, as `agr eval sampler` has it.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use golden::texture::{Filter, Lod, SamplerSetup, SetupError, Texture, TextureParams, Wrap};

use crate::common::*;

/// The texture sampler (paper sections 2.2 and 6): a PNG's mip chain, addressing (`wrap`), the
/// level of detail from an explicit `lod` or the screen-space derivatives, bilinear or
/// trilinear filtering (`filter`) through the bit-exact filter unit. Each `sample` returns what
/// a line of `agr eval sampler` does: `rgba`, `exact` (the f64 reference), `lod`, `levels`,
/// `counters` and `footprint` (the filter unit's raw inputs, the port words a testbench drives).
///
/// `Sampler("data/brick.png")`, `Sampler(path, filter="bilinear", wrap="clamp",
/// preset="paper-reduced")`: the unit's flags are `agr eval sampler`'s (`agr generate
/// texture`'s); its channels and texel width are the texture's unless given, which converts
/// the texture to them (`converted` says how).
#[pyclass(module = "agr_golden")]
pub struct Sampler {
    setup: SamplerSetup,
    texture: PathBuf,
}

#[pymethods]
impl Sampler {
    /// `Sampler(texture, filter="trilinear", wrap="repeat", preset=None, **flags)`.
    #[new]
    #[pyo3(signature = (texture, filter="trilinear", wrap="repeat", preset=None, **flags))]
    fn new(py: Python<'_>, texture: PathBuf, filter: &str, wrap: &str, preset: Option<&str>, flags: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let filter: Filter = filter.parse().map_err(|e| ConfigError::new_err(format!("invalid parameter `filter`: {e}")))?;
        let wrap: Wrap = wrap.parse().map_err(|e| ConfigError::new_err(format!("invalid parameter `wrap`: {e}")))?;
        let p: TextureParams = params_of(py, preset, flags)?;
        let (channels, bits) = (p.channels, p.texel_bits);
        let cfg = p.resolve().map_err(config_err)?;
        let (tex, _) = Texture::load_noting(&texture).map_err(|e| InputError::new_err(format!("invalid input `texture`: {}: {e}", texture.display())))?;
        let setup = SamplerSetup::new(tex, cfg, channels, bits, filter, wrap).map_err(|e| match e {
            SetupError::Config(c) => config_err(c),
            SetupError::Input(i) => input_err(i),
        })?;
        Ok(Sampler { setup, texture })
    }

    /// One sample at texture coordinates (s, t): give `lod`, or all four derivatives
    /// `ds_dx`, `dt_dx`, `ds_dy`, `dt_dy`. A dict, as a line of `agr eval sampler` answers.
    #[pyo3(signature = (s, t, lod=None, ds_dx=None, dt_dx=None, ds_dy=None, dt_dy=None))]
    #[allow(clippy::too_many_arguments)]
    fn sample<'py>(&self, py: Python<'py>, s: f64, t: f64, lod: Option<f64>, ds_dx: Option<f64>, dt_dx: Option<f64>, ds_dy: Option<f64>, dt_dy: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
        let lod = Lod::from_fields(lod, ds_dx, dt_dx, ds_dy, dt_dy).map_err(input_err)?;
        to_py(py, &self.setup.sample(s, t, lod).map_err(input_err)?)
    }

    /// Levels of the texture's mip chain.
    #[getter]
    fn levels(&self) -> usize {
        self.setup.texture.level_count()
    }

    /// The filter unit's configuration (as params.json's `config`).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, self.setup.sampler.unit.config())
    }

    /// How the texture was converted to the unit's format, or None.
    #[getter]
    fn converted(&self) -> Option<String> {
        self.setup.converted.clone()
    }

    fn __repr__(&self) -> String {
        format!("Sampler({:?}, filter={:?}, wrap={:?})", self.texture.display().to_string(), self.setup.sampler.filter.name(), self.setup.sampler.wrap.name())
    }
}
