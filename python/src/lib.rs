//! Python bindings of windtrain: a thin pyo3 layer over the Rust crates.
//!
//! The native module is `windtrain._windtrain`; users import `windtrain`, whose Python layer
//! re-exports what is here with docstrings. Errors map to the exception hierarchy in
//! [`errors`]; long calls release the GIL.

// pyo3's macros expand to code that trips these lints.
#![allow(unsafe_code)]

mod errors;

use pyo3::prelude::*;

/// The native module `windtrain._windtrain`.
#[pymodule]
fn _windtrain(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", windtrain::VERSION)?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(default_scenario, m)?)?;
    Ok(())
}

/// The paper's default scenario as a dict (every field, SI units).
#[pyfunction]
fn default_scenario(py: Python<'_>) -> PyResult<Py<PyAny>> {
    let s = windtrain::study::Scenario::default();
    let obj =
        pythonize::pythonize(py, &s).map_err(|e| errors::ConfigError::new_err(e.to_string()))?;
    Ok(obj.unbind())
}
