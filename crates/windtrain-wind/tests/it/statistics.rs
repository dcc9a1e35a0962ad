//! Ensemble statistics of generated fields against the target spectra and coherence.
//!
//! Every target below is computed from the model formulas (spectrum.rs, coherence.rs; their closed
//! forms are unit-tested separately), never from the generator's output. Tolerances come from the
//! estimator's variance:
//! - a Fourier coefficient is y_k = sum_j w_j e^{i phi_j} with sum |w_j|^2 = 1 and independent
//!   uniform phases, so E|y|^2 = 1 and Var|y|^2 = 1 - sum |w_j|^4 <= 1. A time variance
//!   sum_k s_k |y_k|^2 (s_k = S(f_k) df) therefore has std <= sqrt(sum s_k^2); averaging M seeds
//!   divides by sqrt(M). We allow 4 such standard deviations.
//! - periodogram ratios |y_k|^2 have relative std <= 1; a mean of B lines x M seeds has std
//!   <= 1/sqrt(B M).
//! - a co-coherence estimated from K independent complex samples has std ~ (1 - g^2)
//!   / sqrt(2K) for the real part when the quad-coherence is zero (Carter et al. 1973, Gaussian
//!   samples); we allow 4 of those plus 2/K for the ratio bias.

#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

use num_complex::Complex64;
use realfft::RealFftPlanner;
use windtrain_core::Progress;
use windtrain_wind::coherence::Coherence;
use windtrain_wind::*;

const SEEDS: u64 = 48;

fn base() -> WindConfig {
    WindConfig {
        grid_ny: 5,
        grid_nz: 5,
        grid_width_m: 20.0,
        grid_height_m: 20.0,
        duration_s: 204.8,
        dt_s: 0.1,
        ..WindConfig::default()
    }
}

/// Fourier coefficients X_k (k = 0..nt/2) of every node and component: [c][p][k], with the
/// synthesis convention x_n = sum_k X_k e^{+2 pi i k n / nt} (so X_k = FFT(x)_k / nt).
fn coefficients(f: &WindField) -> Vec<Vec<Vec<Complex64>>> {
    let [_, nt, ny, nz] = f.shape();
    let n = ny * nz;
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(nt);
    let d = f.fluctuations();
    (0..3)
        .map(|c| {
            (0..n)
                .map(|p| {
                    let mut x: Vec<f64> = (0..nt).map(|t| d[(c * nt + t) * n + p] as f64).collect();
                    let mut out = fft.make_output_vec();
                    fft.process(&mut x, &mut out).unwrap();
                    out.iter().map(|v| v / nt as f64).collect()
                })
                .collect()
        })
        .collect()
}

fn ensemble(cfg: &WindConfig) -> Vec<WindField> {
    (0..SEEDS)
        .map(|s| {
            let c = WindConfig {
                seed: 1000 + s,
                ..cfg.clone()
            };
            generate(&c, &Progress::new()).unwrap()
        })
        .collect()
}

fn df(cfg: &WindConfig) -> f64 {
    1.0 / (cfg.n_steps() as f64 * cfg.dt_s)
}

fn kmax(cfg: &WindConfig) -> usize {
    cfg.n_steps() / 2 - 1
}

#[test]
fn variance_spectrum_and_uw_match_targets_kronecker_path() {
    let cfg = base();
    let fields = ensemble(&cfg);
    assert_eq!(fields[0].report().path.name(), "kronecker");
    let sp = Spectra::new(&cfg);
    let (nz, df, km) = (cfg.grid_nz, df(&cfg), kmax(&cfg));
    let z = fields[0].z_m().to_vec();
    let coefs: Vec<_> = fields.iter().map(coefficients).collect();
    let m = SEEDS as f64;
    for (iz, &zz) in z.iter().enumerate() {
        let s: Vec<[f64; 3]> = (1..=km)
            .map(|k| [0, 1, 2].map(|c| sp.psd(c, k as f64 * df, zz) * df))
            .collect();
        for c in 0..3 {
            let target: f64 = s.iter().map(|v| v[c]).sum();
            let sd = (s.iter().map(|v| v[c] * v[c]).sum::<f64>() / m).sqrt();
            for iy in 0..cfg.grid_ny {
                let p = iy * nz + iz;
                // Time variance = sum_k 2 |X_k|^2 (Parseval; DC is zero).
                let est: f64 = coefs
                    .iter()
                    .map(|x| x[c][p].iter().map(|v| 2.0 * v.norm_sqr()).sum::<f64>())
                    .sum::<f64>()
                    / m;
                assert!(
                    (est - target).abs() < 4.0 * sd,
                    "var c{c} z{zz}: {est} vs {target} (sd {sd})"
                );
            }
        }
        // <u'w'> at the centre column against the band integral of Co_uw.
        let co: Vec<f64> = (1..=km).map(|k| sp.co_uw(k as f64 * df, zz) * df).collect();
        let target: f64 = co.iter().sum();
        let sd = (s.iter().map(|v| v[0] * v[2]).sum::<f64>() / m).sqrt();
        let p = 2 * nz + iz;
        let est: f64 = coefs
            .iter()
            .map(|x| {
                x[0][p]
                    .iter()
                    .zip(&x[2][p])
                    .map(|(a, b)| 2.0 * (a * b.conj()).re)
                    .sum::<f64>()
            })
            .sum::<f64>()
            / m;
        assert!(
            (est - target).abs() < 4.0 * sd,
            "uw z{zz}: {est} vs {target} (sd {sd})"
        );
    }
    // One-point spectra, log-binned (octaves from 4 df to 4 Hz), at the bottom and top rows.
    for &iz in &[0, nz - 1] {
        let mut lo = 4usize;
        while lo * 2 <= km.min((4.0 / df) as usize) {
            let hi = lo * 2;
            for c in 0..3 {
                let mut ratio = 0.0;
                let mut count = 0.0;
                for x in &coefs {
                    for k in lo..hi {
                        let s = sp.psd(c, k as f64 * df, z[iz]);
                        ratio += 2.0 * x[c][2 * nz + iz][k].norm_sqr() / df / s;
                        count += 1.0;
                    }
                }
                let r = ratio / count;
                assert!(
                    (r - 1.0).abs() < 4.0 / count.sqrt(),
                    "psd c{c} z{} band {lo}..{hi}: ratio {r}",
                    z[iz]
                );
            }
            lo = hi;
        }
    }
}

/// Co-coherence of nodes p, q of component c over lines lo..hi, against the model.
fn check_coherence(cfg: &WindConfig, fields: &[WindField], c: usize, pairs: &[(usize, usize)]) {
    let sp = Spectra::new(cfg);
    let coh = Coherence::new(cfg.coherence, cfg.mean_speed_m_s, cfg.hub_height_m);
    let (nz, df) = (cfg.grid_nz, df(cfg));
    let (y, z) = (fields[0].y_m().to_vec(), fields[0].z_m().to_vec());
    let coefs: Vec<_> = fields.iter().map(coefficients).collect();
    for &(p, q) in pairs {
        let (dy, dz) = (y[p / nz] - y[q / nz], z[p % nz] - z[q % nz]);
        for (lo, hi) in [(6usize, 16usize), (16, 36), (36, 60)] {
            let (mut num, mut dp, mut dq) = (0.0, 0.0, 0.0);
            let (mut tn, mut tp, mut tq) = (0.0, 0.0, 0.0);
            for x in &coefs {
                for k in lo..hi {
                    num += (x[c][p][k] * x[c][q][k].conj()).re;
                    dp += x[c][p][k].norm_sqr();
                    dq += x[c][q][k].norm_sqr();
                }
            }
            for k in lo..hi {
                let f = k as f64 * df;
                let (sp_, sq_) = (sp.psd(c, f, z[p % nz]), sp.psd(c, f, z[q % nz]));
                tn += (sp_ * sq_).sqrt() * coh.gamma(c, f, dy, dz);
                tp += sp_;
                tq += sq_;
            }
            let est = num / (dp * dq).sqrt();
            let target = tn / (tp * tq).sqrt();
            let kk = ((hi - lo) as f64) * SEEDS as f64;
            let tol = 4.0 * (1.0 - target * target) / (2.0 * kk).sqrt() + 2.0 / kk;
            assert!(
                (est - target).abs() < tol,
                "{:?} c{c} dy {dy} dz {dz} lines {lo}..{hi}: {est} vs {target} (tol {tol})",
                cfg.coherence
            );
        }
    }
}

#[test]
fn co_coherence_matches_paper_product_and_iec_models() {
    let nz = 5;
    // lateral 1 and 2 steps, vertical 1 step, diagonal (1, 1) and (1, -2), centred nodes.
    let pairs = [
        (2 * nz + 2, 3 * nz + 2),
        (2 * nz + 2, 4 * nz + 2),
        (2 * nz + 2, 2 * nz + 3),
        (2 * nz + 2, 3 * nz + 3),
        (2 * nz + 2, 3 * nz),
    ];
    let cfg = base();
    let fields = ensemble(&cfg);
    for c in 0..3 {
        check_coherence(&cfg, &fields, c, &pairs);
    }
    let iec = WindConfig {
        spectrum: SpectrumModel::Iec,
        coherence: CoherenceModel::Iec,
        turbulence_level: TurbulenceLevel::IecClass { class: IecClass::A },
        ..base()
    };
    let fields = ensemble(&iec);
    assert_eq!(fields[0].report().path.name(), "circulant");
    for c in 0..3 {
        check_coherence(&iec, &fields, c, &pairs);
    }
    let dav = WindConfig {
        coherence: CoherenceModel::PaperDavenport,
        ..base()
    };
    let fields = ensemble(&dav);
    check_coherence(&dav, &fields, 0, &pairs);
    check_coherence(&dav, &fields, 2, &pairs);
}

#[test]
fn variance_matches_target_on_the_circulant_and_dense_fallback_path() {
    // IEC spectrum + IEC coherence: circulant embedding (with padded / dense lines at the lowest
    // frequencies). Same estimator and 4-sigma bound as the Kronecker test above.
    let cfg = WindConfig {
        spectrum: SpectrumModel::Iec,
        coherence: CoherenceModel::Iec,
        turbulence_level: TurbulenceLevel::IecClass { class: IecClass::B },
        ..base()
    };
    let fields = ensemble(&cfg);
    assert_eq!(fields[0].report().path.name(), "circulant");
    let sp = Spectra::new(&cfg);
    let (df, km, m) = (df(&cfg), kmax(&cfg), SEEDS as f64);
    let coefs: Vec<_> = fields.iter().map(coefficients).collect();
    for c in 0..3 {
        let s: Vec<f64> = (1..=km)
            .map(|k| sp.psd(c, k as f64 * df, 83.0) * df)
            .collect();
        let target: f64 = s.iter().sum();
        let sd = (s.iter().map(|v| v * v).sum::<f64>() / m).sqrt();
        for p in 0..cfg.grid_ny * cfg.grid_nz {
            let est: f64 = coefs
                .iter()
                .map(|x| x[c][p].iter().map(|v| 2.0 * v.norm_sqr()).sum::<f64>())
                .sum::<f64>()
                / m;
            assert!(
                (est - target).abs() < 4.0 * sd,
                "var c{c} p{p}: {est} vs {target} (sd {sd})"
            );
        }
    }
}

/// Fourier coefficients of the extra points' series: [c][j][k], same convention as `coefficients`.
fn extra_coefficients(f: &WindField) -> Vec<Vec<Vec<Complex64>>> {
    let nt = f.shape()[1];
    let nx = f.extra_points_m().len();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(nt);
    let d = f.extra_fluctuations();
    (0..3)
        .map(|c| {
            (0..nx)
                .map(|j| {
                    let mut x: Vec<f64> =
                        (0..nt).map(|t| d[(c * nt + t) * nx + j] as f64).collect();
                    let mut out = fft.make_output_vec();
                    fft.process(&mut x, &mut out).unwrap();
                    out.iter().map(|v| v / nt as f64).collect()
                })
                .collect()
        })
        .collect()
}

#[test]
fn hub_and_tower_points_match_target_variance_and_coherence_with_the_grid() {
    // 5 x 4 grid (dz = 5 m, rows at 75.5 .. 90.5 m): the hub (83 m) falls between rows, as on the
    // paper's even 32 x 32 grid, and three tower points sit at 70.5, 65.5, 60.5 m under y = 0.
    let cfg = WindConfig {
        grid_nz: 4,
        grid_height_m: 15.0,
        hub_point: true,
        tower_points: 3,
        ..base()
    };
    let fields = ensemble(&cfg);
    assert_eq!(fields[0].report().path.name(), "dense");
    assert_eq!(fields[0].report().extra_points, 4);
    let pts = fields[0].extra_points_m().to_vec();
    assert_eq!(pts[0], [0.0, 83.0]);
    assert_eq!(fields[0].tower_range(), 1..4);
    let sp = Spectra::new(&cfg);
    let (df, km, m) = (df(&cfg), kmax(&cfg), SEEDS as f64);
    let xc: Vec<_> = fields.iter().map(extra_coefficients).collect();
    // Variance at each extra point against the band integral of the target spectrum at its own
    // height (same estimator and 4-sigma bound as the Kronecker test).
    for (j, &[_, z]) in pts.iter().enumerate() {
        for c in 0..3 {
            let s: Vec<f64> = (1..=km).map(|k| sp.psd(c, k as f64 * df, z) * df).collect();
            let target: f64 = s.iter().sum();
            let sd = (s.iter().map(|v| v * v).sum::<f64>() / m).sqrt();
            let est: f64 = xc
                .iter()
                .map(|x| x[c][j].iter().map(|v| 2.0 * v.norm_sqr()).sum::<f64>())
                .sum::<f64>()
                / m;
            assert!(
                (est - target).abs() < 4.0 * sd,
                "extra point {j} (z {z}) c{c}: {est} vs {target} (sd {sd})"
            );
        }
    }
    // Co-coherence of the top tower point with the grid node above it (iy = 2, iz = 0: y = 0,
    // z = 75.5 m, dz = 5 m) and of the hub point with the node 2.5 m below it, against the model
    // (same estimator and bound as `check_coherence`).
    let coh = Coherence::new(cfg.coherence, cfg.mean_speed_m_s, cfg.hub_height_m);
    let gc: Vec<_> = fields.iter().map(coefficients).collect();
    let nz = cfg.grid_nz;
    let z = fields[0].z_m().to_vec();
    for (j, iz) in [(1usize, 0usize), (0, 1)] {
        let p = 2 * nz + iz;
        let (zp, zq) = (z[iz], pts[j][1]);
        for c in 0..3 {
            for (lo, hi) in [(6usize, 16usize), (16, 36), (36, 60)] {
                let (mut num, mut dp, mut dq) = (0.0, 0.0, 0.0);
                let (mut tn, mut tp, mut tq) = (0.0, 0.0, 0.0);
                for (g, x) in gc.iter().zip(&xc) {
                    for k in lo..hi {
                        num += (g[c][p][k] * x[c][j][k].conj()).re;
                        dp += g[c][p][k].norm_sqr();
                        dq += x[c][j][k].norm_sqr();
                    }
                }
                for k in lo..hi {
                    let f = k as f64 * df;
                    let (a, b) = (sp.psd(c, f, zp), sp.psd(c, f, zq));
                    tn += (a * b).sqrt() * coh.gamma(c, f, 0.0, zp - zq);
                    tp += a;
                    tq += b;
                }
                let est = num / (dp * dq).sqrt();
                let target = tn / (tp * tq).sqrt();
                let kk = ((hi - lo) as f64) * m;
                let tol = 4.0 * (1.0 - target * target) / (2.0 * kk).sqrt() + 2.0 / kk;
                assert!(
                    (est - target).abs() < tol,
                    "extra {j} vs node z {zp} c{c} lines {lo}..{hi}: {est} vs {target} (tol {tol})"
                );
            }
        }
    }
}
