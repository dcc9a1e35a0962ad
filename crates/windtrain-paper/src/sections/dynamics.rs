//! Figures 18-23: mesh forces and displacements, steady against turbulent.

use crate::analyses::DynamicsComparison;
use crate::verdict::holds;
use windtrain_report::svg::{LinePlot, Series, line_plot};
use windtrain_report::{Agreement, Section, Table, Verdict};
use windtrain_study::scenario::Scenario;

const FIG18_RIGHT: &str =
    "Fig. 18: the ring-planet mesh force of the right half is larger than the left.";
const FIG18_LOWER: &str = "Fig. 18: mesh forces under turbulent wind are lower than under \
    steady inflow (mainly the shear's loss of wind speed).";
const FIG19_LARGER: &str = "Fig. 19: the sun-planet (external) mesh forces are larger than the \
    ring-planet (internal) ones.";
const MOMENT_BALANCE: &str = " A planet's moment balance about its axis makes the two mesh \
    forces equal in the mean (equal base radii on one planet), so a ratio near 1 is what this \
    model must give.";
const FIG18_19_TURBULENCE: &str = "Figs. 18-19: the sun-planet forces are strongly affected by \
    turbulence, the ring-planet forces only slightly.";
const FIG20_21_RING: &str = "Figs. 20-21: the ring's torsional displacement responds to \
    turbulence more than its axial displacement.";
const NO_AXIAL: &str = " (the steady axial displacement is zero to rounding: the herringbone \
    halves cancel their axial thrust, so no relative comparison exists)";
const FIG21_23_SUN: &str = "Figs. 21, 23: the sun's torsional vibration is larger than the ring's.";
const PAPER: &str = "internal (ring-planet) forces slightly affected by turbulence, right side \
    larger than left, turbulent forces lower than steady; external (sun-planet) forces larger and \
    strongly affected; ring torsional displacement more affected than axial; sun torsional \
    vibration larger than the ring's.";

#[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
pub(crate) fn dynamics_section(d: &DynamicsComparison, scenario: &Scenario) -> Section {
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
        // Within 1e-6 of the force the two halves are equal to the model's resolution.
        let agreement =
            if (rr.turbulent_mean - l.turbulent_mean).abs() < 1e-6 * l.turbulent_mean.abs() {
                Agreement::Undecided
            } else {
                holds(rr.turbulent_mean > l.turbulent_mean)
            };
        verdicts.push(Verdict {
            claim: FIG18_RIGHT.into(),
            agreement,
            evidence: format!(
                "turbulent means: right {:.4e} N, left {:.4e} N.",
                rr.turbulent_mean, l.turbulent_mean
            ),
        });
        verdicts.push(Verdict {
            claim: FIG18_LOWER.into(),
            agreement: holds(l.turbulent_mean < l.steady_mean),
            evidence: format!(
                "Frp1_L mean: turbulent {:.4e} N, steady {:.4e} N.",
                l.turbulent_mean, l.steady_mean
            ),
        });
    }
    if let (Some(sp), Some(rp)) = (get("Fsp1_L"), get("Frp1_L")) {
        let ratio = sp.turbulent_mean / rp.turbulent_mean;
        verdicts.push(Verdict {
            claim: FIG19_LARGER.into(),
            // Larger by at least 1 %: within 1 % the two are the equal forces of moment balance.
            agreement: holds(ratio - 1.0 >= 0.01),
            evidence: format!("mean Fsp1_L / Frp1_L = {ratio:.4}.{MOMENT_BALANCE}"),
        });
        let g_sp = sp.turbulent_std / sp.steady_std.max(1e-300);
        let g_rp = rp.turbulent_std / rp.steady_std.max(1e-300);
        verdicts.push(Verdict {
            claim: FIG18_19_TURBULENCE.into(),
            agreement: holds(g_sp > 1.1 * g_rp),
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
        } else {
            holds(tor.turbulent_std / lt > ax.turbulent_std / la)
        };
        verdicts.push(Verdict {
            claim: FIG20_21_RING.into(),
            agreement,
            evidence: format!(
                "turbulent std / steady RMS: torsional {:.3e} / {:.3e} rad, axial {:.3e} / {:.3e} \
                 m{}.",
                tor.turbulent_std,
                lt,
                ax.turbulent_std,
                la,
                if la < 1e-12 { NO_AXIAL } else { "" }
            ),
        });
    }
    if let (Some(s), Some(rg)) = (get("sun_L_torsional"), get("ring_L_torsional")) {
        verdicts.push(Verdict {
            claim: FIG21_23_SUN.into(),
            agreement: holds(s.turbulent_std > rg.turbulent_std),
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
            "the all-effects run and the steady uniform {} m/s run of the contribution analysis \
             ({} s, seed {}); planet 1's half-mesh forces; axial (z, m) and torsional (theta, rad) \
             displacements of the ring and sun halves.",
            scenario.study.paper.steady_speed_m_s,
            scenario.simulation.duration_s,
            scenario.simulation.seed
        ),
        figures: figs,
        tables: vec![table],
        paper_reports: PAPER.into(),
        verdicts,
    }
}
