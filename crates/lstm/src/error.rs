//! Errors of the LSTM crate. Every message names the argument or weight at fault.

use thiserror::Error;

/// What went wrong, with the name of the argument (`x`, `inputs`, `weight_hh_l0`, ...).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LstmError {
    /// A size, weight or option is out of range, non-finite or of the wrong shape.
    #[error("{name}: {reason}")]
    Param { name: String, reason: String },
    /// An input, target or state has the wrong length or non-finite values.
    #[error("{name}: {reason}")]
    Input { name: String, reason: String },
}

impl LstmError {
    pub(crate) fn param(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Param {
            name: name.into(),
            reason: reason.into(),
        }
    }
    pub(crate) fn input(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Input {
            name: name.into(),
            reason: reason.into(),
        }
    }
}

/// `Err` naming `name` unless every value is finite.
pub(crate) fn check_finite(name: &str, values: &[f64]) -> Result<(), LstmError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(LstmError::input(
            name,
            format!(
                "contains a non-finite value ({}) at flat index {k}",
                values[k]
            ),
        )),
    }
}
