//! The texture filter unit's one configuration type and its presets.
//!
//! A [`FilterConfig`] fixes everything the bit-accurate filter, the generated `bilinear` /
//! `dual_bilinear` RTL, the golden vectors and the reports need: the arithmetic, texel and
//! channel widths, the fraction bits of texel coordinates and of the level of detail, and the
//! paper's two MAC reductions (section 7). Build a [`super::FilterUnit`] from it to validate.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// The filter arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Arith {
    /// The paper's form (Eq. 2, 3, 12): weights W0..W3 as (F+1)-bit products, four MACs per
    /// channel, one rounding to the texel width; trilinear blends two rounded bilinear results
    /// with the F-bit LOD fraction.
    Paper,
    /// Chained lerps as GPUs and software rasterizers do them: v0 + floor((w (v1 - v0) +
    /// 2^(F-1)) / 2^F) with F-bit weights, along s, then t, then between levels. With F = 8
    /// this is the usual `lerp8`.
    Lerp8,
}

/// Named filter configurations (the `hdl_out/` texture presets).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TexturePreset {
    /// The paper's unit: RGBA, 8-bit texels, 8 fraction bits, no reductions.
    Paper,
    /// The paper's unit with both reductions: weight threshold k = 0.05 and equal-texel
    /// merging on the 6 most significant bits.
    PaperReduced,
    /// RGBA, 8-bit texels, `lerp8` arithmetic.
    Lerp8,
}

str_enum!(Arith { Paper = "paper", Lerp8 = "lerp8" });
str_enum!(TexturePreset { Paper = "paper", PaperReduced = "paper-reduced", Lerp8 = "lerp8" });

/// Smallest and largest legal texel width B.
pub const MIN_TEXEL_BITS: u32 = 1;
pub const MAX_TEXEL_BITS: u32 = 16;
/// Smallest and largest legal fraction width F.
pub const MIN_FRAC_BITS: u32 = 1;
pub const MAX_FRAC_BITS: u32 = 12;
/// Channels per texel: 1 (luminance) to 4 (RGBA).
pub const MAX_CHANNELS: u32 = 4;

/// Every parameter of a texture filter unit.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FilterConfig {
    pub arith: Arith,
    /// B: bits per texel channel.
    pub texel_bits: u32,
    /// C: channels per texel (1..=4).
    pub channels: u32,
    /// F: fraction bits of texel coordinates, of the bilinear weights' factors and of the LOD
    /// fraction (the lerp weights of `lerp8`).
    pub frac_bits: u32,
    /// Weight threshold k as a raw weight in units of 2^-2F: a MAC whose (merged) weight is
    /// below it is skipped. 0 = off. Paper arithmetic only.
    pub weight_threshold: u32,
    /// N: texels whose N most significant bits are equal share one MAC (Eq. 13). 0 = off.
    /// Paper arithmetic only.
    pub merge_msbs: u32,
}

/// A texture filter's parameters as a user gives them (command line, Python): unset ones
/// come from the preset (default `paper`). [`TextureParams::resolve`] applies them in order
/// and validates the outcome.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct TextureParams {
    pub preset: Option<TexturePreset>,
    pub arith: Option<Arith>,
    pub texel_bits: Option<u32>,
    pub channels: Option<u32>,
    pub frac_bits: Option<u32>,
    /// Weight threshold k in [0, 1] (stored as round(k 2^2F)).
    pub k: Option<f64>,
    pub msbs: Option<u32>,
}

impl TextureParams {
    /// The validated configuration: the preset, then `arith` (lerp8 without a preset drops
    /// the preset's MAC reductions), the widths (a changed F keeps the real threshold k),
    /// `k` and `msbs`.
    pub fn resolve(&self) -> Result<FilterConfig, ConfigError> {
        let mut c = FilterConfig::preset(self.preset.unwrap_or(TexturePreset::Paper));
        if let Some(a) = self.arith {
            c.arith = a;
            if a == Arith::Lerp8 && self.preset.is_none() {
                c.weight_threshold = 0;
                c.merge_msbs = 0;
            }
        }
        if let Some(b) = self.texel_bits {
            c.texel_bits = b;
            c.merge_msbs = c.merge_msbs.min(b);
        }
        if let Some(ch) = self.channels {
            c.channels = ch;
        }
        if let Some(f) = self.frac_bits {
            let k = c.threshold();
            c.frac_bits = f;
            if f <= MAX_FRAC_BITS {
                c.weight_threshold = FilterConfig::threshold_raw(k, f);
            }
        }
        if let Some(k) = self.k {
            if !(0.0..=1.0).contains(&k) {
                return Err(ConfigError::new("k", format!("{k} is outside [0, 1]")));
            }
            if !(MIN_FRAC_BITS..=MAX_FRAC_BITS).contains(&c.frac_bits) {
                return Err(ConfigError::new("frac-bits", format!("{} is outside {MIN_FRAC_BITS}..={MAX_FRAC_BITS}", c.frac_bits)));
            }
            c.weight_threshold = FilterConfig::threshold_raw(k, c.frac_bits);
        }
        if let Some(n) = self.msbs {
            c.merge_msbs = n;
        }
        c.validate()?;
        Ok(c)
    }
}

impl FilterConfig {
    /// The configuration of a preset.
    pub fn preset(p: TexturePreset) -> FilterConfig {
        let base = FilterConfig { arith: Arith::Paper, texel_bits: 8, channels: 4, frac_bits: 8, weight_threshold: 0, merge_msbs: 0 };
        match p {
            TexturePreset::Paper => base,
            TexturePreset::PaperReduced => {
                FilterConfig { weight_threshold: Self::threshold_raw(0.05, base.frac_bits), merge_msbs: 6, ..base }
            }
            TexturePreset::Lerp8 => FilterConfig { arith: Arith::Lerp8, ..base },
        }
    }

    /// The raw threshold of a real k in [0, 1] at F fraction bits: round(k 2^2F).
    pub fn threshold_raw(k: f64, frac_bits: u32) -> u32 {
        (k * (1u64 << (2 * frac_bits)) as f64).round() as u32
    }

    /// The threshold as a real weight.
    pub fn threshold(&self) -> f64 {
        self.weight_threshold as f64 / (1u64 << (2 * self.frac_bits)) as f64
    }

    /// Check every parameter; the error names it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(MIN_TEXEL_BITS..=MAX_TEXEL_BITS).contains(&self.texel_bits) {
            return Err(ConfigError::new("texel-bits", format!("{} is outside {MIN_TEXEL_BITS}..={MAX_TEXEL_BITS}", self.texel_bits)));
        }
        if !(1..=MAX_CHANNELS).contains(&self.channels) {
            return Err(ConfigError::new("channels", format!("{} is outside 1..={MAX_CHANNELS}", self.channels)));
        }
        if !(MIN_FRAC_BITS..=MAX_FRAC_BITS).contains(&self.frac_bits) {
            return Err(ConfigError::new("frac-bits", format!("{} is outside {MIN_FRAC_BITS}..={MAX_FRAC_BITS}", self.frac_bits)));
        }
        let one = 1u32 << (2 * self.frac_bits);
        if self.weight_threshold > one {
            return Err(ConfigError::new("k", format!("raw threshold {} is above the weight 1.0 = {one}", self.weight_threshold)));
        }
        if self.merge_msbs > self.texel_bits {
            return Err(ConfigError::new("msbs", format!("{} is more than the texel width {}", self.merge_msbs, self.texel_bits)));
        }
        if self.arith == Arith::Lerp8 && (self.weight_threshold != 0 || self.merge_msbs != 0) {
            return Err(ConfigError::new("arith", "the MAC reductions (k, msbs) apply to the paper arithmetic, not lerp8"));
        }
        Ok(())
    }

    /// Stable identifier.
    pub fn hash(&self) -> String {
        crate::config_hash(self)
    }

    /// Every parameter as (name, value) text, for headers and reports.
    pub fn parameters(&self) -> Vec<(&'static str, String)> {
        vec![
            ("arith", self.arith.name().to_string()),
            ("texel-bits", self.texel_bits.to_string()),
            ("channels", self.channels.to_string()),
            ("frac-bits", self.frac_bits.to_string()),
            ("k", format!("{} (raw {} / 2^{})", self.threshold(), self.weight_threshold, 2 * self.frac_bits)),
            ("msbs", self.merge_msbs.to_string()),
        ]
    }
}
