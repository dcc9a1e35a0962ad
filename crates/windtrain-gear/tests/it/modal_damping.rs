//! Modal damping ratios of `GearModel::modal_analysis` against first-order perturbation theory
//! (zeta_i -> phi_i^T C phi_i / (2 w_i) as the damping goes to zero, a sum over a cluster of
//! equal frequencies), their linearity in the damping, and the conservative gyroscopic terms
//! (no damping ratio from G alone).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers

use windtrain_gear::*;

fn scaled(f: f64, gyroscopic: bool) -> GearModel {
    let d = GearboxConfig::default();
    GearModel::new(&GearboxConfig {
        mesh_damping_ratio: f * d.mesh_damping_ratio,
        support_damping_s: f * d.support_damping_s,
        gyroscopic,
        ..d
    })
    .unwrap()
}

/// Elastic modes' zeta, in mode order; the rigid-body mode has none.
fn zetas(m: &GearModel) -> Vec<f64> {
    let modes = m.modal_analysis().unwrap().modes;
    assert_eq!(modes[0].class, ModeClass::RigidBody);
    assert!(modes[0].damping_ratio.is_none());
    modes[1..]
        .iter()
        .map(|x| {
            x.damping_ratio
                .expect("every elastic mode has a damping ratio")
        })
        .collect()
}

#[test]
fn default_gearbox_has_a_positive_damping_ratio_per_elastic_mode() {
    let z = zetas(&scaled(1.0, false));
    assert!(z.iter().all(|&x| x > 0.0 && x.is_finite()), "{z:?}");
}

#[test]
fn damping_ratio_vanishes_with_the_damping_and_is_linear_in_it() {
    // No damping: the eigenvalues are on the imaginary axis up to rounding. The Schur
    // decomposition's eigenvalue error is of order 2n eps |A|, and |A| / |lambda| reaches ~1e4
    // between the stiffest and the softest mode, so |zeta| stays below ~1e-8 (seen: 3e-9); the
    // default ratios are 1e5 times larger.
    let z0 = zetas(&scaled(0.0, false));
    assert!(z0.iter().all(|x| x.abs() < 1e-7), "{z0:?}");
    // Small damping: zeta is linear in C to first order (the second-order term is of relative
    // size zeta, here <= 1e-4), so zeta / f agrees between f = 1e-4 and 1e-5 to 1e-3.
    let (a, b) = (zetas(&scaled(1e-4, false)), zetas(&scaled(1e-5, false)));
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        let (x, y) = (x / 1e-4, y / 1e-5);
        assert!((x - y).abs() < 1e-3 * x.abs(), "mode {}: {x} vs {y}", i + 1);
    }
}

#[test]
fn light_damping_ratio_matches_first_order_perturbation() {
    // zeta_i = phi_i^T C phi_i / (2 w_i) + O(C^2) for mass-normalised undamped shapes phi_i;
    // within a cluster of equal frequencies only the sum (the trace of Phi^T C Phi over the
    // cluster) is invariant. f = 1e-5 makes the second-order term ~1e-5 relative; 1e-3 allows
    // for the clusters' numerically equal frequencies.
    let m = scaled(1e-5, false);
    let modes = m.modal_analysis().unwrap().modes;
    let c = m.damping_matrix();
    let mut i = 1;
    while i < modes.len() {
        let f = modes[i].frequency_hz;
        let mut j = i;
        let (mut got, mut want) = (0.0, 0.0);
        while j < modes.len() && modes[j].frequency_hz == f {
            let phi = nalgebra::DVector::from_vec(modes[j].shape.clone());
            want += (phi.transpose() * &c * &phi)[(0, 0)] / (2.0 * 2.0 * std::f64::consts::PI * f);
            got += modes[j].damping_ratio.unwrap();
            j += 1;
        }
        assert!(
            (got - want).abs() < 1e-3 * want,
            "modes {i}..{j} at {f:.2} Hz: zeta sum {got:.6e}, perturbation {want:.6e}"
        );
        i = j;
    }
}

#[test]
fn gyroscopic_terms_alone_give_no_damping_and_keep_it_with_damping() {
    // G is skew-symmetric: it does no work, so the undamped gyroscopic system stays on the
    // imaginary axis; with damping every elastic mode gets a positive ratio as before.
    let z0 = zetas(&scaled(0.0, true));
    // Rounding only, as without the gyroscopic terms (damping_ratio_vanishes_with_the_damping).
    assert!(z0.iter().all(|x| x.abs() < 1e-7), "{z0:?}");
    let z = zetas(&scaled(1.0, true));
    assert!(z.iter().all(|&x| x > 0.0 && x.is_finite()), "{z:?}");
}
