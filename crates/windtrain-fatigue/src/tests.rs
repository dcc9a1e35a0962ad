//! Tests of the fatigue layer against the ASTM E1049-85 worked example, closed forms and
//! invariances (no test here re-asserts a number the code printed).

use super::*;
use std::f64::consts::TAU;

/// A reproducible pseudo-random series in [-1, 1) (64-bit LCG, Knuth's constants).
fn lcg_series(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

/// Counts per range, ranges rounded to 1e-9 (the example's values are integers).
fn histogram(c: &RainflowCycles) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (r, n) in c.range.iter().zip(&c.count) {
        let r = (r * 1e9).round() / 1e9;
        match out.iter_mut().find(|(x, _)| *x == r) {
            Some(e) => e.1 += n,
            None => out.push((r, *n)),
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[test]
fn astm_e1049_worked_example() {
    // ASTM E1049-85 figure series A..I = -2, 1, -3, 5, -1, 3, -4, 4, -2 (all turning points).
    // By hand, three-point method with starting point S (X = latest range, Y = the one before):
    //  A B C: X = |C-B| = 4 >= Y = |B-A| = 3, Y holds S -> half cycle A-B (range 3), S = B
    //  B C D: X = 8 >= Y = 4, Y holds S              -> half cycle B-C (range 4), S = C
    //  C D E: X = 6 < Y = 8; D E F: X = 4 < Y = 6    -> read on
    //  E F G: X = 7 >= Y = |F-E| = 4, no S           -> full cycle E-F (range 4), drop E, F
    //  C D G: X = 9 >= Y = 8, Y holds S              -> half cycle C-D (range 8), S = D
    //  D G H: X = 8 < Y = 9; G H I: X = 6 < Y = 8    -> end of data
    //  residue D-G (9), G-H (8), H-I (6)             -> half cycles
    // Table: range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 cycles (the standard's published
    // rainflow table for this example).
    let x = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
    let c = rainflow(&x).unwrap();
    assert_eq!(
        histogram(&c),
        vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]
    );
    // The order, means and bounding indices of the hand count above.
    assert_eq!(c.range, vec![3.0, 4.0, 4.0, 8.0, 9.0, 8.0, 6.0]);
    assert_eq!(c.count, vec![0.5, 0.5, 1.0, 0.5, 0.5, 0.5, 0.5]);
    assert_eq!(c.mean, vec![-0.5, -1.0, 1.0, 1.0, 0.5, 0.0, 1.0]);
    assert_eq!(c.start, vec![0, 1, 4, 2, 3, 6, 7]);
    assert_eq!(c.end, vec![1, 2, 5, 3, 6, 7, 8]);
    assert_eq!(c.total_count(), 4.0);
}

#[test]
fn turning_points_drop_intermediate_samples_and_plateaus() {
    // 0 -> 1 -> 2 (peak) -> 2 (plateau) -> 1 -> -1 (valley) -> 0 -> 0 (end).
    let x = [0.0, 1.0, 2.0, 2.0, 1.0, -1.0, 0.0, 0.0];
    assert_eq!(turning_points(&x), vec![0, 2, 5, 7]);
    // The same cycles with the intermediate samples removed.
    let reduced = rainflow(&[0.0, 2.0, -1.0, 0.0]).unwrap();
    let full = rainflow(&x).unwrap();
    assert_eq!(full.range, reduced.range);
    assert_eq!(full.count, reduced.count);
    assert!(turning_points(&[]).is_empty());
    assert_eq!(turning_points(&[3.0]), vec![0]);
    assert_eq!(turning_points(&[3.0, 3.0, 3.0]), vec![0, 2]);
}

#[test]
fn sine_del_equals_closed_form() {
    // x = A cos(2 pi t / T) over N whole periods, 20 samples per period, starting on a peak:
    // the turning points are A, -A, A, ..., A, so rainflow gives 2N half cycles of range 2A,
    // i.e. N cycles, and sum n S^m = N (2A)^m. DEL over N_eq = N is 2A; the 1 Hz DEL over
    // duration N T is 2A (N / (N T))^(1/m).
    let (a, period_s, n_periods, per) = (3.7, 2.5, 40usize, 20usize);
    let dt = period_s / per as f64;
    let x: Vec<f64> = (0..=n_periods * per)
        .map(|k| a * (TAU * k as f64 / per as f64).cos())
        .collect();
    let c = rainflow(&x).unwrap();
    // Tolerance: the samples at the peaks are cos(2 pi k) and cos(pi (2k+1)) in floating
    // point, off by a few 1e-16; 1e-12 is far below any counting error (a lost cycle is 2.5 %).
    assert!((c.total_count() - n_periods as f64).abs() < 1e-12);
    let duration_s = dt * (x.len() - 1) as f64;
    for m in DEFAULT_WOHLER_EXPONENTS {
        let by_count = del_from_cycles(&c, m, n_periods as f64);
        assert!(
            (by_count - 2.0 * a).abs() < 1e-12 * a,
            "m = {m}: {by_count}"
        );
        let cfg = DelConfig {
            wohler_exponents: vec![m],
            equivalent: EquivalentCycles::Frequency { frequency_hz: 1.0 },
        };
        let d = damage_equivalent_loads(&x, duration_s, &cfg).unwrap()[0];
        let expect = 2.0 * a * (n_periods as f64 / duration_s).powf(1.0 / m);
        assert!(
            (d.del - expect).abs() < 1e-12 * a,
            "m = {m}: {} vs {expect}",
            d.del
        );
        assert_eq!(d.n_eq, duration_s);
        let damage = c.damage_sum(m);
        let closed = n_periods as f64 * (2.0 * a).powf(m);
        assert!((damage - closed).abs() < 1e-11 * closed);
    }
}

#[test]
fn constant_series_has_zero_del() {
    let x = vec![1.234e6; 500];
    let c = rainflow(&x).unwrap();
    assert!(c.is_empty());
    let d = damage_equivalent_loads(&x, 5.0, &DelConfig::default()).unwrap();
    assert_eq!(d.len(), 5);
    assert!(d.iter().all(|v| v.del == 0.0));
}

#[test]
fn damage_is_invariant_under_offset_and_scales_with_range_power() {
    let x = lcg_series(5000, 7);
    let base = rainflow(&x).unwrap();
    assert!(base.total_count() > 1000.0);
    // Adding a constant moves the means only; the counting compares ranges alone.
    let shifted: Vec<f64> = x.iter().map(|v| v + 1234.5).collect();
    let s = rainflow(&shifted).unwrap();
    assert_eq!(s.count, base.count);
    assert_eq!(s.start, base.start);
    for ((r1, r0), (m1, m0)) in s
        .range
        .iter()
        .zip(&base.range)
        .zip(s.mean.iter().zip(&base.mean))
    {
        // Tolerance: the offset costs one rounding of 1234.5 + v, ~2.3e-13 absolute.
        assert!((r1 - r0).abs() < 1e-11);
        assert!((m1 - m0 - 1234.5).abs() < 1e-11);
    }
    // Scaling by c (also negative: peaks and valleys swap) scales every range by |c|.
    for c in [2.5, -0.3] {
        let y: Vec<f64> = x.iter().map(|v| c * v).collect();
        let r = rainflow(&y).unwrap();
        assert_eq!(r.count, base.count);
        for m in [3.0, 8.0] {
            let expect = base.damage_sum(m) * f64::abs(c).powf(m);
            assert!((r.damage_sum(m) - expect).abs() < 1e-12 * expect);
        }
    }
}

#[test]
fn lifetime_del_combines_cases_by_hours() {
    // Two sines: case 1 amplitude a1, n1 cycles in d1 s standing for h1 hours; case 2 likewise.
    // Lifetime cycles of range 2a_k: n_k * 3600 h_k / d_k; with the 1 Hz reference over the
    // lifetime, N_ref = 3600 (h1 + h2), so
    // DEL = ((w1 n1 (2a1)^m + w2 n2 (2a2)^m) / N_ref)^(1/m).
    let sine = |a: f64, n: usize| -> Vec<f64> {
        (0..=n * 16)
            .map(|k| a * (TAU * k as f64 / 16.0).cos())
            .collect()
    };
    let (a1, n1, d1, h1) = (1.0, 30usize, 60.0, 1000.0);
    let (a2, n2, d2, h2) = (2.5, 50usize, 60.0, 250.0);
    let cases = vec![
        LifetimeCase {
            cycles: rainflow(&sine(a1, n1)).unwrap(),
            duration_s: d1,
            hours: h1,
        },
        LifetimeCase {
            cycles: rainflow(&sine(a2, n2)).unwrap(),
            duration_s: d2,
            hours: h2,
        },
    ];
    let cfg = DelConfig::default();
    let got = lifetime_del(&cases, &cfg).unwrap();
    for d in &got {
        let m = d.wohler_exponent;
        let w1 = 3600.0 * h1 / d1;
        let w2 = 3600.0 * h2 / d2;
        let n_ref = 3600.0 * (h1 + h2);
        let expect = ((w1 * n1 as f64 * (2.0 * a1).powf(m) + w2 * n2 as f64 * (2.0 * a2).powf(m))
            / n_ref)
            .powf(1.0 / m);
        assert!((d.del - expect).abs() < 1e-10 * expect, "m = {m}");
        assert_eq!(d.n_eq, n_ref);
    }
    // One case alone: the lifetime 1 Hz DEL equals the case's own 1 Hz DEL, whatever its hours.
    let one = lifetime_del(&cases[..1], &cfg).unwrap();
    let own = damage_equivalent_loads(&sine(a1, n1), d1, &cfg).unwrap();
    for (l, o) in one.iter().zip(&own) {
        assert!((l.del - o.del).abs() < 1e-12 * o.del);
    }
    // A fixed N_ref: the classical 1e7-cycle DEL.
    let fixed = DelConfig {
        wohler_exponents: vec![4.0],
        equivalent: EquivalentCycles::Count { n_ref: 1e7 },
    };
    let d = lifetime_del(&cases, &fixed).unwrap()[0];
    let s =
        3600.0 * h1 / d1 * n1 as f64 * 2f64.powi(4) + 3600.0 * h2 / d2 * n2 as f64 * 5f64.powi(4);
    assert!((d.del - (s / 1e7).powf(0.25)).abs() < 1e-10 * d.del);
}

#[test]
fn del_inputs_are_checked() {
    let e = rainflow(&[0.0, 1.0, f64::NAN]).unwrap_err().to_string();
    assert!(e.contains("series[2]") && e.contains("NaN"), "{e}");
    let bad = DelConfig {
        wohler_exponents: vec![3.0, 0.0],
        ..DelConfig::default()
    };
    let e = damage_equivalent_loads(&[0.0, 1.0], 1.0, &bad)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("wohler_exponents[1] = 0") && e.contains("[1, 30]"),
        "{e}"
    );
    let e = damage_equivalent_loads(&[0.0, 1.0], 0.0, &DelConfig::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("duration_s"), "{e}");
    assert!(lifetime_del(&[], &DelConfig::default()).is_err());
}

#[test]
fn ldd_totals_equal_simulated_time_and_revolutions() {
    let n = 4001;
    let dt = 0.005;
    let t: Vec<f64> = (0..n).map(|i| 3.0 + i as f64 * dt).collect();
    let torque: Vec<f64> = lcg_series(n, 3).iter().map(|v| 1.0e6 + 3.0e5 * v).collect();
    let duration = t[n - 1] - t[0];
    // Constant speed: revolutions = omega T / 2 pi.
    let omega = 11.0 * TAU / 60.0;
    let l = load_duration(
        &t,
        &torque,
        Speed::Constant(omega),
        &TorqueBins::Count { n_bins: 25 },
    )
    .unwrap();
    let time_sum: f64 = l.bins.iter().map(|b| b.time_s).sum();
    let rev_sum: f64 = l.bins.iter().map(|b| b.revolutions).sum();
    // Tolerance: 4000 additions of numbers ~1e-3, rounding ~1e-13 relative.
    assert!((time_sum - duration).abs() < 1e-10);
    assert!((l.total_time_s - duration).abs() < 1e-10);
    assert!((rev_sum - omega * duration / TAU).abs() < 1e-10);
    assert_eq!(l.bins.len(), 25);
    assert!((l.bins[0].cumulative_time_s - duration).abs() < 1e-10);
    assert_eq!(l.time_below_s + l.time_above_s, 0.0);
    // Linear speed omega = a + b (t - t0): the trapezoid rule is exact, revolutions
    // (a T + b T^2 / 2) / 2 pi.
    let (a, b) = (1.0, 0.05);
    let w: Vec<f64> = t.iter().map(|ti| a + b * (ti - t[0])).collect();
    let l = load_duration(
        &t,
        &torque,
        Speed::Series(&w),
        &TorqueBins::Count { n_bins: 7 },
    )
    .unwrap();
    let expect = (a * duration + 0.5 * b * duration * duration) / TAU;
    let rev_sum: f64 = l.bins.iter().map(|b| b.revolutions).sum();
    assert!((rev_sum - expect).abs() < 1e-10 * expect);
    // Explicit edges that cut the data: bins plus overflows still add up to the totals.
    let edges = TorqueBins::Edges {
        edges_n_m: vec![0.9e6, 1.0e6, 1.1e6],
    };
    let l = load_duration(&t, &torque, Speed::Constant(omega), &edges).unwrap();
    assert!(l.time_below_s > 0.0 && l.time_above_s > 0.0);
    let all = l.time_below_s + l.time_above_s + l.bins.iter().map(|b| b.time_s).sum::<f64>();
    assert!((all - duration).abs() < 1e-10);
    assert!((l.bins[1].cumulative_time_s - l.bins[1].time_s - l.time_above_s).abs() < 1e-12);
}

#[test]
fn equivalent_torque_closed_forms() {
    // Constant torque T0 at constant speed: T_eq = T0 for every exponent.
    let t: Vec<f64> = (0..101).map(|i| i as f64 * 0.1).collect();
    let flat = vec![1.3e6; 101];
    let l = load_duration(&t, &flat, Speed::Constant(1.2), &TorqueBins::default()).unwrap();
    for p in [CONTACT_TORQUE_EXPONENT, BENDING_TORQUE_EXPONENT] {
        let te = l.equivalent_torque(p).unwrap();
        assert!((te - 1.3e6).abs() < 1e-6, "{te}");
        let ts = equivalent_torque_samples(&t, &flat, Speed::Constant(1.2), p)
            .unwrap()
            .unwrap();
        assert!((ts - 1.3e6).abs() < 1e-6);
    }
    // Two levels, T1 for the first half of the revolutions and T2 for the second:
    // T_eq = ((T1^p + T2^p) / 2)^(1/p). Samples 0..=99 at T1, 100..=199 at T2 with uniform
    // trapezoid weights give the halves exactly (the two end samples carry half weight each).
    let t: Vec<f64> = (0..200).map(|i| i as f64).collect();
    let (t1, t2) = (0.5e6, 1.5e6);
    let two: Vec<f64> = (0..200).map(|i| if i < 100 { t1 } else { t2 }).collect();
    let edges = TorqueBins::Edges {
        edges_n_m: vec![0.0, 1.0e6, 2.0e6],
    };
    let l = load_duration(&t, &two, Speed::Constant(TAU), &edges).unwrap();
    assert_eq!(l.bins[0].revolutions, l.bins[1].revolutions);
    for p in [3.0, CONTACT_TORQUE_EXPONENT, BENDING_TORQUE_EXPONENT] {
        let expect = ((t1.powf(p) + t2.powf(p)) / 2.0).powf(1.0 / p);
        let te = l.equivalent_torque(p).unwrap();
        assert!((te - expect).abs() < 1e-9 * expect, "p = {p}");
        let ts = equivalent_torque_samples(&t, &two, Speed::Constant(TAU), p)
            .unwrap()
            .unwrap();
        assert!((ts - expect).abs() < 1e-9 * expect);
    }
    // Binned T_eq converges to the sample T_eq as the bins shrink (error below the bin width).
    let n = 3001;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let q: Vec<f64> = lcg_series(n, 11)
        .iter()
        .map(|v| 1.0e6 + 4.0e5 * v)
        .collect();
    let exact = equivalent_torque_samples(&t, &q, Speed::Constant(1.0), 6.61)
        .unwrap()
        .unwrap();
    let mut last_err = f64::INFINITY;
    for nb in [5, 50, 500] {
        let l = load_duration(
            &t,
            &q,
            Speed::Constant(1.0),
            &TorqueBins::Count { n_bins: nb },
        )
        .unwrap();
        let err = (l.equivalent_torque(6.61).unwrap() - exact).abs();
        assert!(err < 8.0e5 / nb as f64, "{nb} bins: {err}");
        assert!(err < last_err);
        last_err = err;
    }
    // No positive torque: no equivalent torque.
    let neg = vec![-1.0; 200];
    let l = load_duration(
        &t[..200],
        &neg,
        Speed::Constant(1.0),
        &TorqueBins::default(),
    )
    .unwrap();
    assert_eq!(l.equivalent_torque(6.61), None);
}

#[test]
fn sn_exponents_follow_from_the_iso_life_factor_lines() {
    // ISO 6336-2 Z_NT: 1.6 at 1e5 cycles, 1.0 at 5e7 (sigma_H ~ sqrt(T)); ISO 6336-3 Y_NT
    // (case hardened): 2.5 at 1e3, 1.0 at 3e6 (sigma_F ~ T). The constants are these slopes to
    // the three figures ISO 6336-6 quotes.
    let p_h = (5e7f64 / 1e5).ln() / (2.0 * 1.6f64.ln());
    let p_f = (3e6f64 / 1e3).ln() / 2.5f64.ln();
    assert!((p_h - CONTACT_TORQUE_EXPONENT).abs() < 5e-3, "{p_h}");
    assert!((p_f - BENDING_TORQUE_EXPONENT).abs() < 5e-3, "{p_f}");
}

#[test]
fn k_gamma_is_one_for_equal_planets_and_the_peak_ratio_otherwise() {
    let n = 500;
    let torque: Vec<f64> = lcg_series(n, 5)
        .iter()
        .map(|v| 1.0e6 * (1.0 + 0.5 * v))
        .collect();
    // Equal planets carrying T / (3 r): K_gamma = 1 in every bin.
    let equal: Vec<Vec<f64>> = (0..3)
        .map(|_| torque.iter().map(|t| t / (3.0 * 0.4)).collect())
        .collect();
    let k = k_gamma_by_torque(&torque, &equal, &TorqueBins::Count { n_bins: 8 }).unwrap();
    assert_eq!(k.n_planets, 3);
    assert_eq!(k.standard_k_gamma, Some(1.10));
    assert_eq!(k.skipped_samples, 0);
    assert_eq!(k.bins.iter().map(|b| b.samples).sum::<usize>(), n);
    for b in &k.bins {
        if b.samples > 0 {
            // Tolerance: max / mean of three equal numbers, one rounding of the mean.
            assert!((b.k_gamma_max.unwrap() - 1.0).abs() < 1e-15);
            assert!((b.k_gamma_mean.unwrap() - 1.0).abs() < 1e-15);
            assert_eq!(b.exceeds_standard, Some(false));
            assert!((b.k_gamma_of_means.unwrap() - 1.0).abs() < 1e-15);
        }
    }
    // Shares 1.2 : 0.9 : 0.9 of the mean (sum 3): K_gamma = 1.2 everywhere, above 1.10.
    let shares = [1.2, 0.9, 0.9];
    let unequal: Vec<Vec<f64>> = shares
        .iter()
        .map(|s| torque.iter().map(|t| s * t).collect())
        .collect();
    let k = k_gamma_by_torque(&torque, &unequal, &TorqueBins::Count { n_bins: 4 }).unwrap();
    assert!((k.k_gamma_max.unwrap() - 1.2).abs() < 1e-12);
    for b in k.bins.iter().filter(|b| b.samples > 0) {
        // Fixed shares: the bin-mean loads keep the shares, so the ratio of means is 1.2 too.
        assert!((b.k_gamma_of_means.unwrap() - 1.2).abs() < 1e-12);
    }
    assert!(k.bins.iter().all(|b| b.exceeds_standard == Some(true)));
    // Four planets and the table; unloaded samples are skipped, not NaN.
    assert_eq!(standard_k_gamma(4), Some(1.25));
    assert_eq!(standard_k_gamma(7), Some(1.47));
    assert_eq!(standard_k_gamma(2), None);
    // A bin reaching zero torque is reported but not assessed: near a torque reversal the mean
    // planet load tends to zero and max/mean is unbounded (here 0.9 : 0.05 : 0.05 of a small
    // total gives 2.7 in the bin at [-1, 1] N m), so neither the standard comparison nor the
    // overall maximum may use it; the positive bin (K = 1) sets the maximum.
    let t = [-0.5, 0.5, 5.0, 6.0];
    let f = vec![
        vec![0.9, 0.9, 1.0, 1.0],
        vec![0.05, 0.05, 1.0, 1.0],
        vec![0.05, 0.05, 1.0, 1.0],
    ];
    let edges = TorqueBins::Edges {
        edges_n_m: vec![-1.0, 1.0, 10.0],
    };
    let k = k_gamma_by_torque(&t, &f, &edges).unwrap();
    assert!(!k.bins[0].assessed() && k.bins[1].assessed());
    assert!((k.bins[0].k_gamma_max.unwrap() - 2.7).abs() < 1e-12);
    assert_eq!(k.bins[0].exceeds_standard, None);
    assert_eq!(k.bins[1].exceeds_standard, Some(false));
    assert!((k.k_gamma_max.unwrap() - 1.0).abs() < 1e-15);
    let merged = merge_k_gamma(&[k.clone(), k]).unwrap();
    assert_eq!(merged.bins[0].exceeds_standard, None);
    assert!((merged.k_gamma_max.unwrap() - 1.0).abs() < 1e-15);
    let zero = vec![vec![0.0; 3]; 3];
    let k = k_gamma_by_torque(&[1.0, 2.0, 3.0], &zero, &TorqueBins::default()).unwrap();
    assert_eq!(k.skipped_samples, 3);
    assert_eq!(k.k_gamma_max, None);
}

#[test]
fn ldd_inputs_are_checked() {
    let t = [0.0, 1.0, 1.0];
    let e = load_duration(
        &t,
        &[1.0, 2.0, 3.0],
        Speed::Constant(1.0),
        &TorqueBins::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("time_s[2]"), "{e}");
    let e = load_duration(
        &[0.0, 1.0],
        &[1.0],
        Speed::Constant(1.0),
        &TorqueBins::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("equally long"), "{e}");
    let bad = TorqueBins::Edges {
        edges_n_m: vec![0.0, 2.0, 1.0],
    };
    let e = load_duration(&[0.0, 1.0], &[1.0, 1.5], Speed::Constant(1.0), &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("edges_n_m[2] = 1"), "{e}");
    let e = k_gamma_by_torque(
        &[1.0, 2.0],
        &[vec![1.0, 1.0], vec![1.0]],
        &TorqueBins::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("planet_loads_n[1]"), "{e}");
}

/// The four-point method (a different formulation of rainflow, e.g. McInnes and Meehan 2008),
/// written independently here: a range is a full cycle when it lies inside both neighbouring
/// ranges; the residue is counted as half cycles. Returns sorted (range, count) pairs.
fn four_point(x: &[f64]) -> Vec<(f64, f64)> {
    let mut stack: Vec<f64> = Vec::new();
    let mut out: Vec<(f64, f64)> = Vec::new();
    for i in turning_points(x) {
        stack.push(x[i]);
        while stack.len() >= 4 {
            let k = stack.len();
            let (s1, s2, s3, s4) = (stack[k - 4], stack[k - 3], stack[k - 2], stack[k - 1]);
            let inner = (s3 - s2).abs();
            if inner <= (s2 - s1).abs() && inner <= (s4 - s3).abs() {
                out.push((inner, 1.0));
                stack.drain(k - 3..k - 1);
            } else {
                break;
            }
        }
    }
    for w in stack.windows(2) {
        out.push(((w[1] - w[0]).abs(), 0.5));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

#[test]
fn three_point_astm_equals_the_four_point_method_on_random_series() {
    // The two methods count the same full cycles; the ASTM half cycles taken off the start plus
    // its residue are the four-point residue. Random series have no ties, so the sorted
    // (range, count) lists must be identical, bit for bit (the ranges are the same differences).
    for (seed, n) in [(1u64, 50usize), (2, 999), (3, 20_000)] {
        let walk: Vec<f64> = lcg_series(n, seed)
            .iter()
            .scan(0.0, |s, v| {
                *s += v;
                Some(*s)
            })
            .collect();
        for x in [lcg_series(n, seed + 100), walk] {
            let c = rainflow(&x).unwrap();
            let mut ours: Vec<(f64, f64)> = c
                .range
                .iter()
                .copied()
                .zip(c.count.iter().copied())
                .collect();
            ours.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
            assert_eq!(ours, four_point(&x), "seed {seed}, n {n}");
        }
    }
}

#[test]
fn lifetime_ldd_scales_cases_to_their_hours() {
    // Two cases on different torque ranges; 600 s records standing for 1000 h and 250 h.
    let t: Vec<f64> = (0..601).map(|i| i as f64).collect();
    let q1: Vec<f64> = lcg_series(601, 21)
        .iter()
        .map(|v| 0.8e6 + 1e5 * v)
        .collect();
    let q2: Vec<f64> = lcg_series(601, 22)
        .iter()
        .map(|v| 1.2e6 + 1e5 * v)
        .collect();
    let omega = 1.1;
    let cases = [
        LddCase {
            time_s: &t,
            torque_n_m: &q1,
            speed: Speed::Constant(omega),
            hours: 1000.0,
        },
        LddCase {
            time_s: &t,
            torque_n_m: &q2,
            speed: Speed::Constant(omega),
            hours: 250.0,
        },
    ];
    let l = lifetime_load_duration(&cases, &TorqueBins::Count { n_bins: 12 }).unwrap();
    // Lifetime totals: 1250 h, and omega / 2 pi revolutions per second of it.
    let life_s = 3600.0 * 1250.0;
    let time_sum: f64 = l.bins.iter().map(|b| b.time_s).sum();
    // Tolerance: sums of ~600 terms scaled by 6000, rounding ~1e-12 relative.
    assert!((time_sum - life_s).abs() < 1e-9 * life_s);
    assert!((l.total_time_s - life_s).abs() < 1e-9 * life_s);
    assert!((l.total_revolutions - omega * life_s / TAU).abs() < 1e-9 * l.total_revolutions);
    assert!((l.bins[0].cumulative_time_s - life_s).abs() < 1e-9 * life_s);
    // The common edges span both cases; the bins above 1.0e6 + 1e5 hold only case 2's 250 h.
    assert!(l.bins[0].lower_n_m < 0.71e6 && l.bins[11].upper_n_m > 1.29e6);
    let upper: f64 = l
        .bins
        .iter()
        .filter(|b| b.lower_n_m >= 1.1e6)
        .map(|b| b.time_s)
        .sum();
    assert!(upper <= 3600.0 * 250.0 * (1.0 + 1e-12));
    // One case standing for exactly its own duration reproduces its own LDD.
    let own = [LddCase {
        hours: 600.0 / 3600.0,
        ..cases[0]
    }];
    let edges = TorqueBins::Edges {
        edges_n_m: (0..=10).map(|k| 0.65e6 + 0.03e6 * k as f64).collect(),
    };
    let a = lifetime_load_duration(&own, &edges).unwrap();
    let b = load_duration(&t, &q1, Speed::Constant(omega), &edges).unwrap();
    for (x, y) in a.bins.iter().zip(&b.bins) {
        assert!((x.time_s - y.time_s).abs() < 1e-9);
        assert!((x.revolutions - y.revolutions).abs() < 1e-9);
    }
}

#[test]
fn k_gamma_over_cases_merges_bins() {
    let q1 = vec![1.0e6; 10];
    let q2 = vec![1.0e6; 30];
    let equal = vec![vec![1.0; 10]; 3];
    let skew = vec![vec![1.3; 30], vec![0.85; 30], vec![0.85; 30]];
    let edges = TorqueBins::Edges {
        edges_n_m: vec![0.5e6, 1.5e6],
    };
    let k = k_gamma_over_cases(&[(&q1, &equal), (&q2, &skew)], &edges).unwrap();
    let b = &k.bins[0];
    assert_eq!(b.samples, 40);
    // Bin-mean loads: (10 x 1 + 30 x 1.3) / 40 for planet 1 and (10 + 30 x 0.85) / 40 for the
    // others; their max over mean.
    let m1 = (10.0 + 30.0 * 1.3) / 40.0;
    let m2 = (10.0 + 30.0 * 0.85) / 40.0;
    assert!((b.k_gamma_of_means.unwrap() - m1 / ((m1 + 2.0 * m2) / 3.0)).abs() < 1e-12);
    // Sample-weighted mean (10 x 1.0 + 30 x 1.3) / 40 and the larger maximum.
    assert!((b.k_gamma_mean.unwrap() - (10.0 + 30.0 * 1.3) / 40.0).abs() < 1e-12);
    assert!((b.k_gamma_max.unwrap() - 1.3).abs() < 1e-12);
    assert_eq!(b.exceeds_standard, Some(true));
    let four = vec![vec![1.0; 10]; 4];
    assert!(k_gamma_over_cases(&[(&q1, &equal), (&q1, &four)], &edges).is_err());
}

#[test]
fn k_gamma_of_means_removes_oscillations_that_average_out() {
    // F1 = 1 + a sin, F2 = 1 - a sin, F3 = 1 over whole periods: every sample has
    // max / mean = 1 + a |sin|, so the per-sample maximum is 1 + a, but the bin-mean loads are
    // all 1 and their ratio is 1 (to the rounding of 400-sample sums, 1e-14).
    let n = 400;
    let a = 0.2;
    let s: Vec<f64> = (0..n).map(|i| (TAU * i as f64 / 40.0).sin()).collect();
    let loads = vec![
        s.iter().map(|v| 1.0 + a * v).collect::<Vec<f64>>(),
        s.iter().map(|v| 1.0 - a * v).collect(),
        vec![1.0; n],
    ];
    let torque = vec![1.0e6; n];
    let k = k_gamma_by_torque(&torque, &loads, &TorqueBins::default()).unwrap();
    let b = &k.bins[0];
    assert!((b.k_gamma_max.unwrap() - (1.0 + a)).abs() < 1e-12);
    assert!(b.k_gamma_mean.unwrap() > 1.05);
    assert!((b.k_gamma_of_means.unwrap() - 1.0).abs() < 1e-14);
}
