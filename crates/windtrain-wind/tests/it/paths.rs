//! Factorisation paths against the dense reference, reproducibility across thread counts, and the
//! mean flow (shear, tower shadow) against eqs. 30 and 35 in closed form.

#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

use num_complex::Complex64;
use windtrain_core::{Progress, with_threads};
use windtrain_wind::circulant::{Embedding, min_eigenvalue};
use windtrain_wind::coherence::Coherence;
use windtrain_wind::*;

fn small() -> WindConfig {
    WindConfig {
        grid_ny: 4,
        grid_nz: 5,
        grid_width_m: 30.0,
        grid_height_m: 24.0,
        duration_s: 51.2,
        dt_s: 0.1,
        seed: 7,
        ..WindConfig::default()
    }
}

#[test]
fn kronecker_path_equals_dense_path() {
    // chol(Ry (x) Rz) = chol(Ry) (x) chol(Rz) and the uw weights solve the same triangular system,
    // so with the same phases both paths give the same field; only f32 storage (6e-8 relative)
    // and factorisation round-off (~1e-14) differ: 1e-5 m/s is ~100x the f32 resolution of ~2 m/s.
    for coherence in [CoherenceModel::PaperProduct, CoherenceModel::None] {
        let a = generate(
            &WindConfig {
                coherence,
                ..small()
            },
            &Progress::new(),
        )
        .unwrap();
        let b = generate(
            &WindConfig {
                coherence,
                factorisation: FactorisationPath::Dense,
                ..small()
            },
            &Progress::new(),
        )
        .unwrap();
        assert_ne!(a.report().path.name(), "dense");
        assert_eq!(b.report().path.name(), "dense");
        let d = a
            .fluctuations()
            .iter()
            .zip(b.fluctuations())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0_f32, f32::max);
        assert!(d < 1e-5, "{coherence:?}: max difference {d}");
    }
}

#[test]
fn circulant_factor_reproduces_the_dense_coherence_matrix() {
    // For the IEC and Davenport coherences on a 6 x 5 grid, the covariance of the circulant
    // sampler restricted to the grid, sum_m (lambda_m / M) F_pm conj(F_qm), must equal the dense
    // coherence matrix entry by entry (exact method: round-off only, 1e-10).
    let (ny, nz, d) = (6usize, 5usize, 4.0);
    for model in [CoherenceModel::Iec, CoherenceModel::PaperDavenport] {
        let coh = Coherence::new(model, 11.0, 83.0);
        // (At the lowest frequencies the embedding can stay indefinite; generate() then pads or
        // falls back to dense, which the statistical tests cover.)
        for f in [0.3, 1.0, 3.0] {
            let e = Embedding::new(4 * (ny - 1), 4 * (nz - 1));
            for c in [0usize, 2] {
                let lam = e.eigenvalues(|a, b| coh.gamma(c, f, a as f64 * d, b as f64 * d));
                assert!(min_eigenvalue(&lam) > -1e-8, "{model:?} {f}");
                let m = e.len();
                let cols: Vec<Vec<Complex64>> = (0..m)
                    .map(|k| {
                        let mut v = vec![Complex64::new(0.0, 0.0); m];
                        v[k] = Complex64::new((lam[k].max(0.0) / m as f64).sqrt(), 0.0);
                        e.fft2(&mut v);
                        v
                    })
                    .collect();
                for p in 0..ny * nz {
                    for q in [0, 7, 29] {
                        let (pi, qi) = ((p / nz) * e.mz + p % nz, (q / nz) * e.mz + q % nz);
                        let s: Complex64 = cols.iter().map(|v| v[pi] * v[qi].conj()).sum();
                        let dy = ((p / nz) as f64 - (q / nz) as f64) * d;
                        let dz = ((p % nz) as f64 - (q % nz) as f64) * d;
                        let want = coh.gamma(c, f, dy, dz);
                        assert!((s.re - want).abs() < 1e-10 && s.im.abs() < 1e-10);
                    }
                }
            }
        }
    }
}

#[test]
fn same_seed_same_field_for_any_thread_count() {
    for coherence in [CoherenceModel::PaperProduct, CoherenceModel::Iec] {
        let cfg = WindConfig {
            coherence,
            ..small()
        };
        let runs: Vec<Vec<f32>> = [1, 2, 3]
            .iter()
            .map(|&t| {
                with_threads(Some(t), || generate(&cfg, &Progress::new()))
                    .unwrap()
                    .fluctuations()
                    .to_vec()
            })
            .collect();
        for r in &runs[1..] {
            assert!(
                r.iter()
                    .zip(&runs[0])
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{coherence:?}"
            );
        }
        let other = generate(
            &WindConfig {
                seed: 8,
                ..cfg.clone()
            },
            &Progress::new(),
        )
        .unwrap();
        assert_ne!(other.fluctuations(), &runs[0][..]);
    }
}

#[test]
fn mean_profile_is_the_power_law_and_turbulence_has_zero_mean() {
    // DC is not synthesised, so the time mean of each node's fluctuation is zero up to the f32
    // rounding of nt samples (~1e-6 m/s); the total's mean is then eq. 30 at the node.
    let cfg = WindConfig {
        tower_shadow: false,
        ..small()
    };
    let f = generate(&cfg, &Progress::new()).unwrap();
    let nt = f.shape()[1];
    for &y in f.y_m() {
        for &z in f.z_m() {
            let m: f64 = (0..nt)
                .map(|k| f.velocity(y, z, k as f64 * cfg.dt_s)[0])
                .sum::<f64>()
                / nt as f64;
            let want = 11.0 * (z / 83.0_f64).powf(0.2);
            assert!((m - want).abs() < 1e-5, "z {z}: {m} vs {want}");
        }
    }
}

#[test]
fn tower_shadow_deficit_matches_eq35_at_query_points() {
    // Turbulence off: the field is pure mean flow, so velocity() must be eq. 30 x (1 + eq. 35)
    // exactly, at points that are not grid nodes.
    let cfg = WindConfig {
        turbulence: false,
        ..WindConfig::default()
    };
    let f = generate(&cfg, &Progress::new()).unwrap();
    assert!(!f.has_turbulence());
    assert_eq!(f.report().path.name(), "none");
    let (l, h) = (3.3_f64, 83.0);
    for (y, z) in [
        (0.0, 50.0),
        (1.7, 60.3),
        (-2.9, 75.0),
        (6.0, 45.0),
        (0.0, 90.0),
    ] {
        let rt = 2.0 + (1.0 - 2.0) * z / h;
        let eta = if z < h {
            rt * rt * (y * y - l * l) / (y * y + l * l).powi(2)
        } else {
            0.0
        };
        let want = 11.0 * (z / h).powf(0.2) * (1.0 + eta);
        let v = f.velocity(y, z, 3.7);
        assert!((v[0] - want).abs() < 1e-12 && v[1] == 0.0 && v[2] == 0.0);
        assert_eq!(f.mean_flow().mean_u_m_s(y, z), v[0]);
    }
    // Directly behind the tower the deficit is r_t^2 / l^2 (9 % at r_t = 1 m).
    let no_shear = MeanFlow {
        wind_shear: false,
        ..*f.mean_flow()
    };
    assert!((no_shear.mean_u_m_s(0.0, h - 1e-9) - 11.0 * (1.0 - 1.0 / (l * l))).abs() < 1e-6);
}

#[test]
fn interpolation_is_exact_at_nodes_and_linear_between() {
    let f = generate(&small(), &Progress::new()).unwrap();
    let (y, z) = (f.y_m().to_vec(), f.z_m().to_vec());
    let dt = f.dt_s();
    let [_, nt, ny, nz] = f.shape();
    let d = f.fluctuations();
    let at =
        |c: usize, k: usize, iy: usize, iz: usize| d[((c * nt + k) * ny + iy) * nz + iz] as f64;
    let u = f.fluctuation(y[1], z[2], 5.0 * dt);
    assert!((u[0] - at(0, 5, 1, 2)).abs() < 1e-12);
    // Midpoint in time and space is the average of the 8 surrounding samples.
    let m = f.fluctuation(0.5 * (y[1] + y[2]), 0.5 * (z[2] + z[3]), 5.5 * dt);
    let mut avg = 0.0;
    for k in [5, 6] {
        for iy in [1, 2] {
            for iz in [2, 3] {
                avg += at(2, k, iy, iz) / 8.0;
            }
        }
    }
    assert!((m[2] - avg).abs() < 1e-9);
    // Periodic in time with period nt dt.
    let a = f.fluctuation(y[0], z[0], 1.234);
    let b = f.fluctuation(y[0], z[0], 1.234 + nt as f64 * dt);
    assert!((a[1] - b[1]).abs() < 1e-9);
}

#[test]
fn refuses_fields_over_the_memory_limit_with_the_estimate() {
    let cfg = WindConfig {
        memory_limit_mib: 10.0,
        ..WindConfig::default()
    };
    let e = generate(&cfg, &Progress::new()).unwrap_err();
    assert!(matches!(e, WindError::TooLarge { .. }), "{e}");
    assert!(e.to_string().contains("MiB"), "{e}");
}

#[test]
fn cancellation_stops_generation() {
    let p = Progress::new();
    p.cancel();
    let e = generate(&small(), &p).unwrap_err();
    assert!(matches!(e, WindError::Cancelled(_)));
}

/// FNV-1a over the little-endian bytes of the f32 fluctuations.
fn fnv(d: &[f32]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for v in d {
        for b in v.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
    }
    h
}

#[test]
fn fields_without_extra_points_are_bit_identical_to_before_hub_and_tower_points() {
    // Fingerprints printed by commit d1eb877 (before hub/tower points existed) for these exact
    // configurations: adding the extra-point machinery must not change one bit when it is off.
    let base = WindConfig {
        grid_ny: 5,
        grid_nz: 4,
        grid_width_m: 20.0,
        grid_height_m: 15.0,
        duration_s: 25.6,
        dt_s: 0.1,
        ..WindConfig::default()
    };
    let cases = [
        (base.clone(), "kronecker", 0xe37bc0bd6ec8c443_u64),
        (
            WindConfig {
                factorisation: FactorisationPath::Dense,
                ..base.clone()
            },
            "dense",
            0xe37bc0bd6ec8c443,
        ),
        (
            WindConfig {
                spectrum: SpectrumModel::Iec,
                coherence: CoherenceModel::Iec,
                turbulence_level: TurbulenceLevel::IecClass { class: IecClass::A },
                ..base.clone()
            },
            "circulant",
            0x37301b17007be585,
        ),
        (
            WindConfig {
                coherence: CoherenceModel::None,
                ..base.clone()
            },
            "diagonal",
            0x24bd8f8cbcd2e481,
        ),
    ];
    for (cfg, path, want) in cases {
        let f = generate(&cfg, &Progress::new()).unwrap();
        assert_eq!(f.report().path.name(), path);
        assert_eq!(f.report().extra_points, 0);
        assert!(f.extra_fluctuations().is_empty());
        assert_eq!(fnv(f.fluctuations()), want, "{path}");
    }
}

#[test]
fn field_from_user_fluctuations_answers_like_the_generated_one() {
    let cfg = small();
    let g = generate(&cfg, &Progress::new()).unwrap();
    let u = WindField::from_fluctuations(&cfg, g.fluctuations().to_vec()).unwrap();
    assert_eq!(u.report().path.name(), "user");
    assert_eq!(u.shape(), g.shape());
    // Same data and same mean flow: identical answers everywhere (interpolation is the same code).
    for (y, z, t) in [(0.0, 83.0, 0.0), (-7.3, 75.1, 3.33), (14.0, 94.9, 50.0)] {
        assert_eq!(u.velocity(y, z, t), g.velocity(y, z, t));
    }
    // Wrong length, non-finite values and a mean-only config are errors naming the argument.
    let n = g.fluctuations().len();
    for (bad, arg) in [
        (g.fluctuations()[..n - 1].to_vec(), "fluct"),
        (
            {
                let mut v = g.fluctuations().to_vec();
                v[17] = f32::NAN;
                v
            },
            "fluct",
        ),
    ] {
        match WindField::from_fluctuations(&cfg, bad) {
            Err(WindError::InvalidArgument { argument, .. }) => assert_eq!(argument, arg),
            other => panic!("{other:?}"),
        }
    }
    let off = WindConfig {
        turbulence: false,
        ..cfg.clone()
    };
    let e = WindField::from_fluctuations(&off, Vec::new()).unwrap_err();
    assert!(e.to_string().contains("`cfg`"), "{e}");
    let bad_cfg = WindConfig { dt_s: -1.0, ..cfg };
    let e = WindField::from_fluctuations(&bad_cfg, Vec::new()).unwrap_err();
    assert!(e.to_string().contains("dt_s"), "{e}");
}
