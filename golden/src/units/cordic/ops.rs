//! Operation counts per vector, counted from the datapath the model (and the generated RTL)
//! builds, beside the paper's printed figures.

use serde::Serialize;

use super::{AdderStyle, Cordic, Rounding};

/// Operations one vector costs at a given iteration count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct OpCounts {
    pub iters: u32,
    /// Iterations computed by the datapath (the others come from the ROM).
    pub iterations_computed: u32,
    /// Two-input additions in the paper's sense: 4 x 3 + 2 x 1 = 14 per iteration.
    pub additions: u32,
    /// Carry-propagate adders in the state datapath (per vector, including the final ones).
    pub carry_propagate_adders: u32,
    /// Carry-save (full-adder) rows.
    pub carry_save_rows: u32,
    /// Shifted operands (nonzero shift amounts), per word of the state (both words of a carry-save pair).
    pub shifts: u32,
    /// Add/subtracts of the angle residual path (2 per iteration, the ROM's included).
    pub angle_add_sub: u32,
}

impl Cordic {
    /// Operation counts of one vector that runs `iters` iterations.
    pub fn op_counts(&self, iters: u32) -> OpCounts {
        let c = self.config();
        let iters = self.effective_iters(iters);
        let computed = iters - c.rom_iterations;
        let (cpa_per, csa_per) = match c.adder {
            // 4 four-input sums of 3 adders, 2 two-input sums of 1.
            AdderStyle::Tree => (4 * 3 + 2, 0),
            // 4 x (4:2 compressor = 2 rows, 1 CPA), 2 x 1 CPA.
            AdderStyle::Compressor => (4 + 2, 4 * 2 + 0),
            // 4 x (3 compressors = 6 rows), 2 x (1 compressor = 2 rows); no CPA.
            AdderStyle::Redundant => (0, 4 * 6 + 2 * 2),
        };
        let words = if c.adder == AdderStyle::Redundant { 2 } else { 1 };
        let shifts: u32 = (c.rom_iterations..iters).map(|i| if i == 0 { 0 } else { 10 * words }).sum();
        let rounding = if c.guard_bits > 0 && c.rounding != Rounding::Truncate { 3 } else { 0 };
        let resolve = if c.adder == AdderStyle::Redundant { 3 } else { 0 };
        OpCounts {
            iters,
            iterations_computed: computed,
            additions: 14 * computed,
            carry_propagate_adders: cpa_per * computed + resolve + rounding,
            carry_save_rows: csa_per * computed,
            shifts,
            angle_add_sub: 2 * iters,
        }
    }
}
