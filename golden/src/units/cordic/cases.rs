//! The standard hard cases of a CORDIC configuration, named: the angle wrap at +-pi, the
//! coarse-rotation boundary at +-pi/2 and its neighbours, the poles, results of exactly +-1,
//! the diagonals, each at every runtime iteration count R..=N; for a core with range handling
//! (fold or clamp), the elevations beyond +-pi/2 too: just past each pole, +-3pi/4, and the
//! ends of the A-bit word.

use super::{Cordic, CordicInput};

/// One named hard case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HardCase {
    pub name: String,
    pub input: CordicInput,
}

/// Named azimuths (raw) of a configuration.
pub fn hard_thetas(core: &Cordic) -> Vec<(&'static str, i64)> {
    named_thetas(core.config().angle_bits)
}

/// The named azimuths of A-bit binary angles (shared with the 2D cascade).
pub fn named_thetas(a: u32) -> Vec<(&'static str, i64)> {
    let pi = 1i64 << (a - 1);
    let half = pi / 2;
    let quarter = pi / 4;
    vec![
        ("theta=-pi", -pi),
        ("theta=-pi+1", -pi + 1),
        ("theta=pi-1", pi - 1),
        ("theta=0", 0),
        ("theta=+1", 1),
        ("theta=-1", -1),
        ("theta=pi/2", half),
        ("theta=pi/2-1", half - 1),
        ("theta=pi/2+1", half + 1),
        ("theta=-pi/2", -half),
        ("theta=-pi/2-1", -half - 1),
        ("theta=-pi/2+1", -half + 1),
        ("theta=pi/4", quarter),
        ("theta=-3pi/4", -3 * quarter),
        ("theta=3pi/4", 3 * quarter),
    ]
}

/// Named elevations (raw) of a configuration.
pub fn hard_phis(core: &Cordic) -> Vec<(&'static str, i64)> {
    named_phis_for(core.config().angle_bits, core.config().phi_range)
}

/// The named elevations a core of A-bit angles and this range handling takes: [`named_phis`],
/// and with fold or clamp the out-of-range words (shared with the 2D cascade).
pub fn named_phis_for(a: u32, range: super::PhiRange) -> Vec<(&'static str, i64)> {
    let mut v = named_phis(a);
    if range.has_err() {
        let (half, pm) = (1i64 << (a - 1), 1i64 << (a - 2));
        v.extend([
            ("phi=pi/2+1", pm + 1),
            ("phi=-pi/2-1", -pm - 1),
            ("phi=3pi/4", pm + pm / 2),
            ("phi=-3pi/4", -pm - pm / 2),
            ("phi=pi-1", half - 1),
            ("phi=-pi", -half),
            ("phi=-pi+1", -half + 1),
        ]);
    }
    v
}

/// The named elevations of A-bit binary angles (shared with the 2D cascade).
pub fn named_phis(a: u32) -> Vec<(&'static str, i64)> {
    let pm = 1i64 << (a - 2);
    vec![
        ("phi=0", 0),
        ("phi=+pi/2", pm),
        ("phi=-pi/2", -pm),
        ("phi=pi/2-1", pm - 1),
        ("phi=-pi/2+1", -pm + 1),
        ("phi=+1", 1),
        ("phi=-1", -1),
        ("phi=pi/4", pm / 2),
        ("phi=-pi/4", -pm / 2),
    ]
}

/// Every named azimuth x every named elevation x every iters in R..=N.
pub fn hard_cases(core: &Cordic) -> Vec<HardCase> {
    let cfg = core.config();
    let mut out = Vec::new();
    for iters in cfg.rom_iterations..=cfg.iterations {
        for (tn, theta) in hard_thetas(core) {
            for (pn, phi) in hard_phis(core) {
                out.push(HardCase { name: format!("{tn},{pn},iters={iters}"), input: CordicInput { theta, phi, iters } });
            }
        }
    }
    out
}
