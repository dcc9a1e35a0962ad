//! `windtrain.calibrate`: fit free scenario parameters to target load-sharing values (the Rust
//! `windtrain_study::calibrate`), as a dict the Python layer wraps in `CalibrationResult`.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use windtrain::study::calibrate::{
    CalibrationSpec, FreeParameter, Target, calibrate as run_calibration, calibrated_toml,
    paper_table3_conditions, write_calibrated,
};

use crate::PyScenario;
use crate::convert::{arr1, arr2, to_py};
use crate::errors::{PyResultExt, argument_error, config_error};
use crate::runner;

/// Calibrate a scenario to target load-sharing values; a dict (see `windtrain.calibrate`).
#[pyfunction]
#[pyo3(signature = (
    scenario = None, *, targets, free, conditions = None, paper_table3 = false, tolerance = 1e-4,
    max_iterations = 60, superpose = true, extra_starts = 6, out = None, overwrite = false,
    n_threads = None, progress = false
))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    targets: &Bound<'py, PyDict>,
    free: &Bound<'py, PyDict>,
    conditions: Option<Vec<String>>,
    paper_table3: bool,
    tolerance: f64,
    max_iterations: i64,
    superpose: bool,
    extra_starts: i64,
    out: Option<std::path::PathBuf>,
    overwrite: bool,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(path) = &out {
        // Checked before the work: a file of a recorded result is not replaced by surprise.
        crate::outdir::check_file(path, "calibrated scenario", overwrite)?;
    }
    let base = PyScenario::extract_arg(scenario, "scenario")?;
    let mut spec = CalibrationSpec::default();
    for (k, v) in targets.iter() {
        let quantity: String = k
            .extract()
            .map_err(|_| config_error(Some("targets"), "targets: keys must be quantity names"))?;
        let value: f64 = v.extract().map_err(|_| {
            config_error(
                Some(&format!("targets[{quantity:?}]")),
                format!("targets[{quantity:?}] must be a number"),
            )
        })?;
        spec.target.push(Target { quantity, value });
    }
    for (k, v) in free.iter() {
        let path: String = k
            .extract()
            .map_err(|_| config_error(Some("free"), "free: keys must be field paths"))?;
        // The study crate's one reading of the bounds (serde; its errors name the key and value).
        let bounds = crate::config::bounded_value(&v, &format!("free[{path:?}]"))?;
        spec.free
            .push(FreeParameter::from_bounds(&path, bounds).py_err()?);
    }
    if paper_table3 {
        spec.conditions.extend(paper_table3_conditions(&base));
    }
    spec.conditions.extend(conditions.unwrap_or_default());
    spec.tolerance = tolerance;
    spec.max_iterations = usize::try_from(max_iterations)
        .map_err(|_| argument_error("max_iterations", max_iterations, "1..=10000"))?;
    spec.extra_starts = usize::try_from(extra_starts)
        .map_err(|_| argument_error("extra_starts", extra_starts, "0..=1000"))?;
    spec.superpose = superpose;
    windtrain::core::Validate::validate(&spec).py_err()?;
    let threads = runner::threads_arg(n_threads)?;
    let c = runner::run(py, "calibrate", threads, progress, |p| {
        run_calibration(&base, &spec, p)
    })?
    .py_err()?;
    if let Some(path) = &out {
        write_calibrated(&c, path, "Calibrated scenario (windtrain.calibrate)").py_err()?;
    }
    let d = PyDict::new(py);
    d.set_item("parameters", to_py(py, &c.parameters)?)?;
    d.set_item("targets", to_py(py, &c.targets)?)?;
    d.set_item("sensitivity", arr2(py, c.sensitivity.clone())?)?;
    d.set_item(
        "sensitivity_scaled",
        arr2(py, c.sensitivity_scaled.clone())?,
    )?;
    d.set_item("singular_values", arr1(py, c.singular_values.clone()))?;
    d.set_item("rank", c.rank)?;
    d.set_item("condition", c.condition)?;
    d.set_item("unique", c.unique)?;
    d.set_item("uniqueness", &c.uniqueness)?;
    d.set_item("alternatives", to_py(py, &c.alternatives)?)?;
    d.set_item("feasible", c.feasible)?;
    d.set_item("verdict", &c.verdict)?;
    d.set_item("tolerance", c.tolerance)?;
    d.set_item("conditions", c.conditions.clone())?;
    d.set_item("iterations", c.iterations)?;
    d.set_item("starts", c.starts)?;
    d.set_item("simulations", c.simulations)?;
    d.set_item("evaluations", c.evaluations)?;
    d.set_item("elapsed_s", c.elapsed_s)?;
    d.set_item(
        "toml",
        calibrated_toml(&c, "Calibrated scenario (windtrain.calibrate)").py_err()?,
    )?;
    d.set_item("scenario", PyScenario { inner: c.scenario })?;
    Ok(d)
}

/// Register the calibration function.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    Ok(())
}
