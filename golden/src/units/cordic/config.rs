//! The CORDIC core's one configuration type, its presets, the partial parameters a user
//! gives (command line, files), and the derivation of a faithful configuration from a width.

use serde::{Deserialize, Serialize};

use super::range::PhiRange;


/// How the 4-input sums of one iteration are built. `Tree` and `Compressor` resolve every
/// sum in each iteration and are numerically identical; `Redundant` keeps the state in
/// carry-save form across iterations and resolves it once at the end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AdderStyle {
    Tree,
    Compressor,
    Redundant,
}

/// The rounding modes are the fixed-point primitives' ([`crate::fixed`]); the CORDIC's
/// configuration names them: `rounding` of the final result from F internal fraction bits to
/// W - 1 output bits, `shift_rounding` of the datapath's internal right shifts.
pub use crate::fixed::{Rounding, ShiftRounding};

str_enum!(AdderStyle { Tree = "tree", Compressor = "compressor", Redundant = "redundant" });
str_enum!(Preset { Paper = "paper", Accurate = "accurate" });

/// The named configurations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// The paper's core: 10-bit words, 10 iterations, the first 5 from the ROM, runtime
    /// modes of 6, 8 and 10 iterations, redundant (carry-save) arithmetic.
    Paper,
    /// 16-bit output, faithful (every component within 1 ulp, radians in), derived.
    Accurate,
}

/// Every parameter of a 3D CORDIC core. Build a [`super::Cordic`] from it to validate it and
/// derive its constants; nothing downstream reads a parameter from anywhere else.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CordicConfig {
    /// W: output bits; x, y, z are Q1.(W-1), saturated to [-1, 1 - 2^-(W-1)].
    pub width: u32,
    /// N: iterations of the full-precision mode; also fixes the prescale constants.
    pub iterations: u32,
    /// G: internal guard bits; the datapath keeps F = W - 1 + G fraction bits.
    pub guard_bits: u32,
    /// A: input angle bits, two's complement, full scale = pi.
    pub angle_bits: u32,
    /// Extra fraction bits of the angle residual path (A + this bits in all).
    pub angle_guard_bits: u32,
    /// R: iterations read from the first-iterations ROM (0 = no ROM).
    pub rom_iterations: u32,
    pub adder: AdderStyle,
    /// Rounding of the result to W bits.
    pub rounding: Rounding,
    /// Rounding of the internal shifts.
    pub shift_rounding: ShiftRounding,
    /// What the core does with an elevation beyond +-pi/2 (and whether it has `err`).
    #[serde(default)]
    pub phi_range: PhiRange,
    /// The runtime iteration modes the core is meant to be used at (each in [R, N]); the
    /// hardware accepts any iters in [R, N], these are the ones reports and vectors single out.
    pub modes: Vec<u32>,
    /// Allow a ROM of more than 2^20 entries.
    #[serde(default)]
    pub force_large_rom: bool,
}

impl CordicConfig {
    /// Short stable identifier of the configuration: SHA-256 of its canonical JSON, 16 hex.
    pub fn hash(&self) -> String {
        crate::config_hash(self)
    }

    /// The hash of the datapath the configuration has for inputs within +-pi/2: the
    /// configuration's but for its range handling, which such inputs pass untouched (the same
    /// for `fold`, `clamp` and `unchecked`). A scene's CORDIC trace (the interpolator's core,
    /// unchecked) matches a package's core by it.
    pub fn datapath_hash(&self) -> String {
        CordicConfig { phi_range: super::PhiRange::Unchecked, ..self.clone() }.hash()
    }

    /// Every parameter as (name, value) pairs, names as on the command line.
    pub fn parameters(&self) -> Vec<(&'static str, String)> {
        let (widths, roundings) = shared_parameters([self.width, self.iterations, self.guard_bits, self.angle_bits, self.angle_guard_bits], self.rounding, self.shift_rounding);
        let mut v = widths.to_vec();
        v.push(("rom-iterations", self.rom_iterations.to_string()));
        v.push(("adder", self.adder.to_string()));
        v.extend(roundings);
        v.push(("phi-range", self.phi_range.to_string()));
        v.push(("modes", self.modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(",")));
        v.push(("force-large-rom", self.force_large_rom.to_string()));
        v
    }
}

/// The parameters the 3D CORDIC and the 2D cascade share as (name, value) pairs, names as on
/// the command line: W, N, G, A and the angle guard bits (in that order), and the two
/// roundings.
pub(crate) fn shared_parameters(widths: [u32; 5], rounding: Rounding, shift_rounding: ShiftRounding) -> ([(&'static str, String); 5], [(&'static str, String); 2]) {
    let names = ["width", "iterations", "guard-bits", "angle-bits", "angle-guard-bits"];
    (std::array::from_fn(|i| (names[i], widths[i].to_string())), [("rounding", rounding.to_string()), ("shift-rounding", shift_rounding.to_string())])
}

/// The parameters a user gives a rotation core, any of them missing: the ones the 3D CORDIC
/// and the 2D cascade share (a preset, W, N, G, A, the angle guard bits and both roundings).
/// They are the cascade's whole set ([`crate::cascade::CascadeParams`]); the 3D CORDIC's
/// ([`CordicParams`]) adds its own.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RotationParams {
    pub preset: Option<Preset>,
    pub width: Option<u32>,
    pub iterations: Option<u32>,
    pub guard_bits: Option<u32>,
    pub angle_bits: Option<u32>,
    pub angle_guard_bits: Option<u32>,
    pub rounding: Option<Rounding>,
    pub shift_rounding: Option<ShiftRounding>,
    pub phi_range: Option<PhiRange>,
}

/// Parameters as a user gives them: any may be missing. [`CordicParams::resolve`] fills the
/// gaps from the preset, or derives them for a faithful result, and validates the outcome.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct CordicParams {
    /// The parameters every rotation core takes (given at the top level, as the others).
    #[serde(flatten)]
    pub rotation: RotationParams,
    pub rom_iterations: Option<u32>,
    pub adder: Option<AdderStyle>,
    pub modes: Option<Vec<u32>>,
    #[serde(default)]
    pub force_large_rom: bool,
}

/// A parameter that was not given and was derived, with the reason.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Derived {
    pub param: &'static str,
    pub value: String,
    pub why: String,
}

