//! The representative RTL matrix, run through the real `agr verify` command: widths 6..16,
//! R = 0, 2, 5, all three adder styles, both architectures, every iters R..=N (the vectors
//! include every runtime iteration count), output and shift rounding variants, on Verilator
//! and Icarus, lint-clean; Yosys on a subset (its `check -assert` passes). A missing
//! simulator fails these tests.

mod common;

use common::{root, run, verify};

#[test]
fn paper_preset_both_architectures() {
    let out = verify(&["cordic", "--preset", "paper", "--count", "20000", "--no-synth"], "rtl-paper");
    assert_eq!(out.matches("verilator PASS").count(), 2);
}

#[test]
fn accurate_preset_compressor_pipelined_and_redundant_iterative() {
    verify(&["cordic", "--preset", "accurate", "--arch", "pipelined", "--count", "20000", "--no-synth"], "rtl-acc-p");
    verify(&["cordic", "--preset", "accurate", "--adder", "redundant", "--arch", "iterative", "--count", "20000", "--no-synth"], "rtl-acc-i");
}

#[test]
fn small_width_tree_exhaustive_with_yosys() {
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--exhaustive"],
        "rtl-w6",
    );
    assert!(out.contains("yosys:"), "{out}");
}

#[test]
fn no_lint_says_lint_skipped_in_the_output_and_the_report() {
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--arch", "pipelined", "--count", "200", "--no-lint", "--no-synth"],
        "rtl-nolint",
    );
    assert!(out.contains("lint skipped") && !out.contains("lint clean"), "{out}");
    assert!(out.contains("\n1 package, "), "one package, in the singular: {out}");
    let report = root().join("target/agr-tests/rtl-nolint/verify-report.json");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(report).unwrap()).unwrap();
    assert_eq!(v["packages"][0]["lint"], "skipped");
    // Linted, the same package says clean.
    let out = verify(&["cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--arch", "pipelined", "--count", "200", "--no-synth"], "rtl-nolint");
    assert!(out.contains("lint clean"), "{out}");
}

/// (Yosys on the compressor adder: `clock_gated_cores_with_yosys`, W = 8, R = 2.)
#[test]
fn width_8_rom_2_compressor_truncated() {
    verify(
        &["cordic", "--width", "8", "--iterations", "9", "--guard-bits", "3", "--angle-bits", "10", "--rom-iterations", "2", "--adder", "compressor", "--rounding", "truncate", "--count", "50000", "--no-synth"],
        "rtl-w8",
    );
}

/// The iterative core's shifters hold the constant R of k = R + j as wiring, and a rounded
/// shift takes its rounding bit from the same barrel shifter: every input of small cores with
/// R = 0 (no constant part, k = 0 in the first iteration) and R = 3, rounded and truncated
/// shifts, the redundant and the tree adder, on both simulators.
#[test]
fn iterative_shifters_every_input_with_and_without_rom_rounded_and_truncated() {
    for (r, sr, adder) in [("0", "half-up", "redundant"), ("0", "truncate", "tree"), ("3", "half-up", "tree"), ("3", "truncate", "redundant")] {
        let out = verify(
            &["cordic", "--width", "6", "--iterations", "7", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", r, "--shift-rounding", sr, "--adder", adder, "--arch", "iterative", "--exhaustive", "--no-synth"],
            &format!("rtl-it-sh-{r}-{sr}"),
        );
        assert_eq!(out.matches("0 mismatches").count(), 3, "{out}");
    }
}

#[test]
fn width_12_rom_5_redundant_half_even_rounded_shifts_resolved_at_the_output() {
    verify(
        &["cordic", "--width", "12", "--rom-iterations", "5", "--adder", "redundant", "--rounding", "half-even", "--shift-rounding", "half-up", "--resolve", "output", "--count", "50000", "--no-synth"],
        "rtl-w12",
    );
}

#[test]
fn width_16_rom_2_tree_iters_below_n() {
    verify(
        &["cordic", "--width", "16", "--iterations", "16", "--guard-bits", "6", "--angle-bits", "18", "--rom-iterations", "2", "--adder", "tree", "--modes", "8,12,16", "--count", "50000", "--no-synth"],
        "rtl-w16",
    );
    // The same sources again (other vectors): the simulator builds are reused.
    let out = verify(
        &["cordic", "--width", "16", "--iterations", "16", "--guard-bits", "6", "--angle-bits", "18", "--rom-iterations", "2", "--adder", "tree", "--modes", "8,12,16", "--count", "100", "--seed", "2", "--no-synth"],
        "rtl-w16",
    );
    assert_eq!(out.matches("build reused").count(), 4, "{out}");
}

/// The testbenches catch a wrong result: one expected bit flipped in the vector file gives a
/// decoded MISMATCH line, a FAIL line and a non-zero exit on both simulators and both
/// architectures.
#[test]
fn testbench_reports_a_corrupted_vector() {
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::cordic as vc;
    let base = root().join("target").join("agr-tests").join("rtl-corrupt");
    for arch in ["pipelined", "iterative"] {
        let pkg_dir = base.join(arch).join("pkg");
        let o = run(&["generate", "cordic", "--preset", "paper", "--arch", arch, "--out", pkg_dir.to_str().unwrap()], None);
        assert!(o.status.success());
        let pkg = Package::open(&pkg_dir).unwrap();
        let core = golden::cordic::Cordic::preset(golden::cordic::Preset::Paper);
        let inputs = vc::inputs(&core, 50, 3, false).unwrap();
        let mut file = vc::file(&core, &inputs, 3);
        let k = file.vectors.len() - 7;
        file.vectors[k][4] ^= 1; // y of one vector
        let vpath = base.join(arch).join("bad.hex");
        file.write(&vpath).unwrap();
        for s in Simulator::ALL {
            let built = sim::build(&pkg, s, &base.join(arch)).unwrap();
            let r = sim::run(&built, &vpath, &[]).unwrap();
            assert!(!r.passed, "{arch} {}: passed a corrupted vector", s.name());
            assert_ne!(r.exit_code, Some(0));
            assert_eq!(r.mismatches, 1, "{:?}", r.messages);
            assert!(r.messages.iter().any(|m| m.starts_with(&format!("MISMATCH vector {k}:")) && m.contains("rad")), "{:?}", r.messages);
        }
    }
}

#[test]
fn vinterp_paper_preset_hard_and_random_spans() {
    let out = verify(&["vinterp", "--preset", "paper", "--spans", "300", "--no-synth"], "rtl-vinterp");
    assert_eq!(out.matches("verilator PASS").count(), 2, "pipelined and iterative");
}

#[test]
fn vinterp_small_accurate_core_with_yosys() {
    verify(&["vinterp", "--width", "8", "--rom-iterations", "2", "--adder", "tree", "--step-bits", "6", "--arch", "pipelined", "--spans", "300"], "rtl-vinterp-w8");
}

fn texture_data() -> String {
    root().join("data/astronaut.png").display().to_string()
}

#[test]
fn texture_presets_both_modes_with_switches() {
    let tex = texture_data();
    for preset in ["paper", "paper-reduced", "lerp8"] {
        let out = verify(&["texture", "--preset", preset, "--beats", "4000", "--texture", &tex, "--no-synth"], &format!("rtl-tex-{preset}"));
        assert_eq!(out.matches("verilator PASS").count(), 1, "{out}");
    }
}

#[test]
fn texture_smallest_widths_with_reductions_and_yosys() {
    let tex = texture_data();
    let out = verify(&["texture", "--texel-bits", "1", "--channels", "1", "--frac-bits", "1", "--k", "0.25", "--msbs", "1", "--beats", "3000", "--texture", &tex], "rtl-tex-min");
    assert!(out.contains("yosys:"), "{out}");
    verify(&["texture", "--arith", "lerp8", "--texel-bits", "1", "--channels", "2", "--frac-bits", "1", "--beats", "3000", "--texture", &tex, "--no-synth"], "rtl-tex-min-lerp");
}

#[test]
fn texture_largest_widths() {
    let tex = texture_data();
    verify(&["texture", "--texel-bits", "16", "--channels", "1", "--frac-bits", "12", "--k", "0.02", "--msbs", "9", "--beats", "3000", "--texture", &tex, "--no-synth"], "rtl-tex-max");
    verify(&["texture", "--arith", "lerp8", "--texel-bits", "16", "--channels", "4", "--frac-bits", "12", "--beats", "3000", "--texture", &tex, "--no-synth"], "rtl-tex-max-lerp");
}

/// `--pipeline deep` (every multiplier an adder tree, one carry chain per stage): the presets in
/// both modes with switches, the smallest widths with both reductions and in lerp8 (and Yosys:
/// no latches), the largest with merging on every bit and in lerp8, and behind the AXI4-Stream
/// wrapper, whose FIFOs are sized by the deeper latency.
#[test]
fn texture_deep_pipeline_presets_and_widths() {
    let tex = texture_data();
    for preset in ["paper", "paper-reduced", "lerp8"] {
        let out = verify(&["texture", "--preset", preset, "--pipeline", "deep", "--beats", "4000", "--texture", &tex, "--no-synth"], &format!("rtl-tex-deep-{preset}"));
        assert!(out.contains("_deep:"), "{out}");
    }
    let out = verify(&["texture", "--texel-bits", "1", "--channels", "1", "--frac-bits", "1", "--k", "0.25", "--msbs", "1", "--pipeline", "deep", "--beats", "3000", "--texture", &tex], "rtl-tex-deep-min");
    assert!(out.contains("yosys:"), "{out}");
    let out = verify(&["texture", "--arith", "lerp8", "--texel-bits", "1", "--channels", "2", "--frac-bits", "1", "--pipeline", "deep", "--beats", "3000", "--texture", &tex], "rtl-tex-deep-min-lerp");
    assert!(out.contains("yosys:"), "{out}");
    verify(&["texture", "--texel-bits", "16", "--channels", "2", "--frac-bits", "12", "--k", "0.02", "--msbs", "16", "--pipeline", "deep", "--beats", "3000", "--texture", &tex, "--no-synth"], "rtl-tex-deep-max");
    verify(&["texture", "--arith", "lerp8", "--texel-bits", "16", "--channels", "2", "--frac-bits", "12", "--pipeline", "deep", "--beats", "3000", "--texture", &tex, "--no-synth"], "rtl-tex-deep-max-lerp");
    let out = verify(&["texture", "--texel-bits", "6", "--channels", "3", "--frac-bits", "5", "--pipeline", "deep", "--interface", "axis", "--beats", "2000", "--texture", &tex, "--no-synth"], "rtl-tex-deep-axis");
    assert!(out.contains("texture_paper_b6_c3_f5_k0_n0_deep_axis:"), "{out}");
    // Clock gating is not generated for the deep pipeline: refused, naming the parameter.
    let never = root().join("target/agr-tests/rtl-tex-deep-refused");
    let o = run(&["generate", "texture", "--preset", "paper", "--clock-gating", "latch", "--pipeline", "deep", "--out", never.to_str().unwrap()], None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("invalid parameter `pipeline`"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!never.exists());
}

/// The texture testbench catches a wrong pixel and names its beat, on both simulators.
#[test]
fn texture_testbench_reports_a_corrupted_pixel() {
    use golden::texture::{FilterConfig, FilterUnit, Texture, TexturePreset};
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::texture as vt;
    let base = root().join("target").join("agr-tests").join("rtl-tex-corrupt");
    let pkg_dir = base.join("pkg");
    let o = run(&["generate", "texture", "--preset", "paper", "--out", pkg_dir.to_str().unwrap()], None);
    assert!(o.status.success());
    let pkg = Package::open(&pkg_dir).unwrap();
    let unit = FilterUnit::new(FilterConfig::preset(TexturePreset::Paper)).unwrap();
    let tex = Texture::load(std::path::Path::new(&texture_data())).unwrap();
    let beats = vt::beats(&unit, &tex, 300, 5).unwrap();
    let mut file = vt::file(&unit, &beats, 5);
    let k = file.vectors.len() - 11;
    let fields = file.vectors[k].len();
    // Lane b's expected pixel of a two-pixel bilinear beat, else lane a's.
    let lane = if file.vectors[k][0] == 1 && file.vectors[k][1] == 1 { fields - 1 } else { fields - 2 };
    file.vectors[k][lane] ^= 1 << 9;
    let vpath = base.join("bad.hex");
    file.write(&vpath).unwrap();
    for s in Simulator::ALL {
        let built = sim::build(&pkg, s, &base).unwrap();
        let r = sim::run(&built, &vpath, &[]).unwrap();
        assert!(!r.passed, "{}: passed a corrupted pixel", s.name());
        assert_ne!(r.exit_code, Some(0));
        assert_eq!(r.mismatches, 1, "{:?}", r.messages);
        assert!(r.messages.iter().any(|m| m.starts_with(&format!("MISMATCH beat {k} "))), "{:?}", r.messages);
    }
}

/// The texture filter behind its AXI4-Stream wrapper (aclk unrelated to clk_full / clk_half,
/// an asynchronous FIFO each way): odd widths (padded fields) with stalls, bubbles and Yosys;
/// the paper preset with every beat valid and ready; the same package with aclk slower than
/// clk_half (25 ns) and faster than clk_full (3.1 ns) on both simulators; a corrupted pixel is
/// caught and named; params.json gives the byte-aligned fields, the filter's clocks among the
/// ports and the asynchronous FIFO among the modules.
#[test]
fn texture_axis_wrapper_crosses_clocks_under_backpressure() {
    use golden::texture::{FilterConfig, FilterUnit, Texture, TexturePreset};
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::texture as vt;
    let tex = texture_data();
    let odd = ["texture", "--arith", "lerp8", "--texel-bits", "6", "--channels", "3", "--frac-bits", "5", "--tag-bits", "5", "--interface", "axis", "--beats", "2000", "--texture", &tex];
    let out = verify(&odd, "rtl-tex-axis");
    assert!(out.contains("texture_lerp8_b6_c3_f5_k0_n0_axis:") && out.contains("yosys:"), "{out}");
    let out = verify(&["texture", "--preset", "paper", "--interface", "axis", "--beats", "2000", "--texture", &tex, "--nostall", "--no-synth"], "rtl-tex-axis");
    assert!(out.contains("texture_paper_axis:"), "{out}");

    let base = root().join("target").join("agr-tests").join("rtl-tex-axis");
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(base.join("texture_lerp8_b6_c3_f5_k0_n0_axis/pkg/params.json")).unwrap()).unwrap();
    let l = &p["interface"];
    let fields: Vec<(&str, u64, u64)> = l["s_axis_tdata"].as_array().unwrap().iter().map(|f| (f["name"].as_str().unwrap(), f["lsb"].as_u64().unwrap(), f["bits"].as_u64().unwrap())).collect();
    let names: Vec<&str> = fields.iter().map(|f| f.0).collect();
    assert_eq!(names, ["texels_a", "xf_a", "yf_a", "texels_b", "xf_b", "yf_b", "lod_frac"]);
    let mut at = 0;
    for &(name, lsb, bits) in &fields {
        assert_eq!(lsb, at, "{name}: {l}");
        assert_eq!(bits, if name.starts_with("texels") { 4 * 3 * 6 } else { 5 }, "{name}");
        at += bits.div_ceil(8) * 8;
    }
    assert_eq!(l["s_axis_tdata_bits"].as_u64(), Some(at), "{l}");
    assert_eq!(l["m_axis_tdata_bits"].as_u64(), Some(2 * 24), "{l}");
    assert_eq!((l["s_axis_tuser_bits"].as_u64(), l["m_axis_tuser_bits"].as_u64()), (Some(12), Some(12)), "{l}");
    for k in ["in_fifo_entries", "out_fifo_entries"] {
        assert!(l[k].as_u64().unwrap().is_power_of_two(), "{k}: {l}");
    }
    // The output FIFO holds every beat in flight in the filter, and more.
    assert!(l["out_fifo_entries"].as_u64().unwrap() > p["latency"].as_u64().unwrap(), "{l}");
    for clk in ["aclk", "clk_full", "clk_half"] {
        assert_eq!(p["ports"]["inputs"][clk], 1, "{}", p["ports"]);
    }
    assert_eq!(p["ports"]["outputs"]["m_axis_tuser"], 12, "{}", p["ports"]);
    let modules: Vec<&str> = p["modules"].as_array().unwrap().iter().map(|m| m.as_str().unwrap()).collect();
    assert_eq!(&modules[modules.len() - 2..], ["texture_lerp8_b6_c3_f5_k0_n0_axis_afifo.v", "texture_lerp8_b6_c3_f5_k0_n0_axis.v"]);

    // The paper package at other aclk periods, and with a corrupted pixel.
    let pkg = Package::open(&base.join("texture_paper_axis/pkg")).unwrap();
    let unit = FilterUnit::new(FilterConfig::preset(TexturePreset::Paper)).unwrap();
    let t = Texture::load(std::path::Path::new(&tex)).unwrap();
    let beats = vt::beats(&unit, &t, 400, 9).unwrap();
    let mut file = vt::file(&unit, &beats, 9);
    let good = base.join("good.hex");
    file.write(&good).unwrap();
    let k = file.vectors.len() - 7;
    let fields = file.vectors[k].len();
    let lane = if file.vectors[k][0] == 1 && file.vectors[k][1] == 1 { fields - 1 } else { fields - 2 };
    file.vectors[k][lane] ^= 1 << 3;
    let bad = base.join("bad.hex");
    file.write(&bad).unwrap();
    for s in Simulator::ALL {
        let built = sim::build(&pkg, s, &base).unwrap();
        for aclk in ["+aclk_ps=25000", "+aclk_ps=3100"] {
            let r = sim::run(&built, &good, &[aclk]).unwrap();
            assert!(r.passed && r.mismatches == 0, "{} {aclk}: {:?}", s.name(), r.messages);
            assert_eq!(r.vectors, file.vectors.len() as u64, "{} {aclk}", s.name());
        }
        let r = sim::run(&built, &bad, &[]).unwrap();
        assert!(!r.passed, "{}: passed a corrupted pixel", s.name());
        assert_eq!(r.mismatches, 1, "{:?}", r.messages);
        assert!(r.messages.iter().any(|m| m.starts_with(&format!("MISMATCH beat {k} "))), "{:?}", r.messages);
    }
}

/// `--clock-gating latch`: both CORDIC architectures and a texture unit with both reductions,
/// bit-exact on both simulators with stalls and bubbles, lint-clean, and Yosys finds no latch
/// outside the clock gates.
#[test]
fn clock_gated_cores_with_yosys() {
    let out = verify(&["cordic", "--width", "8", "--rom-iterations", "2", "--clock-gating", "latch", "--count", "20000"], "rtl-cg-cordic");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    assert_eq!(out.matches("yosys:").count(), 2, "{out}");
    let tex = texture_data();
    let out = verify(
        &["texture", "--texel-bits", "4", "--channels", "2", "--frac-bits", "3", "--k", "0.1", "--msbs", "2", "--clock-gating", "latch", "--beats", "3000", "--texture", &tex],
        "rtl-cg-tex",
    );
    assert!(out.contains("yosys:"), "{out}");
    // The lerp8 arithmetic has no gated form: the flag is named.
    let o = run(&["generate", "texture", "--preset", "lerp8", "--clock-gating", "latch", "--out", root().join("target/agr-tests/cg-lerp8").to_str().unwrap()], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("clock-gating"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_second_verify_on_the_same_build_folder_waits_for_the_first() {
    use std::process::Stdio;
    let b = root().join("target/agr-tests/rtl-lock");
    std::fs::create_dir_all(&b).unwrap();
    // Hold the build folder's lock as a running verify does.
    let lock = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(b.join(".agr-verify.lock")).unwrap();
    lock.lock().unwrap();
    let mut child = common::agr()
        .args(["verify", "cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree"])
        .args(["--arch", "pipelined", "--count", "100", "--sim", "icarus", "--no-synth", "--no-lint", "--build", b.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(child.try_wait().unwrap().is_none(), "it waits while the lock is held");
    drop(lock);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("waiting for another agr verify"), "{err}");
    assert!(String::from_utf8_lossy(&o.stdout).contains(" 0 mismatches, 0 failed"));
}

/// `rst` acts whatever `ce` is (the documented behaviour): the testbenches check it, and a core
/// whose reset waited for `ce` fails them on both simulators.
#[test]
fn a_reset_with_ce_low_clears_the_core_and_the_testbench_checks_it() {
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::cordic as vc;
    let base = root().join("target").join("agr-tests").join("rtl-reset-ce");
    for arch in ["pipelined", "iterative"] {
        let pkg_dir = base.join(arch).join("pkg");
        let _ = std::fs::remove_dir_all(&pkg_dir);
        let o = run(&["generate", "cordic", "--preset", "paper", "--arch", arch, "--out", pkg_dir.to_str().unwrap()], None);
        assert!(o.status.success());
        let core = golden::cordic::Cordic::preset(golden::cordic::Preset::Paper);
        let vpath = base.join(arch).join("v.hex");
        vc::file(&core, &vc::inputs(&core, 40, 5, false).unwrap(), 5).write(&vpath).unwrap();
        let pkg = Package::open(&pkg_dir).unwrap();
        for s in Simulator::ALL {
            let r = sim::run(&sim::build(&pkg, s, &base.join(arch).join("good")).unwrap(), &vpath, &[]).unwrap();
            assert!(r.passed, "{arch} {}: {:?}", s.name(), r.messages);
            // A file shorter than the memory fills its range: no "Not enough words" warning.
            assert!(r.messages.is_empty(), "{arch} {}: {:?}", s.name(), r.messages);
        }
        // The mutant: every register's reset waits for ce.
        let top = pkg_dir.join(format!("{}.v", pkg.name));
        let text = std::fs::read_to_string(&top).unwrap();
        let mutant = text.replace("if (rst)", "if (rst && ce)");
        assert_ne!(mutant, text, "{arch}: the core has a synchronous reset to mutate");
        std::fs::write(&top, mutant).unwrap();
        let pkg = Package::open(&pkg_dir).unwrap();
        for s in Simulator::ALL {
            let r = sim::run(&sim::build(&pkg, s, &base.join(arch).join("mutant")).unwrap(), &vpath, &[]).unwrap();
            assert!(!r.passed, "{arch} {}: a reset that waits for ce passed", s.name());
        }
    }
}

#[test]
fn front_end_in_stages_and_rom_register_paper_and_accurate_with_gating_and_every_iters() {
    // One and two angle steps per front stage (5 and 3 stages at R = 5), latch gating, the
    // accurate core resolved at the output; the latency the testbench checks grows by the stages.
    let out = verify(&["cordic", "--preset", "paper", "--arch", "pipelined", "--front-steps", "1", "--count", "20000", "--no-synth"], "rtl-fs1");
    assert!(out.contains("_fs1: "), "{out}");
    verify(&["cordic", "--preset", "paper", "--arch", "pipelined", "--front-steps", "2", "--clock-gating", "latch", "--count", "20000"], "rtl-fs2-cg");
    verify(&["cordic", "--preset", "accurate", "--arch", "pipelined", "--front-steps", "3", "--resolve", "output", "--count", "10000", "--no-synth"], "rtl-fs3-acc");
    // With the ROM read register too, alone and gated.
    verify(&["cordic", "--preset", "paper", "--arch", "pipelined", "--front-steps", "2", "--rom-register", "--count", "20000", "--no-synth"], "rtl-fs2-rr");
    verify(&["cordic", "--preset", "paper", "--arch", "pipelined", "--rom-register", "--clock-gating", "latch", "--count", "10000", "--no-synth"], "rtl-rr-cg");
    // R = N: no iteration after the ROM, every input, with and without the ROM read register.
    verify(&["cordic", "--width", "6", "--rom-iterations", "3", "--iterations", "3", "--guard-bits", "2", "--angle-bits", "8", "--arch", "pipelined", "--front-steps", "2", "--exhaustive", "--no-synth"], "rtl-fs-rn");
    verify(&["cordic", "--width", "6", "--rom-iterations", "3", "--iterations", "3", "--guard-bits", "2", "--angle-bits", "8", "--arch", "pipelined", "--front-steps", "2", "--rom-register", "--exhaustive", "--no-synth"], "rtl-fs-rn-rr");
    let params: serde_json::Value = serde_json::from_slice(&std::fs::read(root().join(format!("target/agr-tests/rtl-fs1/cordic_w10_n10_r5_redundant_pipelined_{}_fs1/pkg/params.json", hash6(golden::cordic::Preset::Paper)))).unwrap()).unwrap();
    let c = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Paper);
    assert_eq!(params["latency"].as_u64(), Some((c.iterations - c.rom_iterations + 2 + c.rom_iterations) as u64));
    // The iterative core: its front stages come before the ROM read and add to its latency and
    // its interval (the testbench checks both for every vector); with the ROM read register,
    // and over every input at W = 6 with latch gating (Yosys checks it for latches).
    let out = verify(&["cordic", "--preset", "paper", "--arch", "iterative", "--front-steps", "2", "--rom-register", "--count", "20000", "--no-synth"], "rtl-it-fs2-rr");
    assert!(out.contains("_fs2_rr: "), "{out}");
    verify(&["cordic", "--width", "6", "--iterations", "5", "--rom-iterations", "3", "--guard-bits", "2", "--angle-bits", "8", "--arch", "iterative", "--front-steps", "1", "--clock-gating", "latch", "--exhaustive"], "rtl-it-fs1-cg");
    let params: serde_json::Value = serde_json::from_slice(&std::fs::read(root().join(format!("target/agr-tests/rtl-it-fs2-rr/cordic_w10_n10_r5_redundant_iterative_{}_fs2_rr/pkg/params.json", hash6(golden::cordic::Preset::Paper)))).unwrap()).unwrap();
    let r = c.rom_iterations;
    // iters - R + 2 (the ROM's edge and the resolve), + 1 (the ROM read register), + ceil(R / 2).
    assert_eq!(params["latency_formula"].as_str(), Some(format!("iters - {r} + {}", 2 + 1 + r.div_ceil(2)).as_str()));
    assert_eq!(params["cycles_per_vector_formula"].as_str(), Some(format!("iters - {r} + {}", 1 + 1 + r.div_ceil(2)).as_str()));
}

#[test]
fn two_stages_per_iteration_every_adder_style_both_resolves_gated_and_fewest_iterations() {
    // --iteration-stages 2: the redundant paper core with every extra register (front end in
    // one-step stages, ROM read register), the same at W = 6 over every input (Yosys checks it
    // for latches), the compressor core resolved at the output, the tree core gated at
    // N = R + 2 (a next-to-last and a last stage) and the redundant core at N = R + 1 resolved
    // at the output, both over every input.
    let out = verify(&["cordic", "--preset", "paper", "--arch", "pipelined", "--front-steps", "1", "--rom-register", "--iteration-stages", "2", "--count", "20000", "--no-synth"], "rtl-is2");
    assert!(out.contains("_fs1_rr_is2: "), "{out}");
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "6", "--rom-iterations", "3", "--guard-bits", "2", "--angle-bits", "8", "--adder", "redundant", "--arch", "pipelined", "--front-steps", "1", "--rom-register", "--iteration-stages", "2", "--exhaustive"],
        "rtl-is2-small",
    );
    assert!(out.contains("yosys") && !out.contains("yosys skipped"), "{out}");
    verify(&["cordic", "--preset", "accurate", "--arch", "pipelined", "--resolve", "output", "--iteration-stages", "2", "--count", "10000", "--no-synth"], "rtl-is2-acc-ro");
    verify(
        &["cordic", "--width", "6", "--iterations", "4", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--adder", "tree", "--arch", "pipelined", "--iteration-stages", "2", "--clock-gating", "latch", "--exhaustive", "--no-synth"],
        "rtl-is2-tree-cg",
    );
    verify(
        &["cordic", "--width", "5", "--iterations", "3", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "7", "--arch", "pipelined", "--iteration-stages", "2", "--resolve", "output", "--exhaustive", "--no-synth"],
        "rtl-is2-n3-ro",
    );
    // The latency the testbench checked: one cycle more per iteration after the ROM, plus the
    // front-end stages and the ROM read register.
    let params: serde_json::Value = serde_json::from_slice(&std::fs::read(root().join(format!("target/agr-tests/rtl-is2/cordic_w10_n10_r5_redundant_pipelined_{}_fs1_rr_is2/pkg/params.json", hash6(golden::cordic::Preset::Paper)))).unwrap()).unwrap();
    let c = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Paper);
    let after_rom = (c.iterations - c.rom_iterations) as u64;
    assert_eq!(params["latency"].as_u64(), Some(2 * after_rom + 2 + c.rom_iterations as u64 + 1));
    assert_eq!(params["iteration_stages"].as_u64(), Some(2));
}

#[test]
fn paper_parameters_as_an_fpga_core_tree_adder_every_pipeline_register_resolved_at_the_output() {
    // The fastest core of the paper's widths on ECP5 (the manual's reports page, ECP5): the tree adder, the
    // angle recoding one step per stage, the ROM read register, two stages per iteration with
    // the control copies, resolved at the output. Its latency: one front stage per ROM
    // iteration, the read register, stage 0, two cycles per iteration after the ROM, the
    // output stage (the copies add none).
    let out = verify(
        &["cordic", "--preset", "paper", "--adder", "tree", "--arch", "pipelined", "--resolve", "output", "--front-steps", "1", "--rom-register", "--iteration-stages", "2", "--control-copies", "--count", "20000", "--no-synth"],
        "rtl-paper-fpga",
    );
    assert!(out.contains("_tree_pipelined_") && out.contains("_ro_fs1_rr_is2_cc: "), "{out}");
    let dir = std::fs::read_dir(root().join("target/agr-tests/rtl-paper-fpga")).unwrap().filter_map(|e| e.ok()).find(|e| e.file_name().to_string_lossy().ends_with("_ro_fs1_rr_is2_cc")).expect("the package folder");
    let params: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("pkg/params.json")).unwrap()).unwrap();
    let c = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Paper);
    assert_eq!(params["latency"].as_u64(), Some((c.rom_iterations + 1 + 1 + 2 * (c.iterations - c.rom_iterations) + 1) as u64));
    assert_eq!(params["config"]["adder"].as_str(), Some("tree"), "{params}");
    assert_eq!(params["control_copies"].as_bool(), Some(true), "{params}");
}

/// The top module of the one package `agr verify` wrote under `build`: it holds the control
/// copies, each a kept register of its own.
fn assert_control_copies(build: &str) {
    let dir = root().join("target/agr-tests").join(build);
    let pkg = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok()).find(|e| e.file_name().to_string_lossy().ends_with("_cc")).expect("the package folder");
    let name = pkg.file_name().to_string_lossy().to_string();
    let top = std::fs::read_to_string(pkg.path().join("pkg").join(format!("{name}.v"))).unwrap();
    let kept = top.lines().filter(|l| l.trim_start().starts_with("(* keep *) always @(posedge clk)")).count();
    assert!(kept > 0 && top.contains("_live_x") && top.contains("_pn_x"), "{name}: {kept} kept registers");
}

#[test]
fn control_copies_every_adder_style_one_and_two_stages_per_iteration() {
    // --control-copies (one register per word for each control bit and decision sign), with
    // two stages per iteration: the tree core with one iteration after the ROM (the copies'
    // first and last stage at once) over every input with Yosys (its checks pass), two after
    // the ROM with the front-end stages and the ROM read register, the redundant core; with
    // one stage per iteration: the compressor core (R = 0: the ROM-less front end) and the
    // tree core with every other register.
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "3", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--adder", "tree", "--arch", "pipelined", "--iteration-stages", "2", "--resolve", "output", "--control-copies", "--exhaustive"],
        "rtl-cc-n3",
    );
    assert_control_copies("rtl-cc-n3");
    assert!(out.contains("_ro_is2_cc: ") && out.contains("yosys") && !out.contains("yosys skipped"), "{out}");
    verify(
        &["cordic", "--width", "6", "--iterations", "4", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--adder", "tree", "--arch", "pipelined", "--front-steps", "1", "--rom-register", "--iteration-stages", "2", "--resolve", "output", "--control-copies", "--exhaustive", "--no-synth"],
        "rtl-cc-fs1-rr",
    );
    assert_control_copies("rtl-cc-fs1-rr");
    verify(
        &["cordic", "--width", "6", "--iterations", "6", "--rom-iterations", "3", "--guard-bits", "2", "--angle-bits", "8", "--adder", "redundant", "--arch", "pipelined", "--iteration-stages", "2", "--resolve", "output", "--control-copies", "--count", "20000", "--no-synth"],
        "rtl-cc-redundant",
    );
    assert_control_copies("rtl-cc-redundant");
    verify(
        &["cordic", "--width", "6", "--iterations", "5", "--rom-iterations", "0", "--guard-bits", "2", "--angle-bits", "8", "--adder", "compressor", "--arch", "pipelined", "--resolve", "output", "--control-copies", "--count", "20000", "--no-synth"],
        "rtl-cc-compressor-is1",
    );
    assert_control_copies("rtl-cc-compressor-is1");
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "4", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--adder", "tree", "--arch", "pipelined", "--front-steps", "1", "--rom-register", "--resolve", "output", "--control-copies", "--exhaustive", "--no-synth"],
        "rtl-cc-fs1-rr-is1",
    );
    assert_control_copies("rtl-cc-fs1-rr-is1");
    assert!(out.contains("_ro_fs1_rr_cc: "), "{out}");
}


#[test]
fn iterative_rom_register_adds_one_cycle_to_latency_and_interval_gated_and_not() {
    // The testbench checks every result's cycles from its start (iters - R + 3) and the start
    // interval (iters - R + 2) at every iters value; Yosys checks the latch-free core at W = 6.
    let out = verify(&["cordic", "--preset", "accurate", "--arch", "iterative", "--rom-register", "--count", "10000", "--no-synth"], "rtl-it-rr");
    assert!(out.contains("_rr: "), "{out}");
    let out = verify(&["cordic", "--width", "6", "--iterations", "6", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--arch", "iterative", "--rom-register", "--exhaustive"], "rtl-it-rr-small");
    assert!(out.contains("yosys") && !out.contains("yosys skipped"), "{out}");
    verify(&["cordic", "--width", "6", "--iterations", "6", "--rom-iterations", "2", "--guard-bits", "2", "--angle-bits", "8", "--arch", "iterative", "--rom-register", "--clock-gating", "latch", "--exhaustive", "--no-synth"], "rtl-it-rr-cg");
    let params: serde_json::Value = serde_json::from_slice(&std::fs::read(root().join(format!("target/agr-tests/rtl-it-rr/cordic_w16_n18_r4_compressor_iterative_{}_rr/pkg/params.json", hash6(golden::cordic::Preset::Accurate)))).unwrap()).unwrap();
    let r = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Accurate).rom_iterations;
    assert_eq!(params["latency_formula"], format!("iters - {r} + 3"));
    assert_eq!(params["cycles_per_vector_formula"], format!("iters - {r} + 2"));
    // The integers per mode are the formulas' values; the top-level ones are the slowest mode's.
    let modes = params["config"]["modes"].as_array().unwrap();
    for m in modes {
        let i = m.as_u64().unwrap();
        assert_eq!(params["latency_per_mode"][i.to_string()].as_u64(), Some(i - r as u64 + 3), "{params}");
        assert_eq!(params["cycles_per_vector_per_mode"][i.to_string()].as_u64(), Some(i - r as u64 + 2), "{params}");
    }
    let n = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Accurate).iterations as u64;
    assert_eq!((params["latency"].as_u64(), params["cycles_per_vector"].as_u64()), (Some(n - r as u64 + 3), Some(n - r as u64 + 2)));
}

/// Regression output: `--all --shard K/M --list` splits the matrix into disjoint shards that
/// cover it; a real run writes its JSON report and JUnit XML where told, and `agr verify merge`
/// reads it back (and names a file that is not a report).
#[test]
fn shards_cover_the_matrix_and_reports_merge_into_junit() {
    let list = |extra: &[&str]| {
        let mut args = vec!["verify", "--all", "--list"];
        args.extend_from_slice(extra);
        let o = run(&args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).lines().map(String::from).collect::<Vec<_>>()
    };
    let mut all = list(&[]);
    assert!(all.len() > 100, "{}", all.len());
    let mut shards: Vec<String> = (1..=3).flat_map(|k| list(&["--shard", &format!("{k}/3")])).collect();
    all.sort();
    shards.sort();
    assert_eq!(shards, all, "the three shards are not the matrix, once each");

    // A fresh folder: the report lines name a report they replace.
    let b = common::scratch("rtl-junit");
    let (report, junit) = (b.join("mine.json"), b.join("mine.xml"));
    let out = verify(
        &["cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--count", "200", "--no-synth", "--report", report.to_str().unwrap(), "--junit", junit.to_str().unwrap()],
        "rtl-junit",
    );
    assert!(out.contains(&format!("report in {} and {}", report.display(), junit.display())), "{out}");
    let x = std::fs::read_to_string(&junit).unwrap();
    // Two packages (both architectures), each lint + verilator + icarus.
    assert_eq!(x.matches("<testcase ").count(), 6, "{x}");
    assert!(x.contains("failures=\"0\" errors=\"0\"") && x.contains("name=\"icarus\"") && x.contains("name=\"lint\""), "{x}");
    let merged = b.join("merged.json");
    let o = run(&["verify", "merge", report.to_str().unwrap(), "--out", merged.to_str().unwrap()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && out.contains("2 packages, ") && out.contains(" 0 failed"), "{out}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&merged).unwrap()).unwrap();
    assert_eq!(v["packages"].as_array().unwrap().len(), 2);
    // `--junit -`: the XML alone on standard output, the summary on standard error.
    let o = run(&["verify", "merge", report.to_str().unwrap(), "--junit", "-"], None);
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success() && out.starts_with("<?xml") && out.ends_with("</testsuites>\n") && err.contains("2 packages, "), "{out}\n{err}");
    let bad = b.join("bad.json");
    std::fs::write(&bad, "{\n  \"generator\": 3\n}\n").unwrap();
    let o = run(&["verify", "merge", bad.to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains(&format!("{}:2:", bad.display())) && err.contains("not an agr verify report"), "{err}");
}

/// The AXI4-Stream wrappers (`--interface axis`), both CORDIC architectures and the cascade:
/// random valid and ready on both streams (order, count, values, the streams' protocol),
/// then every beat valid and ready (the pipelined wrappers take one beat per clock, each
/// result the core's latency plus one after its input); Yosys maps the wrapper latch-free.
#[test]
fn axis_wrappers_keep_order_and_rate_under_backpressure() {
    let w6 = ["--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "2", "--adder", "tree", "--interface", "axis", "--count", "4000"];
    let out = verify(&[&["cordic"][..], &w6].concat(), "rtl-axis");
    assert!(out.contains("_pipelined_") && out.contains("_iterative_") && out.contains("yosys:"), "{out}");
    let out = verify(&[&["cordic"][..], &w6, &["--nostall", "--no-synth"]].concat(), "rtl-axis");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    let out = verify(&["cordic2d-cascade", "--width", "8", "--interface", "axis", "--count", "3000", "--no-synth"], "rtl-axis-cascade");
    assert!(out.contains("cordic2d_cascade_w8") && out.contains("_axis"), "{out}");
    // The package says how the streams are packed: byte-aligned fields, x lowest.
    let dir = root().join("target/agr-tests/rtl-axis-cascade");
    let pkg = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).find(|p| p.file_name().unwrap().to_string_lossy().ends_with("_axis")).unwrap();
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(pkg.join("pkg/params.json")).unwrap()).unwrap();
    let l = &p["interface"];
    let a = p["config"]["angle_bits"].as_u64().unwrap();
    assert_eq!(l["s_axis_tdata_bits"].as_u64(), Some(2 * a.div_ceil(8) * 8), "{l}");
    assert_eq!((l["m_axis_tdata_bits"].as_u64(), l["s_axis_tuser_bits"].as_u64()), (Some(24), Some(0)), "{l}");
    let names: Vec<(&str, u64)> = l["m_axis_tdata"].as_array().unwrap().iter().map(|f| (f["name"].as_str().unwrap(), f["lsb"].as_u64().unwrap())).collect();
    assert_eq!(names, vec![("x", 0), ("y", 8), ("z", 16)]);
    assert_eq!(p["top"], pkg.file_name().unwrap().to_string_lossy().as_ref());
}

/// The vector interpolator's AXI4-Stream wrapper, both CORDIC architectures: a span per input
/// beat, random valid and ready on both streams, every vector in order with m_axis_tlast on
/// exactly each span's last (hard spans: one step, the longest, identical and antipodal
/// endpoints), then every beat valid and ready; Yosys maps the wrapper latch-free; params.json
/// gives the byte-aligned input fields and the m_axis_tlast port.
#[test]
fn vinterp_axis_wrapper_marks_span_ends_under_backpressure() {
    let small = ["--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "2", "--adder", "tree", "--step-bits", "6", "--interface", "axis", "--spans", "150"];
    let out = verify(&[&["vinterp"][..], &small].concat(), "rtl-axis-vinterp");
    assert!(out.contains("_axis:") && out.contains("_iterative_") && out.contains("yosys:"), "{out}");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    let out = verify(&[&["vinterp"][..], &small, &["--nostall", "--no-synth"]].concat(), "rtl-axis-vinterp");
    assert_eq!(out.matches("icarus    PASS").count(), 2, "{out}");
    let dir = root().join("target/agr-tests/rtl-axis-vinterp");
    let pkg = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).find(|p| {
        let n = p.file_name().unwrap().to_string_lossy().into_owned();
        n.contains("_iterative_") && n.ends_with("_axis")
    });
    let pkg = pkg.expect("the iterative wrapper's build folder");
    let p: serde_json::Value = serde_json::from_slice(&std::fs::read(pkg.join("pkg/params.json")).unwrap()).unwrap();
    let l = &p["interface"];
    let fields: Vec<(&str, u64, u64)> = l["s_axis_tdata"].as_array().unwrap().iter().map(|f| (f["name"].as_str().unwrap(), f["lsb"].as_u64().unwrap(), f["bits"].as_u64().unwrap())).collect();
    let names: Vec<&str> = fields.iter().map(|f| f.0).collect();
    assert_eq!(names, ["theta0", "phi0", "dtheta", "dphi", "steps"]);
    // Each field starts where the one before ends, rounded up to a byte.
    let mut at = 0;
    for &(name, lsb, bits) in &fields {
        assert_eq!(lsb, at, "{name}: {l}");
        at += bits.div_ceil(8) * 8;
    }
    assert_eq!(l["s_axis_tdata_bits"].as_u64(), Some(at), "{l}");
    assert_eq!((fields[2].2, fields[3].2), (p["derived"]["dtheta_bits"].as_u64().unwrap(), p["derived"]["dphi_bits"].as_u64().unwrap()));
    assert_eq!(p["ports"]["outputs"]["m_axis_tlast"], 1, "{}", p["ports"]);
    assert!(l["span_fifo_entries"].as_u64().unwrap().is_power_of_two());
    assert_eq!(p["top"], pkg.file_name().unwrap().to_string_lossy().as_ref());
}

/// The first six hex digits of a preset's configuration hash: what the default name of a
/// package that overrides a preset's flags carries (its folder under the verify build).
fn hash6(p: golden::cordic::Preset) -> String {
    golden::cordic::CordicConfig::preset(p).hash()[..6].to_string()
}
