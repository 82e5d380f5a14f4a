//! `agr render SCENE.toml --out DIR`: render a scene's frames through the golden renderer,
//! write a PNG per frame and `report.json` (per frame and object: the modes used, the
//! counters, and with `--reference` the PSNR against the full-quality reference render).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use golden::render::save_png;
use golden::renderer::{render_frame, sheet, RenderOptions};
use golden::scene::Scene;
use serde_json::json;

use super::args::{check_memory, parse_range, parse_size};
use super::table::progress;

#[derive(Args, Debug)]
pub struct Render {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Frames a..b (b exclusive; default all).
    #[arg(long, value_parser = parse_range)]
    pub frames: Option<(u32, u32)>,
    /// Also render the full-quality reference and report each frame's PSNR against it.
    #[arg(long)]
    pub reference: bool,
    /// With --reference: write sheets of the reference, the approximation and the amplified difference side by side.
    #[arg(long)]
    pub sheet: bool,
    /// Render adaptively: the perception controller picks each object's modes per frame;
    /// the full-quality reference is rendered too, and report.json gives per frame the modes,
    /// the energy against the reference (per unit and total) and the PSNR.
    #[arg(long, conflicts_with = "reference")]
    pub adaptive: bool,
    /// Amplification of the difference panel.
    #[arg(long, default_value_t = 8.0)]
    pub gain: f64,
    /// Also write what the frames send to the hardware units into DIR: the CORDIC's inputs
    /// per span step and the texture unit's beats, per configuration and mode, as golden-vector
    /// files, and trace.json (`agr report power --trace DIR` measures them).
    #[arg(long, value_name = "DIR")]
    pub trace: Option<PathBuf>,
    /// With --adaptive: the energy model's unit energies.
    #[command(flatten)]
    pub energy: super::args::EnergyArgs,
    /// With --adaptive: the controller's rules.
    #[command(flatten)]
    pub rules: super::args::RulesArg,
    /// Also record each frame's render time (`render_ms`) in report.json (left out by
    /// default, so that the same scene gives the same file).
    #[arg(long)]
    pub timings: bool,
    /// Refuse a render whose pixel buffers would need more than this (bytes, or with a
    /// suffix: 512M, 4G, 1.5GiB; default: the memory the system says is available). The bound
    /// per pixel is `golden::render::memory`'s (38 bytes for a still frame, 109 for a moving
    /// one with a sheet, plus 24 per light with spread lights).
    #[arg(long, value_parser = parse_size, value_name = "SIZE")]
    pub max_memory: Option<u64>,
}

/// Write a frame as PNG; an error names the file.
fn png(frame: &golden::render::Frame, path: &std::path::Path) -> Result<()> {
    save_png(frame, path).with_context(|| format!("writing {}", path.display()))
}

/// An object's modes as a sheet writes them: `phong CORDIC 8 it. trilinear`.
fn modes_text(shading: golden::scene::ShadingMode, cordic_iters: Option<u32>, filter: Option<golden::texture::Filter>) -> String {
    let name = |v: serde_json::Value| v.as_str().map(str::to_string).unwrap_or_default();
    let mut parts = vec![name(json!(shading))];
    if let Some(i) = cordic_iters {
        parts.push(format!("CORDIC {i} it."));
    }
    if let Some(f) = filter {
        parts.push(name(json!(f)));
    }
    parts.join(" ")
}

/// What the objects of a frame ran, for a sheet's label: each distinct shading, CORDIC
/// iterations and texture filter once (`phong, CORDIC 8 it., trilinear`).
fn modes_label(objects: &[golden::renderer::ObjectReport]) -> String {
    let mut seen: Vec<String> = Vec::new();
    for o in objects {
        let l = modes_text(o.shading, o.cordic_iters, o.filter);
        if !seen.contains(&l) {
            seen.push(l);
        }
    }
    if seen.is_empty() { "no objects".into() } else { seen.join(" / ") }
}

/// One object's decision as the adaptive sheet notes it: the modes it ran in, why (each
/// rule's observation and threshold), what was withheld, and the energy expected against the
/// energy measured.
fn decision_note(d: &golden::adaptive::ObjectDecision) -> String {
    let mut parts = vec![format!("{}: {}", d.name, modes_text(d.shading, d.cordic_iters, d.filter)), d.why.join("; ")];
    parts.extend(d.withheld.iter().map(|w| format!("withheld {w}")));
    match (d.expected_energy_pct, d.measured_energy_pct) {
        (Some(x), Some(m)) => parts.push(format!("energy expected {x:.1}%, measured {m:.1}% of full quality")),
        (None, Some(m)) => parts.push(format!("energy {m:.1}% of full quality")),
        _ => {}
    }
    parts.join(" | ")
}

fn psnr_label(psnr: f64) -> String {
    if psnr.is_finite() { format!("PSNR {psnr:.2} dB") } else { "identical".into() }
}

fn diff_label(gain: f64) -> String {
    format!("|difference| x{}", super::table::given(gain))
}

/// A frame's PSNR against its reference as the reports give it: a number, or null with
/// `identical_to_reference` true when the frames are equal (the PSNR is infinite).
fn psnr_fields(psnr: Option<f64>) -> (serde_json::Value, serde_json::Value) {
    match psnr {
        None => (json!(null), json!(null)),
        Some(p) if p.is_finite() => (json!(p), json!(false)),
        Some(_) => (json!(null), json!(true)),
    }
}


pub fn run(a: &Render) -> Result<ExitCode> {
    anyhow::ensure!(a.gain.is_finite() && a.gain > 0.0, "invalid parameter `gain`: {} must be a positive number", a.gain);
    let mut scene = Scene::load(&a.scene)?;
    anyhow::ensure!(a.adaptive || (a.energy.unit_energy.is_none() && a.energy.energy_model == super::args::EnergySource::Measured), "invalid parameter `energy-model` / `unit-energy`: the energy model runs with --adaptive only");
    let loaded = if a.adaptive { a.energy.apply(&mut scene)? } else { None };
    anyhow::ensure!(a.adaptive || a.rules.rules.is_none(), "invalid parameter `rules`: the controller's rules apply with --adaptive only");
    a.rules.apply(&mut scene)?;
    let total = scene.animation.frames;
    let (f0, f1) = a.frames.unwrap_or((0, total));
    anyhow::ensure!(f1 <= total, "invalid parameter `frames`: {f0}..{f1} goes past the scene's {total} frames");
    anyhow::ensure!(!a.sheet || a.reference || a.adaptive, "invalid parameter `sheet`: needs --reference or --adaptive");
    check_memory(&scene, &a.scene, a.sheet, a.adaptive, a.max_memory)?;
    crate::outdir::prepare_render_dir(&a.out)?;
    let bar = progress((f1 - f0) as u64, "frames");
    let mut frames = Vec::new();
    let mut times = Vec::new();
    // A frame's report (with its render time only under --timings) and its time for the
    // printed summary.
    let mut push = |mut f: serde_json::Value, ms: f64| {
        if a.timings {
            f["render_ms"] = json!(ms);
        }
        times.push(ms);
        frames.push(f);
    };
    let mut cache = golden::adaptive::LightCache::default();
    let mut recorder = crate::measure::trace::Recorder::default();
    let tracing = a.trace.is_some();
    let mut sources = super::args::SourcesUsed::default();
    for i in f0..f1 {
        if a.adaptive {
            let t = std::time::Instant::now();
            let r = golden::adaptive::render_adaptive_with(&scene, i, &mut cache, tracing);
            if tracing {
                recorder.add(&scene, &r.adaptive)?;
            }
            for (k, o) in r.adaptive.objects.iter().enumerate() {
                sources.add(&scene, k, o);
            }
            let ms = t.elapsed().as_secs_f64() * 1e3;
            png(&r.adaptive.frame, &a.out.join(format!("frame_{i:04}.png")))?;
            png(&r.reference.frame, &a.out.join(format!("reference_{i:04}.png")))?;
            let (ea, er, saved_vs_reference) = r.totals();
            // The controller's saving is against the scene's own modes; what those save
            // against full quality is the scene's choice, said apart.
            let (_, eo, saved) = r.controller_totals();
            // A saving within rounding of nothing prints as 0.0%, never -0.0%.
            let zero = |p: f64| if p.abs() < 0.05 { 0.0 } else { p };
            let own = zero(if er.total > 0.0 { 100.0 * (1.0 - eo / er.total) } else { 0.0 });
            let saved = zero(saved);
            if a.sheet {
                let approx = format!("adaptive: {}, {}, {saved:.1}% energy saved by the controller", modes_label(&r.adaptive.objects), psnr_label(r.psnr_db));
                let notes: Vec<String> = r.decisions.iter().map(decision_note).collect();
                let s = super::plot::labelled_sheet_with_notes(&sheet(&r.reference.frame, &r.adaptive.frame, a.gain), ["reference (full quality)", &approx, &diff_label(a.gain)], a.gain, &notes)?;
                png(&s, &a.out.join(format!("sheet_{i:04}.png")))?;
            }
            let objects: Vec<serde_json::Value> = r
                .decisions
                .iter()
                .zip(&r.adaptive.objects)
                .zip(r.energy.iter().zip(&r.energy_authored))
                .zip(&r.quality)
                .map(|(((d, o), ((e, re), eo)), q)| json!({"decision": d, "rendered": o, "energy": e, "energy_own_modes": eo, "energy_reference": re,
                    "saved_pct": if eo.total > 0.0 { 100.0 * (1.0 - e.total / eo.total) } else { 0.0 },
                    "own_modes_saved_pct": if re.total > 0.0 { 100.0 * (1.0 - eo.total / re.total) } else { 0.0 },
                    "quality": {"region": q.region, "psnr_db": q.psnr_db.is_finite().then_some(q.psnr_db), "visible_psnr_db": q.visible_psnr_db.is_finite().then_some(q.visible_psnr_db)}}))
                .collect();
            let lowest_visible = r.quality.iter().map(|q| q.visible_psnr_db).fold(f64::INFINITY, f64::min);
            let (psnr, identical) = psnr_fields(Some(r.psnr_db));
            let f = json!({
                "frame": i, "subframes": r.adaptive.subframes,
                "psnr_db": psnr, "identical_to_reference": identical, "ssim": r.ssim,
                "lowest_object_visible_psnr_db": lowest_visible.is_finite().then_some(lowest_visible),
                "energy": ea, "energy_own_modes": eo, "energy_reference": er, "saved_pct": saved, "own_modes_saved_pct": own, "saved_against_reference_pct": saved_vs_reference,
                "psnr_own_modes_db": r.psnr_authored_db.is_finite().then_some(r.psnr_authored_db), "objects": objects,
            });
            push(f, ms);
            bar.inc(1);
            continue;
        }
        let t = std::time::Instant::now();
        let mut r = render_frame(&scene, i, &RenderOptions { trace: tracing, ..Default::default() });
        // Only the rounded frame is kept while the reference is drawn (golden::render::memory).
        r.linear = Vec::new();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        if tracing {
            recorder.add(&scene, &r)?;
        }
        png(&r.frame, &a.out.join(format!("frame_{i:04}.png")))?;
        let mut psnr = None;
        if a.reference {
            let rr = render_frame(&scene, i, &RenderOptions { reference: true, ..Default::default() });
            png(&rr.frame, &a.out.join(format!("reference_{i:04}.png")))?;
            psnr = Some(r.frame.psnr(&rr.frame));
            if a.sheet {
                let approx = format!("{}, {}", modes_label(&r.objects), psnr_label(r.frame.psnr(&rr.frame)));
                let s = super::plot::labelled_sheet(&sheet(&rr.frame, &r.frame, a.gain), ["reference (full quality)", &approx, &diff_label(a.gain)], a.gain)?;
                png(&s, &a.out.join(format!("sheet_{i:04}.png")))?;
            }
        }
        let (psnr, identical) = psnr_fields(psnr);
        let f = json!({
            "frame": i,
            "subframes": r.subframes,
            "psnr_db": psnr,
            "identical_to_reference": identical,
            "objects": r.objects,
        });
        push(f, ms);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let report = json!({
        "scene": a.scene.display().to_string(),
        "viewport": [scene.camera.width, scene.camera.height],
        "pixels_per_degree": scene.viewing.pixels_per_degree(scene.camera.width),
        "fps": scene.animation.fps,
        "energy_model": if a.adaptive { json!({"unit_energies": loaded, "sources": sources.lines(), "other_units": "operation counts"}) } else { json!(null) },
        "frames": frames,
    });
    testbench::files::write_atomic(&a.out.join("report.json"), serde_json::to_string_pretty(&report)?.as_bytes())?;
    if let Some(dir) = &a.trace {
        let m = recorder.write(dir, &a.scene.display().to_string(), (f0, f1), a.adaptive)?;
        for e in &m.entries {
            eprintln!("agr: trace {}: {} {} ({}), {} vectors, {} results, from {}", e.file, e.core, e.config_hash, e.mode, e.vectors, e.results, e.objects.join(", "));
        }
        if m.entries.is_empty() {
            eprintln!("agr: trace: the frames sent nothing to a CORDIC or texture unit (no CORDIC-normal Phong object, no texture)");
        }
        eprintln!("agr: wrote {}", dir.join(crate::measure::trace::MANIFEST).display());
    }
    for (f, ms) in frames.iter().zip(&times) {
        if a.adaptive {
            let modes: Vec<String> = f["objects"]
                .as_array()
                .map(|v| {
                    v.iter()
                        .map(|o| {
                            let d = &o["decision"];
                            let mut m = format!("{} {}", d["name"].as_str().unwrap_or(""), d["shading"].as_str().unwrap_or(""));
                            if let Some(it) = d["cordic_iters"].as_u64() {
                                m.push_str(&format!(" cordic {it}"));
                            }
                            if let Some(fl) = d["filter"].as_str() {
                                m.push_str(&format!(" {fl}"));
                            }
                            m
                        })
                        .collect()
                })
                .unwrap_or_default();
            println!(
                "frame {}: {:.1}% energy saved by the controller (the scene's own modes: {:.1}% against full quality), {}; {}",
                f["frame"],
                f["saved_pct"].as_f64().unwrap_or(0.0),
                f["own_modes_saved_pct"].as_f64().unwrap_or(0.0),
                f["psnr_db"].as_f64().map(|p| format!("PSNR {p:.2} dB, SSIM {:.4}{}", f["ssim"].as_f64().unwrap_or(1.0), f["lowest_object_visible_psnr_db"].as_f64().map(|v| format!(", visible PSNR {v:.2} dB (lowest object)")).unwrap_or_default())).unwrap_or_else(|| "identical to the reference".into()),
                modes.join("; ")
            );
            continue;
        }
        println!(
            "frame {}: {} sub-frame(s), {ms:.0} ms{}",
            f["frame"],
            f["subframes"],
            match (f["psnr_db"].as_f64(), f["identical_to_reference"].as_bool()) {
                (Some(p), _) => format!(", PSNR {p:.2} dB"),
                (None, Some(true)) => ", identical to the reference".to_string(),
                _ => String::new(),
            }
        );
    }
    println!("wrote {} frame(s) and report.json to {}", f1 - f0, a.out.display());
    Ok(ExitCode::SUCCESS)
}
