//! The exact discretisation (`integrator = "exact"`, src/discrete.rs) against the RK4 reference
//! under a turbulent torque, and against closed forms: the free decay of one damped mode and the
//! static solution under a constant torque. Short runs (a few simulated seconds) so the RK4
//! reference stays cheap in debug builds.

#![allow(missing_docs, clippy::unwrap_used)]

use nalgebra::{Complex, DMatrix, Schur};
use windtrain_core::{Progress, Validate};
use windtrain_gear::discrete::{SL_POINTS_PER_PERIOD, exact_step, exact_unsupported};
use windtrain_gear::*;

/// A turbulent-looking carrier torque sampled at the aero step (0.01 s): mean `mean`, a sum of
/// 60 sinusoids from 0.02 to 5 Hz with a Kaimal-like amplitude roll-off and fixed pseudo-random
/// phases (about 12 % standard deviation), plus a 3P line at 0.55 Hz.
pub fn turbulent_torque(mean: f64, duration_s: f64) -> TorqueSeries {
    let dt = 0.01;
    let n = (duration_s / dt).round() as usize + 2;
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let lines: Vec<(f64, f64, f64)> = (0..60)
        .map(|k| {
            let f = 0.02 * (250f64).powf(k as f64 / 59.0);
            let amp = 1.0 / (1.0 + 6.0 * f).powf(5.0 / 6.0);
            (f, amp, 2.0 * std::f64::consts::PI * rnd())
        })
        .collect();
    let norm = (lines.iter().map(|l| 0.5 * l.1 * l.1).sum::<f64>()).sqrt();
    let time_s: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let torque_n_m = time_s
        .iter()
        .map(|&t| {
            let turb: f64 = lines
                .iter()
                .map(|&(f, a, p)| a * (2.0 * std::f64::consts::PI * f * t + p).sin())
                .sum();
            mean * (1.0 + 0.12 * turb / norm + 0.02 * (2.0 * std::f64::consts::PI * 0.55 * t).sin())
        })
        .collect();
    TorqueSeries { time_s, torque_n_m }
}

fn sims(duration_s: f64, transient_s: f64, rate: f64) -> (GearSimConfig, GearSimConfig) {
    let rk4 = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s,
        transient_s,
        output_rate_hz: rate,
        ..Default::default()
    };
    let exact = GearSimConfig {
        integrator: GearIntegrator::Exact,
        ..rk4.clone()
    };
    (rk4, exact)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Largest |a - b| over every mesh-force series, relative to the largest force.
fn mesh_force_gap(a: &GearRun, b: &GearRun) -> f64 {
    let scale = a
        .mesh_force_n
        .iter()
        .map(|f| max_abs(f))
        .fold(0.0, f64::max);
    let gap = a
        .mesh_force_n
        .iter()
        .zip(&b.mesh_force_n)
        .map(|(fa, fb)| {
            fa.iter()
                .zip(fb)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        })
        .fold(0.0, f64::max);
    gap / scale
}

/// Both integrators on one case; returns (rk4, exact).
fn both(cfg: &GearboxConfig, torque: &TorqueSeries, duration_s: f64) -> (GearRun, GearRun) {
    let m = GearModel::new(cfg).unwrap();
    let (s_rk4, s_ex) = sims(duration_s, 1.0, 200.0);
    let a = simulate(&m, torque, &s_rk4, &Progress::new()).unwrap();
    let b = simulate(&m, torque, &s_ex, &Progress::new()).unwrap();
    (a, b)
}

#[test]
fn exact_matches_rk4_on_load_sharing_under_turbulent_torque() {
    // Stiff central supports (5e9 N/m) and a 50 um pin error make SL - 1 about 0.07 (3e-3
    // with the default floating sun), so the comparison sees the sharing and not only its unit
    // mean. The issue's tolerance is 0.1 % on SL; the methods differ by RK4's truncation (h^4
    // at 1.2e-5 s), by the exact step's sampling of the eq. 40 maximum (1.25 ms, 42 points per
    // mesh period; seen: 2e-5 of SL) and by the first-order hold between torque samples (exact
    // here: 0.01 s is 8 steps).
    let cfg = GearboxConfig {
        sun_support_n_per_m: 5e9,
        ring_support_n_per_m: 5e9,
        carrier_support_n_per_m: 5e9,
        planet_support_n_per_m: 1e9,
        planet_position_error_m: vec![50e-6, 0.0, 0.0],
        ..Default::default()
    };
    let torque = turbulent_torque(0.8 * cfg.nominal_carrier_torque_n_m(), 3.0);
    let (a, b) = both(&cfg, &torque, 3.0);
    eprintln!(
        "steps: rk4 {} of {:.3e} s, exact {} of {:.3e} s",
        a.step_count, a.step_s, b.step_count, b.step_s
    );
    assert!(b.step_count * 10 < a.step_count);
    for ((k, s, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        let rel = (y - x).abs() / x;
        eprintln!("SL {k:?} {s:?}: rk4 {x:.6} exact {y:.6}, rel {rel:.2e}");
        assert!(rel < 1e-3, "{k:?} {s:?}: {x} vs {y}");
        assert!(*x > 1.01, "the case must share unequally: {x}");
    }
    for ((_, _, x), (_, _, y)) in a.peak_to_peak.iter().zip(b.peak_to_peak.iter()) {
        assert!(
            (x - y).abs() < 1e-3 * x.max(1e-3),
            "peak-to-peak {x} vs {y}"
        );
    }
    let gap = mesh_force_gap(&a, &b);
    eprintln!("mesh forces: max gap / max force {gap:.2e}");
    // Same trajectory at the output samples, far inside the 0.1 % of the issue.
    assert!(gap < 1e-4, "{gap}");
}

#[test]
fn exact_matches_rk4_with_the_drivetrain_boundary_condition() {
    // (b): rotor and generator inertias, constant generator reference torque (f_0 input) and
    // the rigid-body speed kept.
    let cfg = GearboxConfig {
        boundary_condition: BoundaryCondition::Drivetrain,
        ..Default::default()
    };
    let torque = turbulent_torque(0.8 * cfg.nominal_carrier_torque_n_m(), 2.5);
    let (a, b) = both(&cfg, &torque, 2.5);
    for ((_, _, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        assert!((y - x).abs() < 1e-3 * x, "{x} vs {y}");
    }
    let gap = mesh_force_gap(&a, &b);
    eprintln!("drivetrain mesh forces: max gap / max force {gap:.2e}");
    assert!(gap < 1e-4, "{gap}");
    let rotor = a
        .dof_names
        .iter()
        .position(|d| d.contains("rotor"))
        .unwrap();
    let ga = max_abs(&a.displacement[rotor]);
    let gb = a.displacement[rotor]
        .iter()
        .zip(&b.displacement[rotor])
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(gb < 1e-4 * ga.max(1e-12), "rotor angle {gb} of {ga}");
}

#[test]
fn exact_matches_rk4_with_every_linear_error_source_on() {
    // The error sources that keep the model linear and time-invariant in its matrices: run-out
    // of every member (three more sinusoids, at the members' carrier-frame speeds), radial and
    // tangential pin errors and tooth-thickness offsets (constant forcing), the herringbone tie
    // (springs) and the carrier-frame gyroscopic and centripetal terms (constant G, K_Omega).
    let cfg = GearboxConfig {
        sun_eccentricity_m: Some(10e-6),
        planet_eccentricity_m: vec![5e-6, 0.0, 8e-6],
        ring_eccentricity_m: Some(15e-6),
        planet_position_error_m: vec![20e-6, 0.0, -10e-6],
        planet_radial_position_error_m: vec![0.0, 15e-6, 0.0],
        tooth_thickness_error_sun_planet_m: vec![5e-6, 0.0, 0.0],
        tooth_thickness_error_ring_planet_m: vec![0.0, -5e-6, 0.0],
        herringbone_tie_n_per_m: Some(1e9),
        gyroscopic: true,
        ..Default::default()
    };
    let torque = turbulent_torque(0.8 * cfg.nominal_carrier_torque_n_m(), 2.5);
    let (a, b) = both(&cfg, &torque, 2.5);
    for ((k, s, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        eprintln!("SL {k:?} {s:?}: rk4 {x:.6} exact {y:.6}");
        assert!((y - x).abs() < 1e-3 * x, "{x} vs {y}");
    }
    let gap = mesh_force_gap(&a, &b);
    eprintln!("error sources: mesh forces max gap / max force {gap:.2e}");
    assert!(gap < 1e-4, "{gap}");
}

/// First-order matrix A = [[0, I], [-M^-1 K, -M^-1 C]] of a model, dense.
fn first_order(m: &GearModel) -> DMatrix<f64> {
    let n = m.dofs();
    let (k, c, mass) = (m.stiffness_matrix(), m.damping_matrix(), m.mass_diagonal());
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] / mass[i];
            a[(n + i, n + j)] = -c[(i, j)] / mass[i];
        }
    }
    a
}

#[test]
fn free_decay_of_one_damped_mode_is_exact() {
    // Closed form: for an eigenpair A w = lambda w, x(t) = Re(exp(lambda t) w) solves x' = A x.
    // The damped mode (non-proportional damping) comes from the Schur eigenvalue and inverse
    // iteration; the lowest elastic pair decays slowest, so it stays visible for the whole run.
    let cfg = GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        ..Default::default()
    };
    let m = GearModel::new(&cfg).unwrap();
    let n = m.dofs();
    let a = first_order(&m);
    let eig = Schur::new(a.clone()).complex_eigenvalues();
    let amax = eig.iter().fold(0.0f64, |x, z| x.max(z.norm()));
    let lambda = eig
        .iter()
        .filter(|z| z.im > 1e-6 * amax)
        .min_by(|x, y| x.norm().total_cmp(&y.norm()))
        .copied()
        .unwrap();
    let ac: DMatrix<Complex<f64>> = a.map(|x| Complex::new(x, 0.0));
    let shift = lambda * Complex::new(1.0 + 1e-9, 0.0);
    let lu = (ac - DMatrix::<Complex<f64>>::identity(2 * n, 2 * n) * shift).lu();
    let mut w = nalgebra::DVector::<Complex<f64>>::from_fn(2 * n, |i, _| {
        Complex::new(1.0 + (i % 7) as f64, (i % 3) as f64)
    });
    for _ in 0..4 {
        w = lu.solve(&w).unwrap();
        let s = w.iter().fold(0.0f64, |x, z| x.max(z.norm()));
        w /= Complex::new(s, 0.0);
    }
    // Scale to 1e-6 m of displacement.
    let sq = (0..n).fold(0.0f64, |x, i| x.max(w[i].norm()));
    w *= Complex::new(1e-6 / sq, 0.0);
    let q0: Vec<f64> = (0..n).map(|i| w[i].re).collect();
    let v0: Vec<f64> = (0..n).map(|i| w[n + i].re).collect();
    let f_hz = lambda.im / (2.0 * std::f64::consts::PI);
    eprintln!("mode lambda = {lambda:.4e} ({f_hz:.1} Hz)");
    let sim = GearSimConfig {
        duration_s: 0.05,
        transient_s: 0.0,
        output_rate_hz: 2000.0,
        integrator: GearIntegrator::Exact,
        ..Default::default()
    };
    let mut rec = FullRecorder::default();
    integrate(
        &m,
        &TorqueSeries::constant(0.0),
        &sim,
        &Progress::new(),
        Some((&q0, &v0)),
        &mut rec,
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    let mut seen: f64 = 0.0;
    for (k, &t) in rec.time_s.iter().enumerate() {
        let e = (lambda * t).exp();
        for i in 0..n {
            let exact = (e * w[i]).re;
            worst = worst.max((rec.displacement[i][k] - exact).abs());
            seen = seen.max(exact.abs());
        }
    }
    // The amplitude left at the end must still be measurable against the error.
    let last = (lambda * sim.duration_s).exp().norm();
    eprintln!("free decay: worst error {worst:.3e} m, amplitude left {last:.3e}");
    assert!(last > 1e-3, "{last}");
    // Seen: 4e-9 of the amplitude, the accuracy of the reference eigenpair itself (eps times
    // |A| ~ 1e8 s^-2 over |lambda|^2); RK4 at the output step would be off by order one, and an
    // exponential good to 1e-7 is far inside any modelling tolerance.
    assert!(worst < 1e-7 * seen, "{worst} of {seen}");
}

#[test]
fn constant_torque_from_rest_settles_on_the_static_solution() {
    // From q = q' = 0 the carrier torque is a step; with every mode damped the state must settle
    // on K q = F: the mesh forces of the static solver (the slowest elastic mode decays at
    // about 100 1/s, so 3 s leaves e^-300).
    let cfg = GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        planet_position_error_m: vec![10e-6, -5e-6, 0.0],
        ..Default::default()
    };
    let m = GearModel::new(&cfg).unwrap();
    let t = cfg.nominal_carrier_torque_n_m();
    let n = m.dofs();
    let zero = vec![0.0; n];
    let sim = GearSimConfig {
        duration_s: 3.0,
        transient_s: 2.0,
        output_rate_hz: 100.0,
        integrator: GearIntegrator::Exact,
        ..Default::default()
    };
    let mut rec = FullRecorder::default();
    let it = integrate(
        &m,
        &TorqueSeries::constant(t),
        &sim,
        &Progress::new(),
        Some((&zero, &zero)),
        &mut rec,
    )
    .unwrap();
    let st = m.static_solution(t).unwrap();
    let scale = max_abs(&st.mesh_force_n);
    for (j, f) in st.mesh_force_n.iter().enumerate() {
        let got = *rec.mesh_force_n[j].last().unwrap();
        assert!((got - f).abs() < 1e-9 * scale, "mesh {j}: {got} vs {f}");
    }
    let (ls, _) = it.load_sharing(&m, &sim).unwrap();
    for ((_, _, x), (_, _, y)) in ls.iter().zip(st.global.iter()) {
        assert!((x.global_sl - y).abs() < 1e-9, "{} vs {y}", x.global_sl);
    }
}

#[test]
fn the_step_resolves_the_mesh_harmonics_and_divides_the_output_interval() {
    let cfg = GearboxConfig {
        te_sun_planet_m: vec![5e-6, 0.0, 1e-6],
        ..Default::default()
    };
    let m = GearModel::new(&cfg).unwrap();
    let torque = turbulent_torque(1e6, 1.0);
    let sim = GearSimConfig {
        output_rate_hz: 200.0,
        integrator: GearIntegrator::Exact,
        ..Default::default()
    };
    let (h, per) = exact_step(&m, &torque, &sim).unwrap();
    let period = 1.0 / cfg.mesh_frequency_hz();
    // Highest non-zero harmonic: 3.
    assert!(h <= period / (3.0 * SL_POINTS_PER_PERIOD), "{h}");
    assert!((h * per as f64 - 0.005).abs() < 1e-15);
    // Without errors the output interval or the torque sampling sets the step.
    let m0 = GearModel::new(&GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        ..Default::default()
    })
    .unwrap();
    assert_eq!(exact_step(&m0, &torque, &sim).unwrap(), (0.005, 1));
    assert_eq!(
        exact_step(
            &m0,
            &torque,
            &GearSimConfig {
                output_rate_hz: 50.0,
                ..sim.clone()
            }
        )
        .unwrap(),
        (0.01, 2)
    );
    // A user step is an upper bound (no stability limit applies).
    let s = GearSimConfig {
        step_s: Some(1e-3),
        ..sim
    };
    assert_eq!(exact_step(&m0, &torque, &s).unwrap(), (1e-3, 5));
}

#[test]
fn options_the_exact_integrator_cannot_represent_are_refused_by_name() {
    let torque = TorqueSeries::constant(1e6);
    let sim = GearSimConfig {
        duration_s: 0.1,
        transient_s: 0.0,
        integrator: GearIntegrator::Exact,
        ..Default::default()
    };
    for (cfg, name) in [
        (
            GearboxConfig {
                contact_loss: true,
                ..Default::default()
            },
            "contact_loss",
        ),
        (
            GearboxConfig {
                mesh_stiffness_variation: MeshStiffnessVariation::Rectangular,
                ..Default::default()
            },
            "mesh_stiffness_variation",
        ),
        (
            GearboxConfig {
                mesh_stiffness_variation: MeshStiffnessVariation::ContactLine,
                ..Default::default()
            },
            "mesh_stiffness_variation",
        ),
    ] {
        let m = GearModel::new(&cfg).unwrap();
        assert_eq!(exact_unsupported(&m), Some(name));
        let e = simulate(&m, &torque, &sim, &Progress::new()).unwrap_err();
        assert!(matches!(e, GearError::Config(_)), "{e}");
        let msg = e.to_string();
        assert!(msg.contains(name) && msg.contains("integrator"), "{msg}");
    }
    assert_eq!(
        exact_unsupported(&GearModel::new(&GearboxConfig::default()).unwrap()),
        None
    );
}

#[test]
fn integrator_is_a_named_config_field() {
    let s: GearSimConfig = serde_json::from_str(r#"{"integrator": "exact"}"#).unwrap();
    assert_eq!(s.integrator, GearIntegrator::Exact);
    assert!(s.validate().is_ok());
    // The default is auto (issue 20): exact where valid, RK4 where not.
    assert_eq!(GearSimConfig::default().integrator, GearIntegrator::Auto);
    let s: GearSimConfig = serde_json::from_str(r#"{"step_margin": 0.9}"#).unwrap();
    assert_eq!(s.integrator, GearIntegrator::Auto);
    let e = serde_json::from_str::<GearSimConfig>(r#"{"integrator": "euler"}"#).unwrap_err();
    assert!(e.to_string().contains("euler"), "{e}");
}

#[test]
fn one_near_duplicate_torque_time_does_not_set_the_step() {
    // Review M4: a CSV with one 1e-10 s interval (0, 0.5, 0.5 + 1e-10, 2 s) used to cap the step
    // at 1e-10 s (4e10 steps: hours). The typical (median) interval sets it now, and the
    // result is that of RK4 on the same series: the torque rises linearly from 0.8 to 1.0 of
    // nominal over 0.5 s and holds, which both methods sample at their own steps (RK4 at its
    // stability step; the exact one with a linear hold between its steps, exact here since the
    // series is linear between 0 and 0.5 s and constant after). Tolerance 1e-4 of SL: the
    // methods' gap on such a case is the eq. 40 sampling (1e-5, see the refined-maximum test)
    // and the 1e-10 s knee (a 1e-10 s change of slope, no visible force).
    let cfg = GearboxConfig {
        planet_position_error_m: vec![30e-6, 0.0, 0.0],
        planet_support_n_per_m: 1e9,
        ..Default::default()
    };
    let m = GearModel::new(&cfg).unwrap();
    let t0 = cfg.nominal_carrier_torque_n_m();
    let torque = TorqueSeries {
        time_s: vec![0.0, 0.5, 0.5 + 1e-10, 2.0],
        torque_n_m: vec![0.8 * t0, t0, t0, t0],
    };
    let (s_rk4, s_ex) = sims(0.8, 0.6, 200.0);
    let (h, _) = exact_step(&m, &torque, &s_ex).unwrap();
    assert!(h > 1e-4, "step {h}");
    let clock = std::time::Instant::now();
    let b = simulate(&m, &torque, &s_ex, &Progress::new()).unwrap();
    let wall = clock.elapsed().as_secs_f64();
    // 640 steps of 1.25 ms: milliseconds even in a debug build; 10 s is a hang detector.
    assert!(wall < 10.0, "{wall} s");
    let a = simulate(&m, &torque, &s_rk4, &Progress::new()).unwrap();
    for ((k, s, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        eprintln!("SL {k:?} {s:?}: rk4 {x:.8} exact {y:.8}");
        assert!((y - x).abs() < 1e-4, "{k:?} {s:?}: {x} vs {y}");
    }
}

#[test]
fn the_exact_step_count_is_bounded_and_the_refusal_names_the_cause() {
    // A 1e-9 s user step over 2 s is 2e9 steps, above the bound RK4 has (1e9): refused up front,
    // naming the step as the cause, never a run of hours.
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    let (_, s_ex) = sims(2.0, 1.0, 200.0);
    let s = GearSimConfig {
        step_s: Some(1e-9),
        ..s_ex.clone()
    };
    let torque = TorqueSeries::constant(1e6);
    let e = simulate(&m, &torque, &s, &Progress::new()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("step_s = 1.000e-9"), "{msg}");
    assert!(msg.contains("1000000000"), "{msg}");
    // A densely sampled torque series sets the step through its typical interval.
    let time_s: Vec<f64> = (0..2001).map(|i| i as f64 * 1e-9).collect();
    let torque = TorqueSeries {
        torque_n_m: vec![1e6; time_s.len()],
        time_s,
    };
    let e = exact_step(&m, &torque, &s_ex).unwrap_err().to_string();
    assert!(e.contains("typical sample interval"), "{e}");
}

#[test]
fn the_refined_maximum_agrees_with_a_fine_rk4_on_a_stiff_set() {
    // Review L1 (set C3: stiff supports, 11.11 um ring TE, 15.73 um pin error, SL - 1 about 0.25)
    // under the turbulent torque: the exact integrator's eq. 40 maximum, taken at its 1.25 ms
    // steps only, missed the peaks between them by up to 1.7e-4 in SL. RK4 steps at 2.6e-6 s
    // here, so its sampled maximum is within (w h)^2 / 2 = 2e-8 of the oscillation's peak and
    // its forces agree with the exact ones to 1e-12 (review section 3): it is the reference.
    // The parabola through the three steps around each maximum leaves (w h)^4 / 48 of the sl
    // oscillation (w h = 2 pi / 42: 1e-5 relative; the unit test of the parabola checks it on a
    // sinusoid). Measured here: 4e-9 refined against 6.1e-7 at the steps only, so 1e-7 fails
    // without the refinement and leaves a factor 25; the issue's level is 1e-5.
    let cfg = GearboxConfig {
        planet_coupling_n_per_m: 1e10,
        te_stagger_rad: std::f64::consts::PI,
        sun_support_n_per_m: 1e9,
        planet_support_n_per_m: 1e10,
        ring_support_n_per_m: 1e10,
        carrier_support_n_per_m: 1e10,
        te_ring_planet_m: vec![11.11e-6],
        te_sun_planet_m: vec![0.0],
        planet_position_error_m: vec![15.73e-6, 0.0, 0.0],
        ..Default::default()
    };
    let m = GearModel::new(&cfg).unwrap();
    let torque = turbulent_torque(cfg.nominal_carrier_torque_n_m(), 1.2);
    let (s_rk4, s_ex) = sims(1.2, 0.4, 200.0);
    let a = simulate(&m, &torque, &s_rk4, &Progress::new()).unwrap();
    let b = simulate(&m, &torque, &s_ex, &Progress::new()).unwrap();
    let mut worst: f64 = 0.0;
    for ((k, s, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        eprintln!(
            "SL {k:?} {s:?}: rk4 {x:.8} exact {y:.8}, diff {:.2e}",
            y - x
        );
        worst = worst.max((y - x).abs());
    }
    for m_kind in [MeshKind::SunPlanet, MeshKind::RingPlanet] {
        let (x, y) = (
            a.planet_sharing.whole_planet.get(m_kind).global_sl,
            b.planet_sharing.whole_planet.get(m_kind).global_sl,
        );
        eprintln!("whole {m_kind:?}: rk4 {x:.8} exact {y:.8}");
        worst = worst.max((y - x).abs());
    }
    assert!(a.global.rp_left > 1.1, "the case must share unequally");
    assert!(worst < 1e-7, "{worst}");
}

#[test]
fn auto_picks_exact_where_valid_and_rk4_where_not() {
    // `integrator = "auto"`: the linear constant-stiffness model runs the exact discretisation
    // (bit-identical to asking for it), contact loss runs RK4 (bit-identical to asking for it),
    // and the run says which.
    let torque = TorqueSeries::constant(1e6);
    let sim = |integrator| GearSimConfig {
        duration_s: 0.3,
        transient_s: 0.1,
        integrator,
        ..Default::default()
    };
    let lin = GearModel::new(&GearboxConfig::default()).unwrap();
    let a = simulate(&lin, &torque, &sim(GearIntegrator::Auto), &Progress::new()).unwrap();
    let e = simulate(&lin, &torque, &sim(GearIntegrator::Exact), &Progress::new()).unwrap();
    assert_eq!(a.integrator, GearIntegrator::Exact);
    assert_eq!(a.global, e.global);
    let nl = GearModel::new(&GearboxConfig {
        contact_loss: true,
        ..Default::default()
    })
    .unwrap();
    let a = simulate(&nl, &torque, &sim(GearIntegrator::Auto), &Progress::new()).unwrap();
    let r = simulate(&nl, &torque, &sim(GearIntegrator::Rk4), &Progress::new()).unwrap();
    assert_eq!(a.integrator, GearIntegrator::Rk4);
    assert_eq!(a.global, r.global);
    assert_eq!(
        serde_json::to_value(GearIntegrator::Auto).unwrap(),
        serde_json::json!("auto")
    );
}
