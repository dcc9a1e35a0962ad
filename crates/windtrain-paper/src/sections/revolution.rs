//! Figures 9-11: blade and hub torque over one revolution.

use crate::analyses::RevolutionTorques;
use crate::verdict::holds;
use windtrain_report::svg::{LinePlot, Series, line_plot};
use windtrain_report::{Section, Table, Verdict};
use windtrain_study::scenario::Scenario;

const FIG9: &str = "Fig. 9: with wind shear alone the blade torque fluctuates periodically, \
    smallest when the blade points down (180 deg); the hub torque ripples at 3P.";
const FIG10_DIP: &str =
    "Fig. 10: the tower shadow cuts the torque when a blade passes the tower (180 deg).";
const FIG10_SIDES: &str = "Fig. 10: on both sides of the shadow centre the torque with shadow is \
    larger than with shear alone (partly making up the loss).";
const FIG11: &str = "Fig. 11: with turbulence added the torque fluctuates irregularly and the \
    shadow dip may be masked.";
const PAPER: &str = "torque curves only (no numbers): periodic blade torque with a minimum at \
    180 deg under shear; a marked drop at the tower under shear + shadow, with slightly higher \
    torque than shear-only on either side; irregular torque with turbulence, shear still the main \
    factor.";

#[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
pub(crate) fn revolution_section(rev: &RevolutionTorques, scenario: &Scenario) -> Section {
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
            claim: FIG9.into(),
            agreement: holds(at180 && shear.hub_3p_amplitude_n_m > 0.0),
            evidence: format!(
                "blade 1's torque is smallest at {:.0} deg; its 1P amplitude is {:.2} kN m, the \
                 hub's 3P amplitude {:.2} kN m.",
                shear.blade_min_azimuth_deg,
                shear.blade_1p_amplitude_n_m / 1e3,
                shear.hub_3p_amplitude_n_m / 1e3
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
            claim: FIG10_DIP.into(),
            agreement: holds(dip > 0.0),
            evidence: format!(
                "at 175-185 deg blade 1 loses up to {:.2} kN m to the shadow; the hub's max-min \
                 grows from {:.2} to {:.2} kN m.",
                dip / 1e3,
                shear.hub_range_n_m / 1e3,
                shadow.hub_range_n_m / 1e3
            ),
        });
        verdicts.push(Verdict {
            claim: FIG10_SIDES.into(),
            agreement: holds(side_gain > 0.0),
            evidence: format!(
                "largest gain of blade 1 at 120-170 and 190-240 deg: {:.3} kN m (the \
                 potential-flow model speeds the flow up beside the tower).",
                side_gain / 1e3
            ),
        });
        verdicts.push(Verdict {
            claim: FIG11.into(),
            agreement: holds(all.hub_range_n_m > shadow.hub_range_n_m),
            evidence: format!(
                "hub max-min over the revolution: {:.2} kN m with turbulence against {:.2} kN m \
                 without.",
                all.hub_range_n_m / 1e3,
                shadow.hub_range_n_m / 1e3
            ),
        });
    }
    Section {
        id: "fig9-11".into(),
        title: "Figures 9-11: blade and hub torque over one revolution".into(),
        setup: format!(
            "one revolution at {} rpm from t = {} s of the default scenario: shear only; shear + \
             tower shadow; shear + shadow + turbulence (seed {}).",
            rev.rotor_speed_rpm, rev.start_time_s, scenario.simulation.seed
        ),
        figures: figs,
        tables: vec![table],
        paper_reports: PAPER.into(),
        verdicts,
    }
}
