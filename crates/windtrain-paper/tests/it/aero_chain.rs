//! End-to-end checks of the wind -> rotor half of the pipeline on short runs.

use windtrain_core::Progress;
use windtrain_paper::analyses::harmonic_amplitude;
use windtrain_study::Scenario;
use windtrain_study::pipeline::aero_stage;

fn short(turbulence: bool, shear: bool, shadow: bool) -> Scenario {
    let mut s = Scenario::default();
    s.wind.turbulence = turbulence;
    s.wind.wind_shear = shear;
    s.wind.tower_shadow = shadow;
    // Exactly one revolution at 11 rpm, 600 steps.
    // One revolution at the paper rotor's speed (Table 1: 11 rpm), set explicitly.
    s.turbine.rotor_speed_rpm = Some(11.0);
    s.simulation.duration_s = 60.0 / 11.0;
    s.aero.dt_s = s.simulation.duration_s / 600.0;
    s.simulation.transient_s = 0.0;
    s
}

#[test]
fn steady_uniform_wind_gives_constant_hub_torque() {
    let (a, _) = aero_stage(&short(false, false, false), &Progress::new()).unwrap();
    let mean = a.hub_torque_n_m.iter().sum::<f64>() / a.hub_torque_n_m.len() as f64;
    assert!(mean > 0.0);
    // Uniform axial inflow and zero tilt/cone: every azimuth sees the same flow, so the torque is
    // constant to the BEM solver's tolerance (Brent to ~1e-10 in phi): 1e-8 relative.
    for v in &a.hub_torque_n_m {
        assert!((v - mean).abs() < 1e-8 * mean, "{v} vs {mean}");
    }
}

#[test]
fn shear_alone_gives_a_3p_hub_ripple_and_1p_blade_ripple() {
    let s = short(false, true, false);
    let (a, _) = aero_stage(&s, &Progress::new()).unwrap();
    // Unwrapped phase from the constant rotor speed (the azimuth is reported modulo 2 pi).
    let omega = s.stage_configs().unwrap().turbine.rotor_speed_rpm * std::f64::consts::TAU / 60.0;
    let phase: Vec<f64> = a.time_s.iter().map(|t| omega * t).collect();
    let hub = &a.hub_torque_n_m;
    let mean = hub.iter().sum::<f64>() / hub.len() as f64;
    let h3 = harmonic_amplitude(hub, &phase, 3.0);
    let h1 = harmonic_amplitude(hub, &phase, 1.0);
    let h2 = harmonic_amplitude(hub, &phase, 2.0);
    // Three identical blades 120 deg apart: the hub sums their 1P ripples, which cancel, so only
    // multiples of 3P survive. The 3P ripple is small but present; 1P and 2P are at the level of
    // sampling error (the revolution is sampled at dt, not exactly periodic).
    assert!(h3 > 1e-4 * mean, "3P {h3} vs mean {mean}");
    assert!(h1 < 0.05 * h3 && h2 < 0.05 * h3, "1P {h1} 2P {h2} 3P {h3}");
    // Each blade carries a 1P ripple much larger than the hub's 3P.
    let b1 = harmonic_amplitude(&a.blade_torque_n_m[0], &phase, 1.0);
    assert!(b1 > 3.0 * h3, "blade 1P {b1} vs hub 3P {h3}");
}
