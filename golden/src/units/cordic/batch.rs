//! The batch API: many vectors at once, bit-identical to [`Cordic::emulate`].
//!
//! For state and residual words of at most 31 bits (every width up to 16 at the derived guard
//! bits, the `accurate` and `paper` presets among them), vectors are processed in lanes of
//! [`LANES`] as i32 structure-of-arrays, branch-free (decisions, the "iteration beyond iters"
//! pass-through and the carry-save normalization are masks), which the compiler vectorizes;
//! on x86-64 with AVX2 a copy compiled for AVX2 is chosen at run time. The resolved styles
//! (tree, compressor) run one kernel; the redundant style another, which keeps the carry-save
//! pair of each word: the separate shifts of sum and carry, the three 4:2 compressors of each
//! four-operand word, the one of each two-operand word, the normalization after each, and the
//! final resolve, as [`Cordic::step_redundant`] does. A remainder shorter than [`LANES`] runs
//! in a group of 4, 8 or 16 lanes, padded with copies of its last vector (their results
//! dropped), so that short batches (a renderer's spans) run the kernels too. Wider configurations go through the per-vector model.

use super::{AdderStyle, AnglePorts, Cordic, CordicInput, ShiftRounding, U, V, W, X, Y, Z};
use crate::fixed::{round_drop, saturate};

/// Vectors per lane group.
pub const LANES: usize = 16;

/// The iterations a lane group runs: up to the most any of its lanes takes (`iters` clamped
/// to R..=N); the lanes that stop sooner pass through the rest, masked. A group whose lanes
/// all stop early (a sweep of one low mode) skips the iterations none of them runs.
#[inline(always)]
fn lanes_last<const L: usize>(it: &[i32; L]) -> u32 {
    it.iter().copied().max().unwrap_or(0) as u32
}

impl Cordic {
    /// Can the i32 lane kernels run this configuration?
    fn lane_kernel_applies(&self) -> bool {
        self.state_bits() <= 31 && self.residual_bits() <= 31
    }

    /// Many vectors at once; `out` is cleared and filled with one result per input, the same
    /// as [`Cordic::emulate`] gives.
    pub fn emulate_batch(&self, inputs: &[CordicInput], out: &mut Vec<[i64; 3]>) {
        out.clear();
        out.resize(inputs.len(), [0; 3]);
        if !self.lane_kernel_applies() {
            for (o, v) in out.iter_mut().zip(inputs) {
                *o = self.emulate(v.theta, v.phi, v.iters);
            }
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                unsafe { self.batch_avx2(inputs, out) };
                return;
            }
        }
        self.batch_portable(inputs, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn batch_avx2(&self, inputs: &[CordicInput], out: &mut [[i64; 3]]) {
        self.batch_lanes(inputs, out)
    }

    fn batch_portable(&self, inputs: &[CordicInput], out: &mut [[i64; 3]]) {
        self.batch_lanes(inputs, out)
    }

    #[inline(always)]
    fn batch_lanes(&self, inputs: &[CordicInput], out: &mut [[i64; 3]]) {
        let round = self.config().shift_rounding == ShiftRounding::HalfUp;
        let redundant = self.config().adder == AdderStyle::Redundant;
        for (chunk, o) in inputs.chunks(LANES).zip(out.chunks_mut(LANES)) {
            match chunk.len() {
                LANES => self.group::<LANES>(redundant, round, chunk, o),
                1..=4 => self.padded::<4>(redundant, round, chunk, o),
                5..=8 => self.padded::<8>(redundant, round, chunk, o),
                _ => self.padded::<LANES>(redundant, round, chunk, o),
            }
        }
    }

    /// A remainder of fewer than L vectors, padded with copies of its last one to L lanes.
    #[inline(always)]
    fn padded<const L: usize>(&self, redundant: bool, round: bool, chunk: &[CordicInput], o: &mut [[i64; 3]]) {
        let mut padded = [chunk[chunk.len() - 1]; L];
        padded[..chunk.len()].copy_from_slice(chunk);
        let mut po = [[0i64; 3]; L];
        self.group::<L>(redundant, round, &padded, &mut po);
        o.copy_from_slice(&po[..chunk.len()]);
    }

    /// One group of L lanes through its kernel (a direct match, no closure, so that the
    /// kernels inline into the AVX2 copy).
    #[inline(always)]
    fn group<const L: usize>(&self, redundant: bool, round: bool, c: &[CordicInput], out: &mut [[i64; 3]]) {
        match (redundant, round) {
            (false, true) => self.lanes::<true, L>(c, out),
            (false, false) => self.lanes::<false, L>(c, out),
            (true, true) => self.lanes_redundant::<true, L>(c, out),
            (true, false) => self.lanes_redundant::<false, L>(c, out),
        }
    }

    /// The angle path of a lane group up to the ROM (coarse rotation, the first R decisions),
    /// the ROM's state words, and each lane's iterations: (residuals theta, phi, iters, state).
    #[inline(always)]
    fn lane_front<const L: usize>(&self, chunk: &[CordicInput]) -> ([i32; L], [i32; L], [i32; L], [[i32; L]; 6]) {
        let cfg = self.config();
        let mut s = [[0i32; L]; 6];
        let mut rt = [0i32; L];
        let mut rp = [0i32; L];
        let mut it = [0i32; L];
        let (ab, ga, r) = (cfg.angle_bits, cfg.angle_guard_bits, cfg.rom_iterations);
        let ash = 32 - ab;
        let mut idx = [0u32; L];
        for (l, v) in chunk.iter().enumerate() {
            let (th, ph, _) = self.range_input(v.theta, v.phi);
            let (th, ph) = (th as i32, ph as i32);
            let coarse = ((th >> (ab - 1)) ^ (th >> (ab - 2))) & 1;
            let th = ((th ^ (coarse << (ab - 1))) << ash) >> ash;
            rt[l] = th << ga;
            rp[l] = ph << ga;
            idx[l] = (coarse as u32) << (2 * r);
            it[l] = (v.iters.clamp(r, cfg.iterations)) as i32;
        }
        for i in 0..r {
            let a = self.alpha()[i as usize] as i32;
            for l in 0..L {
                let tn = rt[l] >> 31;
                let pn = !(rp[l] >> 31);
                rt[l] = rt[l].wrapping_sub(neg(a, tn));
                rp[l] = rp[l].wrapping_add(neg(a, pn));
                idx[l] |= ((tn & 1) as u32) << i | ((pn & 1) as u32) << (r + i);
            }
        }
        for l in 0..L {
            let e = self.rom().entry(idx[l] as usize);
            for j in 0..6 {
                s[j][l] = e[j] as i32;
            }
        }
        (rt, rp, it, s)
    }

    /// Rounded, saturated outputs of resolved x, y, z lanes.
    #[inline(always)]
    fn lane_outputs<const L: usize>(&self, x: &[i32; L], y: &[i32; L], z: &[i32; L], out: &mut [[i64; 3]]) {
        let cfg = self.config();
        let (g, wd, rm) = (cfg.guard_bits, cfg.width, cfg.rounding);
        for (l, o) in out.iter_mut().enumerate() {
            let f = |v: i32| saturate(round_drop(v as i64, g, rm), wd);
            *o = [f(x[l]), f(y[l]), f(z[l])];
        }
    }

    /// The redundant (carry-save) style over a lane group: [`Cordic::step_redundant`] per
    /// iteration on (sum, carry) pairs, then the resolve. Free `#[inline(always)]` functions,
    /// not closures, so that everything inlines into the AVX2 copy and vectorizes.
    #[inline(always)]
    fn lanes_redundant<const ROUND: bool, const L: usize>(&self, chunk: &[CordicInput], out: &mut [[i64; 3]]) {
        let cfg = self.config();
        let n = self.state_bits();
        let k = Csa { wsh: 32 - n, n, top: 1i32 << (n - 1) };
        let (mut rt, mut rp, it, mut s) = self.lane_front::<L>(chunk);
        let mut c = [[0i32; L]; 6];
        for i in cfg.rom_iterations..lanes_last(&it) {
            let a = self.alpha()[i as usize] as i32;
            let k1 = i.min(31);
            let k2 = (2 * i).min(31);
            let ii = i as i32;
            for l in 0..L {
                let act = ii.wrapping_sub(it[l]) >> 31; // -1 while i < iters
                let tn = rt[l] >> 31;
                let pn = !(rp[l] >> 31);
                rt[l] = rt[l].wrapping_sub(neg(a, tn) & act);
                rp[l] = rp[l].wrapping_add(neg(a, pn) & act);
                let tpn = tn ^ pn;
                let p = |j: usize| (s[j][l], c[j][l]);
                let (x, y, z, u, v, w) = (p(X), p(Y), p(Z), p(U), p(V), p(W));
                let (x1, y1, u1, v1) = (shr2::<ROUND>(x, k1), shr2::<ROUND>(y, k1), shr2::<ROUND>(u, k1), shr2::<ROUND>(v, k1));
                let (x2, y2, u2, v2) = (shr2::<ROUND>(x, k2), shr2::<ROUND>(y, k2), shr2::<ROUND>(u, k2), shr2::<ROUND>(v, k2));
                let (z1, w1) = (shr2::<ROUND>(z, k1), shr2::<ROUND>(w, k1));
                let new = [
                    add4(x, u1, pn, y1, !tn, v2, !tpn, &k),
                    add4(y, v1, pn, x1, tn, u2, tpn, &k),
                    add2(z, w1, !pn, &k),
                    add4(u, x1, !pn, v1, !tn, y2, tpn, &k),
                    add4(v, y1, !pn, u1, tn, x2, !tpn, &k),
                    add2(w, z1, pn, &k),
                ];
                for j in 0..6 {
                    s[j][l] ^= (new[j].0 ^ s[j][l]) & act;
                    c[j][l] ^= (new[j].1 ^ c[j][l]) & act;
                }
            }
        }
        let res = |j: usize| -> [i32; L] { std::array::from_fn(|l| k.wrap(s[j][l].wrapping_add(c[j][l]))) };
        self.lane_outputs(&res(X), &res(Y), &res(Z), out);
    }

    #[inline(always)]
    fn lanes<const ROUND: bool, const L: usize>(&self, chunk: &[CordicInput], out: &mut [[i64; 3]]) {
        let cfg = self.config();
        let n = self.state_bits();
        let wsh = 32 - n;
        let (mut rt, mut rp, it, mut s) = self.lane_front::<L>(chunk);
        for i in cfg.rom_iterations..lanes_last(&it) {
            let a = self.alpha()[i as usize] as i32;
            let k1 = i.min(31);
            let k2 = (2 * i).min(31);
            let ii = i as i32;
            let [sx, sy, sz, su, sv, sw] = &mut s;
            for l in 0..L {
                let act = ii.wrapping_sub(it[l]) >> 31; // -1 while i < iters
                let tn = rt[l] >> 31; // -1: t = -1
                let pn = !(rp[l] >> 31); // -1: p = -1
                rt[l] = rt[l].wrapping_sub(neg(a, tn) & act);
                rp[l] = rp[l].wrapping_add(neg(a, pn) & act);
                let tpn = tn ^ pn;
                let (x, y, z, u, v, w) = (sx[l], sy[l], sz[l], su[l], sv[l], sw[l]);
                let (x1, y1, u1, v1) = (shr::<ROUND>(x, k1), shr::<ROUND>(y, k1), shr::<ROUND>(u, k1), shr::<ROUND>(v, k1));
                let (x2, y2, u2, v2) = (shr::<ROUND>(x, k2), shr::<ROUND>(y, k2), shr::<ROUND>(u, k2), shr::<ROUND>(v, k2));
                let wrap = |v: i32| (v << wsh) >> wsh;
                let nx = wrap(x.wrapping_add(neg(u1, pn)).wrapping_add(neg(y1, !tn)).wrapping_add(neg(v2, !tpn)));
                let ny = wrap(y.wrapping_add(neg(v1, pn)).wrapping_add(neg(x1, tn)).wrapping_add(neg(u2, tpn)));
                let nu = wrap(u.wrapping_add(neg(x1, !pn)).wrapping_add(neg(v1, !tn)).wrapping_add(neg(y2, tpn)));
                let nv = wrap(v.wrapping_add(neg(y1, !pn)).wrapping_add(neg(u1, tn)).wrapping_add(neg(x2, !tpn)));
                let nw = wrap(w.wrapping_add(neg(shr::<ROUND>(z, k1), pn)));
                let nz = wrap(z.wrapping_add(neg(shr::<ROUND>(w, k1), !pn)));
                sx[l] = x ^ ((nx ^ x) & act);
                sy[l] = y ^ ((ny ^ y) & act);
                su[l] = u ^ ((nu ^ u) & act);
                sv[l] = v ^ ((nv ^ v) & act);
                sw[l] = w ^ ((nw ^ w) & act);
                sz[l] = z ^ ((nz ^ z) & act);
            }
        }
        self.lane_outputs(&s[X], &s[Y], &s[Z], out);
    }
}

/// `v` negated where the mask `m` is -1 (two's complement: complement, add one).
#[inline(always)]
fn neg(v: i32, m: i32) -> i32 {
    (v ^ m).wrapping_sub(m)
}

/// Arithmetic shift right by k, rounded half up under ROUND (the `half-up` shift rounding).
#[inline(always)]
fn shr<const ROUND: bool>(v: i32, k: u32) -> i32 {
    if ROUND && k > 0 {
        (v >> k).wrapping_add((v >> (k - 1)) & 1)
    } else {
        v >> k
    }
}

/// The word width of a carry-save lane kernel: sign-extension shift, bits, bit n-1.
struct Csa {
    wsh: u32,
    n: u32,
    top: i32,
}

impl Csa {
    #[inline(always)]
    fn wrap(&self, v: i32) -> i32 {
        (v << self.wsh) >> self.wsh
    }

    /// A full-adder row: (sum, majority << 1 | cin), both wrapped to n bits.
    #[inline(always)]
    fn row(&self, a: i32, b: i32, d: i32, cin: i32) -> (i32, i32) {
        (self.wrap(a ^ b ^ d), self.wrap(((a & b) | (a & d) | (b & d)) << 1 | cin))
    }

    /// A 4:2 compressor of two pairs, the same carry-in in both rows.
    #[inline(always)]
    fn c4(&self, p: (i32, i32), q: (i32, i32), cin: i32) -> (i32, i32) {
        let (s1, c1) = self.row(p.0, p.1, q.0, cin);
        self.row(s1, c1, q.1, cin)
    }

    /// The pair's top three bits summed out of -3..=1: flip bit n-1 of both words.
    #[inline(always)]
    fn norm(&self, (a, b): (i32, i32)) -> (i32, i32) {
        let t = (a >> (self.n - 3)) + (b >> (self.n - 3));
        let m = (((t < -3) | (t > 1)) as i32).wrapping_neg() & self.top;
        (self.wrap(a ^ m), self.wrap(b ^ m))
    }
}

/// Both words of a pair shifted right by k.
#[inline(always)]
fn shr2<const ROUND: bool>(p: (i32, i32), k: u32) -> (i32, i32) {
    (shr::<ROUND>(p.0, k), shr::<ROUND>(p.1, k))
}

/// Both words complemented where the mask is -1 (the +2 of the negation comes in as carry-ins).
#[inline(always)]
fn inv(p: (i32, i32), m: i32) -> (i32, i32) {
    (p.0 ^ m, p.1 ^ m)
}

/// own + (+-b) + (+-d) + (+-e) in carry-save: two 4:2 compressors, then one, then the
/// normalization (as [`Cordic::step_redundant`]'s `add4`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add4(own: (i32, i32), b: (i32, i32), mb: i32, d: (i32, i32), md: i32, e: (i32, i32), me: i32, k: &Csa) -> (i32, i32) {
    let p1 = k.c4(own, inv(b, mb), mb & 1);
    let p2 = k.c4(inv(d, md), inv(e, me), md & 1);
    k.norm(k.c4(p1, p2, me & 1))
}

/// own + (+-b) in carry-save: one 4:2 compressor, then the normalization.
#[inline(always)]
fn add2(own: (i32, i32), b: (i32, i32), mb: i32, k: &Csa) -> (i32, i32) {
    k.norm(k.c4(own, inv(b, mb), mb & 1))
}
