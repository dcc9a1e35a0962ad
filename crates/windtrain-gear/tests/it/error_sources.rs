//! Gear error sources (issue 10, docs/model.md "Gear error sources") against independent
//! results: the member rotation frequencies in the carrier frame, the exact absorption of a
//! radial pin error by planet rotation, the exact equivalence of a tooth-thickness error and a
//! tangential pin error (a change of variables), linearity and superposition of the static
//! solution, the ISO grade step, the herringbone tie, the contact-line stiffness and the
//! gyroscopic terms (first-order perturbation theory). The default configuration must give
//! bit-identical numbers to the build before these options existed.

#![allow(missing_docs, clippy::unwrap_used)]

use windtrain_core::{Progress, Validate};
use windtrain_gear::*;

/// Paper gearbox without transmission errors, with the given supports (N/m).
fn base(k_sun: f64, k_planet: f64, k_rest: f64) -> GearboxConfig {
    GearboxConfig {
        te_sun_planet_m: vec![],
        te_ring_planet_m: vec![],
        sun_support_n_per_m: k_sun,
        planet_support_n_per_m: k_planet,
        ring_support_n_per_m: k_rest,
        carrier_support_n_per_m: k_rest,
        ..Default::default()
    }
}

fn first(v: f64) -> Vec<f64> {
    vec![v, 0.0, 0.0]
}

fn static_of(c: &GearboxConfig) -> StaticSolution {
    let m = GearModel::new(c).unwrap();
    m.static_solution(c.nominal_carrier_torque_n_m()).unwrap()
}

fn max4(g: &PerMeshSide<f64>) -> f64 {
    g.iter()
        .map(|(_, _, v)| *v)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn default_run_is_bit_identical_to_the_build_before_the_error_sources() {
    // Global SL of `windtrain gear simulate --duration-s 0.3 --transient-s 0.1` (defaults,
    // nominal torque) printed by the build before this change (commit 990b6c6), to the last bit.
    // RK4 by name: these are RK4's bits (the reference). Since issue 20 the default is auto (the
    // exact discretisation here), checked against RK4 in exact_discretisation.rs and in
    // crates/windtrain-paper/tests/it/rk4_cross_check.rs.
    let c = GearboxConfig::default();
    let m = GearModel::new(&c).unwrap();
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: 0.3,
        transient_s: 0.1,
        ..Default::default()
    };
    let torque = TorqueSeries::constant(c.nominal_carrier_torque_n_m());
    let r = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
    assert_eq!(r.global.sp_left, 1.0005222695613445);
    assert_eq!(r.global.sp_right, 1.0005312610802068);
    assert_eq!(r.global.rp_left, 1.0005032418865318);
    assert_eq!(r.global.rp_right, 1.0005354553697885);
    // Every new field at an explicit neutral value changes nothing either.
    let neutral = GearboxConfig {
        planet_radial_position_error_m: vec![0.0; 3],
        sun_eccentricity_m: Some(0.0),
        ring_eccentricity_m: Some(0.0),
        carrier_eccentricity_m: Some(0.0),
        planet_eccentricity_m: vec![0.0; 3],
        tooth_thickness_error_sun_planet_m: vec![0.0; 3],
        tooth_thickness_error_ring_planet_m: vec![0.0; 3],
        ..c
    };
    let r2 = simulate(
        &GearModel::new(&neutral).unwrap(),
        &torque,
        &sim,
        &Progress::new(),
    )
    .unwrap();
    assert_eq!(r.global, r2.global);
    assert_eq!(r.mesh_force_n, r2.mesh_force_n);
}

/// Least-squares fit of x(t) = a + b cos(w t) + c sin(w t); returns (amplitude, rms residual).
fn fit(t: &[f64], x: &[f64], w: f64) -> (f64, f64) {
    // Normal equations of the 3-parameter model (3x3, solved directly).
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut atb = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &xi) in t.iter().zip(x) {
        let r = nalgebra::Vector3::new(1.0, (w * ti).cos(), (w * ti).sin());
        ata += r * r.transpose();
        atb += r * xi;
    }
    let p = ata.lu().solve(&atb).unwrap();
    let res: f64 = t
        .iter()
        .zip(x)
        .map(|(&ti, &xi)| {
            let f = p[0] + p[1] * (w * ti).cos() + p[2] * (w * ti).sin();
            (xi - f).powi(2)
        })
        .sum::<f64>()
        / t.len() as f64;
    ((p[1] * p[1] + p[2] * p[2]).sqrt(), res.sqrt())
}

/// sl(t) of planet 1's left sun-planet mesh over t >= t0 from a run of `c`.
fn sl_series(c: &GearboxConfig, duration: f64, t0: f64) -> (Vec<f64>, Vec<f64>) {
    let m = GearModel::new(c).unwrap();
    let sim = GearSimConfig {
        duration_s: duration,
        transient_s: t0,
        output_rate_hz: 200.0,
        ..Default::default()
    };
    let torque = TorqueSeries::constant(c.nominal_carrier_torque_n_m());
    let r = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
    let j = m.layout.mesh_index(MeshKind::SunPlanet, Side::Left, 0);
    let (t, x): (Vec<f64>, Vec<f64>) = r
        .time_s
        .iter()
        .zip(&r.sl[j])
        .filter(|(t, _)| **t >= t0)
        .map(|(t, x)| (*t, *x))
        .unzip();
    (t, x)
}

#[test]
fn sun_runout_oscillates_at_the_sun_speed_relative_to_the_carrier() {
    // A 20 um sun eccentricity turns at (Omega_s - Omega_c) = (z_r / z_s) Omega_c = 5.447 rad/s
    // in the carrier frame (0.867 Hz). The response is quasi-static (lowest mode 41 Hz), so
    // sl(t) is a pure sinusoid at that frequency: the fit at it leaves a residual near zero,
    // while the planet spin (2.92 rad/s) or the ring (1.15 rad/s) frequencies do not fit.
    let mut c = base(1e9, 1e9, 1e9);
    c.sun_eccentricity_m = Some(20e-6);
    let oc = c.carrier_speed_rad_s();
    let w_sun = 104.0 / 22.0 * oc;
    let (t, x) = sl_series(&c, 2.6, 0.3);
    let (amp, res) = fit(&t, &x, w_sun);
    eprintln!("sun run-out 20 um, supports 1e9: sl amplitude {amp:.4e}, residual {res:.2e}");
    // The start transient has decayed (support damping 0.002 s K: tau < 0.05 s) and what remains
    // is the 2 Omega_c... no: only rounding; 1e-3 of the amplitude is a generous bound.
    assert!(amp > 1e-3, "{amp}");
    assert!(res < 1e-3 * amp, "residual {res} against amplitude {amp}");
    for w_other in [104.0 / 41.0 * oc, oc, 2.0 * w_sun] {
        let (_, r_other) = fit(&t, &x, w_other);
        assert!(r_other > 0.1 * amp, "{w_other}: {r_other}");
    }
    // The quasi-static amplitude equals the static solution's over the same revolution.
    let m = GearModel::new(&c).unwrap();
    let torque = c.nominal_carrier_torque_n_m();
    let j = m.layout.mesh_index(MeshKind::SunPlanet, Side::Left, 0);
    let period = 2.0 * std::f64::consts::PI / w_sun;
    let sls: Vec<f64> = (0..64)
        .map(|i| {
            m.static_solution_at(torque, period * i as f64 / 64.0)
                .unwrap()
                .sl[j]
        })
        .collect();
    let st_amp = 0.5
        * (sls.iter().cloned().fold(f64::MIN, f64::max)
            - sls.iter().cloned().fold(f64::MAX, f64::min));
    // 64 samples of a sinusoid: the sampled peak is within 1 - cos(pi / 64) = 0.12 % of it; the
    // dynamic amplification at 0.87 Hz against 40+ Hz modes is below 0.1 %.
    assert!(
        (amp / st_amp - 1.0).abs() < 5e-3,
        "dynamic {amp} static {st_amp}"
    );
}

#[test]
fn planet_runout_turns_at_the_planet_spin_and_grows_with_the_support_stiffness() {
    // Planet 1 eccentric by 20 um: frequency (z_r / z_p) Omega_c = 2.922 rad/s in the carrier
    // frame. A stiffer set (all supports 1e8 -> 1e9 -> 1e10) absorbs less of it: the amplitude
    // of sl(t) grows. The frequency check runs the dynamics at 1e9; the stiffness trend uses the
    // static solution over a planet revolution (equal to the dynamics, previous test).
    let oc = GearboxConfig::default().carrier_speed_rad_s();
    let w_p = 104.0 / 41.0 * oc;
    let mut c = base(1e9, 1e9, 1e9);
    c.planet_eccentricity_m = first(20e-6);
    let (t, x) = sl_series(&c, 2.6, 0.3);
    let (amp, res) = fit(&t, &x, w_p);
    eprintln!("planet run-out: amplitude {amp:.4e}, residual {res:.2e}");
    assert!(res < 1e-3 * amp, "{res} {amp}");
    let (_, r_sun) = fit(&t, &x, 104.0 / 22.0 * oc);
    assert!(r_sun > 0.1 * amp);
    let mut last = 0.0;
    for k in [1e8, 1e9, 1e10] {
        let mut c = base(k, k, k);
        c.planet_eccentricity_m = first(20e-6);
        let m = GearModel::new(&c).unwrap();
        let period = 2.0 * std::f64::consts::PI / w_p;
        let j = m.layout.mesh_index(MeshKind::SunPlanet, Side::Left, 0);
        let sls: Vec<f64> = (0..32)
            .map(|i| {
                m.static_solution_at(c.nominal_carrier_torque_n_m(), period * i as f64 / 32.0)
                    .unwrap()
                    .sl[j]
            })
            .collect();
        let a = 0.5
            * (sls.iter().cloned().fold(f64::MIN, f64::max)
                - sls.iter().cloned().fold(f64::MAX, f64::min));
        eprintln!("supports {k:.0e}: planet run-out sl amplitude {a:.4e}");
        assert!(a > 1.5 * last, "{a} after {last}");
        last = a;
    }
}

#[test]
fn radial_pin_error_is_absorbed_by_planet_rotation() {
    // gear.md 2: a radial pin shift e_r changes delta_sp by -cb sin(alpha) e_r and delta_rp by
    // +cb sin(alpha) e_r; the planet turning by -sin(alpha_t) e_r / r_bp cancels both. The
    // linear model absorbs it exactly: the same mesh forces, the planet moved out by e_r and
    // turned by that angle (relative to the other planets: the rigid-body gauge is common).
    let e = 100e-6;
    let c0 = base(1e10, 1e10, 1e10);
    let c1 = GearboxConfig {
        planet_radial_position_error_m: first(e),
        ..c0.clone()
    };
    let (s0, s1) = (static_of(&c0), static_of(&c1));
    let fmax = s0.mesh_force_n.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    for (a, b) in s0.mesh_force_n.iter().zip(&s1.mesh_force_n) {
        // Rounding of the Cholesky solve of a 1e10-stiff system: 1e-9 of the largest force.
        assert!((a - b).abs() < 1e-9 * fmax, "{a} {b}");
    }
    let m = GearModel::new(&c1).unwrap();
    let lay = m.layout;
    let g = &m.geometry;
    let dq: Vec<f64> = s1
        .displacement
        .iter()
        .zip(&s0.displacement)
        .map(|(a, b)| a - b)
        .collect();
    let want = -g.transverse_pressure_angle_rad.sin() * e / g.planet_base_radius_m;
    for s in Side::BOTH {
        let (p1, p2) = (lay.planet(0, s), lay.planet(1, s));
        assert!((dq[p1] - e).abs() < 1e-9 * e, "xi {}", dq[p1]);
        let rel = dq[p1 + 3] - dq[p2 + 3];
        assert!((rel - want).abs() < 1e-8 * want.abs(), "{rel} {want}");
    }
    // Against a tangential error of the same size, which is not absorbed.
    let ct = GearboxConfig {
        planet_position_error_m: first(e),
        ..c0
    };
    assert!(max4(&static_of(&ct).global) > 1.1);
}

#[test]
fn tooth_thickness_error_equals_a_tangential_pin_error() {
    // Change of variables eta' = eta - e_t on planet 1 (both halves): the tangential bearing then
    // sees no offset and both meshes of the planet gain cb cos(alpha_t) e_t (their eta entry).
    // So a thickness advance Delta = cos(beta_b) cos(alpha_t) e_t on both of its meshes is the
    // same gearbox: equal mesh forces, statically and in time.
    let e_t = 30e-6;
    let c0 = base(1e9, 1e9, 1e9);
    let m0 = GearModel::new(&c0).unwrap();
    let g = &m0.geometry;
    let delta = g.base_helix_angle_rad.cos() * g.transverse_pressure_angle_rad.cos() * e_t;
    let pin = GearboxConfig {
        planet_position_error_m: first(e_t),
        ..c0.clone()
    };
    let tooth = GearboxConfig {
        tooth_thickness_error_sun_planet_m: first(delta),
        tooth_thickness_error_ring_planet_m: first(delta),
        ..c0.clone()
    };
    let (sp, st) = (static_of(&pin), static_of(&tooth));
    eprintln!(
        "pin {e_t:.1e} m: SL {:.6}; thickness {delta:.4e} m: SL {:.6}",
        max4(&sp.global),
        max4(&st.global)
    );
    for (a, b) in sp.sl.iter().zip(&st.sl) {
        assert!((a - b).abs() < 1e-10, "{a} {b}");
    }
    assert!(max4(&sp.global) > 1.005);
    // The same in time (0.05 s from the static start, TE on): forces equal to rounding.
    let sim = GearSimConfig {
        duration_s: 0.05,
        transient_s: 0.01,
        ..Default::default()
    };
    let torque = TorqueSeries::constant(c0.nominal_carrier_torque_n_m());
    let mk = |c: &GearboxConfig| {
        let c = GearboxConfig {
            te_sun_planet_m: vec![5e-6],
            te_ring_planet_m: vec![5e-6],
            ..c.clone()
        };
        simulate(
            &GearModel::new(&c).unwrap(),
            &torque,
            &sim,
            &Progress::new(),
        )
        .unwrap()
    };
    let (rp, rt) = (mk(&pin), mk(&tooth));
    for (a, b) in rp.mesh_force_n.iter().zip(&rt.mesh_force_n) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-7 * x.abs(), "{x} {y}");
        }
    }
}

/// A configuration as a function of one error amplitude (m).
type Case<'a> = Box<dyn Fn(f64) -> GearboxConfig + 'a>;

#[test]
fn static_load_sharing_is_linear_in_each_amplitude_and_superposes() {
    // The model is linear in the error amplitudes and the total mesh force per set is fixed by
    // the torque, so sl_i - 1 is proportional to each amplitude and the deviations add.
    let c0 = base(1e9, 1e9, 1e9);
    let cases: Vec<(&str, Case)> = vec![
        (
            "tangential pin",
            Box::new(|a| GearboxConfig {
                planet_position_error_m: first(a),
                ..c0.clone()
            }),
        ),
        (
            "sun eccentricity",
            Box::new(|a| GearboxConfig {
                sun_eccentricity_m: Some(a),
                sun_eccentricity_phase_rad: 0.7,
                ..c0.clone()
            }),
        ),
        (
            "ring eccentricity",
            Box::new(|a| GearboxConfig {
                ring_eccentricity_m: Some(a),
                ..c0.clone()
            }),
        ),
        (
            "planet eccentricity",
            Box::new(|a| GearboxConfig {
                planet_eccentricity_m: first(a),
                planet_eccentricity_phase_rad: vec![1.0, 0.0, 0.0],
                ..c0.clone()
            }),
        ),
        (
            "carrier eccentricity",
            Box::new(|a| GearboxConfig {
                carrier_eccentricity_m: Some(a),
                ..c0.clone()
            }),
        ),
        (
            "ring-mesh thickness",
            Box::new(|a| GearboxConfig {
                tooth_thickness_error_ring_planet_m: first(a),
                ..c0.clone()
            }),
        ),
    ];
    let s0 = static_of(&c0);
    let mut sum_dev = vec![0.0; s0.sl.len()];
    for (name, mk) in &cases {
        let a = 10e-6;
        let s1 = static_of(&mk(a));
        let s2 = static_of(&mk(2.0 * a));
        let (d1, d2) = (max4(&s1.global) - 1.0, max4(&s2.global) - 1.0);
        eprintln!("{name}: SL - 1 = {d1:.4e} at 10 um, {d2:.4e} at 20 um");
        assert!(d1 > 1e-6, "{name}: {d1}");
        // Relative 1e-6: rounding of sl - 1 ~ 1e-4 from a force ratio good to 1e-12.
        assert!((d2 / d1 - 2.0).abs() < 1e-6, "{name}: ratio {}", d2 / d1);
        for (acc, (x, x0)) in sum_dev.iter_mut().zip(s1.sl.iter().zip(&s0.sl)) {
            *acc += x - x0;
        }
    }
    // Superposition: all six at once.
    let all = GearboxConfig {
        planet_position_error_m: first(10e-6),
        sun_eccentricity_m: Some(10e-6),
        sun_eccentricity_phase_rad: 0.7,
        ring_eccentricity_m: Some(10e-6),
        planet_eccentricity_m: first(10e-6),
        planet_eccentricity_phase_rad: vec![1.0, 0.0, 0.0],
        carrier_eccentricity_m: Some(10e-6),
        tooth_thickness_error_ring_planet_m: first(10e-6),
        ..c0.clone()
    };
    let sa = static_of(&all);
    for ((x, x0), d) in sa.sl.iter().zip(&s0.sl).zip(&sum_dev) {
        assert!((x - x0 - d).abs() < 1e-9, "{} vs {d}", x - x0);
    }
}

#[test]
fn tolerance_grade_scales_every_amplitude_by_root_two_per_grade() {
    // ISO 1328: one grade is a factor sqrt(2) on every tolerance; the static solution is linear,
    // so SL - 1 goes up by sqrt(2) per grade (and by 2 from grade 6 to 8).
    let c0 = base(1e9, 1e9, 1e9);
    let sl = |g: u8| {
        max4(
            &static_of(&GearboxConfig {
                tolerance_grade: Some(g),
                ..c0.clone()
            })
            .global,
        ) - 1.0
    };
    let (d5, d6, d8) = (sl(5), sl(6), sl(8));
    eprintln!("SL - 1 at supports 1e9: grade 5 {d5:.4e}, 6 {d6:.4e}, 8 {d8:.4e}");
    assert!((d6 / d5 - 2f64.sqrt()).abs() < 1e-6);
    assert!((d8 / d6 - 2.0).abs() < 1e-6);
    let p = iso1328_preset(&c0, 6);
    let m = GearModel::new(&GearboxConfig {
        tolerance_grade: Some(6),
        ..c0
    })
    .unwrap();
    assert_eq!(m.error_sources().pin_tangential_m[0], p.pin_position_m);
    // The documented grade-6 values for the paper gearbox (docs/model.md), um.
    assert!((p.pin_position_m * 1e6 - 17.93).abs() < 0.01, "{p:?}");
    assert!((p.sun_runout_m * 1e6 - 40.34).abs() < 0.01, "{p:?}");
}

#[test]
fn herringbone_tie_locks_the_halves_in_plane() {
    // Statically a pin error loads both helices alike (planet moment balance, gear.md 3), so the
    // halves do not part and the tie changes nothing there. The staggered transmission errors
    // (default: 5 um, stagger pi/2) excite the halves differently: without the tie (the paper)
    // each half of a member moves in its plane on its own support; a tie k_t much stiffer than
    // the mesh path (1e11 against 1.3e10 N/m per half mesh) leaves about k_mesh / k_t of the gap.
    let run = |tie: Option<f64>| {
        let c = GearboxConfig {
            herringbone_tie_n_per_m: tie,
            ..Default::default()
        };
        let m = GearModel::new(&c).unwrap();
        let sim = GearSimConfig {
            duration_s: 0.2,
            transient_s: 0.1,
            ..Default::default()
        };
        let torque = TorqueSeries::constant(c.nominal_carrier_torque_n_m());
        let r = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
        let lay = m.layout;
        let mut gap = 0.0f64;
        for (l, rr) in [
            (lay.sun(Side::Left), lay.sun(Side::Right)),
            (lay.planet(0, Side::Left), lay.planet(0, Side::Right)),
        ] {
            for j in 0..2 {
                for (a, b) in r.displacement[l + j].iter().zip(&r.displacement[rr + j]) {
                    gap = gap.max((a - b).abs());
                }
            }
        }
        (gap, r.global)
    };
    let (gf, sf) = run(None);
    let (g11, s11) = run(Some(1e11));
    let (g12, s12) = run(Some(1e12));
    eprintln!("in-plane L-R gap: free {gf:.3e} m, tie 1e11 {g11:.3e} m, 1e12 {g12:.3e} m");
    eprintln!("SL free {sf:?}\nSL tie 1e11 {s11:?}\nSL tie 1e12 {s12:?}");
    assert!(gf > 1e-8, "{gf}");
    assert!(g11 < 0.25 * gf, "{gf} {g11}");
    // A stiff tie carries the in-plane difference force F: gap = F / k_t, so ten times the
    // stiffness leaves a tenth of the gap (F itself settles once the halves are locked: 20 %).
    assert!((g11 / g12 / 10.0 - 1.0).abs() < 0.2, "{g11} {g12}");
    // Locked halves can no longer float each helix's own (staggered) k = 1 transmission-error
    // pattern away: load sharing worsens (docs/model.md table), and converges as k_t grows
    // (1e11 is still comparable with the 1.3e10 N/m half meshes in series with it).
    assert!(max4(&s11) > max4(&sf) + 0.05);
    assert!((max4(&s12) - max4(&s11)).abs() < 0.25 * (max4(&s11) - max4(&sf)));
    // Statics: no change with a pin error (both helices loaded alike).
    let pin = GearboxConfig {
        planet_position_error_m: first(50e-6),
        ..Default::default()
    };
    let a = static_of(&pin);
    let b = static_of(&GearboxConfig {
        herringbone_tie_n_per_m: Some(1e11),
        ..pin
    });
    for (x, y) in a.sl.iter().zip(&b.sl) {
        assert!((x - y).abs() < 1e-9, "{x} {y}");
    }
}

#[test]
fn contact_line_stiffness_is_constant_at_integer_overlap_and_has_the_given_mean() {
    // eps_beta = b sin(beta) / (pi m_n) = 1 for b = pi m_n / sin(beta): the contact length,
    // hence the stiffness, is constant, and the run equals the constant-stiffness one.
    let beta = 15f64.to_radians();
    let b1 = std::f64::consts::PI * 0.016 / beta.sin();
    let c = GearboxConfig {
        helix_face_width_m: b1,
        mesh_stiffness_variation: MeshStiffnessVariation::ContactLine,
        ..Default::default()
    };
    let m = GearModel::new(&c).unwrap();
    let sim = GearSimConfig {
        integrator: GearIntegrator::Rk4,
        duration_s: 0.1,
        transient_s: 0.02,
        step_s: Some(5e-5),
        ..Default::default()
    };
    let torque = TorqueSeries::constant(c.nominal_carrier_torque_n_m());
    let r = simulate(&m, &torque, &sim, &Progress::new()).unwrap();
    let c0 = GearboxConfig {
        mesh_stiffness_variation: MeshStiffnessVariation::Constant,
        ..c.clone()
    };
    let r0 = simulate(
        &GearModel::new(&c0).unwrap(),
        &torque,
        &sim,
        &Progress::new(),
    )
    .unwrap();
    for (a, b) in r.global.iter().zip(r0.global.iter()) {
        // The factor is 1 to ~1e-15 (rounding of the line lengths): SL equal to 1e-9.
        assert!((a.2 - b.2).abs() < 1e-9, "{} {}", a.2, b.2);
    }
    // The swing (max - min of k / k_mean) against the spur pair count of the same transverse
    // ratio (1 / eps_alpha): smaller at the default face width (eps_beta 0.46) and small at the
    // face width Table 2's stiffness implies (0.69 m, eps_beta 3.55).
    let ea = m.iso_sun_planet.contact_ratio;
    let spur = 1.0 / ea;
    for (b, at_most) in [(0.09, 0.95 * spur), (0.69, 0.15)] {
        let cl = ContactLine {
            eps_alpha: ea,
            eps_beta: b * beta.sin() / (std::f64::consts::PI * 0.016),
        };
        let swing = cl.peak_factor() - cl.min_factor();
        eprintln!(
            "sun-planet eps_alpha {ea:.3} eps_beta {:.3}: contact-line swing {swing:.3}, spur count {spur:.3}",
            cl.eps_beta
        );
        assert!(swing < at_most, "{b}: {swing}");
    }
}

/// First-order perturbation of the undamped frequencies of `on` (gyroscopic) from those of
/// `off`: each cluster of equal frequencies w0 (relative 1e-6) with M-normalised shapes Psi
/// goes to w0 + mu / 2 + dk / (2 w0), mu the eigenvalues of i Psi^T G~ Psi (G~ = M^-1/2 Omega G
/// M^-1/2, skew, so they come in +- pairs and vanish for a simple mode) and dk the mean diagonal
/// of Psi^T dK~ Psi (centripetal). Returns (w0, predicted) in Hz, ascending by w0, rigid skipped.
fn perturbed(off: &GearModel, on: &GearModel) -> Vec<(f64, f64)> {
    let n = off.dofs();
    let m = off.mass_diagonal();
    let sc = |a: nalgebra::DMatrix<f64>| {
        nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)] / (m[i] * m[j]).sqrt())
    };
    let k0 = sc(off.stiffness_matrix());
    let dk = sc(on.stiffness_matrix() - off.stiffness_matrix());
    let g = sc(on.gyroscopic_matrix());
    let eig = nalgebra::SymmetricEigen::new(k0);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let mut out = Vec::new();
    let mut i = 1; // skip the rigid-body mode
    while i < n {
        let w2 = eig.eigenvalues[order[i]];
        let mut j = i + 1;
        while j < n && (eig.eigenvalues[order[j]] / w2 - 1.0).abs() < 1e-6 {
            j += 1;
        }
        let psi = nalgebra::DMatrix::from_fn(n, j - i, |r, c| eig.eigenvectors[(r, order[i + c])]);
        let b = psi.transpose() * &g * &psi;
        let kk = psi.transpose() * &dk * &psi;
        let w0 = w2.sqrt();
        let dkm = kk.trace() / (j - i) as f64;
        // i B is Hermitian: its eigenvalues are those of the real symmetric [[0, -B], [B, 0]]
        // taken once each.
        let c = j - i;
        let mut h = nalgebra::DMatrix::<f64>::zeros(2 * c, 2 * c);
        for r in 0..c {
            for q in 0..c {
                h[(r, c + q)] = -b[(r, q)];
                h[(c + r, q)] = b[(r, q)];
            }
        }
        let mut mu: Vec<f64> = nalgebra::SymmetricEigen::new(h)
            .eigenvalues
            .iter()
            .cloned()
            .collect();
        mu.sort_by(|a, b| a.total_cmp(b));
        for k in 0..c {
            let mu_k = mu[2 * k];
            let tpi = 2.0 * std::f64::consts::PI;
            out.push((w0 / tpi, (w0 + 0.5 * mu_k + 0.5 * dkm / w0) / tpi));
        }
        i = j;
    }
    out.sort_by(|a, b| a.1.total_cmp(&b.1));
    out
}

#[test]
fn gyroscopic_terms_vanish_with_speed_and_shift_the_modes_as_perturbation_theory_says() {
    // G scales with Omega_c and K_Omega with Omega_c^2: halving the speed halves G exactly.
    let soft = GearboxConfig {
        sun_support_n_per_m: 1e6,
        planet_support_n_per_m: 1e6,
        gyroscopic: true,
        ..Default::default()
    };
    let on = GearModel::new(&soft).unwrap();
    let g1 = on.gyroscopic_matrix();
    let g2 = GearModel::new(&GearboxConfig {
        carrier_speed_rpm: 5.5,
        ..soft.clone()
    })
    .unwrap()
    .gyroscopic_matrix();
    assert!((&g1 - 2.0 * &g2).abs().max() < 1e-12 * g1.abs().max());
    let off = GearModel::new(&GearboxConfig {
        gyroscopic: false,
        ..soft.clone()
    })
    .unwrap();
    // Nearly zero speed: the frequencies are those of K, M (the option changes nothing).
    let slow = GearModel::new(&GearboxConfig {
        carrier_speed_rpm: 1e-6,
        ..soft.clone()
    })
    .unwrap();
    let f_slow = slow.gyroscopic_frequencies_hz().unwrap();
    let f_off = off.gyroscopic_frequencies_hz().unwrap();
    for (a, b) in f_slow.iter().zip(&f_off) {
        // Omega = 1e-7 rad/s against w >= 57 rad/s, and eigenvalue rounding ~1e-10.
        assert!((a / b - 1.0).abs() < 1e-6, "{a} {b}");
    }
    // At 11 rpm: the exact frequencies against first-order perturbation theory.
    // Bounds: gear.md F9's estimate 2 Omega_c / w_lowest (4 % at the soft corner, 9.08 Hz) is an
    // upper bound (an isotropic free whirl splits by Omega / w only; the meshes make the soft
    // modes far from isotropic); the defaults must stay below 1 %.
    let w_soft = 2.0 * std::f64::consts::PI * f_off[0];
    let soft_bound = 2.0 * soft.carrier_speed_rad_s() / w_soft;
    for (cfg, name, bound) in [
        (soft, "soft corner K_s = K_p = 1e6", soft_bound),
        (
            GearboxConfig {
                gyroscopic: true,
                ..Default::default()
            },
            "defaults",
            0.01,
        ),
    ] {
        let on = GearModel::new(&cfg).unwrap();
        let off = GearModel::new(&GearboxConfig {
            gyroscopic: false,
            ..cfg.clone()
        })
        .unwrap();
        let exact = on.gyroscopic_frequencies_hz().unwrap();
        let pred = perturbed(&off, &on);
        let mut worst: f64 = 0.0;
        for (k, (&fe, &(f0, fp))) in exact.iter().zip(&pred).enumerate().take(12) {
            let shift = (fe - f0) / f0;
            worst = worst.max(shift.abs());
            if k < 10 {
                eprintln!(
                    "{name}: mode {k}: {f0:.4} Hz -> {fe:.4} Hz ({:+.3} %), first order {fp:.4} Hz",
                    100.0 * shift
                );
            }
            // Second-order remainder ~ (Omega / w)^2 of w, plus close-mode interaction: 10 % of
            // the first-order shift or 1e-4 of the frequency.
            // Second order: (Omega / w)^2 / (relative spacing of the neighbours, 5 % at the soft
            // corner: 9.08, 9.57, 9.70 Hz) ~ 1e-3 of w times the modes' small gyroscopic
            // participation: half the first-order shift or 5e-4 of the frequency.
            assert!(
                (fe - fp).abs() < 0.5 * (fp - f0).abs() + 5e-4 * f0,
                "{name} mode {k}: exact {fe} predicted {fp} from {f0}"
            );
        }
        eprintln!(
            "{name}: largest shift of the 12 lowest modes {:.3} %",
            100.0 * worst
        );
        assert!(worst < bound, "{name}: {worst}");
    }
}

#[test]
fn new_fields_are_validated_by_name() {
    let bad = |c: GearboxConfig, field: &str| {
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
        // The model refuses it too.
        assert!(GearModel::new(&c).is_err());
    };
    bad(
        GearboxConfig {
            planet_radial_position_error_m: vec![1e-5, 0.0],
            ..Default::default()
        },
        "planet_radial_position_error_m",
    );
    bad(
        GearboxConfig {
            planet_radial_position_error_m: vec![f64::NAN, 0.0, 0.0],
            ..Default::default()
        },
        "planet_radial_position_error_m[0]",
    );
    bad(
        GearboxConfig {
            sun_eccentricity_m: Some(-1e-6),
            ..Default::default()
        },
        "sun_eccentricity_m",
    );
    bad(
        GearboxConfig {
            ring_eccentricity_phase_rad: f64::INFINITY,
            ..Default::default()
        },
        "ring_eccentricity_phase_rad",
    );
    bad(
        GearboxConfig {
            planet_eccentricity_m: vec![-1e-6, 0.0, 0.0],
            ..Default::default()
        },
        "planet_eccentricity_m[0]",
    );
    bad(
        GearboxConfig {
            planet_eccentricity_phase_rad: vec![0.0; 4],
            ..Default::default()
        },
        "planet_eccentricity_phase_rad",
    );
    bad(
        GearboxConfig {
            tooth_thickness_error_sun_planet_m: vec![0.0, 2e-3, 0.0],
            ..Default::default()
        },
        "tooth_thickness_error_sun_planet_m[1]",
    );
    bad(
        GearboxConfig {
            tooth_thickness_error_ring_planet_m: vec![0.0],
            ..Default::default()
        },
        "tooth_thickness_error_ring_planet_m",
    );
    bad(
        GearboxConfig {
            tolerance_grade: Some(3),
            ..Default::default()
        },
        "tolerance_grade",
    );
    bad(
        GearboxConfig {
            herringbone_tie_n_per_m: Some(0.0),
            ..Default::default()
        },
        "herringbone_tie_n_per_m",
    );
    bad(
        GearboxConfig {
            herringbone_tie_damping_s: f64::NAN,
            ..Default::default()
        },
        "herringbone_tie_damping_s",
    );
    bad(
        GearboxConfig {
            carrier_eccentricity_m: Some(f64::NAN),
            ..Default::default()
        },
        "carrier_eccentricity_m",
    );
}
