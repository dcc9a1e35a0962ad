//! Tables 3 and 4: one factor at a time (shear exponent, tower top radius), against the paper's
//! printed values.

use super::fmt4;
use crate::PaperTable;
use crate::analyses::{OneFactorRow, OneFactorTable};
use crate::sharing::{WholePlanet, sl_cell};
use crate::verdict::{Trend, table_verdict};
use windtrain_report::svg::{LinePlot, Series, line_plot};
use windtrain_report::{Section, Table};

const PAPER_TABLE3: &str = "SL_rp^L 1.2127, 1.2133, 1.2116, 1.2138, 1.2141, 1.2143 and SL_sp^L \
    1.0360 ... 1.0365 for exponents 0 ... 0.32: a slight rise with the exponent (flat terrain \
    improves load sharing slightly).";
const PAPER_TABLE4: &str = "SL_rp^L 1.2181, 1.2186, 1.2234, 1.2350 and SL_sp^L 1.0378, 1.0378, \
    1.0392, 1.0402 for radii 0.6, 0.7, 0.8, 1.0 m: a slimmer tower improves load sharing.";

/// A table value is the paper's when it matches to this (the values are printed with at most
/// two decimals).
const SAME_VALUE: f64 = 1e-9;

/// SL_rp^L of a row (None if the case failed).
fn rp_left(r: &OneFactorRow) -> Option<f64> {
    r.sl.map(|v| v.rp_left)
}

/// SL_sp^L of a row (None if the case failed).
fn sp_left(r: &OneFactorRow) -> Option<f64> {
    r.sl.map(|v| v.sp_left)
}

/// Peak-to-peak of sl_rp^L over the window (None if the case failed).
fn rp_left_peak_to_peak(r: &OneFactorRow) -> Option<f64> {
    r.peak_to_peak.map(|v| v.rp_left)
}

/// This model's SL against the paper's, in %: of SL itself and of `SL - 1` (the part a
/// gearbox causes; 1.2316 against 1.2186 is +1.07 % of SL but +5.9 % of SL - 1).
pub(crate) fn paper_difference_pct(model: f64, paper: f64) -> (f64, f64) {
    (
        (model / paper - 1.0) * 100.0,
        ((model - 1.0) / (paper - 1.0) - 1.0) * 100.0,
    )
}

/// The measured agreement with the paper's SL_rp^L, row by row, and the size of the rise from
/// the first to the last row shared with the paper, as one sentence (empty when no row pairs).
pub(crate) fn agreement_text(t: &OneFactorTable, spec: &PaperTable) -> String {
    let pairs: Vec<(f64, f64, f64)> = t
        .rows
        .iter()
        .filter_map(|r| {
            let p = spec
                .paper_rows
                .iter()
                .find(|p| (p.0 - r.value).abs() < SAME_VALUE)?;
            let m = rp_left(r).filter(|v| v.is_finite())?;
            Some((r.value, m, p.1))
        })
        .collect();
    if pairs.is_empty() {
        return String::new();
    }
    let rows: Vec<String> = pairs
        .iter()
        .map(|(v, m, p)| {
            let (d, d1) = paper_difference_pct(*m, *p);
            format!("{v} {d:+.2} % (SL - 1 {d1:+.1} %)")
        })
        .collect();
    let mut out = format!(
        " Against the paper, SL_rp^L differs by {}.",
        rows.join(", ")
    );
    if let (Some(a), Some(b)) = (pairs.first(), pairs.last())
        && pairs.len() > 1
    {
        let (dm, dp) = (b.1 - a.1, b.2 - a.2);
        out.push_str(&format!(
            " From {} to {} the model's SL_rp^L changes by {dm:+.4}, the paper's by {dp:+.4}{}.",
            a.0,
            b.0,
            if dp.abs() > 0.0 {
                format!(" ({:.0} % of the paper's change)", dm / dp * 100.0)
            } else {
                String::new()
            }
        ));
    }
    out
}

/// Changes from the first computed value, so the model's and the paper's trends share one axis
/// even though their levels differ (failed rows stay NaN).
fn from_first(v: Vec<f64>) -> Vec<f64> {
    let v0 = v.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
    v.into_iter().map(|x| x - v0).collect()
}

/// The section of one table: the rows next to the paper's, two figures, and the verdicts.
#[allow(clippy::too_many_lines)] // to be split; listed in docs/architecture.md
pub(crate) fn one_factor_section(t: &OneFactorTable, spec: &PaperTable, planets: usize) -> Section {
    let (no, unit, what) = (spec.number, spec.unit, spec.name);
    let paper = spec.paper_rows;
    // The paper's row of the same value (a custom value list may hold others or another order).
    let paper_row = |value: f64| paper.iter().find(|p| (p.0 - value).abs() < SAME_VALUE);
    let rows: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|r| {
            let p = paper_row(r.value);
            let n = planets;
            let tensile = r.tensile_output_samples;
            let w = r.whole;
            let diff = |f: fn((f64, f64)) -> f64| match (rp_left(r), p) {
                (Some(m), Some(p)) => format!("{:+.2}", f(paper_difference_pct(m, p.1))),
                _ => String::new(),
            };
            vec![
                format!("{}", r.value),
                sl_cell(rp_left(r), n, tensile),
                sl_cell(sp_left(r), n, tensile),
                sl_cell(w.map(|w| w.sl.ring_planet), n, tensile),
                sl_cell(w.map(|w| w.sl.sun_planet), n, tensile),
                sl_cell(w.map(|w| w.k_gamma), n, tensile),
                w.map(|w| WholePlanet::ring_split_text(&w))
                    .unwrap_or_else(|| "-".into()),
                fmt4(rp_left(r).map(|v| v - 1.0)),
                fmt4(sp_left(r).map(|v| v - 1.0)),
                fmt4(rp_left_peak_to_peak(r)),
                p.map(|p| format!("{:.4}", p.1)).unwrap_or_default(),
                p.map(|p| format!("{:.4}", p.2)).unwrap_or_default(),
                diff(|d| d.0),
                diff(|d| d.1),
            ]
        })
        .collect();
    let table = Table {
        caption: format!(
            "Table {no}: this model against the paper ({unit}; SL dimensionless, per helix half \
             as eqs. 39-40, beside the whole-planet SL and K_gamma (IEC 61400-4) of the same run; \
             helix split rp = the larger/smaller ring-mesh share of one helix in % at the worst \
             instant; amplitude = SL - 1)"
        ),
        header: vec![
            format!("value ({unit})"),
            "SL_rp^L".into(),
            "SL_sp^L".into(),
            "whole-planet SL rp".into(),
            "whole-planet SL sp".into(),
            "K_gamma".into(),
            "helix split rp (%)".into(),
            "amplitude rp".into(),
            "amplitude sp".into(),
            "sl_rp^L max-min".into(),
            "paper SL_rp^L".into(),
            "paper SL_sp^L".into(),
            "SL_rp^L vs paper (%)".into(),
            "SL_rp^L - 1 vs paper (%)".into(),
        ],
        rows,
    };
    let x: Vec<f64> = t.rows.iter().map(|r| r.value).collect();
    let rp: Vec<Option<f64>> = t.rows.iter().map(rp_left).collect();
    let spv: Vec<Option<f64>> = t.rows.iter().map(sp_left).collect();
    let nan = |v: &[Option<f64>]| -> Vec<f64> { v.iter().map(|x| x.unwrap_or(f64::NAN)).collect() };
    let px: Vec<f64> = paper.iter().map(|p| p.0).collect();
    let x_label = format!("{} ({unit})", t.parameter);
    let fig = line_plot(&LinePlot {
        title: format!(
            "Table {no}: change of SL from the first row against {}",
            t.parameter
        ),
        x_label: x_label.clone(),
        y_label: "SL - SL(first row) (-)".into(),
        series: vec![
            Series::new("SL_rp^L (model)", x.clone(), from_first(nan(&rp))),
            Series::new("SL_sp^L (model)", x.clone(), from_first(nan(&spv))),
            Series::new(
                "SL_rp^L (paper)",
                px.clone(),
                from_first(paper.iter().map(|p| p.1).collect()),
            ),
            Series::new(
                "SL_sp^L (paper)",
                px,
                from_first(paper.iter().map(|p| p.2).collect()),
            ),
        ],
        log_x: false,
    });
    let fig_model = line_plot(&LinePlot {
        title: format!("Table {no}: this model alone against {}", t.parameter),
        x_label,
        y_label: "SL - SL(first row) (-)".into(),
        series: vec![
            Series::new("SL_rp^L (model)", x.clone(), from_first(nan(&rp))),
            Series::new("SL_sp^L (model)", x, from_first(nan(&spv))),
        ],
        log_x: false,
    });
    let paper_text = if no == 3 { PAPER_TABLE3 } else { PAPER_TABLE4 };
    Section {
        id: format!("table{no}"),
        title: format!("Table {no}: effect of the {what}"),
        setup: format!(
            "one run per value, {}; case length from study.paper.{}",
            t.effects,
            agreement_text(t, spec)
        ),
        figures: vec![fig, fig_model],
        tables: vec![table],
        paper_reports: paper_text.into(),
        verdicts: vec![
            table_verdict(
                &format!("Table {no}: SL_rp^L rises with the {what}."),
                &rp,
                Trend::Rises,
                "SL_rp^L",
            ),
            table_verdict(
                &format!("Table {no}: SL_sp^L rises with the {what}."),
                &spv,
                Trend::Rises,
                "SL_sp^L",
            ),
        ],
    }
}
