//! Design-load campaigns from Python: the same functions as `windtrain campaign` (run, plan,
//! run one case, collect), results as dicts that the Python layer (`windtrain._campaign`) turns
//! into pandas DataFrames with units.

use std::path::PathBuf;

use pyo3::prelude::*;
use windtrain::campaign as study_campaign;
use windtrain::campaign::{CampaignConfig, CampaignStatus, ResolvedCampaign};

use crate::errors::{PyResultExt, config_error};
use crate::runner;

/// A campaign from a path (TOML or JSON; a relative `base` path is read from the file's folder)
/// or a dict (a relative `base` path is read from the working directory).
fn resolve(config: &Bound<'_, PyAny>) -> PyResult<ResolvedCampaign> {
    if let Ok(path) = config.extract::<PathBuf>() {
        let cfg: CampaignConfig = crate::config::load_file(&path, &[])?;
        return cfg.resolve(path.parent()).py_err();
    }
    if config.cast::<pyo3::types::PyDict>().is_ok() {
        let over = crate::config::to_value(config, "config")?;
        let base = crate::config::tree(&CampaignConfig::default())?;
        let cfg: CampaignConfig = crate::config::load_over(base, Some(over))?;
        return cfg.resolve(None).py_err();
    }
    Err(config_error(
        Some("config"),
        "config must be the path of a campaign file (TOML or JSON) or a dict of its fields",
    ))
}

/// Run a design-load campaign into the folder `out`: every case in parallel, each written as it
/// finishes to `out/cases/`; finished cases of the same campaign are kept (resume), a folder of
/// another campaign is refused unless `overwrite`. A failing case is recorded
/// (`out/cases/<id>.error.json`) and the others run; then the failures raise `SimulationError`
/// listing them, unless `allow_incomplete` (the results then cover the finished cases and name
/// the others under `incomplete`). The progress bar counts cases (done / total) and shows the
/// cases running and the time left. Returns the collected results as a dict (the content of
/// `out/results/campaign_results.json`).
#[pyfunction(name = "campaign")]
#[pyo3(signature = (config, *, out, overwrite = false, allow_incomplete = false, n_threads = None, progress = false))]
pub fn run_campaign<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    out: PathBuf,
    overwrite: bool,
    allow_incomplete: bool,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let c = resolve(config)?;
    let threads = runner::threads_arg(n_threads)?;
    // (the folder lock is taken by the campaign itself, as for the command line)
    let status = CampaignStatus::new();
    let counts = || (status.done() as u64, status.total() as u64, status.detail());
    let r = runner::run_counted(py, "cases", threads, progress, Some(&counts), |p| {
        study_campaign::run_campaign(&c, &out, overwrite, allow_incomplete, p, &status)
    })?
    .py_err()?;
    pythonize::pythonize(py, &r).py_err()
}

/// Write `out/campaign.json` and one self-contained case file per case under `out/plan/`;
/// returns the case files' paths in case order (map them over workers with `run_case`).
#[pyfunction]
#[pyo3(signature = (config, *, out, overwrite = false))]
pub fn campaign_plan(
    config: &Bound<'_, PyAny>,
    out: PathBuf,
    overwrite: bool,
) -> PyResult<Vec<String>> {
    let c = resolve(config)?;
    let files = study_campaign::plan(&c, &out, overwrite).py_err()?;
    Ok(files.iter().map(|p| p.display().to_string()).collect())
}

/// Run one case file into `out/cases/<id>.json` (a finished result of the same case is kept
/// unless `force`), under a claim on the case; a case file whose id is not a case id, whose
/// content was edited or that is not the folder's campaign's is refused. Returns `{"id",
/// "ran", "result"}` (the result file's path).
#[pyfunction]
#[pyo3(signature = (case_file, *, out, force = false, n_threads = None, progress = false))]
pub fn run_case<'py>(
    py: Python<'py>,
    case_file: PathBuf,
    out: PathBuf,
    force: bool,
    n_threads: Option<i64>,
    progress: bool,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let file = study_campaign::read_case_file(&case_file).py_err()?;
    let threads = runner::threads_arg(n_threads)?;
    let (r, ran) = runner::run(py, "case", threads, progress, |p| {
        study_campaign::run_case_into(&file, &out, force, p)
    })?
    .py_err()?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("id", &r.case.id)?;
    d.set_item("ran", ran)?;
    d.set_item(
        "result",
        study_campaign::run::result_path(&out, &r.case.id)
            .py_err()?
            .display()
            .to_string(),
    )?;
    Ok(d)
}

/// Build the results of the campaign folder `out` from its case results, write
/// `out/results/*.csv`, `out/results/campaign_results.json` and `out/report.html`; returns the
/// results as a dict. Missing or failed cases are a `ConfigError` naming them unless
/// `allow_incomplete` (then each bin's hours are shared by its finished seeds).
#[pyfunction]
#[pyo3(signature = (out, *, allow_incomplete = false, n_threads = None))]
pub fn collect<'py>(
    py: Python<'py>,
    out: PathBuf,
    allow_incomplete: bool,
    n_threads: Option<i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let threads = runner::threads_arg(n_threads)?;
    let r = runner::run(py, "collect", threads, false, |_| {
        study_campaign::collect_with(&out, allow_incomplete)
    })?
    .py_err()?;
    pythonize::pythonize(py, &r).py_err()
}

/// Register the campaign functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_plan, m)?)?;
    m.add_function(wrap_pyfunction!(run_case, m)?)?;
    m.add_function(wrap_pyfunction!(collect, m)?)?;
    Ok(())
}
