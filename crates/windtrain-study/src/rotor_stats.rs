//! The summary statistics of a rotor run (`windtrain aero`'s `summary.json`): hub torque, power
//! and thrust over every recorded sample, and the BEM solver's element counts. Plain data, so any
//! front end reports the same numbers.

use serde::Serialize;
use windtrain_aero::{AeroTimeSeries, NoValidPhiEvent};

/// How many no-valid-phi events the statistics keep.
pub const FIRST_EVENTS: usize = 20;

/// Statistics of a rotor run over all its samples (no transient removed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RotorStats {
    /// Number of rotor time steps recorded.
    pub samples: usize,
    /// Mean hub torque, N m.
    pub mean_torque_n_m: f64,
    /// Standard deviation of the hub torque (population, divided by the sample count), N m.
    pub std_torque_n_m: f64,
    /// Smallest hub torque, N m.
    pub min_torque_n_m: f64,
    /// Largest hub torque, N m.
    pub max_torque_n_m: f64,
    /// Mean aerodynamic power, W.
    pub mean_power_w: f64,
    /// Mean rotor thrust, N.
    pub mean_thrust_n: f64,
    /// Blade-element solutions that converged, summed over the run.
    pub elements_converged: u64,
    /// Blade-element solutions that took the fallback, summed over the run.
    pub elements_fallback: u64,
    /// Blade-element solutions with no valid inflow angle, summed over the run.
    pub elements_no_valid_phi: u64,
    /// The first no-valid-phi elements with time and position (at most [`FIRST_EVENTS`]).
    pub first_no_valid_phi: Vec<NoValidPhiEvent>,
}

/// Mean of `v` over `n` (the sample count, at least 1).
fn mean(v: &[f64], n: f64) -> f64 {
    v.iter().sum::<f64>() / n
}

/// Sum of a per-step count.
fn total(v: &[u32]) -> u64 {
    v.iter().map(|&x| u64::from(x)).sum()
}

impl RotorStats {
    /// The statistics of `ts` (an empty run gives zero means and infinite bounds).
    pub fn of(ts: &AeroTimeSeries) -> RotorStats {
        let n = ts.len().max(1) as f64;
        let q = &ts.hub_torque_n_m;
        let m = mean(q, n);
        RotorStats {
            samples: ts.len(),
            mean_torque_n_m: m,
            std_torque_n_m: (q.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt(),
            min_torque_n_m: q.iter().copied().fold(f64::INFINITY, f64::min),
            max_torque_n_m: q.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_power_w: mean(&ts.power_w, n),
            mean_thrust_n: mean(&ts.rotor_thrust_n, n),
            elements_converged: total(&ts.n_converged),
            elements_fallback: total(&ts.n_fallback),
            elements_no_valid_phi: total(&ts.n_no_valid_phi),
            first_no_valid_phi: ts
                .no_valid_phi_events
                .iter()
                .take(FIRST_EVENTS)
                .copied()
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_known_series() {
        // Hub torque 1..4 MN m: mean 2.5, population variance 1.25 (closed form).
        let ts = AeroTimeSeries {
            time_s: vec![0.0, 0.1, 0.2, 0.3],
            hub_torque_n_m: vec![1e6, 2e6, 3e6, 4e6],
            power_w: vec![2.0, 2.0, 4.0, 4.0],
            rotor_thrust_n: vec![1.0, 1.0, 1.0, 5.0],
            n_converged: vec![3, 3, 3, 2],
            n_fallback: vec![0, 0, 0, 1],
            n_no_valid_phi: vec![0; 4],
            ..AeroTimeSeries::default()
        };
        let s = RotorStats::of(&ts);
        assert_eq!(s.samples, 4);
        assert_eq!(s.mean_torque_n_m, 2.5e6);
        // Sums of a few exact binary values: only the square root rounds (1 ulp).
        assert!((s.std_torque_n_m - 1.25f64.sqrt() * 1e6).abs() < 1e-9);
        assert_eq!((s.min_torque_n_m, s.max_torque_n_m), (1e6, 4e6));
        assert_eq!((s.mean_power_w, s.mean_thrust_n), (3.0, 2.0));
        assert_eq!((s.elements_converged, s.elements_fallback), (11, 1));
    }
}
