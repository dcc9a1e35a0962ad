//! The fatigue crate's error type: data or settings that a counting or binning step cannot use.

use windtrain_core::{ConfigError, ErrorKind, HasKind};

/// Why a fatigue computation refused its input.
#[derive(Debug, thiserror::Error)]
pub enum FatigueError {
    /// A setting is out of its range (the message names the field, its value and the range).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The data cannot be used; the message names the argument (e.g. `torque_n_m[12] = NaN`).
    #[error("{0}")]
    Data(String),
}

impl HasKind for FatigueError {
    /// Bad settings and unusable data are both the caller's input.
    fn kind(&self) -> ErrorKind {
        ErrorKind::Input
    }
}
