//! `agr hvp csf` (the spatio-velocity contrast sensitivity) and `agr hvp decide` (the modes the
//! controller's rules pick for a speed, a distance and a texture detail), and `agr report
//! savings SCENE` (an adaptive run summarized like the paper's Tables 1 and 4).

use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand};
use golden::hvp::{csf, degrees_per_second, CsfParams, Force, Observation, Overrides, Rules};
use golden::scene::Viewing;
use serde_json::json;

use super::table::{given, num, Format, Table};

#[derive(Subcommand, Debug)]
pub enum HvpCmd {
    /// Contrast sensitivity at a spatial frequency and a retinal velocity.
    Csf {
        /// Spatial frequency, cycles per degree.
        #[arg(long)]
        rho: f64,
        /// Retinal velocity, degrees per second.
        #[arg(long)]
        velocity: f64,
        #[command(flatten)]
        format: super::table::FormatArg,
    },
    /// The modes the rules pick for an object.
    Decide(Decide),
    /// Measure the controller's control maps on rendered frames: per object, distance and
    /// screen speed, the cheapest mode whose PSNR / SSIM against the full-quality reference
    /// meets a target; written as a rules file (`--rules` of render and report savings).
    Calibrate(super::calibrate::Calibrate),
}

#[derive(Args, Debug)]
pub struct Decide {
    /// Screen speed, pixels per frame.
    #[arg(long)]
    pub speed: f64,
    /// Distance from the camera, world units.
    #[arg(long)]
    pub distance: f64,
    /// Texture detail on screen, cycles per degree (omit for an untextured object).
    #[arg(long)]
    pub rho: Option<f64>,
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// Pixels per degree of visual angle (default: 640 pixels on 0.4 m seen from 0.6 m).
    #[arg(long)]
    pub ppd: Option<f64>,
    #[arg(long, value_parser = parse_force, value_name = "RULE=MODE", help = force_help())]
    pub force: Vec<(String, Force)>,
    #[command(flatten)]
    pub format: super::table::FormatArg,
}

/// The help of `--force`, naming the rules and the modes from their types.
fn force_help() -> String {
    format!("Force a rule (repeatable, e.g. --force gouraud=off) [rules: {}] [modes: {}]", Overrides::names().join(", "), <Force as golden::StrEnum>::NAMES.join(", "))
}

fn parse_force(s: &str) -> Result<(String, Force), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("`{s}` is not RULE=MODE"))?;
    if !Overrides::names().contains(&k) {
        return Err(format!("`{k}` is not one of {}", Overrides::names().join(", ")));
    }
    Ok((k.to_string(), v.parse()?))
}

pub fn run(cmd: &HvpCmd) -> Result<ExitCode> {
    match cmd {
        HvpCmd::Calibrate(c) => return super::calibrate::run(c),
        HvpCmd::Csf { rho, velocity, format } => {
            anyhow::ensure!(rho.is_finite() && *rho >= 0.0, "invalid parameter `rho`: {rho} must be a non-negative frequency");
            anyhow::ensure!(velocity.is_finite(), "invalid parameter `velocity`: {velocity} is not a number");
            let p = CsfParams::default();
            let s = csf(*rho, *velocity, &p);
            let retinal = velocity.abs().max(p.drift);
            match format.get() {
                Format::Json => println!("{}", json!({"rho_cpd": rho, "velocity_deg_s": velocity, "retinal_velocity_deg_s": retinal, "csf": s})),
                Format::Csv => {
                    let mut t = Table::new(&["rho_cpd", "velocity_deg_s", "retinal_velocity_deg_s", "csf"]);
                    t.push(vec![rho.to_string(), velocity.to_string(), retinal.to_string(), s.to_string()]);
                    print!("{}", t.csv());
                }
                Format::Md => println!("CSF({} cpd, {} deg/s) = {}", given(*rho), given(*velocity), num(s, 4)),
            }
        }
        HvpCmd::Decide(d) => {
            anyhow::ensure!(d.speed >= 0.0 && d.distance > 0.0 && d.fps > 0.0, "invalid parameter: speed >= 0, distance > 0 and fps > 0");
            let ppd = d.ppd.unwrap_or_else(|| Viewing::default().pixels_per_degree(640));
            let rules = Rules::default();
            let obs = Observation { speed_px: d.speed, distance: d.distance, velocity_deg_s: degrees_per_second(d.speed, d.fps, ppd), rho_cpd: d.rho };
            let mut f = Overrides::default();
            for (k, v) in &d.force {
                for (name, slot) in f.by_name() {
                    if name == k {
                        *slot = *v;
                    }
                }
            }
            let dec = rules.decide(&obs, &f);
            let sens = d.rho.map(|r| csf(r, obs.velocity_deg_s, &rules.csf));
            match d.format.get() {
                Format::Json => println!("{}", json!({"observation": obs, "csf": sens, "decision": dec})),
                Format::Csv => {
                    let v = serde_json::to_value(&dec)?;
                    let mut cols = vec!["speed_px".to_string(), "distance".into(), "velocity_deg_s".into(), "rho_cpd".into(), "csf".into()];
                    let mut row = vec![obs.speed_px.to_string(), obs.distance.to_string(), obs.velocity_deg_s.to_string(), obs.rho_cpd.map(|r| r.to_string()).unwrap_or_default(), sens.map(|s| s.to_string()).unwrap_or_default()];
                    for (k, x) in v.as_object().into_iter().flatten().filter(|(_, x)| !x.is_object() && !x.is_array()) {
                        cols.push(k.clone());
                        row.push(x.as_str().map(str::to_string).unwrap_or_else(|| x.to_string()));
                    }
                    let c: Vec<&str> = cols.iter().map(|s| s.as_str()).collect();
                    let mut t = Table::new(&c);
                    t.push(row);
                    print!("{}", t.csv());
                }
                Format::Md => {
                    println!("{} px/frame at {} fps = {} deg/s (at {:.2} px/deg), distance {}", num(d.speed, 2), given(d.fps), num(obs.velocity_deg_s, 2), ppd, given(d.distance));
                    if let Some(s) = sens {
                        println!("texture: CSF = {} ({} the bilinear threshold {})", num(s, 2), if s < rules.bilinear_below_csf { "below" } else { "at or above" }, rules.bilinear_below_csf);
                    }
                    println!(
                        "shading: {}{}; CORDIC iterations: {}; texture filter: {}",
                        if dec.gouraud { "gouraud" } else { "phong" },
                        if !dec.gouraud && dec.fast_phong { " (fast phong)" } else { "" },
                        dec.cordic_iters,
                        if d.rho.is_none() { "-" } else if dec.bilinear { "bilinear (DVS)" } else { "trilinear" }
                    );
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

