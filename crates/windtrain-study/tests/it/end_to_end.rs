//! End to end on short runs: wind -> rotor -> gearbox.

use windtrain_core::Progress;
use windtrain_study::{Scenario, run_scenario};

fn steady_no_errors() -> Scenario {
    let mut s = Scenario::default();
    s.wind.turbulence = false;
    s.wind.wind_shear = false;
    s.wind.tower_shadow = false;
    s.gearbox.te_sun_planet_m = vec![];
    s.gearbox.te_ring_planet_m = vec![];
    s.gearbox.planet_position_error_m = vec![];
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.5;
    s
}

#[test]
fn steady_uniform_wind_without_errors_shares_load_perfectly() {
    let s = steady_no_errors();
    let t0 = std::time::Instant::now();
    let r = run_scenario(&s, &Progress::new()).unwrap();
    eprintln!(
        "timing {:?} total {:?} step {}",
        r.timing_s,
        t0.elapsed(),
        r.gear.step_s
    );
    let hub = &r.aero.hub_torque_n_m;
    let mean = hub.iter().sum::<f64>() / hub.len() as f64;
    // Uniform axial inflow: constant torque to the BEM tolerance (1e-8 relative).
    assert!(hub.iter().all(|v| (v - mean).abs() < 1e-8 * mean));
    // Identical planets, no transmission or position errors, symmetric supports: every planet
    // carries the same load at every instant, so sl_i = 1 (NOTES.md). 1e-9 allows for rounding
    // in the RK4 sums over ~1e5 steps of forces of ~1e5 N.
    let ls = &r.load_sharing;
    for w in [ls.sp_left, ls.sp_right, ls.rp_left, ls.rp_right] {
        assert!((w.global_sl - 1.0).abs() < 1e-9, "{w:?}");
        assert!((w.min - 1.0).abs() < 1e-9, "{w:?}");
    }
}

#[test]
fn window_statistics_agree_with_the_gear_stage_own_global_sl() {
    // Two implementations of eq. 40 (the gear stage's running maximum and the study's window
    // statistics over the returned series) on the same turbulent run must give the same SL.
    let mut s = Scenario::default();
    s.simulation.duration_s = 1.5;
    s.simulation.transient_s = 0.5;
    let cfg = s.stage_configs().unwrap();
    let (aero, _) = windtrain_study::aero_stage(&s, &Progress::new()).unwrap();
    let model = windtrain_gear::GearModel::new(&cfg.gearbox).unwrap();
    let torque = windtrain_gear::TorqueSeries {
        time_s: aero.time_s.clone(),
        torque_n_m: aero.hub_torque_n_m.clone(),
    };
    let run =
        windtrain_gear::simulate(&model, &torque, &cfg.gear_solver, &Progress::new()).unwrap();
    let g = windtrain_study::gear_stage(&s, &aero, &Progress::new()).unwrap();
    let ls = g.load_sharing;
    // The study consumes the gear stage's eq. 40 (every step): the same integration, the same bits.
    for (mine, theirs) in [
        (ls.sp_left.global_sl, run.global.sp_left),
        (ls.sp_right.global_sl, run.global.sp_right),
        (ls.rp_left.global_sl, run.global.rp_left),
        (ls.rp_right.global_sl, run.global.rp_right),
    ] {
        assert_eq!(mine, theirs);
    }
}
