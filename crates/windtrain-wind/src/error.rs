//! The wind stage's error type: everything that can stop a generation or a file read/write.

use windtrain_core::{Cancelled, ConfigError};

/// Why a wind computation or file operation failed.
#[derive(Debug, thiserror::Error)]
pub enum WindError {
    /// The configuration was refused (the message names the field).
    #[error("invalid wind configuration: {0}")]
    Config(#[from] ConfigError),
    /// The computation was cancelled.
    #[error("cancelled")]
    Cancelled(#[from] Cancelled),
    /// The field would need more memory than allowed.
    #[error(
        "the wind field needs about {estimate_mib:.0} MiB, {why}; \
         reduce grid_ny/grid_nz or duration_s, increase dt_s, or raise memory_limit_mib"
    )]
    TooLarge {
        /// Peak memory estimate, MiB.
        estimate_mib: f64,
        /// Limit, MiB: the smaller of `memory_limit_mib` (else the available memory) and the
        /// address-space limit.
        limit_mib: f64,
        /// Which limit was hit, e.g. `but only 586 MiB are allowed (the address-space limit,
        /// ulimit -v)`, or the buffer the allocator refused.
        why: String,
    },
    /// A numerical step failed (a factorisation that could not be repaired, an FFT length error).
    #[error("wind synthesis failed: {0}")]
    Numerical(String),
    /// An argument passed by the caller (not a configuration field) is unusable.
    #[error("invalid argument `{argument}`: {message}")]
    InvalidArgument {
        /// The argument's name, e.g. `fluct`.
        argument: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A file is truncated, corrupt or of an unsupported kind.
    #[error("{path}: not a valid {kind} file: {message}")]
    Format {
        /// The file.
        path: String,
        /// Expected format, e.g. `TurbSim .bts`.
        kind: String,
        /// What is wrong.
        message: String,
    },
}

impl WindError {
    /// An invalid argument `argument` with a message.
    pub fn invalid(argument: &str, message: impl Into<String>) -> Self {
        WindError::InvalidArgument {
            argument: argument.to_string(),
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        WindError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl windtrain_core::HasKind for WindError {
    /// Bad configuration, arguments, sizes and files are input; a broken factorisation failed.
    fn kind(&self) -> windtrain_core::ErrorKind {
        use windtrain_core::ErrorKind as K;
        match self {
            WindError::Config(_)
            | WindError::TooLarge { .. }
            | WindError::InvalidArgument { .. }
            | WindError::Format { .. } => K::Input,
            WindError::Cancelled(_) => K::Cancelled,
            WindError::Numerical(_) => K::Failed,
            WindError::Io { .. } => K::Io,
        }
    }

    fn field(&self) -> Option<&str> {
        match self {
            WindError::Config(c) => c.field(),
            WindError::TooLarge { .. } => Some("memory_limit_mib"),
            WindError::InvalidArgument { argument, .. } => Some(argument),
            _ => None,
        }
    }
}
