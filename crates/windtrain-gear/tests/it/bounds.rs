//! Bounds and cancellation of the time integration (reliability review GS04/I8/PG13): the total
//! RK4 step count is bounded before any work, and a cancel inside one long output interval stops
//! the run with `Cancelled`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::{Duration, Instant};

use windtrain_core::{Progress, Validate};
use windtrain_gear::*;

#[test]
fn too_many_steps_are_refused_with_the_limit() {
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    let sim = GearSimConfig {
        duration_s: 0.5,
        transient_s: 0.1,
        step_s: Some(1e-12),
        ..Default::default()
    };
    let e = simulate(&m, &TorqueSeries::constant(1.3e6), &sim, &Progress::new()).unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("gear_solver.step_s") && s.contains("1000000000"),
        "{s}"
    );
}

#[test]
fn a_cancel_inside_one_output_interval_stops_the_run() {
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    // One output sample per 0.01 s at a 1e-9 s step: 1e7 steps inside each output interval, so
    // only the in-interval check can stop it (the per-sample check would wait minutes).
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: 0.02,
        transient_s: 0.01,
        output_rate_hz: 100.0,
        step_s: Some(1e-9),
        ..Default::default()
    };
    let p = Progress::new();
    let t0 = Instant::now();
    let r = std::thread::scope(|s| {
        s.spawn(|| {
            std::thread::sleep(Duration::from_millis(100));
            p.cancel();
        });
        simulate(&m, &TorqueSeries::constant(1.3e6), &sim, &p)
    });
    assert!(matches!(r, Err(GearError::Cancelled(_))), "{r:?}");
    // Generous bound (not a timing test): the uncancelled run takes minutes.
    assert!(t0.elapsed() < Duration::from_secs(30));
}

#[test]
fn absurd_torques_are_refused_at_every_entry_with_the_same_bound() {
    // Issue 21: a carrier torque of 1e33 N m ran (mesh forces 1.8e32 N, SL 1.000000). The one
    // bound is MAX_TORQUE_FACTOR (100) x the nominal carrier torque, 1.302e8 N m here, whether
    // the torque enters the static solution, a constant or a series.
    let cfg = GearboxConfig::default();
    let m = GearModel::new(&cfg).unwrap();
    let bound = cfg.torque_bound_n_m();
    assert!((bound / cfg.nominal_carrier_torque_n_m() - 100.0).abs() < 1e-12);
    let e = m.static_solution(1e33).unwrap_err().to_string();
    assert!(
        e.contains("carrier_torque_n_m") && e.contains(&format!("{bound:.4e}")),
        "{e}"
    );
    let sim = GearSimConfig {
        duration_s: 0.05,
        transient_s: 0.0,
        ..Default::default()
    };
    let e = simulate(&m, &TorqueSeries::constant(-1e33), &sim, &Progress::new())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("torque_n_m") && e.contains(&format!("{bound:.4e}")),
        "{e}"
    );
    let series = TorqueSeries {
        time_s: vec![0.0, 0.02, 0.05],
        torque_n_m: vec![1e6, 1e33, 1e6],
    };
    let e = simulate(&m, &series, &sim, &Progress::new())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sample 1") && e.contains(&format!("{bound:.4e}")),
        "{e}"
    );
    // Just inside the bound is accepted (static: linear, so its SL is that of any torque).
    assert!(m.static_solution(0.999 * bound).is_ok());
    // The drivetrain's generator torque at the sun shaft: the bound over the ratio.
    let bad = GearboxConfig {
        generator_torque_n_m: Some(1e33),
        ..Default::default()
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("generator_torque_n_m"), "{e}");
}
