//! Textures, their mip chains, and the sampler: addressing (repeat, clamp-to-edge), the
//! texel-centre convention, the level of detail, and bilinear / trilinear filtering through
//! the bit-accurate [`FilterUnit`], beside an exact f64 reference.
//!
//! Conventions:
//!
//! - Texel row 0 is t = 0 and texel column 0 is s = 0; for a PNG, row 0 is the image's first
//!   (top) row. Texel (i, j) covers s in [i, i + 1) / width: its centre is at (i + 0.5) / width.
//! - The texel coordinate of s on a level of width w, in F fraction bits, is
//!   `S = round(s w 2^F) - 2^(F-1)` (f64 `round`, half away from zero; exact because w and
//!   2^F are powers of two). T0 is texel `S >> F` (floor), its fraction `S & (2^F - 1)`;
//!   T1 is one to the right, T2 one row down (t + 1), T3 both. Likewise for t.
//! - Addressing maps each texel index into the level: `repeat` takes it modulo the size,
//!   `clamp` clamps it to 0..size-1.
//! - Level l + 1 of the mip chain: each texel is `(a + b + c + d + 2) >> 2` of its 2 x 2 block
//!   on level l; when a dimension has reached 1 its block repeats the single row or column.
//!   Sizes must be powers of two (anything else is an error; resize the image first). The
//!   chain ends at 1 x 1.
//! - The level of detail is explicit, or from the screen-space derivatives of (s, t):
//!   `lod = log2(max(|(ds/dx, dt/dx)|, |(ds/dy, dt/dy)|))` with s, t scaled to texels of
//!   level 0. Trilinear filtering is used inside the mip range (0 < lod < levels - 1) with the
//!   LOD fraction `trunc(frac(lod) 2^F)`; outside it, bilinear on level 0 or on the last
//!   level, as the paper assumes. The bilinear filter uses the nearest level,
//!   `floor(lod + 0.5)` clamped to the chain.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::filter::{bilinear_f64, FilterCounters, FilterUnit, Quad, Texel};
use crate::error::InputError;

/// Addressing outside [0, 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Wrap {
    Repeat,
    Clamp,
}

/// The filter a sample uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Filter {
    /// Bilinear on the nearest mip level.
    Bilinear,
    /// Trilinear inside the mip range, bilinear outside it.
    Trilinear,
}

str_enum!(Wrap { Repeat = "repeat", Clamp = "clamp" });
str_enum!(Filter { Bilinear = "bilinear", Trilinear = "trilinear" });

impl Wrap {
    fn apply(self, i: i64, size: u32) -> u32 {
        match self {
            Wrap::Repeat => i.rem_euclid(size as i64) as u32,
            Wrap::Clamp => i.clamp(0, size as i64 - 1) as u32,
        }
    }
}

/// One mip level: `data[(y * width + x) * channels + c]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u16>,
}

/// A texture: its mip chain down to 1 x 1.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    pub channels: u32,
    pub bits: u32,
    pub levels: Vec<Level>,
}

/// A texture file that cannot be used; the message names the file.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct TextureError {
    pub path: String,
    pub message: String,
}

impl Texture {
    /// A texture from its level 0 (row-major, channels interleaved); builds the mip chain.
    pub fn new(width: u32, height: u32, channels: u32, bits: u32, data: Vec<u16>) -> Result<Texture, InputError> {
        if !width.is_power_of_two() || !height.is_power_of_two() {
            return Err(InputError::new("size", format!("{width} x {height} is not a power of two in both dimensions (resize the image)")));
        }
        if !(1..=4).contains(&channels) {
            return Err(InputError::new("channels", format!("{channels} is outside 1..=4")));
        }
        if !(1..=16).contains(&bits) {
            return Err(InputError::new("bits", format!("{bits} is outside 1..=16")));
        }
        if data.len() != (width * height * channels) as usize {
            return Err(InputError::new("data", format!("{} values for {width} x {height} x {channels}", data.len())));
        }
        let max = ((1u32 << bits) - 1) as u16;
        if let Some(v) = data.iter().find(|&&v| v > max) {
            return Err(InputError::new("data", format!("texel value {v} does not fit in {bits} bits")));
        }
        let mut levels = vec![Level { width, height, data }];
        while let Some(l) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            levels.push(next_level(l, channels));
        }
        Ok(Texture { channels, bits, levels })
    }

    /// Load a PNG (or any format `image` reads) at the file's own depth: gray images become
    /// 1-channel textures, everything else RGBA, with B = 8 for 8-bit files and B = 16 for
    /// 16-bit ones. [`Texture::load_noting`] also says what was converted.
    pub fn load(path: &Path) -> Result<Texture, TextureError> {
        Texture::load_noting(path).map(|(t, _)| t)
    }

    /// [`Texture::load`], and what it changed on the way, one sentence each (empty when the
    /// texels are the file's): an alpha channel dropped from a gray image, an opaque alpha
    /// added to RGB, floating-point samples rounded to 16 bits.
    pub fn load_noting(path: &Path) -> Result<(Texture, Vec<String>), TextureError> {
        use image::ColorType as C;
        let err = |m: String| TextureError { path: path.display().to_string(), message: m };
        let img = image::open(path).map_err(|e| err(e.to_string()))?;
        let (w, h) = (img.width(), img.height());
        let color = img.color();
        let gray = matches!(color, C::L8 | C::L16 | C::La8 | C::La16);
        let mut notes = Vec::new();
        let bits = match color {
            C::L8 | C::La8 | C::Rgb8 | C::Rgba8 => 8,
            C::L16 | C::La16 | C::Rgb16 | C::Rgba16 => 16,
            other => {
                notes.push(format!("{other:?} samples rounded to 16-bit integers"));
                16
            }
        };
        if matches!(color, C::La8 | C::La16) {
            notes.push("a gray image's alpha channel dropped (gray textures have 1 channel)".to_string());
        }
        if matches!(color, C::Rgb8 | C::Rgb16 | C::Rgb32F) {
            notes.push(format!("RGB given an opaque alpha channel ({})", (1u32 << bits) - 1));
        }
        let (channels, data): (u32, Vec<u16>) = match (gray, bits) {
            (true, 8) => (1, img.to_luma8().into_raw().into_iter().map(u16::from).collect()),
            (true, _) => (1, img.to_luma16().into_raw()),
            (false, 8) => (4, img.to_rgba8().into_raw().into_iter().map(u16::from).collect()),
            (false, _) => (4, img.to_rgba16().into_raw()),
        };
        let t = Texture::new(w, h, channels, bits, data).map_err(|e| err(e.to_string()))?;
        Ok((t, notes))
    }

    /// The same texture with `channels` channels (channel c copies channel c mod the source's)
    /// and `bits`-bit texels (narrower: the top bits; wider: the bits repeated), for feeding a
    /// unit of another format.
    pub fn convert(&self, channels: u32, bits: u32) -> Result<Texture, InputError> {
        let l0 = &self.levels[0];
        let mut data = Vec::with_capacity((l0.width * l0.height * channels) as usize);
        for p in 0..(l0.width * l0.height) as usize {
            for c in 0..channels as usize {
                let v = l0.data[p * self.channels as usize + c % self.channels as usize] as u32;
                data.push(rescale(v, self.bits, bits) as u16);
            }
        }
        Texture::new(l0.width, l0.height, channels, bits, data)
    }

    /// Number of levels.
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Texel (x, y) of a level, all channels.
    pub fn texel(&self, level: usize, x: u32, y: u32) -> Texel {
        let l = &self.levels[level];
        let base = ((y * l.width + x) * self.channels) as usize;
        let mut t = [0u16; 4];
        for c in 0..self.channels as usize {
            t[c] = l.data[base + c];
        }
        t
    }
}

/// Rescale a `from`-bit value to `to` bits: truncate, or repeat the bits.
fn rescale(v: u32, from: u32, to: u32) -> u32 {
    if to <= from {
        v >> (from - to)
    } else {
        let mut out = 0u32;
        let mut have = 0;
        while have < to {
            out = (out << from) | v;
            have += from;
        }
        out >> (have - to)
    }
}

fn next_level(l: &Level, channels: u32) -> Level {
    let (w, h) = ((l.width / 2).max(1), (l.height / 2).max(1));
    let c = channels as usize;
    let mut data = Vec::with_capacity((w * h) as usize * c);
    for y in 0..h {
        for x in 0..w {
            let (x0, y0) = (2 * x, 2 * y);
            let (x1, y1) = ((2 * x + 1).min(l.width - 1), (2 * y + 1).min(l.height - 1));
            for ch in 0..c {
                let at = |xx: u32, yy: u32| l.data[((yy * l.width + xx) as usize) * c + ch] as u32;
                data.push(((at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1) + 2) >> 2) as u16);
            }
        }
    }
    Level { width: w, height: h, data }
}

/// How the level of detail of a sample is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lod {
    Explicit(f64),
    /// Screen-space derivatives of s and t (in texture coordinates, per pixel).
    Derivatives { ds_dx: f64, dt_dx: f64, ds_dy: f64, dt_dy: f64 },
}

impl Lod {
    /// The level of detail from a sample's optional fields, as `agr eval sampler` lines and
    /// the Python `Sampler.sample` give them: `lod` alone, or all four derivatives; anything
    /// else is an error naming `lod`.
    pub fn from_fields(lod: Option<f64>, ds_dx: Option<f64>, dt_dx: Option<f64>, ds_dy: Option<f64>, dt_dy: Option<f64>) -> Result<Lod, InputError> {
        match (lod, ds_dx, dt_dx, ds_dy, dt_dy) {
            (Some(l), None, None, None, None) => Ok(Lod::Explicit(l)),
            (None, Some(ds_dx), Some(dt_dx), Some(ds_dy), Some(dt_dy)) => Ok(Lod::Derivatives { ds_dx, dt_dx, ds_dy, dt_dy }),
            _ => Err(InputError::new("lod", "give either `lod` or all of `ds_dx`, `dt_dx`, `ds_dy`, `dt_dy`")),
        }
    }
}

/// What a sample does: which levels, with which fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LevelChoice {
    Bilinear { level: usize },
    Trilinear { level: usize, frac: f64 },
}

/// The raw inputs of the filter hardware for one sample (as JSON: `filter`, `level`, the
/// quads' texels and fractions, the raw LOD fraction).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "filter", rename_all = "kebab-case")]
pub enum Footprint {
    Bilinear { level: usize, quad: Quad },
    /// Level l and l + 1, and the raw F-bit LOD fraction.
    Trilinear { level: usize, a: Quad, b: Quad, frac: u32 },
}

/// A sampler: filter, addressing, and the bit-accurate unit.
#[derive(Clone, Debug)]
pub struct Sampler {
    pub unit: FilterUnit,
    pub filter: Filter,
    pub wrap: Wrap,
}

/// Largest |s|, |t| accepted (keeps the fixed-point coordinate exact in f64 and i64).
pub const MAX_COORD: f64 = 1e6;

impl Sampler {
    /// The level of detail of a sample on `tex`.
    pub fn lod_value(tex: &Texture, lod: Lod) -> Result<f64, InputError> {
        match lod {
            Lod::Explicit(v) => {
                if v.is_nan() {
                    return Err(InputError::new("lod", "is NaN"));
                }
                Ok(v)
            }
            Lod::Derivatives { ds_dx, dt_dx, ds_dy, dt_dy } => {
                for (n, v) in [("ds_dx", ds_dx), ("dt_dx", dt_dx), ("ds_dy", ds_dy), ("dt_dy", dt_dy)] {
                    if !v.is_finite() {
                        return Err(InputError::new(n, format!("{v} is not finite")));
                    }
                }
                let (w, h) = (tex.levels[0].width as f64, tex.levels[0].height as f64);
                let rx = (ds_dx * w).hypot(dt_dx * h);
                let ry = (ds_dy * w).hypot(dt_dy * h);
                Ok(rx.max(ry).log2())
            }
        }
    }

    /// Which levels a sample at this LOD reads.
    pub fn choose(&self, tex: &Texture, lod: f64) -> LevelChoice {
        let last = tex.level_count() - 1;
        match self.filter {
            Filter::Bilinear => {
                let l = (lod + 0.5).floor();
                let level = if l.is_nan() || l <= 0.0 { 0 } else { (l as usize).min(last) };
                LevelChoice::Bilinear { level }
            }
            Filter::Trilinear => {
                if lod.is_nan() || lod <= 0.0 || last == 0 {
                    LevelChoice::Bilinear { level: 0 }
                } else if lod >= last as f64 {
                    LevelChoice::Bilinear { level: last }
                } else {
                    let l = lod.floor();
                    LevelChoice::Trilinear { level: l as usize, frac: lod - l }
                }
            }
        }
    }

    fn check_coord(name: &'static str, v: f64) -> Result<(), InputError> {
        if !v.is_finite() || v.abs() > MAX_COORD {
            return Err(InputError::new(name, format!("{v} is not a finite coordinate within +-{MAX_COORD}")));
        }
        Ok(())
    }

    /// The raw quad of level `level` at (s, t).
    pub fn quad(&self, tex: &Texture, level: usize, s: f64, t: f64) -> Quad {
        let f = self.unit.config().frac_bits;
        let l = &tex.levels[level];
        let fixed = |c: f64, size: u32| -> (i64, u32) {
            let v = (c * size as f64 * (1u64 << f) as f64).round() as i64 - (1i64 << (f - 1));
            (v >> f, (v & ((1i64 << f) - 1)) as u32)
        };
        let (i0, xf) = fixed(s, l.width);
        let (j0, yf) = fixed(t, l.height);
        let (xa, xb) = (self.wrap.apply(i0, l.width), self.wrap.apply(i0 + 1, l.width));
        let (ya, yb) = (self.wrap.apply(j0, l.height), self.wrap.apply(j0 + 1, l.height));
        Quad { texels: [tex.texel(level, xa, ya), tex.texel(level, xb, ya), tex.texel(level, xa, yb), tex.texel(level, xb, yb)], xf, yf }
    }

    /// The raw filter inputs of one sample.
    pub fn footprint(&self, tex: &Texture, s: f64, t: f64, lod: Lod) -> Result<Footprint, InputError> {
        Self::check_coord("s", s)?;
        Self::check_coord("t", t)?;
        self.check_texture(tex)?;
        let lod = Self::lod_value(tex, lod)?;
        Ok(match self.choose(tex, lod) {
            LevelChoice::Bilinear { level } => Footprint::Bilinear { level, quad: self.quad(tex, level, s, t) },
            LevelChoice::Trilinear { level, frac } => {
                let f = self.unit.config().frac_bits;
                let raw = ((frac * (1u64 << f) as f64) as u32).min((1 << f) - 1);
                Footprint::Trilinear { level, a: self.quad(tex, level, s, t), b: self.quad(tex, level + 1, s, t), frac: raw }
            }
        })
    }

    fn check_texture(&self, tex: &Texture) -> Result<(), InputError> {
        let c = self.unit.config();
        if tex.channels != c.channels || tex.bits != c.texel_bits {
            return Err(InputError::new(
                "texture",
                format!("{} channels of {} bits, the filter unit takes {} of {}", tex.channels, tex.bits, c.channels, c.texel_bits),
            ));
        }
        Ok(())
    }

    /// Filter a footprint.
    pub fn filter_footprint(&self, fp: &Footprint, ctr: &mut FilterCounters) -> Texel {
        match fp {
            Footprint::Bilinear { quad, .. } => {
                ctr.bilinear_samples += 1;
                self.unit.bilinear(quad, ctr)
            }
            Footprint::Trilinear { a, b, frac, .. } => self.unit.trilinear(a, b, *frac, ctr),
        }
    }

    /// One bit-exact sample.
    pub fn sample(&self, tex: &Texture, s: f64, t: f64, lod: Lod, ctr: &mut FilterCounters) -> Result<Texel, InputError> {
        Ok(self.filter_footprint(&self.footprint(tex, s, t, lod)?, ctr))
    }

    /// The exact sample: the same levels, unquantized coordinates and LOD fraction, no
    /// rounding and no reductions.
    pub fn sample_f64(&self, tex: &Texture, s: f64, t: f64, lod: Lod) -> Result<[f64; 4], InputError> {
        Self::check_coord("s", s)?;
        Self::check_coord("t", t)?;
        self.check_texture(tex)?;
        let lod = Self::lod_value(tex, lod)?;
        let bil = |level: usize| -> [f64; 4] {
            let l = &tex.levels[level];
            let u = s * l.width as f64 - 0.5;
            let v = t * l.height as f64 - 0.5;
            let (i0, j0) = (u.floor(), v.floor());
            let (xf, yf) = (u - i0, v - j0);
            let (i0, j0) = (i0 as i64, j0 as i64);
            let (xa, xb) = (self.wrap.apply(i0, l.width), self.wrap.apply(i0 + 1, l.width));
            let (ya, yb) = (self.wrap.apply(j0, l.height), self.wrap.apply(j0 + 1, l.height));
            let q = [tex.texel(level, xa, ya), tex.texel(level, xb, ya), tex.texel(level, xa, yb), tex.texel(level, xb, yb)];
            let mut out = [0.0; 4];
            for (c, o) in out.iter_mut().enumerate().take(tex.channels as usize) {
                *o = bilinear_f64([q[0][c] as f64, q[1][c] as f64, q[2][c] as f64, q[3][c] as f64], xf, yf);
            }
            out
        };
        Ok(match self.choose(tex, lod) {
            LevelChoice::Bilinear { level } => bil(level),
            LevelChoice::Trilinear { level, frac } => {
                let (a, b) = (bil(level), bil(level + 1));
                let mut out = [0.0; 4];
                for c in 0..4 {
                    out[c] = a[c] * (1.0 - frac) + b[c] * frac;
                }
                out
            }
        })
    }

    /// The bound of [`FilterUnit::bilinear_bound`] or [`FilterUnit::trilinear_bound`] for the
    /// way this sample is filtered.
    pub fn bound(&self, tex: &Texture, lod: Lod) -> Result<f64, InputError> {
        Ok(match self.choose(tex, Self::lod_value(tex, lod)?) {
            LevelChoice::Bilinear { .. } => self.unit.bilinear_bound(),
            LevelChoice::Trilinear { .. } => self.unit.trilinear_bound(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_level_of_detail_is_lod_alone_or_all_four_derivatives() {
        assert_eq!(Lod::from_fields(Some(1.5), None, None, None, None).unwrap(), Lod::Explicit(1.5));
        assert_eq!(Lod::from_fields(None, Some(1.0), Some(0.0), Some(0.0), Some(2.0)).unwrap(), Lod::Derivatives { ds_dx: 1.0, dt_dx: 0.0, ds_dy: 0.0, dt_dy: 2.0 });
        for bad in [(None, None, None, None, None), (Some(1.0), Some(1.0), None, None, None), (None, Some(1.0), Some(1.0), Some(1.0), None)] {
            let e = Lod::from_fields(bad.0, bad.1, bad.2, bad.3, bad.4).unwrap_err();
            assert_eq!(e.field, "lod", "{bad:?}");
        }
    }

    #[test]
    fn rescale_repeats_or_truncates() {
        assert_eq!(rescale(0xab, 8, 4), 0xa);
        assert_eq!(rescale(0xab, 8, 16), 0xabab);
        assert_eq!(rescale(0xab, 8, 12), 0xaba);
        assert_eq!(rescale(1, 1, 8), 0xff);
        assert_eq!(rescale(0xff, 8, 8), 0xff);
    }

    /// A file's depth is kept (16 bits stay 16 bits); what is changed on the way is said.
    #[test]
    fn load_keeps_the_depth_and_notes_conversions() {
        let dir = std::env::temp_dir().join(format!("agr-tex16-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rgb = dir.join("rgb16.png");
        image::ImageBuffer::from_fn(2, 2, |i, j| image::Rgb([300 * i as u16 + 1, 40000 + j as u16, 65535])).save(&rgb).unwrap();
        let (t, notes) = Texture::load_noting(&rgb).unwrap();
        assert_eq!((t.channels, t.bits), (4, 16));
        assert_eq!(t.texel(0, 1, 1), [301, 40001, 65535, 65535]);
        assert!(notes.len() == 1 && notes[0].contains("opaque alpha"), "{notes:?}");
        let la = dir.join("la16.png");
        image::ImageBuffer::from_fn(2, 2, |i, _| image::LumaA([7 + i as u16, 9])).save(&la).unwrap();
        let (t, notes) = Texture::load_noting(&la).unwrap();
        assert_eq!((t.channels, t.bits, t.texel(0, 1, 0)[0]), (1, 16, 8));
        assert!(notes.iter().any(|n| n.contains("alpha channel dropped")), "{notes:?}");
        let l8 = dir.join("l8.png");
        image::ImageBuffer::from_fn(2, 2, |i, _| image::Luma([200 + i as u8])).save(&l8).unwrap();
        let (t, notes) = Texture::load_noting(&l8).unwrap();
        assert_eq!((t.channels, t.bits, t.texel(0, 1, 0)[0], notes.len()), (1, 8, 201, 0));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
