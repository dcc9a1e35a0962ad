//! The herringbone tie: what tying the two helical halves in-plane does to Table 3's first row,
//! and what a per-half SL of 1.21 is.

use crate::sharing::{WholePlanet, sl_cell, split_text};
use crate::tie::{HerringboneTie, TieRow};
use windtrain_report::{Section, Table};

/// The paper's first Table 3 row, SL_rp^L, that the calibrated scenario was fitted to.
const PAPER_RP_LEFT: f64 = 1.2127;

/// A tie-off row reproduces the paper's 1.2127 when it matches to this (the calibration's 1e-4
/// tolerance plus the exact integrator's sampling of the maximum, a few 1e-5 here).
const FITTED_TOL: f64 = 5e-4;

const PAPER: &str = "nothing: the paper's model (like this one by default) lets the two helical \
    halves of each member translate in-plane independently, and it reports SL per helix half \
    (eqs. 39-40) only.";

fn row_cells(r: &TieRow, n: usize) -> Vec<String> {
    let tensile = r.tensile_output_samples;
    let w = r.whole;
    let split = |f: fn(&WholePlanet) -> String| w.as_ref().map(f).unwrap_or_else(|| "-".into());
    vec![
        if r.tie_n_per_m > 0.0 {
            format!("{:.0e}", r.tie_n_per_m)
        } else {
            "0 (independent halves)".into()
        },
        sl_cell(r.sl.map(|v| v.rp_left), n, tensile),
        sl_cell(r.sl.map(|v| v.sp_left), n, tensile),
        sl_cell(w.map(|w| w.sl.ring_planet), n, tensile),
        sl_cell(w.map(|w| w.sl.sun_planet), n, tensile),
        sl_cell(w.map(|w| w.k_gamma), n, tensile),
        split(WholePlanet::ring_split_text),
        split(|w| split_text(&w.helix_left_share.sun_planet)),
        tensile.map(|t| t.to_string()).unwrap_or_else(|| "-".into()),
    ]
}

/// What the table says, from its numbers: the helix split at tie 0, the whole-planet sharing,
/// how far the per-half SL moves with the tie and, when the tie-off row is the paper's 1.2127
/// (the calibrated scenario), what that 1.21 is.
pub(crate) fn reading(t: &HerringboneTie) -> String {
    let free = t.rows.iter().find(|r| r.tie_n_per_m == 0.0);
    let (Some(sl), Some(w)) = (free.and_then(|r| r.sl), free.and_then(|r| r.whole)) else {
        return "The tie-off case did not run; nothing can be read from this table.".into();
    };
    let stiffest = t
        .rows
        .iter()
        // A window with pulling meshes has no SL (NaN): the reading quotes valid rows only.
        .filter(|r| r.tie_n_per_m > 0.0 && r.sl.is_some_and(|v| v.rp_left.is_finite()))
        .max_by(|a, b| a.tie_n_per_m.total_cmp(&b.tie_n_per_m));
    let whole_range = t
        .rows
        .iter()
        .filter_map(|r| r.whole.map(|w| w.k_gamma))
        .filter(|k| k.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), k| {
            (lo.min(k), hi.max(k))
        });
    let mut out = format!(
        "With independent halves SL_rp^L is {:.4} while the whole-planet sharing is {:.4} (ring) \
         / {:.4} (sun), K_gamma {:.4}: the ring-planet load of each planet splits {} between its \
         two helices at the worst instant, while the planets share their total load almost evenly.",
        sl.rp_left,
        w.sl.ring_planet,
        w.sl.sun_planet,
        w.k_gamma,
        w.ring_split_text()
    );
    if let Some(s) = stiffest.and_then(|r| r.sl.map(|v| (r.tie_n_per_m, v))) {
        out.push_str(&format!(
            " Tying the halves (up to {:.0e} N/m) moves the per-half SL_rp^L to {:.4} while \
             K_gamma stays within {:.4}..{:.4}: the per-half value is set by how the halves are \
             held together (an unmodelled tilt and bearing stiffness), not by planet-to-planet \
             sharing.",
            s.0, s.1.rp_left, whole_range.0, whole_range.1
        ));
    }
    if (sl.rp_left - PAPER_RP_LEFT).abs() < FITTED_TOL {
        out.push_str(&format!(
            " This scenario reproduces the paper's 1.21 (SL_rp^L {:.4} against {PAPER_RP_LEFT}), \
             so in this model the paper's 1.21 is a {} helix-to-helix split; planet-to-planet \
             sharing is about {:.3}. The fitted values hold only for independent helix halves.",
            sl.rp_left,
            w.ring_split_text(),
            w.k_gamma
        ));
    }
    out
}

pub(crate) fn tie_section(t: &HerringboneTie) -> Section {
    let n = t.planet_count;
    let table = Table {
        caption: format!(
            "Table 3's first row ({}) against the in-plane tie between the helical halves of \
             each member; {} integrator; SL dimensionless; helix split = the larger/smaller share \
             of a planet's mesh load carried by one helix, in %, at the worst instant of the \
             window",
            t.conditions.join(", "),
            t.integrator
        ),
        header: vec![
            "tie (N/m)".into(),
            "SL_rp^L (per half)".into(),
            "SL_sp^L (per half)".into(),
            "whole-planet SL rp".into(),
            "whole-planet SL sp".into(),
            "K_gamma".into(),
            "helix split rp (%)".into(),
            "helix split sp (%)".into(),
            "output samples with a pulling mesh".into(),
        ],
        rows: t.rows.iter().map(|r| row_cells(r, n)).collect(),
    };
    Section {
        id: "herringbone-tie".into(),
        title: "The herringbone tie: per-half SL, whole-planet SL and K_gamma".into(),
        setup: format!(
            "One rotor run under Table 3's first-row conditions; the gearbox run with \
             gearbox.herringbone_tie_n_per_m off (independent halves, as everywhere else in this \
             report) and at 1e9, 1e10 and 1e11 N/m (a solid member). SL per half is eqs. 39-40 on \
             one helix's forces; whole-planet SL is eqs. 39-40 on F^L + F^R; K_gamma (IEC \
             61400-4) is the larger whole-planet SL. {}",
            reading(t)
        ),
        figures: Vec::new(),
        tables: vec![table],
        paper_reports: PAPER.into(),
        verdicts: Vec::new(),
    }
}
