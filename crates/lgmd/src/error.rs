//! Errors of the LGMD pipeline. Every message names the argument at fault.

use thiserror::Error;

/// What went wrong, with the name of the argument (`frame`, `kernel`, `w_i`, ...).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LgmdError {
    /// A parameter is out of range, non-finite or of the wrong size.
    #[error("{name}: {reason}")]
    Param { name: &'static str, reason: String },
    /// A frame or frame stack has the wrong shape or non-finite values.
    #[error("{name}: {reason}")]
    Input { name: &'static str, reason: String },
}

impl LgmdError {
    pub(crate) fn param(name: &'static str, reason: String) -> Self {
        Self::Param { name, reason }
    }
    pub(crate) fn input(name: &'static str, reason: String) -> Self {
        Self::Input { name, reason }
    }
}
