//! The command line: `agr eval cordic`, `agr cordic info`, `agr vectors cordic`.

mod common;

use common::{root, run, scratch};
use golden::cordic::{Cordic, Preset};

#[test]
fn width_only_prints_what_was_derived_and_info_reports_rom_and_bounds() {
    let o = run(&["cordic", "info", "--width", "12", "--json"], None);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("derived iterations"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = v["config"]["iterations"].as_u64().unwrap();
    let last = v["modes"].as_array().unwrap().last().unwrap();
    assert_eq!(last["iters"].as_u64().unwrap(), n);
    assert!(last["bound"]["faithful"].as_bool().unwrap());
    let o = run(&["cordic", "info", "--preset", "paper"], None);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("2048 entries x 6 words"), "{text}");
    let o = run(&["cordic", "info", "--width", "3"], None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("width"));
}

#[test]
fn vectors_file_holds_hard_cases_then_seeded_random_vectors() {
    let d = scratch("vectors");
    let p1 = d.join("a.hex");
    let p2 = d.join("b.hex");
    for p in [&p1, &p2] {
        let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "500", "--seed", "9", "--out", p.to_str().unwrap()], None);
        assert!(o.status.success());
    }
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap(), "same seed, same file");
    let core = Cordic::preset(Preset::Paper);
    let f = testbench::vectors::VectorFile::read(&p1, &testbench::vectors::cordic::signed(&core)).unwrap();
    let hard = golden::cordic::cases::hard_cases(&core).len();
    assert_eq!(f.vectors.len(), hard + 500);
    assert_eq!(f.config_hash, core.config().hash());
    // {theta, phi, iters, err, x, y, z}: the paper preset folds, so each vector carries its flag.
    use golden::cordic::AnglePorts;
    let mut flagged = 0;
    for v in &f.vectors {
        assert_eq!(v[3] == 1, core.range_input(v[0], v[1]).2, "{v:?}");
        flagged += v[3];
        assert_eq!(core.emulate(v[0], v[1], v[2] as u32).to_vec(), v[4..].to_vec());
    }
    assert!(flagged > 0, "no out-of-range elevation among the vectors");
    let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "500", "--shard", "3/2", "--out", p1.to_str().unwrap()], None);
    assert!(!o.status.success());
    // A count past what a file holds is an error naming it (it aborted on the allocation),
    // and nothing is written.
    let huge = d.join("huge.hex");
    let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "100000000000", "--out", huge.to_str().unwrap()], None);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("`count`") && err.contains("--shard") && !err.contains("panicked") && !err.contains("memory allocation"), "{err}");
    assert!(!huge.exists());
    // `--out -` streams the file to standard output (the note goes to stderr).
    let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "5", "--out", "-"], None);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.starts_with("// agr golden vectors") && !text.contains("wrote"), "{text}");
    // A link is followed: the link stays, its target gets the vectors (the same file the
    // stream gives).
    let link = d.join("link.hex");
    std::os::unix::fs::symlink(&p1, &link).unwrap();
    assert!(run(&["vectors", "cordic", "--preset", "paper", "--count", "5", "--out", link.to_str().unwrap()], None).status.success());
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read_to_string(&p1).unwrap(), text);
}

#[test]
fn report_texture_json_counts_add_up_on_every_texture() {
    let o = run(&["report", "texture", "--width", "160", "--height", "120", "--k", "0,0.05,0.2", "--msbs", "8,4", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let sources = v.as_array().unwrap();
    let pngs = std::fs::read_dir(root().join("data")).unwrap().filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "png")).count();
    assert_eq!(sources.len(), pngs, "every texture in data/");
    for s in sources {
        let k = s["weight_threshold"].as_array().unwrap();
        let mut last = -1.0;
        for r in k {
            let (t, p, sk, a) = (r["macs_total"].as_u64().unwrap(), r["macs_performed"].as_u64().unwrap(), r["macs_skipped"].as_u64().unwrap(), r["macs_to_add"].as_u64().unwrap());
            assert_eq!(t, p + sk + a);
            assert_eq!(a, 0, "the k sweep does not merge");
            assert!(r["skipped_pct"].as_f64().unwrap() >= last);
            last = r["skipped_pct"].as_f64().unwrap();
        }
        let n = s["merge_msbs"].as_array().unwrap();
        assert_eq!(n[0]["error"]["max"], 0, "N = 8 is exact");
        assert!(n[1]["to_add_pct"].as_f64().unwrap() >= n[0]["to_add_pct"].as_f64().unwrap());
    }
    let o = run(&["report", "texture", "--random-fractions", "100000", "--k", "0.1", "--msbs", "8"], None);
    let md = String::from_utf8_lossy(&o.stdout);
    let row = md.lines().find(|l| l.starts_with("| 0.100 (6554) |")).unwrap_or_else(|| panic!("{md}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let measured: f64 = cells[2].trim_end_matches('%').parse().unwrap();
    assert!((measured - 33.0).abs() < 0.6, "P(W < 0.1) = 0.1 (1 - ln 0.1) = 33.0%: {row}");
    assert_eq!(cells[3], "33.0%");
}

#[test]
fn generate_texture_names_bad_parameters() {
    let d = scratch("gen-tex-bad");
    for (args, param) in [
        (vec!["--texel-bits", "17"], "`texel-bits`"),
        (vec!["--frac-bits", "0"], "`frac-bits`"),
        (vec!["--k", "1.5"], "`k`"),
        (vec!["--msbs", "9"], "`msbs`"),
        (vec!["--tag-bits", "0"], "`tag-bits`"),
        (vec!["--name", "9bad"], "`name`"),
        // Reserved words of Verilog-2005 and of SystemVerilog (as Verilator reads the files).
        (vec!["--name", "module"], "reserved word"),
        (vec!["--name", "wire"], "reserved word"),
        (vec!["--name", "logic"], "reserved word"),
    ] {
        let out = d.join("pkg");
        let mut all = vec!["generate", "texture", "--out", out.to_str().unwrap()];
        all.extend(args.iter());
        let o = run(&all, None);
        assert!(!o.status.success(), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(param), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!out.exists(), "no half-written package");
    }
}

#[test]
fn render_writes_every_example_scene_and_its_report() {
    let scenes: Vec<std::path::PathBuf> = std::fs::read_dir(root().join("scenes")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    assert!(scenes.len() >= 6);
    for s in &scenes {
        let out = scratch(&format!("render-{}", s.file_stem().unwrap().to_string_lossy()));
        let o = run(&["render", s.to_str().unwrap(), "--out", out.to_str().unwrap(), "--frames", "0..1", "--reference", "--sheet"], None);
        assert!(o.status.success(), "{}: {}", s.display(), String::from_utf8_lossy(&o.stderr));
        let report: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
        let f = &report["frames"][0];
        // A number, or null with identical_to_reference (the PSNR of equal frames is infinite).
        assert!(f["psnr_db"].as_f64().is_some() != (f["identical_to_reference"] == true), "{s:?}: {f}");
        assert!(f.get("render_ms").is_none(), "timings only with --timings");
        for obj in f["objects"].as_array().unwrap() {
            assert!(obj["counters"]["pixels_shaded"].as_u64().unwrap() > 0, "{}: {} drew nothing", s.display(), obj["name"]);
        }
        for name in ["frame_0000.png", "reference_0000.png"] {
            let img = image::open(out.join(name)).unwrap();
            assert_eq!(img.height(), 480);
        }
        // The sheet: the three panels unchanged between a label strip and the difference's
        // colour scale; the labels and the scale are drawn (dark pixels on the white strips).
        let frame = image::open(out.join("frame_0000.png")).unwrap().to_rgb8();
        let sheet = image::open(out.join("sheet_0000.png")).unwrap().to_rgb8();
        let (w, top) = (frame.width(), generator::cli::SHEET_LABEL_PX);
        assert_eq!((sheet.width(), sheet.height()), (3 * w, 480 + top + generator::cli::SHEET_SCALE_PX), "{s:?}");
        assert!((0..frame.height()).step_by(7).all(|y| (0..w).step_by(5).all(|x| sheet.get_pixel(w + x, y + top) == frame.get_pixel(x, y))), "{s:?}: the approximation panel is not the frame");
        let dark = |x0: u32, x1: u32, y0: u32, y1: u32| (y0..y1).flat_map(|y| (x0..x1).map(move |x| (x, y))).filter(|&(x, y)| sheet.get_pixel(x, y)[0] < 100).count();
        for k in 0..3 {
            assert!(dark(k * w, k * w + w / 2, 0, top) > 20, "{s:?}: panel {k} has no label");
        }
        assert!(dark(2 * w, 3 * w, 480 + top, sheet.height()) > 100, "{s:?}: no colour scale");
    }
    // Bad input: the error names the file, line and key.
    let d = scratch("render-bad");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = \"wide\"\nviewport = [64, 48]\n").unwrap();
    let o = run(&["render", bad.to_str().unwrap(), "--out", d.join("out").to_str().unwrap()], None);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:4: `camera.fov`"), "{err}");
}

#[test]
fn hvp_commands_and_the_savings_report() {
    let o = run(&["hvp", "csf", "--rho", "1", "--velocity", "10", "--json"], None);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["csf"].as_f64().unwrap() - 97.1).abs() < 0.05, "NOTES.md: CSF(1, 10) = 97.1: {v}");
    let o = run(&["hvp", "decide", "--speed", "0", "--distance", "5", "--rho", "8", "--json"], None);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["decision"], serde_json::json!({"gouraud": false, "fast_phong": false, "cordic_iters": 10, "bilinear": false}));
    let o = run(&["hvp", "decide", "--speed", "35", "--distance", "60", "--rho", "8", "--force", "gouraud=off", "--json"], None);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["decision"], serde_json::json!({"gouraud": false, "fast_phong": true, "cordic_iters": 6, "bilinear": true}));
    let o = run(&["hvp", "decide", "--speed", "1", "--distance", "5", "--force", "phong=off"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("phong"));
    let o = run(&["report", "savings", root().join("scenes/teapot_adaptive.toml").to_str().unwrap(), "--frames", "0..1", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let objs = v["objects"].as_array().unwrap();
    assert!(objs[0]["saved_pct"].as_f64().unwrap().abs() < 0.1 && objs[1]["saved_pct"].as_f64().unwrap() > 50.0, "{v}");
    assert!(v["texture"]["conversion_pct"].as_f64().unwrap() > 0.0);
    let d = scratch("render-adaptive");
    let o = run(&["render", root().join("scenes/teapot_adaptive.toml").to_str().unwrap(), "--adaptive", "--frames", "0..1", "--out", d.to_str().unwrap()], None);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("energy saved by the controller (the scene's own modes: ") && out.contains("far-fast gouraud"), "{out}");
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(d.join("report.json")).unwrap()).unwrap();
    assert!(report["frames"][0]["saved_pct"].as_f64().unwrap() > 5.0);
}

#[test]
fn printing_into_a_closed_pipe_ends_quietly() {
    use std::io::Write;
    use std::process::Stdio;
    // `agr eval cordic < lines | head -1` and `agr cordic info | head -1`: the reader goes
    // away; agr ends without a panic and without an error message, as other Unix tools do.
    for (args, input) in [(vec!["eval", "cordic", "--preset", "paper"], "{\"theta\": 0.3, \"phi\": -0.2}\n".repeat(50_000)), (vec!["cordic", "info", "--preset", "paper"], String::new())] {
        let mut child = common::agr().args(&args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let _ = child.stdin.take().unwrap().write_all(input.as_bytes());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.is_empty() && o.status.code() != Some(101), "{args:?}: {:?}: {err}", o.status);
    }
}

#[test]
fn the_same_render_gives_the_same_report_and_psnr_is_reported_one_way() {
    let scene = root().join("scenes/teapot_lights_spread.toml");
    let (a, b) = (scratch("render-det-a"), scratch("render-det-b"));
    for out in [&a, &b] {
        let o = run(&["render", scene.to_str().unwrap(), "--adaptive", "--frames", "0..4", "--out", out.to_str().unwrap()], None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let ra = std::fs::read(a.join("report.json")).unwrap();
    assert_eq!(ra, std::fs::read(b.join("report.json")).unwrap(), "report.json is deterministic");
    let v: serde_json::Value = serde_json::from_slice(&ra).unwrap();
    let v0 = v.clone();
    // From frame 3 on every light's latest contribution is in: equal to its reference.
    let f3 = &v["frames"][3];
    assert_eq!((f3["psnr_db"].clone(), f3["identical_to_reference"].clone()), (serde_json::Value::Null, serde_json::json!(true)), "{f3}");
    assert!(v["frames"][0]["psnr_db"].as_f64().is_some());
    let o = run(&["render", scene.to_str().unwrap(), "--frames", "0..1", "--timings", "--out", a.to_str().unwrap()], None);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(a.join("report.json")).unwrap()).unwrap();
    assert!(v["frames"][0]["render_ms"].as_f64().is_some());
    // The savings report: the same representation, and no "-0.00 dB" mean over equal frames.
    let o = run(&["report", "savings", scene.to_str().unwrap(), "--frames", "3..5", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for (p, i) in s["psnr_db"].as_array().unwrap().iter().zip(s["identical_to_reference"].as_array().unwrap()) {
        assert!(p.as_f64().is_some() != (i == true), "{s}");
    }
    // It renders as `agr render --adaptive` does (one code path): spread lights save energy
    // from a late start too, and frame by frame its PSNR is the render's.
    assert!(s["saved_pct"].as_f64().unwrap() > 10.0, "{s}");
    let o = run(&["report", "savings", scene.to_str().unwrap(), "--frames", "0..4", "--format", "json"], None);
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rendered: Vec<serde_json::Value> = v0["frames"].as_array().unwrap().iter().map(|f| f["psnr_db"].clone()).collect();
    assert_eq!(s["psnr_db"].as_array().unwrap(), &rendered, "{s}");
    let o = run(&["report", "savings", scene.to_str().unwrap(), "--frames", "3..5"], None);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("-0.00 dB") && !text.contains("inf dB"), "{text}");
}

#[test]
fn out_of_range_flags_are_errors_naming_them_and_the_csf_stays_a_number() {
    let scene = root().join("scenes/cube_textured.toml");
    let out = scratch("bad-flags").join("r");
    for g in ["0", "-1", "NaN"] {
        let gain = format!("--gain={g}");
        let o = run(&["render", scene.to_str().unwrap(), "--out", out.to_str().unwrap(), &gain], None);
        assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("`gain`"), "--gain {g}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!out.exists(), "nothing written");
    }
    let o = run(&["report", "accuracy", "--sweep", "runtime-iters", "--values", "6,6", "--no-synth", "--no-render"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("`values`"), "{}", String::from_utf8_lossy(&o.stderr));
    // Far past the eye's resolution the sensitivity is 0, not NaN.
    let o = run(&["hvp", "csf", "--rho", "1e300", "--velocity", "1", "--json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["csf"].as_f64(), Some(0.0), "{v}");
}

#[test]
fn a_render_folder_holds_the_last_runs_frames_only() {
    // Five still frames of a small scene.
    let scene = root().join("scenes/teapot_lights_spread.toml");
    let d = scratch("render-reuse");
    let out = d.join("r");
    let render = |frames: &str| run(&["render", scene.to_str().unwrap(), "--frames", frames, "--out", out.to_str().unwrap()], None);
    assert!(render("0..3").status.success());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    // What a killed run leaves: a frame being written, a report being written by a process
    // that is gone.
    std::fs::write(out.join("frame_0007.agr-tmp.png"), "partial").unwrap();
    std::fs::write(out.join(".report.json.tmp-4000000"), "partial").unwrap();
    let o = render("0..1");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    assert_eq!(names, [".agr-render", "frame_0000.png", "notes.txt", "report.json"], "the old frames and temporaries are gone, the user's file stays");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(v["frames"].as_array().unwrap().len(), 1);
    // A folder with frame files agr did not write is refused, and they stay.
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("frame_0000.png"), "not ours").unwrap();
    let o = run(&["render", scene.to_str().unwrap(), "--frames", "0..1", "--out", other.to_str().unwrap()], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("`out`"), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(other.join("frame_0000.png")).unwrap(), "not ours");
}

#[test]
fn long_work_prints_plain_progress_lines_when_stderr_is_not_a_terminal() {
    let out = scratch("progress-lines").join("r");
    let o = common::agr()
        .args(["render", root().join("scenes/teapot_distances.toml").to_str().unwrap(), "--out", out.to_str().unwrap()])
        .env("AGR_PROGRESS_SECONDS", "0.02")
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("agr: [") && l.ends_with(" frames")).collect();
    assert!(!lines.is_empty(), "{err}");
    assert!(lines.iter().all(|l| l.contains("/3 ")), "{lines:?}");
}

/// `agr render`'s memory bound (golden::render::memory) holds: the peak resident memory of a
/// 2048 x 2048 render stays under it (plus what does not grow with the pixels), and is not far
/// below it (the bound says what a render holds); past the bound, a clear error before any work.
#[test]
fn a_render_stays_within_its_stated_memory_bound() {
    let dir = scratch("render-memory");
    let scene = |moving: bool| {
        let p = dir.join(if moving { "moving.toml" } else { "still.toml" });
        let v = if moving { "velocity = [1, 0, 0]\n" } else { "" };
        std::fs::write(&p, format!("[camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 30\nviewport = [2048, 2048]\n\n[animation]\nframes = 1\nfps = 30\nsubframes = 4\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n\n[[object]]\nname = \"ball\"\nshape = \"sphere\"\nsegments = 16\nscale = [0.2, 0.2, 0.2]\n{v}")).unwrap();
        p
    };
    let pixels = 2048u64 * 2048;
    for (moving, sheet) in [(false, false), (true, true)] {
        let bound = golden::render::memory::RenderMemory { moving, spread_lights: 0, sheet }.bytes(2048, 2048);
        let out = dir.join(format!("out-{moving}"));
        let p = scene(moving);
        let mut args = vec!["render", p.to_str().unwrap(), "--out", out.to_str().unwrap(), "--reference"];
        if sheet {
            args.push("--sheet");
        }
        let child = common::agr().args(&args).stdout(std::process::Stdio::null()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        // This child's own peak resident set (wait4), not the test process's other children's.
        let (mut status, mut usage) = (0i32, unsafe { std::mem::zeroed::<libc::rusage>() });
        let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
        assert_eq!(pid, child.id() as i32);
        assert!(libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0, "moving {moving}: {status}");
        let peak = usage.ru_maxrss as u64 * 1024;
        let fixed = 48 << 20;
        assert!(peak <= bound + fixed, "moving {moving}: peak {peak} B over the bound {bound} B ({} B/pixel)", bound / pixels);
        assert!(peak * 10 >= bound * 6, "moving {moving}: peak {peak} B, far below the bound {bound} B: the bound says little");
    }
    // Past the bound: refused before anything is written, naming the key and the flag.
    let out = dir.join("refused");
    let o = run(&["render", scene(true).to_str().unwrap(), "--out", out.to_str().unwrap(), "--reference", "--sheet", "--max-memory", "100M"], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`camera.viewport`") && err.contains("--max-memory") && err.contains("109 bytes per pixel"), "{err}");
    assert!(!out.exists());
    let o = run(&["render", scene(true).to_str().unwrap(), "--out", out.to_str().unwrap(), "--max-memory", "lots"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("max-memory"));
}

/// Messages and CSV cells: extreme numbers in scientific form, the error names the parameter
/// given, a missing scene file is named without an empty key, the scale factors print their
/// exponent and value, and CSV cells are plain numbers (units in the headers).
#[test]
fn messages_name_what_they_mean_and_csv_cells_are_numbers() {
    let o = run(&["hvp", "csf", "--rho", "1e300", "--velocity", "1"], None);
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && t.contains("1e300") && t.len() < 80, "{t}");
    let o = run(&["hvp", "decide", "--speed", "1e300", "--distance", "60", "--rho", "8"], None);
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.lines().all(|l| l.len() < 120), "{t}");
    let o = run(&["generate", "vinterp", "--preset", "paper", "--step-bits", "64", "--out", scratch("msg-vinterp").join("p").to_str().unwrap()], None);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("`step-bits`") && !e.contains("dda-frac-bits"), "{e}");
    let o = run(&["report", "savings", "nonexist.toml"], None);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("nonexist.toml") && !e.contains("``"), "{e}");
    // c2 = prod K_i^2 and c1 = prod K_i over N = 10, K_i = 1 / sqrt(1 + 2^-2i): the printed
    // value is the word times 2^-F, within one unit of it.
    let o = run(&["cordic", "info", "--preset", "paper"], None);
    let t = String::from_utf8_lossy(&o.stdout).to_string();
    let k2: f64 = (0..10).map(|i| 1.0 / (1.0 + 4f64.powi(-i))).product();
    for (name, want) in [("c2 = prod K_i^2", k2), ("c1 = prod K_i", k2.sqrt())] {
        let line = t.lines().find(|l| l.trim_start().starts_with(name)).unwrap_or_else(|| panic!("{t}"));
        let v: f64 = line.rsplit("= ").next().unwrap().trim_end_matches(')').parse().unwrap_or_else(|_| panic!("{line}"));
        assert!(line.contains("(x 2^-13 = ") && (v - want).abs() < 2f64.powi(-13), "{line}: want {want}");
    }
    // CSV: every cell past the label columns is a number, a boolean, or empty.
    let scene = root().join("scenes/teapot_adaptive.toml");
    for (args, labels) in [
        (vec!["report", "rom", "--preset", "paper", "--no-synth", "--format", "csv"], 0),
        (vec!["report", "accuracy", "--sweep", "runtime-iters", "--values", "6,8", "--no-synth", "--no-render", "--format", "csv"], 1),
        (vec!["report", "savings", scene.to_str().unwrap(), "--frames", "0..1", "--format", "csv"], 1),
    ] {
        let o = run(&args, None);
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        for line in text.lines() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.iter().any(|c| c.chars().any(|ch| ch.is_ascii_alphabetic()) && c.parse::<f64>().is_err() && !["true", "false"].contains(c)) && cells[labels..].iter().all(|c| c.parse::<f64>().is_err()) {
                continue; // a header line
            }
            for c in &cells[labels..] {
                assert!(c.is_empty() || c.parse::<f64>().is_ok() || ["true", "false"].contains(c), "{args:?}: cell `{c}` of `{line}`");
            }
        }
    }
}

/// A full disk (a file-size limit, as `ulimit -f` sets; `/dev/full` for standard output): every
/// write error names the file it was writing, exits 2 without a panic, and leaves no partial
/// temporary behind.
#[test]
fn write_errors_name_the_file_and_leave_no_temporaries() {
    use std::os::unix::process::CommandExt;
    let dir = scratch("disk-full");
    let limited = |args: &[&str]| {
        let mut c = common::agr();
        c.args(args).current_dir(&dir);
        // SAFETY: between fork and exec only async-signal-safe calls (setrlimit, signal).
        unsafe {
            c.pre_exec(|| {
                let lim = libc::rlimit { rlim_cur: 1024, rlim_max: 1024 };
                libc::setrlimit(libc::RLIMIT_FSIZE, &lim);
                // Past the limit a write fails with EFBIG instead of killing the process.
                libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
                Ok(())
            });
        }
        c.output().unwrap()
    };
    let scene = root().join("scenes/teapot_cordic.toml");
    for (args, names) in [
        (vec!["generate", "cordic", "--preset", "accurate", "--out", "pkg"], "pkg/cordic_accurate_pipelined"),
        (vec!["vectors", "cordic", "--preset", "paper", "--count", "100000", "--out", "v.hex"], "v.hex"),
        (vec!["render", scene.to_str().unwrap(), "--out", "frames"], "frames/frame_0000.png"),
        (vec!["report", "accuracy", "--sweep", "runtime-iters", "--values", "6", "--no-synth", "--no-render", "--plot", "acc.png"], "acc.png"),
    ] {
        let o = limited(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(names) && err.contains("File too large") && !err.contains("panicked"), "{args:?}: {err}");
    }
    let mut stack = vec![dir.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            assert!(!name.contains(".tmp") && !name.contains("agr-tmp"), "left behind: {}", p.display());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    // Standard output on a full device: an error, not a panic.
    let o = common::agr().args(["cordic", "info", "--preset", "paper"]).stdout(std::fs::File::create("/dev/full").unwrap()).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(2) && err.contains("writing standard output") && !err.contains("panicked"), "{err}");
}

/// `agr hvp calibrate` on a small scene (spheres with CORDIC normals and a specular highlight,
/// one textured, near and far, still and moving): its rules make `agr render --adaptive`
/// frames that meet the target it was given, while saving energy; a rules file agr did not
/// write is never replaced, and a broken one is an error naming the file and line.
#[test]
fn calibrated_rules_make_adaptive_frames_that_meet_the_target() {
    let d = scratch("calibrate");
    let tex = root().join("data/brick.png");
    let scene_text = format!(
        "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov = 45\nviewport = [128, 96]\n\n[animation]\nframes = 3\nfps = 30\nsubframes = 2\n\n\
         [[light]]\nkind = \"directional\"\ndirection = [0.3, 0.8, 0.5]\n\n\
         [[object]]\nname = \"near\"\nshape = \"sphere\"\nposition = [-0.8, 0, -4.5]\nnormals = \"cordic\"\n[object.material]\nks = 0.5\nshininess = 20\n\n\
         [[object]]\nname = \"far\"\nshape = \"sphere\"\nposition = [3, 1, -18]\nvelocity = [-20, 0, 0]\nnormals = \"cordic\"\n[object.material]\nks = 0.5\nshininess = 20\n\n\
         [[object]]\nname = \"tex\"\nshape = \"sphere\"\nposition = [1.5, -1, -9]\nvelocity = [0, 6, 0]\nnormals = \"cordic\"\n[object.material]\nks = 0.2\ntexture = \"{}\"\n",
        tex.display()
    );
    let scene = d.join("s.toml");
    std::fs::write(&scene, scene_text).unwrap();
    let rules = d.join("rules.toml");
    let (s, r) = (scene.to_str().unwrap(), rules.to_str().unwrap());
    let (min_psnr, min_ssim, min_visible) = (32.0, 0.97, 40.0);
    let o = run(&["hvp", "calibrate", s, "--min-psnr", "32", "--min-ssim", "0.97", "--min-visible-psnr", "40", "--distances", "4,8,16", "--speeds", "0,4,16", "--out", r, "--json", d.join("cal.json").to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&rules).unwrap();
    assert!(text.contains("[[map]]") && text.contains("objects = [\"near\", \"far\"]"), "the two plain spheres share a map: {text}");
    // Every picked mode met the target at its cell's corners, by the measurements written.
    let cal: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("cal.json")).unwrap()).unwrap();
    let groups = cal["calibration"]["groups"].as_array().unwrap();
    assert_eq!(groups.len(), 2);
    let mut cheaper = 0;
    for g in groups {
        for row in g["cells"].as_array().unwrap() {
            for c in row.as_array().unwrap() {
                let m = &c["candidates"][c["chosen"].as_u64().unwrap() as usize];
                assert!(c["met"].as_bool().unwrap() && m["meets"].as_bool().unwrap(), "{c}");
                assert!(m["psnr_db"].as_f64().is_none_or(|p| p >= min_psnr) && m["ssim"].as_f64().unwrap() >= min_ssim, "{m}");
                assert!(m["visible_psnr_db"].as_f64().is_none_or(|p| p >= min_visible), "{m}");
                cheaper += (m["energy"].as_f64().unwrap() < m["energy_reference"].as_f64().unwrap()) as u32;
            }
        }
    }
    assert!(cheaper > 0, "some cell picks a cheaper mode than full quality");
    let out = d.join("frames");
    let o = run(&["render", s, "--adaptive", "--rules", r, "--out", out.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rep: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for f in rep["frames"].as_array().unwrap() {
        let psnr = f["psnr_db"].as_f64().unwrap_or(f64::INFINITY);
        assert!(psnr >= min_psnr && f["ssim"].as_f64().unwrap() >= min_ssim, "frame {}: PSNR {psnr}, SSIM {}", f["frame"], f["ssim"]);
        assert!(f["saved_pct"].as_f64().unwrap() > 0.0, "frame {} saves energy", f["frame"]);
        // Per object (they do not overlap here), over its screen region at its own speed.
        for o in f["objects"].as_array().unwrap() {
            let q = &o["quality"];
            assert!(q["region"].is_object(), "{q}");
            assert!(q["visible_psnr_db"].as_f64().is_none_or(|p| p >= min_visible), "frame {}: {}", f["frame"], o["decision"]);
        }
    }
    // An output that is the command's own input is refused (here the scene, through a link),
    // and nothing is written; a broken rules file names file, line and key.
    let scene_copy = d.join("scene.toml");
    std::fs::copy(s, &scene_copy).unwrap();
    let before = std::fs::read(&scene_copy).unwrap();
    let link = d.join("scene-link.toml");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&scene_copy, &link).unwrap();
    for flag in ["--out", "--plot", "--measurements"] {
        let mut args = vec!["hvp", "calibrate", scene_copy.to_str().unwrap(), "--min-psnr", "32", "--distances", "4", "--speeds", "0"];
        if flag != "--out" {
            args.extend_from_slice(&["--out", r]);
        }
        args.extend_from_slice(&[flag, link.to_str().unwrap()]);
        let o = run(&args, None);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(&format!("`{}`", &flag[2..])) && err.contains("input `scene`"), "{flag}: {err}");
        assert_eq!(std::fs::read(&scene_copy).unwrap(), before, "{flag}");
    }
    let broken = d.join("broken.toml");
    std::fs::write(&broken, text.replacen("modes = [", "modes = [[\"phong@x\"], ", 1)).unwrap();
    let o = run(&["render", s, "--adaptive", "--rules", broken.to_str().unwrap(), "--out", out.to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("broken.toml:") && err.contains("map[0].modes") && err.contains("phong@x"), "{err}");
    let o = run(&["hvp", "calibrate", s, "--out", r], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("give a target"));
}

/// `--help` of every command: each flag that takes one of a set of names lists them (clap's
/// possible values, from the types), no help text spells such a list by hand (`a | b`), and
/// `agr verify cordic --help` puts the configuration, the vectors and the run options under
/// headings of their own.
#[test]
fn help_lists_every_enum_flags_values_and_groups_config_apart_from_run_flags() {
    use clap::CommandFactory;
    let enums = ["adder", "rounding", "shift-rounding", "arch", "clock-gating", "resolve", "arith", "preset", "pole-axis", "format", "sim", "activity"];
    let mut stack = vec![(String::from("agr"), generator::cli::Cli::command())];
    let mut checked = 0;
    while let Some((path, mut cmd)) = stack.pop() {
        cmd.build();
        for a in cmd.get_arguments() {
            let Some(long) = a.get_long() else { continue };
            let help = a.get_help().map(|h| h.to_string()).unwrap_or_default();
            let listed = !a.get_possible_values().is_empty();
            assert!(!regex_like_list(&help) || listed, "{path} --{long}: values typed by hand in `{help}`");
            if enums.contains(&long) && a.get_action().takes_values() {
                assert!(listed, "{path} --{long} lists no possible values");
                checked += 1;
            }
        }
        for s in cmd.get_subcommands() {
            stack.push((format!("{path} {}", s.get_name()), s.clone()));
        }
    }
    assert!(checked > 30, "{checked}");
    let o = run(&["verify", "cordic", "--help"], None);
    let h = String::from_utf8_lossy(&o.stdout).to_string();
    let at = |s: &str| h.find(s).unwrap_or_else(|| panic!("{s} not in {h}"));
    assert!(at("Configuration:") < at("--width") && at("--width") < at("Vectors:") && at("Vectors:") < at("--count"), "{h}");
    for run_flag in ["--sim", "--build", "--no-synth", "--icarus-max"] {
        assert!(at("Run options:") < at(run_flag), "{run_flag}: {h}");
    }
    assert!(at("--count") < at("Run options:"));
}

/// `a | b` or `a | b | c` with lower-case names: an enum's values written in a help text.
fn regex_like_list(help: &str) -> bool {
    let w: Vec<&str> = help.split_whitespace().collect();
    w.windows(3).any(|t| t[1] == "|" && t[0].chars().all(|c| c.is_ascii_lowercase() || c == '-') && t[2].trim_end_matches([',', '.', ':']).chars().all(|c| c.is_ascii_lowercase() || c == '-'))
}
