//! The elevation range handling of the rotation cores (the 3D CORDIC and the 2D-CORDIC
//! cascade), from [`golden::cordic::PhiRange`]: the `<name>_range` module in front of the angle
//! path, the templates that place it and carry its flag to the `err` output, and what the
//! templates read of it.

use golden::cordic::PhiRange;
use serde::Serialize;

/// The range handling's templates, which both rotation emitters register: the module, its
/// instance in the top, the flag's delay line beside a fixed-latency pipeline, and the
/// header's sentence on phi's range.
pub const TEMPLATES: [(&str, &str); 4] = [
    ("range", include_str!("../../templates/cordic/range.v.tera")),
    ("range_use", include_str!("../../templates/cordic/range_use.v.tera")),
    ("err_line", include_str!("../../templates/cordic/err_line.v.tera")),
    ("range_doc", include_str!("../../templates/cordic/range_doc.v.tera")),
];

/// What the templates read of the range handling.
#[derive(Serialize, Clone, Debug)]
pub struct RangeContext {
    /// `fold`, `clamp` or `unchecked`.
    range: &'static str,
    /// The core has the `<name>_range` module and the `err` output.
    err: bool,
    /// The signals the angle path reads for theta and phi.
    th: &'static str,
    ph: &'static str,
}

impl RangeContext {
    pub fn of(r: PhiRange) -> RangeContext {
        let err = r.has_err();
        RangeContext { range: r.name(), err, th: if err { "theta_f" } else { "theta" }, ph: if err { "phi_f" } else { "phi" } }
    }
}

/// The `err` output's port entry, when the core has it.
pub fn err_port(r: PhiRange) -> Option<(&'static str, u32)> {
    r.has_err().then_some(("err", 1))
}

/// What the datasheet says of the `err` output.
pub fn err_meaning(r: PhiRange) -> String {
    let what = match r {
        PhiRange::Fold => "folded over the pole to the same point (theta + pi, +-pi - phi): the result is the right unit vector",
        PhiRange::Clamp => "clamped to the nearer pole (+-pi/2): the result is the pole's",
        PhiRange::Unchecked => "not handled",
    };
    format!("High with a result whose input phi was beyond +-pi/2 (raw beyond +-2^(A-2)); that input was {what}. Registered with x, y, z (--phi-range {r}).")
}
