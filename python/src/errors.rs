//! The exception hierarchy of the Python module and the one mapping from Rust errors.
//!
//! `WindtrainError` is the base of every windtrain exception; `ConfigError` (also a `ValueError`)
//! is bad input; `SimulationError` is a run that failed (for example went unstable);
//! `CancelledError` is a run stopped by a cancel request; file-system failures are `OSError`
//! (a configuration file that cannot be read is `ConfigFileError`, both a `ConfigError` and an
//! `OSError`).
//! Ctrl-C during a long call raises Python's own `KeyboardInterrupt`. `WindtrainWarning` (a
//! `UserWarning`) carries the library's warnings, each emitted once per call.
//!
//! The class of an error is its [`ErrorKind`], which the Rust crate that declares the error
//! decides (`HasKind`), exactly as the command line picks its exit code from it:
//! `Input` -> `ConfigError`, `Failed` -> `SimulationError`, `Cancelled` -> `CancelledError`,
//! `Io` -> `OSError`. This file is the only place that makes that mapping. The Rust message is
//! kept intact (it names the field, the value and the allowed range), and `ConfigError`
//! instances carry the dotted field path in `.field` (or `None`). A Rust panic never reaches
//! Python as pyo3's `PanicException`: [`panic_error`] turns it into a `WindtrainError` that says
//! it is a bug.

use std::any::Any;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use windtrain::core::{ErrorKind, HasKind};

create_exception!(
    windtrain,
    WindtrainError,
    PyException,
    "Base class of windtrain's errors."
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
create_exception!(
    windtrain,
    WindtrainWarning,
    PyUserWarning,
    "A result that is valid but questionable (e.g. a mesh stiffness far from ISO 6336)."
);

/// `ConfigError(WindtrainError, ValueError)`: built once with Python's `type()`, since a pyo3
/// exception has one base and this one needs two (`except WindtrainError` catches bad input
/// too, `except ValueError` keeps working).
static CONFIG_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

const CONFIG_ERROR_DOC: &str =
    "Bad input: names the field, its value and the allowed range (`.field` holds the dotted path).";

/// The `ConfigError` class.
pub fn config_error_type(py: Python<'_>) -> PyResult<Bound<'_, PyType>> {
    let ty = CONFIG_ERROR.get_or_try_init(py, || -> PyResult<Py<PyType>> {
        let bases = PyTuple::new(
            py,
            [
                py.get_type::<WindtrainError>().into_any(),
                py.get_type::<PyValueError>().into_any(),
            ],
        )?;
        let ns = PyDict::new(py);
        ns.set_item("__doc__", CONFIG_ERROR_DOC)?;
        ns.set_item("__module__", "windtrain")?;
        let t = py
            .import("builtins")?
            .getattr("type")?
            .call1(("ConfigError", bases, ns))?;
        Ok(t.cast_into::<PyType>()?.unbind())
    })?;
    Ok(ty.bind(py).clone())
}

/// `ConfigFileError(ConfigError, OSError)`: a configuration file that cannot be read. Bad input
/// as the CLI classifies it (exit code 2, `except ConfigError`), and a file-system failure as the
/// module promises (`except OSError`).
static CONFIG_FILE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The `ConfigFileError` class.
pub fn config_file_error_type(py: Python<'_>) -> PyResult<Bound<'_, PyType>> {
    let ty = CONFIG_FILE_ERROR.get_or_try_init(py, || -> PyResult<Py<PyType>> {
        let bases = PyTuple::new(
            py,
            [
                config_error_type(py)?.into_any(),
                py.get_type::<pyo3::exceptions::PyOSError>().into_any(),
            ],
        )?;
        let ns = PyDict::new(py);
        ns.set_item(
            "__doc__",
            "A configuration file that cannot be read: a ConfigError and an OSError.",
        )?;
        ns.set_item("__module__", "windtrain")?;
        let t = py
            .import("builtins")?
            .getattr("type")?
            .call1(("ConfigFileError", bases, ns))?;
        Ok(t.cast_into::<PyType>()?.unbind())
    })?;
    Ok(ty.bind(py).clone())
}

/// Add the exception and warning types to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("WindtrainError", py.get_type::<WindtrainError>())?;
    m.add("ConfigError", config_error_type(py)?)?;
    m.add("ConfigFileError", config_file_error_type(py)?)?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("CancelledError", py.get_type::<CancelledError>())?;
    m.add("WindtrainWarning", py.get_type::<WindtrainWarning>())?;
    Ok(())
}

/// A `ConfigError` with `message` whose `.field` attribute is `field`.
pub fn config_error(field: Option<&str>, message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| {
        let err = match config_error_type(py) {
            Ok(t) => PyErr::from_type(t, message),
            // Building the class cannot fail in a working interpreter; keep the message anyway.
            Err(_) => PyValueError::new_err(message),
        };
        // Setting an attribute on a fresh exception instance cannot fail in practice; if it
        // did, the message still names the field.
        let _ = err.value(py).setattr("field", field);
        err
    })
}

/// A `ConfigError` about a function argument (not a configuration field), e.g. `n_threads`.
pub fn argument_error(name: &str, value: impl std::fmt::Display, allowed: &str) -> PyErr {
    config_error(
        Some(name),
        format!("{name} = {value} is out of range: allowed {allowed}"),
    )
}

/// The Python exception for an error of `kind` with `message`; `field` is the dotted path an
/// input error is about. The one kind -> class mapping.
pub fn kind_error(kind: ErrorKind, field: Option<&str>, message: String) -> PyErr {
    match kind {
        ErrorKind::Input => config_error(field, message),
        ErrorKind::Failed => SimulationError::new_err(message),
        ErrorKind::Cancelled => CancelledError::new_err(message),
        ErrorKind::Io => pyo3::exceptions::PyOSError::new_err(message),
    }
}

/// A Rust error that knows which Python exception it becomes.
pub trait IntoPyErr {
    /// The Python exception for this error, message intact.
    fn into_py_err(self) -> PyErr;
}

impl IntoPyErr for windtrain::core::ConfigError {
    fn into_py_err(self) -> PyErr {
        // A configuration file that cannot be read is bad input too: ConfigError, field None.
        // A dict's type errors read `wind.spectrum: unknown variant ...`, without the CLI's
        // source prefix (`dict: `), which names nothing the Python user wrote.
        let message = match &self {
            windtrain::core::ConfigError::Parse {
                source_name,
                message,
            } if source_name == "dict" => message.clone(),
            windtrain::core::ConfigError::Io { .. } => {
                let message = self.to_string();
                return Python::attach(|py| match config_file_error_type(py) {
                    Ok(t) => {
                        let err = PyErr::from_type(t, message);
                        let _ = err.value(py).setattr("field", py.None());
                        err
                    }
                    Err(_) => pyo3::exceptions::PyOSError::new_err(message),
                });
            }
            _ => self.to_string(),
        };
        config_error(self.field(), message)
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

impl IntoPyErr for windtrain::wind::WindError {
    fn into_py_err(self) -> PyErr {
        kind_error(self.kind(), self.field(), self.to_string())
    }
}

impl IntoPyErr for windtrain::aero::AeroError {
    fn into_py_err(self) -> PyErr {
        kind_error(self.kind(), self.field(), self.to_string())
    }
}

impl IntoPyErr for windtrain::gear::GearError {
    fn into_py_err(self) -> PyErr {
        kind_error(self.kind(), self.field(), self.to_string())
    }
}

impl IntoPyErr for windtrain::study::StudyError {
    fn into_py_err(self) -> PyErr {
        kind_error(self.kind(), self.field(), self.to_string())
    }
}

impl IntoPyErr for windtrain::fatigue::FatigueError {
    /// As the study error a campaign reports: a bad setting is a configuration error naming its
    /// field, unusable data is data.
    fn into_py_err(self) -> PyErr {
        use windtrain::fatigue::FatigueError as F;
        use windtrain::study::StudyError as E;
        match self {
            F::Config(c) => E::Config(c).into_py_err(),
            F::Data(d) => E::Data(d).into_py_err(),
        }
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
