//! The one error type of the aerodynamics crate: every way an input or a run can be rejected.

use thiserror::Error;
use windtrain_core::{Cancelled, ConfigError};

/// Why a turbine, a polar, an operating point or a time-marching run was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AeroError {
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// Path of the file.
        path: String,
        /// Operating-system message.
        message: String,
    },
    /// A text file (AeroDyn, AirfoilInfo, ElastoDyn, `.fst`, CSV, TOML) could not be parsed.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// File name.
        file: String,
        /// 1-based line number (0 when the problem concerns the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// An airfoil polar that cannot be used (lengths, ordering, coverage, negative drag, NaN).
    #[error("polar `{name}`: {message}")]
    Polar {
        /// Polar name (file name or airfoil name).
        name: String,
        /// What is wrong.
        message: String,
    },
    /// Blade geometry that cannot be used (chord, radii, missing polar).
    #[error("blade: {0}")]
    Blade(String),
    /// Turbine parameters that cannot be used (radii, blade count, speed, angles).
    #[error("turbine: {0}")]
    Turbine(String),
    /// An operating point that cannot be evaluated (non-positive speed, pitch out of range).
    #[error("operating point: {0}")]
    OperatingPoint(String),
    /// A configuration value out of range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The inflow returned NaN or infinity.
    #[error(
        "inflow velocity {velocity_m_s:?} m/s is not finite at t = {t_s} s, y = {y_m} m, z = {z_m} m \
         (blade {blade}, element {element}); check the wind field (NaN in the file or outside its grid)"
    )]
    NonFiniteInflow {
        /// The velocity returned, m/s.
        velocity_m_s: [f64; 3],
        /// Time, s.
        t_s: f64,
        /// Lateral position, m.
        y_m: f64,
        /// Height above ground, m.
        z_m: f64,
        /// Blade index (0-based).
        blade: usize,
        /// Element index (0-based, from the root).
        element: usize,
    },
    /// The wind field does not fit the run: the rotor reaches outside its grid, or the run
    /// reads past its end (without `aero.wind_wrap`).
    #[error("{field}: {message}")]
    WindDoesNotFit {
        /// The field (file name, or `generated wind field`).
        field: String,
        /// What is missing and how to fix it.
        message: String,
    },
    /// The run went unstable or produced non-finite loads.
    #[error("unstable: {0}")]
    Unstable(String),
    /// The computation was cancelled.
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
}

impl AeroError {
    /// A parse error at `file:line`.
    pub fn parse(file: &str, line: usize, message: impl Into<String>) -> Self {
        AeroError::Parse {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }
}

impl windtrain_core::HasKind for AeroError {
    /// Files, polars, geometry, operating points and a non-finite inflow are input (the message
    /// says which to fix); only an unstable run failed.
    fn kind(&self) -> windtrain_core::ErrorKind {
        use windtrain_core::ErrorKind as K;
        match self {
            AeroError::Io { .. } => K::Io,
            AeroError::Parse { .. }
            | AeroError::Polar { .. }
            | AeroError::Blade(_)
            | AeroError::Turbine(_)
            | AeroError::OperatingPoint(_)
            | AeroError::Config(_)
            | AeroError::NonFiniteInflow { .. }
            | AeroError::WindDoesNotFit { .. } => K::Input,
            AeroError::Unstable(_) => K::Failed,
            AeroError::Cancelled(_) => K::Cancelled,
        }
    }

    fn field(&self) -> Option<&str> {
        match self {
            AeroError::Config(c) => c.field(),
            _ => None,
        }
    }
}
