//! `agr eval interp` (spans of interpolated normals from JSON lines) and `agr report interp`
//! (the gamma statistics and path deviations of a mesh, the paper's Fig. 14).

use golden::cordic::AnglePorts;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use glam::DVec3;
use golden::render::normal_angles::gamma_report;
use golden::interp::reference::{angle_between, slerp};
use golden::interp::{Interp, InterpConfig};
use golden::mesh::Mesh;
use golden::scene::PoleAxis;
use serde::Deserialize;
use serde_json::json;

use super::args::CordicArgs;

/// An interpolator's parameters: the CORDIC's plus the DDA's.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Configuration")]
pub struct InterpArgs {
    #[command(flatten)]
    pub cordic: CordicArgs,
    /// S: bits of the step counter (spans of up to 2^S - 1 steps).
    #[arg(long, default_value_t = golden::interp::DEFAULT_STEP_BITS)]
    pub step_bits: u32,
    /// D: extra fraction bits of the DDA increments (default S + 2).
    #[arg(long)]
    pub dda_frac_bits: Option<u32>,
    /// CORDIC iterations per step (default N).
    #[arg(long)]
    pub iters: Option<u32>,
}

/// `agr eval interp`.
#[derive(Args, Debug, Clone)]
pub struct EvalInterp {
    #[command(flatten)]
    pub interp: InterpArgs,
    /// Read each line as the span's port words, {"theta0", "phi0", "dtheta", "dphi", "steps"}
    /// (two's complement integers as the core's ports take them), in place of two vectors.
    #[arg(long)]
    pub raw: bool,
}

impl InterpArgs {
    pub fn interp(&self) -> Result<(Interp, u32)> {
        if let Some(r) = self.cordic.rot.phi_range.filter(|r| r.has_err()) {
            return Err(golden::ConfigError::new("phi-range", format!("the interpolator's CORDIC takes no range handling ({r}): the DDA clamps its elevations to +-pi/2")).into());
        }
        let core = self.cordic.core()?;
        let it = Interp::new(InterpConfig::with_dda(core.config().clone(), self.step_bits, self.dda_frac_bits))?;
        let iters = self.iters.unwrap_or(core.config().iterations);
        core.check_input(0, 0, iters)?;
        Ok((it, iters))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct In {
    a: [f64; 3],
    b: [f64; 3],
    steps: u32,
}

/// A line of `--raw`: the span as the core's ports take it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InRaw {
    theta0: i64,
    phi0: i64,
    dtheta: i64,
    dphi: i64,
    steps: u32,
}

pub fn eval(args: &EvalInterp) -> Result<ExitCode> {
    let (it, iters) = args.interp.interp()?;
    let c = it.cordic();
    // The span's vectors as values and port words; each against slerp between the ends when
    // the line gave them (`ends`).
    let answer = |span: golden::interp::Span, ends: Option<(DVec3, DVec3)>| -> serde_json::Value {
        let vectors: Vec<serde_json::Value> = it
            .emulate_span(&span, iters)
            .iter()
            .enumerate()
            .map(|(k, raw)| {
                let d = DVec3::new(c.output_value(raw[0]), c.output_value(raw[1]), c.output_value(raw[2]));
                let mut v = json!({"x": d.x, "y": d.y, "z": d.z, "raw": raw});
                if let Some((na, nb)) = ends {
                    let t = if span.steps == 1 { 0.0 } else { k as f64 / (span.steps - 1) as f64 };
                    v["slerp_deviation_rad"] = json!(angle_between(d, slerp(na, nb, t)));
                }
                v
            })
            .collect();
        json!({"span": span, "iters": iters, "vectors": vectors})
    };
    if args.raw {
        return super::json::json_lines(|v: InRaw| {
            let span = golden::interp::Span { theta0: v.theta0, phi0: v.phi0, dtheta: v.dtheta, dphi: v.dphi, steps: v.steps };
            it.check_span(&span)?;
            Ok(answer(span, None))
        });
    }
    super::json::json_lines(|v: In| {
        let (pa, pb) = (it.to_polar(v.a).context("a")?, it.to_polar(v.b).context("b")?);
        let span = it.setup(pa, pb, v.steps)?;
        Ok(answer(span, Some((DVec3::from_array(v.a).normalize(), DVec3::from_array(v.b).normalize()))))
    })
}

#[derive(Args, Debug)]
pub struct ReportInterp {
    #[command(flatten)]
    pub interp: InterpArgs,
    /// The mesh (OBJ); vertex normals by area-weighted averaging (default: teapot.obj of agr's
    /// data folder).
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// Steps per edge span.
    #[arg(long, default_value_t = 16)]
    pub steps: u32,
    /// Width of a gamma bin, degrees.
    #[arg(long, default_value_t = 5.0)]
    pub bin: f64,
    /// The axes of the polar angles' poles to measure, comma-separated: view (the mesh's z),
    /// x, y. With more than one, a table per axis and a summary (json: an array).
    #[arg(value_parser = super::args::named::<PoleAxis>(), long, value_delimiter = ',', default_value = "view")]
    pub pole_axis: Vec<PoleAxis>,
    #[arg(long, value_enum, default_value = "md")]
    pub format: super::table::Format,
}

pub fn report(r: &ReportInterp) -> Result<ExitCode> {
    let (it, iters) = r.interp.interp()?;
    anyhow::ensure!(r.bin > 0.0 && r.bin <= 180.0, "invalid parameter `bin`: {} is not in (0, 180]", r.bin);
    let mesh_path = match &r.mesh {
        Some(p) => p.clone(),
        None => super::texture::data_file("teapot.obj", Some("mesh"))?,
    };
    let mesh = Mesh::load_obj(&mesh_path)?;
    let mut axes: Vec<PoleAxis> = Vec::new();
    for &a in &r.pole_axis {
        anyhow::ensure!(!axes.contains(&a), "invalid parameter `pole-axis`: `{a}` given twice");
        axes.push(a);
    }
    let reps = axes.iter().map(|&a| gamma_report(&it, &mesh, r.steps, iters, r.bin, a)).collect::<Result<Vec<_>, _>>()?;
    match r.format {
        super::table::Format::Json if reps.len() == 1 => println!("{}", serde_json::to_string_pretty(&reps[0])?),
        super::table::Format::Json => println!("{}", serde_json::to_string_pretty(&reps)?),
        super::table::Format::Csv => {
            println!("pole_axis,lo_deg,hi_deg,edges,fraction,cumulative,cordic_max_deg,cordic_mean_deg,polar_max_deg,nlerp_max_deg");
            for rep in &reps {
                for b in &rep.bins {
                    println!("{},{},{},{},{},{},{},{},{},{}", rep.pole_axis, b.lo_deg, b.hi_deg, b.edges, b.fraction, b.cumulative, b.cordic_max_deg, b.cordic_mean_deg, b.polar_max_deg, b.nlerp_max_deg);
                }
            }
        }
        _ => {
            for (k, rep) in reps.iter().enumerate() {
                if k > 0 {
                    println!();
                }
                println!(
                    "{}: {} edges ({} skipped), spans of {} steps, CORDIC at {} iterations, poles on the {} axis; {:.1}% of gamma below 30 degrees",
                    super::texture::shown(&mesh_path), rep.edges, rep.skipped, rep.steps, rep.iters, axis_label(rep.pole_axis), 100.0 * rep.below_30_deg
                );
                println!();
                println!("| gamma (deg) | edges | fraction | cumulative | CORDIC max dev (deg) | CORDIC mean dev | f64 polar max dev | nlerp max dev |");
                println!("|---|---|---|---|---|---|---|---|");
                for b in &rep.bins {
                    println!(
                        "| {:.0}-{:.0} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                        b.lo_deg, b.hi_deg, b.edges, b.fraction, b.cumulative, b.cordic_max_deg, b.cordic_mean_deg, b.polar_max_deg, b.nlerp_max_deg
                    );
                }
            }
            if reps.len() > 1 {
                println!();
                println!("| pole axis | edges | CORDIC max dev (deg) | CORDIC mean dev (deg) | f64 polar max dev (deg) |");
                println!("|---|---|---|---|---|");
                for rep in &reps {
                    let max = |f: fn(&golden::render::normal_angles::GammaBin) -> f64| rep.bins.iter().map(f).fold(0.0f64, f64::max);
                    let mean = rep.bins.iter().map(|b| b.cordic_mean_deg * b.edges as f64).sum::<f64>() / rep.edges.max(1) as f64;
                    println!("| {} | {} | {:.3} | {:.4} | {:.3} |", rep.pole_axis, rep.edges, max(|b| b.cordic_max_deg), mean, max(|b| b.polar_max_deg));
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn axis_label(a: PoleAxis) -> &'static str {
    match a {
        PoleAxis::View => "z (view)",
        PoleAxis::X => "x",
        PoleAxis::Y => "y",
    }
}
