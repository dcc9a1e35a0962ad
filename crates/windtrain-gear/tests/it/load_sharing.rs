//! Load sharing (eqs. 39-40, whole planet, K_gamma) against independent results: the classic
//! floating-member and pin-error closed forms (reviews/gear.md section 1, Bodas-Kahraman / Singh
//! pattern), output-rate independence, and the defects of issue 10 (each test failed before its
//! fix).

#![allow(missing_docs, clippy::unwrap_used)]

use windtrain_core::{Progress, Validate};
use windtrain_gear::*;

/// Paper gearbox, no transmission errors, the given supports (N/m) and a tangential pin error of
/// planet 1 (m).
fn pin_case(n: usize, k_sun: f64, k_planet: f64, k_rest: f64, error_m: f64) -> GearboxConfig {
    let mut c = GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        sun_support_n_per_m: k_sun,
        planet_support_n_per_m: k_planet,
        ring_support_n_per_m: k_rest,
        carrier_support_n_per_m: k_rest,
        ..Default::default()
    };
    if n == 4 {
        c.sun_teeth = 24;
        c.planet_teeth = 40;
        c.ring_teeth = 104;
        c.planet_count = 4;
    }
    let mut e = vec![0.0; n];
    e[0] = error_m;
    c.planet_position_error_m = e;
    c
}

fn max4(g: &PerMeshSide<f64>) -> f64 {
    g.iter()
        .map(|(_, _, v)| *v)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Tangential stiffness of one planet half against its pin with rigid central members:
/// k_t = [1/K_p + 1/(4 a^2 k_sp k_rp / (k_sp + k_rp))]^-1, a = cos(beta_b) cos(alpha_t)
/// (reviews/gear.md 1b), and the tangential pin force per half F_t = T / (2 N r_c).
fn k_t_and_f_t(m: &GearModel, k_planet: f64) -> (f64, f64) {
    let g = &m.geometry;
    let a = g.base_helix_angle_rad.cos() * g.transverse_pressure_angle_rad.cos();
    let (k_sp, _) = m.mesh_stiffness_damping(MeshKind::SunPlanet, Side::Left, 0);
    let (k_rp, _) = m.mesh_stiffness_damping(MeshKind::RingPlanet, Side::Left, 0);
    let k_mesh = 4.0 * a * a * k_sp * k_rp / (k_sp + k_rp);
    let k_t = 1.0 / (1.0 / k_planet + 1.0 / k_mesh);
    let n = m.layout.planets as f64;
    let f_t = m.config.nominal_carrier_torque_n_m() / (2.0 * n * g.carrier_radius_m);
    (k_t, f_t)
}

#[test]
fn three_planets_with_a_floating_sun_share_a_pin_error() {
    // Classic result: a floating sun absorbs the k = 0, +-1 components of any 3-planet error
    // pattern. gear.md 1a: 1.00000 at K_s = 1e4 for K_p = 1e9 and 1e10; 1e-3 is the literature
    // tolerance of the issue.
    for k_p in [1e9, 1e10] {
        let m = GearModel::new(&pin_case(3, 1e4, k_p, 1e11, 50e-6)).unwrap();
        let s = m
            .static_solution(m.config.nominal_carrier_torque_n_m())
            .unwrap();
        let sl = max4(&s.global);
        assert!((sl - 1.0).abs() < 1e-3, "K_p {k_p:e}: SL {sl}");
    }
}

#[test]
fn stiff_sun_sl_is_linear_in_the_pin_error_and_matches_the_closed_form() {
    // sl_1 = 1 + (2/3) k_t e / F_t with rigid central members (gear.md 1b). Supports 1e12/1e13
    // stand in for rigid; what the closed form leaves out (finite support compliance, 1e-2..1e-3
    // of the mesh compliance) bounds the agreement of SL - 1 at 1 % (seen: 0.3-0.4 %).
    for (k_p, k_rigid) in [(1e9, 1e12), (1e10, 1e13)] {
        let sl_of = |e: f64| {
            let m = GearModel::new(&pin_case(3, k_rigid, k_p, k_rigid, e)).unwrap();
            let s = m
                .static_solution(m.config.nominal_carrier_torque_n_m())
                .unwrap();
            (m, max4(&s.global))
        };
        let (m, sl50) = sl_of(50e-6);
        let (_, sl100) = sl_of(100e-6);
        // The model is linear: doubling the error doubles SL - 1 (rounding only).
        assert!(
            ((sl100 - 1.0) / (sl50 - 1.0) - 2.0).abs() < 1e-8,
            "{sl50} {sl100}"
        );
        let (k_t, f_t) = k_t_and_f_t(&m, k_p);
        let hand = 1.0 + 2.0 / 3.0 * k_t * 50e-6 / f_t;
        let rel = (sl50 - 1.0) / (hand - 1.0) - 1.0;
        assert!(rel.abs() < 1e-2, "K_p {k_p:e}: SL {sl50} vs hand {hand}");
    }
}

#[test]
fn four_planets_with_a_floating_sun_keep_the_k2_component() {
    // N = 4 (24/40/104): the floating sun removes k = 0, +-1; the k = 2 part e/4 stays, so
    // sl = 1 + k_t e / (4 F_t): 1.03911 and 1.28901 at K_p = 1e9 and 1e10 (gear.md 1c). K_s = 1e4
    // leaves a residual of order K_s / k_t = 1e-5..1e-6 of SL - 1; 1e-3 relative allows for it.
    for (k_p, paper_hand) in [(1e9, 1.03911), (1e10, 1.28901)] {
        let m = GearModel::new(&pin_case(4, 1e4, k_p, 1e11, 50e-6)).unwrap();
        let s = m
            .static_solution(m.config.nominal_carrier_torque_n_m())
            .unwrap();
        let sl = max4(&s.global);
        let (k_t, f_t) = k_t_and_f_t(&m, k_p);
        let hand = 1.0 + k_t * 50e-6 / (4.0 * f_t);
        assert!(
            ((sl - 1.0) / (hand - 1.0) - 1.0).abs() < 1e-3,
            "{sl} vs {hand}"
        );
        assert!((hand - paper_hand).abs() < 1e-4, "{hand} vs {paper_hand}");
        // Planets 1 and 3 (opposite) overloaded together: the classic pattern.
        let lay = m.layout;
        let sl_of = |p| s.sl[lay.mesh_index(MeshKind::RingPlanet, Side::Left, p)];
        eprintln!(
            "N = 4, K_p {k_p:e}: sl {:?}",
            (0..4).map(sl_of).collect::<Vec<_>>()
        );
        assert!(
            (sl_of(0) - sl_of(2)).abs() < 1e-3 * (sl - 1.0),
            "{:?}",
            s.sl
        );
        assert!(sl_of(1) < 1.0 && sl_of(3) < 1.0);
    }
}

#[test]
fn whole_planet_sharing_and_k_gamma() {
    // Symmetric gearbox: every whole planet carries the same, K_gamma = 1 (round-off 1e-12).
    let sym = GearModel::new(&pin_case(3, 1e8, 1e8, 1e8, 0.0)).unwrap();
    let s = sym.static_solution(1.302e6).unwrap();
    assert!((s.planet_sharing.k_gamma - 1.0).abs() < 1e-12);
    for r in &s.planet_sharing.helix_left_share.ring_planet {
        assert!((r.mean - 0.5).abs() < 1e-12);
    }
    // A pin error acts on both helices alike and planet moment balance makes the sun and ring
    // meshes of a planet carry the same: the whole-planet sl equals the per-half sl (statics).
    let m = GearModel::new(&pin_case(3, 1e11, 1e10, 1e11, 50e-6)).unwrap();
    let s = m.static_solution(1.302e6).unwrap();
    let w = &s.planet_sharing.whole_planet;
    for sl_half in [s.global.rp_left, s.global.rp_right] {
        assert!((w.ring_planet.global_sl - sl_half).abs() < 1e-9);
    }
    assert!((w.sun_planet.global_sl - s.global.sp_left).abs() < 1e-9);
    assert_eq!(
        s.planet_sharing.k_gamma,
        w.sun_planet.global_sl.max(w.ring_planet.global_sl)
    );
    assert!(s.planet_sharing.k_gamma > 1.3);
}

fn wave_run(output_rate_hz: f64, step_s: Option<f64>) -> GearRun {
    let c = GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        mesh_stiffness_variation: MeshStiffnessVariation::Rectangular,
        ..Default::default()
    };
    let m = GearModel::new(&c).unwrap();
    let sim = GearSimConfig {
        duration_s: 0.5,
        transient_s: 0.2,
        output_rate_hz,
        step_s,
        ..Default::default()
    };
    simulate(&m, &TorqueSeries::constant(1.302e6), &sim, &Progress::new()).unwrap()
}

#[test]
fn global_sl_does_not_depend_on_the_output_rate() {
    // F3: the rectangular stiffness wave makes narrow SL peaks; before the fix 200 Hz gave
    // SL_rp^L 1.121 against 1.277 at 1 kHz. Eq. 40 is now taken at every step: with one step that
    // divides both output intervals the steps are the same and SL agrees to the rounding that the
    // rigid-mode removal at different output times feeds (1e-9).
    let h = 5e-5;
    let slow = wave_run(200.0, Some(h));
    let fast = wave_run(1000.0, Some(h));
    assert_eq!(slow.step_count, fast.step_count);
    for ((_, _, a), (_, _, b)) in slow.global.iter().zip(fast.global.iter()) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    assert!(slow.global.rp_left > 1.1, "{:?}", slow.global);
    // At the automatic step the two rates use slightly different steps (rounded to divide the
    // output interval): the sampled peaks agree to about h / T_mesh (~0.2 %).
    let slow = wave_run(200.0, None);
    let fast = wave_run(1000.0, None);
    for ((_, _, a), (_, _, b)) in slow.global.iter().zip(fast.global.iter()) {
        assert!((a - b).abs() < 5e-3, "{a} vs {b}");
    }
    // The window statistics describe the same set: the max is where the recorder can see it.
    let w = fast.load_sharing.rp_left;
    assert!(w.window_start_s >= 0.2 - 1e-12 && w.window_end_s <= 0.5 + 1e-12);
    assert!((1..=3).contains(&w.max_planet));
    assert_eq!(w.amplitude, w.global_sl - 1.0);
}

#[test]
fn soft_supports_with_a_stiff_carrier_get_a_step_limit() {
    // F1: the Schur decomposition of the first-order system did not converge here and a user
    // step could not bypass it. The limit now always answers, and a user step never asks.
    let c = GearboxConfig {
        sun_support_n_per_m: 1e6,
        planet_support_n_per_m: 1e6,
        carrier_support_n_per_m: 1e10,
        ..Default::default()
    };
    let m = GearModel::new(&c).unwrap();
    let t0 = std::time::Instant::now();
    let lim = stability_limit(&m).unwrap();
    eprintln!("limit {lim:?} in {:.2} s", t0.elapsed().as_secs_f64());
    assert!(lim.limit_s > 0.0 && lim.limit_s.is_finite(), "{lim:?}");
    let torque = TorqueSeries::constant(1.302e6);
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: 0.05,
        transient_s: 0.025,
        ..Default::default()
    };
    let auto = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
    assert!(auto.step_s <= lim.limit_s);
    let user = simulate(
        &m,
        &torque,
        &GearSimConfig {
            step_s: Some(1e-6),
            ..sim
        },
        &Progress::new(),
    )
    .unwrap();
    assert_eq!(user.step_limit_s, None);
    // Same physics at two stable steps: SL agrees to the RK4 error (1e-6).
    assert!((user.global.rp_left - auto.global.rp_left).abs() < 1e-6);
}

#[test]
fn no_net_positive_load_is_an_error_naming_the_cause() {
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    let sim = GearSimConfig {
        duration_s: 0.1,
        transient_s: 0.05,
        ..Default::default()
    };
    // Zero, negative and tiny (1 N m, below 0.1 % of nominal) torque.
    for t in [0.0, -1e6, 1.0] {
        let e = simulate(&m, &TorqueSeries::constant(t), &sim, &Progress::new()).unwrap_err();
        assert!(matches!(e, GearError::NoLoad { .. }), "{t}: {e}");
        assert!(e.to_string().contains("no net positive load"), "{e}");
    }
    for t in [0.0, -1e6] {
        let e = m.static_solution(t).unwrap_err();
        assert!(e.to_string().contains("positive torque"), "{e}");
    }
    // input_power_w = 0 made the nominal torque zero: now refused, naming field and value.
    let c = GearboxConfig {
        input_power_w: 0.0,
        ..Default::default()
    };
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("input_power_w") && e.contains('0'), "{e}");
}

#[test]
fn tensile_static_mesh_force_is_contact_loss() {
    // gear.md 1: a 300 um pin error at K_p = 1e10 with stiff members printed sl 3.68 / -0.34:
    // planets 2 and 3 pull on their meshes. Now an error naming the first such mesh.
    let m = GearModel::new(&pin_case(3, 1e11, 1e10, 1e11, 300e-6)).unwrap();
    let e = m.static_solution(1.302e6).unwrap_err();
    match &e {
        GearError::ContactLoss {
            mesh,
            planet,
            force_n,
            ..
        } => {
            assert_ne!(*planet, 1, "{e}");
            assert!(*force_n < 0.0);
            assert!(e.to_string().contains(mesh.as_str()));
        }
        other => panic!("expected contact loss, got {other}"),
    }
    // 50 um stays in contact.
    let ok = GearModel::new(&pin_case(3, 1e11, 1e10, 1e11, 50e-6)).unwrap();
    assert!(ok.static_solution(1.302e6).is_ok());
}

/// The review's stiff-support case (H1): 0.2 MN m, 40 um transmission errors on both meshes
/// staggered by pi, every support and the planet coupling at 1e10 N/m.
fn pulling_case() -> GearboxConfig {
    GearboxConfig {
        te_ring_planet_m: vec![40e-6],
        te_sun_planet_m: vec![40e-6],
        sun_support_n_per_m: 1e10,
        planet_support_n_per_m: 1e10,
        ring_support_n_per_m: 1e10,
        carrier_support_n_per_m: 1e10,
        planet_coupling_n_per_m: 1e10,
        te_stagger_rad: std::f64::consts::PI,
        ..Default::default()
    }
}

#[test]
fn pulling_contacts_invalidate_the_load_sharing() {
    // H1: the static mean load of a mesh is about 0.2e6 / (3 r cos) ~ 2e4 N while 40 um of TE on
    // a ~1e9 N/m mesh is +-4e4 N: the linear teeth pull (about -7e4 N in the review) and SL
    // came out as 4.02 / 4.24 for 3 planets, above N, which no sharing can be. Both integrators
    // must count the pulling steps and give NaN SL with the computed maximum kept.
    let cfg = pulling_case();
    let m = GearModel::new(&cfg).unwrap();
    let torque = TorqueSeries::constant(2e5);
    for integrator in [GearIntegrator::Rk4, GearIntegrator::Exact] {
        let sim = GearSimConfig {
            duration_s: 0.3,
            transient_s: 0.1,
            integrator,
            ..Default::default()
        };
        let run = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
        let min_force = run
            .mesh_force_n
            .iter()
            .flatten()
            .fold(f64::INFINITY, |a, &b| a.min(b));
        eprintln!(
            "{integrator:?}: tensile {} of {} steps, min force {min_force:.3e} N",
            run.tensile_samples, run.window_samples
        );
        assert!(min_force < 0.0);
        assert!(!run.valid);
        assert!(run.tensile_samples > 0 && run.tensile_samples <= run.window_samples);
        for (_, _, w) in run.load_sharing.iter() {
            assert!(!w.valid);
            assert!(w.global_sl.is_nan() && w.amplitude.is_nan());
            assert!(w.computed_sl.is_finite());
        }
        assert!(run.global.rp_left.is_nan() && run.planet_sharing.k_gamma.is_nan());
        // The computed value is the impossible one the review saw (above N = 3).
        assert!(run.load_sharing.rp_left.computed_sl > 3.0);
    }
    // With contact loss the teeth separate instead of pulling: nothing is flagged.
    let cl = GearModel::new(&GearboxConfig {
        contact_loss: true,
        ..cfg
    })
    .unwrap();
    let sim = GearSimConfig {
        duration_s: 0.3,
        transient_s: 0.1,
        ..Default::default()
    };
    let run = simulate(&cl, &torque, &sim, &Progress::new()).unwrap();
    assert!(run.valid && run.tensile_samples == 0);
}

#[test]
fn the_default_case_has_no_pulling_contact() {
    let m = GearModel::new(&GearboxConfig::default()).unwrap();
    let sim = GearSimConfig {
        duration_s: 0.3,
        transient_s: 0.1,
        ..Default::default()
    };
    let torque = TorqueSeries::constant(m.config.nominal_carrier_torque_n_m());
    let run = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
    assert!(run.valid && run.tensile_samples == 0);
    for (_, _, w) in run.load_sharing.iter() {
        assert!(w.valid && w.tensile_samples == 0);
        assert_eq!(w.global_sl.to_bits(), w.computed_sl.to_bits());
    }
}
