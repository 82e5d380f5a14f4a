//! Bit-accurate golden models of the units of the paper "Power-Aware 3D Computer Graphics
//! Rendering" (Euh, Chittamuru, Burleson, 2004), their f64 references and their error bounds.
//!
//! Every core here follows the same shape (after FloPoCo's operators): a validated
//! configuration type, a bit-exact `emulate` that is the specification of the generated
//! hardware, a float reference, a deterministic worst-case error bound derived from the
//! configuration, and a set of named hard cases. Everything downstream (ROM contents, golden
//! vectors, Verilog, testbenches, reports) is derived from these types.
//!
//! The crate has three parts, each a folder with a module doc of what it holds and what it may
//! use: [`units`] (the bit-accurate hardware models), [`perception`] (the HVP rules and the
//! energy models) and [`render`] (scenes, the golden and the adaptive renderer). They depend
//! one way: units <- perception <- render.
//!
//! This crate depends on no other crate of the workspace.

/// `ALL`, `name()`, `Display` and `FromStr` for a fieldless enum from `Variant = "name"`
/// pairs: the names used on the command line and in files (exported for the generator's own
/// named enums).
#[macro_export]
macro_rules! str_enum {
    ($t:ty { $($v:ident = $s:literal),* $(,)? }) => {
        impl $t {
            /// Every value, in declaration order.
            pub const ALL: &'static [$t] = &[$(<$t>::$v),*];
            /// The name used on the command line and in files.
            pub fn name(self) -> &'static str {
                match self { $(<$t>::$v => $s),* }
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
        impl $crate::StrEnum for $t {
            const NAMES: &'static [&'static str] = &[$($s),*];
        }
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($s => Ok(<$t>::$v),)*
                    _ => Err(format!("`{}` is not one of: {}", s, [$($s),*].join(", "))),
                }
            }
        }
    };
}

/// A fieldless enum named by [`str_enum!`]: its names, in declaration order (what a command
/// line lists as its possible values).
pub trait StrEnum: std::str::FromStr + Copy + Send + Sync + 'static {
    const NAMES: &'static [&'static str];
}

pub mod error;
pub mod perception;
pub mod render;
pub mod units;

// The modules by their short names (`golden::cordic`, `golden::scene`, ...), as the other
// crates and the tests use them.
pub use perception::{energy_table, hvp, shading_cost};
pub use render::{adaptive, calibrate, mesh, raster, renderer, scene};
pub use units::{cascade, cordic, fixed, interp, texture};

pub use error::{ConfigError, InputError};

/// Short stable identifier of a configuration: SHA-256 of its canonical JSON, 16 hex digits.
pub fn config_hash<T: serde::Serialize>(config: &T) -> String {
    use sha2::{Digest, Sha256};
    let json = serde_json::to_string(config).expect("configurations serialize");
    Sha256::digest(json.as_bytes()).iter().take(8).map(|b| format!("{b:02x}")).collect()
}
