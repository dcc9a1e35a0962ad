//! Load-sharing coefficients from mesh forces and their statistics over a window (eqs. 39-40).
//!
//! Eq. 39: the time-varying coefficient of planet i on one side and mesh type is
//! `sl_i(t) = N F_i(t) / sum_j F_j(t)`; eq. 40: the global coefficient `SL` is its maximum over the
//! planets, here taken over the evaluated window `t >= transient` (the paper does not say; NOTES.md).
//! The paper's Tables 3-4 also list an "amplitude" next to each SL. Its numbers sit at `SL - 1`
//! (1.2127 -> 0.212, 1.0402 -> 0.0401), so [`WindowStats::amplitude`] is `SL - 1`, the excess
//! over perfect sharing; the peak-to-peak range of `sl_i(t)` is reported separately.

use serde::{Deserialize, Serialize};

use crate::error::StudyError;

/// Eq. 39: `sl_i(t) = N F_i(t) / sum_j F_j(t)` for `forces[i][t]` of N planets.
///
/// A sample where the planets carry (almost) no total load has no load sharing: it is an error
/// rather than a NaN.
pub fn sl_from_forces(forces: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, StudyError> {
    let n = forces.len();
    if n == 0 {
        return Err(StudyError::Data(
            "load sharing needs at least one planet".into(),
        ));
    }
    let len = forces[0].len();
    if forces.iter().any(|f| f.len() != len) {
        return Err(StudyError::Data(
            "load sharing: the planets' force series differ in length".into(),
        ));
    }
    let scale = forces
        .iter()
        .flat_map(|f| f.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut sl = vec![vec![0.0; len]; n];
    for t in 0..len {
        let total: f64 = forces.iter().map(|f| f[t]).sum();
        // Below 1e-9 of the largest force the ratio is rounding noise.
        if total.abs() <= 1e-9 * scale || !total.is_finite() {
            return Err(StudyError::Data(format!(
                "load sharing undefined at sample {t}: the planets carry no net load ({total} N)"
            )));
        }
        for i in 0..n {
            sl[i][t] = n as f64 * forces[i][t] / total;
        }
    }
    Ok(sl)
}

/// Statistics of `sl_i(t)` (all planets) over the evaluated window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindowStats {
    /// Eq. 40: the global coefficient, max over planets and window samples, dimensionless.
    pub global_sl: f64,
    /// Excess over perfect sharing `SL - 1` (the paper's "amplitude", see module docs).
    pub amplitude: f64,
    /// Maximum minus minimum of `sl_i(t)` over planets and window.
    pub peak_to_peak: f64,
    /// Mean over planets and window (1 by construction of eq. 39).
    pub mean: f64,
    /// Smallest value over planets and window.
    pub min: f64,
    /// Standard deviation over planets and window.
    pub std: f64,
    /// First time of the window, s.
    pub window_start_s: f64,
    /// Last time of the window, s.
    pub window_end_s: f64,
    /// Samples per planet in the window.
    pub samples: usize,
    /// Values in the window left out because their mesh set was unloaded (sl undefined).
    pub unloaded_values: usize,
}

/// Statistics of `sl[i][t]` on `time_s` over `t >= transient_s`; non-finite values (unloaded
/// mesh sets) are left out and counted.
pub fn window_stats(
    time_s: &[f64],
    sl: &[Vec<f64>],
    transient_s: f64,
) -> Result<WindowStats, StudyError> {
    let idx: Vec<usize> = (0..time_s.len())
        .filter(|&k| time_s[k] >= transient_s)
        .collect();
    if idx.is_empty() || sl.is_empty() {
        return Err(StudyError::Data(format!(
            "no samples after the transient ({transient_s} s) to take load-sharing statistics"
        )));
    }
    let mut max = f64::NEG_INFINITY;
    let mut min = f64::INFINITY;
    let mut sum = 0.0;
    let mut sum2 = 0.0;
    let mut count = 0usize;
    let mut unloaded = 0usize;
    for series in sl {
        for &k in &idx {
            let v = *series.get(k).ok_or_else(|| {
                StudyError::Data("load sharing series shorter than its time column".into())
            })?;
            if !v.is_finite() {
                // An unloaded mesh set (the gear stage marks its sl as NaN): excluded, counted.
                unloaded += 1;
                continue;
            }
            max = max.max(v);
            min = min.min(v);
            sum += v;
            sum2 += v * v;
            count += 1;
        }
    }
    if count == 0 {
        return Err(StudyError::Data(
            "no loaded samples in the load-sharing window (every mesh set unloaded)".into(),
        ));
    }
    let mean = sum / count as f64;
    let var = (sum2 / count as f64 - mean * mean).max(0.0);
    Ok(WindowStats {
        global_sl: max,
        amplitude: max - 1.0,
        peak_to_peak: max - min,
        mean,
        min,
        std: var.sqrt(),
        window_start_s: time_s[idx[0]],
        window_end_s: time_s[idx[idx.len() - 1]],
        samples: idx.len(),
        unloaded_values: unloaded,
    })
}

/// Mean and sample standard deviation of values (spread over seeds); `std` is 0 for one value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Number of values.
    pub n: usize,
}

/// Mean, sample standard deviation, min and max of `values` (empty: all zero, n = 0).
pub fn spread(values: &[f64]) -> Spread {
    let n = values.len();
    if n == 0 {
        return Spread {
            mean: 0.0,
            std: 0.0,
            min: 0.0,
            max: 0.0,
            n: 0,
        };
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Spread {
        mean,
        std: var.sqrt(),
        min: values.iter().copied().fold(f64::INFINITY, f64::min),
        max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_forces_share_perfectly() {
        let f = vec![vec![4.5e5; 10]; 3];
        let sl = sl_from_forces(&f).unwrap();
        for s in &sl {
            for v in s {
                assert_eq!(*v, 1.0);
            }
        }
        let t: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
        let w = window_stats(&t, &sl, 0.25).unwrap();
        assert_eq!(w.global_sl, 1.0);
        assert_eq!(w.amplitude, 0.0);
        assert_eq!(w.samples, 7);
        assert!((w.window_start_s - 0.3).abs() < 1e-12);
    }

    #[test]
    fn sl_sums_to_n_and_max_is_global() {
        // One planet carrying 20 % more than the others: sl = 3 * 1.2 / 3.2 = 1.125.
        let f = vec![vec![1.2; 4], vec![1.0; 4], vec![1.0; 4]];
        let sl = sl_from_forces(&f).unwrap();
        for t in 0..4 {
            let s: f64 = sl.iter().map(|s| s[t]).sum();
            assert!((s - 3.0).abs() < 1e-14);
        }
        let w = window_stats(&[0.0, 1.0, 2.0, 3.0], &sl, 0.0).unwrap();
        assert!((w.global_sl - 1.125).abs() < 1e-14);
        assert!((w.mean - 1.0).abs() < 1e-14);
    }

    #[test]
    fn no_load_is_an_error_not_nan() {
        let f = vec![vec![1.0, 0.0], vec![-1.0, 0.0], vec![0.0, 0.0]];
        assert!(sl_from_forces(&f).is_err());
        assert!(window_stats(&[0.0], &[vec![1.0]], 5.0).is_err());
    }

    #[test]
    fn spread_of_known_values() {
        let s = spread(&[1.0, 2.0, 3.0]);
        assert_eq!(s.mean, 2.0);
        assert_eq!(s.std, 1.0);
        assert_eq!((s.min, s.max, s.n), (1.0, 3.0, 3));
    }
}
