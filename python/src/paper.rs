//! The paper's analyses (sections 3-4) from Python, each a long call on a scenario.
//!
//! Results are the study crate's serialisable structs turned into dicts with numpy arrays
//! ([`crate::convert::to_py`]); the five effect runs behind eq. 41 and Figs. 16-23 stay a native
//! object so that the contribution and dynamics analyses can run on them without a round trip.

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use windtrain::paper::PaperTable;
use windtrain::paper::analyses::{self, EffectRuns, Effects};

use crate::PyScenario;
use crate::convert::to_py;
use crate::errors::{PyResultExt, argument_error};
use crate::runner;

/// Figs. 9-11: blade and hub torque over one revolution from t = 10 s with shear only, shear and
/// tower shadow, and all three effects; a dict.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, n_threads = None, progress = false))]
pub fn paper_torque_over_revolution<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    let threads = runner::threads_arg(n_threads)?;
    let r = runner::run(py, "figs 9-11", threads, progress, |p| {
        analyses::torque_over_revolution(&s, p)
    })?
    .py_err()?;
    to_py(py, &r)
}

fn values(name: &str, a: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<Vec<f64>> {
    let v = a.as_array().to_vec();
    if v.is_empty() {
        return Err(argument_error(name, "[]", "at least one value"));
    }
    if let Some(bad) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(argument_error(name, bad, "(0, inf) N/m"));
    }
    Ok(v)
}

/// Figs. 12-15: global SL over a grid of `x_parameter` (a dotted stiffness path, default the sun
/// support) times the planet support stiffness, with shear and shadow and no turbulence; the hub
/// torque is computed once. Arrays are `[y][x]`.
#[pyfunction]
#[pyo3(signature = (scenario, x_parameter, x_n_per_m, y_n_per_m, *, n_threads = None, progress = false))]
#[allow(clippy::too_many_arguments)] // plain inputs, each a distinct knob
pub fn paper_stiffness_grid<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    x_parameter: &str,
    x_n_per_m: PyArrayLike1<'py, f64, AllowTypeChange>,
    y_n_per_m: PyArrayLike1<'py, f64, AllowTypeChange>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    let xs = values("x_n_per_m", x_n_per_m)?;
    let ys = values("y_n_per_m", y_n_per_m)?;
    let threads = runner::threads_arg(n_threads)?;
    let x_parameter = x_parameter.to_string();
    let r = runner::run(py, "stiffness grid", threads, progress, |p| {
        analyses::stiffness_grid(&s, &x_parameter, &xs, &ys, None, false, p)
    })?
    .py_err()?;
    to_py(py, &r)
}

/// The effect switches from a `(turbulence, shear, shadow)` tuple or a mapping with the keys
/// `turbulence`, `tower_shadow`, `wind_shear` (a key left out is off).
fn effects_arg(effects: &Bound<'_, PyAny>) -> PyResult<Effects> {
    if let Ok(t) = effects.extract::<(bool, bool, bool)>() {
        return Ok(t.into());
    }
    if effects.is_instance_of::<pyo3::types::PyDict>() {
        // The study crate's reading (serde, as a configuration: unknown keys named).
        let v = crate::config::bounded_value(effects, "effects")?;
        return Effects::from_value(v).py_err();
    }
    Err(pyo3::exceptions::PyTypeError::new_err(
        "effects: expected a (turbulence, shear, shadow) tuple of bools or a dict with \
         the keys 'turbulence', 'tower_shadow', 'wind_shear'",
    ))
}

/// Tables 3-4: one run per value of `parameter` with the effects (turbulence, shear, shadow).
///
/// For the paper's two parameters (`wind.shear_exponent`, `wind.tower_top_radius_m`) the values,
/// effects and label default to the paper's table ([`windtrain::paper::TABLE3`] and
/// `TABLE4`, the ones `windtrain paper` uses); for any other parameter `values` is required and
/// the effects default to wind shear alone.
#[pyfunction]
#[pyo3(signature = (scenario, parameter, values = None, *, effects = None, label = None, n_threads = None, progress = false))]
#[allow(clippy::too_many_arguments)] // plain inputs, each a distinct knob
pub fn paper_one_factor_table<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    parameter: &str,
    values: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    effects: Option<&Bound<'py, PyAny>>,
    label: Option<String>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    let table = PaperTable::for_parameter(parameter);
    let v = match (values, table) {
        (Some(a), _) => a.as_array().to_vec(),
        (None, Some(t)) => t.default_values(&s.study.paper).to_vec(),
        (None, None) => {
            return Err(crate::errors::config_error(
                Some("values"),
                format!("values: give the values to sweep {parameter:?} over"),
            ));
        }
    };
    if v.is_empty() {
        return Err(argument_error("values", "[]", "at least one value"));
    }
    let (effects, label) = match (effects, table) {
        (Some(e), _) => {
            let e = effects_arg(e)?;
            (e, label.unwrap_or_else(|| e.label()))
        }
        (None, Some(t)) => (t.effects, label.unwrap_or_else(|| t.label.to_string())),
        (None, None) => (
            Effects::SHEAR,
            label.unwrap_or_else(|| Effects::SHEAR.label()),
        ),
    };
    let threads = runner::threads_arg(n_threads)?;
    let parameter = parameter.to_string();
    let r = runner::run(py, "one-factor table", threads, progress, |p| {
        analyses::one_factor_table(&s, &parameter, &v, effects, &label, None, false, p)
    })?
    .py_err()?;
    to_py(py, &r)
}

/// Global SL over `n_seeds` seeds (from the scenario's seed) with every effect on, compared with
/// the design factor K_gamma.
#[pyfunction]
#[pyo3(signature = (scenario = None, n_seeds = 3, *, n_threads = None, progress = false))]
pub fn paper_seed_spread<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    n_seeds: i64,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    if !(1..=10_000).contains(&n_seeds) {
        return Err(argument_error("n_seeds", n_seeds, "[1, 10000]"));
    }
    let threads = runner::threads_arg(n_threads)?;
    let r = runner::run(py, "seeds", threads, progress, |p| {
        analyses::seed_spread(&s, n_seeds as usize, p)
    })?
    .py_err()?;
    to_py(py, &r)
}

/// Global SL from cut-in to cut-out at the given hub wind speeds, m/s.
#[pyfunction]
#[pyo3(signature = (scenario, speeds_m_s, *, n_threads = None, progress = false))]
pub fn paper_wind_speed_bins<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    speeds_m_s: PyArrayLike1<'py, f64, AllowTypeChange>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    let v = speeds_m_s.as_array().to_vec();
    if v.is_empty() {
        return Err(argument_error("speeds_m_s", "[]", "at least one speed"));
    }
    let threads = runner::threads_arg(n_threads)?;
    let r = runner::run(py, "wind bins", threads, progress, |p| {
        analyses::wind_speed_bins(&s, &v, p)
    })?
    .py_err()?;
    to_py(py, &r)
}

/// The five runs on one seed behind eq. 41 and Figs. 16-23: all effects, each removed, steady.
#[pyclass(module = "windtrain._windtrain", name = "EffectRuns", frozen)]
pub struct PyEffectRuns {
    inner: EffectRuns,
}

#[pymethods]
impl PyEffectRuns {
    /// One run as a dict of arrays: `"all"`, `"no_turbulence"`, `"no_tower_shadow"`,
    /// `"no_wind_shear"` or `"steady"`.
    fn run<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let r = match name {
            "all" => &self.inner.all,
            "no_turbulence" => &self.inner.no_turbulence,
            "no_tower_shadow" => &self.inner.no_tower_shadow,
            "no_wind_shear" => &self.inner.no_wind_shear,
            "steady" => &self.inner.steady,
            other => {
                return Err(crate::errors::config_error(
                    Some("name"),
                    format!(
                        "name = {other:?} is not one of 'all', 'no_turbulence', \
                         'no_tower_shadow', 'no_wind_shear', 'steady'"
                    ),
                ));
            }
        };
        crate::pipeline::run_dict(py, r.clone())
    }

    /// Eq. 41 contribution rates (paper and robust) of each effect on sl_rp1 and sl_sp1, Figs. 16-17.
    fn contribution<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = analyses::contribution_analysis(&self.inner).py_err()?;
        to_py(py, &r)
    }

    /// Mesh forces and displacements with turbulence against steady inflow, Figs. 18-23.
    fn dynamics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = analyses::dynamics_comparison(&self.inner).py_err()?;
        to_py(py, &r)
    }

    fn __repr__(&self) -> String {
        format!(
            "EffectRuns(seed={}, nt={})",
            self.inner.all.scenario.simulation.seed,
            self.inner.all.gear.time_s.len()
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, pyo3::types::PyBytes>,))> {
        let st = serde_json::to_vec(&slf.get().inner)
            .map_err(|e| crate::errors::SimulationError::new_err(e.to_string()))?;
        Ok((
            slf.get_type().getattr("_from_state")?,
            (pyo3::types::PyBytes::new(slf.py(), &st),),
        ))
    }

    /// Rebuild from pickle state (JSON bytes).
    #[staticmethod]
    fn _from_state(state: &[u8]) -> PyResult<Self> {
        let inner: EffectRuns = serde_json::from_slice(state)
            .map_err(|e| crate::errors::config_error(None, format!("pickle state: {e}")))?;
        Ok(PyEffectRuns { inner })
    }
}

/// Run the five effect cases of eq. 41 and Figs. 16-23 in parallel on the scenario's seed.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, n_threads = None, progress = false))]
pub fn paper_effect_runs(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<PyEffectRuns> {
    let s = PyScenario::extract_arg(scenario, "scenario")?;
    let threads = runner::threads_arg(n_threads)?;
    let r = runner::run(py, "effect runs", threads, progress, |p| {
        analyses::effect_runs(&s, p)
    })?
    .py_err()?;
    Ok(PyEffectRuns { inner: r })
}

/// Most values [`log_space`] makes.
const MAX_LOG_SPACE: usize = 10_000_000;

/// `n` log-spaced values from `lo` to `hi` (the stiffness grids' spacing).
#[pyfunction]
pub fn log_space<'py>(
    py: Python<'py>,
    lo: f64,
    hi: f64,
    n: usize,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    if !(lo.is_finite() && lo > 0.0) {
        return Err(argument_error("lo", lo, "(0, inf)"));
    }
    if !(hi.is_finite() && hi >= lo) {
        return Err(argument_error("hi", hi, "[lo, inf)"));
    }
    // The values are allocated at once: a count far beyond any grid (13 x 13 in --full) is
    // refused instead of aborting the interpreter on a failed allocation.
    if !(1..=MAX_LOG_SPACE).contains(&n) {
        return Err(argument_error("n", n, &format!("[1, {MAX_LOG_SPACE}]")));
    }
    Ok(numpy::IntoPyArray::into_pyarray(
        analyses::log_space(lo, hi, n),
        py,
    ))
}

/// Add this module's classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEffectRuns>()?;
    m.add_function(wrap_pyfunction!(paper_torque_over_revolution, m)?)?;
    m.add_function(wrap_pyfunction!(paper_stiffness_grid, m)?)?;
    m.add_function(wrap_pyfunction!(paper_one_factor_table, m)?)?;
    m.add_function(wrap_pyfunction!(paper_seed_spread, m)?)?;
    m.add_function(wrap_pyfunction!(paper_wind_speed_bins, m)?)?;
    m.add_function(wrap_pyfunction!(paper_effect_runs, m)?)?;
    m.add_function(wrap_pyfunction!(log_space, m)?)?;
    Ok(())
}
