//! The options of a CORDIC package beyond the core's parameters: how registers with an enable
//! are clocked ([`Gating`]), where the pipelined core resolves a vector that stops early
//! ([`Resolve`]), its extra pipeline registers ([`Pipelining`]) and the device its ROM is
//! written for ([`Target`]).

use serde::Serialize;

/// How registers with an enable are clocked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gating {
    /// A multiplexer in front of each flip-flop (FPGA-friendly; the clock still reaches it).
    #[default]
    None,
    /// A latch-based clock gate per register group (`<name>_icg`), for ASIC targets whose
    /// library has no enable flip-flop: held registers get no clock at all.
    Latch,
}

golden::str_enum!(Gating { None = "none", Latch = "latch" });

/// Where the pipelined core resolves (adds the carry-save pair, rounds, saturates) the state of
/// a vector that runs fewer than N iterations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum Resolve {
    /// In the first stage the vector does not run, by a finish of that stage's own; the stages
    /// after it carry the W-bit result (3W bits instead of the 6(W + G + 1)-bit state): the
    /// lower modes switch far less, for one finish per stage more area.
    #[default]
    Early,
    /// In the output stage only: every stage carries the finished state on (the smaller core).
    Output,
}

golden::str_enum!(Resolve { Early = "early", Output = "output" });

impl Resolve {
    /// What a package's default name gets appended: `_ro` for `output`, nothing for the default.
    pub fn name_suffix(self) -> &'static str {
        match self {
            Resolve::Early => "",
            Resolve::Output => "_ro",
        }
    }
}

impl Gating {
    /// What a gated package's default name gets appended (`_cg`), nothing otherwise.
    pub fn name_suffix(self) -> &'static str {
        match self {
            Gating::None => "",
            Gating::Latch => "_cg",
        }
    }
}

/// The device the ROM is written for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// A `case` ROM any synthesis tool maps (to logic, or to block RAM behind
    /// `--rom-register`); every flow and the gate-level power flow take it.
    #[default]
    Generic,
    /// Lattice ECP5: the ROM as DP16KD block RAM primitives with their output register on
    /// (`REGMODE_A = "OUTREG"`), which no synthesis tool infers: two cycles from the address
    /// to the words, the RAM's clock-to-output apart from the logic after it. The package
    /// carries a behavioural model of the primitive for simulation.
    Ecp5,
}

golden::str_enum!(Target { Generic = "generic", Ecp5 = "ecp5" });

impl Target {
    /// What a package's default name gets appended: `_ecp5`, nothing for the default.
    pub fn name_suffix(self) -> &'static str {
        match self {
            Target::Generic => "",
            Target::Ecp5 => "_ecp5",
        }
    }
}

/// The core's extra pipeline registers: what trades cycles of latency for a shorter
/// clock period (every choice bit-exact with the same golden model; only the latency changes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pipelining {
    /// The angle recoding in front of the ROM in pipeline stages of this many angle steps each
    /// (0: all R steps in the ROM's cycle): ceil(R / K) cycles more of latency (and of the
    /// iterative core's interval), one chain of K residual adders per cycle, and a registered
    /// ROM address.
    pub front_steps: u32,
    /// Register the ROM's output before stage 0 (a block RAM's read register): one cycle
    /// more, the RAM's clock-to-output apart from stage 1's logic.
    pub rom_register: bool,
    /// Pipeline stages per iteration, 1 or 2. With 2 the shifts and the first adder levels of
    /// an iteration take one cycle and its last adder level the next (N - R cycles more).
    pub iteration_stages: u32,
    /// Each stage's control bits (valid, live; run and continue between an iteration's two
    /// halves) and decision signs as one register per word they steer, so that no control net
    /// drives more than one word's operands (FPGA routing; a few flip-flops more per stage, no
    /// cycle more).
    pub control_copies: bool,
    /// The device the ROM is written for (with `ecp5` the ROM's read takes two cycles).
    pub target: Target,
}

impl Default for Pipelining {
    fn default() -> Pipelining {
        Pipelining { front_steps: 0, rom_register: false, iteration_stages: 1, control_copies: false, target: Target::Generic }
    }
}

impl Pipelining {
    /// What a package's default name gets appended: `_fs<K>` for the front-end stages, `_rr`
    /// for the ROM read register, `_is2` for two stages per iteration, `_cc` for the control
    /// copies, `_ecp5` for the ECP5 block RAM ROM.
    pub fn suffix(&self) -> String {
        let fs = if self.front_steps > 0 { format!("_fs{}", self.front_steps) } else { String::new() };
        let is = if self.iteration_stages > 1 { format!("_is{}", self.iteration_stages) } else { String::new() };
        fs + if self.rom_register { "_rr" } else { "" } + &is + if self.control_copies { "_cc" } else { "" } + self.target.name_suffix()
    }

    /// The cycles the ROM's read adds to the latency: 0 for the `case` ROM (read in the
    /// cycle of its address), 1 with its read register, 2 for the DP16KD (its address and
    /// output registers).
    pub fn rom_cycles(&self) -> u32 {
        match self.target {
            Target::Ecp5 => 2,
            Target::Generic => self.rom_register as u32,
        }
    }
}
