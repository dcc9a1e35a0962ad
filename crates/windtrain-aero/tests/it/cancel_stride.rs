//! The time march checks for cancellation every step (it checked every 256 steps: 0.1-1 s of
//! work on a long-bladed deck). The request is made by the inflow itself at a known query, from
//! the worker thread, and the work done after it is counted in inflow queries and steps; no wall
//! time is asserted. A second test makes the request from another thread through the shared
//! Progress handle.

#![allow(clippy::unwrap_used)]

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use windtrain_aero::{AeroError, AeroRunConfig, ControlMode, Turbine, simulate};
use windtrain_core::{Inflow, Progress};

/// Uniform 11 m/s that asks `progress` to cancel at query `at` and counts the queries.
struct CancellingInflow {
    progress: Arc<Progress>,
    at: u64,
    calls: AtomicU64,
}

impl Inflow for CancellingInflow {
    fn velocity(&self, _y: f64, _z: f64, _t: f64) -> [f64; 3] {
        if self.calls.fetch_add(1, Ordering::Relaxed) + 1 == self.at {
            self.progress.cancel();
        }
        [11.0, 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        11.0
    }
}

fn run(mode: ControlMode) -> AeroRunConfig {
    let mut r = AeroRunConfig {
        duration_s: 100.0,
        dt_s: 0.01,
        ..AeroRunConfig::default()
    };
    r.control.mode = mode;
    r
}

#[test]
fn the_march_stops_within_one_step_of_the_request() {
    let t = Turbine::paper().unwrap();
    for mode in [ControlMode::Prescribed, ControlMode::FixedSpeedPitch] {
        let p = Arc::new(Progress::new());
        // One step queries each blade element and the hub: measure that on a run that is not
        // cancelled, then cancel in the middle of step 300 (the old stride would run to 512).
        let probe = CancellingInflow {
            progress: Arc::new(Progress::new()),
            at: u64::MAX,
            calls: AtomicU64::new(0),
        };
        let short = AeroRunConfig {
            duration_s: 0.99,
            ..run(mode)
        };
        simulate(&t, &probe, &short, &Progress::new()).unwrap();
        let per_step = probe.calls.load(Ordering::Relaxed) / 100;
        let inflow = CancellingInflow {
            progress: Arc::clone(&p),
            at: 300 * per_step + per_step / 2,
            calls: AtomicU64::new(0),
        };
        let r = simulate(&t, &inflow, &run(mode), &p);
        assert!(matches!(r, Err(AeroError::Cancelled(_))), "{mode:?}: {r:?}");
        let after = inflow.calls.load(Ordering::Relaxed) - inflow.at;
        // The rest of the step in which the request came, at most.
        assert!(
            after <= per_step,
            "{mode:?}: {after} queries after the request"
        );
        assert!(p.done() <= 301, "{mode:?}: {} steps", p.done());
    }
}

#[test]
fn a_request_from_another_thread_returns_cancelled_promptly() {
    let t = Turbine::paper().unwrap();
    let p = Arc::new(Progress::new());
    let at_cancel = Arc::new(AtomicU64::new(u64::MAX));
    let watcher = {
        let (p, at_cancel) = (Arc::clone(&p), Arc::clone(&at_cancel));
        std::thread::spawn(move || {
            while p.done() < 50 {
                std::hint::spin_loop();
            }
            p.cancel();
            at_cancel.store(p.done(), Ordering::SeqCst);
        })
    };
    let inflow = windtrain_core::UniformInflow { speed_m_s: 11.0 };
    let r = simulate(&t, &inflow, &run(ControlMode::Prescribed), &p);
    watcher.join().unwrap();
    assert!(matches!(r, Err(AeroError::Cancelled(_))), "{r:?}");
    // At most the step in flight when the request came finishes.
    assert!(p.done() <= at_cancel.load(Ordering::SeqCst) + 1);
}

/// Manual measurement (`--ignored --nocapture`): the cost of one step, the stride now (x 256:
/// the stride before).
#[test]
#[ignore]
fn measure_step_cost() {
    for t in [Turbine::paper().unwrap(), Turbine::nrel5mw().unwrap()] {
        let inflow = windtrain_core::UniformInflow { speed_m_s: 11.0 };
        let r = AeroRunConfig {
            duration_s: 50.0,
            ..run(ControlMode::Prescribed)
        };
        let t0 = std::time::Instant::now();
        simulate(&t, &inflow, &r, &Progress::new()).unwrap();
        let step = t0.elapsed().as_secs_f64() / 5001.0;
        println!(
            "{}: {:.1} us per step, {:.1} ms per 256 steps",
            t.name,
            step * 1e6,
            step * 256.0 * 1e3
        );
    }
}
