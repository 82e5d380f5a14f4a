//! f64 references of vector interpolation: spherical linear interpolation (the great
//! circle), linear x/y/z plus normalization, and the exact polar path; and the angle between
//! two directions.

use glam::DVec3;

/// The angle between two directions (radians), robust for nearly equal and nearly opposite
/// vectors (atan2 of the cross and dot products).
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// Spherical linear interpolation between unit vectors. Antipodal endpoints have no unique
/// great circle: this one then turns about an axis perpendicular to `a` (the one glam's
/// `any_orthonormal_vector` gives), so it is defined everywhere.
pub fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let (a, b) = (a.normalize(), b.normalize());
    let g = angle_between(a, b);
    if g < 1e-12 {
        return a;
    }
    let axis = a.cross(b);
    let axis = if axis.length() < 1e-12 { a.any_orthonormal_vector() } else { axis.normalize() };
    // Rodrigues' rotation of a about axis by t g.
    let th = t * g;
    a * th.cos() + axis.cross(a) * th.sin() + axis * axis.dot(a) * (1.0 - th.cos())
}

/// Linear interpolation of x, y, z, then normalization (NaN-free: a zero midpoint of
/// antipodal endpoints returns `a`).
pub fn nlerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let v = a.lerp(b, t);
    if v.length() < 1e-300 { a.normalize() } else { v.normalize() }
}

/// The unit vector of polar angles (radians).
pub fn from_polar(theta: f64, phi: f64) -> DVec3 {
    let v = crate::cordic::reference::unit_vector(theta, phi);
    DVec3::new(v[0], v[1], v[2])
}

/// The exact polar path in f64 between polar angles (radians): the azimuth the shorter way
/// round (exactly pi: the negative way, like the hardware), the elevation linearly.
pub fn polar_path(theta_a: f64, phi_a: f64, theta_b: f64, phi_b: f64, t: f64) -> DVec3 {
    use std::f64::consts::PI;
    let mut dt = (theta_b - theta_a).rem_euclid(2.0 * PI);
    if dt >= PI {
        dt -= 2.0 * PI;
    }
    from_polar(theta_a + t * dt, phi_a + t * (phi_b - phi_a))
}
