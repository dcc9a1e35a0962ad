//! Modal analysis at extreme supports (reliability probes GM1, G22): the deflated, mass-normalised
//! eigenproblem against references that do not use its solver: the trace identity
//! sum(omega^2) = trace(M^-1 K), a general (non-symmetric) eigensolver of the first-order system,
//! the eigen-residual of every mode, and Lin & Parker's class counts with their multiplicities.

#![allow(clippy::unwrap_used)]

use windtrain_gear::{BoundaryCondition, GearError, GearModel, GearboxConfig, ModeClass};

/// Teeth 40/20/80 assemble for N = 3..6 (as in gear_physics.rs), all four supports `k` N/m.
fn supported(n: usize, k: f64) -> GearboxConfig {
    GearboxConfig {
        sun_teeth: 40,
        planet_teeth: 20,
        ring_teeth: 80,
        planet_count: n,
        sun_support_n_per_m: k,
        planet_support_n_per_m: k,
        ring_support_n_per_m: k,
        carrier_support_n_per_m: k,
        ..Default::default()
    }
}

/// Checks of one model's modes against the references named in the module doc.
fn check_against_references(c: &GearboxConfig) {
    let model = GearModel::new(c).unwrap();
    let a = model.modal_analysis().unwrap();
    let n = model.dofs();
    assert_eq!(a.modes.len(), n);
    // Exactly one rigid-body mode, at exactly 0 Hz, the first.
    let rigid: Vec<_> = a
        .modes
        .iter()
        .filter(|m| m.class == ModeClass::RigidBody)
        .collect();
    assert_eq!(rigid.len(), 1);
    assert_eq!(a.modes[0].class, ModeClass::RigidBody);
    assert_eq!(a.modes[0].frequency_hz, 0.0);
    assert!(a.modes[1].frequency_hz > 0.0);
    let k = model.stiffness_matrix();
    let m = model.mass_diagonal();
    // Trace identity: sum of omega_i^2 equals trace(M^-1 K) exactly in exact arithmetic; the
    // rounding of a backward-stable solver is n eps |A| per eigenvalue, far under 1e-10 here.
    let trace: f64 = (0..n).map(|i| k[(i, i)] / m[i]).sum();
    let w2: f64 = a
        .modes
        .iter()
        .map(|md| (2.0 * std::f64::consts::PI * md.frequency_hz).powi(2))
        .sum();
    assert!((w2 / trace - 1.0).abs() < 1e-10, "{w2} vs {trace}");
    // Residual |K phi - omega^2 M phi| against |K phi| for every mode: the pairs are eigenpairs.
    let kmax = k.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    for md in &a.modes {
        let w2 = (2.0 * std::f64::consts::PI * md.frequency_hz).powi(2);
        let phi = nalgebra::DVector::from_vec(md.shape.clone());
        let kphi = &k * &phi;
        let r: f64 = (0..n)
            .map(|i| (kphi[i] - w2 * m[i] * phi[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        // n eps |K| |phi| with a factor 100 of slack for the accumulation over n terms.
        let scale = kmax * phi.norm();
        assert!(
            r <= 100.0 * n as f64 * f64::EPSILON * scale,
            "{r} vs {scale}"
        );
    }
    // A different algorithm: the complex eigenvalues i omega of [[0, I], [-M^-1 K, 0]] (no
    // gyroscopic terms, so its frequencies are those of K, M). Non-symmetric QR has absolute
    // errors of order n eps |M^-1 K| in omega itself (not omega^2), times the eigenvalue
    // condition of this non-normal matrix, which grows with omega: the low modes get that bound
    // (factor 100 of slack), the high ones 1e-5 relative (2e-6 seen at 18.7 kHz with 1e12 N/m
    // supports), while the symmetric solver's own residual is checked above at n eps.
    let general = model.gyroscopic_frequencies_hz().unwrap();
    assert_eq!(general.len(), n - 1);
    let mk = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |s, (i, j)| s.max((k[(i, j)] / m[i]).abs()));
    let tol_hz = 100.0 * n as f64 * f64::EPSILON * mk / (2.0 * std::f64::consts::PI);
    for (g, md) in general.iter().zip(&a.modes[1..]) {
        assert!(
            (g - md.frequency_hz).abs() <= tol_hz.max(1e-5 * md.frequency_hz),
            "{g} vs {} (tol {tol_hz} Hz)",
            md.frequency_hz
        );
    }
    // Lin & Parker's classes (helical extension, gear_physics.rs): 18 rotational incl. the rigid
    // mode, 13 translational pairs, 8 planet-mode frequencies of multiplicity N - 3.
    let np = c.planet_count;
    let count = |cl: ModeClass| a.modes.iter().filter(|md| md.class == cl).count();
    assert_eq!(count(ModeClass::Rotational) + 1, 18);
    assert_eq!(count(ModeClass::Translational), 26);
    assert_eq!(count(ModeClass::Planet), 8 * (np - 3));
    for md in &a.modes {
        let want = match md.class {
            ModeClass::RigidBody | ModeClass::Rotational => 1,
            ModeClass::Translational => 2,
            ModeClass::Planet => np - 3,
        };
        assert_eq!(
            md.multiplicity, want,
            "{:?} at {} Hz",
            md.class, md.frequency_hz
        );
    }
    assert!(a.condition_number.is_finite() && a.condition_number >= 1.0);
    assert!(a.relative_error <= windtrain_gear::MODAL_TOLERANCE);
}

#[test]
fn extreme_supports_match_independent_references() {
    for k in [1e6, 1e9, 1e12] {
        for np in [3, 5] {
            check_against_references(&supported(np, k));
        }
    }
    // The drivetrain boundary condition has the same single free rotation (rotor, gearbox and
    // generator turning together).
    let c = GearboxConfig {
        boundary_condition: BoundaryCondition::Drivetrain,
        ..supported(3, 1e12)
    };
    let model = GearModel::new(&c).unwrap();
    let a = model.modal_analysis().unwrap();
    assert_eq!(a.modes[0].frequency_hz, 0.0);
    assert!(a.modes[1..].iter().all(|m| m.frequency_hz > 0.0));
}

/// Probes GM1 and G22: a mesh stiffness or a mass near 1e300 used to give dozens of "rigid-body"
/// modes at 0 Hz with exit code 0; now the conditioning is reported and the problem refused.
#[test]
fn unresolvable_spectrum_is_refused_with_its_conditioning() {
    // Inside every field's range but 7e13 apart: a 1e6 kg sun on a 1e3 N/m support meshing at
    // 1e13 N/m (measured: the lowest frequency would be good to 0.7 relative only).
    let valid_but_unresolvable = GearboxConfig {
        sun_support_n_per_m: 1e3,
        sun_planet_mesh_n_per_m: 1e13,
        sun_inertia_kg_m2: 1e-3,
        sun_mass_kg: 1e6,
        ..Default::default()
    };
    let e = GearModel::new(&valid_but_unresolvable)
        .unwrap()
        .modal_analysis()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ill-conditioned") && e.contains("sun_L_z"),
        "{e}"
    );
    for c in [
        GearboxConfig {
            sun_planet_mesh_n_per_m: 1e300,
            ..Default::default()
        },
        GearboxConfig {
            sun_mass_kg: 1e300,
            ..Default::default()
        },
    ] {
        let model = match GearModel::new(&c) {
            Ok(m) => m,
            Err(e) => {
                // refused even earlier (configuration): also fine, if it names the problem
                assert!(matches!(e, GearError::Config(_)), "{e}");
                continue;
            }
        };
        let e = model.modal_analysis().unwrap_err();
        let s = e.to_string();
        assert!(matches!(e, GearError::Numerical(_)), "{s}");
        assert!(
            s.contains("ill-conditioned") || s.contains("non-finite"),
            "{s}"
        );
    }
}
