//! The deterministic worst-case error bound of a configuration (in the style of FloPoCo's
//! error analyses): a recurrence over the iterations that adds up every source of error.
//!
//! For a vector that runs `iters` iterations, against the f64 unit vector at the binary input
//! angles, every output component is within
//!
//! ```text
//! d = |M - 1|                 scale: the prescale of N (rounded to F bits) times the
//!                             gain prod (1 + 2^-2i) of the iters iterations run
//!   + sqrt(e_theta^2 + e_phi^2)  angle: e is the worst final residual of the angle path (interval
//!                             recurrence B' = max(alpha_i, B - alpha_i) from B = pi/2) plus the
//!                             quantization of the elementary angles, sum |alpha_q - alpha|; the
//!                             gradients of x and y have norm <= 1, so by the mean value theorem
//!                             |dx| <= |(d theta, d phi)|; for z only e_phi
//!   + E 2^-F                  datapath rounding: E' = g_i E + e_i, the Euclidean norm of the
//!                             state error, g_i = 1 + 2^-2i (x, y, u, v) or sqrt of it (z, w), e_i
//!                             the new shift rounding of iteration i: 3 (x..v) or 1 (z, w) shifted
//!                             terms per component, each below 1 internal ulp per word truncated
//!                             (1/2 rounded), two words each in carry-save form
//! ```
//!
//! plus the output rounding (1 - 2^-G ulp truncated, 1/2 ulp rounded); and never less than 1
//! ulp, because a result of exactly 1.0 saturates to 1 - 2^-(W-1). With angles given in
//! radians, the input quantization (half an angle step on each angle) adds to e_theta and
//! e_phi. A relative margin of 1e-9 covers the f64 evaluation of the reference itself.

use crate::cordic::AnglePorts;
use serde::Serialize;

use super::{AdderStyle, Cordic, Rounding, ShiftRounding};

/// Relative safety margin for the f64 evaluation of reference and bound.
pub const F64_MARGIN: f64 = 1e-9;

/// The error bound of one iteration mode, with its parts (radians or real units): of the 3D
/// CORDIC's ([`super::Cordic::bound`]) and of the 2D cascade's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorBound {
    /// Iterations run.
    pub iters: u32,
    /// Worst final angle residual (each angle), radians.
    pub residual: f64,
    /// Sum of the quantization errors of the elementary angles used, radians.
    pub alpha_quantization: f64,
    /// Scale error |M - 1| of the (x, y) group and of z.
    pub scale_xy: f64,
    pub scale_z: f64,
    /// Datapath rounding error of the (x, y) components and of z (real units).
    pub rounding_xy: f64,
    pub rounding_z: f64,
    /// Output rounding (of x and y, and of z unless said apart), ulps.
    pub output_rounding_ulps: f64,
    /// Output rounding of z where it differs from x's and y's, ulps (the 2D cascade's z
    /// keeps more guard bits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_rounding_z_ulps: Option<f64>,
    /// The bound for binary-angle inputs, ulps of the output.
    pub ulps: f64,
    /// The bound for radian inputs (adds the input quantization), ulps.
    pub radians_ulps: f64,
    /// Every component within 1 ulp of the reference at the radian input (before the margin).
    pub faithful: bool,
}

/// A bound's totals from `d`, the worst error in output ulps for a given angle error: at the
/// binary-angle input (`angle`: the final residual and the elementary angles' quantization)
/// and at the radian input (`input_quant` more), each with the f64 margin; and whether the
/// latter is within 1 ulp before the margin (faithful).
pub(crate) fn totals(angle: f64, input_quant: f64, d: impl Fn(f64) -> f64) -> (f64, f64, bool) {
    let margin = 1.0 + F64_MARGIN;
    (d(angle) * margin, d(angle + input_quant) * margin, d(angle + input_quant) <= 1.0)
}

/// The worst error, in output ulps, of rounding away `dropped` fraction bits: 1 - 2^-dropped
/// truncated, 1/2 rounded to nearest, none when nothing is dropped.
pub fn output_rounding_ulps(rounding: Rounding, dropped: u32) -> f64 {
    if dropped == 0 {
        return 0.0;
    }
    match rounding {
        Rounding::Truncate => 1.0 - 0.5f64.powi(dropped as i32),
        Rounding::HalfUp | Rounding::HalfEven => 0.5,
    }
}

impl Cordic {
    /// The worst-case error bound when a vector runs `iters` iterations (clamped to R..=N).
    pub fn bound(&self, iters: u32) -> ErrorBound {
        let cfg = self.config();
        let iters = self.effective_iters(iters);
        let unit = self.residual_unit();
        let ulp_int = 0.5f64.powi(self.frac_bits() as i32);
        let ulp_out = self.ulp();
        // Angle path: worst final residual and elementary-angle quantization.
        let mut b = (1i64 << (self.residual_bits() - 2)) as f64; // pi/2 in residual units
        for &a in &self.alpha()[..iters as usize] {
            b = (a as f64).max(b - a as f64);
        }
        let quant = self.alpha_quantization(iters);
        let residual = b * unit;
        // Scale.
        let (gxy, gz) = super::gains(iters);
        let scale_xy = (self.c2() as f64 * ulp_int * gxy - 1.0).abs();
        let scale_z = (self.c1() as f64 * ulp_int * gz - 1.0).abs();
        // Datapath rounding.
        let words = if cfg.adder == AdderStyle::Redundant { 2.0 } else { 1.0 };
        let tau = match cfg.shift_rounding {
            ShiftRounding::Truncate => 1.0,
            ShiftRounding::HalfUp => 0.5,
        } * words;
        let (mut exy, mut ez) = (0.0f64, 0.0f64);
        for i in 0..iters {
            let g = 1.0 + 0.25f64.powi(i as i32);
            let new = if i == 0 { (0.0, 0.0) } else { (2.0 * 3.0 * tau, std::f64::consts::SQRT_2 * tau) };
            exy = g * exy + new.0;
            ez = g.sqrt() * ez + new.1;
        }
        let rounding_xy = exy * ulp_int;
        let rounding_z = ez * ulp_int;
        let g = cfg.guard_bits;
        let out_round = output_rounding_ulps(cfg.rounding, g);
        let d = |angle: f64| -> f64 {
            let dxy = scale_xy + std::f64::consts::SQRT_2 * angle + rounding_xy;
            let dz = scale_z + angle + rounding_z;
            let total = dxy.max(dz) / ulp_out + out_round;
            total.max(1.0)
        };
        let (ulps, radians_ulps, faithful) = totals(residual + quant, 0.5 * self.angle_step(), d);
        ErrorBound { iters, residual, alpha_quantization: quant, scale_xy, scale_z, rounding_xy, rounding_z, output_rounding_ulps: out_round, output_rounding_z_ulps: None, ulps, radians_ulps, faithful }
    }
}
