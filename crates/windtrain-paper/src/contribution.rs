//! Relative contribution rates of turbulence, tower shadow and wind shear to the time-varying
//! load-sharing coefficient, and its real-time rate of change (eq. 41).
//!
//! With `s_t(t)` the coefficient with all effects and `s_i(t)` the coefficient with effect `i`
//! removed (same seed), the paper defines
//! `r_i(t) = [s_i(t) - s_t(t)] / sum_j [s_j(t) - s_t(t)] * 100 %` and
//! `c_t(t) = [s_t(t) - s_t(V_H)] / s_t(V_H) * 100 %` against the steady-inflow run.
//!
//! The paper's `r_i` sums to 100 % at every sample but its denominator passes through zero when
//! the removals move `s` in opposite directions; it is then unbounded (and of either sign). The
//! samples where `|sum_j (s_j - s_t)| < `[`DENOMINATOR_FLOOR`] are reported as undefined (`None`),
//! never as NaN. Two robust variants, labelled as such: the absolute-difference rate
//! `|s_i - s_t| / sum_j |s_j - s_t|` (bounded in [0, 100] %, also sums to 100 %), and the
//! integrated share `sum_t |s_i - s_t| / sum_j sum_t |s_j - s_t|` (one number per factor).

use serde::{Deserialize, Serialize};

use windtrain_study::error::StudyError;

/// Below this (dimensionless, in units of sl) the paper's denominator is treated as zero: it is
/// the level of the gear integration's rounding noise on a coefficient near 1.
pub const DENOMINATOR_FLOOR: f64 = 1e-9;

/// One number per factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PerFactor {
    /// Turbulence.
    pub turbulence: f64,
    /// Tower shadow.
    pub tower_shadow: f64,
    /// Wind shear.
    pub wind_shear: f64,
}

impl PerFactor {
    /// Sum of the three.
    pub fn sum(&self) -> f64 {
        self.turbulence + self.tower_shadow + self.wind_shear
    }
}

/// Time series of `r_i(t)` under one definition, with summaries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContributionRates {
    /// Which definition: `paper-eq41` or `robust-absolute`.
    pub definition: String,
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// r_turbulence(t), % (None where undefined).
    pub turbulence_pct: Vec<Option<f64>>,
    /// r_tower_shadow(t), % (None where undefined).
    pub tower_shadow_pct: Vec<Option<f64>>,
    /// r_wind_shear(t), % (None where undefined).
    pub wind_shear_pct: Vec<Option<f64>>,
    /// Mean over the defined samples, %.
    pub mean_pct: PerFactor,
    /// Smallest value over the defined samples, %.
    pub min_pct: PerFactor,
    /// Largest value over the defined samples, %.
    pub max_pct: PerFactor,
    /// Samples where the denominator was below [`DENOMINATOR_FLOOR`].
    pub undefined_samples: usize,
}

/// The inputs: `s_t` with all effects and each effect removed, on one time column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RemovalRuns {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// s_t(t): all effects.
    pub all: Vec<f64>,
    /// s(t) without turbulence.
    pub no_turbulence: Vec<f64>,
    /// s(t) without tower shadow.
    pub no_tower_shadow: Vec<f64>,
    /// s(t) without wind shear.
    pub no_wind_shear: Vec<f64>,
}

impl RemovalRuns {
    fn check(&self) -> Result<(), StudyError> {
        let n = self.time_s.len();
        if n == 0 {
            return Err(StudyError::Data("contribution rates: no samples".into()));
        }
        for (name, v) in [
            ("all", &self.all),
            ("no_turbulence", &self.no_turbulence),
            ("no_tower_shadow", &self.no_tower_shadow),
            ("no_wind_shear", &self.no_wind_shear),
        ] {
            if v.len() != n {
                return Err(StudyError::Data(format!(
                    "contribution rates: series `{name}` has {} samples, time has {n}",
                    v.len()
                )));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(StudyError::Data(format!(
                    "contribution rates: series `{name}` is not finite"
                )));
            }
        }
        Ok(())
    }
}

fn summarise(
    definition: &str,
    time_s: &[f64],
    rates: [Vec<Option<f64>>; 3],
    undefined: usize,
) -> ContributionRates {
    let stat = |v: &[Option<f64>]| {
        let d: Vec<f64> = v.iter().flatten().copied().collect();
        if d.is_empty() {
            return (0.0, 0.0, 0.0);
        }
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let min = d.iter().copied().fold(f64::INFINITY, f64::min);
        let max = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (mean, min, max)
    };
    let [tu, ts, ws] = rates;
    let (a, b, c) = (stat(&tu), stat(&ts), stat(&ws));
    ContributionRates {
        definition: definition.to_string(),
        time_s: time_s.to_vec(),
        mean_pct: PerFactor {
            turbulence: a.0,
            tower_shadow: b.0,
            wind_shear: c.0,
        },
        min_pct: PerFactor {
            turbulence: a.1,
            tower_shadow: b.1,
            wind_shear: c.1,
        },
        max_pct: PerFactor {
            turbulence: a.2,
            tower_shadow: b.2,
            wind_shear: c.2,
        },
        turbulence_pct: tu,
        tower_shadow_pct: ts,
        wind_shear_pct: ws,
        undefined_samples: undefined,
    }
}

fn rates_with(
    runs: &RemovalRuns,
    definition: &str,
    diff: impl Fn(f64) -> f64,
) -> Result<ContributionRates, StudyError> {
    runs.check()?;
    let n = runs.time_s.len();
    let mut out = [vec![None; n], vec![None; n], vec![None; n]];
    let mut undefined = 0;
    #[allow(clippy::needless_range_loop)] // k indexes five parallel series
    for k in 0..n {
        let d = [
            diff(runs.no_turbulence[k] - runs.all[k]),
            diff(runs.no_tower_shadow[k] - runs.all[k]),
            diff(runs.no_wind_shear[k] - runs.all[k]),
        ];
        let den: f64 = d.iter().sum();
        if den.abs() < DENOMINATOR_FLOOR {
            undefined += 1;
            continue;
        }
        for f in 0..3 {
            out[f][k] = Some(d[f] / den * 100.0);
        }
    }
    Ok(summarise(definition, &runs.time_s, out, undefined))
}

/// Eq. 41 as printed: `r_i = (s_i - s_t) / sum_j (s_j - s_t) * 100 %`.
pub fn contribution_rates_paper(runs: &RemovalRuns) -> Result<ContributionRates, StudyError> {
    rates_with(runs, "paper-eq41", |d| d)
}

/// Robust variant: `r_i = |s_i - s_t| / sum_j |s_j - s_t| * 100 %`, bounded in [0, 100] %.
pub fn contribution_rates_robust(runs: &RemovalRuns) -> Result<ContributionRates, StudyError> {
    rates_with(runs, "robust-absolute", f64::abs)
}

/// Integrated share of each factor: `sum_t |s_i - s_t| / sum_j sum_t |s_j - s_t| * 100 %`.
pub fn integrated_shares(runs: &RemovalRuns) -> Result<PerFactor, StudyError> {
    runs.check()?;
    let tot = |v: &[f64]| -> f64 { v.iter().zip(&runs.all).map(|(a, b)| (a - b).abs()).sum() };
    let d = [
        tot(&runs.no_turbulence),
        tot(&runs.no_tower_shadow),
        tot(&runs.no_wind_shear),
    ];
    let den: f64 = d.iter().sum();
    if den < DENOMINATOR_FLOOR {
        return Err(StudyError::Data(
            "contribution rates: removing each effect changes nothing".into(),
        ));
    }
    Ok(PerFactor {
        turbulence: d[0] / den * 100.0,
        tower_shadow: d[1] / den * 100.0,
        wind_shear: d[2] / den * 100.0,
    })
}

/// Eq. 41's real-time rate of change `c_t = (s_t - s_ref) / s_ref * 100 %` against the steady run.
pub fn rate_of_change(all: &[f64], steady: &[f64]) -> Result<Vec<f64>, StudyError> {
    if all.len() != steady.len() {
        return Err(StudyError::Data(format!(
            "rate of change: {} samples against {} steady samples",
            all.len(),
            steady.len()
        )));
    }
    all.iter()
        .zip(steady)
        .map(|(a, s)| {
            if s.abs() < DENOMINATOR_FLOOR || !s.is_finite() || !a.is_finite() {
                Err(StudyError::Data(
                    "rate of change: the steady coefficient is zero or not finite".into(),
                ))
            } else {
                Ok((a - s) / s * 100.0)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random series (a small LCG) so the test needs no RNG crate.
    fn series(seed: u64, n: usize, amp: f64) -> Vec<f64> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                1.0 + amp * (((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5)
            })
            .collect()
    }

    fn runs() -> RemovalRuns {
        let n = 500;
        RemovalRuns {
            time_s: (0..n).map(|k| k as f64 * 0.01).collect(),
            all: series(1, n, 0.2),
            no_turbulence: series(2, n, 0.2),
            no_tower_shadow: series(3, n, 0.05),
            no_wind_shear: series(4, n, 0.05),
        }
    }

    #[test]
    fn paper_rates_sum_to_100_at_every_defined_sample() {
        let r = contribution_rates_paper(&runs()).unwrap();
        for k in 0..r.time_s.len() {
            if let (Some(a), Some(b), Some(c)) = (
                r.turbulence_pct[k],
                r.tower_shadow_pct[k],
                r.wind_shear_pct[k],
            ) {
                // Three divisions by the same denominator: rounding of a few ulps of values that
                // can be large near a small denominator, so a relative bound.
                let scale = a.abs() + b.abs() + c.abs();
                assert!((a + b + c - 100.0).abs() < 1e-12 * scale.max(100.0));
            }
        }
        assert!((r.mean_pct.sum() - 100.0).abs() < 1e-9 * r.max_pct.sum().abs().max(100.0));
    }

    #[test]
    fn robust_rates_are_bounded_and_sum_to_100() {
        let r = contribution_rates_robust(&runs()).unwrap();
        for v in r.turbulence_pct.iter().flatten() {
            assert!((0.0..=100.0).contains(v));
        }
        assert!((r.mean_pct.sum() - 100.0).abs() < 1e-9);
        let s = integrated_shares(&runs()).unwrap();
        assert!((s.sum() - 100.0).abs() < 1e-9);
    }

    #[test]
    fn a_factor_that_changes_nothing_contributes_nothing() {
        let mut r = runs();
        r.no_wind_shear = r.all.clone();
        let p = contribution_rates_robust(&r).unwrap();
        assert_eq!(p.mean_pct.wind_shear, 0.0);
        let s = integrated_shares(&r).unwrap();
        assert_eq!(s.wind_shear, 0.0);
    }

    #[test]
    fn zero_denominator_is_undefined_not_nan() {
        let mut r = runs();
        // Opposite moves of equal size at sample 0: the paper's denominator is exactly zero.
        r.all[0] = 1.0;
        r.no_turbulence[0] = 1.1;
        r.no_tower_shadow[0] = 0.9;
        r.no_wind_shear[0] = 1.0;
        let p = contribution_rates_paper(&r).unwrap();
        assert!(p.turbulence_pct[0].is_none());
        assert!(p.undefined_samples >= 1);
        assert!(p.mean_pct.turbulence.is_finite());
    }

    #[test]
    fn rate_of_change_against_steady() {
        let c = rate_of_change(&[1.1, 0.9], &[1.0, 1.0]).unwrap();
        assert!((c[0] - 10.0).abs() < 1e-12 && (c[1] + 10.0).abs() < 1e-12);
        assert!(rate_of_change(&[1.0], &[0.0]).is_err());
    }
}
