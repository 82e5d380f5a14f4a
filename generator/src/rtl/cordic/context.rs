//! What the CORDIC templates read: one typed context ([`CordicContext`]), built whole from a
//! package ([`CordicRtl::context`]) and handed to tera as it is. The short names are the
//! templates' own (`n` is the state width everywhere in them); each is documented here, the
//! one place they are defined. `<x>1` is always `<x> - 1`, the top bit index of an `<x>`-bit
//! bus.

use std::collections::BTreeMap;

use golden::cordic::{AdderStyle, WORD_NAMES};
use serde::Serialize;

use super::emitter::CordicRtl;
use super::options::{Gating, Resolve, Target};
use crate::rtl::emit::{bits_for, hex_literal, Arch};

/// One term of a 4-input (or 2-input) sum: the shifted operand and the sign that negates it.
#[derive(Serialize)]
pub struct Term {
    /// The shifted operand (`u1` is u >> i, `v2` is v >> 2i).
    op: String,
    /// The decision bit that negates it (`~` inverts).
    neg: &'static str,
}

/// One state word's sum in an iteration, in the golden model's order.
#[derive(Serialize)]
pub struct Sum {
    word: &'static str,
    terms: Vec<Term>,
}

/// One shifter of an iteration.
#[derive(Serialize)]
pub struct Shift {
    word: &'static str,
    /// `1` for the shift by i, `2` for the shift by 2i.
    suffix: &'static str,
    /// The shifter module (`shr`, or the iterative core's `shr1` / `shr2`), its amount port
    /// and what drives it.
    module: &'static str,
    amount_port: &'static str,
    amount: &'static str,
}

/// One iteration stage of the pipelined core.
#[derive(Serialize)]
pub struct Stage {
    /// The stage's number (1 is the first after the ROM).
    k: u32,
    /// The iteration it computes.
    i: u32,
    /// The stage before it.
    prev: u32,
    /// Its elementary angle, as a residual-width literal.
    alpha: String,
    last: bool,
    next_last: bool,
    /// The words it carries on (x, y, z only in the last).
    words: Vec<&'static str>,
}

/// One of the first R iterations computed in the front end (the ROM address decisions).
#[derive(Serialize)]
pub struct Step {
    i: u32,
    alpha: String,
}

/// One front-end pipeline stage of `--front-steps`: the iterations lo..hi.
#[derive(Serialize)]
pub struct FrontStage {
    k: u32,
    lo: u32,
    hi: u32,
    last: bool,
    /// The valid bit that enters it.
    valid_in: String,
    steps: Vec<Step>,
}

/// An elementary angle after the ROM's iterations.
#[derive(Serialize)]
pub struct Alpha {
    i: u32,
    value: String,
}

/// Everything the CORDIC templates read.
#[derive(Serialize)]
pub struct CordicContext {
    /// The package's (and top module's) name; the other modules are `<m>_<part>`.
    m: String,
    /// The elevation range handling.
    #[serde(flatten)]
    range: crate::rtl::range::RangeContext,
    /// Bits of a state word.
    n: u32,
    n1: u32,
    /// Bits of an angle residual.
    rb: u32,
    rb1: u32,
    /// Input angle bits A.
    a: u32,
    a1: u32,
    /// ROM address bits, 2R + 1.
    ab: u32,
    ab1: u32,
    /// Bits of a ROM word.
    rw: u32,
    rw1: u32,
    /// Bits of the runtime iteration count.
    ib: u32,
    ib1: u32,
    /// Bits of a shift amount.
    kb: u32,
    kb1: u32,
    /// Output width W.
    w: u32,
    /// Guard bits G.
    g: u32,
    /// Angle guard bits.
    ga: u32,
    /// Fraction bits of a state word.
    frac: u32,
    /// Iterations read from the ROM, R.
    r: u32,
    /// Iterations N.
    n_iter: u32,
    adder: &'static str,
    rounding: &'static str,
    shift_rounding: &'static str,
    /// The carry-save (redundant) adder: every word a sum and carry pair.
    redundant: bool,
    /// Latch-based clock gating.
    gated: bool,
    /// The pipelined core resolves a vector in the first stage it does not run.
    early: bool,
    /// The front-end stages of `--front-steps`, and the steps per stage.
    fstages: Vec<FrontStage>,
    fk: u32,
    /// The number of front stages (the cycles they add).
    fe: u32,
    /// The last front stage's residuals go nowhere (a pipelined core with no iteration after
    /// the ROM).
    front_rest_unused: bool,
    /// `--rom-register` (with the generic ROM), the ROM in ECP5 block RAM (`--target ecp5`),
    /// and the cycles the ROM's read adds (0, 1 or 2).
    rom_reg: bool,
    bram: bool,
    rr: u32,
    /// The suffixes of a word's parts (`_s`, `_c` for a carry-save pair, else one).
    parts: Vec<&'static str>,
    words: [&'static str; 6],
    /// The ports of an iteration's next state, every part of every word.
    out_ports: Vec<String>,
    all_words: [&'static str; 6],
    state_words: [&'static str; 6],
    out_words: [&'static str; 3],
    /// Top bit of the resolved word before saturation, and the saturation bounds.
    qb1: u32,
    sat_max: String,
    sat_min: String,
    max_hex: String,
    min_hex: String,
    /// Cycles from input to result.
    latency: u32,
    /// The iterative architecture.
    iter_arch: bool,
    /// Bits of the iterative core's iteration counter j, and its largest value.
    jb: u32,
    jb1: u32,
    j_max: u32,
    shifts: Vec<Shift>,
    /// `--iteration-stages 2`.
    split: bool,
    /// `--control-copies` (pipelined).
    copies: bool,
    /// The copies' groups: one per word, `a` for the residuals and iters.
    cgroups: Vec<&'static str>,
    /// The parts of a 4-input sum's two halves, the ports between an iteration's halves, and
    /// the slots that carry x, y, z across a half for a vector that does not run it.
    hparts: Vec<&'static str>,
    h_ports: Vec<String>,
    h_carry: BTreeMap<String, String>,
    s_carry: BTreeMap<String, String>,
    sums: Vec<Sum>,
    /// The first R iterations (the ROM address decisions).
    steps: Vec<Step>,
    /// The elementary angles of iterations R..N.
    alphas: Vec<Alpha>,
    /// The ROM: per entry, the six words as literals.
    rom: Vec<Vec<String>>,
    entries: usize,
    bits: u64,
    /// Per word, the ROM word sign-extended to the state width.
    rom_ext: BTreeMap<&'static str, String>,
    stages: Vec<Stage>,
    /// Iteration stages after the ROM, N - R.
    last: u32,
}

impl CordicRtl {
    /// The templates' context of this package (a module's header and footer are added when it
    /// is emitted).
    pub(super) fn context(&self) -> tera::Context {
        tera::Context::from_serialize(self.template_context()).expect("a CORDIC context serializes")
    }

    /// The typed context of this package.
    pub fn template_context(&self) -> CordicContext {
        let core = &self.core;
        let c = core.config();
        let n = core.state_bits();
        let rb = core.residual_bits();
        let rw = core.rom_word_bits();
        let r = c.rom_iterations;
        let redundant = c.adder == AdderStyle::Redundant;
        let kb = self.shift_bits();
        let ib = core.iters_bits();
        let g = c.guard_bits;
        let qb = n + 1 - g;
        let alpha = |i: u32| hex_literal(core.alpha()[i as usize], rb);
        let fk = self.pipe.front_steps;
        let fstages: Vec<FrontStage> = if fk == 0 {
            Vec::new()
        } else {
            let p = self.front_stages();
            (1..=p)
                .map(|k| {
                    let (lo, hi) = ((k - 1) * fk, (k * fk).min(r));
                    FrontStage {
                        k,
                        lo,
                        hi,
                        last: k == p,
                        valid_in: match (k, self.arch) {
                            (1, Arch::Pipelined) => "in_valid".into(),
                            (1, Arch::Iterative) => "take".into(),
                            _ => format!("fe{}_valid", k - 1),
                        },
                        steps: (lo..hi).map(|i| Step { i, alpha: alpha(i) }).collect(),
                    }
                })
                .collect()
        };
        let parts: Vec<&'static str> = if redundant { vec!["_s", "_c"] } else { vec![""] };
        let out_ports: Vec<String> = WORD_NAMES.iter().flat_map(|w| parts.iter().map(move |p| format!("{w}{p}_next"))).collect();
        // Rotation datapath: the shifted operands and the sums, in the golden model's order.
        // The iterative core shifts by k = R + j (j counts its iterations): the constant R is
        // wiring, and a barrel shifter has only the levels of j.
        let iter_arch = self.arch == Arch::Iterative;
        let sh = |word, suffix, k: &'static str| {
            if iter_arch {
                Shift { word, suffix, module: if suffix == "1" { "shr1" } else { "shr2" }, amount_port: "j", amount: "j" }
            } else {
                Shift { word, suffix, module: "shr", amount_port: "k", amount: k }
            }
        };
        let shifts: Vec<Shift> = ["x", "y", "u", "v", "z", "w"]
            .into_iter()
            .map(|w| sh(w, "1", "k"))
            .chain(["x", "y", "u", "v"].into_iter().map(|w| sh(w, "2", "k2")))
            .collect();
        let j_max = self.iteration_count_max();
        let jb = bits_for(j_max as u64);
        let t = |op: &str, neg: &'static str| Term { op: op.to_string(), neg };
        let sums = vec![
            Sum { word: "x", terms: vec![t("u1", "p_neg"), t("y1", "~t_neg"), t("v2", "~tp_neg")] },
            Sum { word: "y", terms: vec![t("v1", "p_neg"), t("x1", "t_neg"), t("u2", "tp_neg")] },
            Sum { word: "z", terms: vec![t("w1", "~p_neg")] },
            Sum { word: "u", terms: vec![t("x1", "~p_neg"), t("v1", "~t_neg"), t("y2", "tp_neg")] },
            Sum { word: "v", terms: vec![t("y1", "~p_neg"), t("u1", "t_neg"), t("x2", "~tp_neg")] },
            Sum { word: "w", terms: vec![t("z1", "p_neg")] },
        ];
        // --iteration-stages 2: the ports between the two halves of an iteration (x, y, u, v as
        // add4a's partial results, z and w finished), and the slots in which a vector that
        // does not run the stage carries its x, y, z (--resolve output).
        let hparts: Vec<&'static str> = if redundant { vec!["_p0_s", "_p0_c", "_p1_s", "_p1_c"] } else { vec!["_p0", "_p1"] };
        let mut h_ports = Vec::new();
        let mut h_carry = BTreeMap::new();
        let mut s_carry = BTreeMap::new();
        for sum in &sums {
            let four = sum.terms.len() == 3;
            for hp in if four { &hparts } else { &parts } {
                h_ports.push(format!("{}_h{hp}", sum.word));
            }
            if ["x", "y", "z"].contains(&sum.word) {
                for p in &parts {
                    let slot = format!("{}_h{}{p}", sum.word, if four { "_p0" } else { "" });
                    h_carry.insert(slot.clone(), format!("{}{p}", sum.word));
                    s_carry.insert(format!("{}{p}", sum.word), slot);
                }
            }
        }
        let rom: Vec<Vec<String>> = core.rom().entries().iter().map(|e| e.iter().map(|&v| hex_literal(v, rw)).collect()).collect();
        let rom_ext: BTreeMap<&'static str, String> = WORD_NAMES
            .iter()
            .map(|&w| (w, if n == rw { format!("rom_{w}") } else { format!("{{ {{{}{{rom_{w}[{}]}}}}, rom_{w} }}", n - rw, rw - 1) }))
            .collect();
        let count = c.iterations - r;
        let stages: Vec<Stage> = (0..count)
            .map(|j| Stage {
                k: j + 1,
                i: r + j,
                prev: j,
                alpha: alpha(r + j),
                last: j + 1 == count,
                next_last: j + 2 == count,
                words: if j + 1 == count { vec!["x", "y", "z"] } else { WORD_NAMES.to_vec() },
            })
            .collect();
        CordicContext {
            m: self.name.clone(),
            range: crate::rtl::range::RangeContext::of(c.phi_range),
            n,
            n1: n - 1,
            rb,
            rb1: rb - 1,
            a: c.angle_bits,
            a1: c.angle_bits - 1,
            ab: 2 * r + 1,
            ab1: 2 * r,
            rw,
            rw1: rw - 1,
            ib,
            ib1: ib - 1,
            kb,
            kb1: kb - 1,
            w: c.width,
            g,
            ga: c.angle_guard_bits,
            frac: core.frac_bits(),
            r,
            n_iter: c.iterations,
            adder: c.adder.name(),
            rounding: c.rounding.name(),
            shift_rounding: c.shift_rounding.name(),
            redundant,
            gated: self.gating == Gating::Latch,
            early: self.resolve == Resolve::Early,
            fe: fstages.len() as u32,
            front_rest_unused: self.arch == Arch::Pipelined && r == c.iterations,
            fstages,
            fk,
            rom_reg: self.pipe.rom_register && self.pipe.target == Target::Generic,
            bram: self.pipe.target == Target::Ecp5,
            rr: self.pipe.rom_cycles(),
            parts,
            words: WORD_NAMES,
            out_ports,
            all_words: WORD_NAMES,
            state_words: WORD_NAMES,
            out_words: ["x", "y", "z"],
            qb1: qb - 1,
            sat_max: hex_literal((1i64 << (c.width - 1)) - 1, qb),
            sat_min: hex_literal(-(1i64 << (c.width - 1)), qb),
            max_hex: format!("{:x}", (1u64 << (c.width - 1)) - 1),
            min_hex: format!("{:x}", 1u64 << (c.width - 1)),
            latency: self.latency(),
            iter_arch,
            jb,
            jb1: jb - 1,
            j_max,
            shifts,
            split: self.split_iterations(),
            copies: self.arch == Arch::Pipelined && self.pipe.control_copies,
            cgroups: WORD_NAMES.iter().copied().chain(["a"]).collect(),
            hparts,
            h_ports,
            h_carry,
            s_carry,
            sums,
            steps: (0..r).map(|i| Step { i, alpha: alpha(i) }).collect(),
            alphas: (r..c.iterations).map(|i| Alpha { i, value: alpha(i) }).collect(),
            rom,
            entries: core.rom().entries().len(),
            bits: core.rom().bits(),
            rom_ext,
            stages,
            last: count,
        }
    }
}
