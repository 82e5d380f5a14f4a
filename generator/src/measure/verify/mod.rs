//! Verification of generated packages: one job ([`job`]), how it runs on the simulators
//! ([`run`]), the matrix of `agr verify --all` ([`matrix`]), and the report a run writes, its
//! shards and JUnit ([`report`]). The items are re-exported here.

pub mod job;
pub mod matrix;
pub mod report;
pub mod run;

pub use job::*;
pub use matrix::*;
pub use report::*;
pub use run::*;
