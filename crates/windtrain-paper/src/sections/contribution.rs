//! Figures 16-17 and eq. 41: contribution rates of turbulence, tower shadow and wind shear.

use crate::analyses::ContributionAnalysis;
use crate::verdict::holds;
use windtrain_report::svg::{LinePlot, Series, line_plot};
use windtrain_report::{Agreement, Section, Table, Verdict};
use windtrain_study::scenario::Scenario;

const RATES_CAPTION: &str = "Relative contribution rates (%), three definitions; paper: \
    turbulence 80.37, tower shadow 10.31, wind shear 9.32 (means)";
const FIG16_17_SHARES: &str = "Figs. 16-17: turbulence contributes most (about 80 %), tower \
    shadow about 10 %, wind shear about 9 %.";
const FIG17_RATE: &str = "Fig. 17: the real-time rate of change of sl_sp1 is smaller than that \
    of sl_rp1 (the ring-planet mesh is more sensitive to turbulence).";
/// Why the rates cannot tell two gearboxes apart in this model.
pub(crate) const TORQUE_ONLY: &str = "In this linear gear model sl_i(t) - 1 = g_i(t) / T(t): \
    the gearbox's errors give a torque-independent force pattern g_i(t) and the torque T(t) \
    divides it, so in the ratios of eq. 41 g_i cancels and the rates depend only on the torque \
    histories of the five runs. The default and calibrated scenarios share those histories, so \
    identical rates for both are expected: agreement here tests the wind and rotor model, not \
    the gear model.";

const PAPER: &str = "mean r_turbulent 80.37 %, r_tower 10.31 %, r_shear 9.32 % (figs 16a,b, \
    17a,b); in fig. 16a the ranges are [0.91, 23.61] % (shear), [1.31, 28.44] % (shadow), [47.94, \
    93.88] % (turbulence); shadow and shear rates surge when a blade passes the tower.";

#[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
pub(crate) fn contribution_section(c: &ContributionAnalysis, scenario: &Scenario) -> Section {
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
    let header = [
        "signal",
        "definition",
        "turbulence (%)",
        "tower shadow (%)",
        "wind shear (%)",
        "sum (%)",
        "undefined samples",
    ];
    let table = Table {
        caption: RATES_CAPTION.into(),
        header: header.iter().map(|h| h.to_string()).collect(),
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
        let agreement = if dominant && (i.turbulence - 80.0).abs() < 15.0 {
            Agreement::Reproduced
        } else if dominant {
            Agreement::Partly
        } else {
            Agreement::NotReproduced
        };
        let (r, p) = (s.robust.mean_pct, s.paper.mean_pct);
        verdicts.push(Verdict {
            claim: FIG16_17_SHARES.into(),
            agreement,
            evidence: format!(
                "for {} the integrated shares are turbulence {:.1} %, tower shadow {:.1} %, wind \
                 shear {:.1} %; the robust means {:.1} / {:.1} / {:.1} %; the paper-definition \
                 means {:.1} / {:.1} / {:.1} % ({} samples undefined). The rates depend on the \
                 torque histories only (see the setup), so this tests the rotor, not the gears.",
                s.signal,
                i.turbulence,
                i.tower_shadow,
                i.wind_shear,
                r.turbulence,
                r.tower_shadow,
                r.wind_shear,
                p.turbulence,
                p.tower_shadow,
                p.wind_shear,
                s.paper.undefined_samples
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
        claim: FIG17_RATE.into(),
        agreement: holds(spv < rp),
        evidence: format!("mean |c_t|: sl_rp1_L {rp:.4} %, sl_sp1_L {spv:.4} %."),
    });
    Section {
        id: "fig16-17".into(),
        title: "Figures 16-17 and eq. 41: contribution rates of turbulence, tower shadow and wind \
                shear"
            .into(),
        setup: format!(
            "five runs of {} s on seed {} (all effects; without turbulence; without tower shadow; \
             without wind shear; steady uniform {} m/s), window from {} s; planet 1's sl_rp and \
             sl_sp, left and right. The figures use the robust definition; the table gives all \
             three. {TORQUE_ONLY}",
            scenario.simulation.duration_s,
            scenario.simulation.seed,
            scenario.study.paper.steady_speed_m_s,
            c.window_start_s
        ),
        figures: figs,
        tables: vec![table, ct_table],
        paper_reports: PAPER.into(),
        verdicts,
    }
}
