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
pub mod tools;
pub mod vectors;
pub mod verilator;

/// The set-up the three testbenches share (reading the vector file, the VCD dump), spliced
/// into each at its `// @agr-common` line so that a package's testbench stays one file.
pub const TB_COMMON: &str = include_str!("../tb/tb_common.vh");

/// The texture testbenches' vector word (its fields' offsets), spliced into both at their
/// `// @agr-texture-word` line.
pub const TB_TEXTURE_WORD: &str = include_str!("../tb/tb_texture_word.vh");

/// The stream side the three AXI4-Stream testbenches share (random stalls, the state after
/// reset, the held-beat rule), spliced into each at its `// @agr-axis-common` line.
pub const TB_AXIS_COMMON: &str = include_str!("../tb/tb_axis_common.vh");

const AXIS_COMMON_MARKER: &str = "    // @agr-axis-common (testbench/tb/tb_axis_common.vh)\n";
const COMMON_MARKER: &str = "    // @agr-common (testbench/tb/tb_common.vh)\n";
const TEXTURE_WORD_MARKER: &str = "    // @agr-texture-word (testbench/tb/tb_texture_word.vh)\n";

/// A testbench source with [`TB_COMMON`] spliced in at its marker line (and
/// [`TB_TEXTURE_WORD`] at its, if it has one).
fn spliced(source: &str) -> String {
    assert_eq!(source.matches(COMMON_MARKER).count(), 1, "a testbench has one splice marker");
    assert!(source.matches(TEXTURE_WORD_MARKER).count() <= 1);
    assert!(source.matches(AXIS_COMMON_MARKER).count() <= 1);
    source.replacen(COMMON_MARKER, TB_COMMON, 1).replacen(TEXTURE_WORD_MARKER, TB_TEXTURE_WORD, 1).replacen(AXIS_COMMON_MARKER, TB_AXIS_COMMON, 1)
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
        for tb in [&*super::TB_CORDIC, &*super::TB_AXIS, &*super::TB_AXIS_VINTERP, &*super::TB_AXIS_TEXTURE, &*super::TB_VINTERP, &*super::TB_TEXTURE] {
            assert_eq!(tb.matches(super::TB_COMMON).count(), 1);
            assert!(!tb.contains("@agr-common"));
            // The shared tasks are called, and their code is not repeated beside them.
            assert!(tb.contains("agr_read_vectors;\n") && tb.contains("agr_trace;\n"));
            assert_eq!(tb.matches("$readmemh(path").count(), 1);
            assert!(!tb.contains("@agr-texture-word"));
        }
        // Both texture testbenches read the one vector word, the others do not take it.
        for tb in [&*super::TB_AXIS_TEXTURE, &*super::TB_TEXTURE] {
            assert_eq!(tb.matches(super::TB_TEXTURE_WORD).count(), 1);
        }
        assert!(!super::TB_CORDIC.contains(super::TB_TEXTURE_WORD));
        // The AXI4-Stream testbenches hold their shared stream side once, the others not at all.
        for tb in [&*super::TB_AXIS, &*super::TB_AXIS_VINTERP, &*super::TB_AXIS_TEXTURE] {
            assert_eq!(tb.matches(super::TB_AXIS_COMMON).count(), 1);
            assert!(!tb.contains("@agr-axis-common") && tb.contains("agr_axis_step;\n") && tb.contains("agr_axis_check_held("));
        }
        for tb in [&*super::TB_CORDIC, &*super::TB_VINTERP, &*super::TB_TEXTURE] {
            assert!(!tb.contains(super::TB_AXIS_COMMON));
        }
    }
}
