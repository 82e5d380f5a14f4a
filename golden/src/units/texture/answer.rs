//! One sample of the mip-chain sampler as agr answers it (`agr eval sampler` and the Python
//! module's `Sampler` give the same): a sampler whose unit takes the texture's format unless
//! told otherwise ([`SamplerSetup::new`]), and per sample the filter unit's raw inputs, its
//! bit-exact texel, the f64 reference, the level of detail and the levels read
//! ([`SampleAnswer`]).

use serde::Serialize;

use super::config::FilterConfig;
use super::filter::{FilterCounters, FilterUnit};
use super::sampler::{Filter, Footprint, LevelChoice, Lod, Sampler, Texture, Wrap};
use crate::error::{ConfigError, InputError};

/// What setting a sampler up can refuse: the unit's configuration, or the texture's
/// conversion to the unit's format.
#[derive(Debug)]
pub enum SetupError {
    Config(ConfigError),
    Input(InputError),
}

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetupError::Config(e) => e.fmt(f),
            SetupError::Input(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SetupError {}

/// A sampler and the texture it reads, in the unit's format.
#[derive(Clone, Debug)]
pub struct SamplerSetup {
    pub sampler: Sampler,
    pub texture: Texture,
    /// Set when the texture was converted to the unit's format: how.
    pub converted: Option<String>,
}

impl SamplerSetup {
    /// The sampler of `cfg` on `tex`. The unit's channels and texel width are the texture's
    /// unless `channels` / `texel_bits` are given (then the texture is converted to them); the
    /// merged texels' bits never exceed the texture's own. The unit validates its format
    /// (naming the parameter) before the texture is converted.
    pub fn new(tex: Texture, mut cfg: FilterConfig, channels: Option<u32>, texel_bits: Option<u32>, filter: Filter, wrap: Wrap) -> Result<SamplerSetup, SetupError> {
        cfg.channels = channels.unwrap_or(tex.channels);
        cfg.texel_bits = texel_bits.unwrap_or(tex.bits);
        if texel_bits.is_none() {
            cfg.merge_msbs = cfg.merge_msbs.min(tex.bits);
        }
        let unit = FilterUnit::new(cfg.clone()).map_err(SetupError::Config)?;
        let (texture, converted) = if (cfg.channels, cfg.texel_bits) != (tex.channels, tex.bits) {
            let t = tex.convert(cfg.channels, cfg.texel_bits).map_err(SetupError::Input)?;
            let how = if cfg.texel_bits < tex.bits {
                "texels keep their top bits"
            } else if cfg.texel_bits > tex.bits {
                "texels repeat their bits"
            } else {
                "texels unchanged"
            };
            let note = format!("converted from {} channel(s) x {} bits to the unit's {} x {} (channel c is the file's c mod {}; {how})", tex.channels, tex.bits, cfg.channels, cfg.texel_bits, tex.channels);
            (t, Some(note))
        } else {
            (tex, None)
        };
        Ok(SamplerSetup { sampler: Sampler { unit, filter, wrap }, texture, converted })
    }

    /// One sample at (s, t) with this level of detail.
    pub fn sample(&self, s: f64, t: f64, lod: Lod) -> Result<SampleAnswer, InputError> {
        let (sampler, tex) = (&self.sampler, &self.texture);
        let mut counters = FilterCounters::default();
        let footprint = sampler.footprint(tex, s, t, lod)?;
        let texel = sampler.filter_footprint(&footprint, &mut counters);
        let exact = sampler.sample_f64(tex, s, t, lod)?;
        let lodv = Sampler::lod_value(tex, lod)?;
        // `rgba`: one channel is gray (r = g = b); two are r, g; a missing alpha is opaque.
        let m = (1u32 << tex.bits) - 1;
        let c = |k: usize| texel[k] as u32;
        let rgba = match tex.channels {
            1 => [c(0), c(0), c(0), m],
            2 => [c(0), c(1), 0, m],
            3 => [c(0), c(1), c(2), m],
            _ => [c(0), c(1), c(2), c(3)],
        };
        let levels = match sampler.choose(tex, lodv) {
            LevelChoice::Bilinear { level } => Levels::Bilinear { level },
            LevelChoice::Trilinear { level, frac } => Levels::Trilinear { level, lod_frac: frac },
        };
        Ok(SampleAnswer { rgba, exact: exact[..tex.channels as usize].to_vec(), lod: lodv, levels, counters, footprint })
    }
}

/// The levels a sample reads, as the answer names them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "filter", rename_all = "kebab-case")]
pub enum Levels {
    Bilinear { level: usize },
    Trilinear { level: usize, lod_frac: f64 },
}

/// One sample's answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampleAnswer {
    /// The bit-exact texel as RGBA (gray: r = g = b; a missing alpha is opaque).
    pub rgba: [u32; 4],
    /// The f64 reference of the unit's channels (the same levels, unquantized coordinates and
    /// LOD fraction, no rounding and no reductions).
    pub exact: Vec<f64>,
    /// The level of detail.
    pub lod: f64,
    pub levels: Levels,
    /// The operations of this sample.
    pub counters: FilterCounters,
    /// The filter unit's raw inputs (the port words a testbench drives).
    pub footprint: Footprint,
}
