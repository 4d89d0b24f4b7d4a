//! Errors of the CPG crate. Every message names the argument at fault.

use thiserror::Error;

/// What went wrong, with the name of the argument (`period`, `dt`, `amplitudes`, ...).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CpgError {
    /// A parameter is out of range, non-finite or of the wrong size.
    #[error("{name}: {reason}")]
    Param { name: &'static str, reason: String },
}

impl CpgError {
    pub(crate) fn param(name: &'static str, reason: impl Into<String>) -> Self {
        Self::Param {
            name,
            reason: reason.into(),
        }
    }
}

/// `Ok(x)` if `x` is finite, else an error naming `name`.
pub(crate) fn finite(name: &'static str, x: f64) -> Result<f64, CpgError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(CpgError::param(name, format!("must be finite, got {x}")))
    }
}

/// `Ok(x)` if `x` is finite and > 0.
pub(crate) fn positive(name: &'static str, x: f64) -> Result<f64, CpgError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(CpgError::param(
            name,
            format!("must be a finite number > 0, got {x}"),
        ))
    }
}
