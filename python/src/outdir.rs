//! Output folders from Python, exactly as the command line keeps them (`windtrain_core::outdir`).
//!
//! A writer of a folder (a run's files, a sweep's or the paper's cases, a campaign, a HAWC2 wind
//! folder) opens it with [`open`]: the folder's `.windtrain-output.json` records the kind of
//! result and the hash of the scenario that produced it, a folder holding another kind or
//! another scenario is refused (`ConfigError`, a `ValueError`, naming the folder and what it
//! holds) unless `overwrite=True`, and `.windtrain-output.lock` keeps two runs out of one folder.
//! The hash is the CLI's (of the scenario's JSON), so a folder written by `windtrain run` and
//! one written by `RunResult.write` of the same scenario are the same result.
//!
//! A writer of one file (`.bts`, `.npz`, `.nc`, a calibrated TOML) does not claim its folder; it
//! calls [`check_file`] (core's `check_single_file`, as the CLI's single-file writers do), which
//! refuses to replace a file that a recorded result in that folder lists (unless
//! `overwrite=True`, which also takes the file off that record) and to write into a folder
//! another live run holds locked.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use serde::Serialize;
use windtrain::core::outdir::scenario_hash;
use windtrain::core::{HasKind, OutDir, OutDirError};

use crate::errors::{config_error, kind_error};

/// The Python exception of a folder that cannot be written: `ConfigError` (field `out`) for a
/// mismatch or a lock, `OSError` for the file system.
pub fn outdir_err(e: OutDirError) -> PyErr {
    kind_error(e.kind(), Some("out"), e.to_string())
}

/// The CLI's hash of `what` (a scenario, or the description of a result).
pub fn hash_of<S: Serialize>(what: &S) -> PyResult<String> {
    let v = serde_json::to_value(what).map_err(|e| config_error(None, e.to_string()))?;
    Ok(scenario_hash(&v))
}

/// Open `out` for a result of `kind` from `what` (its hash is recorded); see the module docs.
pub fn open<S: Serialize>(out: &Path, kind: &str, what: &S, overwrite: bool) -> PyResult<OutDir> {
    let hash = hash_of(what)?;
    OutDir::open(out, kind, &hash, overwrite).map_err(outdir_err)
}

/// Record the files a finished writer wrote (paths inside the folder) and release the lock.
pub fn finish<P: AsRef<Path>>(dir: OutDir, files: &[P]) -> PyResult<()> {
    dir.finish(files).map(drop).map_err(outdir_err)
}

/// Record every file written since the folder was opened (sweeps, paper cases, campaigns).
pub fn finish_written(dir: OutDir) -> PyResult<()> {
    dir.finish_written().map(drop).map_err(outdir_err)
}

/// Check that the single file `path` may be written: the rule of
/// `windtrain_core::outdir::check_single_file`, the CLI's too. A file of a recorded result is a
/// `ConfigError` with field `path`, a locked folder one with field `out`.
pub fn check_file(path: &Path, what: &str, overwrite: bool) -> PyResult<()> {
    windtrain::core::outdir::check_single_file(path, what, overwrite).map_err(|e| {
        let field = match e {
            OutDirError::RecordedFile { .. } => "path",
            _ => "out",
        };
        kind_error(e.kind(), Some(field), e.to_string())
    })
}

/// `_check_output_file(path, kind, overwrite)`: [`check_file`] for the pure-Python writers
/// (`CalibrationResult.write`).
#[pyfunction]
#[pyo3(signature = (path, kind, *, overwrite = false))]
pub fn _check_output_file(path: PathBuf, kind: &str, overwrite: bool) -> PyResult<()> {
    check_file(&path, kind, overwrite)
}

/// Add this module's function.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_check_output_file, m)?)?;
    Ok(())
}
