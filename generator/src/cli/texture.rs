//! `agr eval sampler` (the bit-accurate sampler on JSON lines), `agr report texture` (the MAC
//! reduction statistics of Figs. 19-22), and the texture-filter configuration flags shared by
//! `agr generate texture` and `agr verify texture`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use golden::texture::stats::{plane_footprints, random_footprints, reduction_row, uniform_weight_cdf, PlaneView, ReductionRow, ERROR_LEVELS};
use golden::texture::{Arith, Filter, FilterConfig, FilterUnit, Lod, Texture, TextureParams, TexturePreset, Wrap};
use serde::Deserialize;
use serde_json::json;

/// A texture filter unit's parameters, as flags; unset ones come from the preset (default
/// `paper`).
#[derive(Args, Debug, Clone, Default, PartialEq)]
#[command(next_help_heading = "Configuration")]
pub struct TextureArgs {
    /// Start from a preset.
    #[arg(value_parser = super::args::named::<TexturePreset>(), long)]
    pub preset: Option<TexturePreset>,
    /// Arithmetic: the paper's four weighted MACs, or three 8-bit lerps.
    #[arg(value_parser = super::args::named::<Arith>(), long)]
    pub arith: Option<Arith>,
    /// B: bits per texel channel (1..=16).
    #[arg(long)]
    pub texel_bits: Option<u32>,
    /// C: channels per texel (1..=4).
    #[arg(long)]
    pub channels: Option<u32>,
    /// F: fraction bits of texel coordinates and of the LOD (1..=12).
    #[arg(long)]
    pub frac_bits: Option<u32>,
    /// Weight threshold k in [0, 1]: MACs whose weight is below it are skipped (paper
    /// arithmetic). Stored as round(k 2^2F).
    #[arg(long)]
    pub k: Option<f64>,
    /// N: merge texels equal in their N most significant bits (0 = off; paper arithmetic).
    #[arg(long)]
    pub msbs: Option<u32>,
}

impl TextureArgs {
    /// The validated configuration.
    pub fn config(&self) -> Result<FilterConfig> {
        Ok(self.params().resolve()?)
    }

    /// The flags as golden's parameters.
    pub fn params(&self) -> TextureParams {
        TextureParams { preset: self.preset, arith: self.arith, texel_bits: self.texel_bits, channels: self.channels, frac_bits: self.frac_bits, k: self.k, msbs: self.msbs }
    }

    pub fn unit(&self) -> Result<FilterUnit> {
        Ok(FilterUnit::new(self.config()?)?)
    }

    /// Only --preset (or nothing) given: the package gets the preset's short name.
    pub fn plain_preset(&self) -> Option<TexturePreset> {
        let p = TextureArgs { preset: self.preset, ..Default::default() };
        (*self == p).then(|| self.preset.unwrap_or(TexturePreset::Paper))
    }
}

/// The folder of agr's example data (the meshes and textures of `data/` in the repository,
/// with their provenance): `$AGR_DATA` when set; else the `data/` of the source tree agr was
/// built from; else `share/agr/data` beside the folder of the agr binary (an installed copy).
/// None when none of them is a folder.
pub fn data_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("AGR_DATA") {
        return Some(PathBuf::from(d));
    }
    let built = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data");
    if let Ok(built) = built.canonicalize() {
        return Some(built);
    }
    let exe = std::env::current_exe().ok()?;
    exe.parent()?.parent().map(|p| p.join("share/agr/data")).filter(|p| p.is_dir())
}

/// The example data file `name` ([`data_dir`]) that a command takes when its `flag` is not
/// given (None: a command with no such flag); when it is missing, an error that names the flag
/// to pass and where agr looked.
pub fn data_file(name: &str, flag: Option<&str>) -> Result<PathBuf> {
    let (given, pass) = match flag {
        Some(f) => (format!("no --{f} given and "), format!("pass --{f}, or set")),
        None => (String::new(), "set".to_string()),
    };
    let dir = data_dir().with_context(|| format!("{given}agr's data folder (with {name}) was not found: {pass} AGR_DATA to the repository's data/ folder"))?;
    let p = dir.join(name);
    anyhow::ensure!(p.is_file(), "{given}{} is not there: {pass} AGR_DATA to the repository's data/ folder", p.display());
    Ok(p)
}

/// A path as a report names it: relative to the working folder when it lies inside it (the
/// example data found from the source tree print as `data/...`), else as it is.
pub fn shown(p: &std::path::Path) -> String {
    std::env::current_dir().ok().and_then(|cwd| p.strip_prefix(cwd).ok().map(|r| r.display().to_string())).unwrap_or_else(|| p.display().to_string())
}

/// `agr eval sampler`.
#[derive(Args, Debug)]
pub struct EvalSampler {
    /// The texture (PNG; gray images have 1 channel, others 4 (RGBA); 8 or 16 bits per
    /// channel, as the file has them).
    #[arg(long)]
    pub texture: PathBuf,
    #[arg(value_parser = super::args::named::<Filter>(), long, default_value = "trilinear")]
    pub filter: Filter,
    #[arg(value_parser = super::args::named::<Wrap>(), long, default_value = "repeat")]
    pub wrap: Wrap,
    /// The unit; its channels and texel width follow the texture unless --channels /
    /// --texel-bits are given, which convert the texture to them (a note on stderr says so).
    #[command(flatten)]
    pub unit: TextureArgs,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SampleIn {
    s: f64,
    t: f64,
    lod: Option<f64>,
    ds_dx: Option<f64>,
    dt_dx: Option<f64>,
    ds_dy: Option<f64>,
    dt_dy: Option<f64>,
}

pub fn eval_sampler(a: &EvalSampler) -> Result<ExitCode> {
    let (tex, notes) = Texture::load_noting(&a.texture)?;
    for n in notes {
        eprintln!("note: {}: {n}", a.texture.display());
    }
    // The unit's format: the texture's, unless given; a given one converts the texture.
    let setup = golden::texture::SamplerSetup::new(tex, a.unit.config()?, a.unit.channels, a.unit.texel_bits, a.filter, a.wrap).with_context(|| format!("sampling {}", a.texture.display()))?;
    if let Some(n) = &setup.converted {
        eprintln!("note: {}: {n}", a.texture.display());
    }
    super::json::json_lines(|v: SampleIn| {
        let lod = Lod::from_fields(v.lod, v.ds_dx, v.dt_dx, v.ds_dy, v.dt_dy)?;
        Ok(serde_json::to_value(setup.sample(v.s, v.t, lod)?)?)
    })
}

pub use super::table::Format;
use super::table::Table;

/// `agr report texture`.
#[derive(Args, Debug)]
pub struct ReportTexture {
    /// Textures to sample over the perspective plane (repeatable; default: every PNG of agr's
    /// data folder: $AGR_DATA, or the repository's data/).
    #[arg(long, conflicts_with = "random_fractions")]
    pub texture: Vec<PathBuf>,
    /// Instead of textures: this many uniformly random fractions (and texels).
    #[arg(long)]
    pub random_fractions: Option<u64>,
    /// Thresholds k of the weight sweep (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = vec![0.0, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3])]
    pub k: Vec<f64>,
    /// Merged MSBs N of the intensity sweep (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = vec![8, 7, 6, 5, 4])]
    pub msbs: Vec<u32>,
    /// Fraction bits of the unit.
    #[arg(long, default_value_t = 8)]
    pub frac_bits: u32,
    /// Viewport of the plane.
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

struct Source {
    name: String,
    samples: usize,
    trilinear: usize,
    k_rows: Vec<ReductionRow>,
    n_rows: Vec<ReductionRow>,
}

fn sweep(base: &FilterConfig, fps: &[golden::texture::Footprint], ks: &[f64], ns: &[u32], bar: &indicatif::ProgressBar) -> Result<(Vec<ReductionRow>, Vec<ReductionRow>)> {
    let mut k_rows = Vec::new();
    for &k in ks {
        anyhow::ensure!((0.0..=1.0).contains(&k), "invalid parameter `k`: {k} is outside [0, 1]");
        k_rows.push(reduction_row(&FilterConfig { weight_threshold: FilterConfig::threshold_raw(k, base.frac_bits), merge_msbs: 0, ..base.clone() }, fps)?);
        bar.inc(1);
    }
    let mut n_rows = Vec::new();
    for &n in ns {
        n_rows.push(reduction_row(&FilterConfig { merge_msbs: n, weight_threshold: 0, ..base.clone() }, fps)?);
        bar.inc(1);
    }
    Ok((k_rows, n_rows))
}

/// An opaque RGBA texture is measured on its three colour channels.
fn measured(tex: Texture) -> Result<Texture> {
    if tex.channels == 4 && tex.levels[0].data.chunks(4).all(|p| p[3] == (1 << tex.bits) - 1) {
        return Ok(tex.convert(3, tex.bits)?);
    }
    Ok(tex)
}

pub fn report(a: &ReportTexture) -> Result<ExitCode> {
    let view = PlaneView { width: a.width, height: a.height, ..Default::default() };
    let mut sources = Vec::new();
    let steps = (a.k.len() + a.msbs.len()) as u64;
    if let Some(n) = a.random_fractions {
        let base = FilterConfig { channels: 1, frac_bits: a.frac_bits, ..FilterConfig::preset(TexturePreset::Paper) };
        FilterUnit::new(base.clone())?;
        let fps = random_footprints(&base, n, a.seed);
        let bar = progress(steps, "random fractions");
        let (k_rows, n_rows) = sweep(&base, &fps, &a.k, &a.msbs, &bar)?;
        bar.finish_and_clear();
        sources.push(Source { name: format!("{n} random fractions"), samples: fps.len(), trilinear: 0, k_rows, n_rows });
    } else {
        let paths: Vec<PathBuf> = if a.texture.is_empty() {
            let dir = data_dir().context("no --texture given and agr's data folder was not found: pass --texture (or --random-fractions), or set AGR_DATA to the repository's data/ folder")?;
            let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
                .with_context(|| format!("reading {}", dir.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "png"))
                .collect();
            v.sort();
            anyhow::ensure!(!v.is_empty(), "no PNG textures in {}", dir.display());
            v
        } else {
            a.texture.clone()
        };
        for p in &paths {
            let tex = measured(Texture::load(p)?)?;
            let base = FilterConfig { channels: tex.channels, texel_bits: tex.bits, frac_bits: a.frac_bits, ..FilterConfig::preset(TexturePreset::Paper) };
            FilterUnit::new(base.clone())?;
            let fps = plane_footprints(&tex, &base, &view)?;
            let trilinear = fps.iter().filter(|f| matches!(f, golden::texture::Footprint::Trilinear { .. })).count();
            let bar = progress(steps, &file_name(p));
            let (k_rows, n_rows) = sweep(&base, &fps, &a.k, &a.msbs, &bar)?;
            bar.finish_and_clear();
            sources.push(Source { name: file_name(p), samples: fps.len(), trilinear, k_rows, n_rows });
        }
    }
    print!("{}", render(&sources, a.format, a.random_fractions.is_some(), &view));
    Ok(ExitCode::SUCCESS)
}

use super::table::progress;

fn file_name(p: &Path) -> String {
    p.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_else(|| p.display().to_string())
}

fn row_json(r: &ReductionRow) -> serde_json::Value {
    json!({
        "k": r.k, "k_raw": r.k_raw, "msbs": r.msbs,
        "macs_total": r.counters.macs_total, "macs_performed": r.counters.macs_performed,
        "macs_skipped": r.counters.macs_skipped, "macs_to_add": r.counters.macs_to_add,
        "skipped_pct": r.skipped_pct, "to_add_pct": r.to_add_pct, "removed_pct": r.removed_pct,
        "uniform_expectation_pct": 100.0 * uniform_weight_cdf(r.k),
        "error": r.error,
    })
}

fn render(sources: &[Source], format: Format, random: bool, view: &PlaneView) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    match format {
        Format::Json => {
            let v: Vec<serde_json::Value> = sources
                .iter()
                .map(|src| {
                    json!({
                        "source": src.name, "samples": src.samples, "trilinear_samples": src.trilinear,
                        "plane": if random { serde_json::Value::Null } else { json!(view) },
                        "weight_threshold": src.k_rows.iter().map(row_json).collect::<Vec<_>>(),
                        "merge_msbs": src.n_rows.iter().map(row_json).collect::<Vec<_>>(),
                    })
                })
                .collect();
            s = serde_json::to_string_pretty(&v).unwrap_or_default();
            s.push('\n');
        }
        Format::Csv => {
            let levels: Vec<String> = ERROR_LEVELS.iter().map(|e| format!("err_le_{e}_pct")).collect();
            let _ = writeln!(s, "source,sweep,k,k_raw,msbs,macs_total,macs_performed,macs_skipped,macs_to_add,removed_pct,uniform_expectation_pct,max_error,mean_error,{}", levels.join(","));
            for src in sources {
                for (sweep, rows) in [("k", &src.k_rows), ("msbs", &src.n_rows)] {
                    for r in rows.iter() {
                        let within: Vec<String> = r.error.within.iter().map(|(_, p)| format!("{p:.3}")).collect();
                        let _ = writeln!(
                            s,
                            "{},{sweep},{},{},{},{},{},{},{},{:.3},{:.3},{},{:.4},{}",
                            src.name, r.k, r.k_raw, r.msbs, r.counters.macs_total, r.counters.macs_performed, r.counters.macs_skipped, r.counters.macs_to_add,
                            r.removed_pct, 100.0 * uniform_weight_cdf(r.k), r.error.max, r.error.mean, within.join(",")
                        );
                    }
                }
            }
        }
        Format::Md => {
            let shown = [0u32, 1, 2, 4, 8];
            let head: Vec<String> = shown.iter().map(|e| format!("err <= {e}")).collect();
            let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
            let within = |r: &ReductionRow| -> Vec<String> { shown.iter().map(|e| format!("{:.1}%", pct_within(r, *e))).collect() };
            for src in sources {
                if random {
                    let _ = writeln!(s, "## {} (bilinear, one channel)\n", src.name);
                } else {
                    let _ = writeln!(
                        s,
                        "## {}: {} pixels of a {}x{} perspective plane, {:.1}% trilinear\n",
                        src.name, src.samples, view.width, view.height, 100.0 * src.trilinear as f64 / src.samples.max(1) as f64
                    );
                }
                let _ = writeln!(s, "Weight threshold (Figs. 19, 20): MACs skipped, and pixels within an absolute error of the unreduced filter\n");
                let mut k = Table::new(&[&["k (raw)", "MACs skipped", "k(1 - ln k)"][..], &head_ref, &["max", "mean"]].concat());
                for r in &src.k_rows {
                    let mut row = vec![format!("{:.3} ({})", r.k, r.k_raw), format!("{:.1}%", r.skipped_pct), format!("{:.1}%", 100.0 * uniform_weight_cdf(r.k))];
                    row.extend(within(r));
                    row.extend([r.error.max.to_string(), format!("{:.3}", r.error.mean)]);
                    k.push(row);
                }
                s.push_str(&k.md());
                let _ = writeln!(s, "\nEqual-texel merging (Figs. 21, 22): MACs turned into additions\n");
                let mut n = Table::new(&[&["N", "MACs to additions"][..], &head_ref, &["max", "mean"]].concat());
                for r in &src.n_rows {
                    let mut row = vec![r.msbs.to_string(), format!("{:.1}%", r.to_add_pct)];
                    row.extend(within(r));
                    row.extend([r.error.max.to_string(), format!("{:.3}", r.error.mean)]);
                    n.push(row);
                }
                s.push_str(&n.md());
                s.push('\n');
            }
        }
    }
    s
}

fn pct_within(r: &ReductionRow, e: u32) -> f64 {
    r.error.within.iter().find(|(l, _)| *l == e).map(|(_, p)| *p).unwrap_or(f64::NAN)
}
