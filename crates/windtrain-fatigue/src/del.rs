//! Damage-equivalent loads (DEL) from rainflow cycles, per series and over a lifetime.
//!
//! With a Wohler (S-N) curve of slope m, N(S) = K S^-m, Miner's rule gives the damage of a
//! rainflow spectrum as D = sum_i n_i S_i^m / K. The damage-equivalent load is the constant range
//! that does the same damage in N_eq cycles:
//!
//!   DEL = (sum_i n_i S_i^m / N_eq)^(1/m).
//!
//! N_eq is either a fixed reference count (e.g. 1e7) or a frequency times the duration, the
//! "1 Hz equivalent load" of MLife and pCrunch (N_eq = duration_s * 1 Hz). Over a lifetime made
//! of cases k (wind bins x seeds), each repeated w_k times,
//!
//!   DEL_life = (sum_k w_k sum_i n_ik S_ik^m / N_ref)^(1/m),   w_k = 3600 hours_k / duration_k,
//!
//! where hours_k are the lifetime hours case k stands for (from the campaign's wind climate); with the
//! frequency reference, N_ref = f * 3600 * sum_k hours_k. No mean-stress (Goodman) correction, no
//! S-N knee, no range binning: the counted ranges are used as they are.

use serde::{Deserialize, Serialize};
use windtrain_core::validate::{in_range, positive};
use windtrain_core::{ConfigError, Validate};

use super::rainflow::RainflowCycles;
use crate::FatigueError;

/// The Wohler exponents reported by default (steel welds 3-5, composites 8-10), dimensionless.
pub const DEFAULT_WOHLER_EXPONENTS: [f64; 5] = [3.0, 4.0, 5.0, 8.0, 10.0];

/// What number of cycles N_eq a DEL is referred to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum EquivalentCycles {
    /// A fixed count N_ref, whatever the duration.
    Count {
        /// N_ref, cycles.
        n_ref: f64,
    },
    /// N_eq = frequency_hz * duration_s (1 Hz: MLife's and pCrunch's short-term DEL).
    Frequency {
        /// Equivalent load frequency, Hz.
        frequency_hz: f64,
    },
}

impl Default for EquivalentCycles {
    fn default() -> Self {
        EquivalentCycles::Frequency { frequency_hz: 1.0 }
    }
}

impl EquivalentCycles {
    /// N_eq for a record of `duration_s` seconds, cycles.
    pub fn n_eq(&self, duration_s: f64) -> f64 {
        match *self {
            EquivalentCycles::Count { n_ref } => n_ref,
            EquivalentCycles::Frequency { frequency_hz } => frequency_hz * duration_s,
        }
    }
}

impl Validate for EquivalentCycles {
    fn validate(&self) -> Result<(), ConfigError> {
        match *self {
            EquivalentCycles::Count { n_ref } => in_range("n_ref", n_ref, 1.0, 1e15, "cycles"),
            EquivalentCycles::Frequency { frequency_hz } => {
                in_range("frequency_hz", frequency_hz, 1e-6, 1e6, "Hz")
            }
        }
    }
}

/// Settings of a DEL computation: the exponents and the reference cycle count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DelConfig {
    /// Wohler exponents m, each in [1, 30] (default 3, 4, 5, 8, 10).
    pub wohler_exponents: Vec<f64>,
    /// Reference number of cycles (default: 1 Hz equivalent).
    pub equivalent: EquivalentCycles,
}

impl Default for DelConfig {
    fn default() -> Self {
        DelConfig {
            wohler_exponents: DEFAULT_WOHLER_EXPONENTS.to_vec(),
            equivalent: EquivalentCycles::default(),
        }
    }
}

impl Validate for DelConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        if self.wohler_exponents.is_empty() {
            return Err(ConfigError::out_of_range(
                "wohler_exponents",
                "[]",
                "at least one exponent",
            ));
        }
        for (i, m) in self.wohler_exponents.iter().enumerate() {
            in_range(&format!("wohler_exponents[{i}]"), *m, 1.0, 30.0, "")?;
        }
        self.equivalent
            .validate()
            .map_err(|e| e.prefixed("equivalent"))
    }
}

/// One damage-equivalent load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamageEquivalentLoad {
    /// Wohler exponent m, dimensionless.
    pub wohler_exponent: f64,
    /// DEL, in the unit of the series (a range, peak to valley).
    pub del: f64,
    /// The N_eq it is referred to, cycles.
    pub n_eq: f64,
}

/// DEL of counted cycles for exponent `m` over `n_eq` cycles, in the series' unit.
pub fn del_from_cycles(cycles: &RainflowCycles, m: f64, n_eq: f64) -> f64 {
    // (S_max^m s / N)^(1/m) = S_max (s / N)^(1/m): no overflow for large m.
    let s_max = cycles.max_range();
    if s_max == 0.0 {
        return 0.0;
    }
    s_max * (cycles.scaled_damage_sum(m, s_max) / n_eq).powf(1.0 / m)
}

/// DELs of one series of `duration_s` seconds for every exponent of `config`.
///
/// Errors: invalid `config` (field named), `duration_s` not positive, non-finite samples.
pub fn damage_equivalent_loads(
    series: &[f64],
    duration_s: f64,
    config: &DelConfig,
) -> Result<Vec<DamageEquivalentLoad>, FatigueError> {
    config.validate()?;
    positive("duration_s", duration_s, "s")?;
    let cycles = super::rainflow::rainflow(series)?;
    let n_eq = config.equivalent.n_eq(duration_s);
    Ok(config
        .wohler_exponents
        .iter()
        .map(|&m| DamageEquivalentLoad {
            wohler_exponent: m,
            del: del_from_cycles(&cycles, m, n_eq),
            n_eq,
        })
        .collect())
}

/// One simulated case of a lifetime: its cycles, its length and the lifetime hours it stands for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LifetimeCase {
    /// Rainflow cycles of the case's series.
    pub cycles: RainflowCycles,
    /// Simulated duration of the case (the counted part), s.
    pub duration_s: f64,
    /// Lifetime hours the case represents (bin hours / seeds in the bin), h.
    pub hours: f64,
}

impl LifetimeCase {
    /// How often the case repeats over the lifetime, w = 3600 hours / duration_s.
    pub fn repetitions(&self) -> f64 {
        3600.0 * self.hours / self.duration_s
    }
}

/// Lifetime-weighted DELs over `cases` for every exponent of `config`.
///
/// With [`EquivalentCycles::Frequency`], N_ref = f * 3600 * sum_k hours_k (the lifetime at f).
/// Errors: invalid `config`, no case, a case with non-positive duration or negative hours, or
/// zero total hours.
pub fn lifetime_del(
    cases: &[LifetimeCase],
    config: &DelConfig,
) -> Result<Vec<DamageEquivalentLoad>, FatigueError> {
    config.validate()?;
    if cases.is_empty() {
        return Err(FatigueError::Data(
            "lifetime DEL: no case given (at least one is needed)".into(),
        ));
    }
    for (k, c) in cases.iter().enumerate() {
        positive(&format!("cases[{k}].duration_s"), c.duration_s, "s")?;
        windtrain_core::validate::non_negative(&format!("cases[{k}].hours"), c.hours, "h")?;
    }
    let total_hours: f64 = cases.iter().map(|c| c.hours).sum();
    if total_hours <= 0.0 {
        return Err(FatigueError::Data(
            "lifetime DEL: the cases' hours sum to 0 h; at least one must be positive".into(),
        ));
    }
    let n_ref = config.equivalent.n_eq(3600.0 * total_hours);
    let s_max = cases
        .iter()
        .map(|c| c.cycles.max_range())
        .fold(0.0, f64::max);
    Ok(config
        .wohler_exponents
        .iter()
        .map(|&m| {
            let del = if s_max == 0.0 {
                0.0
            } else {
                let s: f64 = cases
                    .iter()
                    .map(|c| c.repetitions() * c.cycles.scaled_damage_sum(m, s_max))
                    .sum();
                s_max * (s / n_ref).powf(1.0 / m)
            };
            DamageEquivalentLoad {
                wohler_exponent: m,
                del,
                n_eq: n_ref,
            }
        })
        .collect())
}
