//! The gearbox in the drivetrain: a controlled run drives the carrier with the low-speed-shaft
//! torque at the rotor's speed, not with the aerodynamic torque at the nominal speed.

use windtrain_core::Progress;
use windtrain_study::pipeline::{AeroSeries, carrier_speed_of, gear_input_torque};
use windtrain_study::{Scenario, gear_stage};

fn short() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 1.0;
    s.simulation.transient_s = 0.3;
    s
}

/// A torque history with a 5 % ripple at 1.7 Hz about `mean`, N m.
fn ripple(time_s: &[f64], mean: f64) -> Vec<f64> {
    time_s
        .iter()
        .map(|t| mean * (1.0 + 0.05 * (std::f64::consts::TAU * 1.7 * t).sin()))
        .collect()
}

#[test]
fn a_controlled_run_drives_the_gear_with_the_shaft_torque_at_its_speed() {
    // The same gear run two ways: (a) an aero series of a controlled run, whose aerodynamic torque
    // is 25 % above its shaft torque and whose rotor turns at 1.2 rad/s; (b) a prescribed run at
    // 1.2 rad/s whose hub torque is that shaft torque. The gearbox sees the same input in both,
    // so its load sharing must be the same bit for bit; before the coupling (a) was driven by the
    // aerodynamic torque at the scenario's 11 rpm.
    let s = short();
    let time_s: Vec<f64> = (0..=220).map(|k| k as f64 * 0.005).collect();
    let shaft = ripple(&time_s, 1.05e6);
    let n = time_s.len();
    let omega = 1.2;
    let controlled = AeroSeries {
        time_s: time_s.clone(),
        azimuth_rad: time_s.iter().map(|t| omega * t).collect(),
        hub_torque_n_m: shaft.iter().map(|t| 1.25 * t).collect(),
        shaft_torque_n_m: shaft.clone(),
        rotor_speed_rad_s: vec![omega; n],
        ..AeroSeries::default()
    };
    assert_eq!(gear_input_torque(&controlled), &shaft[..]);
    let rpm = carrier_speed_of(&controlled).unwrap().unwrap();
    assert!((rpm - omega * 60.0 / std::f64::consts::TAU).abs() < 1e-12);
    let mut prescribed_s = s.clone();
    prescribed_s.turbine.rotor_speed_rpm = Some(rpm);
    let prescribed = AeroSeries {
        hub_torque_n_m: shaft,
        shaft_torque_n_m: Vec::new(),
        rotor_speed_rad_s: Vec::new(),
        ..controlled.clone()
    };
    let p = Progress::new();
    let a = gear_stage(&s, &controlled, &p).unwrap();
    let b = gear_stage(&prescribed_s, &prescribed, &p).unwrap();
    assert_eq!(a.load_sharing, b.load_sharing);
    assert_eq!(a.sun_planet_force_n, b.sun_planet_force_n);
    // And the aerodynamic torque at 11 rpm is a different load (the old coupling).
    let mut old = controlled.clone();
    old.shaft_torque_n_m.clear();
    old.rotor_speed_rad_s.clear();
    let c = gear_stage(&s, &old, &p).unwrap();
    let mean = |x: &[Vec<f64>]| x.iter().flatten().sum::<f64>() / x.iter().flatten().count() as f64;
    let ratio = mean(&c.sun_planet_force_n.left) / mean(&a.sun_planet_force_n.left);
    // Mesh forces are proportional to the carrier torque in this linear model: 1.25 to within
    // the transient's share of the window average (1e-3).
    assert!((ratio - 1.25).abs() < 1e-3, "force ratio {ratio}");
}

#[test]
fn a_rotor_speed_that_cannot_turn_the_carrier_is_refused() {
    let mut a = AeroSeries {
        time_s: vec![0.0, 1.0],
        hub_torque_n_m: vec![1e6, 1e6],
        rotor_speed_rad_s: vec![0.0, 0.0],
        ..AeroSeries::default()
    };
    let e = carrier_speed_of(&a).unwrap_err().to_string();
    assert!(e.contains("rotor_speed_rad_s"), "{e}");
    a.rotor_speed_rad_s = vec![f64::NAN, 1.0];
    assert!(carrier_speed_of(&a).is_err());
}
