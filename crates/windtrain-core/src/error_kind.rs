//! What kind of failure an error is, independent of the stage that raised it.
//!
//! Every stage error (`WindError`, `AeroError`, `GearError`, `StudyError`, [`ConfigError`]) says
//! through [`HasKind::kind`] whether it is bad input, a run that failed, a cancellation or a
//! file-system problem. The front ends map the kind once: the command line to an exit code, the
//! Python module to an exception class. A new error variant is classified where it is declared,
//! so the two front ends cannot drift apart.

use crate::{Cancelled, ConfigError};

/// The four ways a computation can stop with an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ErrorKind {
    /// The caller's input cannot be used (a field out of range, an unreadable turbine file, NaN
    /// inflow); the message names what to change.
    Input,
    /// A valid input whose computation failed (diverged, unstable, a factorisation that broke).
    Failed,
    /// The computation was stopped through its `Progress` (Ctrl-C, a cancel request).
    Cancelled,
    /// A file or folder could not be read or written.
    Io,
}

/// An error that knows its [`ErrorKind`].
pub trait HasKind {
    /// The kind of this error.
    fn kind(&self) -> ErrorKind;

    /// The dotted path of the input field or argument an input error is about (`wind.grid_ny`,
    /// `step_s`, `torque`), if it names one; the Python module puts it in `ConfigError.field`.
    fn field(&self) -> Option<&str> {
        None
    }
}

impl HasKind for ConfigError {
    /// Always [`ErrorKind::Input`]: a configuration file that cannot be read is bad input too.
    fn kind(&self) -> ErrorKind {
        ErrorKind::Input
    }

    fn field(&self) -> Option<&str> {
        ConfigError::field(self)
    }
}

impl HasKind for Cancelled {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Cancelled
    }
}
