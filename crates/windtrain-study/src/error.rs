//! The study's error type: everything that can stop a scenario, a sweep or the report.
//!
//! Stage errors are kept typed (`StudyError::Wind(WindError)`, ...), so a caller can match on
//! them, the source chain survives, and [`HasKind::kind`] classifies a study error exactly as
//! the stage classified it: a cancel during wind synthesis is still a cancel.

use windtrain_aero::AeroError;
use windtrain_core::{Cancelled, ConfigError, ErrorKind, HasKind};
use windtrain_gear::GearError;
use windtrain_wind::WindError;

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
    Wind(#[from] WindError),
    /// The aerodynamics stage failed.
    #[error("aerodynamics stage: {0}")]
    Aero(#[from] AeroError),
    /// The gear stage failed.
    #[error("gear stage: {0}")]
    Gear(#[from] GearError),
    /// Data that a post-processing step cannot use (lengths differ, no samples in a window, ...).
    #[error("{0}")]
    Data(String),
    /// Cases of a campaign failed (each recorded as `DIR/cases/<id>.error.json`); the other
    /// cases finished and are kept.
    #[error("{failed} of {total} campaign cases failed: {list}")]
    CasesFailed {
        /// Number of failed cases.
        failed: usize,
        /// Cases in the campaign.
        total: usize,
        /// The failed cases with their errors, one line.
        list: String,
    },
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

    /// Whether this error ends a whole sweep (a cancel or a file that cannot be written) rather
    /// than being recorded as the failure of one case.
    pub fn ends_a_sweep(&self) -> bool {
        matches!(self.kind(), ErrorKind::Cancelled | ErrorKind::Io)
    }
}

impl HasKind for StudyError {
    /// Stage errors keep their stage's kind; a refused scenario, unusable data and a resume folder
    /// of another sweep are input.
    fn kind(&self) -> ErrorKind {
        match self {
            StudyError::Config(_) | StudyError::Data(_) | StudyError::Resume { .. } => {
                ErrorKind::Input
            }
            StudyError::Cancelled(_) => ErrorKind::Cancelled,
            StudyError::CasesFailed { .. } => ErrorKind::Failed,
            StudyError::Io { .. } => ErrorKind::Io,
            StudyError::Wind(e) => e.kind(),
            StudyError::Aero(e) => e.kind(),
            StudyError::Gear(e) => e.kind(),
        }
    }

    fn field(&self) -> Option<&str> {
        match self {
            StudyError::Config(c) => c.field(),
            StudyError::Wind(e) => e.field(),
            StudyError::Aero(e) => e.field(),
            StudyError::Gear(e) => e.field(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cancel_inside_any_stage_stays_a_cancel() {
        for e in [
            StudyError::from(WindError::Cancelled(Cancelled)),
            StudyError::from(AeroError::Cancelled(Cancelled)),
            StudyError::from(GearError::Cancelled(Cancelled)),
            StudyError::from(Cancelled),
        ] {
            assert_eq!(e.kind(), ErrorKind::Cancelled, "{e}");
            assert!(e.ends_a_sweep());
        }
        let unstable = StudyError::from(GearError::Numerical("x".into()));
        assert_eq!(unstable.kind(), ErrorKind::Failed);
        assert!(!unstable.ends_a_sweep());
    }
}
