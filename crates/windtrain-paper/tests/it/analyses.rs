//! The paper's analyses on very short runs: the properties that must hold whatever the numbers.

use windtrain_core::{Progress, with_threads};
use windtrain_paper::analyses::{K_SUN, contribution_analysis, effect_runs, stiffness_grid};
use windtrain_study::Scenario;

fn short() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    s.study.paper.case_duration_s = 0.8;
    s.study.paper.case_transient_s = 0.3;
    s
}

#[test]
fn contribution_rates_sum_to_100_percent_under_the_paper_definition() {
    let runs = effect_runs(&short(), &Progress::new()).unwrap();
    let c = contribution_analysis(&runs).unwrap();
    assert_eq!(c.signals.len(), 4);
    for s in &c.signals {
        let p = &s.paper;
        let mut checked = 0;
        for k in 0..p.time_s.len() {
            if let (Some(a), Some(b), Some(w)) = (
                p.turbulence_pct[k],
                p.tower_shadow_pct[k],
                p.wind_shear_pct[k],
            ) {
                // Three quotients of one denominator: a few ulps of the largest term.
                let scale = a.abs().max(b.abs()).max(w.abs()).max(100.0);
                assert!(
                    (a + b + w - 100.0).abs() < 1e-12 * scale,
                    "{}: {a} {b} {w}",
                    s.signal
                );
                checked += 1;
            }
        }
        assert!(checked > 0);
        assert_eq!(checked + p.undefined_samples, p.time_s.len());
        // The robust shares also sum to 100 % and stay in [0, 100] %.
        assert!((s.integrated_pct.sum() - 100.0).abs() < 1e-9);
        assert!((s.robust.mean_pct.sum() - 100.0).abs() < 1e-9);
    }
    // The runs share one seed: removing the tower shadow leaves the turbulence identical, so the
    // no-shadow and all-effects runs differ only through the shadow (their hub torques differ).
    assert_ne!(
        runs.all.aero.hub_torque_n_m,
        runs.no_tower_shadow.aero.hub_torque_n_m
    );
    assert_eq!(
        runs.all.scenario.simulation.seed,
        runs.no_wind_shear.scenario.simulation.seed
    );
}

#[test]
fn stiffness_grid_serial_and_parallel_are_identical() {
    let s = short();
    let k = [1e7, 1e9];
    let kp = [1e8];
    let one = with_threads(Some(1), || {
        stiffness_grid(&s, K_SUN, &k, &kp, None, false, &Progress::new())
    })
    .unwrap();
    let two = with_threads(Some(2), || {
        stiffness_grid(&s, K_SUN, &k, &kp, None, false, &Progress::new())
    })
    .unwrap();
    assert_eq!(one, two);
    assert!(one.failed.is_empty(), "{:?}", one.failed);
    assert!(one.sl_rp_left[0].iter().all(|v| *v >= 1.0));
}

#[test]
fn failed_grid_cases_are_nan_listed_and_counted() {
    // A user step of 8e-5 s is stable at K_s = 1e7 (the automatic step there is 9.1e-5 s) but far
    // above the RK4 bound of a 1e12 N/m sun support (2 sqrt 2 / sqrt(K / m_half) = 3.1e-5 s): that
    // case fails on its own. It must be NaN, never 0.0 (which entered the grid means before).
    // RK4 by name: the default (auto) runs this linear gearbox exactly, which has no stability
    // bound and would not fail.
    let mut s = short();
    s.gear_solver.step_s = Some(8e-5);
    s.gear_solver.integrator = windtrain_gear::GearIntegrator::Rk4;
    let g = stiffness_grid(
        &s,
        K_SUN,
        &[1e7, 1e12],
        &[1e8],
        None,
        false,
        &Progress::new(),
    )
    .unwrap();
    assert_eq!(g.failed_count, 1, "{:?}", g.failed);
    assert_eq!(g.failed.len(), 1);
    assert!(g.failed[0].contains("1000000000000"), "{}", g.failed[0]);
    for grid in [
        &g.sl_rp_left,
        &g.sl_rp_right,
        &g.sl_sp_left,
        &g.sl_sp_right,
        &g.k_gamma,
    ] {
        assert!(grid[0][0] >= 1.0, "{grid:?}");
        assert!(grid[0][1].is_nan(), "{grid:?}");
    }
}
