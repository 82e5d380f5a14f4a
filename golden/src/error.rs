//! Error types: a bad configuration names the parameter, a bad input names the field.

use thiserror::Error;

/// A configuration that cannot be built. The message names the parameter.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("invalid parameter `{param}`: {message}")]
pub struct ConfigError {
    /// The parameter, spelled as on the command line (`width`, `rom-iterations`, ...).
    pub param: &'static str,
    /// What is wrong with it, with the offending value.
    pub message: String,
}

impl ConfigError {
    pub fn new(param: &'static str, message: impl Into<String>) -> Self {
        Self { param, message: message.into() }
    }
}

/// An input vector that the core does not accept (out of range, not finite, ...).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid input `{field}`: {message}")]
pub struct InputError {
    pub field: &'static str,
    pub message: String,
}

impl InputError {
    pub fn new(field: &'static str, message: impl Into<String>) -> Self {
        Self { field, message: message.into() }
    }
}
