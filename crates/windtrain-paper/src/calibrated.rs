//! The paper report for two scenarios side by side: the default (the paper's parameters and
//! the project's readings of what it leaves out) and the calibrated one
//! (`data/scenarios/paper-calibrated.toml`, fitted with `windtrain calibrate` to Table 3's first
//! row only; every other figure and table is a prediction, not a fit).
//!
//! [`run_paper_pair`] runs every analysis on both; [`write_paper_pair`] writes one report with an
//! overview table of every verdict for both scenarios, then each analysis's section for the
//! default followed by the same section for the calibrated scenario, and one `summary.json`
//! whose top-level keys are the default's (unchanged) with the calibrated run's summary under
//! `calibrated` (same keys) and the calibration's fitted values under `calibration`.

use std::path::Path;
use std::time::Instant;

use serde_json::json;
use windtrain_core::Progress;

use super::{Analysis, INTRO, PaperResults, paper_sections, paper_summary, run_paper};
use windtrain_report::{Agreement, Section, Table, Verdict, write_report};
use windtrain_study::error::StudyError;
use windtrain_study::scenario::Scenario;
use windtrain_study::timeseries::write_json;

/// The calibrated scenario shipped with windtrain (TOML text).
pub const PAPER_CALIBRATED_TOML: &str =
    include_str!("../../../data/scenarios/paper-calibrated.toml");

/// The shipped calibrated scenario, with `base`'s `study` and `simulation` sections (so the
/// calibrated column runs at the report's resolution, duration and seed).
pub fn paper_calibrated_scenario(base: &Scenario) -> Result<Scenario, StudyError> {
    let mut s: Scenario =
        windtrain_core::from_str_strict(PAPER_CALIBRATED_TOML, windtrain_core::ConfigFormat::Toml)?;
    s.study = base.study.clone();
    s.simulation = base.simulation.clone();
    windtrain_core::Validate::validate(&s)?;
    Ok(s)
}

/// The gearbox fields of `calibrated` that differ from `default`, as `(field, default, calibrated)`
/// text (for the report and the summary).
pub fn gearbox_differences(
    default: &Scenario,
    calibrated: &Scenario,
) -> Vec<(String, String, String)> {
    let (Ok(a), Ok(b)) = (
        serde_json::to_value(&default.gearbox),
        serde_json::to_value(&calibrated.gearbox),
    ) else {
        return Vec::new();
    };
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else {
        return Vec::new();
    };
    b.iter()
        .filter(|(k, v)| a.get(*k) != Some(*v))
        .map(|(k, v)| {
            (
                format!("gearbox.{k}"),
                a.get(k).map(|x| x.to_string()).unwrap_or_default(),
                v.to_string(),
            )
        })
        .collect()
}

/// Both reports' results: the default and, if given, the calibrated scenario's.
#[derive(Debug, Clone)]
pub struct PaperPair {
    /// The default scenario's results.
    pub default: PaperResults,
    /// The calibrated scenario's results.
    pub calibrated: Option<PaperResults>,
    /// Wall time of both, s.
    pub total_s: f64,
}

/// Run the analyses in `only` on `base` and on `calibrated` (cases of the latter go to
/// `dir/calibrated/`).
pub fn run_paper_pair(
    base: &Scenario,
    calibrated: Option<&Scenario>,
    only: &[Analysis],
    dir: Option<&Path>,
    resume: bool,
    progress: &Progress,
) -> Result<PaperPair, StudyError> {
    let t = Instant::now();
    let default = run_paper(base, only, dir, resume, progress)?;
    let calibrated = match calibrated {
        Some(c) => {
            let d = dir.map(|d| d.join("calibrated"));
            Some(run_paper(c, only, d.as_deref(), resume, progress)?)
        }
        None => None,
    };
    Ok(PaperPair {
        default,
        calibrated,
        total_s: t.elapsed().as_secs_f64(),
    })
}

fn agreement_word(a: Agreement) -> &'static str {
    match a {
        Agreement::Reproduced => "reproduced",
        Agreement::Partly => "partly",
        Agreement::NotReproduced => "NOT reproduced",
        Agreement::Undecided => "cannot be judged",
    }
}

/// The overview: every claim with the default's and the calibrated scenario's verdict.
fn overview(
    default: &[Section],
    calibrated: &[Section],
    diffs: &[(String, String, String)],
) -> Section {
    let mut rows = Vec::new();
    for s in default {
        let cal = calibrated
            .iter()
            .find(|c| c.id == format!("calibrated-{}", s.id));
        for (i, v) in s.verdicts.iter().enumerate() {
            let c: Option<&Verdict> = cal.and_then(|c| c.verdicts.get(i));
            rows.push(vec![
                s.id.clone(),
                v.claim.clone(),
                agreement_word(v.agreement).into(),
                c.map(|c| agreement_word(c.agreement).to_string())
                    .unwrap_or_default(),
            ]);
        }
    }
    let params = Table {
        caption: "What the calibrated scenario changes (gearbox fields; every other value is the \
                  default)"
            .into(),
        header: vec!["field".into(), "default".into(), "calibrated".into()],
        rows: diffs
            .iter()
            .map(|(f, a, b)| vec![f.clone(), a.clone(), b.clone()])
            .collect(),
    };
    Section {
        id: "default-vs-calibrated".into(),
        title: "Default and calibrated scenario side by side".into(),
        setup: "The calibrated scenario (data/scenarios/paper-calibrated.toml) was fitted with \
                `windtrain calibrate` to the first row of Table 3 only (SL_rp^L 1.2127, SL_sp^L \
                1.0360 at shear exponent 0, wind shear only); every other figure and table below \
                is computed, not fitted. Each analysis's section for the default scenario is \
                followed by the same section for the calibrated one. docs/model.md, \"Calibrated \
                scenario\", says which values lie outside what the paper states and why."
            .into(),
        figures: Vec::new(),
        tables: vec![
            params,
            Table {
                caption: "Every verdict, default scenario against calibrated scenario".into(),
                header: vec![
                    "section".into(),
                    "claim".into(),
                    "default".into(),
                    "calibrated".into(),
                ],
                rows,
            },
        ],
        paper_reports: String::new(),
        verdicts: Vec::new(),
    }
}

/// A section retitled and re-anchored as the calibrated scenario's.
fn as_calibrated(mut s: Section) -> Section {
    s.id = format!("calibrated-{}", s.id);
    s.title = format!("{} (calibrated scenario)", s.title);
    s
}

/// Write `dir/report.html` (both scenarios) and `dir/summary.json` (the default's keys, the
/// calibrated run's under `calibrated`).
pub fn write_paper_pair(pair: &PaperPair, dir: &Path) -> Result<(), StudyError> {
    let Some(cal) = &pair.calibrated else {
        return super::write_paper(&pair.default, dir);
    };
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    let r = &pair.default;
    let def_sections = paper_sections(r);
    let cal_sections: Vec<Section> = paper_sections(cal).into_iter().map(as_calibrated).collect();
    let diffs = gearbox_differences(&r.scenario, &cal.scenario);
    let mut sections = vec![overview(&def_sections, &cal_sections, &diffs)];
    for s in &def_sections {
        sections.push(s.clone());
        if let Some(c) = cal_sections
            .iter()
            .find(|c| c.id == format!("calibrated-{}", s.id))
        {
            sections.push(c.clone());
        }
    }
    let count = |secs: &[Section], a: Agreement| {
        secs.iter()
            .flat_map(|s| s.verdicts.iter())
            .filter(|v| v.agreement == a)
            .count()
    };
    let tally = |secs: &[Section]| {
        format!(
            "{} reproduced, {} partly, {} not reproduced, {} cannot be judged",
            count(secs, Agreement::Reproduced),
            count(secs, Agreement::Partly),
            count(secs, Agreement::NotReproduced),
            count(secs, Agreement::Undecided)
        )
    };
    let intro = vec![
        INTRO.to_string(),
        format!(
            "Verdicts, default scenario: {}. Calibrated scenario: {}.",
            tally(&def_sections),
            tally(&cal_sections)
        ),
        format!(
            "Run: windtrain {}, {} s runs at seed {}, {} threads. Wall time {:.1} s (default {:.1} \
             s, calibrated {:.1} s).",
            env!("CARGO_PKG_VERSION"),
            r.scenario.simulation.duration_s,
            r.scenario.simulation.seed,
            r.timing_s.threads,
            pair.total_s,
            r.timing_s.total,
            cal.timing_s.total
        ),
        {
            let ((d, dw), (c, cw)) = (
                crate::gear_integrator(&r.scenario),
                crate::gear_integrator(&cal.scenario),
            );
            format!("Gear integrator: default scenario {d} ({dw}); calibrated scenario {c} ({cw}).")
        },
    ];
    let page = dir.join("report.html");
    write_report(
        &page,
        "windtrain: the paper's analyses, default and calibrated scenario",
        &intro,
        &sections,
    )
    .map_err(|e| StudyError::io(&page, e))?;
    let mut summary = paper_summary(r);
    if let Some(m) = summary.as_object_mut() {
        m.insert("calibrated".into(), paper_summary(cal));
        m.insert(
            "calibration".into(),
            json!({
                "file": "data/scenarios/paper-calibrated.toml",
                "fitted_to": "table3 first row: SL_rp^L 1.2127, SL_sp^L 1.0360 (shear exponent 0, wind shear only)",
                "gearbox_changes": diffs
                    .iter()
                    .map(|(f, a, b)| json!({"field": f, "default": a, "calibrated": b}))
                    .collect::<Vec<_>>(),
            }),
        );
        m.insert(
            "timing_pair_s".into(),
            json!({"default": r.timing_s.total, "calibrated": cal.timing_s.total, "total": pair.total_s}),
        );
    }
    write_json(&dir.join("summary.json"), &summary)
}
