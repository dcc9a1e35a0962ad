//! The exception hierarchy of the Python module and the mapping from Rust errors.
//!
//! `WindtrainError` is the base; `ConfigError` (also a `ValueError`) is bad input;
//! `SimulationError` is a run that failed (for example went unstable); `CancelledError` is a run
//! stopped by Ctrl-C or a cancel request.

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
    "Bad input: names the field, its value and the allowed range."
);
create_exception!(
    windtrain,
    SimulationError,
    WindtrainError,
    "A simulation that could not finish (e.g. went unstable)."
);
create_exception!(
    windtrain,
    CancelledError,
    WindtrainError,
    "A long call stopped by Ctrl-C or a cancel request."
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
