//! The first-iterations ROM as Lattice ECP5 DP16KD block RAMs (`--target ecp5`): how the
//! entries are laid out over the primitives (data width, banks, columns) and each primitive's
//! INITVAL parameters, all from the golden ROM's contents.
//!
//! An entry is the six words side by side, x in the lowest bits: word k (x, y, z, u, v, w) in
//! bits `[k * rw +: rw]`. Column c of the layout holds bits `[c * width +: width]` of every
//! entry; bank b holds the entries `b * depth ..`, and the ROM's top address bits pick the
//! bank after the read.
//!
//! A DP16KD holds 1024 rows of 18 bits. Row r is bits `[(r % 16) * 20 +: 18]` of
//! `INITVAL_<r / 16>` (320 bits, sixteen 20-bit slots). Read as a stream, the words of a
//! `width`-bit configuration follow each other: word a is stream bits `[a * width +: width]`,
//! stream bit s being bit `s % 18` of row `s / 18`.

use anyhow::{ensure, Result};
use golden::cordic::Rom;
use serde::Serialize;

/// DP16KD primitives of the largest ECP5, the LFE5U-85F.
pub const ECP5_DP16KD_BLOCKS: usize = 208;

/// The read configurations agr uses: data width, address bits, and the lowest bit of the ADA
/// port the address starts at (x18: ADA[13:4], x9: ADA[13:3]).
const CONFIGS: [(u32, u32, u32); 2] = [(18, 10, 4), (9, 11, 3)];

/// INITVAL parameters of a DP16KD, and the rows and bits of one.
pub const INITVALS: usize = 64;
const ROWS_PER_INITVAL: usize = 16;
const ROW_BITS: usize = 18;
const SLOT_BITS: usize = 20;

/// The ROM over DP16KD primitives.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Dp16kdLayout {
    /// Data width of port A: 18 or 9.
    pub width: u32,
    /// Address bits of one primitive (10 or 11), and the ADA bit they start at.
    pub depth_bits: u32,
    pub ada_lsb: u32,
    /// The ROM's address bits, and those that pick the bank (0 with one bank).
    pub address_bits: u32,
    pub bank_bits: u32,
    pub banks: u32,
    pub columns: u32,
    /// Bits of an entry: 6 x the ROM word.
    pub entry_bits: u32,
    /// Every primitive, bank by bank, column by column.
    pub blocks: Vec<Dp16kdBlock>,
}

/// One DP16KD of the layout.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Dp16kdBlock {
    pub bank: u32,
    pub column: u32,
    /// `INITVAL_00` .. `INITVAL_3F`, each with its value as a Verilog literal (`320'h...`).
    pub initvals: Vec<Initval>,
}

/// One INITVAL parameter of a DP16KD.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Initval {
    pub name: String,
    pub value: String,
}

impl Dp16kdLayout {
    /// The layout of `rom` with the fewest primitives (the x9 configuration on a tie: fewer
    /// banks, so less selection after the read); an error when even that does not fit the
    /// largest ECP5.
    pub fn of(rom: &Rom) -> Result<Dp16kdLayout> {
        let entry_bits = 6 * rom.word_bits();
        let address_bits = rom.address_bits();
        let shape = |&(width, depth_bits, ada_lsb): &(u32, u32, u32)| {
            let bank_bits = address_bits.saturating_sub(depth_bits);
            let columns = entry_bits.div_ceil(width);
            (width, depth_bits, ada_lsb, bank_bits, columns, (1u64 << bank_bits) * columns as u64)
        };
        let (width, depth_bits, ada_lsb, bank_bits, columns, blocks) =
            CONFIGS.iter().map(shape).min_by_key(|&(_, _, _, bank_bits, _, blocks)| (blocks, bank_bits)).expect("two configurations");
        ensure!(
            blocks as usize <= ECP5_DP16KD_BLOCKS,
            "invalid parameter `target`: the ROM ({} entries x {entry_bits} bits) needs {blocks} DP16KD block RAMs, more than the {ECP5_DP16KD_BLOCKS} of the largest ECP5 (LFE5U-85F); use --target generic or fewer ROM iterations",
            rom.entries().len()
        );
        let banks = 1u32 << bank_bits;
        let depth = 1usize << depth_bits;
        let mut out = Vec::with_capacity(blocks as usize);
        for bank in 0..banks {
            for column in 0..columns {
                // The block's words, as a stream of bits in row order.
                let mut rows = vec![0u32; INITVALS * ROWS_PER_INITVAL];
                for a in 0..depth {
                    let entry = bank as usize * depth + a;
                    let word = rom.entries().get(entry).map_or(0, |e| column_bits(e, rom.word_bits(), column * width, width));
                    for b in 0..width as usize {
                        let s = a * width as usize + b;
                        rows[s / ROW_BITS] |= ((word >> b) & 1) << (s % ROW_BITS);
                    }
                }
                let initvals = rows.chunks(ROWS_PER_INITVAL).enumerate().map(|(i, r)| Initval { name: initval_name(i), value: initval_literal(r) }).collect();
                out.push(Dp16kdBlock { bank, column, initvals });
            }
        }
        Ok(Dp16kdLayout { width, depth_bits, ada_lsb, address_bits, bank_bits, banks, columns, entry_bits, blocks: out })
    }
}

/// The name of the DP16KD's INITVAL parameter `i` (`INITVAL_00` .. `INITVAL_3F`).
pub fn initval_name(i: usize) -> String {
    format!("INITVAL_{i:02X}")
}

/// Bits `[lo +: width]` of an entry whose six words are `word_bits` wide, x lowest (bits past
/// the entry are 0).
fn column_bits(entry: &[i64; 6], word_bits: u32, lo: u32, width: u32) -> u32 {
    let mask = (1u64 << word_bits) - 1;
    (0..width).fold(0u32, |acc, b| {
        let bit = lo + b;
        let k = (bit / word_bits) as usize;
        let v = if k < 6 { ((entry[k] as u64 & mask) >> (bit % word_bits)) & 1 } else { 0 };
        acc | ((v as u32) << b)
    })
}

/// Sixteen 18-bit rows as one INITVAL literal: row i in the 20-bit slot i, the top two bits of
/// every slot 0.
fn initval_literal(rows: &[u32]) -> String {
    let mut bits = vec![false; ROWS_PER_INITVAL * SLOT_BITS];
    for (i, &row) in rows.iter().enumerate() {
        for b in 0..ROW_BITS {
            bits[i * SLOT_BITS + b] = (row >> b) & 1 == 1;
        }
    }
    let hex: String = bits.chunks(4).rev().map(|n| char::from_digit(n.iter().rev().fold(0, |acc, &b| acc * 2 + b as u32), 16).expect("a nibble")).collect();
    format!("{}'h{hex}", ROWS_PER_INITVAL * SLOT_BITS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use golden::cordic::{Cordic, Preset};

    #[test]
    fn the_paper_rom_takes_ten_x9_blocks_and_the_accurate_one_ten_x18_blocks() {
        let paper = Dp16kdLayout::of(Cordic::preset(Preset::Paper).rom()).unwrap();
        // 2048 entries x 90 bits: x9 needs 1 bank x 10 columns, x18 2 banks x 5.
        assert_eq!((paper.width, paper.banks, paper.columns, paper.blocks.len()), (9, 1, 10, 10));
        let accurate = Dp16kdLayout::of(Cordic::preset(Preset::Accurate).rom()).unwrap();
        // 512 entries x 168 bits: x18 needs 10 columns, x9 19.
        assert_eq!((accurate.width, accurate.banks, accurate.columns), (18, 1, 10));
    }

    #[test]
    fn an_initval_slot_holds_its_row_in_the_low_18_bits() {
        let mut rows = vec![0u32; 16];
        rows[0] = 0x3ffff;
        rows[15] = 1;
        let lit = initval_literal(&rows);
        // Slot 15 starts at bit 300: hex digit 75 from the right, value 1; slot 0 is the low
        // 18 bits: 0x3ffff.
        assert_eq!(lit.len(), "320'h".len() + 80);
        assert!(lit.ends_with("3ffff"), "{lit}");
        assert!(lit.starts_with("320'h00001"), "{lit}");
    }
}
