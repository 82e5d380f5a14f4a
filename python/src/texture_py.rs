//! `agr_golden.TextureFilter`: the texture filter with the paper's MAC reductions.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use golden::texture::{FilterCounters, FilterUnit, Quad, TextureParams};

use crate::common::*;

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

    fn quad(&self, texels: [[i64; 4]; 4], xf: i64, yf: i64, which: &str) -> PyResult<Quad> {
        let mut q16 = [[0u16; 4]; 4];
        for i in 0..4 {
            for c in 0..4 {
                let v = texels[i][c];
                q16[i][c] = u16::try_from(v).map_err(|_| InputError::new_err(format!("invalid input `{which}`: texel {i} channel {c} is {v}, outside 0..={}", self.unit.texel_max())))?;
            }
        }
        let narrow = |name: &str, v: i64| -> PyResult<u32> { u32::try_from(v).map_err(|_| InputError::new_err(format!("invalid input `{name}`: {v} is negative or too large"))) };
        let q = Quad { texels: q16, xf: narrow("xf", xf)?, yf: narrow("yf", yf)? };
        self.unit.check_quad(&q).map_err(input_err)?;
        Ok(q)
    }

    /// Quads of a batch: an (n, 4, 4) array and n fractions each.
    fn quads<'py>(&self, py: Python<'py>, texels: &Bound<'py, PyAny>, xf: &Bound<'py, PyAny>, yf: &Bound<'py, PyAny>, which: &str) -> PyResult<Vec<Quad>> {
        let texels: PyReadonlyArray3<'py, i64> = int_array(py, which, texels, 3)?.extract()?;
        let xf: PyReadonlyArray1<'py, i64> = int_array(py, "xf", xf, 1)?.extract()?;
        let yf: PyReadonlyArray1<'py, i64> = int_array(py, "yf", yf, 1)?.extract()?;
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

    /// Channels per texel.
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
    fn weights(&self, xf: &Bound<'_, PyAny>, yf: &Bound<'_, PyAny>) -> PyResult<[u32; 4]> {
        let (xf, yf) = (count_arg("xf", xf)?, count_arg("yf", yf)?);
        self.unit.check_frac("xf", xf).map_err(input_err)?;
        self.unit.check_frac("yf", yf).map_err(input_err)?;
        Ok(self.unit.weights(xf, yf))
    }

    /// One bilinear sample: the filtered texel's 4 channels.
    fn bilinear(&mut self, texels: [[i64; 4]; 4], xf: i64, yf: i64) -> PyResult<[u16; 4]> {
        let q = self.quad(texels, xf, yf, "texels")?;
        self.counters.bilinear_samples += 1;
        Ok(self.unit.bilinear(&q, &mut self.counters))
    }

    /// One trilinear sample: level l's quad and level l + 1's, blended with the raw F-bit
    /// LOD fraction.
    #[allow(clippy::too_many_arguments)]
    fn trilinear(&mut self, texels_a: [[i64; 4]; 4], xf_a: i64, yf_a: i64, texels_b: [[i64; 4]; 4], xf_b: i64, yf_b: i64, lod_frac: i64) -> PyResult<[u16; 4]> {
        let qa = self.quad(texels_a, xf_a, yf_a, "texels_a")?;
        let qb = self.quad(texels_b, xf_b, yf_b, "texels_b")?;
        let lod_frac = u32::try_from(lod_frac).map_err(|_| InputError::new_err(format!("invalid input `lod_frac`: {lod_frac} is negative or too large")))?;
        self.unit.check_frac("lod_frac", lod_frac).map_err(input_err)?;
        Ok(self.unit.trilinear(&qa, &qb, lod_frac, &mut self.counters))
    }

    /// Many bilinear samples: texels (n, 4, 4), xf and yf (n) integer arrays (any integer
    /// dtype, or lists); returns (n, 4).
    fn bilinear_batch<'py>(&mut self, py: Python<'py>, texels: &Bound<'py, PyAny>, xf: &Bound<'py, PyAny>, yf: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let qs = self.quads(py, texels, xf, yf, "texels")?;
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
        texels_a: &Bound<'py, PyAny>,
        xf_a: &Bound<'py, PyAny>,
        yf_a: &Bound<'py, PyAny>,
        texels_b: &Bound<'py, PyAny>,
        xf_b: &Bound<'py, PyAny>,
        yf_b: &Bound<'py, PyAny>,
        lod_frac: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let qa = self.quads(py, texels_a, xf_a, yf_a, "texels_a")?;
        let qb = self.quads(py, texels_b, xf_b, yf_b, "texels_b")?;
        let lod_frac: PyReadonlyArray1<'py, i64> = int_array(py, "lod_frac", lod_frac, 1)?.extract()?;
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

    /// Set every operation counter to zero.
    fn reset_counters(&mut self) {
        self.counters = FilterCounters::default();
    }

    /// The filter of a configuration dict (params.json's `config`), its counters at zero.
    #[staticmethod]
    fn from_config(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<Self> {
        TextureFilter::from_cfg(from_py(py, "texture filter configuration", config)?)
    }

    /// Pickling: the object rebuilt from its configuration (and its counters).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cls = py.get_type::<Self>();
        let args = pyo3::types::PyTuple::new(py, [self.config(py)?])?;
        let state = to_py(py, &self.counters)?;
        Ok(pyo3::types::PyTuple::new(py, [cls.getattr("from_config")?, args.into_any(), state])?.into_any())
    }

    /// Equal: the same configuration and counters.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<Self>() {
            Ok(o) => { let o = o.borrow(); o.unit.config() == self.unit.config() && o.counters == self.counters },
            Err(_) => false,
        }
    }

    /// Unpickling: the counters back.
    fn __setstate__(&mut self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.counters = from_py(py, "texture filter counters", state)?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        let c = self.unit.config();
        format!("TextureFilter(arith={:?}, texel_bits={}, channels={}, frac_bits={}, k={}, msbs={})", c.arith.name(), c.texel_bits, c.channels, c.frac_bits, c.threshold(), c.merge_msbs)
    }
}
