//! Bounds and cancellation of the time integration (reliability review GS04/I8/PG13): the total
//! RK4 step count is bounded before any work, and a cancel inside one long output interval stops
//! the run with `Cancelled`.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::{Duration, Instant};

use windtrain_core::Progress;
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
