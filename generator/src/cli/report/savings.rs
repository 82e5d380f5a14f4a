//! `agr report savings SCENE`: an adaptive run summarized like the paper's Tables 1 and 4.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use golden::scene::Scene;
use serde_json::json;

use crate::cli::args::{EnergyArgs, SourcesUsed};
use crate::cli::table::{progress, Format, Table};

/// `agr report savings`.
#[derive(Args, Debug)]
pub struct ReportSavings {
    pub scene: PathBuf,
    #[command(flatten)]
    pub energy: EnergyArgs,
    #[command(flatten)]
    pub rules: crate::cli::args::RulesArg,
    /// Frames a..b (default all).
    #[arg(long, value_parser = crate::cli::args::parse_range)]
    pub frames: Option<(u32, u32)>,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

/// One object's figures over the frames of a savings report.
#[derive(Clone, Debug, Default)]
struct ObjectTotals {
    /// Sum of its distances from the viewer.
    distance: f64,
    pixels: u64,
    /// Triangles drawn (not culled).
    triangles: u64,
    energy: f64,
    /// In the scene's own modes: what the controller's saving is against.
    energy_authored: f64,
    /// At full quality: what the scene's own modes are weighed against.
    energy_reference: f64,
    /// Texture samples the controller converted: the reference's trilinear samples of the
    /// frames in which it put a unit the scene filters trilinearly into its bilinear (DVS) mode.
    converted: u64,
    /// The adaptive run's bilinear samples in the DVS mode, and at the full supply (a
    /// trilinear unit's magnified samples, which are bilinear in either mode).
    bilinear_dvs: u64,
    bilinear_full: u64,
    trilinear: u64,
    reference_bilinear: u64,
    reference_trilinear: u64,
    /// Over the frames whose decision a calibrated map gave an expected energy: the sums of
    /// that expected figure and of the measured one (% of full quality), and the frame count.
    expected_pct: f64,
    measured_pct: f64,
    expected_frames: u32,
}

impl ObjectTotals {
    #[allow(clippy::too_many_arguments)]
    fn add(&mut self, d: &golden::adaptive::ObjectDecision, ao: &golden::renderer::ObjectReport, ro: &golden::renderer::ObjectReport, ea: &golden::hvp::Energy, eo: &golden::hvp::Energy, er: &golden::hvp::Energy, authored: Option<golden::texture::Filter>) {
        use golden::texture::Filter;
        let (af, rf) = (&ao.counters.filter, &ro.counters.filter);
        self.distance += d.observation.distance;
        if let (Some(x), Some(m)) = (d.expected_energy_pct, d.measured_energy_pct) {
            self.expected_pct += x;
            self.measured_pct += m;
            self.expected_frames += 1;
        }
        self.pixels += ao.counters.pixels_shaded;
        self.triangles += ao.counters.triangles - ao.counters.culled;
        self.energy += ea.total;
        self.energy_authored += eo.total;
        self.energy_reference += er.total;
        let dvs = ao.filter == Some(Filter::Bilinear);
        if dvs {
            self.bilinear_dvs += af.bilinear_samples;
        } else {
            self.bilinear_full += af.bilinear_samples;
        }
        if dvs && authored == Some(Filter::Trilinear) {
            // What the reference filtered trilinearly there (its magnified samples are bilinear
            // in either mode).
            self.converted += rf.trilinear_samples;
        }
        self.trilinear += af.trilinear_samples;
        self.reference_bilinear += rf.bilinear_samples;
        self.reference_trilinear += rf.trilinear_samples;
    }

    /// The mean expected and measured energy (% of full quality) over the frames a map gave
    /// an expectation for.
    fn expected_and_measured(&self) -> Option<(f64, f64)> {
        (self.expected_frames > 0).then(|| (self.expected_pct / self.expected_frames as f64, self.measured_pct / self.expected_frames as f64))
    }

    fn pixels_per_triangle(&self) -> f64 {
        if self.triangles > 0 { self.pixels as f64 / self.triangles as f64 } else { 0.0 }
    }
}

pub fn savings(a: &ReportSavings) -> Result<ExitCode> {
    let mut scene = Scene::load(&a.scene)?;
    let loaded = a.energy.apply(&mut scene)?;
    a.rules.apply(&mut scene)?;
    crate::cli::args::check_memory(&scene, &a.scene, false, true, None)?;
    let (f0, f1) = a.frames.unwrap_or((0, scene.animation.frames));
    anyhow::ensure!(f1 <= scene.animation.frames, "invalid parameter `frames`: past the scene's {} frames", scene.animation.frames);
    let bar = progress((f1 - f0) as u64, "adaptive frames");
    let mut sources = SourcesUsed::default();
    let n = scene.objects.len();
    let mut acc = vec![ObjectTotals::default(); n];
    // PSNR against the frame in the scene's own modes, and the changes the cost guard withheld.
    let mut psnr_own = Vec::new();
    let mut withheld = std::collections::BTreeSet::new();
    let mut psnr = Vec::new();
    let mut ssim = Vec::new();
    let mut cache = golden::adaptive::LightCache::default();
    for i in f0..f1 {
        let r = golden::adaptive::render_adaptive_cached(&scene, i, &mut cache);
        psnr.push(r.psnr_db);
        ssim.push(r.ssim);
        psnr_own.push(r.psnr_authored_db);
        for k in 0..n {
            let (d, ao, ro, (ea, er)) = (&r.decisions[k], &r.adaptive.objects[k], &r.reference.objects[k], &r.energy[k]);
            sources.add(&scene, k, ao);
            let authored = scene.objects[k].material.texture.as_ref().map(|t| t.1.filter);
            acc[k].add(d, ao, ro, ea, &r.energy_authored[k], er, authored);
            for w in &d.withheld {
                withheld.insert(format!("{}: {w}", d.name));
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let frames = (f1 - f0) as f64;
    let pct = |a: f64, r: f64| if r > 0.0 { let p = 100.0 * (1.0 - a / r); if p.abs() < 0.05 { 0.0 } else { p } } else { 0.0 };
    let (ta, tr): (f64, f64) = acc.iter().fold((0.0, 0.0), |s, e| (s.0 + e.energy, s.1 + e.energy_reference));
    let to: f64 = acc.iter().map(|e| e.energy_authored).sum();
    let own_finite: Vec<f64> = psnr_own.iter().copied().filter(|p| p.is_finite()).collect();
    let mean_psnr_own = (!own_finite.is_empty()).then(|| own_finite.iter().sum::<f64>() / own_finite.len() as f64);
    // PSNR of frames equal to their reference is infinite: JSON null beside
    // `identical_to_reference`, and left out of the mean (which is null when every frame is).
    let finite: Vec<f64> = psnr.iter().copied().filter(|p| p.is_finite()).collect();
    let mean_psnr = (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
    let identical: Vec<bool> = psnr.iter().map(|p| !p.is_finite()).collect();
    let min_ssim = ssim.iter().copied().fold(1.0f64, f64::min);
    let min_psnr = finite.iter().copied().reduce(f64::min);
    let psnr_json: Vec<Option<f64>> = psnr.iter().map(|p| p.is_finite().then_some(*p)).collect();
    // Table 4: the texture samples the controller converted from trilinear to bilinear (only
    // those: a magnified sample is bilinear in either mode), and the DVS power model, in which
    // only the samples of a unit in its bilinear (DVS) mode run at the lower supply.
    let sum = |f: fn(&ObjectTotals) -> u64| acc.iter().map(f).sum::<u64>();
    let (converted, bi_dvs, bi_full, tri) = (sum(|e| e.converted), sum(|e| e.bilinear_dvs), sum(|e| e.bilinear_full), sum(|e| e.trilinear));
    let (ref_bi, ref_tri) = (sum(|e| e.reference_bilinear), sum(|e| e.reference_trilinear));
    let conv = if ref_tri > 0 { 100.0 * converted as f64 / ref_tri as f64 } else { 0.0 };
    let table4 = |nb_dvs: f64, nb: f64, nt: f64, s: f64| nb_dvs * 3.91e-5 * s + nb * 3.91e-5 + nt * 8.22e-5;
    let dvs = scene.energy.dvs_factor;
    let p_ref = table4(0.0, ref_bi as f64, ref_tri as f64, 1.0);
    let p_ad = table4(bi_dvs as f64, bi_full as f64, tri as f64, dvs);
    let bi = bi_dvs + bi_full;
    match a.format {
        Format::Json => {
            let objs: Vec<_> = scene.objects.iter().zip(&acc).map(|(o, e)| json!({
                "name": o.name, "mean_distance": e.distance / frames, "pixels_per_triangle": e.pixels_per_triangle(),
                "energy": e.energy, "energy_own_modes": e.energy_authored, "energy_reference": e.energy_reference,
                "saved_pct": pct(e.energy, e.energy_authored), "own_modes_saved_pct": pct(e.energy_authored, e.energy_reference), "saved_against_reference_pct": pct(e.energy, e.energy_reference),
                "converted_samples": e.converted, "bilinear_dvs_samples": e.bilinear_dvs, "bilinear_full_supply_samples": e.bilinear_full, "trilinear_samples": e.trilinear,
                "reference_bilinear_samples": e.reference_bilinear, "reference_trilinear_samples": e.reference_trilinear,
                "expected_energy_pct": e.expected_and_measured().map(|x| x.0), "measured_energy_pct": e.expected_and_measured().map(|x| x.1), "frames_with_expected_energy": e.expected_frames,
            })).collect();
            println!("{}", serde_json::to_string_pretty(&json!({
                "scene": a.scene.display().to_string(), "frames": [f0, f1], "objects": objs,
                "energy": ta, "energy_own_modes": to, "energy_reference": tr,
                "saved_pct": pct(ta, to), "own_modes_saved_pct": pct(to, tr), "saved_against_reference_pct": pct(ta, tr),
                "psnr_own_modes_db": psnr_own.iter().map(|p| p.is_finite().then_some(*p)).collect::<Vec<_>>(), "mean_psnr_own_modes_db": mean_psnr_own,
                "withheld": withheld.iter().collect::<Vec<_>>(), "psnr_db": psnr_json, "identical_to_reference": identical, "mean_psnr_db": mean_psnr,
                "ssim": ssim, "min_ssim": min_ssim, "min_psnr_db": min_psnr,
                "energy_model": {"unit_energies": loaded, "sources": sources.lines(), "other_units": "operation counts"},
                "texture": {"conversion_pct": conv, "converted": converted, "bilinear": bi, "bilinear_dvs": bi_dvs, "trilinear": tri, "reference_bilinear": ref_bi, "reference_trilinear": ref_tri,
                            "table_4_model_mw": {"reference": p_ref, "adaptive": p_ad, "saved_pct": pct(p_ad, p_ref)}},
            }))?);
        }
        f => {
            // Texture columns only for a scene that samples textures.
            let textured = acc.iter().any(|e| e.bilinear_dvs + e.bilinear_full + e.trilinear + e.reference_bilinear + e.reference_trilinear > 0);
            let mut csv_head = vec!["object", "mean_distance", "pixels_per_triangle", "energy", "energy_own_modes", "energy_reference", "energy_saved_pct", "own_modes_saved_pct"];
            if textured {
                csv_head.extend(["converted_samples", "bilinear_dvs_samples", "bilinear_full_supply_samples", "trilinear_samples", "reference_bilinear_samples", "reference_trilinear_samples"]);
            }
            // Expected against measured energy only where a calibrated map gave an expectation.
            let expecting = acc.iter().any(|e| e.expected_frames > 0);
            if expecting {
                csv_head.extend(["expected_energy_pct", "measured_energy_pct"]);
            }
            let mut md_head = vec!["object", "mean distance", "pixels / triangle", "energy saved by the controller", "own modes against full quality"];
            if expecting {
                md_head.push("energy expected / measured (% of full quality, calibrated frames)");
            }
            let mut t1 = Table::with_csv(&md_head, &csv_head);
            for (o, e) in scene.objects.iter().zip(&acc) {
                let (d, ppt, saved) = (format!("{:.1}", e.distance / frames), format!("{:.1}", e.pixels_per_triangle()), format!("{:.1}", pct(e.energy, e.energy_authored)));
                let own = format!("{:.1}", pct(e.energy_authored, e.energy_reference));
                let mut csv_row = vec![o.name.clone(), d.clone(), ppt.clone(), format!("{}", e.energy), format!("{}", e.energy_authored), format!("{}", e.energy_reference), saved.clone(), own.clone()];
                if textured {
                    csv_row.extend([e.converted, e.bilinear_dvs, e.bilinear_full, e.trilinear, e.reference_bilinear, e.reference_trilinear].map(|n| n.to_string()));
                }
                let mut md_row = vec![o.name.clone(), d, ppt, format!("{saved}%"), format!("{own}% saved")];
                if expecting {
                    let em = e.expected_and_measured();
                    csv_row.extend([em.map(|x| x.0.to_string()).unwrap_or_default(), em.map(|x| x.1.to_string()).unwrap_or_default()]);
                    md_row.push(em.map(|(x, m)| format!("{x:.1}% / {m:.1}% ({} frames)", e.expected_frames)).unwrap_or_else(|| "-".into()));
                }
                t1.push2(md_row, csv_row);
            }
            let mut t4 = Table::new(&["run", "converted", "bilinear samples (in DVS mode)", "trilinear samples", "power (Table 4 model, mW)", "saving"]);
            t4.push(vec!["reference".into(), "0".into(), format!("{ref_bi} (0)"), ref_tri.to_string(), format!("{p_ref:.2}"), "0%".into()]);
            t4.push(vec!["adaptive".into(), format!("{conv:.1}%"), format!("{bi} ({bi_dvs})"), tri.to_string(), format!("{p_ad:.2}"), format!("{:.1}%", pct(p_ad, p_ref))]);
            if f == Format::Csv {
                // One table: the per-object figures (the texture totals are their sums).
                print!("{}", t1.csv());
            } else {
                let quality = match mean_psnr {
                    Some(p) if identical.iter().any(|&i| i) => format!("mean PSNR {p:.2} dB, lowest {:.2} dB ({} frame(s) identical to the reference), lowest SSIM {min_ssim:.4}", min_psnr.unwrap_or(p), identical.iter().filter(|&&i| i).count()),
                    Some(p) => format!("mean PSNR {p:.2} dB, lowest {:.2} dB, lowest SSIM {min_ssim:.4}", min_psnr.unwrap_or(p)),
                    None => "every frame identical to the reference".to_string(),
                };
                let own_quality = match mean_psnr_own {
                    Some(p) => format!("mean PSNR {p:.2} dB against the frames in the scene's own modes"),
                    None => "every frame identical to the one in the scene's own modes".to_string(),
                };
                println!(
                    "Adaptive rendering of {} ({} frames): the controller saved {:.1}% of the energy of the scene's own modes ({own_quality}); the scene's own modes save {:.1}% against full quality; in all {:.1}% of the full-quality energy saved, {quality}\n",
                    a.scene.display(),
                    f1 - f0,
                    pct(ta, to),
                    pct(to, tr),
                    pct(ta, tr)
                );
                if !withheld.is_empty() {
                    println!("Changes withheld because they would cost more:");
                    for w in &withheld {
                        println!("- {w}");
                    }
                    println!();
                }
                println!("Energy model: {}", loaded.as_deref().unwrap_or("operation counts only (--energy-model ops)"));
                for l in sources.lines() {
                    println!("- {l}");
                }
                let u = &scene.energy.units;
                println!("- DDA, lighting, specular: operation counts (adder {}, multiplier {}, divider {})\n", u.add, u.mul, u.div);
                println!("Per object (like Table 1):\n");
                print!("{}", t1.md());
                if textured {
                    println!("\nTexture filtering (like Table 4; P = N_bi a s + N_tri b with a = 3.91e-5 mW, b = 8.22e-5 mW, s = {dvs:.2} in DVS mode, the paper's fit):\n");
                    print!("{}", t4.md());
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
