//! The torque the carrier transmits to the planets (`GearModel::carrier_torque_n_m`: r_c times
//! the tangential planet-bearing forces) against independent checks: static equilibrium (it
//! equals the input torque), the closed-form harmonic response of the linear model under a
//! sinusoidal torque (the difference is the carrier's inertial torque -omega^2 J_c theta_c), and
//! the exact discretisation against RK4. Short runs (under a simulated second).

#![allow(missing_docs, clippy::unwrap_used)]

use nalgebra::{Complex, DMatrix, DVector};
use windtrain_core::Progress;
use windtrain_gear::*;

/// The paper gearbox without transmission error (so a constant torque is a static state).
fn quiet() -> GearboxConfig {
    GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        ..Default::default()
    }
}

/// Records the carrier torque and the carrier's torsional displacement per output sample.
#[derive(Default)]
struct Carrier {
    time_s: Vec<f64>,
    torque_n_m: Vec<f64>,
}

impl Recorder for Carrier {
    fn record(&mut self, model: &GearModel, s: &Sample<'_>) {
        self.time_s.push(s.time_s);
        self.torque_n_m
            .push(model.carrier_torque_n_m(s.displacement, s.velocity));
    }
}

fn sim(duration_s: f64, rate: f64, integrator: GearIntegrator) -> GearSimConfig {
    GearSimConfig {
        duration_s,
        transient_s: 0.0,
        output_rate_hz: rate,
        integrator,
        ..Default::default()
    }
}

#[test]
fn carrier_torque_equals_the_input_torque_in_static_equilibrium() {
    // No transmission error: the static state under a constant torque stays put, so the bearing
    // forces balance the input torque on the carrier exactly (round-off of a sum of 6 forces of
    // about T / r_c each: 1e-9 relative is generous).
    let m = GearModel::new(&quiet()).unwrap();
    let t0 = 1.1e6;
    let st = m.static_solution(t0).unwrap();
    let zero = vec![0.0; m.dofs()];
    let c = m.carrier_torque_n_m(&st.displacement, &zero);
    assert!((c - t0).abs() < 1e-9 * t0, "{c} vs {t0}");
    for integrator in [GearIntegrator::Rk4, GearIntegrator::Exact] {
        let mut rec = Carrier::default();
        integrate(
            &m,
            &TorqueSeries::constant(t0),
            &sim(0.05, 1000.0, integrator),
            &Progress::new(),
            None,
            &mut rec,
        )
        .unwrap();
        for (t, c) in rec.time_s.iter().zip(&rec.torque_n_m) {
            assert!((c - t0).abs() < 1e-8 * t0, "{integrator:?} t = {t}: {c}");
        }
    }
    // With the default transmission error the meshes vibrate at the mesh frequency; the mean
    // carrier torque over whole mesh periods is still the input torque (the inertial torque
    // J_c theta_c'' averages to J_c (theta_c'(end) - theta_c'(start)) / T_window). The paper's
    // equally spaced planets and their mesh phasing cancel the net torsional excitation of the
    // carrier (swing seen: 1e-9 N m), so 1e-6 relative is generous.
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    let f_mesh = m.mesh_frequency_rad_s / std::f64::consts::TAU;
    let periods = 40.0;
    let rate = 50.0 * f_mesh;
    let mut rec = Carrier::default();
    integrate(
        &m,
        &TorqueSeries::constant(t0),
        &sim(periods / f_mesh, rate, GearIntegrator::Rk4),
        &Progress::new(),
        None,
        &mut rec,
    )
    .unwrap();
    // Trapezoid mean over the record (an integer number of mesh periods up to one sample).
    let x = &rec.torque_n_m;
    let n = x.len() - 1;
    let mean = (0.5 * (x[0] + x[n]) + x[1..n].iter().sum::<f64>()) / n as f64;
    let swing = x.iter().fold(0.0f64, |a, v| a.max((v - t0).abs()));
    eprintln!("TE on: mean {mean:.6e} vs {t0:.6e}, swing {swing:.3e} N m");
    assert!((mean - t0).abs() < 1e-6 * t0, "{mean}");
}

/// Carrier torque under T(t) = T0 + A sin(w t), started in the closed-form harmonic state.
fn sine_case(integrator: GearIntegrator, f_hz: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let m = GearModel::new(&quiet()).unwrap();
    let n = m.dofs();
    let (t0, amp) = (1.0e6, 0.3e6);
    let w = std::f64::consts::TAU * f_hz;
    // Unit-torque load vector of boundary condition (a): +1 on the carrier, -1/i on the sun
    // split between its halves.
    let lay = m.layout;
    let mut b = DVector::<f64>::zeros(n);
    b[lay.carrier() + 3] = 1.0;
    b[lay.sun(Side::Left) + 3] = -0.5 / m.geometry.ratio;
    b[lay.sun(Side::Right) + 3] = -0.5 / m.geometry.ratio;
    // Harmonic response Q of M q'' + C q' + K q = b A e^{iwt}: (K - w^2 M + i w C) Q = b A.
    let (k, c, mm) = (m.stiffness_matrix(), m.damping_matrix(), m.mass_matrix());
    let a = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        Complex::new(k[(i, j)] - w * w * mm[(i, j)], w * c[(i, j)])
    });
    let rhs = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(amp * b[i], 0.0));
    let q = a.lu().solve(&rhs).unwrap();
    // T = T0 + Im(A e^{iwt}): start at the static state of T0 plus Im(Q), velocity Im(i w Q).
    let st = m.static_solution(t0).unwrap();
    let q0: Vec<f64> = (0..n).map(|i| st.displacement[i] + q[i].im).collect();
    let v0: Vec<f64> = (0..n).map(|i| (Complex::new(0.0, w) * q[i]).im).collect();
    // Torque samples every 20 us: the linear hold between them errs by (w h)^2 / 8 of A,
    // 1.6e-7 of A at 50 Hz.
    let dt: f64 = 2e-5;
    let dur: f64 = 0.2;
    let ns = (dur / dt).round() as usize + 2;
    let time_s: Vec<f64> = (0..ns).map(|i| i as f64 * dt).collect();
    let torque_n_m: Vec<f64> = time_s.iter().map(|t| t0 + amp * (w * t).sin()).collect();
    let series = TorqueSeries { time_s, torque_n_m };
    let mut rec = Carrier::default();
    integrate(
        &m,
        &series,
        &sim(dur, 2000.0, integrator),
        &Progress::new(),
        Some((&q0, &v0)),
        &mut rec,
    )
    .unwrap();
    let qc = q[lay.carrier() + 3];
    let jc = m.mass_diagonal()[lay.carrier() + 3];
    // Inertial torque J_c theta_c'' = Im(-w^2 J_c Qc e^{iwt}).
    let diff_closed: Vec<f64> = rec
        .time_s
        .iter()
        .map(|t| (-w * w * jc * qc * Complex::new(0.0, w * t).exp()).im)
        .collect();
    let diff_sim: Vec<f64> = rec
        .time_s
        .iter()
        .zip(&rec.torque_n_m)
        .map(|(t, c)| t0 + amp * (w * t).sin() - c)
        .collect();
    (rec.torque_n_m, diff_sim, diff_closed)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn hub_minus_carrier_torque_is_the_carrier_inertia_term_of_the_harmonic_response() {
    // 50 Hz: far below the first gear mode, where the inertial torque is small but well above
    // round-off. The tolerance, 1 % of the inertial term's amplitude, covers the torque hold
    // (1.6e-7 of A, A / |J_c theta_c''| about 1e3, so 2e-4), RK4's truncation and the
    // free vibration the hold's kinks excite.
    let (ct, diff, closed) = sine_case(GearIntegrator::Rk4, 50.0);
    let scale = max_abs(&closed);
    let gap = diff
        .iter()
        .zip(&closed)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!(
        "inertial term amplitude {scale:.3e} N m, max gap {gap:.3e} ({:.2e} relative), carrier torque max {:.3e}",
        gap / scale,
        max_abs(&ct)
    );
    assert!(scale > 1.0, "{scale}");
    assert!(gap < 1e-2 * scale, "{gap} vs {scale}");
    // The exact discretisation gives the same channel to the 0.1 % (of its range).
    let (ct_ex, _, _) = sine_case(GearIntegrator::Exact, 50.0);
    let range = ct.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - ct.iter().copied().fold(f64::INFINITY, f64::min);
    let gap = ct
        .iter()
        .zip(&ct_ex)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("exact vs rk4: {gap:.3e} N m of a {range:.3e} N m range");
    assert!(gap < 1e-3 * range, "{gap} vs {range}");
}
