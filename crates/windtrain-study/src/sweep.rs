//! The sweep driver: many independent cases in parallel, each result written as it completes.
//!
//! A sweep is a list of [`SweepCase`]s (for example the Cartesian product of [`SweepAxis`]
//! values). [`run_sweep`] runs them on the caller's rayon pool; each finished case is written to
//! `DIR/cases/<id>.json` at once (through a temporary file and a rename), so an interrupted sweep
//! keeps what it finished. With `resume`, cases whose file exists and describes the same case are
//! read back instead of recomputed. Results come back in case order, and every case is computed
//! from its own inputs only, so serial and parallel runs are identical bit for bit.
//!
//! [`sweep_scenario`] is the one scenario sweep that `windtrain run` (a scenario with
//! `study.sweep`) and Python's `windtrain.sweep` both call. It carries two rules:
//! - **gear-only shortcut**: when every swept parameter is under `gearbox.`, the wind and rotor
//!   stages do not depend on the case, so they run once and their hub torque drives every case
//!   (the paper's Figs. 12-15); the numbers are the same as recomputing them per case.
//! - **per-case errors**: a case that fails on its own (a value its field refuses, a gearbox that
//!   diverges) is recorded with its message and the sweep goes on; only a cancel or a file that
//!   cannot be written ends the sweep ([`StudyError::ends_a_sweep`]).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use windtrain_core::Progress;

use crate::error::StudyError;
use crate::output::RunSummary;
use crate::pipeline::{
    AeroSeries, GlobalLoadSharing, RunResult, StageTiming, aero_stage, gear_stage, run_scenario,
};
use crate::scenario::{Scenario, SweepAxis};
use crate::timeseries::{write_file, write_json};
use crate::warnings::{Warning, merge_warnings, scenario_warnings};

/// One case of a sweep: a stable id and the parameter values that define it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepCase {
    /// Position in the sweep (0-based).
    pub index: usize,
    /// File-name-safe id, e.g. `case-0007`.
    pub id: String,
    /// `(dotted parameter path, value)` pairs, value in the field's unit.
    pub values: Vec<(String, f64)>,
}

/// The Cartesian product of the axes, first axis slowest; no axes gives one case with no values.
pub fn cartesian(axes: &[SweepAxis]) -> Vec<SweepCase> {
    let mut combos: Vec<Vec<(String, f64)>> = vec![Vec::new()];
    for axis in axes {
        let mut next = Vec::with_capacity(combos.len() * axis.values.len());
        for c in &combos {
            for v in &axis.values {
                let mut c2 = c.clone();
                c2.push((axis.parameter.clone(), *v));
                next.push(c2);
            }
        }
        combos = next;
    }
    combos
        .into_iter()
        .enumerate()
        .map(|(index, values)| SweepCase {
            index,
            id: format!("case-{index:04}"),
            values,
        })
        .collect()
}

/// What a case file holds: the case and its result.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct CaseFile<R> {
    case: SweepCase,
    result: R,
}

/// Where the result of `case` is written under `dir`.
pub fn case_path(dir: &Path, case: &SweepCase) -> PathBuf {
    dir.join("cases").join(format!("{}.json", case.id))
}

fn read_case<R: DeserializeOwned>(path: &Path, case: &SweepCase) -> Result<Option<R>, StudyError> {
    if !path.exists() {
        return Ok(None);
    }
    let text = windtrain_core::fsio::read_utf8(path).map_err(|e| StudyError::io(path, e))?;
    let file: CaseFile<R> = serde_json::from_str(&text).map_err(|e| StudyError::Resume {
        path: path.display().to_string(),
        message: format!("unreadable case file ({e}); delete it to recompute"),
    })?;
    if file.case != *case {
        return Err(StudyError::Resume {
            path: path.display().to_string(),
            message: format!(
                "it holds case {:?}, this sweep's {} is {:?}; use a fresh --out folder",
                file.case.values, case.id, case.values
            ),
        });
    }
    Ok(Some(file.result))
}

/// Record the base `scenario` of a sweep in `dir/base.json`, or with `resume` check that the
/// folder's cases were computed from the same base: the case files name only the swept values, so
/// resuming with a changed base (another case length, another seed) would silently mix results.
pub fn check_base<T: Serialize>(dir: &Path, base: &T, resume: bool) -> Result<(), StudyError> {
    let path = dir.join("base.json");
    let value = serde_json::to_value(base).map_err(|e| StudyError::io(&path, e))?;
    if resume && path.exists() {
        let text = windtrain_core::fsio::read_utf8(&path).map_err(|e| StudyError::io(&path, e))?;
        let old: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| StudyError::Resume {
                path: path.display().to_string(),
                message: format!("unreadable ({e})"),
            })?;
        if old != value {
            return Err(StudyError::Resume {
                path: path.display().to_string(),
                message: "the folder's cases were computed from a different scenario; use a fresh --out folder or drop --resume".into(),
            });
        }
        return Ok(());
    }
    write_json(&path, &value)
}

/// Run every case with `run_case` in parallel (rayon, on the caller's pool).
///
/// With `dir`, each result is written to `dir/cases/<id>.json` as soon as it is computed; with
/// `resume` too, existing matching files are read instead of recomputed. `progress` counts cases;
/// cancellation stops before the next case starts and returns `Cancelled` (files already written
/// stay). Results are returned in case order. The cases are added to `progress`'s total, so
/// several sweeps can share one progress counter.
pub fn run_sweep<R, F>(
    cases: &[SweepCase],
    dir: Option<&Path>,
    resume: bool,
    progress: &Progress,
    run_case: F,
) -> Result<Vec<R>, StudyError>
where
    R: Serialize + DeserializeOwned + Send,
    F: Fn(&SweepCase, &Progress) -> Result<R, StudyError> + Sync,
{
    progress.add_total(cases.len() as u64);
    cases
        .par_iter()
        .map(|case| {
            if let (Some(d), true) = (dir, resume)
                && let Some(r) = read_case::<R>(&case_path(d, case), case)?
            {
                progress.advance(1);
                return Ok(r);
            }
            progress.check()?;
            let result = run_case(case, progress)?;
            if let Some(d) = dir {
                let file = CaseFile {
                    case: case.clone(),
                    result,
                };
                write_json(&case_path(d, case), &file)?;
                progress.advance(1);
                return Ok(file.result);
            }
            progress.advance(1);
            Ok(result)
        })
        .collect()
}

/// One case of a scenario sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The case's parameter values.
    pub values: Vec<(String, f64)>,
    /// The run's summary, or None if it failed.
    pub summary: Option<RunSummary>,
    /// The failure, if any.
    pub error: Option<String>,
    /// The case's warnings.
    #[serde(default)]
    pub warnings: Vec<Warning>,
}

/// Everything a scenario sweep produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioSweep {
    /// The axes, first axis slowest.
    pub axes: Vec<SweepAxis>,
    /// The cases (Cartesian product of the axes).
    pub cases: Vec<SweepCase>,
    /// One row per case, in case order.
    pub rows: Vec<SweepRow>,
    /// Whether the wind and rotor stages ran once for all cases (only `gearbox.*` swept).
    pub gear_only: bool,
    /// Every case's warnings, each once.
    pub warnings: Vec<Warning>,
}

impl ScenarioSweep {
    /// `(case index, message)` of every failed case.
    pub fn failures(&self) -> Vec<(usize, String)> {
        self.rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.error.clone().map(|e| (i, e)))
            .collect()
    }

    /// The global load sharing of each case (None where the case failed).
    pub fn load_sharing(&self) -> Vec<Option<GlobalLoadSharing>> {
        self.rows
            .iter()
            .map(|r| r.summary.as_ref().map(|s| s.load_sharing))
            .collect()
    }
}

/// Whether only `gearbox.*` parameters vary, so the wind and rotor stages are the same in every
/// case.
pub fn is_gear_only(axes: &[SweepAxis]) -> bool {
    !axes.is_empty() && axes.iter().all(|a| a.parameter.starts_with("gearbox."))
}

/// One case: the scenario with the case's values, run whole or (with `aero`) from the gear stage.
fn run_case(
    base: &Scenario,
    case: &SweepCase,
    aero: Option<&(AeroSeries, StageTiming)>,
) -> Result<RunResult, StudyError> {
    let s = base.with_values(&case.values)?;
    let Some((aero, timing)) = aero else {
        return run_scenario(&s, &Progress::new());
    };
    let t0 = std::time::Instant::now();
    let gear = gear_stage(&s, aero, &Progress::new())?;
    Ok(RunResult {
        warnings: scenario_warnings(&s)?,
        aero: aero.clone(),
        load_sharing: gear.load_sharing,
        planet_sharing: gear.planet_sharing.clone(),
        gear,
        timing_s: StageTiming {
            gear_s: t0.elapsed().as_secs_f64(),
            ..*timing
        },
        scenario: s,
    })
}

/// Run `base` over the Cartesian product of `axes` in parallel (on the caller's pool), with the
/// gear-only shortcut and the per-case error policy of this module.
///
/// The axes are validated like a scenario file's `[[study.sweep]]`. With `dir`, each case is
/// written to `dir/cases/<id>.json` as it completes (`resume` reuses matching files after
/// checking `dir/base.json`), and at the end `dir/sweep.csv` (one row per case: the values, the
/// four global SL, the error) and `dir/summary.json`. `progress` counts the cases, plus the wind
/// and rotor steps when they run once.
pub fn sweep_scenario(
    base: &Scenario,
    axes: &[SweepAxis],
    dir: Option<&Path>,
    resume: bool,
    progress: &Progress,
) -> Result<ScenarioSweep, StudyError> {
    sweep_scenario_with_aero(base, axes, dir, resume, None, progress)
}

/// [`sweep_scenario`] with the rotor loads given (`aero`, for example read from an OpenFAST
/// output) instead of the scenario's wind and rotor stages: every case then runs the gearbox
/// alone under those loads, so every axis must be a `gearbox.*` parameter.
pub fn sweep_scenario_with_aero(
    base: &Scenario,
    axes: &[SweepAxis],
    dir: Option<&Path>,
    resume: bool,
    aero: Option<AeroSeries>,
    progress: &Progress,
) -> Result<ScenarioSweep, StudyError> {
    let mut scenario = base.clone();
    scenario.study.sweep = axes.to_vec();
    windtrain_core::Validate::validate(&scenario)?;
    let gear_only = is_gear_only(axes);
    if aero.is_some() && !gear_only {
        return Err(windtrain_core::ConfigError::inconsistent(
            &["aero", "study.sweep"],
            "given rotor loads drive the gearbox only: every swept parameter must be under \
             `gearbox.`",
        )
        .into());
    }
    if let Some(d) = dir {
        check_base(d, &scenario, resume)?;
    }
    let cases = cartesian(axes);
    let shared = match aero {
        Some(a) => Some((a, StageTiming::default())),
        None if gear_only => Some(aero_stage(&scenario, progress)?),
        None => None,
    };
    let rows = run_sweep(&cases, dir, resume, progress, |case, _| {
        match run_case(&scenario, case, shared.as_ref()).and_then(|r| {
            let summary = RunSummary::of(&r)?;
            Ok((summary, r.warnings))
        }) {
            Ok((summary, warnings)) => Ok(SweepRow {
                values: case.values.clone(),
                summary: Some(summary),
                error: None,
                warnings,
            }),
            Err(e) if e.ends_a_sweep() => Err(e),
            Err(e) => Ok(SweepRow {
                values: case.values.clone(),
                summary: None,
                error: Some(e.to_string()),
                warnings: Vec::new(),
            }),
        }
    })?;
    let mut warnings = Vec::new();
    for r in &rows {
        merge_warnings(&mut warnings, r.warnings.iter().cloned());
    }
    let result = ScenarioSweep {
        axes: axes.to_vec(),
        cases,
        rows,
        gear_only,
        warnings,
    };
    if let Some(d) = dir {
        write_sweep_tables(&scenario, &result, d)?;
    }
    Ok(result)
}

/// `dir/sweep.csv` and `dir/summary.json` of a finished sweep.
fn write_sweep_tables(
    scenario: &Scenario,
    r: &ScenarioSweep,
    dir: &Path,
) -> Result<(), StudyError> {
    let mut csv = String::new();
    for axis in &r.axes {
        csv.push_str(&axis.parameter);
        csv.push(',');
    }
    csv.push_str("SL_rp_L,SL_rp_R,SL_sp_L,SL_sp_R,error\n");
    for row in &r.rows {
        for (_, v) in &row.values {
            csv.push_str(&format!("{v},"));
        }
        match &row.summary {
            Some(s) => {
                let l = &s.load_sharing;
                csv.push_str(&format!(
                    "{},{},{},{},\n",
                    l.rp_left.global_sl,
                    l.rp_right.global_sl,
                    l.sp_left.global_sl,
                    l.sp_right.global_sl
                ));
            }
            None => csv.push_str(&format!(
                ",,,,\"{}\"\n",
                row.error.clone().unwrap_or_default().replace('"', "'")
            )),
        }
    }
    write_file(&dir.join("sweep.csv"), csv.as_bytes())?;
    write_json(
        &dir.join("summary.json"),
        &serde_json::json!({
            "windtrain_version": env!("CARGO_PKG_VERSION"),
            "scenario": scenario,
            "gear_only": r.gear_only,
            "cases": r.rows,
            "warnings": r.warnings,
            "units": {"load_sharing": "dimensionless", "timing_s": "s"},
        }),
    )
}

/// The sweep of `scenario.study.sweep` written to `dir` (what `windtrain run` does with a
/// scenario that has sweep axes); see [`sweep_scenario`].
pub fn run_scenario_sweep(
    scenario: &Scenario,
    dir: &Path,
    resume: bool,
    progress: &Progress,
) -> Result<Vec<SweepRow>, StudyError> {
    Ok(sweep_scenario(scenario, &scenario.study.sweep, Some(dir), resume, progress)?.rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use windtrain_core::with_threads;

    fn axes() -> Vec<SweepAxis> {
        vec![
            SweepAxis {
                parameter: "a".into(),
                values: vec![1.0, 2.0, 3.0],
            },
            SweepAxis {
                parameter: "b".into(),
                values: vec![10.0, 20.0],
            },
        ]
    }

    /// A deterministic, moderately expensive function of the case values.
    fn work(case: &SweepCase, _p: &Progress) -> Result<f64, StudyError> {
        let a = case.values[0].1;
        let b = case.values[1].1;
        Ok((0..2000).map(|k| ((k as f64) * a / b).sin()).sum::<f64>())
    }

    #[test]
    fn cartesian_order_and_ids() {
        let c = cartesian(&axes());
        assert_eq!(c.len(), 6);
        assert_eq!(c[1].values, vec![("a".into(), 1.0), ("b".into(), 20.0)]);
        assert_eq!(c[5].id, "case-0005");
        assert_eq!(cartesian(&[]).len(), 1);
    }

    #[test]
    fn serial_and_parallel_are_identical() {
        let cases = cartesian(&axes());
        let p = Progress::new();
        let one = with_threads(Some(1), || run_sweep(&cases, None, false, &p, work)).unwrap();
        let p = Progress::new();
        let two = with_threads(Some(2), || run_sweep(&cases, None, false, &p, work)).unwrap();
        assert_eq!(one, two);
        assert_eq!(p.done(), 6);
    }

    #[test]
    fn interrupted_then_resumed_equals_uninterrupted() {
        let dir = std::env::temp_dir().join(format!("wt-study-sweep-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cases = cartesian(&axes());
        // Cancel after the third case has been computed (one thread, so the later cases have
        // not started and the folder is left part-done).
        let p = Progress::new();
        let r = with_threads(Some(1), || {
            run_sweep(&cases, Some(&dir), false, &p, |c, p| {
                let v = work(c, p)?;
                if c.index == 2 {
                    p.cancel();
                }
                Ok(v)
            })
        });
        assert!(matches!(r, Err(StudyError::Cancelled(_))));
        let written = std::fs::read_dir(dir.join("cases")).unwrap().count();
        assert!((1..6).contains(&written), "{written}");
        // Resume: finished cases are read, not recomputed (count the recomputations).
        let recomputed = std::sync::atomic::AtomicUsize::new(0);
        let p = Progress::new();
        let resumed = run_sweep(&cases, Some(&dir), true, &p, |c, p| {
            recomputed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            work(c, p)
        })
        .unwrap();
        assert_eq!(recomputed.into_inner(), 6 - written);
        let p = Progress::new();
        let fresh = run_sweep(&cases, None, false, &p, work).unwrap();
        assert_eq!(resumed, fresh);
        // A different sweep in the same folder is refused.
        let mut other = cases.clone();
        other[0].values[0].1 = 99.0;
        let p = Progress::new();
        assert!(matches!(
            run_sweep(&other, Some(&dir), true, &p, work),
            Err(StudyError::Resume { .. })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn resume_refuses_a_folder_of_another_base() {
        let dir = std::env::temp_dir().join(format!("wt-study-base-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        check_base(&dir, &1.0_f64, false).unwrap();
        check_base(&dir, &1.0_f64, true).unwrap();
        assert!(matches!(
            check_base(&dir, &2.0_f64, true),
            Err(StudyError::Resume { .. })
        ));
        // Without --resume a new base simply replaces the old one.
        check_base(&dir, &2.0_f64, false).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }
}
