//! Figures 12-15: global load sharing (eq. 40) over the two stiffness grids, (K_s, K_p) and
//! (K_r, K_p), and section 3.1.1's comparison of the two.

use crate::analyses::StiffnessGrid;
use crate::verdict::{Axis, SL_NOISE, Trend, cell_stats, grid_trend, skipped_note, trend_verdict};
use windtrain_report::svg::{HeatMap, heat_map};
use windtrain_report::{Agreement, Section, Verdict};

/// The support whose stiffness the grid's x axis sweeps (the y axis is always K_p).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Support {
    /// K_s: figs 12-13.
    Sun,
    /// K_r: figs 14-15.
    Ring,
}

/// The SL map of a grid a claim is about.
#[derive(Debug, Clone, Copy)]
enum Map {
    /// SL_rp^L.
    RpLeft,
    /// SL_sp^L.
    SpLeft,
}

impl Map {
    fn of(self, g: &StiffnessGrid) -> &[Vec<f64>] {
        match self {
            Map::RpLeft => &g.sl_rp_left,
            Map::SpLeft => &g.sl_sp_left,
        }
    }
}

/// A claimed trend of one map along one axis.
struct TrendClaim {
    claim: &'static str,
    map: Map,
    axis: Axis,
    trend: Trend,
}

impl TrendClaim {
    fn verdict(&self, g: &StiffnessGrid, x_name: &str) -> Verdict {
        let what = match self.axis {
            Axis::X => x_name,
            Axis::Y => "K_p",
        };
        trend_verdict(self.claim, self.map.of(g), self.axis, self.trend, what)
    }
}

const FIG12_KS: TrendClaim = TrendClaim {
    claim: "Fig. 12: SL_rp^L decreases as K_s increases.",
    map: Map::RpLeft,
    axis: Axis::X,
    trend: Trend::Falls,
};
const FIG12_KP: TrendClaim = TrendClaim {
    claim: "Fig. 12: SL_rp^L increases as K_p increases.",
    map: Map::RpLeft,
    axis: Axis::Y,
    trend: Trend::Rises,
};
const FIG13_KP: TrendClaim = TrendClaim {
    claim: "Fig. 13: SL_sp^L declines slightly as K_p increases.",
    map: Map::SpLeft,
    axis: Axis::Y,
    trend: Trend::Falls,
};
const RING_TRENDS: [TrendClaim; 4] = [
    TrendClaim {
        claim: "Fig. 14: SL_rp^L decreases as K_r increases.",
        map: Map::RpLeft,
        axis: Axis::X,
        trend: Trend::Falls,
    },
    TrendClaim {
        claim: "Fig. 14: SL_rp^L increases as K_p increases.",
        map: Map::RpLeft,
        axis: Axis::Y,
        trend: Trend::Rises,
    },
    TrendClaim {
        claim: "Fig. 15: SL_sp^L shows the opposite trend to Fig. 14: it increases with K_r.",
        map: Map::SpLeft,
        axis: Axis::X,
        trend: Trend::Rises,
    },
    TrendClaim {
        claim: "Fig. 15: SL_sp^L decreases as K_p increases (opposite to Fig. 14).",
        map: Map::SpLeft,
        axis: Axis::Y,
        trend: Trend::Falls,
    },
];

const FIG13_KS_OVER_KP: &str = "Fig. 13: SL_sp^L changes clearly with K_s, only slightly with K_p.";
const FIG12B: &str = "Fig. 12b: SL_rp^R is smaller than SL_rp^L.";
const SECTION_311: &str = "Section 3.1.1: K_s strongly affects both SL_rp and SL_sp, while K_r \
    mainly affects SL_rp (so stiffening the ring support is the best adjustment).";

const PAPER_SUN: &str = "SL_rp^L decreases with K_s and increases with K_p, minimum near (1e6, \
    1e8); SL_rp^R follows the same trend but is smaller; SL_sp changes clearly with K_s and \
    declines slightly with K_p.";
const PAPER_RING: &str = "SL_rp^L and SL_rp^R decrease as K_r increases and increase with K_p; \
    SL_sp shows the opposite trends; K_r mainly affects SL_rp, so stiffening the ring support is \
    the paper's recommended adjustment.";

/// Fig. 13: the change of SL_sp^L along K_s against its change along K_p.
fn fig13_ks_over_kp(g: &StiffnessGrid) -> Verdict {
    let (x, y) = (
        grid_trend(&g.sl_sp_left, Axis::X),
        grid_trend(&g.sl_sp_left, Axis::Y),
    );
    let (dx, dy) = (x.mean, y.mean);
    let agreement = if x.lines == 0 || y.lines == 0 || dx.abs().max(dy.abs()) < SL_NOISE {
        Agreement::Undecided
    } else if dx.abs() > 2.0 * dy.abs() {
        Agreement::Reproduced
    } else if dx.abs() > dy.abs() {
        Agreement::Partly
    } else {
        Agreement::NotReproduced
    };
    Verdict {
        claim: FIG13_KS_OVER_KP.into(),
        agreement,
        evidence: format!(
            "mean change of SL_sp^L from the lowest to the highest K_s {dx:+.3e}, from the \
             lowest to the highest K_p {dy:+.3e} (reproduced if the K_s change is more than \
             twice the K_p change).{}",
            skipped_note(x.failed_cells)
        ),
    }
}

/// Fig. 12b: the grid means of SL_rp^R and SL_rp^L (over the same computed cases: a case fails
/// as a whole).
fn fig12b(g: &StiffnessGrid) -> Verdict {
    let (l, r) = (cell_stats(&g.sl_rp_left), cell_stats(&g.sl_rp_right));
    let (ml, mr) = (l.mean, r.mean);
    let agreement = if l.cells == 0 || r.cells == 0 || (ml - mr).abs() < SL_NOISE {
        Agreement::Undecided
    } else if mr < ml {
        Agreement::Reproduced
    } else {
        Agreement::NotReproduced
    };
    Verdict {
        claim: FIG12B.into(),
        agreement,
        evidence: format!(
            "grid means: SL_rp^L {ml:.6}, SL_rp^R {mr:.6}.{}",
            skipped_note(l.failed.max(r.failed))
        ),
    }
}

/// Section 3.1.1: which SL each support stiffness moves, from the max - min over both grids.
pub(crate) fn section_311_verdict(sun: &StiffnessGrid, ring: &StiffnessGrid) -> Verdict {
    let (sp_s, sp_r) = (cell_stats(&sun.sl_sp_left), cell_stats(&ring.sl_sp_left));
    let (rp_s, rp_r) = (cell_stats(&sun.sl_rp_left), cell_stats(&ring.sl_rp_left));
    let (sp_ks, sp_kr, rp_ks, rp_kr) = (sp_s.range, sp_r.range, rp_s.range, rp_r.range);
    let agreement = if [sp_s, sp_r, rp_s, rp_r].iter().any(|s| s.cells == 0) {
        Agreement::Undecided
    } else if sp_ks > sp_kr && rp_kr > sp_kr {
        Agreement::Reproduced
    } else if sp_ks > sp_kr || rp_kr > sp_kr {
        Agreement::Partly
    } else {
        Agreement::NotReproduced
    };
    Verdict {
        claim: SECTION_311.into(),
        agreement,
        evidence: format!(
            "max-min of SL_sp^L over the (K_s, K_p) grid {sp_ks:.3e}, over the (K_r, K_p) grid \
             {sp_kr:.3e}; of SL_rp^L {rp_ks:.3e} and {rp_kr:.3e}.{}",
            skipped_note(sp_s.failed + sp_r.failed)
        ),
    }
}

/// The section of one grid: four heat maps and the verdicts on the paper's trends.
pub(crate) fn grid_section(g: &StiffnessGrid, support: Support) -> Section {
    let (xname, figs_no, id, paper) = match support {
        Support::Sun => ("K_s", [12, 13], "fig12-13", PAPER_SUN),
        Support::Ring => ("K_r", [14, 15], "fig14-15", PAPER_RING),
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
    let verdicts = match support {
        Support::Sun => vec![
            FIG12_KS.verdict(g, xname),
            FIG12_KP.verdict(g, xname),
            fig13_ks_over_kp(g),
            FIG13_KP.verdict(g, xname),
            fig12b(g),
        ],
        Support::Ring => RING_TRENDS.iter().map(|c| c.verdict(g, xname)).collect(),
    };
    let mut failed = String::new();
    if !g.failed.is_empty() {
        failed = format!(
            " {} case(s) failed; they are marked \"failed\" in the maps and left out of every \
             mean, range and trend below: {}",
            g.failed.len(),
            g.failed.join("; ")
        );
    }
    Section {
        id: id.into(),
        title: format!(
            "Figures {}-{}: global load sharing over ({xname}, K_p)",
            figs_no[0], figs_no[1]
        ),
        setup: format!(
            "{} x {} log-spaced grid, {:.0e}..{:.0e} N/m, wind shear + tower shadow, no \
             turbulence; one hub-torque history for all cases; each case {} s with the first {} \
             s discarded; SL = max of sl_i(t) over planets and window.{failed}",
            g.x_n_per_m.len(),
            g.y_n_per_m.len(),
            g.x_n_per_m.first().copied().unwrap_or(0.0),
            g.x_n_per_m.last().copied().unwrap_or(0.0),
            g.case_duration_s,
            g.case_transient_s
        ),
        figures: figs,
        tables: vec![],
        paper_reports: paper.into(),
        verdicts,
    }
}
