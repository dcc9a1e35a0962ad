//! Load duration distribution (LDD) of the carrier torque, the ISO 6336-6 equivalent torque and
//! the planet load-sharing factor K_gamma per torque bin (IEC 61400-4 / ISO 6336-6 forms).
//!
//! The LDD tells how long, and over how many carrier (low-speed-shaft) revolutions, the torque
//! stays in each load bin. Samples are trapezoid-weighted: the interval [t_i, t_i+1] gives half
//! its time dt/2 (and half its revolutions, omega dt / 4 pi at each end) to the bin of each end
//! sample, so the totals equal the trapezoidal integrals of 1 and omega / 2 pi over the record.
//! The cumulative columns hold the time and revolutions at or above each bin's lower edge, the
//! usual way the LDD is drawn.
//!
//! The ISO 6336-6 equivalent torque of an LDD with revolutions n_i at torque T_i (Miner's rule on
//! an S-N curve of torque exponent p, no endurance limit):
//!
//!   T_eq = (sum_i n_i T_i^p / sum_i n_i)^(1/p),
//!
//! with T_i the bin centres and only positive-torque bins (the driving flank). The exponents on
//! torque are [`CONTACT_TORQUE_EXPONENT`] and [`BENDING_TORQUE_EXPONENT`]; see docs/model.md.
//!
//! K_gamma at one sample is the largest whole-planet load over the mean planet load,
//! max_j F_j / mean_j F_j (1 when the planets share equally); per torque bin the mean and the
//! maximum of that ratio, and the same ratio of the planets' bin-mean loads, are reported next to
//! the design value of [`standard_k_gamma`].

use serde::{Deserialize, Serialize};

use super::rainflow::check_finite;
use crate::FatigueError;

/// ISO 6336-6 exponent p on torque for pitting (contact stress) of case-hardened or
/// through-hardened steel below the endurance knee: ISO 6336-2's life factor falls from 1.6 at
/// 1e5 to 1.0 at 5e7 cycles, so sigma_H^13.22 N = const, and sigma_H ~ sqrt(T) gives
/// p = ln(500) / (2 ln 1.6) = 6.61.
pub const CONTACT_TORQUE_EXPONENT: f64 = 6.61;

/// ISO 6336-6 exponent p on torque for tooth-root bending of case-hardened steel below the knee:
/// ISO 6336-3's life factor falls from 2.5 at 1e3 to 1.0 at 3e6 cycles and sigma_F ~ T, so
/// p = ln(3000) / ln 2.5 = 8.74.
pub const BENDING_TORQUE_EXPONENT: f64 = 8.74;

/// The IEC 61400-4 design mesh load factor K_gamma for `n_planets` planets (3 to 7), as tabulated
/// in the gfsReboucas/Drivetrain ISO 6336 code (which cites IEC 61400-4:2012): 1.10, 1.25, 1.35,
/// 1.44, 1.47. `None` outside 3..=7 (the table has no entry).
pub fn standard_k_gamma(n_planets: usize) -> Option<f64> {
    match n_planets {
        3 => Some(1.10),
        4 => Some(1.25),
        5 => Some(1.35),
        6 => Some(1.44),
        7 => Some(1.47),
        _ => None,
    }
}

/// Torque bins: explicit edges, or a count spread evenly over the data's range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TorqueBins {
    /// Strictly increasing bin edges, N m (n + 1 edges for n bins).
    Edges {
        /// The edges, N m.
        edges_n_m: Vec<f64>,
    },
    /// `n_bins` equal bins from the smallest to the largest sample (a constant series gets one
    /// bin centred on its value).
    Count {
        /// Number of bins, 1 to 100000.
        n_bins: usize,
    },
}

impl Default for TorqueBins {
    fn default() -> Self {
        TorqueBins::Count { n_bins: 20 }
    }
}

impl TorqueBins {
    /// The edges for data `x` (finite), N m.
    fn edges(&self, x: &[f64]) -> Result<Vec<f64>, FatigueError> {
        match self {
            TorqueBins::Edges { edges_n_m } => {
                if edges_n_m.len() < 2 {
                    return Err(windtrain_core::ConfigError::out_of_range(
                        "edges_n_m",
                        format!("{} edges", edges_n_m.len()),
                        "at least 2 edges",
                    )
                    .into());
                }
                check_finite("edges_n_m", edges_n_m)?;
                if let Some(i) = edges_n_m.windows(2).position(|w| w[1] <= w[0]) {
                    return Err(windtrain_core::ConfigError::out_of_range(
                        &format!("edges_n_m[{}]", i + 1),
                        edges_n_m[i + 1],
                        &format!("greater than edges_n_m[{i}] = {}", edges_n_m[i]),
                    )
                    .into());
                }
                Ok(edges_n_m.clone())
            }
            TorqueBins::Count { n_bins } => {
                windtrain_core::validate::in_range_usize("n_bins", *n_bins, 1, 100_000)?;
                let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
                    // A constant series (or none): one bin centred on the value, 1 % of it (at
                    // least 1 N m) wide, so that its level is the value itself.
                    let v = if lo.is_finite() { lo } else { 0.0 };
                    let half = (0.005 * v.abs()).max(0.5);
                    return Ok(vec![v - half, v + half]);
                }
                let w = (hi - lo) / *n_bins as f64;
                let mut e: Vec<f64> = (0..=*n_bins).map(|k| lo + w * k as f64).collect();
                e[*n_bins] = hi;
                Ok(e)
            }
        }
    }
}

/// Where a value falls among `edges`: `Err(false)` below, `Err(true)` above, `Ok(bin)` inside
/// (the last bin includes its upper edge).
fn bin_of(edges: &[f64], x: f64) -> Result<usize, bool> {
    let n = edges.len() - 1;
    if x < edges[0] {
        Err(false)
    } else if x > edges[n] {
        Err(true)
    } else if x == edges[n] {
        Ok(n - 1)
    } else {
        Ok(edges.partition_point(|e| *e <= x) - 1)
    }
}

/// Rotational speed of the carrier for the revolution count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed<'a> {
    /// A constant speed, rad/s.
    Constant(f64),
    /// One speed per torque sample, rad/s.
    Series(&'a [f64]),
}

/// One bin of a load duration distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadBin {
    /// Lower edge, N m.
    pub lower_n_m: f64,
    /// Upper edge, N m.
    pub upper_n_m: f64,
    /// Bin centre, the level used by the equivalent torque, N m.
    pub level_n_m: f64,
    /// Time in the bin, s.
    pub time_s: f64,
    /// Carrier revolutions in the bin (signed speed integrated), rev.
    pub revolutions: f64,
    /// Time at or above the lower edge (this bin, the bins above and the overflow), s.
    pub cumulative_time_s: f64,
    /// Revolutions at or above the lower edge, rev.
    pub cumulative_revolutions: f64,
}

/// Load duration distribution of a torque record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoadDuration {
    /// The bins, lowest torque first.
    pub bins: Vec<LoadBin>,
    /// Time below the lowest edge, s.
    pub time_below_s: f64,
    /// Time above the highest edge, s.
    pub time_above_s: f64,
    /// Revolutions below the lowest edge, rev.
    pub revolutions_below: f64,
    /// Revolutions above the highest edge, rev.
    pub revolutions_above: f64,
    /// Total time, t_last - t_first, s.
    pub total_time_s: f64,
    /// Total revolutions, trapezoidal integral of omega / 2 pi, rev.
    pub total_revolutions: f64,
}

impl LoadDuration {
    /// The same bins with every time and revolution count zero: the start of a weighted sum.
    pub fn zeroed(&self) -> LoadDuration {
        let mut z = self.clone();
        for b in &mut z.bins {
            b.time_s = 0.0;
            b.revolutions = 0.0;
            b.cumulative_time_s = 0.0;
            b.cumulative_revolutions = 0.0;
        }
        z.time_below_s = 0.0;
        z.time_above_s = 0.0;
        z.revolutions_below = 0.0;
        z.revolutions_above = 0.0;
        z.total_time_s = 0.0;
        z.total_revolutions = 0.0;
        z
    }

    /// Add `w` times `other`'s times and revolutions (same bins) to this one.
    pub fn add_scaled(&mut self, other: &LoadDuration, w: f64) {
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            a.time_s += w * b.time_s;
            a.revolutions += w * b.revolutions;
            a.cumulative_time_s += w * b.cumulative_time_s;
            a.cumulative_revolutions += w * b.cumulative_revolutions;
        }
        self.time_below_s += w * other.time_below_s;
        self.time_above_s += w * other.time_above_s;
        self.revolutions_below += w * other.revolutions_below;
        self.revolutions_above += w * other.revolutions_above;
        self.total_time_s += w * other.total_time_s;
        self.total_revolutions += w * other.total_revolutions;
    }

    /// ISO 6336-6 equivalent torque for torque exponent `p`, N m: revolutions-weighted over the
    /// bins with a positive level and positive revolutions; `None` when there is none.
    pub fn equivalent_torque(&self, p: f64) -> Option<f64> {
        let used: Vec<&LoadBin> = self
            .bins
            .iter()
            .filter(|b| b.level_n_m > 0.0 && b.revolutions > 0.0)
            .collect();
        let t_max = used.iter().map(|b| b.level_n_m).fold(0.0, f64::max);
        let n: f64 = used.iter().map(|b| b.revolutions).sum();
        if used.is_empty() || n <= 0.0 {
            return None;
        }
        let s: f64 = used
            .iter()
            .map(|b| b.revolutions * (b.level_n_m / t_max).powf(p))
            .sum();
        Some(t_max * (s / n).powf(1.0 / p))
    }
}

/// Check a time axis: as long as the data, finite, strictly increasing.
fn check_time(time_s: &[f64], n: usize, what: &str) -> Result<(), FatigueError> {
    if time_s.len() != n {
        return Err(FatigueError::Data(format!(
            "time_s has {} samples but {what} has {n}: they must be equally long",
            time_s.len()
        )));
    }
    if n < 2 {
        return Err(FatigueError::Data(format!(
            "{what} has {n} samples: at least 2 are needed"
        )));
    }
    check_finite("time_s", time_s)?;
    if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(FatigueError::Data(format!(
            "time_s[{}] = {} is not after time_s[{i}] = {}: time must increase strictly",
            i + 1,
            time_s[i + 1],
            time_s[i]
        )));
    }
    Ok(())
}

/// Trapezoid weights of each sample: (time share in s, revolution share in rev).
fn sample_weights(time_s: &[f64], speed: Speed<'_>) -> Result<Vec<(f64, f64)>, FatigueError> {
    let n = time_s.len();
    let omega: Vec<f64> = match speed {
        Speed::Constant(w) => {
            if !w.is_finite() {
                return Err(windtrain_core::ConfigError::out_of_range(
                    "speed_rad_s",
                    w,
                    "a finite speed",
                )
                .into());
            }
            vec![w; n]
        }
        Speed::Series(w) => {
            if w.len() != n {
                return Err(FatigueError::Data(format!(
                    "speed_rad_s has {} samples but time_s has {n}: they must be equally long",
                    w.len()
                )));
            }
            check_finite("speed_rad_s", w)?;
            w.to_vec()
        }
    };
    let tau = std::f64::consts::TAU;
    let mut out = vec![(0.0, 0.0); n];
    for i in 0..n - 1 {
        let half = 0.5 * (time_s[i + 1] - time_s[i]);
        out[i].0 += half;
        out[i + 1].0 += half;
        out[i].1 += half * omega[i] / tau;
        out[i + 1].1 += half * omega[i + 1] / tau;
    }
    Ok(out)
}

/// Load duration distribution of `torque_n_m` sampled at `time_s`, with carrier `speed`.
///
/// Errors: lengths that differ, fewer than 2 samples, non-finite samples, time not increasing,
/// bad bins (field named).
pub fn load_duration(
    time_s: &[f64],
    torque_n_m: &[f64],
    speed: Speed<'_>,
    bins: &TorqueBins,
) -> Result<LoadDuration, FatigueError> {
    check_time(time_s, torque_n_m.len(), "torque_n_m")?;
    check_finite("torque_n_m", torque_n_m)?;
    let w = sample_weights(time_s, speed)?;
    let edges = bins.edges(torque_n_m)?;
    let nb = edges.len() - 1;
    let mut time = vec![0.0; nb];
    let mut revs = vec![0.0; nb];
    let (mut tb, mut ta, mut rb, mut ra) = (0.0, 0.0, 0.0, 0.0);
    for (x, (dt, dr)) in torque_n_m.iter().zip(&w) {
        match bin_of(&edges, *x) {
            Ok(k) => {
                time[k] += dt;
                revs[k] += dr;
            }
            Err(false) => {
                tb += dt;
                rb += dr;
            }
            Err(true) => {
                ta += dt;
                ra += dr;
            }
        }
    }
    let mut out = Vec::with_capacity(nb);
    let (mut ct, mut cr) = (ta, ra);
    for k in (0..nb).rev() {
        ct += time[k];
        cr += revs[k];
        out.push(LoadBin {
            lower_n_m: edges[k],
            upper_n_m: edges[k + 1],
            level_n_m: 0.5 * (edges[k] + edges[k + 1]),
            time_s: time[k],
            revolutions: revs[k],
            cumulative_time_s: ct,
            cumulative_revolutions: cr,
        });
    }
    out.reverse();
    Ok(LoadDuration {
        bins: out,
        time_below_s: tb,
        time_above_s: ta,
        revolutions_below: rb,
        revolutions_above: ra,
        total_time_s: w.iter().map(|p| p.0).sum(),
        total_revolutions: w.iter().map(|p| p.1).sum(),
    })
}

/// ISO 6336-6 equivalent torque straight from the samples (no binning), N m: the trapezoid
/// revolution weights of the positive-torque samples with positive speed; `None` if none.
pub fn equivalent_torque_samples(
    time_s: &[f64],
    torque_n_m: &[f64],
    speed: Speed<'_>,
    p: f64,
) -> Result<Option<f64>, FatigueError> {
    check_time(time_s, torque_n_m.len(), "torque_n_m")?;
    check_finite("torque_n_m", torque_n_m)?;
    windtrain_core::validate::in_range("exponent", p, 1.0, 30.0, "")?;
    let w = sample_weights(time_s, speed)?;
    let t_max = torque_n_m.iter().copied().fold(0.0, f64::max);
    let (mut s, mut n) = (0.0, 0.0);
    for (t, (_, dr)) in torque_n_m.iter().zip(&w) {
        if *t > 0.0 && *dr > 0.0 {
            s += dr * (t / t_max).powf(p);
            n += dr;
        }
    }
    Ok((n > 0.0).then(|| t_max * (s / n).powf(1.0 / p)))
}

/// K_gamma of one torque bin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KGammaBin {
    /// Lower edge, N m.
    pub lower_n_m: f64,
    /// Upper edge, N m.
    pub upper_n_m: f64,
    /// Samples in the bin (with a positive mean planet load).
    pub samples: usize,
    /// Mean over the bin's samples of max_j F_j / mean_j F_j; `None` for an empty bin.
    pub k_gamma_mean: Option<f64>,
    /// Largest max_j F_j / mean_j F_j in the bin; `None` for an empty bin.
    pub k_gamma_max: Option<f64>,
    /// Whether `k_gamma_max` exceeds the standard's value (`None` without one, when empty, or
    /// for a bin that is not [`assessed`](KGammaBin::assessed)).
    pub exceeds_standard: Option<bool>,
    /// Mean load of each planet over the bin's samples, N (empty for an empty bin).
    pub planet_mean_load_n: Vec<f64>,
    /// K_gamma of the bin-mean loads, max_j mean(F_j) / mean_j mean(F_j): the measurement form
    /// that averages the dynamics out (NREL GRC style); `None` for an empty bin.
    pub k_gamma_of_means: Option<f64>,
}

impl KGammaBin {
    /// Whether the bin lies wholly at positive carrier torque, so that its K_gamma is a
    /// load-sharing figure to compare with the standard. A bin that reaches zero torque holds
    /// samples whose mean planet load tends to zero, where max/mean grows without bound (a
    /// campaign's lowest bin gave 1076 from samples near a torque reversal); its values are still
    /// reported, but it is not compared with the standard nor counted in the overall maximum.
    pub fn assessed(&self) -> bool {
        self.lower_n_m > 0.0
    }
}

/// The largest `k_gamma_max` of the assessed bins ([`KGammaBin::assessed`]).
fn assessed_max(bins: &[KGammaBin]) -> Option<f64> {
    bins.iter()
        .filter(|b| b.assessed())
        .filter_map(|b| b.k_gamma_max)
        .fold(None, |acc: Option<f64>, v| {
            Some(acc.map_or(v, |a| a.max(v)))
        })
}

/// max_j m_j / mean_j m_j of the planet mean loads `m` (`None` if empty or not positive).
fn ratio_of_means(m: &[f64]) -> Option<f64> {
    if m.is_empty() {
        return None;
    }
    let mean = m.iter().sum::<f64>() / m.len() as f64;
    let max = m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean > 0.0).then(|| max / mean)
}

/// K_gamma per carrier-torque bin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KGammaByTorque {
    /// Number of planets.
    pub n_planets: usize,
    /// IEC 61400-4 design value for that count ([`standard_k_gamma`]).
    pub standard_k_gamma: Option<f64>,
    /// The bins, lowest torque first.
    pub bins: Vec<KGammaBin>,
    /// Largest K_gamma over the samples of the assessed bins, those wholly at positive torque
    /// ([`KGammaBin::assessed`]; `None` if no such sample was used).
    pub k_gamma_max: Option<f64>,
    /// Samples left out: mean planet load not positive, or torque outside the edges.
    pub skipped_samples: usize,
}

/// K_gamma = max_j F_j / mean_j F_j of each sample of `planet_loads_n` (`[planet][sample]`, N);
/// `None` where the mean load is not positive.
pub fn k_gamma_samples(planet_loads_n: &[Vec<f64>]) -> Result<Vec<Option<f64>>, FatigueError> {
    let np = planet_loads_n.len();
    if np < 2 {
        return Err(FatigueError::Data(format!(
            "planet_loads_n has {np} planets: K_gamma needs at least 2"
        )));
    }
    let nt = planet_loads_n[0].len();
    for (j, f) in planet_loads_n.iter().enumerate() {
        if f.len() != nt {
            return Err(FatigueError::Data(format!(
                "planet_loads_n[{j}] has {} samples but planet_loads_n[0] has {nt}",
                f.len()
            )));
        }
        check_finite(&format!("planet_loads_n[{j}]"), f)?;
    }
    Ok((0..nt)
        .map(|i| {
            let mut sum = 0.0;
            let mut max = f64::NEG_INFINITY;
            for f in planet_loads_n {
                sum += f[i];
                max = max.max(f[i]);
            }
            let mean = sum / np as f64;
            (mean > 0.0).then(|| max / mean)
        })
        .collect())
}

/// K_gamma per torque bin from whole-planet loads `planet_loads_n` (`[planet][sample]`, N, e.g.
/// the left plus right mesh force of each planet) and the carrier torque `torque_n_m` per sample.
///
/// Errors: fewer than 2 planets, lengths that differ, non-finite samples, bad bins.
pub fn k_gamma_by_torque(
    torque_n_m: &[f64],
    planet_loads_n: &[Vec<f64>],
    bins: &TorqueBins,
) -> Result<KGammaByTorque, FatigueError> {
    check_finite("torque_n_m", torque_n_m)?;
    let kg = k_gamma_samples(planet_loads_n)?;
    if kg.len() != torque_n_m.len() {
        return Err(FatigueError::Data(format!(
            "torque_n_m has {} samples but planet_loads_n has {}: they must be equally long",
            torque_n_m.len(),
            kg.len()
        )));
    }
    if kg.is_empty() {
        return Err(FatigueError::Data("torque_n_m is empty".into()));
    }
    let edges = bins.edges(torque_n_m)?;
    let nb = edges.len() - 1;
    let mut count = vec![0usize; nb];
    let mut sum = vec![0.0; nb];
    let mut max = vec![f64::NEG_INFINITY; nb];
    let n_planets = planet_loads_n.len();
    let mut planet_sum = vec![vec![0.0; n_planets]; nb];
    let mut skipped = 0usize;
    for (i, (t, k)) in torque_n_m.iter().zip(&kg).enumerate() {
        match (bin_of(&edges, *t), k) {
            (Ok(b), Some(k)) => {
                count[b] += 1;
                sum[b] += k;
                max[b] = max[b].max(*k);
                for (acc, f) in planet_sum[b].iter_mut().zip(planet_loads_n) {
                    *acc += f[i];
                }
            }
            _ => skipped += 1,
        }
    }
    let standard = standard_k_gamma(n_planets);
    let bins_out: Vec<KGammaBin> = (0..nb)
        .map(|b| {
            let used = count[b] > 0;
            let means: Vec<f64> = if used {
                planet_sum[b].iter().map(|x| x / count[b] as f64).collect()
            } else {
                Vec::new()
            };
            KGammaBin {
                k_gamma_of_means: ratio_of_means(&means),
                planet_mean_load_n: means,
                lower_n_m: edges[b],
                upper_n_m: edges[b + 1],
                samples: count[b],
                k_gamma_mean: used.then(|| sum[b] / count[b] as f64),
                k_gamma_max: used.then_some(max[b]),
                exceeds_standard: if used && edges[b] > 0.0 {
                    standard.map(|s| max[b] > s)
                } else {
                    None
                },
            }
        })
        .collect();
    let overall = assessed_max(&bins_out);
    Ok(KGammaByTorque {
        n_planets,
        standard_k_gamma: standard,
        bins: bins_out,
        k_gamma_max: overall,
        skipped_samples: skipped,
    })
}

/// One simulated case of a campaign for the lifetime LDD: its record and the hours it stands for.
#[derive(Debug, Clone, Copy)]
pub struct LddCase<'a> {
    /// Sample times, s.
    pub time_s: &'a [f64],
    /// Carrier torque per sample, N m.
    pub torque_n_m: &'a [f64],
    /// Carrier speed, rad/s.
    pub speed: Speed<'a>,
    /// Lifetime hours the case represents (bin hours / seeds in the bin), h.
    pub hours: f64,
}

/// The edges shared by several records: explicit edges as given, a count over the range of all.
fn common_edges(bins: &TorqueBins, series: &[&[f64]]) -> Result<Vec<f64>, FatigueError> {
    match bins {
        TorqueBins::Edges { .. } => bins.edges(&[]),
        TorqueBins::Count { .. } => {
            let lo = series
                .iter()
                .flat_map(|s| s.iter())
                .copied()
                .fold(f64::INFINITY, f64::min);
            let hi = series
                .iter()
                .flat_map(|s| s.iter())
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            bins.edges(&[lo, hi])
        }
    }
}

/// Lifetime LDD over campaign cases: each case's LDD on common edges, scaled by
/// w_k = 3600 hours_k / (its simulated time) and summed, so that `time_s` is lifetime seconds
/// and `revolutions` lifetime carrier revolutions; `total_time_s` = 3600 sum_k hours_k.
///
/// Errors: no case, negative hours, or any error of [`load_duration`] (named per case).
pub fn lifetime_load_duration(
    cases: &[LddCase<'_>],
    bins: &TorqueBins,
) -> Result<LoadDuration, FatigueError> {
    if cases.is_empty() {
        return Err(FatigueError::Data(
            "lifetime LDD: no case given (at least one is needed)".into(),
        ));
    }
    for (k, c) in cases.iter().enumerate() {
        check_finite(&format!("cases[{k}].torque_n_m"), c.torque_n_m)?;
        windtrain_core::validate::non_negative(&format!("cases[{k}].hours"), c.hours, "h")?;
    }
    let all: Vec<&[f64]> = cases.iter().map(|c| c.torque_n_m).collect();
    let edges = TorqueBins::Edges {
        edges_n_m: common_edges(bins, &all)?,
    };
    let mut sum: Option<LoadDuration> = None;
    for (k, c) in cases.iter().enumerate() {
        let l = load_duration(c.time_s, c.torque_n_m, c.speed, &edges)
            .map_err(|e| FatigueError::Data(format!("cases[{k}]: {e}")))?;
        let w = 3600.0 * c.hours / l.total_time_s;
        sum.get_or_insert_with(|| l.zeroed()).add_scaled(&l, w);
    }
    sum.ok_or_else(|| FatigueError::Data("lifetime LDD: no case".into()))
}

/// K_gamma per torque bin over several cases (e.g. a campaign), on common edges: sample counts
/// add, the mean is sample-weighted and the maximum is the largest of any case. Each case is
/// (carrier torque per sample in N m, whole-planet loads `[planet][sample]` in N). The cases'
/// hours do not enter: K_gamma is compared as a peak ratio, not accumulated like damage.
///
/// Errors: no case, planet counts that differ, or any error of [`k_gamma_by_torque`].
pub fn k_gamma_over_cases(
    cases: &[(&[f64], &[Vec<f64>])],
    bins: &TorqueBins,
) -> Result<KGammaByTorque, FatigueError> {
    let first = cases.first().ok_or_else(|| {
        FatigueError::Data("K_gamma over cases: no case given (at least one is needed)".into())
    })?;
    let n_planets = first.1.len();
    for (k, c) in cases.iter().enumerate() {
        check_finite(&format!("cases[{k}].torque_n_m"), c.0)?;
        if c.1.len() != n_planets {
            return Err(FatigueError::Data(format!(
                "cases[{k}] has {} planets but cases[0] has {n_planets}",
                c.1.len()
            )));
        }
    }
    let all: Vec<&[f64]> = cases.iter().map(|c| c.0).collect();
    let edges = TorqueBins::Edges {
        edges_n_m: common_edges(bins, &all)?,
    };
    let parts: Vec<KGammaByTorque> = cases
        .iter()
        .enumerate()
        .map(|(k, c)| {
            k_gamma_by_torque(c.0, c.1, &edges)
                .map_err(|e| FatigueError::Data(format!("cases[{k}]: {e}")))
        })
        .collect::<Result<_, _>>()?;
    merge_k_gamma(&parts)
}

/// Merge K_gamma tables of several cases on the same edges (e.g. a campaign's case results):
/// sample counts add, the mean is sample-weighted, the maximum is the largest of any case and the
/// planets' bin-mean loads are sample-weighted.
///
/// Errors: no table, or tables whose edges or planet counts differ.
pub fn merge_k_gamma(parts: &[KGammaByTorque]) -> Result<KGammaByTorque, FatigueError> {
    let Some(first) = parts.first() else {
        return Err(FatigueError::Data(
            "K_gamma merge: no table given (at least one is needed)".into(),
        ));
    };
    for (k, p) in parts.iter().enumerate() {
        let same_edges = p.bins.len() == first.bins.len()
            && p.bins
                .iter()
                .zip(&first.bins)
                .all(|(a, b)| a.lower_n_m == b.lower_n_m && a.upper_n_m == b.upper_n_m);
        if p.n_planets != first.n_planets || !same_edges {
            return Err(FatigueError::Data(format!(
                "K_gamma merge: table {k} has other torque bins or planets than table 0"
            )));
        }
    }
    let mut out = first.clone();
    for p in &parts[1..] {
        out.skipped_samples += p.skipped_samples;
        for (a, b) in out.bins.iter_mut().zip(&p.bins) {
            let n = a.samples + b.samples;
            a.k_gamma_mean = match (a.k_gamma_mean, b.k_gamma_mean) {
                (Some(x), Some(y)) => {
                    Some((x * a.samples as f64 + y * b.samples as f64) / n as f64)
                }
                (x, y) => x.or(y),
            };
            a.k_gamma_max = match (a.k_gamma_max, b.k_gamma_max) {
                (Some(x), Some(y)) => Some(x.max(y)),
                (x, y) => x.or(y),
            };
            a.planet_mean_load_n = match (a.samples, b.samples) {
                (_, 0) => a.planet_mean_load_n.clone(),
                (0, _) => b.planet_mean_load_n.clone(),
                (na, nb) => a
                    .planet_mean_load_n
                    .iter()
                    .zip(&b.planet_mean_load_n)
                    .map(|(x, y)| (x * na as f64 + y * nb as f64) / (na + nb) as f64)
                    .collect(),
            };
            a.k_gamma_of_means = ratio_of_means(&a.planet_mean_load_n);
            a.samples = n;
            a.exceeds_standard = match (a.k_gamma_max, out.standard_k_gamma) {
                (Some(m), Some(s)) if a.assessed() => Some(m > s),
                _ => None,
            };
        }
    }
    out.k_gamma_max = assessed_max(&out.bins);
    Ok(out)
}
