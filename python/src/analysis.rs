//! The paper's post-processing on plain arrays (eqs. 39-41): load sharing from mesh forces, window
//! statistics, contribution rates and the real-time rate of change.
//!
//! Inputs are any array-likes of numbers (lists, numpy arrays of any float or int dtype, read-only
//! arrays); outputs are new numpy arrays moved from Rust without a copy, and dicts.

use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use windtrain::paper::contribution::{self, ContributionRates, RemovalRuns};
use windtrain::study::loadsharing;

use crate::errors::{PyResultExt, config_error};

/// Rows of a 2-D array as vectors.
fn rows(a: &PyArrayLike2<'_, f64, AllowTypeChange>) -> Vec<Vec<f64>> {
    a.as_array()
        .rows()
        .into_iter()
        .map(|r| r.to_vec())
        .collect()
}

/// Eq. 39: `sl[i, t] = N F[i, t] / sum_j F[j, t]` from mesh forces `forces` (n_planets, nt) in N.
#[pyfunction]
pub fn load_sharing<'py>(
    py: Python<'py>,
    forces: PyArrayLike2<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = rows(&forces);
    let sl = py.detach(|| loadsharing::sl_from_forces(&f)).py_err()?;
    crate::convert::arr2(py, sl)
}

/// Eq. 40 and statistics of `sl` (n_planets, nt) on `time_s` (nt,) over `t >= transient_s`: a
/// dict with `global_sl`, `amplitude` (SL - 1), `peak_to_peak`, `mean`, `min`, `std`,
/// `window_start_s`, `window_end_s`, `samples`.
#[pyfunction]
#[pyo3(signature = (time_s, sl, *, transient_s = 0.0))]
pub fn window_stats<'py>(
    py: Python<'py>,
    time_s: PyArrayLike1<'py, f64, AllowTypeChange>,
    sl: PyArrayLike2<'py, f64, AllowTypeChange>,
    transient_s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let t = time_s.as_array().to_vec();
    // A NaN time would silently drop samples, a decreasing one mis-weight them.
    if let Some((k, x)) = t.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(config_error(
            Some("time_s"),
            format!("time_s[{k}] = {x} is not a finite number"),
        ));
    }
    if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(config_error(
            Some("time_s"),
            format!(
                "time_s must increase: time_s[{}] = {} follows time_s[{k}] = {}",
                k + 1,
                t[k + 1],
                t[k]
            ),
        ));
    }
    let s = rows(&sl);
    let st = loadsharing::window_stats(&t, &s, transient_s).py_err()?;
    pythonize::pythonize(py, &st).py_err()
}

fn removal_runs(
    time_s: &PyArrayLike1<'_, f64, AllowTypeChange>,
    all: &PyArrayLike1<'_, f64, AllowTypeChange>,
    no_turbulence: &PyArrayLike1<'_, f64, AllowTypeChange>,
    no_tower_shadow: &PyArrayLike1<'_, f64, AllowTypeChange>,
    no_wind_shear: &PyArrayLike1<'_, f64, AllowTypeChange>,
) -> RemovalRuns {
    RemovalRuns {
        time_s: time_s.as_array().to_vec(),
        all: all.as_array().to_vec(),
        no_turbulence: no_turbulence.as_array().to_vec(),
        no_tower_shadow: no_tower_shadow.as_array().to_vec(),
        no_wind_shear: no_wind_shear.as_array().to_vec(),
    }
}

/// `Option` samples as a numpy array with NaN where the rate is undefined.
fn nan_array<'py>(py: Python<'py>, v: &[Option<f64>]) -> Bound<'py, PyArray1<f64>> {
    v.iter()
        .map(|x| x.unwrap_or(f64::NAN))
        .collect::<Vec<f64>>()
        .into_pyarray(py)
}

fn rates_dict<'py>(py: Python<'py>, r: &ContributionRates) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("definition", &r.definition)?;
    d.set_item("time_s", r.time_s.clone().into_pyarray(py))?;
    d.set_item("turbulence_pct", nan_array(py, &r.turbulence_pct))?;
    d.set_item("tower_shadow_pct", nan_array(py, &r.tower_shadow_pct))?;
    d.set_item("wind_shear_pct", nan_array(py, &r.wind_shear_pct))?;
    d.set_item("mean_pct", pythonize::pythonize(py, &r.mean_pct).py_err()?)?;
    d.set_item("min_pct", pythonize::pythonize(py, &r.min_pct).py_err()?)?;
    d.set_item("max_pct", pythonize::pythonize(py, &r.max_pct).py_err()?)?;
    d.set_item("undefined_samples", r.undefined_samples)?;
    Ok(d)
}

/// Eq. 41 contribution rates of turbulence, tower shadow and wind shear from the coefficient with
/// all effects (`all`) and with each removed, on `time_s`. `definition="paper"` is eq. 41 as
/// printed; `"robust"` uses absolute differences (bounded in [0, 100] %). Samples where the
/// denominator vanishes are NaN in the arrays and counted in `undefined_samples`.
#[pyfunction]
#[pyo3(signature = (time_s, all, no_turbulence, no_tower_shadow, no_wind_shear, *, definition = "paper"))]
pub fn contribution_rates<'py>(
    py: Python<'py>,
    time_s: PyArrayLike1<'py, f64, AllowTypeChange>,
    all: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_turbulence: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_tower_shadow: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_wind_shear: PyArrayLike1<'py, f64, AllowTypeChange>,
    definition: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let runs = removal_runs(
        &time_s,
        &all,
        &no_turbulence,
        &no_tower_shadow,
        &no_wind_shear,
    );
    let r = match definition {
        "paper" => contribution::contribution_rates_paper(&runs),
        "robust" => contribution::contribution_rates_robust(&runs),
        other => {
            return Err(config_error(
                Some("definition"),
                format!("definition = {other:?} is not one of 'paper', 'robust'"),
            ));
        }
    }
    .py_err()?;
    rates_dict(py, &r)
}

/// Integrated share of each factor over the whole series, percent: a dict with `turbulence`,
/// `tower_shadow`, `wind_shear`.
#[pyfunction]
pub fn integrated_shares<'py>(
    py: Python<'py>,
    time_s: PyArrayLike1<'py, f64, AllowTypeChange>,
    all: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_turbulence: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_tower_shadow: PyArrayLike1<'py, f64, AllowTypeChange>,
    no_wind_shear: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyAny>> {
    let runs = removal_runs(
        &time_s,
        &all,
        &no_turbulence,
        &no_tower_shadow,
        &no_wind_shear,
    );
    let r = contribution::integrated_shares(&runs).py_err()?;
    pythonize::pythonize(py, &r).py_err()
}

/// Eq. 41's real-time rate of change `(all - steady) / steady * 100`, percent.
#[pyfunction]
pub fn rate_of_change<'py>(
    py: Python<'py>,
    all: PyArrayLike1<'py, f64, AllowTypeChange>,
    steady: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = all.as_array().to_vec();
    let s = steady.as_array().to_vec();
    let r = contribution::rate_of_change(&a, &s).py_err()?;
    Ok(r.into_pyarray(py))
}

/// Add this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_sharing, m)?)?;
    m.add_function(wrap_pyfunction!(window_stats, m)?)?;
    m.add_function(wrap_pyfunction!(contribution_rates, m)?)?;
    m.add_function(wrap_pyfunction!(integrated_shares, m)?)?;
    m.add_function(wrap_pyfunction!(rate_of_change, m)?)?;
    Ok(())
}
