//! `windtrain paper`: every analysis of sections 3-4 on the default scenario, the report page and
//! the summary with stable keys.
//!
//! [`run_paper`] runs the analyses (each on the caller's rayon pool), [`paper_summary`] gives the
//! JSON summary (`table3`, `table4`, `contribution_rates`, `stiffness_sweeps`, `mesh_forces`,
//! `timing_s`, ... with units), [`paper_sections`] the report's sections, each figure next to what
//! the paper reports and a verdict computed from the numbers (never tuned to agree), and
//! [`write_paper`] writes `report.html` and `summary.json`.

use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use windtrain_core::Progress;

use crate::analyses::{
    ContributionAnalysis, DynamicsComparison, K_RING, K_SUN, OneFactorTable, RevolutionTorques,
    SeedSpread, StiffnessGrid, WindBins, contribution_analysis, dynamics_comparison, effect_runs,
    log_space, one_factor_table, seed_spread, stiffness_grid, torque_over_revolution,
    wind_speed_bins,
};
use crate::error::StudyError;
use crate::plot::{HeatMap, LinePlot, Series, heat_map, line_plot};
use crate::report::{Agreement, Section, Table, Verdict, write_report};
use crate::scenario::Scenario;
use crate::timeseries::write_json;

/// Wall time of each analysis, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PaperTiming {
    /// Figs 9-11, s.
    pub torque_revolution: f64,
    /// Figs 12-15 (both grids), s.
    pub stiffness_sweeps: f64,
    /// The five effect runs of figs 16-23, s.
    pub effect_runs: f64,
    /// Tables 3 and 4, s.
    pub tables: f64,
    /// Seed spread, s.
    pub seeds: f64,
    /// Wind-speed bins, s.
    pub wind_bins: f64,
    /// Everything, s.
    pub total: f64,
    /// Worker threads of the pool the analyses ran on.
    pub threads: usize,
}

/// The analyses `windtrain paper` can run (`--only`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Analysis {
    /// Figs 9-11: torque over a revolution.
    Revolution,
    /// Figs 12-15: the two stiffness grids.
    Grids,
    /// Figs 16-23 and eq. 41: the five effect runs, contribution rates, mesh forces.
    Effects,
    /// Tables 3 and 4.
    Tables,
    /// Seed spread, K_gamma and wind-speed bins.
    Beyond,
}

impl Analysis {
    /// Every analysis, in report order.
    pub const ALL: [Analysis; 5] = [
        Analysis::Revolution,
        Analysis::Grids,
        Analysis::Effects,
        Analysis::Tables,
        Analysis::Beyond,
    ];
}

/// Every result of the paper run (an analysis left out with `--only` is `None`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PaperResults {
    /// The base scenario.
    pub scenario: Scenario,
    /// Figs 9-11.
    pub torque_revolution: Option<RevolutionTorques>,
    /// Figs 12-13: (K_s, K_p).
    pub grid_sun: Option<StiffnessGrid>,
    /// Figs 14-15: (K_r, K_p).
    pub grid_ring: Option<StiffnessGrid>,
    /// Figs 16-17 and eq. 41.
    pub contribution: Option<ContributionAnalysis>,
    /// Figs 18-23.
    pub dynamics: Option<DynamicsComparison>,
    /// Table 3 (shear exponent).
    pub table3: Option<OneFactorTable>,
    /// Table 4 (tower top radius).
    pub table4: Option<OneFactorTable>,
    /// Several seeds, all effects.
    pub seeds: Option<SeedSpread>,
    /// Cut-in to cut-out.
    pub wind_bins: Option<WindBins>,
    /// Wall time per analysis, s.
    pub timing_s: PaperTiming,
}

/// Run the analyses in `only` (empty: all) on `base`. With `dir`, grid and table cases are
/// written to `dir/<analysis>/cases/` as they complete and `resume` reuses them (after checking
/// that `dir/<analysis>/base.json` holds the same scenario).
pub fn run_paper(
    base: &Scenario,
    only: &[Analysis],
    dir: Option<&Path>,
    resume: bool,
    progress: &Progress,
) -> Result<PaperResults, StudyError> {
    windtrain_core::Validate::validate(base)?;
    let want = |a: Analysis| only.is_empty() || only.contains(&a);
    let p = &base.study.paper;
    let t_all = Instant::now();
    let mut timing = PaperTiming::default();
    let sub = |name: &str| dir.map(|d| d.join(name));
    let mut r = PaperResults {
        scenario: base.clone(),
        torque_revolution: None,
        grid_sun: None,
        grid_ring: None,
        contribution: None,
        dynamics: None,
        table3: None,
        table4: None,
        seeds: None,
        wind_bins: None,
        timing_s: timing,
    };

    if want(Analysis::Revolution) {
        let t = Instant::now();
        r.torque_revolution = Some(torque_over_revolution(base, progress)?);
        timing.torque_revolution = t.elapsed().as_secs_f64();
    }
    if want(Analysis::Grids) {
        let t = Instant::now();
        let k = log_space(p.grid_min_n_per_m, p.grid_max_n_per_m, p.grid_points);
        let d = sub("grid-ks-kp");
        r.grid_sun = Some(stiffness_grid(
            base,
            K_SUN,
            &k,
            &k,
            d.as_deref(),
            resume,
            progress,
        )?);
        let d = sub("grid-kr-kp");
        r.grid_ring = Some(stiffness_grid(
            base,
            K_RING,
            &k,
            &k,
            d.as_deref(),
            resume,
            progress,
        )?);
        timing.stiffness_sweeps = t.elapsed().as_secs_f64();
    }
    if want(Analysis::Effects) {
        let t = Instant::now();
        let runs = effect_runs(base, progress)?;
        r.contribution = Some(contribution_analysis(&runs)?);
        r.dynamics = Some(dynamics_comparison(&runs)?);
        drop(runs);
        timing.effect_runs = t.elapsed().as_secs_f64();
    }
    if want(Analysis::Tables) {
        let t = Instant::now();
        let d = sub("table3");
        r.table3 = Some(one_factor_table(
            base,
            "wind.shear_exponent",
            &p.shear_exponents,
            (false, true, false),
            "wind shear only (no tower shadow, no turbulence), as the paper's Table 3",
            d.as_deref(),
            resume,
            progress,
        )?);
        let d = sub("table4");
        r.table4 = Some(one_factor_table(
            base,
            "wind.tower_top_radius_m",
            &p.tower_top_radii_m,
            (false, true, true),
            "wind shear and tower shadow, no turbulence (the paper does not say; section 3.1.1's setting)",
            d.as_deref(),
            resume,
            progress,
        )?);
        timing.tables = t.elapsed().as_secs_f64();
    }
    if want(Analysis::Beyond) {
        let t = Instant::now();
        r.seeds = Some(seed_spread(base, p.seeds, progress)?);
        timing.seeds = t.elapsed().as_secs_f64();
        let t = Instant::now();
        r.wind_bins = Some(wind_speed_bins(base, &p.wind_bins_m_s, progress)?);
        timing.wind_bins = t.elapsed().as_secs_f64();
    }
    timing.total = t_all.elapsed().as_secs_f64();
    timing.threads = rayon::current_num_threads();
    r.timing_s = timing;
    Ok(r)
}

// ---------------------------------------------------------------------------------------------
// Summary

fn grid_json(g: &StiffnessGrid) -> Value {
    json!({
        "x_parameter": g.x_parameter,
        "y_parameter": g.y_parameter,
        "x_n_per_m": g.x_n_per_m,
        "y_n_per_m": g.y_n_per_m,
        "sl_rp_left": g.sl_rp_left,
        "sl_rp_right": g.sl_rp_right,
        "sl_sp_left": g.sl_sp_left,
        "sl_sp_right": g.sl_sp_right,
        "layout": "[y index][x index]",
        "failed_cases": g.failed,
        "case_duration_s": g.case_duration_s,
        "case_transient_s": g.case_transient_s,
        "units": {"stiffness": "N/m", "sl": "dimensionless"},
    })
}

fn table_json(t: &OneFactorTable, unit: &str) -> Value {
    let rows: Vec<Value> = t
        .rows
        .iter()
        .map(|r| {
            json!({
                "value": r.value,
                "sl_rp_left": r.sl.map(|v| v[0]),
                "sl_rp_right": r.sl.map(|v| v[1]),
                "sl_sp_left": r.sl.map(|v| v[2]),
                "sl_sp_right": r.sl.map(|v| v[3]),
                "amplitude_rp_left": r.sl.map(|v| v[0] - 1.0),
                "amplitude_sp_left": r.sl.map(|v| v[2] - 1.0),
                "peak_to_peak_rp_left": r.peak_to_peak.map(|v| v[0]),
                "peak_to_peak_sp_left": r.peak_to_peak.map(|v| v[1]),
                "mean_hub_torque_n_m": r.mean_hub_torque_n_m,
                "error": r.error,
            })
        })
        .collect();
    json!({
        "parameter": t.parameter,
        "effects": t.effects,
        "rows": rows,
        "units": {"value": unit, "sl": "dimensionless", "amplitude": "dimensionless (SL - 1)", "mean_hub_torque_n_m": "N m"},
    })
}

/// The summary with stable keys and units (keys of analyses left out with `--only` are absent).
pub fn paper_summary(r: &PaperResults) -> Value {
    let mut out = serde_json::Map::new();
    out.insert("windtrain_version".into(), json!(env!("CARGO_PKG_VERSION")));
    out.insert("scenario".into(), json!(r.scenario));
    if let Some(t) = &r.table3 {
        out.insert(
            "table3".into(),
            table_json(t, "dimensionless (shear exponent)"),
        );
    }
    if let Some(t) = &r.table4 {
        out.insert("table4".into(), table_json(t, "m (tower top radius)"));
    }
    if let Some(c) = &r.contribution {
        let factor = |pick: fn(&crate::contribution::PerFactor) -> f64| -> Value {
            let per: serde_json::Map<String, Value> = c
                .signals
                .iter()
                .map(|s| {
                    (
                        s.signal.clone(),
                        json!({
                            "paper_mean_pct": pick(&s.paper.mean_pct),
                            "paper_min_pct": pick(&s.paper.min_pct),
                            "paper_max_pct": pick(&s.paper.max_pct),
                            "robust_mean_pct": pick(&s.robust.mean_pct),
                            "robust_min_pct": pick(&s.robust.min_pct),
                            "robust_max_pct": pick(&s.robust.max_pct),
                            "integrated_pct": pick(&s.integrated_pct),
                        }),
                    )
                })
                .collect();
            Value::Object(per)
        };
        out.insert(
            "contribution_rates".into(),
            json!({
                "turbulence": factor(|f| f.turbulence),
                "tower_shadow": factor(|f| f.tower_shadow),
                "wind_shear": factor(|f| f.wind_shear),
                "rate_of_change_mean_abs_pct": c.signals.iter().map(|s| (s.signal.clone(), json!(s.mean_abs_rate_of_change_pct))).collect::<serde_json::Map<_, _>>(),
                "undefined_samples_paper_definition": c.signals.iter().map(|s| (s.signal.clone(), json!(s.paper.undefined_samples))).collect::<serde_json::Map<_, _>>(),
                "window_start_s": c.window_start_s,
                "definitions": {
                    "paper": "eq. 41 as printed: r_i = (s_i - s_t) / sum_j (s_j - s_t) * 100 %, mean over samples with |denominator| >= 1e-9",
                    "robust": "r_i = |s_i - s_t| / sum_j |s_j - s_t| * 100 %, mean over samples",
                    "integrated": "sum_t |s_i - s_t| / sum_j sum_t |s_j - s_t| * 100 %",
                },
                "units": "%",
            }),
        );
    }
    if r.grid_sun.is_some() || r.grid_ring.is_some() {
        let mut g = serde_json::Map::new();
        if let Some(x) = &r.grid_sun {
            g.insert("ks_kp".into(), grid_json(x));
        }
        if let Some(x) = &r.grid_ring {
            g.insert("kr_kp".into(), grid_json(x));
        }
        out.insert("stiffness_sweeps".into(), Value::Object(g));
    }
    if let Some(d) = &r.dynamics {
        let mesh: Vec<Value> = d
            .channels
            .iter()
            .map(|ch| {
                json!({
                    "name": ch.name, "unit": ch.unit,
                    "steady_mean": ch.steady_mean, "steady_std": ch.steady_std,
                    "turbulent_mean": ch.turbulent_mean, "turbulent_std": ch.turbulent_std,
                })
            })
            .collect();
        out.insert(
            "mesh_forces".into(),
            json!({
                "channels": mesh,
                "window_start_s": d.window_start_s,
                "units": "each channel names its unit (N for forces, m axial, rad torsional)",
            }),
        );
    }
    if let Some(rev) = &r.torque_revolution {
        let cases: Vec<Value> = rev
            .cases
            .iter()
            .map(|k| {
                json!({
                    "label": k.label,
                    "hub_mean_n_m": k.hub_mean_n_m,
                    "hub_range_n_m": k.hub_range_n_m,
                    "hub_3p_amplitude_n_m": k.hub_3p_amplitude_n_m,
                    "blade_1p_amplitude_n_m": k.blade_1p_amplitude_n_m,
                    "blade_min_azimuth_deg": k.blade_min_azimuth_deg,
                })
            })
            .collect();
        out.insert(
            "torque_revolution".into(),
            json!({
                "start_time_s": rev.start_time_s,
                "rotor_speed_rpm": rev.rotor_speed_rpm,
                "cases": cases,
                "units": {"torque": "N m", "azimuth": "deg"},
            }),
        );
    }
    if let Some(sd) = &r.seeds {
        let sp = &sd.spread;
        out.insert(
            "seeds".into(),
            json!({
                "seeds": sd.seeds,
                "sl_rp_left": sd.sl_rp_left,
                "sl_rp_right": sd.sl_rp_right,
                "sl_sp_left": sd.sl_sp_left,
                "sl_sp_right": sd.sl_sp_right,
                "mean_std_rp_left": [sp[0].mean, sp[0].std],
                "mean_std_rp_right": [sp[1].mean, sp[1].std],
                "mean_std_sp_left": [sp[2].mean, sp[2].std],
                "mean_std_sp_right": [sp[3].mean, sp[3].std],
                "k_gamma": sd.k_gamma,
                "seeds_above_k_gamma": sd.seeds_above_k_gamma,
                "units": "dimensionless",
            }),
        );
    }
    if let Some(w) = &r.wind_bins {
        out.insert(
            "wind_bins".into(),
            json!({
                "rows": w.rows,
                "k_gamma": w.k_gamma,
                "units": {"speed_m_s": "m/s", "mean_hub_torque_n_m": "N m", "sl": "dimensionless [rp L, rp R, sp L, sp R]"},
            }),
        );
    }
    out.insert("timing_s".into(), json!(r.timing_s));
    Value::Object(out)
}

// ---------------------------------------------------------------------------------------------
// Verdicts

/// Mean change along an axis of a `[y][x]` grid and the fraction of lines that change the same
/// way: `axis_x` compares the last and first column in each row, else last and first row.
fn grid_trend(z: &[Vec<f64>], axis_x: bool) -> (f64, f64) {
    let mut deltas = Vec::new();
    if axis_x {
        for row in z {
            if let (Some(a), Some(b)) = (row.first(), row.last()) {
                deltas.push(b - a);
            }
        }
    } else if let (Some(first), Some(last)) = (z.first(), z.last()) {
        for (a, b) in first.iter().zip(last) {
            deltas.push(b - a);
        }
    }
    if deltas.is_empty() {
        return (0.0, 0.0);
    }
    let mean = deltas.iter().sum::<f64>() / deltas.len() as f64;
    let agree = deltas
        .iter()
        .filter(|d| d.signum() == mean.signum() && d.abs() > 0.0)
        .count() as f64
        / deltas.len() as f64;
    (mean, agree)
}

/// Below this SL difference a trend is numerical noise (the RK4 and the window maximum resolve SL
/// to well under 1e-6 on these runs).
const SL_NOISE: f64 = 1e-6;

fn trend_verdict(
    claim: &str,
    z: &[Vec<f64>],
    axis_x: bool,
    want_rise: bool,
    what: &str,
) -> Verdict {
    let (mean, agree) = grid_trend(z, axis_x);
    let rises = mean > 0.0;
    let agreement = if mean.abs() < SL_NOISE {
        Agreement::Undecided
    } else if rises == want_rise && agree >= 0.75 {
        Agreement::Reproduced
    } else if rises == want_rise {
        Agreement::Partly
    } else {
        Agreement::NotReproduced
    };
    Verdict {
        claim: claim.into(),
        agreement,
        evidence: format!(
            "from the lowest to the highest {what}, SL changes by {mean:+.3e} on average ({}) and {:.0} % of the grid lines change that way.",
            if mean.abs() < SL_NOISE {
                "below the 1e-6 noise level"
            } else if rises {
                "rises"
            } else {
                "falls"
            },
            agree * 100.0
        ),
    }
}

fn range_of(z: &[Vec<f64>]) -> f64 {
    let v: Vec<f64> = z.iter().flatten().copied().collect();
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    if v.is_empty() { 0.0 } else { max - min }
}

fn mean_of(z: &[Vec<f64>]) -> f64 {
    let v: Vec<f64> = z.iter().flatten().copied().collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn col_trend(values: &[Option<f64>]) -> (f64, f64) {
    let v: Vec<f64> = values.iter().flatten().copied().collect();
    if v.len() < 2 {
        return (0.0, 0.0);
    }
    let steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let total = v[v.len() - 1] - v[0];
    let same = steps
        .iter()
        .filter(|d| d.signum() == total.signum())
        .count() as f64
        / steps.len() as f64;
    (total, same)
}

fn table_verdict(claim: &str, values: &[Option<f64>], want_rise: bool, name: &str) -> Verdict {
    let (total, monotone) = col_trend(values);
    let agreement = if total.abs() < SL_NOISE {
        Agreement::Undecided
    } else if (total > 0.0) == want_rise && monotone >= 0.99 {
        Agreement::Reproduced
    } else if (total > 0.0) == want_rise {
        Agreement::Partly
    } else {
        Agreement::NotReproduced
    };
    Verdict {
        claim: claim.into(),
        agreement,
        evidence: format!(
            "{name} changes by {total:+.3e} from the first to the last row; {:.0} % of the steps go that way.",
            monotone * 100.0
        ),
    }
}

fn fmt4(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "failed".into())
}

// ---------------------------------------------------------------------------------------------
// Sections

fn revolution_section(rev: &RevolutionTorques, scenario: &Scenario) -> Section {
    let mut figs = Vec::new();
    for (k, case) in rev.cases.iter().enumerate() {
        let fig = 9 + k;
        let mut blades: Vec<Series> = case
            .blade_torque_n_m
            .iter()
            .enumerate()
            .map(|(b, v)| {
                Series::new(
                    &format!("blade {}", b + 1),
                    case.azimuth_deg.clone(),
                    v.iter().map(|x| x / 1e3).collect(),
                )
            })
            .collect();
        figs.push(line_plot(&LinePlot {
            title: format!("Fig. {fig}a: blade torque, {}", case.label),
            x_label: "azimuth of blade 1 from the start of the revolution (deg)".into(),
            y_label: "blade torque (kN m)".into(),
            series: std::mem::take(&mut blades),
            log_x: false,
        }));
        figs.push(line_plot(&LinePlot {
            title: format!("Fig. {fig}b: hub torque, {}", case.label),
            x_label: "azimuth of blade 1 from the start of the revolution (deg)".into(),
            y_label: "hub torque (kN m)".into(),
            series: vec![Series::new(
                "hub",
                case.azimuth_deg.clone(),
                case.hub_torque_n_m.iter().map(|x| x / 1e3).collect(),
            )],
            log_x: false,
        }));
    }
    let table = Table {
        caption: "Torque over one revolution from t = 10 s (N m; azimuth in deg, 0 = blade up)"
            .into(),
        header: vec![
            "case".into(),
            "mean hub torque (kN m)".into(),
            "hub max-min (kN m)".into(),
            "hub 3P amplitude (kN m)".into(),
            "blade 1P amplitude (kN m)".into(),
            "blade 1 minimum at (deg)".into(),
        ],
        rows: rev
            .cases
            .iter()
            .map(|c| {
                vec![
                    c.label.clone(),
                    format!("{:.1}", c.hub_mean_n_m / 1e3),
                    format!("{:.2}", c.hub_range_n_m / 1e3),
                    format!("{:.2}", c.hub_3p_amplitude_n_m / 1e3),
                    format!("{:.2}", c.blade_1p_amplitude_n_m / 1e3),
                    format!("{:.0}", c.blade_min_azimuth_deg),
                ]
            })
            .collect(),
    };
    let mut verdicts = Vec::new();
    if let [shear, shadow, all] = &rev.cases[..] {
        let at180 = (shear.blade_min_azimuth_deg - 180.0).abs() < 30.0;
        verdicts.push(Verdict {
            claim: "Fig. 9: with wind shear alone the blade torque fluctuates periodically, smallest when the blade points down (180 deg); the hub torque ripples at 3P.".into(),
            agreement: if at180 && shear.hub_3p_amplitude_n_m > 0.0 { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!(
                "blade 1's torque is smallest at {:.0} deg; its 1P amplitude is {:.2} kN m, the hub's 3P amplitude {:.2} kN m.",
                shear.blade_min_azimuth_deg, shear.blade_1p_amplitude_n_m / 1e3, shear.hub_3p_amplitude_n_m / 1e3
            ),
        });
        let b_shear = shear.blade_torque_n_m.first().cloned().unwrap_or_default();
        let b_shadow = shadow.blade_torque_n_m.first().cloned().unwrap_or_default();
        let near = |lo: f64, hi: f64| -> Vec<usize> {
            shear
                .azimuth_deg
                .iter()
                .enumerate()
                .filter(|(_, a)| **a >= lo && **a <= hi)
                .map(|(k, _)| k)
                .collect()
        };
        let dip = near(175.0, 185.0)
            .iter()
            .map(|&k| {
                b_shear.get(k).copied().unwrap_or(0.0) - b_shadow.get(k).copied().unwrap_or(0.0)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let side_gain = near(120.0, 170.0)
            .into_iter()
            .chain(near(190.0, 240.0))
            .map(|k| {
                b_shadow.get(k).copied().unwrap_or(0.0) - b_shear.get(k).copied().unwrap_or(0.0)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        verdicts.push(Verdict {
            claim: "Fig. 10: the tower shadow cuts the torque when a blade passes the tower (180 deg).".into(),
            agreement: if dip > 0.0 { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("at 175-185 deg blade 1 loses up to {:.2} kN m to the shadow; the hub's max-min grows from {:.2} to {:.2} kN m.", dip / 1e3, shear.hub_range_n_m / 1e3, shadow.hub_range_n_m / 1e3),
        });
        verdicts.push(Verdict {
            claim: "Fig. 10: on both sides of the shadow centre the torque with shadow is larger than with shear alone (partly making up the loss).".into(),
            agreement: if side_gain > 0.0 { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("largest gain of blade 1 at 120-170 and 190-240 deg: {:.3} kN m (the potential-flow model speeds the flow up beside the tower).", side_gain / 1e3),
        });
        verdicts.push(Verdict {
            claim: "Fig. 11: with turbulence added the torque fluctuates irregularly and the shadow dip may be masked.".into(),
            agreement: if all.hub_range_n_m > shadow.hub_range_n_m { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("hub max-min over the revolution: {:.2} kN m with turbulence against {:.2} kN m without.", all.hub_range_n_m / 1e3, shadow.hub_range_n_m / 1e3),
        });
    }
    Section {
        id: "fig9-11".into(),
        title: "Figures 9-11: blade and hub torque over one revolution".into(),
        setup: format!(
            "one revolution at {} rpm from t = {} s of the default scenario: shear only; shear + tower shadow; shear + shadow + turbulence (seed {}).",
            rev.rotor_speed_rpm, rev.start_time_s, scenario.simulation.seed
        ),
        figures: figs,
        tables: vec![table],
        paper_reports: "torque curves only (no numbers): periodic blade torque with a minimum at 180 deg under shear; a marked drop at the tower under shear + shadow, with slightly higher torque than shear-only on either side; irregular torque with turbulence, shear still the main factor.".into(),
        verdicts,
    }
}

fn grid_section(g: &StiffnessGrid, ring: bool) -> Section {
    let (xname, figs_no) = if ring {
        ("K_r", [14, 15])
    } else {
        ("K_s", [12, 13])
    };
    let mut figs = Vec::new();
    for (fig, label, l, rr) in [
        (figs_no[0], "SL_rp", &g.sl_rp_left, &g.sl_rp_right),
        (figs_no[1], "SL_sp", &g.sl_sp_left, &g.sl_sp_right),
    ] {
        for (side, z) in [("left", l), ("right", rr)] {
            figs.push(heat_map(&HeatMap {
                title: format!(
                    "Fig. {fig}{}: {label} ({side})",
                    if side == "left" { "a" } else { "b" }
                ),
                x_label: format!("{xname} (N/m)"),
                y_label: "K_p (N/m)".into(),
                z_label: format!("{label} (-)"),
                x: g.x_n_per_m.clone(),
                y: g.y_n_per_m.clone(),
                z: z.clone(),
            }));
        }
    }
    let mut verdicts = Vec::new();
    if ring {
        verdicts.push(trend_verdict(
            "Fig. 14: SL_rp^L decreases as K_r increases.",
            &g.sl_rp_left,
            true,
            false,
            "K_r",
        ));
        verdicts.push(trend_verdict(
            "Fig. 14: SL_rp^L increases as K_p increases.",
            &g.sl_rp_left,
            false,
            true,
            "K_p",
        ));
        verdicts.push(trend_verdict(
            "Fig. 15: SL_sp^L shows the opposite trend to Fig. 14: it increases with K_r.",
            &g.sl_sp_left,
            true,
            true,
            "K_r",
        ));
        verdicts.push(trend_verdict(
            "Fig. 15: SL_sp^L decreases as K_p increases (opposite to Fig. 14).",
            &g.sl_sp_left,
            false,
            false,
            "K_p",
        ));
    } else {
        verdicts.push(trend_verdict(
            "Fig. 12: SL_rp^L decreases as K_s increases.",
            &g.sl_rp_left,
            true,
            false,
            "K_s",
        ));
        verdicts.push(trend_verdict(
            "Fig. 12: SL_rp^L increases as K_p increases.",
            &g.sl_rp_left,
            false,
            true,
            "K_p",
        ));
        let (dx, _) = grid_trend(&g.sl_sp_left, true);
        let (dy, _) = grid_trend(&g.sl_sp_left, false);
        verdicts.push(Verdict {
            claim: "Fig. 13: SL_sp^L changes clearly with K_s, only slightly with K_p.".into(),
            agreement: if dx.abs().max(dy.abs()) < SL_NOISE {
                Agreement::Undecided
            } else if dx.abs() > 2.0 * dy.abs() {
                Agreement::Reproduced
            } else if dx.abs() > dy.abs() {
                Agreement::Partly
            } else {
                Agreement::NotReproduced
            },
            evidence: format!("mean change of SL_sp^L from the lowest to the highest K_s {dx:+.3e}, from the lowest to the highest K_p {dy:+.3e} (reproduced if the K_s change is more than twice the K_p change)."),
        });
        verdicts.push(trend_verdict(
            "Fig. 13: SL_sp^L declines slightly as K_p increases.",
            &g.sl_sp_left,
            false,
            false,
            "K_p",
        ));
        let (ml, mr) = (mean_of(&g.sl_rp_left), mean_of(&g.sl_rp_right));
        verdicts.push(Verdict {
            claim: "Fig. 12b: SL_rp^R is smaller than SL_rp^L.".into(),
            agreement: if (ml - mr).abs() < SL_NOISE {
                Agreement::Undecided
            } else if mr < ml {
                Agreement::Reproduced
            } else {
                Agreement::NotReproduced
            },
            evidence: format!("grid means: SL_rp^L {ml:.6}, SL_rp^R {mr:.6}."),
        });
    }
    let mut failed = String::new();
    if !g.failed.is_empty() {
        failed = format!(
            " {} case(s) failed and are shown as 0: {}",
            g.failed.len(),
            g.failed.join("; ")
        );
    }
    Section {
        id: if ring {
            "fig14-15".into()
        } else {
            "fig12-13".into()
        },
        title: format!(
            "Figures {}-{}: global load sharing over ({xname}, K_p)",
            figs_no[0], figs_no[1]
        ),
        setup: format!(
            "{} x {} log-spaced grid, {:.0e}..{:.0e} N/m, wind shear + tower shadow, no turbulence; one hub-torque history for all cases; each case {} s with the first {} s discarded; SL = max of sl_i(t) over planets and window.{failed}",
            g.x_n_per_m.len(),
            g.y_n_per_m.len(),
            g.x_n_per_m.first().copied().unwrap_or(0.0),
            g.x_n_per_m.last().copied().unwrap_or(0.0),
            g.case_duration_s,
            g.case_transient_s
        ),
        figures: figs,
        tables: vec![],
        paper_reports: if ring {
            "SL_rp^L and SL_rp^R decrease as K_r increases and increase with K_p; SL_sp shows the opposite trends; K_r mainly affects SL_rp, so stiffening the ring support is the paper's recommended adjustment.".into()
        } else {
            "SL_rp^L decreases with K_s and increases with K_p, minimum near (1e6, 1e8); SL_rp^R follows the same trend but is smaller; SL_sp changes clearly with K_s and declines slightly with K_p.".into()
        },
        verdicts,
    }
}

fn contribution_section(c: &ContributionAnalysis, scenario: &Scenario) -> Section {
    let mut figs = Vec::new();
    for s in &c.signals {
        let t = &s.robust.time_s;
        let ser = |name: &str, v: &[Option<f64>]| -> Series {
            let (x, y): (Vec<f64>, Vec<f64>) = t
                .iter()
                .zip(v)
                .filter_map(|(t, v)| v.map(|v| (*t, v)))
                .unzip();
            Series::new(name, x, y)
        };
        let fig = if s.signal.starts_with("sl_rp") {
            16
        } else {
            17
        };
        figs.push(line_plot(&LinePlot {
            title: format!(
                "Fig. {fig}: contribution rates to {} (robust definition)",
                s.signal
            ),
            x_label: "time (s)".into(),
            y_label: "relative contribution r_i (%)".into(),
            series: vec![
                ser("turbulence", &s.robust.turbulence_pct),
                ser("tower shadow", &s.robust.tower_shadow_pct),
                ser("wind shear", &s.robust.wind_shear_pct),
            ],
            log_x: false,
        }));
    }
    figs.push(line_plot(&LinePlot {
        title: "Eq. 41: real-time rate of change c_t against the steady 11 m/s run".into(),
        x_label: "time (s)".into(),
        y_label: "c_t (%)".into(),
        series: c
            .signals
            .iter()
            .map(|s| {
                Series::new(
                    &s.signal,
                    s.robust.time_s.clone(),
                    s.rate_of_change_pct.clone(),
                )
            })
            .collect(),
        log_x: false,
    }));
    let mut rows = Vec::new();
    for s in &c.signals {
        for (def, m, n_undef) in [
            (
                "paper eq. 41 (mean)",
                s.paper.mean_pct,
                Some(s.paper.undefined_samples),
            ),
            ("robust |.| (mean)", s.robust.mean_pct, None),
            ("integrated |.|", s.integrated_pct, None),
        ] {
            rows.push(vec![
                s.signal.clone(),
                def.into(),
                format!("{:.2}", m.turbulence),
                format!("{:.2}", m.tower_shadow),
                format!("{:.2}", m.wind_shear),
                format!("{:.2}", m.sum()),
                n_undef.map(|n| n.to_string()).unwrap_or_else(|| "-".into()),
            ]);
        }
        rows.push(vec![
            s.signal.clone(),
            "paper eq. 41 (range)".into(),
            format!(
                "[{:.1}, {:.1}]",
                s.paper.min_pct.turbulence, s.paper.max_pct.turbulence
            ),
            format!(
                "[{:.1}, {:.1}]",
                s.paper.min_pct.tower_shadow, s.paper.max_pct.tower_shadow
            ),
            format!(
                "[{:.1}, {:.1}]",
                s.paper.min_pct.wind_shear, s.paper.max_pct.wind_shear
            ),
            "-".into(),
            "-".into(),
        ]);
    }
    let table = Table {
        caption: "Relative contribution rates (%), three definitions; paper: turbulence 80.37, tower shadow 10.31, wind shear 9.32 (means)".into(),
        header: vec!["signal".into(), "definition".into(), "turbulence (%)".into(), "tower shadow (%)".into(), "wind shear (%)".into(), "sum (%)".into(), "undefined samples".into()],
        rows,
    };
    let ct_table = Table {
        caption: "Mean |c_t| over the window (%)".into(),
        header: vec!["signal".into(), "mean |c_t| (%)".into()],
        rows: c
            .signals
            .iter()
            .map(|s| {
                vec![
                    s.signal.clone(),
                    format!("{:.4}", s.mean_abs_rate_of_change_pct),
                ]
            })
            .collect(),
    };
    let mut verdicts = Vec::new();
    if let Some(s) = c.signals.first() {
        let i = s.integrated_pct;
        let dominant = i.turbulence > i.tower_shadow && i.turbulence > i.wind_shear;
        verdicts.push(Verdict {
            claim: "Figs. 16-17: turbulence contributes most (about 80 %), tower shadow about 10 %, wind shear about 9 %.".into(),
            agreement: if dominant && (i.turbulence - 80.0).abs() < 15.0 { Agreement::Reproduced } else if dominant { Agreement::Partly } else { Agreement::NotReproduced },
            evidence: format!(
                "for {} the integrated shares are turbulence {:.1} %, tower shadow {:.1} %, wind shear {:.1} %; the robust means {:.1} / {:.1} / {:.1} %; the paper-definition means {:.1} / {:.1} / {:.1} % ({} samples undefined).",
                s.signal, i.turbulence, i.tower_shadow, i.wind_shear,
                s.robust.mean_pct.turbulence, s.robust.mean_pct.tower_shadow, s.robust.mean_pct.wind_shear,
                s.paper.mean_pct.turbulence, s.paper.mean_pct.tower_shadow, s.paper.mean_pct.wind_shear, s.paper.undefined_samples
            ),
        });
    }
    let ct = |name: &str| {
        c.signals
            .iter()
            .find(|s| s.signal == name)
            .map(|s| s.mean_abs_rate_of_change_pct)
            .unwrap_or(0.0)
    };
    let (rp, spv) = (ct("sl_rp1_L"), ct("sl_sp1_L"));
    verdicts.push(Verdict {
        claim: "Fig. 17: the real-time rate of change of sl_sp1 is smaller than that of sl_rp1 (the ring-planet mesh is more sensitive to turbulence).".into(),
        agreement: if spv < rp { Agreement::Reproduced } else { Agreement::NotReproduced },
        evidence: format!("mean |c_t|: sl_rp1_L {rp:.4} %, sl_sp1_L {spv:.4} %."),
    });
    Section {
        id: "fig16-17".into(),
        title: "Figures 16-17 and eq. 41: contribution rates of turbulence, tower shadow and wind shear".into(),
        setup: format!(
            "five runs of {} s on seed {} (all effects; without turbulence; without tower shadow; without wind shear; steady uniform {} m/s), window from {} s; planet 1's sl_rp and sl_sp, left and right. The figures use the robust definition; the table gives all three.",
            scenario.simulation.duration_s, scenario.simulation.seed, scenario.study.paper.steady_speed_m_s, c.window_start_s
        ),
        figures: figs,
        tables: vec![table, ct_table],
        paper_reports: "mean r_turbulent 80.37 %, r_tower 10.31 %, r_shear 9.32 % (figs 16a,b, 17a,b); in fig. 16a the ranges are [0.91, 23.61] % (shear), [1.31, 28.44] % (shadow), [47.94, 93.88] % (turbulence); shadow and shear rates surge when a blade passes the tower.".into(),
        verdicts,
    }
}

fn dynamics_section(d: &DynamicsComparison, scenario: &Scenario) -> Section {
    let mut figs = Vec::new();
    let fig_of = |name: &str| -> &str {
        if name.starts_with("Frp") {
            "18"
        } else if name.starts_with("Fsp") {
            "19"
        } else if name.starts_with("ring") && name.ends_with("axial") {
            "20"
        } else if name.starts_with("ring") {
            "21"
        } else if name.ends_with("axial") {
            "22"
        } else {
            "23"
        }
    };
    for ch in &d.channels {
        let (scale, unit) = match ch.unit.as_str() {
            "N" => (1e-3, "kN"),
            "m" => (1e6, "um"),
            "rad" => (1e6, "urad"),
            u => (1.0, u),
        };
        figs.push(line_plot(&LinePlot {
            title: format!("Fig. {}: {} steady vs turbulent", fig_of(&ch.name), ch.name),
            x_label: "time (s)".into(),
            y_label: format!("{} ({unit})", ch.name),
            series: vec![
                Series::new(
                    "steady 11 m/s",
                    d.time_s.clone(),
                    ch.steady.iter().map(|v| v * scale).collect(),
                ),
                Series::new(
                    "turbulent (all effects)",
                    d.time_s.clone(),
                    ch.turbulent.iter().map(|v| v * scale).collect(),
                ),
            ],
            log_x: false,
        }));
    }
    let table = Table {
        caption: "Window statistics, steady against turbulent (units per row)".into(),
        header: vec![
            "channel".into(),
            "unit".into(),
            "steady mean".into(),
            "steady std".into(),
            "turbulent mean".into(),
            "turbulent std".into(),
        ],
        rows: d
            .channels
            .iter()
            .map(|c| {
                vec![
                    c.name.clone(),
                    c.unit.clone(),
                    format!("{:.4e}", c.steady_mean),
                    format!("{:.4e}", c.steady_std),
                    format!("{:.4e}", c.turbulent_mean),
                    format!("{:.4e}", c.turbulent_std),
                ]
            })
            .collect(),
    };
    let get = |n: &str| d.channels.iter().find(|c| c.name == n);
    let mut verdicts = Vec::new();
    if let (Some(l), Some(rr)) = (get("Frp1_L"), get("Frp1_R")) {
        verdicts.push(Verdict {
            claim: "Fig. 18: the ring-planet mesh force of the right half is larger than the left."
                .into(),
            agreement: if (rr.turbulent_mean - l.turbulent_mean).abs()
                < 1e-6 * l.turbulent_mean.abs()
            {
                Agreement::Undecided
            } else if rr.turbulent_mean > l.turbulent_mean {
                Agreement::Reproduced
            } else {
                Agreement::NotReproduced
            },
            evidence: format!(
                "turbulent means: right {:.4e} N, left {:.4e} N.",
                rr.turbulent_mean, l.turbulent_mean
            ),
        });
        verdicts.push(Verdict {
            claim: "Fig. 18: mesh forces under turbulent wind are lower than under steady inflow (mainly the shear's loss of wind speed).".into(),
            agreement: if l.turbulent_mean < l.steady_mean { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("Frp1_L mean: turbulent {:.4e} N, steady {:.4e} N.", l.turbulent_mean, l.steady_mean),
        });
    }
    if let (Some(sp), Some(rp)) = (get("Fsp1_L"), get("Frp1_L")) {
        let ratio = sp.turbulent_mean / rp.turbulent_mean;
        verdicts.push(Verdict {
            claim: "Fig. 19: the sun-planet (external) mesh forces are larger than the ring-planet (internal) ones.".into(),
            agreement: if (ratio - 1.0).abs() < 0.01 { Agreement::NotReproduced } else if ratio > 1.0 { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("mean Fsp1_L / Frp1_L = {ratio:.4}. A planet's moment balance about its axis makes the two mesh forces equal in the mean (equal base radii on one planet), so a ratio near 1 is what this model must give."),
        });
        let g_sp = sp.turbulent_std / sp.steady_std.max(1e-300);
        let g_rp = rp.turbulent_std / rp.steady_std.max(1e-300);
        verdicts.push(Verdict {
            claim: "Figs. 18-19: the sun-planet forces are strongly affected by turbulence, the ring-planet forces only slightly.".into(),
            agreement: if g_sp > 1.1 * g_rp { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("std ratio turbulent/steady: Fsp1_L {g_sp:.3}, Frp1_L {g_rp:.3}."),
        });
    }
    if let (Some(ax), Some(tor)) = (get("ring_L_axial"), get("ring_L_torsional")) {
        // Relative response: the turbulent standard deviation over the steady run's RMS level.
        let level = |c: &crate::analyses::ComparedChannel| {
            (c.steady_mean.powi(2) + c.steady_std.powi(2)).sqrt()
        };
        let (la, lt) = (level(ax), level(tor));
        // Below 1e-12 m (or rad) the steady level is rounding noise: no relative measure exists.
        let agreement = if la < 1e-12 || lt < 1e-12 {
            Agreement::Undecided
        } else if tor.turbulent_std / lt > ax.turbulent_std / la {
            Agreement::Reproduced
        } else {
            Agreement::NotReproduced
        };
        verdicts.push(Verdict {
            claim: "Figs. 20-21: the ring's torsional displacement responds to turbulence more than its axial displacement.".into(),
            agreement,
            evidence: format!(
                "turbulent std / steady RMS: torsional {:.3e} / {:.3e} rad, axial {:.3e} / {:.3e} m{}.",
                tor.turbulent_std, lt, ax.turbulent_std, la,
                if la < 1e-12 { " (the steady axial displacement is zero to rounding: the herringbone halves cancel their axial thrust, so no relative comparison exists)" } else { "" }
            ),
        });
    }
    if let (Some(s), Some(rg)) = (get("sun_L_torsional"), get("ring_L_torsional")) {
        verdicts.push(Verdict {
            claim: "Figs. 21, 23: the sun's torsional vibration is larger than the ring's.".into(),
            agreement: if s.turbulent_std > rg.turbulent_std {
                Agreement::Reproduced
            } else {
                Agreement::NotReproduced
            },
            evidence: format!(
                "turbulent std: sun {:.4e} rad, ring {:.4e} rad.",
                s.turbulent_std, rg.turbulent_std
            ),
        });
    }
    Section {
        id: "fig18-23".into(),
        title: "Figures 18-23: mesh forces and displacements, steady against turbulent".into(),
        setup: format!(
            "the all-effects run and the steady uniform {} m/s run of the contribution analysis ({} s, seed {}); planet 1's half-mesh forces; axial (z, m) and torsional (theta, rad) displacements of the ring and sun halves.",
            scenario.study.paper.steady_speed_m_s, scenario.simulation.duration_s, scenario.simulation.seed
        ),
        figures: figs,
        tables: vec![table],
        paper_reports: "internal (ring-planet) forces slightly affected by turbulence, right side larger than left, turbulent forces lower than steady; external (sun-planet) forces larger and strongly affected; ring torsional displacement more affected than axial; sun torsional vibration larger than the ring's.".into(),
        verdicts,
    }
}

fn one_factor_section(
    t: &OneFactorTable,
    table_no: u32,
    unit: &str,
    paper: &[(f64, f64, f64)],
) -> Section {
    let rows: Vec<Vec<String>> = t
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let p = paper.get(k);
            vec![
                format!("{}", r.value),
                fmt4(r.sl.map(|v| v[0])),
                fmt4(r.sl.map(|v| v[2])),
                fmt4(r.sl.map(|v| v[0] - 1.0)),
                fmt4(r.sl.map(|v| v[2] - 1.0)),
                fmt4(r.peak_to_peak.map(|v| v[0])),
                p.map(|p| format!("{:.4}", p.1)).unwrap_or_default(),
                p.map(|p| format!("{:.4}", p.2)).unwrap_or_default(),
            ]
        })
        .collect();
    let table = Table {
        caption: format!(
            "Table {table_no}: this model against the paper ({unit}; SL dimensionless; amplitude = SL - 1)"
        ),
        header: vec![
            format!("value ({unit})"),
            "SL_rp^L".into(),
            "SL_sp^L".into(),
            "amplitude rp".into(),
            "amplitude sp".into(),
            "sl_rp^L max-min".into(),
            "paper SL_rp^L".into(),
            "paper SL_sp^L".into(),
        ],
        rows,
    };
    let x: Vec<f64> = t.rows.iter().map(|r| r.value).collect();
    let pick = |k: usize| -> Vec<f64> {
        t.rows
            .iter()
            .map(|r| r.sl.map(|v| v[k]).unwrap_or(f64::NAN))
            .collect()
    };
    // Changes from the first row, so the model's and the paper's trends share one axis even
    // though their levels differ.
    let rel = |v: Vec<f64>| -> Vec<f64> {
        let v0 = v.first().copied().unwrap_or(0.0);
        v.into_iter().map(|x| x - v0).collect()
    };
    let px: Vec<f64> = paper.iter().map(|p| p.0).collect();
    let fig = line_plot(&LinePlot {
        title: format!(
            "Table {table_no}: change of SL from the first row against {}",
            t.parameter
        ),
        x_label: format!("{} ({unit})", t.parameter),
        y_label: "SL - SL(first row) (-)".into(),
        series: vec![
            Series::new("SL_rp^L (model)", x.clone(), rel(pick(0))),
            Series::new("SL_sp^L (model)", x.clone(), rel(pick(2))),
            Series::new(
                "SL_rp^L (paper)",
                px.clone(),
                rel(paper.iter().map(|p| p.1).collect()),
            ),
            Series::new(
                "SL_sp^L (paper)",
                px,
                rel(paper.iter().map(|p| p.2).collect()),
            ),
        ],
        log_x: false,
    });
    let fig_model = line_plot(&LinePlot {
        title: format!("Table {table_no}: this model alone against {}", t.parameter),
        x_label: format!("{} ({unit})", t.parameter),
        y_label: "SL - SL(first row) (-)".into(),
        series: vec![
            Series::new("SL_rp^L (model)", x.clone(), rel(pick(0))),
            Series::new("SL_sp^L (model)", x.clone(), rel(pick(2))),
        ],
        log_x: false,
    });
    let rp: Vec<Option<f64>> = t.rows.iter().map(|r| r.sl.map(|v| v[0])).collect();
    let spv: Vec<Option<f64>> = t.rows.iter().map(|r| r.sl.map(|v| v[2])).collect();
    let (what, paper_text) = if table_no == 3 {
        (
            "shear exponent",
            "SL_rp^L 1.2127, 1.2133, 1.2116, 1.2138, 1.2141, 1.2143 and SL_sp^L 1.0360 ... 1.0365 for exponents 0 ... 0.32: a slight rise with the exponent (flat terrain improves load sharing slightly).",
        )
    } else {
        (
            "tower top radius",
            "SL_rp^L 1.2181, 1.2186, 1.2234, 1.2350 and SL_sp^L 1.0378, 1.0378, 1.0392, 1.0402 for radii 0.6, 0.7, 0.8, 1.0 m: a slimmer tower improves load sharing.",
        )
    };
    Section {
        id: format!("table{table_no}"),
        title: format!("Table {table_no}: effect of the {what}"),
        setup: format!(
            "one run per value, {}; case length from study.paper.",
            t.effects
        ),
        figures: vec![fig, fig_model],
        tables: vec![table],
        paper_reports: paper_text.into(),
        verdicts: vec![
            table_verdict(
                &format!("Table {table_no}: SL_rp^L rises with the {what}."),
                &rp,
                true,
                "SL_rp^L",
            ),
            table_verdict(
                &format!("Table {table_no}: SL_sp^L rises with the {what}."),
                &spv,
                true,
                "SL_sp^L",
            ),
        ],
    }
}

fn beyond_section(s: &SeedSpread, w: &WindBins, scenario: &Scenario) -> Section {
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
            .zip(&s.spread)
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
                    row.push(fmt4(b.sl.map(|v| v[k])));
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
                    .map(|b| b.sl.map(|v| v[0]).unwrap_or(f64::NAN))
                    .collect(),
            ),
            Series::new(
                "SL_sp^L",
                x.clone(),
                w.rows
                    .iter()
                    .map(|b| b.sl.map(|v| v[2]).unwrap_or(f64::NAN))
                    .collect(),
            ),
            Series::new("K_gamma", x.clone(), vec![w.k_gamma; x.len()]),
        ],
        log_x: false,
    });
    Section {
        id: "beyond".into(),
        title: "Beyond the paper: seed spread, K_gamma, wind-speed bins".into(),
        setup: format!("{} seeds from seed {}; bins at {:?} m/s; each run {} s with {} s discarded. Above rated speed the rotor keeps the paper's fixed speed and pitch (no controller), so the torque there is not a realistic operating load.", s.seeds.len(), scenario.simulation.seed, scenario.study.paper.wind_bins_m_s, scenario.study.paper.case_duration_s, scenario.study.paper.case_transient_s),
        figures: vec![fig],
        tables: vec![seed_table, bin_table],
        paper_reports: "nothing: the paper runs one seed at 11 m/s. IEC 61400-4-style tables give K_gamma = 1.10 for three planets; measured three-planet wind gearboxes sit at 1.08-1.16 (NREL GRC).".into(),
        verdicts: vec![Verdict {
            claim: "Design check: SL stays below K_gamma = 1.10 in every seed.".into(),
            agreement: if s.seeds_above_k_gamma == 0 { Agreement::Reproduced } else { Agreement::NotReproduced },
            evidence: format!("{} of {} seeds exceed K_gamma.", s.seeds_above_k_gamma, s.seeds.len()),
        }],
    }
}

/// The report's sections (of the analyses that ran).
pub fn paper_sections(r: &PaperResults) -> Vec<Section> {
    let t3 = [
        (0.0, 1.2127, 1.0360),
        (0.1, 1.2133, 1.0361),
        (0.14, 1.2116, 1.0362),
        (0.17, 1.2138, 1.0363),
        (0.22, 1.2141, 1.0364),
        (0.32, 1.2143, 1.0365),
    ];
    let t4 = [
        (0.6, 1.2181, 1.0378),
        (0.7, 1.2186, 1.0378),
        (0.8, 1.2234, 1.0392),
        (1.0, 1.2350, 1.0402),
    ];
    let mut out = Vec::new();
    if let Some(rev) = &r.torque_revolution {
        out.push(revolution_section(rev, &r.scenario));
    }
    if let Some(g) = &r.grid_sun {
        out.push(grid_section(g, false));
    }
    if let Some(gr) = &r.grid_ring {
        let mut ring = grid_section(gr, true);
        if let Some(gs) = &r.grid_sun {
            let (sp_ks, sp_kr) = (range_of(&gs.sl_sp_left), range_of(&gr.sl_sp_left));
            let (rp_ks, rp_kr) = (range_of(&gs.sl_rp_left), range_of(&gr.sl_rp_left));
            ring.verdicts.push(Verdict {
                claim: "Section 3.1.1: K_s strongly affects both SL_rp and SL_sp, while K_r mainly affects SL_rp (so stiffening the ring support is the best adjustment).".into(),
                agreement: if sp_ks > sp_kr && rp_kr > sp_kr { Agreement::Reproduced } else if sp_ks > sp_kr || rp_kr > sp_kr { Agreement::Partly } else { Agreement::NotReproduced },
                evidence: format!("max-min of SL_sp^L over the (K_s, K_p) grid {sp_ks:.3e}, over the (K_r, K_p) grid {sp_kr:.3e}; of SL_rp^L {rp_ks:.3e} and {rp_kr:.3e}."),
            });
        }
        out.push(ring);
    }
    if let Some(c) = &r.contribution {
        out.push(contribution_section(c, &r.scenario));
    }
    if let Some(d) = &r.dynamics {
        out.push(dynamics_section(d, &r.scenario));
    }
    if let Some(t) = &r.table3 {
        out.push(one_factor_section(t, 3, "-", &t3));
    }
    if let Some(t) = &r.table4 {
        out.push(one_factor_section(t, 4, "m", &t4));
    }
    if let (Some(s), Some(w)) = (&r.seeds, &r.wind_bins) {
        out.push(beyond_section(s, w, &r.scenario));
    }
    out
}

/// Write `dir/report.html` and `dir/summary.json`.
pub fn write_paper(r: &PaperResults, dir: &Path) -> Result<(), StudyError> {
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    let sections = paper_sections(r);
    let verdicts: Vec<&Verdict> = sections.iter().flat_map(|s| s.verdicts.iter()).collect();
    let count = |a: Agreement| verdicts.iter().filter(|v| v.agreement == a).count();
    let t = &r.timing_s;
    let intro = vec![
        "windtrain reproduces the analyses of sections 3-4 of the paper (turbulent wind -> BEM rotor -> herringbone planetary gear, load sharing). Every figure below was computed by this run; each section states what the paper reports, the trend it claims, and whether this model reproduces it. The model is not tuned to agree: the paper leaves many parameters unstated (NOTES.md), so absolute values cannot be matched, only trends.".to_string(),
        format!(
            "Verdicts: {} reproduced, {} partly, {} not reproduced, {} cannot be judged (of {}).",
            count(Agreement::Reproduced), count(Agreement::Partly), count(Agreement::NotReproduced), count(Agreement::Undecided), verdicts.len()
        ),
        format!(
            "Run: windtrain {}, {} s runs at seed {}, {} x {} stiffness grids, {} threads. Wall time {:.1} s (figs 9-11 {:.1} s, grids {:.1} s, effect runs {:.1} s, tables {:.1} s, seeds {:.1} s, wind bins {:.1} s).",
            env!("CARGO_PKG_VERSION"), r.scenario.simulation.duration_s, r.scenario.simulation.seed, r.scenario.study.paper.grid_points, r.scenario.study.paper.grid_points, t.threads,
            t.total, t.torque_revolution, t.stiffness_sweeps, t.effect_runs, t.tables, t.seeds, t.wind_bins
        ),
    ];
    write_report(
        &dir.join("report.html"),
        "windtrain: the paper's analyses",
        &intro,
        &sections,
    )?;
    write_json(&dir.join("summary.json"), &paper_summary(r))
}
