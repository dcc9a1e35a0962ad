//! Beyond the paper: seed spread, K_gamma and wind-speed bins.

use super::fmt4;
use crate::analyses::{SeedSpread, WindBins};
use crate::verdict::skipped_note;
use windtrain_report::svg::{LinePlot, Series, line_plot};
use windtrain_report::{Agreement, Section, Table, Verdict};
use windtrain_study::scenario::Scenario;

const NO_CONTROLLER: &str = " Above rated speed the rotor keeps the paper's fixed speed and \
    pitch (no controller), so the torque there is not a realistic operating load.";
const PAPER: &str = "nothing: the paper runs one seed at 11 m/s. IEC 61400-4-style tables give \
    K_gamma = 1.10 for three planets; measured three-planet wind gearboxes sit at 1.08-1.16 (NREL \
    GRC).";
const DESIGN_CHECK: &str = "Design check: SL stays below K_gamma = 1.10 in every seed.";

pub(crate) fn beyond_section(s: &SeedSpread, w: &WindBins, scenario: &Scenario) -> Section {
    let names = ["SL_rp^L", "SL_rp^R", "SL_sp^L", "SL_sp^R"];
    let seed_table = Table {
        caption: format!(
            "SL over {} turbulence seeds (all effects), dimensionless; K_gamma = {}",
            s.seeds.len(),
            s.k_gamma
        ),
        header: vec![
            "coefficient".into(),
            "mean".into(),
            "std".into(),
            "min".into(),
            "max".into(),
        ],
        rows: names
            .iter()
            .zip([
                &s.spread.rp_left,
                &s.spread.rp_right,
                &s.spread.sp_left,
                &s.spread.sp_right,
            ])
            .map(|(n, sp)| {
                vec![
                    n.to_string(),
                    format!("{:.5}", sp.mean),
                    format!("{:.5}", sp.std),
                    format!("{:.5}", sp.min),
                    format!("{:.5}", sp.max),
                ]
            })
            .collect(),
    };
    let bin_table = Table {
        caption: format!(
            "SL by wind-speed bin (m/s), all effects, fixed speed and pitch; K_gamma = {}",
            w.k_gamma
        ),
        header: vec![
            "speed (m/s)".into(),
            "mean hub torque (kN m)".into(),
            "SL_rp^L".into(),
            "SL_rp^R".into(),
            "SL_sp^L".into(),
            "SL_sp^R".into(),
            "above K_gamma".into(),
        ],
        rows: w
            .rows
            .iter()
            .map(|b| {
                let mut row = vec![
                    format!("{}", b.speed_m_s),
                    b.mean_hub_torque_n_m
                        .map(|v| format!("{:.1}", v / 1e3))
                        .unwrap_or_else(|| "failed".into()),
                ];
                for k in 0..4 {
                    row.push(fmt4(
                        b.sl.map(|v| [v.rp_left, v.rp_right, v.sp_left, v.sp_right][k]),
                    ));
                }
                row.push(
                    b.above_k_gamma
                        .map(|v| if v { "yes" } else { "no" }.to_string())
                        .unwrap_or_else(|| b.error.clone().unwrap_or_default()),
                );
                row
            })
            .collect(),
    };
    let x: Vec<f64> = w.rows.iter().map(|b| b.speed_m_s).collect();
    let fig = line_plot(&LinePlot {
        title: "SL from cut-in to cut-out".into(),
        x_label: "mean wind speed at hub height (m/s)".into(),
        y_label: "SL (-)".into(),
        series: vec![
            Series::new(
                "SL_rp^L",
                x.clone(),
                w.rows
                    .iter()
                    .map(|b| b.sl.map(|v| v.rp_left).unwrap_or(f64::NAN))
                    .collect(),
            ),
            Series::new(
                "SL_sp^L",
                x.clone(),
                w.rows
                    .iter()
                    .map(|b| b.sl.map(|v| v.sp_left).unwrap_or(f64::NAN))
                    .collect(),
            ),
            Series::new("K_gamma", x.clone(), vec![w.k_gamma; x.len()]),
        ],
        log_x: false,
    });
    Section {
        id: "beyond".into(),
        title: "Beyond the paper: seed spread, K_gamma, wind-speed bins".into(),
        setup: format!(
            "{} seeds from seed {}; bins at {:?} m/s; each run {} s with {} s discarded.{}",
            s.seeds.len(),
            scenario.simulation.seed,
            scenario.study.paper.wind_bins_m_s,
            scenario.study.paper.case_duration_s,
            scenario.study.paper.case_transient_s,
            NO_CONTROLLER
        ),
        figures: vec![fig],
        tables: vec![seed_table, bin_table],
        paper_reports: PAPER.into(),
        verdicts: vec![design_check(s)],
    }
}

/// "SL stays below K_gamma in every seed": a seed whose case failed (NaN) is not a seed that
/// passed, so with failures the check holds at best partly, and with none computed it cannot be
/// judged.
fn design_check(s: &SeedSpread) -> Verdict {
    let failed = s.sl_rp_left.iter().filter(|v| !v.is_finite()).count();
    let computed = s.seeds.len() - failed.min(s.seeds.len());
    let agreement = if computed == 0 {
        Agreement::Undecided
    } else if s.seeds_above_k_gamma > 0 {
        Agreement::NotReproduced
    } else if failed > 0 {
        Agreement::Partly
    } else {
        Agreement::Reproduced
    };
    Verdict {
        claim: DESIGN_CHECK.into(),
        agreement,
        evidence: format!(
            "{} of {} seeds exceed K_gamma.{}",
            s.seeds_above_k_gamma,
            computed,
            skipped_note(failed)
        ),
    }
}
