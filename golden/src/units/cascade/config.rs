//! The cascade's one configuration type, its presets, the partial parameters a user gives,
//! and the derivation of a faithful configuration from a width (as for the 3D CORDIC).

use serde::{Deserialize, Serialize};

use crate::cordic::{CordicConfig, PhiRange, Rounding, ShiftRounding};

/// Every parameter of a 2D-CORDIC cascade. Build a [`super::Cascade`] from it to validate it
/// and derive its constants; nothing downstream reads a parameter from anywhere else.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CascadeConfig {
    /// W: output bits; x, y, z are Q1.(W-1), saturated to [-1, 1 - 2^-(W-1)].
    pub width: u32,
    /// N: iterations of each of the two 2D cores; also fixes the prescale and the z scale.
    pub iterations: u32,
    /// G: internal guard bits; the datapath keeps F = W - 1 + G fraction bits.
    pub guard_bits: u32,
    /// A: input angle bits, two's complement, full scale = pi.
    pub angle_bits: u32,
    /// Extra fraction bits of the angle residual path (A + this bits in all).
    pub angle_guard_bits: u32,
    /// Rounding of the result to W bits.
    pub rounding: Rounding,
    /// Rounding of the internal shifts.
    pub shift_rounding: ShiftRounding,
    /// What the core does with an elevation beyond +-pi/2 (and whether it has `err`).
    #[serde(default)]
    pub phi_range: PhiRange,
    /// The runtime iteration modes the core is meant to be used at (each in 1..=N): the core
    /// then has an `iters` input and both 2D cores run that many iterations (the others pass
    /// their operands through). Empty: no `iters` input, every vector runs N in each core.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub modes: Vec<u32>,
}

impl CascadeConfig {

    /// The cascade with the widths, iterations, rounding and runtime modes of a 3D CORDIC
    /// configuration (its modes when it has more than N alone; modes below 1 are left out).
    pub fn like(c: &CordicConfig) -> CascadeConfig {
        let modes: Vec<u32> = c.modes.iter().copied().filter(|&m| m >= 1).collect();
        CascadeConfig {
            width: c.width,
            iterations: c.iterations,
            guard_bits: c.guard_bits,
            angle_bits: c.angle_bits,
            angle_guard_bits: c.angle_guard_bits,
            rounding: c.rounding,
            shift_rounding: c.shift_rounding,
            phi_range: c.phi_range,
            modes: if modes == [c.iterations] { Vec::new() } else { modes },
        }
    }

    /// Short stable identifier of the configuration: SHA-256 of its canonical JSON, 16 hex.
    pub fn hash(&self) -> String {
        crate::config_hash(self)
    }

    /// Every parameter as (name, value) pairs, names as on the command line.
    pub fn parameters(&self) -> Vec<(&'static str, String)> {
        let (widths, roundings) = crate::cordic::shared_parameters([self.width, self.iterations, self.guard_bits, self.angle_bits, self.angle_guard_bits], self.rounding, self.shift_rounding);
        let mut v: Vec<(&'static str, String)> = widths.into_iter().chain(roundings).collect();
        v.push(("phi-range", self.phi_range.to_string()));
        if !self.modes.is_empty() {
            v.push(("modes", self.modes.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(",")));
        }
        v
    }
}

/// Parameters as a user gives them: any may be missing. [`CascadeParams::resolve`] fills the
/// gaps from the preset, or derives them for a faithful result, and validates the outcome.
/// They are the parameters every rotation core takes, and the runtime modes.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct CascadeParams {
    /// The parameters every rotation core takes (given at the top level, as the others).
    #[serde(flatten)]
    pub rotation: crate::cordic::RotationParams,
    /// The runtime iteration modes (each in 1..=N); none given: the preset's, else none.
    pub modes: Option<Vec<u32>>,
}

impl From<crate::cordic::RotationParams> for CascadeParams {
    fn from(rotation: crate::cordic::RotationParams) -> CascadeParams {
        CascadeParams { rotation, modes: None }
    }
}

pub use crate::cordic::Derived;

