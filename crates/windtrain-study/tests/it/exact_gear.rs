//! The gear stage's exact discretisation (`gear_solver.integrator = "exact"`) against the RK4
//! reference on a turbulent hub torque from the wind and rotor stages: DELs of the mesh forces
//! and of the carrier torque (fatigue module), and global SL through the study's gear stage.

#![allow(missing_docs, clippy::unwrap_used)]

use windtrain_core::Progress;
use windtrain_fatigue::{DelConfig, damage_equivalent_loads};
use windtrain_gear::{GearIntegrator, GearModel, GearRun, GearSimConfig, TorqueSeries, simulate};
use windtrain_study::Scenario;
use windtrain_study::pipeline::{aero_stage, gear_stage};

/// A short turbulent scenario: 8 s at the default aero step, 200 Hz output.
fn scenario() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 8.0;
    s.simulation.transient_s = 1.0;
    s
}

/// Carrier torque carried to the planets, N m: r_c times the tangential planet-bearing forces of
/// every planet half, per output sample.
fn carrier_torque(m: &GearModel, r: &GearRun) -> Vec<f64> {
    let rc = m.geometry.carrier_radius_m;
    let cols: Vec<usize> = r
        .bearing_names
        .iter()
        .enumerate()
        .filter(|(_, n)| n.ends_with("_tangential"))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(cols.len(), 2 * m.layout.planets);
    (0..r.time_s.len())
        .map(|k| rc * cols.iter().map(|&c| r.bearing_force_n[c][k]).sum::<f64>())
        .collect()
}

#[test]
fn exact_gear_dels_match_rk4_on_a_turbulent_hub_torque() {
    let s = scenario();
    let (aero, _) = aero_stage(&s, &Progress::new()).unwrap();
    let cfg = s.stage_configs().unwrap();
    let m = GearModel::new(&cfg.gearbox).unwrap();
    let torque = TorqueSeries {
        time_s: aero.time_s.clone(),
        torque_n_m: aero.hub_torque_n_m.clone(),
    };
    // RK4 by name (the default, auto, runs this linear gearbox exactly).
    let rk4 = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        ..cfg.gear_solver.clone()
    };
    let exact = GearSimConfig {
        integrator: GearIntegrator::Exact,
        ..rk4.clone()
    };
    let a = simulate(&m, &torque, &rk4, &Progress::new()).unwrap();
    let b = simulate(&m, &torque, &exact, &Progress::new()).unwrap();
    let k0 = a
        .time_s
        .iter()
        .position(|t| *t >= s.simulation.transient_s)
        .unwrap();
    let window = s.simulation.duration_s - s.simulation.transient_s;
    let del = |x: &[f64]| damage_equivalent_loads(&x[k0..], window, &DelConfig::default()).unwrap();
    let mut channels: Vec<(String, Vec<f64>, Vec<f64>)> = a
        .mesh_names
        .iter()
        .zip(a.mesh_force_n.iter().zip(&b.mesh_force_n))
        .map(|(n, (x, y))| (n.clone(), x.clone(), y.clone()))
        .collect();
    channels.push((
        "carrier_torque".into(),
        carrier_torque(&m, &a),
        carrier_torque(&m, &b),
    ));
    let mut worst: f64 = 0.0;
    for (name, x, y) in &channels {
        for (da, db) in del(x).iter().zip(del(y)) {
            let rel = (db.del - da.del).abs() / da.del;
            worst = worst.max(rel);
            // The tolerance: 0.1 % on DELs.
            assert!(
                rel < 1e-3,
                "{name} m = {}: {} vs {}",
                da.wohler_exponent,
                da.del,
                db.del
            );
        }
    }
    eprintln!(
        "worst DEL difference {worst:.2e} over {} channels x 5 exponents",
        channels.len()
    );
    for ((_, _, x), (_, _, y)) in a.global.iter().zip(b.global.iter()) {
        assert!((x - y).abs() < 1e-3 * x, "SL {x} vs {y}");
    }
}

#[test]
fn the_scenario_selects_the_exact_integrator_with_a_set_override() {
    let tree = serde_json::to_value(scenario()).unwrap();
    let s: Scenario =
        windtrain_core::config::load_value(tree, &["gear_solver.integrator=exact".to_string()])
            .unwrap();
    assert_eq!(s.gear_solver.integrator, GearIntegrator::Exact);
    let (aero, _) = aero_stage(&s, &Progress::new()).unwrap();
    let ex = gear_stage(&s, &aero, &Progress::new()).unwrap();
    let mut r = s.clone();
    r.gear_solver.integrator = GearIntegrator::Rk4;
    let rk = gear_stage(&r, &aero, &Progress::new()).unwrap();
    assert!(ex.step_s > 10.0 * rk.step_s, "{} {}", ex.step_s, rk.step_s);
    for ((_, _, x), (_, _, y)) in rk.load_sharing.iter().zip(ex.load_sharing.iter()) {
        assert!(
            (x.global_sl - y.global_sl).abs() < 1e-3 * x.global_sl,
            "{} vs {}",
            x.global_sl,
            y.global_sl
        );
    }
    let bad = windtrain_core::config::load_value::<Scenario>(
        serde_json::to_value(scenario()).unwrap(),
        &["gear_solver.integrator=euler".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(bad.contains("integrator"), "{bad}");
}

#[test]
fn the_default_is_auto_and_every_run_says_which_integrator_ran_and_why() {
    // Issue 20: auto by default, exact on the paper's linear gearbox, RK4 where an option makes
    // the model nonlinear; the gear series and the run summary carry the choice and its reason.
    let mut s = scenario();
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    assert_eq!(s.gear_solver.integrator, GearIntegrator::Auto);
    let r = windtrain_study::run_scenario(&s, &Progress::new()).unwrap();
    assert_eq!(r.gear.integrator, "exact");
    assert!(
        r.gear.integrator_reason.contains("auto"),
        "{}",
        r.gear.integrator_reason
    );
    let sum = windtrain_study::RunSummary::of(&r).unwrap();
    assert_eq!(sum.gear_integrator, "exact");
    assert_eq!(sum.gear_integrator_reason, r.gear.integrator_reason);
    let mut nl = s.clone();
    nl.gearbox.contact_loss = true;
    let (aero, _) = aero_stage(&nl, &Progress::new()).unwrap();
    let g = gear_stage(&nl, &aero, &Progress::new()).unwrap();
    assert_eq!(g.integrator, "rk4");
    assert!(
        g.integrator_reason.contains("gearbox.contact_loss"),
        "{}",
        g.integrator_reason
    );
    let mut rk = s.clone();
    rk.gear_solver.integrator = GearIntegrator::Rk4;
    let g = gear_stage(&rk, &aero, &Progress::new()).unwrap();
    assert_eq!(g.integrator, "rk4");
    assert!(
        g.integrator_reason.contains("paper's method"),
        "{}",
        g.integrator_reason
    );
}
