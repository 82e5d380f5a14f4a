//! The f64 reference of the CORDIC and error measurement against it.

use crate::cordic::AnglePorts;
use serde::Serialize;

use super::Cordic;

/// The unit vector (cos phi cos theta, cos phi sin theta, sin phi), in f64.
pub fn unit_vector(theta: f64, phi: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    [cp * ct, cp * st, sp]
}

/// Largest component error in output ulps of a raw result against the f64 reference at the
/// given angles (radians).
pub fn error_ulps(core: &Cordic, out: [i64; 3], theta: f64, phi: f64) -> f64 {
    let r = unit_vector(theta, phi);
    (0..3).map(|k| (core.output_value(out[k]) - r[k]).abs() / core.ulp()).fold(0.0, f64::max)
}

/// The f64 reference of a rotation core's raw port words: the unit vector at the angles after
/// its range handling ([`AnglePorts::reference_angles`]).
pub fn port_reference(core: &impl AnglePorts, theta: i64, phi: i64) -> [f64; 3] {
    let (t, p) = core.reference_angles(theta, phi);
    unit_vector(t, p)
}

/// Largest component error in output ulps of a rotation core's raw result against the f64
/// reference of its raw port words ([`port_reference`]).
pub fn port_error_ulps(core: &impl AnglePorts, out: [i64; 3], theta: i64, phi: i64) -> f64 {
    let r = port_reference(core, theta, phi);
    (0..3).map(|k| (core.output_value(out[k]) - r[k]).abs() / core.ulp()).fold(0.0, f64::max)
}

/// Running error statistics (ulps).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    pub count: u64,
    pub max: f64,
    pub sum: f64,
    pub sum_sq: f64,
    /// Largest deviation of |(x, y, z)| from 1, in ulps.
    pub max_norm_dev: f64,
}

impl ErrorStats {
    /// Measure one raw input (binary angles) and add it.
    pub fn add(&mut self, core: &Cordic, theta: i64, phi: i64, iters: u32) -> f64 {
        self.add_result(core, theta, phi, core.emulate(theta, phi, iters))
    }

    /// Add the result `out` the core gave for one raw input (from [`Cordic::emulate`] or the
    /// batch API, which give the same).
    pub fn add_result(&mut self, core: &Cordic, theta: i64, phi: i64, out: [i64; 3]) -> f64 {
        let e = port_error_ulps(core, out, theta, phi);
        let norm = out.iter().map(|&v| core.output_value(v).powi(2)).sum::<f64>().sqrt();
        self.max_norm_dev = self.max_norm_dev.max((norm - 1.0).abs() / core.ulp());
        self.count += 1;
        self.max = self.max.max(e);
        self.sum += e;
        self.sum_sq += e * e;
        e
    }
    pub fn mean(&self) -> f64 {
        if self.count == 0 { 0.0 } else { self.sum / self.count as f64 }
    }
    pub fn rms(&self) -> f64 {
        if self.count == 0 { 0.0 } else { (self.sum_sq / self.count as f64).sqrt() }
    }
    pub fn merge(&mut self, o: &ErrorStats) {
        self.count += o.count;
        self.max = self.max.max(o.max);
        self.sum += o.sum;
        self.sum_sq += o.sum_sq;
        self.max_norm_dev = self.max_norm_dev.max(o.max_norm_dev);
    }
}

/// Which form of the paper's Eq. 5 a float model uses: as printed (with `+ v t 2^-i` in u'),
/// or corrected (`- v t 2^-i`, NOTES.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Eq5 {
    Printed,
    Corrected,
}

/// A plain f64 model of the 3D CORDIC (no quantization at all): `iterations` iterations with
/// sign decisions from f64 angle residuals, coarse rotation for |theta| > pi/2, pre-scaled
/// start values. Used to show the printed Eq. 5 wrong and the corrected one norm-preserving.
pub fn float_cordic(theta: f64, phi: f64, iterations: u32, eq5: Eq5) -> [f64; 3] {
    use std::f64::consts::PI;
    let (mut k1, mut k2) = (1.0f64, 1.0f64);
    for i in 0..iterations {
        let g = 1.0 + 0.25f64.powi(i as i32);
        k2 /= g;
        k1 /= g.sqrt();
    }
    let (mut rt, sign) = if theta.abs() > PI / 2.0 { (theta - PI * theta.signum(), -1.0) } else { (theta, 1.0) };
    let mut rp = phi;
    let (mut x, mut y, mut z, mut u, mut v, mut w) = (sign * k2, 0.0, 0.0, 0.0, 0.0, k1);
    for i in 0..iterations {
        let e = 0.5f64.powi(i as i32);
        let a = e.atan();
        let t = if rt >= 0.0 { 1.0 } else { -1.0 };
        let p = if rp >= 0.0 { -1.0 } else { 1.0 };
        rt -= t * a;
        rp += p * a;
        let vt_sign = match eq5 {
            Eq5::Printed => 1.0,
            Eq5::Corrected => -1.0,
        };
        let nx = x + p * e * u - t * e * y - t * p * e * e * v;
        let ny = y + p * e * v + t * e * x + t * p * e * e * u;
        let nu = u - p * e * x + vt_sign * t * e * v + t * p * e * e * y;
        let nv = v - p * e * y + t * e * u - t * p * e * e * x;
        let nw = w + p * e * z;
        let nz = z - p * e * w;
        (x, y, z, u, v, w) = (nx, ny, nz, nu, nv, nw);
    }
    [x, y, z]
}
