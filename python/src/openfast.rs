//! OpenFAST output files from Python: read a `.out` / `.outb` and turn its rotor torque into the
//! gear stage's input (see `windtrain_study::openfast_out`).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use windtrain::study::openfast_out::{self, OpenFastError};

use crate::convert::{arr1, arr2};
use crate::errors::config_error;

fn py_err(e: OpenFastError) -> PyErr {
    match e {
        OpenFastError::Io { .. } => pyo3::exceptions::PyOSError::new_err(e.to_string()),
        OpenFastError::Channel { .. } => config_error(Some("channels"), e.to_string()),
        other => pyo3::exceptions::PyValueError::new_err(other.to_string()),
    }
}

/// Read an OpenFAST output file (binary if `.outb`, else text): a dict with `path`,
/// `description`, `names`, `units` (file units, without parentheses), `time_s` (nt,) and `data`
/// (n_channels, nt).
#[pyfunction]
pub fn read_openfast_out(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let f = py.detach(|| openfast_out::read(&path)).map_err(py_err)?;
    let d = PyDict::new(py);
    d.set_item("path", &f.path)?;
    d.set_item("description", &f.description)?;
    d.set_item("names", &f.names)?;
    d.set_item("units", &f.units)?;
    d.set_item("time_s", arr1(py, f.time_s))?;
    d.set_item("data", arr2(py, f.channels)?)?;
    Ok(d)
}

/// The rotor loads in an OpenFAST output file as the gear stage's input (the keys of an
/// `AeroSeries`): hub torque from RotTorq / LSShftTq in N m, azimuth, power from RotSpeed.
#[pyfunction]
pub fn openfast_aero(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let a = py
        .detach(|| openfast_out::read(&path).and_then(|f| f.to_aero_series()))
        .map_err(py_err)?;
    crate::pipeline::aero_dict(py, a)
}

/// The same rotor loads from an `OpenFastOutput`'s data in memory (its `path`, `description`,
/// `names`, `units`, `time_s`, `data`), so `aero_series()` works after the file is gone, after
/// `os.chdir`, or on a Dask worker that has only the pickled object.
#[pyfunction]
pub fn openfast_aero_data<'py>(
    py: Python<'py>,
    output: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let get = |k: &str| output.get_item(k);
    let data: Vec<Vec<f64>> = get("data")?
        .call_method0("tolist")?
        .extract()
        .map_err(|e| config_error(Some("data"), format!("OpenFAST data: {e}")))?;
    let f = openfast_out::OpenFastOutput {
        path: get("path")?.extract()?,
        description: get("description")?.extract()?,
        names: get("names")?.extract()?,
        units: get("units")?.extract()?,
        time_s: get("time_s")?.call_method0("tolist")?.extract()?,
        channels: data,
    };
    let a = py.detach(|| f.to_aero_series()).map_err(py_err)?;
    crate::pipeline::aero_dict(py, a)
}

/// Add this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_openfast_out, m)?)?;
    m.add_function(wrap_pyfunction!(openfast_aero, m)?)?;
    m.add_function(wrap_pyfunction!(openfast_aero_data, m)?)?;
    Ok(())
}
