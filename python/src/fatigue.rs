//! Fatigue, load duration and wind climate from Python (issue 11): rainflow counting, DELs,
//! the carrier-torque LDD with its ISO 6336-6 equivalent torque, K_gamma per torque bin and the
//! IEC 61400-1 wind-speed bins. Plain arrays in, dicts of numpy arrays out; `windtrain.fatigue`
//! turns them into pandas DataFrames with units.

use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use windtrain::campaign::climate::ClimateConfig;
use windtrain::fatigue::{self, DelConfig, EquivalentCycles, LifetimeCase, Speed, TorqueBins};

use crate::config_class;
use crate::errors::{PyResultExt, argument_error, config_error};

config_class!(
    PyClimateConfig,
    "ClimateConfig",
    windtrain::campaign::climate::ClimateConfig
);

type Arr1<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
type Arr2<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// Rows of a 2-D array as vectors.
fn rows(a: &Arr2<'_>) -> Vec<Vec<f64>> {
    a.as_array()
        .rows()
        .into_iter()
        .map(|r| r.to_vec())
        .collect()
}

/// The DEL settings from the keyword arguments (at most one of `n_ref` and `frequency_hz`).
fn del_config(
    wohler_exponents: Option<Vec<f64>>,
    n_ref: Option<f64>,
    frequency_hz: Option<f64>,
) -> PyResult<DelConfig> {
    let equivalent = match (n_ref, frequency_hz) {
        (Some(_), Some(_)) => {
            return Err(config_error(
                Some("n_ref"),
                "give either n_ref (a fixed cycle count) or frequency_hz (N_eq = f * duration), not both",
            ));
        }
        (Some(n_ref), None) => EquivalentCycles::Count { n_ref },
        (None, Some(frequency_hz)) => EquivalentCycles::Frequency { frequency_hz },
        (None, None) => EquivalentCycles::default(),
    };
    let cfg = DelConfig {
        wohler_exponents: wohler_exponents
            .unwrap_or_else(|| fatigue::DEFAULT_WOHLER_EXPONENTS.to_vec()),
        equivalent,
    };
    windtrain::core::Validate::validate(&cfg).py_err()?;
    Ok(cfg)
}

/// Torque bins from `edges_n_m` or `n_bins` (default 20 equal bins over the data).
fn torque_bins(edges_n_m: Option<Vec<f64>>, n_bins: Option<i64>) -> PyResult<TorqueBins> {
    match (edges_n_m, n_bins) {
        (Some(_), Some(_)) => Err(config_error(
            Some("edges_n_m"),
            "give either edges_n_m or n_bins, not both",
        )),
        (Some(edges_n_m), None) => Ok(TorqueBins::Edges { edges_n_m }),
        (None, Some(n)) => {
            if !(1..=100_000).contains(&n) {
                return Err(argument_error("n_bins", n, "[1, 100000]"));
            }
            Ok(TorqueBins::Count { n_bins: n as usize })
        }
        (None, None) => Ok(TorqueBins::default()),
    }
}

/// The T_eq exponents (default contact and bending), each in [1, 30].
fn torque_exponents(exponents: Option<Vec<f64>>) -> PyResult<Vec<f64>> {
    let exponents = exponents.unwrap_or_else(|| {
        vec![
            fatigue::CONTACT_TORQUE_EXPONENT,
            fatigue::BENDING_TORQUE_EXPONENT,
        ]
    });
    for (i, p) in exponents.iter().enumerate() {
        if !(p.is_finite() && (1.0..=30.0).contains(p)) {
            return Err(argument_error(&format!("exponents[{i}]"), p, "[1, 30]"));
        }
    }
    Ok(exponents)
}

fn dels_dict<'py>(
    py: Python<'py>,
    d: &[fatigue::DamageEquivalentLoad],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item(
        "wohler_exponent",
        d.iter()
            .map(|x| x.wohler_exponent)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "del",
        d.iter().map(|x| x.del).collect::<Vec<_>>().into_pyarray(py),
    )?;
    out.set_item("n_eq", d.first().map_or(f64::NAN, |x| x.n_eq))?;
    Ok(out)
}

/// ASTM E1049-85 rainflow cycles of `series`: a dict of arrays `range`, `mean` (series unit),
/// `count` (1.0 or 0.5), `start`, `end` (sample indices of the range's turning points).
#[pyfunction]
pub fn fatigue_rainflow<'py>(py: Python<'py>, series: Arr1<'py>) -> PyResult<Bound<'py, PyDict>> {
    let x = series.as_array().to_vec();
    let c = py.detach(|| fatigue::rainflow(&x)).py_err()?;
    let out = PyDict::new(py);
    out.set_item("range", c.range.into_pyarray(py))?;
    out.set_item("mean", c.mean.into_pyarray(py))?;
    out.set_item("count", c.count.into_pyarray(py))?;
    let idx = |v: Vec<usize>| v.into_iter().map(|i| i as i64).collect::<Vec<i64>>();
    out.set_item("start", idx(c.start).into_pyarray(py))?;
    out.set_item("end", idx(c.end).into_pyarray(py))?;
    Ok(out)
}

/// Damage-equivalent loads of `series` lasting `duration_s` s, one per Wohler exponent
/// (default 3, 4, 5, 8, 10), over `n_ref` cycles or N_eq = `frequency_hz` * duration (default
/// 1 Hz): a dict with `wohler_exponent`, `del` (series unit) and `n_eq`.
#[pyfunction]
#[pyo3(signature = (series, duration_s, *, wohler_exponents = None, n_ref = None, frequency_hz = None))]
pub fn fatigue_dels<'py>(
    py: Python<'py>,
    series: Arr1<'py>,
    duration_s: f64,
    wohler_exponents: Option<Vec<f64>>,
    n_ref: Option<f64>,
    frequency_hz: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = del_config(wohler_exponents, n_ref, frequency_hz)?;
    let x = series.as_array().to_vec();
    let d = py
        .detach(|| fatigue::damage_equivalent_loads(&x, duration_s, &cfg))
        .py_err()?;
    dels_dict(py, &d)
}

/// Lifetime DELs over cases: `series` (one array per case), `duration_s` (per case) and `hours`
/// (lifetime hours each case stands for); N_ref is `n_ref` or `frequency_hz` * 3600 * sum(hours)
/// (default 1 Hz). A dict with `wohler_exponent`, `del`, `n_eq`.
#[pyfunction]
#[pyo3(signature = (series, duration_s, hours, *, wohler_exponents = None, n_ref = None, frequency_hz = None))]
pub fn fatigue_lifetime_dels<'py>(
    py: Python<'py>,
    series: Vec<Arr1<'py>>,
    duration_s: Vec<f64>,
    hours: Vec<f64>,
    wohler_exponents: Option<Vec<f64>>,
    n_ref: Option<f64>,
    frequency_hz: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = del_config(wohler_exponents, n_ref, frequency_hz)?;
    if duration_s.len() != series.len() || hours.len() != series.len() {
        return Err(config_error(
            Some("hours"),
            format!(
                "series, duration_s and hours must be equally long (one entry per case): got {}, {} and {}",
                series.len(),
                duration_s.len(),
                hours.len()
            ),
        ));
    }
    let xs: Vec<Vec<f64>> = series.iter().map(|s| s.as_array().to_vec()).collect();
    let d = py
        .detach(|| {
            let mut cases = Vec::with_capacity(xs.len());
            for (k, x) in xs.iter().enumerate() {
                let cycles = fatigue::rainflow(x)
                    .map_err(|e| fatigue::FatigueError::Data(format!("series[{k}]: {e}")))?;
                cases.push(LifetimeCase {
                    cycles,
                    duration_s: duration_s[k],
                    hours: hours[k],
                });
            }
            fatigue::lifetime_del(&cases, &cfg)
        })
        .py_err()?;
    dels_dict(py, &d)
}

/// A carrier speed argument: a number (constant, rad/s) or one value per sample.
fn speed_arg(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(w) = obj.extract::<f64>() {
        return Ok(vec![w]);
    }
    let a: Arr1<'_> = obj.extract().map_err(|e| {
        config_error(
            Some("speed_rad_s"),
            format!("speed_rad_s must be a number or a 1-D array of numbers (rad/s): {e}"),
        )
    })?;
    Ok(a.as_array().to_vec())
}

fn speed_of(w: &[f64], constant: bool) -> Speed<'_> {
    if constant {
        Speed::Constant(w[0])
    } else {
        Speed::Series(w)
    }
}

/// Load duration distribution of the carrier torque `torque_n_m` at `time_s` with carrier speed
/// `speed_rad_s` (a number or an array), in `n_bins` equal bins (default 20) or at `edges_n_m`;
/// a dict of bin arrays (`lower_n_m`, `upper_n_m`, `level_n_m`, `time_s`, `revolutions`,
/// `cumulative_time_s`, `cumulative_revolutions`), the totals and overflows, and
/// `equivalent_torque_n_m` (ISO 6336-6, one per entry of `exponents`; default contact 6.61 and
/// bending 8.74; NaN without positive torque).
#[pyfunction]
#[pyo3(signature = (time_s, torque_n_m, speed_rad_s, *, edges_n_m = None, n_bins = None, exponents = None))]
pub fn fatigue_load_duration<'py>(
    py: Python<'py>,
    time_s: Arr1<'py>,
    torque_n_m: Arr1<'py>,
    speed_rad_s: &Bound<'py, PyAny>,
    edges_n_m: Option<Vec<f64>>,
    n_bins: Option<i64>,
    exponents: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let bins = torque_bins(edges_n_m, n_bins)?;
    let exponents = torque_exponents(exponents)?;
    let t = time_s.as_array().to_vec();
    let q = torque_n_m.as_array().to_vec();
    let w = speed_arg(speed_rad_s)?;
    let constant = speed_rad_s.extract::<f64>().is_ok();
    let l = py
        .detach(|| fatigue::load_duration(&t, &q, speed_of(&w, constant), &bins))
        .py_err()?;
    ldd_dict(py, &l, &exponents)
}

/// An LDD as a dict of bin arrays, totals and the equivalent torque per exponent.
fn ldd_dict<'py>(
    py: Python<'py>,
    l: &fatigue::LoadDuration,
    exponents: &[f64],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let col = |f: fn(&fatigue::LoadBin) -> f64| l.bins.iter().map(f).collect::<Vec<f64>>();
    out.set_item("lower_n_m", col(|b| b.lower_n_m).into_pyarray(py))?;
    out.set_item("upper_n_m", col(|b| b.upper_n_m).into_pyarray(py))?;
    out.set_item("level_n_m", col(|b| b.level_n_m).into_pyarray(py))?;
    out.set_item("time_s", col(|b| b.time_s).into_pyarray(py))?;
    out.set_item("revolutions", col(|b| b.revolutions).into_pyarray(py))?;
    out.set_item(
        "cumulative_time_s",
        col(|b| b.cumulative_time_s).into_pyarray(py),
    )?;
    out.set_item(
        "cumulative_revolutions",
        col(|b| b.cumulative_revolutions).into_pyarray(py),
    )?;
    out.set_item("time_below_s", l.time_below_s)?;
    out.set_item("time_above_s", l.time_above_s)?;
    out.set_item("revolutions_below", l.revolutions_below)?;
    out.set_item("revolutions_above", l.revolutions_above)?;
    out.set_item("total_time_s", l.total_time_s)?;
    out.set_item("total_revolutions", l.total_revolutions)?;
    out.set_item("exponents", exponents.to_vec().into_pyarray(py))?;
    out.set_item(
        "equivalent_torque_n_m",
        exponents
            .iter()
            .map(|p| l.equivalent_torque(*p).unwrap_or(f64::NAN))
            .collect::<Vec<f64>>()
            .into_pyarray(py),
    )?;
    Ok(out)
}

/// ISO 6336-6 equivalent torque straight from the samples (no bins), N m, for torque exponent
/// `exponent`; `None` when no sample has positive torque and speed.
#[pyfunction]
pub fn fatigue_equivalent_torque<'py>(
    py: Python<'py>,
    time_s: Arr1<'py>,
    torque_n_m: Arr1<'py>,
    speed_rad_s: &Bound<'py, PyAny>,
    exponent: f64,
) -> PyResult<Option<f64>> {
    let t = time_s.as_array().to_vec();
    let q = torque_n_m.as_array().to_vec();
    let w = speed_arg(speed_rad_s)?;
    let constant = speed_rad_s.extract::<f64>().is_ok();
    py.detach(|| fatigue::equivalent_torque_samples(&t, &q, speed_of(&w, constant), exponent))
        .py_err()
}

/// K_gamma (max planet load / mean planet load) per torque bin from `planet_loads_n`
/// (n_planets, nt) whole-planet loads in N and the carrier torque `torque_n_m` (nt,): a dict of
/// bin arrays (`lower_n_m`, `upper_n_m`, `samples`, `k_gamma_mean`, `k_gamma_max`, NaN for
/// empty bins), `n_planets`, `standard_k_gamma` (IEC 61400-4, None outside 3-7 planets),
/// `k_gamma_max` and `skipped_samples`.
#[pyfunction]
#[pyo3(signature = (torque_n_m, planet_loads_n, *, edges_n_m = None, n_bins = None))]
pub fn fatigue_k_gamma<'py>(
    py: Python<'py>,
    torque_n_m: Arr1<'py>,
    planet_loads_n: Arr2<'py>,
    edges_n_m: Option<Vec<f64>>,
    n_bins: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let bins = torque_bins(edges_n_m, n_bins)?;
    let q = torque_n_m.as_array().to_vec();
    let loads = rows(&planet_loads_n);
    let k = py
        .detach(|| fatigue::k_gamma_by_torque(&q, &loads, &bins))
        .py_err()?;
    k_gamma_dict(py, &k)
}

/// K_gamma bins as a dict of arrays plus the scalars.
fn k_gamma_dict<'py>(py: Python<'py>, k: &fatigue::KGammaByTorque) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let col = |f: fn(&fatigue::KGammaBin) -> f64| k.bins.iter().map(f).collect::<Vec<f64>>();
    out.set_item("lower_n_m", col(|b| b.lower_n_m).into_pyarray(py))?;
    out.set_item("upper_n_m", col(|b| b.upper_n_m).into_pyarray(py))?;
    out.set_item(
        "samples",
        k.bins
            .iter()
            .map(|b| b.samples as i64)
            .collect::<Vec<i64>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "k_gamma_mean",
        col(|b| b.k_gamma_mean.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    out.set_item(
        "k_gamma_max",
        col(|b| b.k_gamma_max.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    out.set_item(
        "k_gamma_of_means",
        col(|b| b.k_gamma_of_means.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    // (n_bins, n_planets) bin-mean planet loads, NaN rows for empty bins.
    let means: Vec<Vec<f64>> = k
        .bins
        .iter()
        .map(|b| {
            if b.planet_mean_load_n.is_empty() {
                vec![f64::NAN; k.n_planets]
            } else {
                b.planet_mean_load_n.clone()
            }
        })
        .collect();
    out.set_item("planet_mean_load_n", crate::convert::arr2(py, means)?)?;
    out.set_item("n_planets", k.n_planets)?;
    out.set_item("standard_k_gamma", k.standard_k_gamma)?;
    out.set_item("k_gamma_max_overall", k.k_gamma_max)?;
    out.set_item("skipped_samples", k.skipped_samples)?;
    Ok(out)
}

/// The IEC 61400-4 design K_gamma for `n_planets` planets (1.10, 1.25, 1.35, 1.44, 1.47 for
/// 3 to 7), `None` outside that table.
#[pyfunction]
pub fn fatigue_standard_k_gamma(n_planets: i64) -> Option<f64> {
    usize::try_from(n_planets)
        .ok()
        .and_then(fatigue::standard_k_gamma)
}

/// Lifetime LDD over campaign cases: per case `time_s[k]`, `torque_n_m[k]`, `speed_rad_s[k]` (a
/// number or an array) and `hours[k]` (lifetime hours it stands for); common bins (`n_bins` over
/// all cases, default 20, or `edges_n_m`). Each case's LDD is scaled by 3600 hours / its duration;
/// the dict is that of `fatigue_load_duration`, in lifetime seconds and revolutions.
#[pyfunction]
#[pyo3(signature = (time_s, torque_n_m, speed_rad_s, hours, *, edges_n_m = None, n_bins = None, exponents = None))]
#[allow(clippy::too_many_arguments)]
pub fn fatigue_lifetime_load_duration<'py>(
    py: Python<'py>,
    time_s: Vec<Arr1<'py>>,
    torque_n_m: Vec<Arr1<'py>>,
    speed_rad_s: Vec<Bound<'py, PyAny>>,
    hours: Vec<f64>,
    edges_n_m: Option<Vec<f64>>,
    n_bins: Option<i64>,
    exponents: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let bins = torque_bins(edges_n_m, n_bins)?;
    let exponents = torque_exponents(exponents)?;
    let n = time_s.len();
    if torque_n_m.len() != n || speed_rad_s.len() != n || hours.len() != n {
        return Err(config_error(
            Some("hours"),
            format!(
                "time_s, torque_n_m, speed_rad_s and hours must be equally long (one entry per case): got {n}, {}, {} and {}",
                torque_n_m.len(),
                speed_rad_s.len(),
                hours.len()
            ),
        ));
    }
    let t: Vec<Vec<f64>> = time_s.iter().map(|a| a.as_array().to_vec()).collect();
    let q: Vec<Vec<f64>> = torque_n_m.iter().map(|a| a.as_array().to_vec()).collect();
    let w: Vec<Vec<f64>> = speed_rad_s.iter().map(speed_arg).collect::<PyResult<_>>()?;
    let constant: Vec<bool> = speed_rad_s
        .iter()
        .map(|s| s.extract::<f64>().is_ok())
        .collect();
    let l = py
        .detach(|| {
            let cases: Vec<fatigue::LddCase<'_>> = (0..n)
                .map(|k| fatigue::LddCase {
                    time_s: &t[k],
                    torque_n_m: &q[k],
                    speed: speed_of(&w[k], constant[k]),
                    hours: hours[k],
                })
                .collect();
            fatigue::lifetime_load_duration(&cases, &bins)
        })
        .py_err()?;
    ldd_dict(py, &l, &exponents)
}

/// K_gamma per torque bin over several cases on common bins: `torque_n_m[k]` (nt_k,) and
/// `planet_loads_n[k]` (n_planets, nt_k) per case; the dict is that of `fatigue_k_gamma`
/// (sample-weighted means, the largest maximum).
#[pyfunction]
#[pyo3(signature = (torque_n_m, planet_loads_n, *, edges_n_m = None, n_bins = None))]
pub fn fatigue_k_gamma_over_cases<'py>(
    py: Python<'py>,
    torque_n_m: Vec<Arr1<'py>>,
    planet_loads_n: Vec<Arr2<'py>>,
    edges_n_m: Option<Vec<f64>>,
    n_bins: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let bins = torque_bins(edges_n_m, n_bins)?;
    if torque_n_m.len() != planet_loads_n.len() {
        return Err(config_error(
            Some("planet_loads_n"),
            format!(
                "torque_n_m and planet_loads_n must be equally long (one entry per case): got {} and {}",
                torque_n_m.len(),
                planet_loads_n.len()
            ),
        ));
    }
    let q: Vec<Vec<f64>> = torque_n_m.iter().map(|a| a.as_array().to_vec()).collect();
    let loads: Vec<Vec<Vec<f64>>> = planet_loads_n.iter().map(rows).collect();
    let k = py
        .detach(|| {
            let cases: Vec<(&[f64], &[Vec<f64>])> = q
                .iter()
                .zip(&loads)
                .map(|(a, b)| (a.as_slice(), b.as_slice()))
                .collect();
            fatigue::k_gamma_over_cases(&cases, &bins)
        })
        .py_err()?;
    k_gamma_dict(py, &k)
}

/// IEC 61400-1 wind-speed bins of a climate given as a `ClimateConfig` or a dict of its fields
/// (merged on the defaults; unknown keys and out-of-range values are `ConfigError`s): a dict of bin arrays
/// (`lower_m_s`, `upper_m_s`, `centre_m_s`, `probability`, `hours`, `sigma_ntm_m_s`), the
/// lifetime and tail hours, the Weibull `shape_k` and `scale_m_s`, and the `config` used.
#[pyfunction]
#[pyo3(signature = (config = None))]
pub fn climate_wind_bins<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg: ClimateConfig = match config {
        Some(c) => match c.cast::<PyClimateConfig>() {
            Ok(k) => k.get().inner.clone(),
            Err(_) => {
                let over = crate::config::to_value(c, "config")?;
                let base = crate::config::tree(&ClimateConfig::default())?;
                crate::config::load_over(base, Some(over))?
            }
        },
        None => ClimateConfig::default(),
    };
    let b = cfg.bins().py_err()?;
    let out = PyDict::new(py);
    let col = |f: fn(&windtrain::campaign::climate::WindBin) -> f64| {
        b.bins.iter().map(f).collect::<Vec<f64>>()
    };
    out.set_item("lower_m_s", col(|x| x.lower_m_s).into_pyarray(py))?;
    out.set_item("upper_m_s", col(|x| x.upper_m_s).into_pyarray(py))?;
    out.set_item("centre_m_s", col(|x| x.centre_m_s).into_pyarray(py))?;
    out.set_item("probability", col(|x| x.probability).into_pyarray(py))?;
    out.set_item("hours", col(|x| x.hours).into_pyarray(py))?;
    out.set_item("sigma_ntm_m_s", col(|x| x.sigma_ntm_m_s).into_pyarray(py))?;
    out.set_item("lifetime_hours", b.lifetime_hours)?;
    out.set_item("hours_below_cut_in", b.hours_below_cut_in)?;
    out.set_item("hours_above_cut_out", b.hours_above_cut_out)?;
    out.set_item("shape_k", b.shape_k)?;
    out.set_item("scale_m_s", b.scale_m_s)?;
    out.set_item("config", pythonize::pythonize(py, &cfg).py_err()?)?;
    Ok(out)
}

/// Add the fatigue and climate functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fatigue_rainflow, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_dels, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_lifetime_dels, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_load_duration, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_equivalent_torque, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_k_gamma, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_lifetime_load_duration, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_k_gamma_over_cases, m)?)?;
    m.add_function(wrap_pyfunction!(fatigue_standard_k_gamma, m)?)?;
    m.add_function(wrap_pyfunction!(climate_wind_bins, m)?)?;
    m.add_class::<PyClimateConfig>()?;
    m.add(
        "FATIGUE_CONTACT_TORQUE_EXPONENT",
        fatigue::CONTACT_TORQUE_EXPONENT,
    )?;
    m.add(
        "FATIGUE_BENDING_TORQUE_EXPONENT",
        fatigue::BENDING_TORQUE_EXPONENT,
    )?;
    m.add(
        "FATIGUE_DEFAULT_WOHLER_EXPONENTS",
        fatigue::DEFAULT_WOHLER_EXPONENTS.to_vec(),
    )?;
    Ok(())
}
