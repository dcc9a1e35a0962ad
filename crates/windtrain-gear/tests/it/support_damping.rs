//! Support damping as a damping ratio (`support_damping_ratio`, review M5): the paper's
//! C = 0.002 s K over-damps stiff calibrated supports (zeta = 0.001 sqrt(K / m), 2-6) and those
//! dashpots set the RK4 step; a ratio per support, C = 2 zeta sqrt(K m), leaves the default
//! unchanged and lets the calibrated gearbox step at the mesh modes' limit.

#![allow(missing_docs, clippy::unwrap_used)]

use windtrain_gear::*;

/// The gearbox section of data/scenarios/paper-calibrated.toml (the fields that differ from the
/// defaults).
pub fn calibrated() -> GearboxConfig {
    GearboxConfig {
        carrier_support_n_per_m: 1e8,
        planet_coupling_n_per_m: 3e9,
        planet_support_n_per_m: 1e9,
        ring_support_n_per_m: 1e10,
        ring_torsional_support_n_per_m: 1e9,
        sun_support_n_per_m: 1_238_489_957.129_358_5,
        te_ring_planet_m: vec![6.937_059_446_788_828e-5],
        te_sun_planet_m: vec![5e-6],
        te_stagger_rad: std::f64::consts::FRAC_PI_2,
        ..Default::default()
    }
}

#[test]
fn the_default_keeps_the_papers_damping_bit_for_bit() {
    // None is the paper's C = support_damping_s K: the damping matrix is that of the explicit
    // paper choice, and of K_support x 0.002 s on a grounded DOF (the sun's x: only its support
    // and the meshes act there, and the meshes' damping is the same in both models).
    let a = GearModel::new(&GearboxConfig::default()).unwrap();
    let b = GearModel::new(&GearboxConfig {
        support_damping_ratio: None,
        support_damping_s: 0.002,
        ..Default::default()
    })
    .unwrap();
    assert_eq!(a.damping_matrix(), b.damping_matrix());
}

#[test]
fn a_damping_ratio_gives_that_ratio_per_support_and_frees_the_rk4_step() {
    let zeta = 0.05;
    let paper = GearModel::new(&calibrated()).unwrap();
    let ratio = GearModel::new(&GearboxConfig {
        support_damping_ratio: Some(zeta),
        ..calibrated()
    })
    .unwrap();
    // The paper's choice on the calibrated ring support (K_r 1e10 N/m on a 335.65 kg ring half):
    // zeta = 0.002 K / (2 sqrt(K m)) = 5.46, over-damped (review M5: 5.5). The option's value on
    // the same DOF is zeta: the difference of the two damping matrices there is the support
    // alone (the mesh damping is common), so it reads the support's own dashpot.
    let lay = &paper.layout;
    let i = lay.ring(Side::Left);
    let m = paper.mass_diagonal()[i];
    let k = 1e10;
    let (cp, cr) = (
        paper.damping_matrix()[(i, i)],
        ratio.damping_matrix()[(i, i)],
    );
    let support_paper = 0.002 * k;
    let mesh = cp - support_paper;
    let zeta_paper = support_paper / (2.0 * (k * m).sqrt());
    assert!((zeta_paper - 5.458).abs() < 1e-3, "{zeta_paper}");
    let zeta_got = (cr - mesh) / (2.0 * (k * m).sqrt());
    assert!((zeta_got - zeta).abs() < 1e-9, "{zeta_got}");
    // RK4 step (measured, docs/model.md): the paper's dashpots put a real eigenvalue at
    // -9.4e4 1/s that sets the limit at 2.95e-5 s; with zeta = 0.05 the limit is the mesh modes'
    // (an oscillatory eigenvalue near 26 300 rad/s), 1.115e-4 s, as for the default gearbox
    // (1.109e-4 s).
    let lp = stability_limit(&paper).unwrap();
    let lr = stability_limit(&ratio).unwrap();
    eprintln!(
        "calibrated: paper {:.4e} s at {:?}; zeta {zeta}: {:.4e} s at {:?}",
        lp.limit_s, lp.critical_eigenvalue, lr.limit_s, lr.critical_eigenvalue
    );
    assert!(lp.critical_eigenvalue.1 == 0.0 && lp.limit_s < 3.5e-5);
    assert!(lr.critical_eigenvalue.1.abs() > 1e4 && lr.limit_s > 1.0e-4);
}
