//! The number formats of a 3D rotation's ports, which the 3D CORDIC and the 2D-CORDIC cascade
//! share: A-bit binary angles (full scale pi; the elevation within +-pi/2, or folded or clamped
//! into it by [`PhiRange`]) in, W-bit outputs Q1.(W-1) out. [`AnglePorts`] gives a core its
//! conversions from its two widths and its range handling.

use super::range::PhiRange;
use super::reduce;
use crate::error::InputError;
use crate::fixed::wrap;

/// The conversions between a 3D rotation core's port words and real values, from its input
/// angle bits A and its output width W.
pub trait AnglePorts {
    /// A: input angle bits (full scale pi).
    fn angle_bits(&self) -> u32;
    /// W: output bits (Q1.(W-1)).
    fn width(&self) -> u32;
    /// What the core does with an elevation beyond +-pi/2.
    fn phi_range(&self) -> PhiRange;

    /// Largest legal elevation, raw: pi/2.
    fn phi_max_raw(&self) -> i64 {
        1i64 << (self.angle_bits() - 2)
    }
    /// One input angle step in radians.
    fn angle_step(&self) -> f64 {
        std::f64::consts::PI / (1u64 << (self.angle_bits() - 1)) as f64
    }
    /// One output ulp: 2^-(W-1).
    fn ulp(&self) -> f64 {
        0.5f64.powi(self.width() as i32 - 1)
    }
    /// Azimuth in radians -> raw binary angle ([`theta_to_raw`] at this core's A).
    fn theta_to_raw(&self, theta: f64) -> Result<i64, InputError> {
        theta_to_raw(theta, self.angle_bits())
    }
    /// Elevation in radians -> raw binary angle: [`phi_to_raw`] at this core's A for a core
    /// without range handling (`unchecked`); with fold or clamp any finite angle, reduced
    /// modulo 2 pi as an azimuth is (the port word the core then folds or clamps).
    fn phi_to_raw(&self, phi: f64) -> Result<i64, InputError> {
        if self.phi_range().has_err() {
            theta_to_raw(phi, self.angle_bits()).map_err(|e| InputError::new("phi", e.message))
        } else {
            phi_to_raw(phi, self.angle_bits())
        }
    }
    /// The port words the angle path sees and the `err` flag ([`PhiRange::apply`]).
    fn range_input(&self, theta: i64, phi: i64) -> (i64, i64, bool) {
        self.phi_range().apply(theta, phi, self.angle_bits())
    }
    /// The angles, in radians, whose unit vector is the core's specified result for raw port
    /// words: after the range handling (folded, the same point of the sphere; clamped, the
    /// pole).
    fn reference_angles(&self, theta: i64, phi: i64) -> (f64, f64) {
        let (t, p, _) = self.range_input(theta, phi);
        (self.raw_to_radians(t), self.raw_to_radians(p))
    }
    /// Raw binary angle -> radians.
    fn raw_to_radians(&self, raw: i64) -> f64 {
        raw as f64 * self.angle_step()
    }
    /// Raw output -> value (raw / 2^(W-1)).
    fn output_value(&self, raw: i64) -> f64 {
        raw as f64 * self.ulp()
    }
    /// Raw angles the core's ports can take: theta in the A-bit range, phi within
    /// [-pi/2, pi/2] (`unchecked`) or in the A-bit range (fold, clamp); an error names the one
    /// that is not.
    fn check_angles(&self, theta: i64, phi: i64) -> Result<(), InputError> {
        let a = self.angle_bits();
        let half = 1i64 << (a - 1);
        if !(-half..half).contains(&theta) {
            return Err(InputError::new("theta", format!("raw azimuth {theta} is outside the {a}-bit range")));
        }
        if self.phi_range().has_err() {
            if !(-half..half).contains(&phi) {
                return Err(InputError::new("phi", format!("raw elevation {phi} is outside the {a}-bit range")));
            }
            return Ok(());
        }
        let pm = self.phi_max_raw();
        if !(-pm..=pm).contains(&phi) {
            return Err(InputError::new("phi", format!("raw elevation {phi} is outside [-pi/2, pi/2] = [{}, {pm}] (the core is built with --phi-range unchecked)", -pm)));
        }
        Ok(())
    }
}

/// Azimuth in radians -> A-bit raw binary angle (wrapped into [-pi, pi), rounded to nearest).
/// Any finite f64 is accepted: beyond [-pi, pi] the reduction modulo 2 pi is exact
/// ([`reduce::binary_angle`]), so the result is the binary angle nearest the exact input.
pub fn theta_to_raw(theta: f64, a: u32) -> Result<i64, InputError> {
    if !theta.is_finite() {
        return Err(InputError::new("theta", format!("{theta} is not a finite number")));
    }
    if theta.abs() > std::f64::consts::PI {
        return Ok(wrap(reduce::binary_angle(theta, a) as i64, a));
    }
    let step = std::f64::consts::PI / (1u64 << (a - 1)) as f64;
    let steps = (theta / step).round();
    let full = (1u64 << a) as f64;
    Ok(wrap(steps.rem_euclid(full) as i64, a))
}

/// Elevation in radians -> A-bit raw binary angle (rounded; must lie in [-pi/2, pi/2]).
pub fn phi_to_raw(phi: f64, a: u32) -> Result<i64, InputError> {
    if !phi.is_finite() {
        return Err(InputError::new("phi", format!("{phi} is not a finite number")));
    }
    let step = std::f64::consts::PI / (1u64 << (a - 1)) as f64;
    let raw = (phi / step).round();
    let pm = (1i64 << (a - 2)) as f64;
    if raw.abs() > pm {
        return Err(InputError::new("phi", format!("{phi} is outside [-pi/2, pi/2]")));
    }
    Ok(raw as i64)
}
