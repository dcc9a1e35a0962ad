//! The study's error type: everything that can stop a scenario, a sweep or the report.

use windtrain_core::{Cancelled, ConfigError};

/// Why a study computation stopped.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The scenario was refused (field paths are named in the message).
    #[error("invalid scenario: {0}")]
    Config(#[from] ConfigError),
    /// The computation was cancelled (Ctrl-C or `Progress::cancel`); finished sweep cases are kept.
    #[error("cancelled")]
    Cancelled(#[from] Cancelled),
    /// A file could not be written or read.
    #[error("{path}: {message}")]
    Io {
        /// The file or folder.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The wind stage failed.
    #[error("wind stage: {0}")]
    Wind(String),
    /// The aerodynamics stage failed.
    #[error("aerodynamics stage: {0}")]
    Aero(String),
    /// The gear stage failed.
    #[error("gear stage: {0}")]
    Gear(String),
    /// Data that a post-processing step cannot use (lengths differ, no samples in a window, ...).
    #[error("{0}")]
    Data(String),
    /// A `--resume` folder holds results of a different sweep.
    #[error("cannot resume from {path}: {message}")]
    Resume {
        /// The case file that does not match.
        path: String,
        /// What differs.
        message: String,
    },
}

impl StudyError {
    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        StudyError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
