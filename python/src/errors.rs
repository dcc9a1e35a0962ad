//! The exception hierarchy of the Python module and the mapping from Rust errors.
//!
//! `WindtrainError` is the base; `ConfigError` (also a `ValueError`) is bad input;
//! `SimulationError` is a run that failed (for example went unstable); `CancelledError` is a run
//! stopped by a cancel request. Ctrl-C during a long call raises Python's own `KeyboardInterrupt`.
//!
//! Every Rust error crosses into Python through [`IntoPyErr`]; the Rust message is kept intact
//! (it names the field, the value and the allowed range), and `ConfigError` instances carry the
//! dotted field path in `.field` (or `None` when the error is not about one field). A Rust panic
//! never reaches Python as pyo3's `PanicException`: [`panic_error`] turns it into a
//! `WindtrainError` that says it is a bug.

use std::any::Any;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    windtrain,
    WindtrainError,
    PyException,
    "Base class of windtrain's errors."
);
create_exception!(
    windtrain,
    ConfigError,
    PyValueError,
    "Bad input: names the field, its value and the allowed range (`.field` holds the dotted path)."
);
create_exception!(
    windtrain,
    SimulationError,
    WindtrainError,
    "A simulation that could not finish (e.g. went unstable); the message suggests the fix."
);
create_exception!(
    windtrain,
    CancelledError,
    WindtrainError,
    "A long call stopped by a cancel request."
);

/// Add the exception types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("WindtrainError", py.get_type::<WindtrainError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("CancelledError", py.get_type::<CancelledError>())?;
    Ok(())
}

/// A `ConfigError` with `message` whose `.field` attribute is `field`.
pub fn config_error(field: Option<&str>, message: impl Into<String>) -> PyErr {
    let err = ConfigError::new_err(message.into());
    Python::attach(|py| {
        // Setting an attribute on a fresh exception instance cannot fail in practice; if it
        // did, the message still names the field.
        let _ = err.value(py).setattr("field", field);
    });
    err
}

/// A `ConfigError` about a function argument (not a configuration field), e.g. `n_threads`.
pub fn argument_error(name: &str, value: impl std::fmt::Display, allowed: &str) -> PyErr {
    config_error(
        Some(name),
        format!("{name} = {value} is out of range: allowed {allowed}"),
    )
}

/// A Rust error that knows which Python exception it becomes.
pub trait IntoPyErr {
    /// The Python exception for this error, message intact.
    fn into_py_err(self) -> PyErr;
}

impl IntoPyErr for windtrain::core::ConfigError {
    fn into_py_err(self) -> PyErr {
        // A configuration file that cannot be read is bad input too: ConfigError, field None.
        config_error(field_of(&self).as_deref(), self.to_string())
    }
}

impl IntoPyErr for windtrain::core::Cancelled {
    fn into_py_err(self) -> PyErr {
        CancelledError::new_err("cancelled")
    }
}

impl IntoPyErr for pythonize::PythonizeError {
    fn into_py_err(self) -> PyErr {
        config_error(None, self.to_string())
    }
}

/// `Result<T, E>` to `PyResult<T>` for every Rust error with a Python mapping.
pub trait PyResultExt<T> {
    /// Map the error to its Python exception.
    fn py_err(self) -> PyResult<T>;
}

impl<T, E: IntoPyErr> PyResultExt<T> for Result<T, E> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(IntoPyErr::into_py_err)
    }
}

/// The text of a panic payload (`&str` or `String`; anything else is described generically).
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The Python error for a Rust panic caught at the boundary: a bug, reported as such.
pub fn panic_error(payload: &(dyn Any + Send)) -> PyErr {
    WindtrainError::new_err(format!(
        "internal error (a bug in windtrain, please report it): {}",
        panic_message(payload)
    ))
}

/// Run `f`, turning a panic into [`panic_error`] instead of pyo3's `PanicException`.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(panic_error(payload.as_ref())),
    }
}

impl IntoPyErr for windtrain::study::StudyError {
    fn into_py_err(self) -> PyErr {
        use windtrain::study::StudyError as E;
        match self {
            E::Config(c) => {
                // Keep the study's prefix ("invalid scenario: ...") in the message, field intact.
                let field = field_of(&c);
                config_error(field.as_deref(), E::Config(c).to_string())
            }
            E::Cancelled(c) => c.into_py_err(),
            E::Io { .. } => pyo3::exceptions::PyOSError::new_err(self.to_string()),
            E::Data(_) | E::Resume { .. } => config_error(None, self.to_string()),
            other => SimulationError::new_err(other.to_string()),
        }
    }
}

/// The dotted field path a configuration error is about, if any.
pub fn field_of(e: &windtrain::core::ConfigError) -> Option<String> {
    use windtrain::core::ConfigError as E;
    match e {
        E::OutOfRange { field, .. } | E::UnknownField { field, .. } => Some(field.clone()),
        E::Inconsistent { fields, .. } => Some(fields.clone()),
        E::Parse { .. } | E::Io { .. } => None,
    }
}
