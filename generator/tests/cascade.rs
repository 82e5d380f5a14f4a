//! The 2D-CORDIC cascade's RTL on both simulators: the presets (the paper's every input in
//! every count of its runtime modes), the smallest and largest widths, one and two iterations,
//! rounded shifts, runtime modes at the corners and behind AXI4-Stream, and mutants the
//! testbench must catch.

mod common;
use common::{root, run, verify};

#[test]
fn cascade_paper_exhaustive_and_accurate_random_with_yosys() {
    // Every input of the paper-width cascade on Verilator (Icarus: the first 1,500).
    let out = verify(&["cordic2d-cascade", "--preset", "paper", "--exhaustive", "--no-synth"], "rtl-cascade-paper");
    let golden = golden::cascade::Cascade::preset(golden::cordic::Preset::Paper);
    let all = testbench::vectors::cascade::exhaustive_count(&golden) + golden.hard_cases().len() as u64;
    assert!(out.contains(&format!("verilator PASS {all} vectors checked")), "{out}");
    let out = verify(&["cordic2d-cascade", "--preset", "accurate", "--count", "20000"], "rtl-cascade-acc");
    assert!(out.contains("yosys:"), "{out}");
}

#[test]
fn cascade_smallest_and_largest_widths_one_iteration_and_rounded_shifts() {
    // W = 4 derived, W = 32 (the widest), N = 1 (no iteration after the constant start), half-up shifts.
    verify(&["cordic2d-cascade", "--width", "4", "--exhaustive", "--no-synth"], "rtl-cascade-w4");
    verify(&["cordic2d-cascade", "--width", "32", "--iterations", "33", "--guard-bits", "6", "--angle-bits", "32", "--count", "5000", "--no-synth"], "rtl-cascade-w32");
    verify(&["cordic2d-cascade", "--width", "6", "--iterations", "1", "--guard-bits", "0", "--angle-bits", "6", "--exhaustive", "--no-synth"], "rtl-cascade-n1");
    verify(&["cordic2d-cascade", "--width", "12", "--shift-rounding", "half-up", "--count", "20000", "--no-synth"], "rtl-cascade-hu");
}

#[test]
fn cascade_testbench_reports_a_corrupted_vector() {
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::cascade as vc;
    let base = root().join("target").join("agr-tests").join("rtl-cascade-corrupt");
    let pkg_dir = base.join("pkg");
    let _ = std::fs::remove_dir_all(&pkg_dir);
    let o = run(&["generate", "cordic2d-cascade", "--preset", "paper", "--out", pkg_dir.to_str().unwrap()], None);
    assert!(o.status.success());
    let pkg = Package::open(&pkg_dir).unwrap();
    let core = golden::cascade::Cascade::preset(golden::cordic::Preset::Paper);
    let inputs = vc::inputs(&core, 50, 3, false, None).unwrap();
    let mut file = vc::file(&core, &inputs, 3);
    let k = file.vectors.len() - 7;
    let z = file.vectors[k].len() - 1;
    file.vectors[k][z] ^= 1; // z of one vector
    let vpath = base.join("bad.hex");
    file.write(&vpath).unwrap();
    for s in Simulator::ALL {
        let built = sim::build(&pkg, s, &base).unwrap();
        let r = sim::run(&built, &vpath, &[]).unwrap();
        assert!(!r.passed, "{}: passed a corrupted vector", s.name());
        assert_eq!(r.mismatches, 1, "{:?}", r.messages);
        assert!(r.messages.iter().any(|m| m.starts_with(&format!("MISMATCH vector {k}:")) && m.contains("rad")), "{:?}", r.messages);
    }
}

#[test]
fn cascade_runtime_modes_at_the_corners_and_behind_axi4_stream() {
    // N = 1 (the one iteration always runs; iters is unused), N = 2, and 16 bits behind AXI4-Stream
    // with three modes: every count 1..=N and the port's values outside it are in the hard cases.
    verify(&["cordic2d-cascade", "--width", "6", "--iterations", "1", "--guard-bits", "0", "--angle-bits", "6", "--modes", "1", "--exhaustive", "--no-synth"], "rtl-cascade-m-n1");
    verify(&["cordic2d-cascade", "--width", "8", "--iterations", "2", "--guard-bits", "1", "--angle-bits", "8", "--angle-guard-bits", "0", "--modes", "1,2", "--exhaustive", "--no-synth"], "rtl-cascade-m-n2");
    let out = verify(&["cordic2d-cascade", "--width", "16", "--modes", "4,10,18", "--interface", "axis", "--count", "20000", "--no-synth"], "rtl-cascade-m-axis");
    assert!(out.contains("_axis: "), "{out}");
}

/// A stage that runs its iteration for a vector that asked for fewer (its comparison one off)
/// fails on both simulators, and only the vectors of that count and the ones it touches fail.
#[test]
fn a_cascade_stage_that_ignores_the_vectors_iters_is_caught() {
    use testbench::package::Package;
    use testbench::sim::{self, Simulator};
    use testbench::vectors::cascade as vc;
    let base = root().join("target").join("agr-tests").join("rtl-cascade-iters-mutant");
    let pkg_dir = base.join("pkg");
    let _ = std::fs::remove_dir_all(&pkg_dir);
    let o = run(&["generate", "cordic2d-cascade", "--preset", "paper", "--out", pkg_dir.to_str().unwrap()], None);
    assert!(o.status.success());
    let core = golden::cascade::Cascade::preset(golden::cordic::Preset::Paper);
    let vpath = base.join("v.hex");
    vc::file(&core, &vc::inputs(&core, 2000, 9, false, None).unwrap(), 9).write(&vpath).unwrap();
    let top = pkg_dir.join("cordic2d_cascade_paper.v");
    let text = std::fs::read_to_string(&top).unwrap();
    // Stage e5 runs iteration 4 for a vector with iters > 4; the mutant runs it for iters > 5 only.
    let ib = core.iters_bits();
    let mutant = text.replace(&format!(".run(e4_n > {ib}'d4)"), &format!(".run(e4_n > {ib}'d5)"));
    assert_ne!(mutant, text, "the elevation core's stage 5 compares iters");
    std::fs::write(&top, mutant).unwrap();
    let pkg = Package::open(&pkg_dir).unwrap();
    for s in Simulator::ALL {
        let r = sim::run(&sim::build(&pkg, s, &base.join(s.name())).unwrap(), &vpath, &[]).unwrap();
        assert!(!r.passed, "{}: a stage that skips iteration 4 at iters = 5 passed", s.name());
        // Only vectors that ask for exactly 5 iterations differ.
        assert!(r.messages.iter().any(|m| m.starts_with("MISMATCH")), "{:?}", r.messages);
        assert!(r.messages.iter().filter(|m| m.starts_with("MISMATCH")).all(|m| m.contains(" iters=5 ")), "{:?}", &r.messages[..3.min(r.messages.len())]);
    }
}
