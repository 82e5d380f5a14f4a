//! Golden-vector files, the self-checking Verilog testbenches, and the runners that build and
//! run a generated package on Verilator and Icarus Verilog, lint it with Verilator and
//! synthesize it with Yosys.
//!
//! This crate takes a package folder (as `agr generate` writes it, described by its
//! `params.json`) and a vector file; it never calls the generator.

pub mod ecp5;
pub mod files;
pub mod package;
pub mod params;
pub mod power;
pub mod sim;
pub mod sta;
pub mod testbenches;
pub mod tools;
pub mod vectors;
pub mod verilator;

/// The set-up every testbench shares (reading the vector file, the VCD dump, the stalls'
/// LFSR, the end of a run), spliced into each at its `// @agr-common` line so that a
/// package's testbench stays one file.
pub const TB_COMMON: &str = include_str!("../tb/tb_common.vh");

/// What the clock-enable testbenches of the CORDIC and the interpolator share (clock, reset
/// and clock enable, the reset check, the clock-enable stalls), spliced into both at their
/// `// @agr-ce-common` line.
pub const TB_CE_COMMON: &str = include_str!("../tb/tb_ce_common.vh");

/// What the texture testbenches share (the filter's parameters, the vector word's fields,
/// the filter clocks), spliced into both at their `// @agr-texture-common` line.
pub const TB_TEXTURE_COMMON: &str = include_str!("../tb/tb_texture_common.vh");

/// The rotation cores' vector word (the CORDIC's and the cascade's), spliced into their
/// testbench and their AXI4-Stream wrappers' at the `// @agr-cordic-word` line.
pub const TB_CORDIC_WORD: &str = include_str!("../tb/tb_cordic_word.vh");

/// The interpolator testbenches' vector word (its fields' offsets), spliced into both at
/// their `// @agr-vinterp-word` line.
pub const TB_VINTERP_WORD: &str = include_str!("../tb/tb_vinterp_word.vh");

/// The stream side the three AXI4-Stream testbenches share (random stalls, the state after
/// reset, the held-beat rule, the payload sampled at the edge), spliced into each at its
/// `// @agr-axis-common` line.
pub const TB_AXIS_COMMON: &str = include_str!("../tb/tb_axis_common.vh");

/// Each shared part with the marker line a testbench holds where it goes (once at most, and
/// [`TB_COMMON`]'s in every testbench).
const SPLICES: [(&str, &str); 6] = [
    ("    // @agr-common (testbench/tb/tb_common.vh)\n", TB_COMMON),
    ("    // @agr-ce-common (testbench/tb/tb_ce_common.vh)\n", TB_CE_COMMON),
    ("    // @agr-texture-common (testbench/tb/tb_texture_common.vh)\n", TB_TEXTURE_COMMON),
    ("    // @agr-vinterp-word (testbench/tb/tb_vinterp_word.vh)\n", TB_VINTERP_WORD),
    ("    // @agr-cordic-word (testbench/tb/tb_cordic_word.vh)\n", TB_CORDIC_WORD),
    ("    // @agr-axis-common (testbench/tb/tb_axis_common.vh)\n", TB_AXIS_COMMON),
];

/// A testbench source with each shared part spliced in at its marker line.
fn spliced(source: &str) -> String {
    assert_eq!(source.matches(SPLICES[0].0).count(), 1, "a testbench has the common splice marker");
    SPLICES.iter().fold(source.to_string(), |s, (marker, text)| {
        assert!(s.matches(marker).count() <= 1, "a splice marker stands once");
        s.replacen(marker, text, 1)
    })
}

/// The self-checking testbench of the CORDIC cores (both architectures).
pub static TB_CORDIC: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_cordic.v")));
/// The self-checking testbench of the AXI4-Stream wrappers of the CORDIC and the cascade.
pub static TB_AXIS: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_axis.v")));
/// The self-checking testbench of the vector interpolator's AXI4-Stream wrapper.
pub static TB_AXIS_VINTERP: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_axis_vinterp.v")));
/// The testbench of the texture filter's AXI4-Stream wrapper.
pub static TB_AXIS_TEXTURE: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_axis_texture.v")));
/// The self-checking testbench of the vector interpolator.
pub static TB_VINTERP: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_vinterp.v")));
/// The self-checking testbench of the dual bilinear texture filter.
pub static TB_TEXTURE: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| spliced(include_str!("../tb/tb_texture.v")));

#[cfg(test)]
mod tests {
    #[test]
    fn every_testbench_holds_the_shared_set_up_once_and_no_marker() {
        let all = [&*super::TB_CORDIC, &*super::TB_AXIS, &*super::TB_AXIS_VINTERP, &*super::TB_AXIS_TEXTURE, &*super::TB_VINTERP, &*super::TB_TEXTURE];
        for tb in all {
            assert_eq!(tb.matches(super::TB_COMMON).count(), 1);
            assert!(!tb.contains("// @agr-"), "a splice marker left");
            // The shared tasks are called, and their code is not repeated beside them.
            assert!(tb.contains("agr_begin;\n") && tb.contains("agr_lfsr_step;\n"));
            assert_eq!(tb.matches("$readmemh(path").count(), 1);
            assert_eq!(tb.matches("lfsr = {lfsr[30:0]").count(), 1);
        }
        // Each other shared part stands exactly in the testbenches that take it.
        let takes = [
            (super::TB_TEXTURE_COMMON, [false, false, false, true, false, true]),
            (super::TB_VINTERP_WORD, [false, false, true, false, true, false]),
            (super::TB_AXIS_COMMON, [false, true, true, true, false, false]),
            (super::TB_CE_COMMON, [true, false, false, false, true, false]),
            (super::TB_CORDIC_WORD, [true, true, false, false, false, false]),
        ];
        for (part, which) in takes {
            for (tb, takes) in all.iter().zip(which) {
                assert_eq!(tb.matches(part).count(), takes as usize);
            }
        }
        for tb in [&*super::TB_AXIS, &*super::TB_AXIS_VINTERP, &*super::TB_AXIS_TEXTURE] {
            assert!(tb.contains("agr_axis_check_held("));
        }
    }
}
