//! The optional nonlinear mesh models (off by default, as in the paper): rectangular stiffness wave
//! and contact loss with backlash.

#![allow(missing_docs, clippy::unwrap_used)]

use windtrain_core::Progress;
use windtrain_gear::*;

fn run(c: &GearboxConfig, torque: f64, duration: f64) -> (GearModel, GearRun) {
    let m = GearModel::new(c).unwrap();
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: duration,
        transient_s: 0.5 * duration,
        output_rate_hz: 20_000.0,
        ..Default::default()
    };
    let r = simulate(&m, &TorqueSeries::constant(torque), &sim, &Progress::new()).unwrap();
    (m, r)
}

/// Mesh forces of a run without torque (no load sharing is defined there, so through `integrate`).
fn unloaded_forces(c: &GearboxConfig, duration: f64) -> Vec<Vec<f64>> {
    let m = GearModel::new(c).unwrap();
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: duration,
        transient_s: 0.5 * duration,
        output_rate_hz: 20_000.0,
        ..Default::default()
    };
    let mut rec = FullRecorder::default();
    let torque = TorqueSeries::constant(0.0);
    integrate(&m, &torque, &sim, &Progress::new(), None, &mut rec).unwrap();
    rec.mesh_force_n
}

#[test]
fn stiffness_wave_excites_the_mesh_frequency_and_keeps_torque_balance() {
    let c = GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        mesh_stiffness_variation: MeshStiffnessVariation::Rectangular,
        ..Default::default()
    };
    let t_c = 1.302e6;
    let lim_const = stability_limit(&GearModel::new(&GearboxConfig::default()).unwrap()).unwrap();
    let (m, r) = run(&c, t_c, 0.5);
    // The stiffest instant sets the step limit: below the constant-stiffness one.
    assert!(r.step_limit_s.unwrap() < lim_const.limit_s);
    let lay = m.layout;
    let fm = m.mesh_frequency_rad_s / (2.0 * std::f64::consts::PI);
    // Average over the last 4 mesh periods of the summed sun-mesh force.
    let n_per = (4.0 / fm * 20_000.0).round() as usize;
    let ns = r.time_s.len();
    let mut mean = 0.0;
    let mut swing: f64 = 0.0;
    for k in ns - n_per..ns {
        let mut sum = 0.0;
        for s in Side::BOTH {
            for p in 0..lay.planets {
                sum += r.mesh_force_n[lay.mesh_index(MeshKind::SunPlanet, s, p)][k];
            }
        }
        mean += sum / n_per as f64;
        let f1 = r.mesh_force_n[0][k];
        swing = swing.max((f1 - r.mesh_force_n[0][ns - n_per]).abs());
    }
    let g = &m.geometry;
    let want = t_c / g.ratio / (g.sun_base_radius_m * g.base_helix_angle_rad.cos());
    // Torque balance of the sun holds on average over whole mesh periods (its inertial torque
    // averages out once the response is periodic); 4 periods sampled at 20 kHz, residual
    // transients at 0.25 s: 1e-3.
    assert!((mean / want - 1.0).abs() < 1e-3, "{mean} vs {want}");
    // Without any transmission error the stiffness wave alone makes the mesh force fluctuate.
    assert!(swing > 1e-3 * want / 6.0, "{swing}");
    // Phased planets see the stiffness change at different times: sharing is no longer exact.
    assert!(r.global.sp_left > 1.0 + 1e-6);
}

#[test]
fn contact_loss_clips_the_mesh_force_and_backlash_sets_back_contact() {
    // No torque and a 20 um transmission error: the linear mesh would pull (negative force).
    let base = GearboxConfig {
        te_sun_planet_m: vec![20e-6],
        te_ring_planet_m: vec![20e-6],
        ..Default::default()
    };
    let lin = unloaded_forces(&base, 0.2);
    let min_lin = lin.iter().flatten().cloned().fold(f64::MAX, f64::min);
    assert!(min_lin < 0.0);
    let wide = GearboxConfig {
        contact_loss: true,
        backlash_m: 1e-3,
        ..base.clone()
    };
    let cl = unloaded_forces(&wide, 0.2);
    let all: Vec<f64> = cl.iter().flatten().cloned().collect();
    assert!(
        all.iter().all(|&f| f >= 0.0),
        "a wide backlash never reaches the back flank"
    );
    assert!(
        all.iter().filter(|&&f| f == 0.0).count() > all.len() / 10,
        "teeth separate"
    );
    // A backlash smaller than the error amplitude: back-flank contact, negative forces again.
    let narrow = GearboxConfig {
        contact_loss: true,
        backlash_m: 2e-6,
        ..base
    };
    let bk = unloaded_forces(&narrow, 0.2);
    let min_bk = bk.iter().flatten().cloned().fold(f64::MAX, f64::min);
    assert!(min_bk < 0.0);
    // With the nominal torque the teeth stay in contact and contact loss changes nothing.
    let loaded = GearboxConfig {
        contact_loss: true,
        ..GearboxConfig::default()
    };
    let (_, a) = run(&loaded, 1.302e6, 0.1);
    let (_, b) = run(&GearboxConfig::default(), 1.302e6, 0.1);
    assert_eq!(a.global, b.global);
}
