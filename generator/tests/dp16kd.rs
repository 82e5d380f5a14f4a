//! The ROM in ECP5 block RAM (`--target ecp5`), checked apart from agr's own packing: Yosys
//! synthesizes two ROMs of each configuration for ECP5 (`synth_ecp5 -json`), agr's DP16KD
//! instances and the block RAMs Yosys infers itself from the generic `case` ROM behind a
//! read register (its own INITVAL packing, techlibs/ecp5/brams_map.v). This test decodes
//! every block RAM cell's INITVALs back to words with a decoder of its own, written from the
//! primitive's documented layout, and checks that both designs hold exactly the bit columns
//! of the golden model's ROM.

mod common;

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

use golden::cordic::{Cordic, Preset};
use serde_json::Value;

/// The integer value of a Yosys JSON parameter (a binary string, or a number).
fn int_param(v: &Value) -> usize {
    match v {
        Value::String(s) => usize::from_str_radix(s, 2).unwrap_or_else(|_| panic!("parameter {s} is not binary")),
        Value::Number(n) => n.as_u64().unwrap() as usize,
        other => panic!("parameter {other} is not an integer"),
    }
}

/// A block RAM cell's words: its data width and, for every address, the word there. The
/// primitive's 1024 rows of 18 bits: row r is bits [(r % 16) * 20 +: 18] of INITVAL_<r / 16>
/// (a 320-bit binary string, most significant bit first). A `width`-bit configuration reads
/// the rows as one stream of bits, word a being stream bits [a * width +: width].
fn cell_words(cell: &Value) -> (usize, Vec<u64>) {
    let p = &cell["parameters"];
    let width = match cell["type"].as_str().unwrap() {
        "DP16KD" => int_param(&p["DATA_WIDTH_A"]),
        "PDPW16KD" => int_param(&p["DATA_WIDTH_W"]),
        t => panic!("{t} is no block RAM"),
    };
    assert!([9, 18, 36].contains(&width), "data width {width}: the decoder reads x9, x18 and x36 only");
    let mut stream = Vec::with_capacity(1024 * 18);
    for k in 0..64 {
        let s = p[format!("INITVAL_{k:02X}")].as_str().unwrap_or_else(|| panic!("INITVAL_{k:02X} missing"));
        assert_eq!(s.len(), 320, "INITVAL_{k:02X} is not 320 bits");
        let bit = |j: usize| s.as_bytes()[319 - j] == b'1';
        for slot in 0..16 {
            assert!(!bit(slot * 20 + 18) && !bit(slot * 20 + 19), "INITVAL_{k:02X}: slot {slot} has bits above its 18");
            stream.extend((0..18).map(|b| bit(slot * 20 + b)));
        }
    }
    let words = stream.chunks(width).map(|w| w.iter().rev().fold(0u64, |acc, &b| acc * 2 + b as u64)).collect();
    (width, words)
}

/// The non-constant bit columns of a set of cells: for each cell and data bit, the bit over
/// the cell's addresses.
fn cell_columns(cells: &[&Value]) -> BTreeSet<Vec<bool>> {
    let mut out = BTreeSet::new();
    for c in cells {
        let (width, words) = cell_words(c);
        for b in 0..width {
            let col: Vec<bool> = words.iter().map(|w| (w >> b) & 1 == 1).collect();
            if col.iter().any(|&x| x) && !col.iter().all(|&x| x) {
                out.insert(col);
            }
        }
    }
    out
}

/// The golden ROM's non-constant bit columns, cut into banks of `depth` entries (the entries
/// past the ROM's end 0).
fn golden_columns(core: &Cordic, depth: usize) -> BTreeSet<Vec<bool>> {
    let rom = core.rom();
    let rw = rom.word_bits();
    let e = rom.entries();
    let mut out = BTreeSet::new();
    for k in 0..6 {
        for b in 0..rw {
            for bank in 0..e.len().div_ceil(depth) {
                let col: Vec<bool> = (0..depth).map(|a| e.get(bank * depth + a).is_some_and(|w| (w[k] >> b) & 1 == 1)).collect();
                if col.iter().any(|&x| x) && !col.iter().all(|&x| x) {
                    out.insert(col);
                }
            }
        }
    }
    out
}

/// The block RAM cells of `top` in `files` after `synth_ecp5`.
fn synth_brams(dir: &Path, files: &[String], top: &str) -> Vec<Value> {
    let json = dir.join(format!("{top}.json"));
    let script = format!("read_verilog {}\nsynth_ecp5 -top {top} -json {}\n", files.join(" "), json.display());
    let out = Command::new("yosys").arg("-q").arg("-p").arg(&script).output().expect("yosys runs");
    assert!(out.status.success(), "yosys: {}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let module = &v["modules"][top];
    module["cells"].as_object().unwrap().values().filter(|c| matches!(c["type"].as_str(), Some("DP16KD") | Some("PDPW16KD"))).cloned().collect()
}

fn check(preset: Preset) {
    let core = Cordic::preset(preset);
    let dir = common::scratch(&format!("dp16kd-contents-{}", preset.name()));
    let gen = |what: &str, extra: &[&str]| -> (std::path::PathBuf, Value) {
        let out = dir.join(what);
        let mut args = vec!["generate", "cordic", "--preset", preset.name(), "--out", out.to_str().unwrap()];
        args.extend(extra);
        let o = common::run(&args, None);
        assert!(o.status.success(), "agr generate: {}", String::from_utf8_lossy(&o.stderr));
        let params: Value = serde_json::from_str(&std::fs::read_to_string(out.join("params.json")).unwrap()).unwrap();
        (out, params)
    };

    // agr's DP16KD instances: the targeted package's ROM module alone.
    let (ecp5, p) = gen("ecp5", &["--target", "ecp5"]);
    let rom = format!("{}_rom", p["name"].as_str().unwrap());
    let ours = synth_brams(&dir, &[ecp5.join(format!("{rom}.v")).display().to_string()], &rom);
    assert!(!ours.is_empty(), "no DP16KD in agr's ROM");
    for c in &ours {
        assert_eq!(c["parameters"]["REGMODE_A"], "OUTREG", "agr's DP16KD must have its output register on");
    }
    let (width, words) = cell_words(&ours[0]);
    assert_eq!(words.len() * width, 1024 * 18);
    assert!(ours.iter().all(|c| cell_words(c).0 == width), "agr's DP16KDs have several widths");
    let depth = words.len();
    let want = golden_columns(&core, depth);
    assert!(!want.is_empty());
    let got = cell_columns(&ours.iter().collect::<Vec<_>>());
    assert_eq!(got.len(), want.len(), "agr's DP16KDs hold {} distinct non-constant bit columns, the golden ROM {}", got.len(), want.len());
    assert!(got == want, "agr's DP16KD contents decode to other bit columns than the golden ROM's");

    // The block RAMs Yosys infers from the generic ROM behind a read register (its own
    // packing), in the width it chooses.
    let (generic, p) = gen("generic", &[]);
    let name = p["name"].as_str().unwrap().to_string();
    let rw = core.rom().word_bits();
    let ab = core.rom().address_bits();
    let probe = dir.join("probe.v");
    std::fs::write(
        &probe,
        format!(
            "module probe (input wire clk, input wire [{a}:0] addr, output reg [{q}:0] q);\n\
             wire [{r}:0] x, y, z, u, v, w;\n\
             {name}_rom u_rom (.addr(addr), .x(x), .y(y), .z(z), .u(u), .v(v), .w(w));\n\
             always @(posedge clk) q <= {{w, v, u, z, y, x}};\nendmodule\n",
            a = ab - 1,
            q = 6 * rw - 1,
            r = rw - 1
        ),
    )
    .unwrap();
    let theirs = synth_brams(&dir, &[generic.join(format!("{name}_rom.v")).display().to_string(), probe.display().to_string()], "probe");
    assert!(!theirs.is_empty(), "Yosys inferred no block RAM from the generic ROM");
    let depth = {
        let (w, words) = cell_words(&theirs[0]);
        assert!(theirs.iter().all(|c| cell_words(c).0 == w), "Yosys chose several widths");
        words.len()
    };
    let want = golden_columns(&core, depth);
    let got = cell_columns(&theirs.iter().collect::<Vec<_>>());
    assert!(got == want, "the block RAMs Yosys infers decode to other bit columns than the golden ROM's ({} against {})", got.len(), want.len());
}

#[test]
fn the_paper_roms_block_rams_hold_the_golden_rom_in_agrs_packing_and_in_yosys_own() {
    if !testbench::tools::has_tool("yosys") {
        panic!("yosys is not installed (scripts/install-tools installs it)");
    }
    check(Preset::Paper);
}

#[test]
fn the_accurate_roms_block_rams_hold_the_golden_rom_in_agrs_packing_and_in_yosys_own() {
    if !testbench::tools::has_tool("yosys") {
        panic!("yosys is not installed (scripts/install-tools installs it)");
    }
    check(Preset::Accurate);
}

#[test]
fn targeted_presets_verify_bit_exact_on_both_simulators() {
    let out = common::verify(&["cordic", "--preset", "paper", "--target", "ecp5", "--count", "20000", "--no-synth"], "dp16kd-paper");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    let out = common::verify(&["vinterp", "--preset", "paper", "--target", "ecp5", "--spans", "300", "--no-synth"], "dp16kd-vinterp");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    assert!(out.contains("vinterp_paper_ecp5") && out.contains("vinterp_paper_iterative_ecp5"), "{out}");
}

#[test]
fn targeted_odd_widths_verify_with_four_banks_and_with_a_padded_address() {
    // 13 address bits: four banks of 2048 x9 entries, selected after the read.
    let out = common::verify(&["cordic", "--width", "7", "--iterations", "8", "--rom-iterations", "6", "--guard-bits", "3", "--angle-bits", "10", "--target", "ecp5", "--count", "20000", "--no-synth"], "dp16kd-w7");
    assert_eq!(out.matches("verilator PASS").count(), 2, "{out}");
    // 3 address bits in a 1024-deep primitive, the iterative core with a front stage.
    let out = common::verify(
        &["cordic", "--width", "5", "--iterations", "6", "--rom-iterations", "1", "--guard-bits", "2", "--angle-bits", "7", "--adder", "tree", "--arch", "iterative", "--front-steps", "1", "--target", "ecp5", "--exhaustive", "--no-synth"],
        "dp16kd-w5",
    );
    assert!(out.contains("_fs1_ecp5"), "{out}");
}

#[test]
fn the_block_ram_adds_two_cycles_which_params_json_and_the_header_state() {
    let dir = common::scratch("dp16kd-latency");
    for arch in ["pipelined", "iterative"] {
        let mut latency = Vec::new();
        for target in ["generic", "ecp5"] {
            let out = dir.join(format!("{arch}-{target}"));
            let o = common::run(&["generate", "cordic", "--preset", "paper", "--arch", arch, "--target", target, "--out", out.to_str().unwrap()], None);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let p: Value = serde_json::from_str(&std::fs::read_to_string(out.join("params.json")).unwrap()).unwrap();
            assert_eq!(p["target"], target);
            let name = p["name"].as_str().unwrap();
            let top = std::fs::read_to_string(out.join(format!("{name}.v"))).unwrap();
            assert!(top.lines().any(|l| l.starts_with("//   target ") && l.ends_with(&format!(" = {target}"))), "the header names the target");
            latency.push(p["latency_per_mode"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).collect::<Vec<_>>());
            let models = p["sim_models"].as_array().map(|m| m.len()).unwrap_or(0);
            assert_eq!(models, if target == "ecp5" { 1 } else { 0 }, "the model of the primitive is listed for simulation only");
            let listed = std::fs::read_to_string(out.join(format!("{name}.f"))).unwrap();
            assert!(!listed.lines().any(|l| l == "sim/DP16KD.v"), "the file list is synthesis's: no model");
        }
        // The DP16KD's address and output registers: two cycles more in every mode.
        let more: Vec<u64> = latency[0].iter().zip(&latency[1]).map(|(g, e)| e - g).collect();
        assert!(more.iter().all(|&d| d == 2), "{arch}: {:?} against {:?}", latency[1], latency[0]);
    }
}

#[test]
fn the_target_refuses_what_it_cannot_take_and_the_asic_flows_refuse_it() {
    let o = common::run(&["generate", "cordic", "--preset", "paper", "--target", "ecp5", "--rom-register", "--out", "/nonexistent/x"], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`rom-register`"), "{err}");
    let o = common::run(&["generate", "cordic", "--preset", "paper", "--target", "ecp5", "--clock-gating", "latch", "--out", "/nonexistent/x"], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`target`"), "{err}");
    // At R = 8 the ROM has 2^17 entries: more DP16KDs than the 208 of the largest ECP5.
    let o = common::run(&["generate", "cordic", "--width", "8", "--iterations", "10", "--rom-iterations", "8", "--target", "ecp5", "--out", "/nonexistent/x"], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`target`") && err.contains("208"), "{err}");

    let dir = common::scratch("dp16kd-refusals");
    let pkg = dir.join("pkg");
    assert!(common::run(&["generate", "cordic", "--preset", "paper", "--target", "ecp5", "--out", pkg.to_str().unwrap()], None).status.success());
    let o = common::run(&["report", "timing", "--package", pkg.to_str().unwrap(), "--build", dir.join("t").to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--target generic"), "{err}");
    // Synthesis: generic with the primitives as black boxes; not for iCE40.
    let o = common::run(&["report", "synth", "--package", pkg.to_str().unwrap(), "--no-ecp5", "--build", dir.join("s").to_str().unwrap()], None);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("not for iCE40 (--target ecp5)"), "{out}");
}
