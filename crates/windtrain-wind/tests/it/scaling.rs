//! Variance scaling (`wind.scale_iec`, TurbSim ScaleIEC) against its definition: `each-point`
//! brings every point to the target sigma, `hub` multiplies every point by the hub point's factor,
//! `none` leaves the synthesis alone; scaling is a constant factor per point (so spectra and
//! coherence keep their shape), and the result does not depend on the thread count.

#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

use windtrain_core::{Progress, with_threads};
use windtrain_wind::*;

/// A small IEC class A field: 5 x 5 points over 40 m (the hub, y = 0 and z = H, is the centre
/// node), 60 s at 0.25 s.
fn iec(scale_iec: ScaleIec) -> WindConfig {
    WindConfig {
        grid_ny: 5,
        grid_nz: 5,
        grid_width_m: 40.0,
        grid_height_m: 40.0,
        duration_s: 60.0,
        dt_s: 0.25,
        seed: 3,
        spectrum: SpectrumModel::Iec,
        coherence: CoherenceModel::Iec,
        turbulence_level: TurbulenceLevel::IecClass { class: IecClass::A },
        scale_iec,
        ..WindConfig::default()
    }
}

fn std(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Series of component `c` at grid point `p` (= iy nz + iz).
fn series(f: &WindField, c: usize, p: usize) -> Vec<f64> {
    let [_, nt, ny, nz] = f.shape();
    let d = f.fluctuations();
    (0..nt)
        .map(|t| d[(c * nt + t) * ny * nz + p] as f64)
        .collect()
}

fn extra_series(f: &WindField, c: usize, j: usize) -> Vec<f64> {
    let nt = f.shape()[1];
    let nx = f.extra_points_m().len();
    let d = f.extra_fluctuations();
    (0..nt).map(|t| d[(c * nt + t) * nx + j] as f64).collect()
}

fn generate_ok(cfg: &WindConfig) -> WindField {
    generate(cfg, &Progress::new()).unwrap()
}

// Tolerance: values are stored as f32 after the f64 multiply, so each value carries a relative
// rounding of at most 6e-8 and a sample sigma of 240 of them about 1e-7; 1e-5 leaves a margin of
// 100 and is still far below any seed-to-seed spread (~10 %).
const REL: f64 = 1e-5;

#[test]
fn each_point_brings_every_point_to_the_target() {
    for tower_points in [0, 2] {
        let cfg = WindConfig {
            hub_point: true,
            tower_points,
            ..iec(ScaleIec::EachPoint)
        };
        let f = generate_ok(&cfg);
        let target = f.report().target_sigma_m_s;
        // IEC NTM class A at 11 m/s: sigma_u = 0.16 (0.75 * 11 + 5.6) = 2.216 m/s; v, w 0.8, 0.5.
        assert!((target[0] - 0.16 * (0.75 * 11.0 + 5.6)).abs() < 1e-12);
        assert!((target[1] / target[0] - 0.8).abs() < 1e-12);
        assert!((target[2] / target[0] - 0.5).abs() < 1e-12);
        for c in 0..3 {
            for p in 0..25 {
                let s = std(&series(&f, c, p));
                assert!((s / target[c] - 1.0).abs() < REL, "c{c} p{p}: {s}");
            }
            for j in 0..f.extra_points_m().len() {
                let s = std(&extra_series(&f, c, j));
                assert!((s / target[c] - 1.0).abs() < REL, "c{c} extra {j}: {s}");
            }
        }
        let r = &f.report().scaling;
        assert_eq!(r.mode, ScaleIec::EachPoint);
        for c in 0..3 {
            assert!((r.hub_sigma_after_m_s[c] / target[c] - 1.0).abs() < REL);
            assert!(r.factor_min[c] <= r.factor_max[c]);
        }
        assert!(f.report().warnings.is_empty(), "{:?}", f.report().warnings);
    }
}

#[test]
fn hub_mode_scales_all_points_by_the_hub_factor() {
    // With and without a separate hub point: the 5 x 5 grid has its centre node at the hub, so
    // without a hub point the bilinear hub series is that node (point 2 * 5 + 2 = 12).
    for (hub_point, hub_p) in [(false, Some(12)), (true, None)] {
        let raw = generate_ok(&WindConfig {
            hub_point,
            ..iec(ScaleIec::None)
        });
        let f = generate_ok(&WindConfig {
            hub_point,
            ..iec(ScaleIec::Hub)
        });
        let target = f.report().target_sigma_m_s;
        for c in 0..3 {
            let hub_sigma = match hub_p {
                Some(p) => std(&series(&f, c, p)),
                None => std(&extra_series(&f, c, 0)),
            };
            assert!(
                (hub_sigma / target[c] - 1.0).abs() < REL,
                "c{c}: {hub_sigma}"
            );
            let before = match hub_p {
                Some(p) => std(&series(&raw, c, p)),
                None => std(&extra_series(&raw, c, 0)),
            };
            let k = target[c] / before;
            let r = &f.report().scaling;
            assert!((r.factor_min[c] / k - 1.0).abs() < 1e-12);
            assert!((r.factor_max[c] / k - 1.0).abs() < 1e-12);
            assert!((r.hub_sigma_before_m_s[c] / before - 1.0).abs() < 1e-12);
            // Every value is the unscaled one times the one factor (to f32 rounding), so the
            // sigma ratios between points are kept.
            for p in 0..25 {
                let (a, b) = (series(&f, c, p), series(&raw, c, p));
                for (x, y) in a.iter().zip(&b) {
                    assert!(
                        (x - k * y).abs() <= 1e-6 * (k * y).abs() + 1e-9,
                        "c{c} p{p}"
                    );
                }
                let ratio = std(&a) / std(&b);
                assert!((ratio / k - 1.0).abs() < REL, "c{c} p{p}");
            }
        }
    }
}

#[test]
fn none_leaves_the_synthesis_unchanged_and_reports_the_achieved_sigma() {
    let a = generate_ok(&iec(ScaleIec::None));
    let default_mode = generate_ok(&WindConfig {
        ..iec(ScaleIec::default())
    });
    assert_eq!(ScaleIec::default(), ScaleIec::None);
    assert!(
        a.fluctuations()
            .iter()
            .zip(default_mode.fluctuations())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    let r = &a.report().scaling;
    for c in 0..3 {
        assert_eq!(r.factor_min[c], 1.0);
        assert_eq!(r.factor_max[c], 1.0);
        assert_eq!(r.hub_sigma_before_m_s[c], r.hub_sigma_after_m_s[c]);
        let s = std(&series(&a, c, 12));
        assert!((r.hub_sigma_before_m_s[c] / s - 1.0).abs() < 1e-12);
    }
}

#[test]
fn scaling_is_a_constant_factor_per_point_so_the_spectrum_keeps_its_shape() {
    // Each point's periodogram of the scaled field is the unscaled one times the square of one
    // factor at every frequency: checked on the series themselves (x_scaled(t) / x(t) constant),
    // which is the stronger statement, and on the DFT magnitudes of one point.
    let raw = generate_ok(&iec(ScaleIec::None));
    let f = generate_ok(&iec(ScaleIec::EachPoint));
    for c in 0..3 {
        for p in 0..25 {
            let (a, b) = (series(&f, c, p), series(&raw, c, p));
            let k = std(&a) / std(&b);
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    (x - k * y).abs() <= 1e-6 * (k * y).abs() + 1e-9,
                    "c{c} p{p}"
                );
            }
        }
        let (a, b) = (series(&f, c, 7), series(&raw, c, 7));
        let k2 = (std(&a) / std(&b)).powi(2);
        let n = a.len();
        let amax = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for m in 1..n / 2 {
            let dft = |x: &[f64]| {
                let (mut re, mut im) = (0.0, 0.0);
                for (t, v) in x.iter().enumerate() {
                    let ph = std::f64::consts::TAU * (m * t) as f64 / n as f64;
                    re += v * ph.cos();
                    im -= v * ph.sin();
                }
                re * re + im * im
            };
            let (pa, pb) = (dft(&a).sqrt(), dft(&b).sqrt());
            // |A| - k |B| is bounded by the DFT of the f32 rounding of the scaled series: at
            // most n max|x| 2^-24 by the triangle inequality (the f64 DFT adds ~1e-13).
            let bound = n as f64 * amax * 6e-8 + 1e-10;
            assert!((pa - k2.sqrt() * pb).abs() <= bound, "c{c} line {m}");
        }
    }
}

#[test]
fn scaled_fields_are_bit_identical_for_any_thread_count() {
    for mode in [ScaleIec::Hub, ScaleIec::EachPoint] {
        let cfg = WindConfig {
            hub_point: mode == ScaleIec::Hub,
            ..iec(mode)
        };
        let runs: Vec<(Vec<f32>, Vec<f32>)> = [1, 2, 3]
            .iter()
            .map(|&t| {
                let f = with_threads(Some(t), || generate(&cfg, &Progress::new())).unwrap();
                (f.fluctuations().to_vec(), f.extra_fluctuations().to_vec())
            })
            .collect();
        for r in &runs[1..] {
            assert!(
                r.0.iter()
                    .zip(&runs[0].0)
                    .chain(r.1.iter().zip(&runs[0].1))
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{mode:?}"
            );
        }
    }
}

#[test]
fn a_short_field_below_its_target_warns_and_names_the_remedy() {
    // 60 s: the Kaimal u spectrum (L_u = 340 m, 11 m/s) holds a large share of its variance
    // below 1/60 Hz, so the band-limited sigma_u is well below the full target.
    let f = generate_ok(&iec(ScaleIec::None));
    let r = f.report();
    let limit = 1.0 - windtrain_wind::scaling::SIGMA_SHORTFALL_WARNING;
    assert!(r.band_sigma_hub_m_s[0] < 0.9 * r.target_sigma_m_s[0]);
    println!(
        "hub sigma_u {} of target {} (band-limited {})",
        r.scaling.hub_sigma_after_m_s[0], r.target_sigma_m_s[0], r.band_sigma_hub_m_s[0]
    );
    // This seed's hub sigma_u is below the warning limit (printed above; the test fails loudly
    // if a change of the synthesis moves it).
    assert!(r.scaling.hub_sigma_after_m_s[0] < limit * r.target_sigma_m_s[0]);
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    assert!(r.warnings[0].contains("scale_iec"), "{}", r.warnings[0]);
    assert!(
        r.warnings[0].contains("below the target"),
        "{}",
        r.warnings[0]
    );
    // The same field scaled does not warn.
    let g = generate_ok(&iec(ScaleIec::Hub));
    assert!(g.report().warnings.is_empty());
    // The config names: kebab-case like every other enum here, plus TurbSim-minded snake case.
    for (text, mode) in [
        ("\"none\"", ScaleIec::None),
        ("\"hub\"", ScaleIec::Hub),
        ("\"each-point\"", ScaleIec::EachPoint),
        ("\"each_point\"", ScaleIec::EachPoint),
    ] {
        let c: WindConfig = windtrain_core::load(None, &[format!("scale_iec={text}")]).unwrap();
        assert_eq!(c.scale_iec, mode);
    }
    let e = windtrain_core::load::<WindConfig>(None, &["scale_iec=\"2\"".into()]).unwrap_err();
    assert!(e.to_string().contains("scale_iec"), "{e}");
}
