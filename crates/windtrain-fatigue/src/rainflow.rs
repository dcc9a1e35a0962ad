//! Rainflow cycle counting after ASTM E1049-85 (reapproved 2017), section 5.4.4.
//!
//! The series is first reduced to its turning points (peaks and valleys; the first and last
//! samples are kept, a plateau counts once at its first sample). The three-point method then
//! walks the turning points with a stack: with X the most recent range and Y the one before it,
//! a range Y not larger than X is counted, as a full cycle when it does not contain the starting
//! point and as a half cycle (moving the starting point on) when it does; the ranges left on the
//! stack at the end (the residue) are counted as half cycles. Half cycles carry count 0.5.
//!
//! Ranges and means are in the unit of the series; `start` and `end` are the sample indices of
//! the two turning points that bound each range, in time order.

use serde::{Deserialize, Serialize};

use crate::FatigueError;

/// Rainflow cycles of one series, as columns (one entry per counted range).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RainflowCycles {
    /// Range (peak to valley) of each counted cycle, in the series' unit.
    pub range: Vec<f64>,
    /// Mean of the two turning points of each cycle, in the series' unit.
    pub mean: Vec<f64>,
    /// 1.0 for a full cycle, 0.5 for a half cycle.
    pub count: Vec<f64>,
    /// Sample index of the first turning point of the range.
    pub start: Vec<usize>,
    /// Sample index of the second turning point of the range.
    pub end: Vec<usize>,
}

impl RainflowCycles {
    /// Number of counted ranges (full and half cycles each count as one entry).
    pub fn len(&self) -> usize {
        self.range.len()
    }

    /// Whether no range was counted (a constant or single-sample series).
    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }

    /// Total number of cycles, sum of `count` (half cycles as 0.5).
    pub fn total_count(&self) -> f64 {
        self.count.iter().sum()
    }

    /// Largest range, in the series' unit (0 when there is none).
    pub fn max_range(&self) -> f64 {
        self.range.iter().copied().fold(0.0, f64::max)
    }

    /// Miner sum `sum_i n_i S_i^m` with S_i the ranges, in (series unit)^m.
    ///
    /// Computed as `S_max^m sum_i n_i (S_i / S_max)^m` so that large exponents do not overflow
    /// in the intermediate terms.
    pub fn damage_sum(&self, m: f64) -> f64 {
        let s_max = self.max_range();
        if s_max == 0.0 {
            return 0.0;
        }
        self.scaled_damage_sum(m, s_max) * s_max.powf(m)
    }

    /// `sum_i n_i (S_i / s_ref)^m`, dimensionless (`s_ref` > 0, in the series' unit).
    pub fn scaled_damage_sum(&self, m: f64, s_ref: f64) -> f64 {
        self.range
            .iter()
            .zip(&self.count)
            .map(|(s, n)| n * (s / s_ref).powf(m))
            .sum()
    }

    fn push(&mut self, a: (usize, f64), b: (usize, f64), count: f64) {
        self.range.push((b.1 - a.1).abs());
        self.mean.push(0.5 * (a.1 + b.1));
        self.count.push(count);
        self.start.push(a.0);
        self.end.push(b.0);
    }
}

/// Check that every sample is finite; the error names the argument and the first bad sample.
pub(crate) fn check_finite(name: &str, x: &[f64]) -> Result<(), FatigueError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(FatigueError::Data(format!(
            "{name}[{i}] = {} is not finite: every sample must be a finite number",
            x[i]
        ))),
        None => Ok(()),
    }
}

/// Indices of the turning points of `x`: the first sample, every local peak or valley (a
/// plateau at its first sample) and the last sample. A constant series gives its two ends.
pub fn turning_points(x: &[f64]) -> Vec<usize> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let mut out = vec![0];
    // Sign of the last non-zero step, and the first sample of the level reached by it.
    let mut dir = 0.0f64;
    let mut level_start = 0usize;
    for i in 1..n {
        let d = x[i] - x[i - 1];
        if d == 0.0 {
            continue;
        }
        let s = d.signum();
        if dir != 0.0 && s != dir {
            out.push(level_start);
        }
        dir = s;
        level_start = i;
    }
    if n > 1 && out.last() != Some(&(n - 1)) {
        out.push(n - 1);
    }
    out
}

/// Rainflow cycles of `series` (ASTM E1049-85 three-point method, residue as half cycles).
///
/// Errors: a sample that is not finite (the message names its index).
pub fn rainflow(series: &[f64]) -> Result<RainflowCycles, FatigueError> {
    check_finite("series", series)?;
    let mut out = RainflowCycles::default();
    // Stack of turning points (index, value); its first entry is the starting point S.
    let mut stack: Vec<(usize, f64)> = Vec::new();
    for i in turning_points(series) {
        stack.push((i, series[i]));
        while stack.len() >= 3 {
            let k = stack.len();
            let x = (stack[k - 1].1 - stack[k - 2].1).abs();
            let y = (stack[k - 2].1 - stack[k - 3].1).abs();
            if x < y {
                break;
            }
            if k == 3 {
                // Y contains the starting point: a half cycle; S moves to Y's second point.
                out.push(stack[0], stack[1], 0.5);
                stack.remove(0);
            } else {
                // A full cycle; its peak and valley leave the stack.
                out.push(stack[k - 3], stack[k - 2], 1.0);
                let last = stack[k - 1];
                stack.truncate(k - 3);
                stack.push(last);
            }
        }
    }
    // Residue: every range still on the stack is a half cycle.
    for w in stack.windows(2) {
        if w[0].1 != w[1].1 {
            out.push(w[0], w[1], 0.5);
        }
    }
    Ok(out)
}
