//! The first-iterations ROM (paper section 5.4, Table 2) in two layouts.
//!
//! The state after the first R iterations depends only on the coarse-rotation flag and on the
//! decisions p_0..p_(R-1), t_0..t_(R-1), so it can be read from a table instead of computed.
//! Every entry is computed by running those iterations bit-exactly through the model's own
//! datapath ([`super::Cordic::step_resolved`] / [`super::Cordic::step_redundant`]), so the table
//! and the iterations cannot disagree.
//!
//! * Full layout (the paper's): 2^(2R+1) entries x 6 words, address
//!   `{coarse, p_neg[R-1..0], t_neg[R-1..0]}`.
//! * Packed layout (the symmetry of NOTES.md): the coarse flag only negates x, y, u, v, and
//!   (z, w) depend on the p decisions alone. So an (x, y, u, v) table of 2^(2R) entries
//!   addressed by `{p_neg, t_neg}`, a (z, w) table of 2^R entries addressed by `p_neg`, and a
//!   negation of four words when the coarse flag is set: the same results in about a third
//!   of the bits.

use super::limits::{U, V, W, X, Y, Z};

/// The full-layout ROM: entry `index` is the resolved state (x, y, z, u, v, w) after R
/// iterations, with the coarse negation applied.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Rom {
    rom_iterations: u32,
    word_bits: u32,
    entries: Vec<[i64; 6]>,
}

impl Rom {
    /// The ROM of `rom_iterations` (R) whose entry at each address is `entry(address)`, words
    /// of `word_bits` bits (the model computes the entries: [`super::Cordic::new`]).
    pub(crate) fn build(rom_iterations: u32, word_bits: u32, entry: impl Fn(usize) -> [i64; 6]) -> Rom {
        let entries = (0..1usize << (2 * rom_iterations + 1)).map(entry).collect();
        Rom { rom_iterations, word_bits, entries }
    }

    /// The state read at an address.
    #[inline(always)]
    pub fn entry(&self, index: usize) -> [i64; 6] {
        self.entries[index]
    }
    /// All entries, by address.
    pub fn entries(&self) -> &[[i64; 6]] {
        &self.entries
    }
    /// Address bits: 2R + 1.
    pub fn address_bits(&self) -> u32 {
        2 * self.rom_iterations + 1
    }
    /// Bits of one word.
    pub fn word_bits(&self) -> u32 {
        self.word_bits
    }
    /// Total bits of the full layout: entries x 6 x word bits.
    pub fn bits(&self) -> u64 {
        self.entries.len() as u64 * 6 * self.word_bits as u64
    }
    /// The same contents in the packed layout.
    pub fn packed(&self) -> PackedRom {
        let r = self.rom_iterations;
        let half = 1usize << (2 * r);
        let xyuv = (0..half).map(|i| {
            let e = self.entries[i];
            [e[X], e[Y], e[U], e[V]]
        });
        let zw = (0..1usize << r).map(|p| {
            let e = self.entries[p << r];
            [e[Z], e[W]]
        });
        PackedRom { rom_iterations: r, word_bits: self.word_bits, xyuv: xyuv.collect(), zw: zw.collect() }
    }
}

/// The packed layout: (x, y, u, v) by `{p_neg, t_neg}`, (z, w) by `p_neg`, coarse negates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PackedRom {
    rom_iterations: u32,
    word_bits: u32,
    /// 2^(2R) entries of (x, y, u, v).
    pub xyuv: Vec<[i64; 4]>,
    /// 2^R entries of (z, w).
    pub zw: Vec<[i64; 2]>,
}

impl PackedRom {
    /// The state for a full-layout address, reconstructed from the packed tables.
    pub fn lookup(&self, index: usize) -> [i64; 6] {
        let r = self.rom_iterations;
        let coarse = (index >> (2 * r)) & 1 == 1;
        let low = index & ((1usize << (2 * r)) - 1);
        let [x, y, u, v] = self.xyuv[low];
        let [z, w] = self.zw[low >> r];
        let s = if coarse { -1 } else { 1 };
        let mut e = [0i64; 6];
        e[X] = s * x;
        e[Y] = s * y;
        e[U] = s * u;
        e[V] = s * v;
        e[Z] = z;
        e[W] = w;
        e
    }
    /// Total bits: (4 x 2^(2R) + 2 x 2^R) x word bits.
    pub fn bits(&self) -> u64 {
        (self.xyuv.len() as u64 * 4 + self.zw.len() as u64 * 2) * self.word_bits as u64
    }
}
