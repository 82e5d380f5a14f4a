//! The batch API: many vectors at once, bit-identical to [`Cordic::emulate`].
//!
//! For the resolved adder styles with state and residual words of at most 31 bits (every
//! width up to 16 at the derived guard bits, the `accurate` preset among them), vectors are
//! processed in lanes of [`LANES`] as i32 structure-of-arrays, branch-free (decisions and the
//! "iteration beyond iters" pass-through are masks), which the compiler vectorizes; on x86-64
//! with AVX2 a copy compiled for AVX2 is chosen at run time. Everything else (and any
//! remainder) goes through the per-vector model.

use super::{AdderStyle, Cordic, CordicInput, ShiftRounding};
use crate::fixed::{round_drop, saturate};

/// Vectors per lane group.
pub const LANES: usize = 16;

impl Cordic {
    /// Can the i32 lane kernel run this configuration?
    fn lane_kernel_applies(&self) -> bool {
        self.config().adder != AdderStyle::Redundant && self.state_bits() <= 31 && self.residual_bits() <= 31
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
        for (chunk, o) in inputs.chunks(LANES).zip(out.chunks_mut(LANES)) {
            if chunk.len() < LANES {
                for (o, v) in o.iter_mut().zip(chunk) {
                    *o = self.emulate(v.theta, v.phi, v.iters);
                }
            } else if round {
                self.lanes::<true>(chunk, o);
            } else {
                self.lanes::<false>(chunk, o);
            }
        }
    }

    #[inline(always)]
    fn lanes<const ROUND: bool>(&self, chunk: &[CordicInput], out: &mut [[i64; 3]]) {
        let cfg = self.config();
        let n = self.state_bits();
        let wsh = 32 - n;
        let mut s = [[0i32; LANES]; 6];
        let mut rt = [0i32; LANES];
        let mut rp = [0i32; LANES];
        let mut it = [0i32; LANES];
        #[inline(always)]
        fn neg(v: i32, m: i32) -> i32 {
            (v ^ m).wrapping_sub(m)
        }
        // Angle path up to the ROM, lane-parallel: coarse rotation, the first R decisions.
        let (ab, ga, r) = (cfg.angle_bits, cfg.angle_guard_bits, cfg.rom_iterations);
        let ash = 32 - ab;
        let mut idx = [0u32; LANES];
        for (l, v) in chunk.iter().enumerate() {
            let th = ((v.theta as i32) << ash) >> ash;
            let ph = ((v.phi as i32) << ash) >> ash;
            let coarse = ((th >> (ab - 1)) ^ (th >> (ab - 2))) & 1;
            let th = ((th ^ (coarse << (ab - 1))) << ash) >> ash;
            rt[l] = th << ga;
            rp[l] = ph << ga;
            idx[l] = (coarse as u32) << (2 * r);
            it[l] = (v.iters.clamp(r, cfg.iterations)) as i32;
        }
        for i in 0..r {
            let a = self.alpha()[i as usize] as i32;
            for l in 0..LANES {
                let tn = rt[l] >> 31;
                let pn = !(rp[l] >> 31);
                rt[l] = rt[l].wrapping_sub(neg(a, tn));
                rp[l] = rp[l].wrapping_add(neg(a, pn));
                idx[l] |= ((tn & 1) as u32) << i | ((pn & 1) as u32) << (r + i);
            }
        }
        for l in 0..LANES {
            let e = self.rom().entry(idx[l] as usize);
            for j in 0..6 {
                s[j][l] = e[j] as i32;
            }
        }
        #[inline(always)]
        fn shr<const ROUND: bool>(v: i32, k: u32) -> i32 {
            if ROUND && k > 0 {
                (v >> k).wrapping_add((v >> (k - 1)) & 1)
            } else {
                v >> k
            }
        }
        for i in cfg.rom_iterations..cfg.iterations {
            let a = self.alpha()[i as usize] as i32;
            let k1 = i.min(31);
            let k2 = (2 * i).min(31);
            let ii = i as i32;
            let [sx, sy, sz, su, sv, sw] = &mut s;
            for l in 0..LANES {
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
        let (g, wd, rm) = (cfg.guard_bits, cfg.width, cfg.rounding);
        for (l, o) in out.iter_mut().enumerate() {
            let f = |v: i32| saturate(round_drop(v as i64, g, rm), wd);
            *o = [f(s[0][l]), f(s[1][l]), f(s[2][l])];
        }
    }
}
