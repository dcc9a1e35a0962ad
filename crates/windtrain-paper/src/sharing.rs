//! Planet-to-planet sharing beside the per-half SL of eqs. 39-40, and the checks that keep an
//! impossible SL out of the report's tables.
//!
//! The paper's SL (eqs. 39-40) is taken per helix half: `sl_i^L = N F_i^L / sum_j F_j^L`. A
//! herringbone planet whose two helices split the load unevenly in time shows a per-half SL above
//! 1 even when every planet carries the same total: that is the face-load split between the
//! helices, not load sharing between planets. [`WholePlanet`] holds the other view from the same
//! run: eqs. 39-40 on `F_i^L + F_i^R`, K_gamma in the IEC 61400-4 sense (the larger of the two
//! whole-planet SL, the factor a designer compares with 1.10 for three planets), and the helix
//! split (the left-helix share `F^L / (F^L + F^R)`, extremes over planets and window).
//!
//! A sharing factor lies in `[1, N]` when every mesh pushes (`sl_i = N F_i / sum F_j <= N` for
//! `F_j >= 0`): an SL above N needs a pulling (tensile) contact and is not a result.
//! [`sl_cell`] is the one place a table turns an SL into text, so it can say so.

use serde::{Deserialize, Serialize};
use windtrain_gear::loadsharing::Range;
use windtrain_study::loadsharing::{PerMesh, PlanetSharing};
use windtrain_study::pipeline::GearSeries;

/// Smallest and largest value of a share over the planets and the window, dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShareRange {
    /// Smallest value over planets and window.
    pub min: f64,
    /// Largest value over planets and window.
    pub max: f64,
}

/// Whole-planet sharing of one run, beside its per-half SL.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WholePlanet {
    /// Whole-planet global SL (eqs. 39-40 on `F_i^L + F_i^R`) per mesh type, dimensionless.
    pub sl: PerMesh<f64>,
    /// K_gamma (IEC 61400-4): the larger of the two whole-planet SL, dimensionless.
    pub k_gamma: f64,
    /// Left-helix share `F^L / (F^L + F^R)` per mesh type (0.5 = even), dimensionless.
    pub helix_left_share: PerMesh<ShareRange>,
}

impl WholePlanet {
    /// The whole-planet view of the gear stage's [`PlanetSharing`].
    pub fn of(p: &PlanetSharing) -> WholePlanet {
        let range = |v: &[Range]| ShareRange {
            min: v.iter().map(|r| r.min).fold(f64::INFINITY, f64::min),
            max: v.iter().map(|r| r.max).fold(f64::NEG_INFINITY, f64::max),
        };
        WholePlanet {
            sl: p.whole_planet.map(|w| w.global_sl),
            k_gamma: p.k_gamma,
            helix_left_share: PerMesh {
                sun_planet: range(&p.helix_left_share.sun_planet),
                ring_planet: range(&p.helix_left_share.ring_planet),
            },
        }
    }

    /// The ring-planet helix split as text, e.g. `61/39` (the larger helix share first, in %).
    pub fn ring_split_text(&self) -> String {
        split_text(&self.helix_left_share.ring_planet)
    }
}

/// A helix split as `larger/smaller` in % of the planet's mesh load (`50/50` = even).
pub fn split_text(r: &ShareRange) -> String {
    if !(r.min.is_finite() && r.max.is_finite()) {
        return "-".into();
    }
    if r.min < 0.0 || r.max > 1.0 {
        // One helix pulls: a share outside [0, 1] is no split.
        return "n/a (a helix pulls)".into();
    }
    // The larger excursion from an even split, whichever helix carries it.
    let big = r.max.max(1.0 - r.min);
    format!("{:.0}/{:.0}", big * 100.0, (1.0 - big) * 100.0)
}

/// Whether `sl` cannot be a sharing factor of `planets` planets (above N, beyond rounding).
pub fn impossible(sl: f64, planets: usize) -> bool {
    sl.is_finite() && sl > planets as f64 * (1.0 + 1e-12)
}

/// Output samples of the window `t >= from_s` in which at least one mesh force of `g` pulls
/// (F < 0): a lower bound of the per-step count (the recorder keeps the output rate only).
pub fn tensile_output_samples(g: &GearSeries, from_s: f64) -> usize {
    let sets = [
        &g.sun_planet_force_n.left,
        &g.sun_planet_force_n.right,
        &g.ring_planet_force_n.left,
        &g.ring_planet_force_n.right,
    ];
    (0..g.time_s.len())
        .filter(|&k| g.time_s[k] >= from_s)
        .filter(|&k| {
            sets.iter()
                .any(|set| set.iter().any(|p| p.get(k).is_some_and(|f| *f < 0.0)))
        })
        .count()
}

/// The text of one SL in a report table: `failed` (no value), `invalid (N tensile samples)` when
/// the run had pulling contacts, the value flagged `impossible` above the planet count, else the
/// value to 4 decimals. Every SL cell of the report goes through here.
pub fn sl_cell(v: Option<f64>, planets: usize, tensile_samples: Option<usize>) -> String {
    let Some(x) = v else {
        return "failed".into();
    };
    if let Some(n) = tensile_samples.filter(|n| *n > 0) {
        return format!("invalid ({n} tensile samples)");
    }
    if !x.is_finite() {
        return "undefined".into();
    }
    if impossible(x, planets) {
        return format!("{x:.4} impossible (> N = {planets})");
    }
    format!("{x:.4}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_sl_above_the_planet_count_is_flagged() {
        // sl_i = N F_i / sum F_j <= N for pushing meshes: 18.52 for 3 planets is impossible.
        assert_eq!(
            sl_cell(Some(18.52), 3, None),
            "18.5200 impossible (> N = 3)"
        );
        assert_eq!(sl_cell(Some(3.0), 3, None), "3.0000");
        assert_eq!(sl_cell(Some(1.2127), 3, None), "1.2127");
        assert_eq!(sl_cell(None, 3, None), "failed");
        assert_eq!(
            sl_cell(Some(1.2), 3, Some(12)),
            "invalid (12 tensile samples)"
        );
        assert_eq!(sl_cell(Some(1.2), 3, Some(0)), "1.2000");
        assert!(impossible(4.02, 3) && !impossible(2.99, 3) && !impossible(f64::NAN, 3));
    }

    #[test]
    fn the_helix_split_names_the_larger_share_first() {
        let r = ShareRange {
            min: 0.3936,
            max: 0.6065,
        };
        assert_eq!(split_text(&r), "61/39");
        // A split carried by the right helix reads the same way.
        let r = ShareRange {
            min: 0.30,
            max: 0.55,
        };
        assert_eq!(split_text(&r), "70/30");
        assert_eq!(split_text(&ShareRange { min: 0.5, max: 0.5 }), "50/50");
        // The calibrated scenario with a 1e11 N/m tie: shares -0.52..1.52, pulling contacts.
        let r = ShareRange {
            min: -0.52,
            max: 1.52,
        };
        assert_eq!(split_text(&r), "n/a (a helix pulls)");
    }
}
