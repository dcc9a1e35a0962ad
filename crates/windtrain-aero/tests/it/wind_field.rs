//! The rotor driven by the wind stage's own field (turbulence off, paper shear and tower shadow
//! on): the hub torque dips when a blade passes 180 deg, and the mean torque lies near the
//! steady value at the hub wind speed (shear raises the upper half and lowers the lower half).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::{AeroRunConfig, OperatingPoint, Turbine, simulate, steady_point};
use windtrain_core::Progress;
use windtrain_wind::{WindConfig, generate};

#[test]
fn wind_stage_shadow_gives_dips_at_blade_passage() {
    let t = Turbine::paper().unwrap();
    let cfg = WindConfig {
        turbulence: false,
        wind_shear: true,
        tower_shadow: true,
        hub_height_m: t.hub_height_m,
        overhang_m: t.overhang_m,
        duration_s: 20.0,
        ..Default::default()
    };
    let field = generate(&cfg, &Progress::new()).unwrap();
    let period = 60.0 / t.rotor_speed_rpm;
    let n = 360;
    let dt = period / n as f64;
    let run = AeroRunConfig {
        dt_s: dt,
        duration_s: dt * (n - 1) as f64,
        ..Default::default()
    };
    let ts = simulate(&t, &field, &run, &Progress::new()).unwrap();
    let q = &ts.hub_torque_n_m;
    let kmin = (0..q.len()).min_by(|&i, &j| q[i].total_cmp(&q[j])).unwrap();
    let psi = ts.azimuth_rad[kmin].to_degrees();
    // the deepest dip: some blade at 180 deg (blade 1 at 60, 180 or 300 deg), one-degree sampling
    let off = [60.0, 180.0, 300.0]
        .iter()
        .map(|a| (psi - a).abs())
        .fold(f64::MAX, f64::min);
    println!("deepest dip at blade-1 azimuth {psi:.1} deg");
    assert!(off <= 1.0, "{psi}");
    let mean = q.iter().sum::<f64>() / q.len() as f64;
    let s = steady_point(
        &t,
        &OperatingPoint {
            wind_speed_m_s: cfg.mean_speed_m_s,
            rotor_speed_rpm: t.rotor_speed_rpm,
            pitch_rad: 0.0,
        },
    )
    .unwrap();
    println!("mean {mean:.0} N m vs steady {:.0} N m", s.torque_n_m);
    // shear 0.2 changes the disc-averaged cube of the speed by well under 1 % and the shadow
    // takes a few percent off while a blade passes: within 5 %
    assert!((mean / s.torque_n_m - 1.0).abs() < 0.05);
    assert!(ts.n_no_valid_phi.iter().all(|&x| x == 0));
}
