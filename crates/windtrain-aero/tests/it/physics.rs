//! Physics checks of the rotor model against closed forms and symmetry: Glauert's optimum rotor,
//! equal blade loads in uniform inflow, the 3P phase under shear and tower shadow, the tip-loss
//! limit, Oye dynamic inflow, and the paper turbine's rated point.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use windtrain_aero::design::optimum_blade;
use windtrain_aero::{
    AeroRunConfig, BemSwitches, OperatingPoint, Polar, Turbine, simulate, steady_point,
};
use windtrain_core::Progress;
use windtrain_core::{Inflow, UniformInflow};

/// Glauert's ideal Cp with wake rotation at tip-speed ratio `lambda`:
/// `Cp = 8/lambda^2 int_0^lambda a'(1-a) x^3 dx` with `x^2 = (1-a)(4a-1)^2/(1-3a)`,
/// `a' = (1-3a)/(4a-1)` (Manwell, McGowan & Rogers, section 3.7). Independent of the crate.
fn glauert_cp(lambda: f64) -> f64 {
    let n = 20000;
    let mut sum = 0.0;
    for i in 0..n {
        let x = lambda * (i as f64 + 0.5) / n as f64;
        // bisection for a in (1/4, 1/3)
        let (mut lo, mut hi): (f64, f64) = (0.25 + 1e-15, 1.0 / 3.0 - 1e-15);
        for _ in 0..200 {
            let a = 0.5 * (lo + hi);
            let g = (1.0 - a) * (4.0 * a - 1.0).powi(2) / (1.0 - 3.0 * a) - x * x;
            if g > 0.0 {
                hi = a;
            } else {
                lo = a;
            }
        }
        let a = 0.5 * (lo + hi);
        let ap = (1.0 - 3.0 * a) / (4.0 * a - 1.0);
        sum += ap * (1.0 - a) * x.powi(3) * lambda / n as f64;
    }
    8.0 / (lambda * lambda) * sum
}

fn thin_polar(cd: f64) -> Polar {
    let mut a = vec![];
    let mut l = vec![];
    let mut d = vec![];
    for i in 0..=360 {
        let x = -180.0 + i as f64;
        let r = x.to_radians();
        a.push(x);
        // smooth, single-valued lift (slope 2 pi at zero, maximum at 45 deg): one BEM root
        l.push(PI * (2.0 * r).sin());
        d.push(cd);
    }
    Polar::from_degrees("thin", &a, l, d).unwrap()
}

fn rotor(blade: windtrain_aero::Blade, hub: f64, tip: f64, switches: BemSwitches) -> Turbine {
    Turbine {
        name: "test".into(),
        provenance: "test".into(),
        n_blades: 3,
        hub_radius_m: hub,
        tip_radius_m: tip,
        hub_height_m: 90.0,
        overhang_m: 0.0,
        tilt_rad: 0.0,
        cone_rad: 0.0,
        rho_kg_m3: 1.225,
        blade,
        rotor_speed_rpm: 10.0,
        pitch_rad: 0.0,
        switches,
        drivetrain: None,
    }
}

#[test]
fn optimum_rotor_reaches_glauert_cp() {
    // Zero-loss, (almost) zero-drag rotor designed with Glauert's optimum relations: the BEM
    // must give back Glauert's Cp at the design TSR. The polar has Cd = 1e-9 so that the design
    // angle (max L/D in -2..12 deg) is 12 deg; drag then changes Cp by < 1e-7.
    let switches = BemSwitches {
        tip_loss: false,
        hub_loss: false,
        high_induction: true,
        wake_rotation: true,
        drag_in_induction: true,
    };
    for lambda in [3.72, 7.5] {
        let (hub, tip) = (0.5, 50.0);
        let blade = optimum_blade(
            3,
            hub,
            tip,
            lambda,
            400,
            1e9,
            0.0,
            false,
            vec![thin_polar(1e-9)],
            |_| 0,
        );
        let t = rotor(blade, hub, tip, switches);
        let op = OperatingPoint::from_tsr(&t, 10.0, lambda, 0.0);
        let s = steady_point(&t, &op).unwrap();
        let g = glauert_cp(lambda);
        println!("lambda {lambda}: BEM Cp {:.5}, Glauert {:.5}", s.cp, g);
        // Error budget: the hub (r < 0.5 m) is missing, ~(0.01)^4 of Cp; the integration forces
        // zero load at the tip although the loss-free rotor is loaded there: with 400 elements
        // clustered to the tip the last panel is ~5e-4 R wide (observed total error 1e-5). 2e-4 is held.
        assert!((s.cp - g).abs() < 2e-4, "lambda {lambda}: {} vs {g}", s.cp);
        // and the reference itself: 0.558 at 3.72 and 0.581 at 7.5 (bem.md section 5 numbers)
    }
    assert!((glauert_cp(3.72) - 0.558).abs() < 1e-3);
    assert!((glauert_cp(7.5) - 0.581).abs() < 1e-3);
}

#[test]
fn tip_loss_factor_is_zero_at_the_tip_and_loads_fall_towards_it() {
    // Prandtl's F(R) is exactly 0 and F ~ sqrt(R - r) near the tip; the element load falls as
    // the element approaches the tip. (With Buhl's relation applied to the F-scaled k, as in
    // CCBlade/AeroDyn, the element load tends to a small finite limit as F -> 0; the rotor
    // integral adds exactly zero load at r = R, see rotor.rs and docs/model.md.)
    let t = Turbine::paper().unwrap();
    let c = t.constants();
    assert_eq!(
        windtrain_aero::bem::prandtl_loss(&c, t.tip_radius_m, 0.2),
        0.0
    );
    let mut last = f64::INFINITY;
    for gap in [1e-1, 1e-2, 1e-3, 1e-4] {
        let e = windtrain_aero::ElementInput {
            vx_m_s: 12.0,
            vy_m_s: Turbine::omega_rad_s(11.0) * (t.tip_radius_m - gap),
            r_m: t.tip_radius_m - gap,
            chord_m: 0.5,
            theta_rad: 6f64.to_radians(),
        };
        let s = windtrain_aero::solve_element(&c, &e, t.blade.polar(18), None);
        println!("gap {gap} m: ft {} N/m, F {}", s.ft_n_per_m, s.loss_factor);
        assert!(s.ft_n_per_m.abs() < last);
        last = s.ft_n_per_m.abs();
    }
}

#[test]
fn uniform_inflow_gives_equal_blade_torques_and_the_steady_torque() {
    let t = Turbine::paper().unwrap();
    let inflow = UniformInflow { speed_m_s: 11.0 };
    let run = AeroRunConfig {
        dt_s: 0.05,
        duration_s: 3.0,
        ..Default::default()
    };
    let ts = simulate(&t, &inflow, &run, &Progress::new()).unwrap();
    let op = OperatingPoint {
        wind_speed_m_s: 11.0,
        rotor_speed_rpm: 11.0,
        pitch_rad: 0.0,
    };
    let s = steady_point(&t, &op).unwrap();
    for k in 0..ts.len() {
        let q = &ts.blade_torque_n_m;
        // every blade sees the same inflow: equal to rounding and the 1e-10 rad root tolerance
        assert!((q[0][k] - q[1][k]).abs() < 1e-7 * q[0][k].abs());
        assert!((q[0][k] - q[2][k]).abs() < 1e-7 * q[0][k].abs());
        assert!((ts.hub_torque_n_m[k] - s.torque_n_m).abs() < 1e-7 * s.torque_n_m);
        // in-plane forces and tilt/yaw moments of a symmetric rotor in uniform flow vanish
        assert!(ts.hub_force_y_n[k].abs() < 1e-6 * s.thrust_n);
        assert!(ts.hub_moment_y_n_m[k].abs() < 1e-6 * s.torque_n_m);
        assert_eq!(ts.n_converged[k], 57);
    }
}

/// Power-law shear `u = V (z / H)^alpha`.
struct Shear {
    v: f64,
    h: f64,
    alpha: f64,
}

impl Inflow for Shear {
    fn velocity(&self, _y: f64, z: f64, _t: f64) -> [f64; 3] {
        [self.v * (z / self.h).powf(self.alpha), 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.v
    }
}

/// Fourier coefficients (cos, sin) of harmonic `h` of `q` over samples covering whole turns.
fn harmonic(q: &[f64], psi: &[f64], h: f64) -> (f64, f64) {
    let n = q.len() as f64;
    let c = q
        .iter()
        .zip(psi)
        .map(|(q, p)| q * (h * p).cos())
        .sum::<f64>()
        * 2.0
        / n;
    let s = q
        .iter()
        .zip(psi)
        .map(|(q, p)| q * (h * p).sin())
        .sum::<f64>()
        * 2.0
        / n;
    (c, s)
}

fn one_turn_run(t: &Turbine, n_per_turn: usize) -> AeroRunConfig {
    let period = 60.0 / t.rotor_speed_rpm;
    let dt = period / n_per_turn as f64;
    AeroRunConfig {
        dt_s: dt,
        duration_s: dt * (n_per_turn - 1) as f64,
        ..Default::default()
    }
}

#[test]
fn shear_gives_3p_ripple_with_maximum_when_a_blade_points_up() {
    // Per blade, Q_b(psi) ~ (1 + (r/H) cos psi)^beta with beta = alpha x (dlnQ/dlnV ~ 2.4) ~ 0.5;
    // its third-order term beta(beta-1)(beta-2)/6 (r/H)^3 cos^3 psi is positive, and the three
    // blades sum to 3 Q_3 cos(3 psi): the hub torque is largest when a blade points straight up
    // (psi = 0, 120, 240 deg). The flow is symmetric in y, so sine terms vanish.
    let t = Turbine::paper().unwrap();
    let inflow = Shear {
        v: 11.0,
        h: t.hub_height_m,
        alpha: 0.2,
    };
    let run = one_turn_run(&t, 360);
    let ts = simulate(&t, &inflow, &run, &Progress::new()).unwrap();
    let (c3, s3) = harmonic(&ts.hub_torque_n_m, &ts.azimuth_rad, 3.0);
    let (c1, s1) = harmonic(&ts.blade_torque_n_m[0], &ts.azimuth_rad, 1.0);
    let mean = ts.hub_torque_n_m.iter().sum::<f64>() / ts.len() as f64;
    println!("mean {mean:.0} N m, 3P cos {c3:.1} sin {s3:.3}; blade 1P cos {c1:.0} sin {s1:.3}");
    assert!(
        c3 > 0.0,
        "3P maximum must be at a blade pointing up: c3 = {c3}"
    );
    // sine parts: symmetry makes them zero up to the 1e-10 rad root tolerance
    assert!(s3.abs() < 1e-6 * c3.abs() + 1e-6, "{s3}");
    // blade 1 torque peaks at the top (1P cosine positive) and the 3P ripple is small (< 1 %)
    assert!(c1 > 0.0 && s1.abs() < 1e-6 * c1);
    assert!(c3 < 0.01 * mean);
    // more thrust above the hub than below: a positive mean nodding moment about +y
    // (r x F with r = (0, 0, z > 0), F = (F_x > 0, 0, 0) gives +y); the mean yaw moment cancels
    // over a turn because the shear is symmetric in y and the sampled azimuths are symmetric
    let my = ts.hub_moment_y_n_m.iter().sum::<f64>() / ts.len() as f64;
    let mz = ts.hub_moment_z_n_m.iter().sum::<f64>() / ts.len() as f64;
    assert!(my > 0.0 && mz.abs() < 1e-6 * my, "{my} {mz}");
}

/// Uniform wind with a Gaussian deficit behind a tower below the hub (a tower-shadow stand-in).
struct Shadow {
    v: f64,
    h: f64,
    depth: f64,
    width_m: f64,
}

impl Inflow for Shadow {
    fn velocity(&self, y: f64, z: f64, _t: f64) -> [f64; 3] {
        let d = if z < self.h {
            self.depth * (-(y / self.width_m).powi(2)).exp()
        } else {
            0.0
        };
        [self.v * (1.0 - d), 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.v
    }
}

#[test]
fn tower_shadow_dip_each_time_a_blade_passes_180_deg() {
    let t = Turbine::paper().unwrap();
    let inflow = Shadow {
        v: 11.0,
        h: t.hub_height_m,
        depth: 0.2,
        width_m: 2.0,
    };
    let run = one_turn_run(&t, 360);
    let ts = simulate(&t, &inflow, &run, &Progress::new()).unwrap();
    let q = &ts.hub_torque_n_m;
    // local minima of the hub torque, deepest first
    let mut minima = vec![];
    for k in 1..q.len() - 1 {
        if q[k] < q[k - 1] && q[k] <= q[k + 1] {
            minima.push((q[k], ts.azimuth_rad[k].to_degrees()));
        }
    }
    minima.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mean = q.iter().sum::<f64>() / q.len() as f64;
    println!("mean {mean:.0}; minima (torque, blade-1 azimuth) {minima:?}");
    assert!(minima.len() >= 3);
    // the three deepest dips: a blade passes 180 deg when blade 1 is at 60 (blade 3 at 180, as
    // blade 3 leads by 240 deg), 180 or 300 deg; one-degree sampling: within 1 deg
    let mut at: Vec<f64> = minima[..3].iter().map(|m| m.1).collect();
    at.sort_by(f64::total_cmp);
    for (m, expect) in at.iter().zip([60.0, 180.0, 300.0]) {
        assert!((m - expect).abs() <= 1.0, "{m} vs {expect}");
    }
    // the three dips are equally deep (rotor symmetry) and clearly deeper than any other
    // wiggle: at least 1 % of the mean torque below it
    assert!((minima[0].0 - minima[2].0).abs() < 1e-6 * mean);
    assert!(mean - minima[0].0 > 0.01 * mean);
    if minima.len() > 3 {
        assert!(minima[3].0 - minima[0].0 > 0.5 * (mean - minima[0].0));
    }
    // blade 1's own torque is smallest at 180 deg
    let b1 = &ts.blade_torque_n_m[0];
    let kmin = (0..b1.len())
        .min_by(|&i, &j| b1[i].total_cmp(&b1[j]))
        .unwrap();
    assert!((ts.azimuth_rad[kmin].to_degrees() - 180.0).abs() <= 1.0);
}

/// Uniform wind stepping from `v0` to `v1` at `t_step`.
struct Step {
    v0: f64,
    v1: f64,
    t_step: f64,
}

impl Inflow for Step {
    fn velocity(&self, _y: f64, _z: f64, t: f64) -> [f64; 3] {
        [if t < self.t_step { self.v0 } else { self.v1 }, 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.v1
    }
}

#[test]
fn oye_dynamic_inflow_overshoots_then_settles_to_quasi_steady() {
    // After a wind step the induction lags (time constant tau1 ~ 1.1 R / U / (1 - 1.3 a) ~ 6 s),
    // so the angle of attack and the torque first overshoot the quasi-steady value, then relax
    // to it. 40 s after the step (> 6 tau1) the difference must be below 0.1 %.
    let t = Turbine::paper().unwrap();
    let inflow = Step {
        v0: 8.0,
        v1: 11.0,
        t_step: 2.0,
    };
    let mut run = AeroRunConfig {
        dt_s: 0.05,
        duration_s: 42.0,
        ..Default::default()
    };
    let qs = simulate(&t, &inflow, &run, &Progress::new()).unwrap();
    run.dynamic_inflow = true;
    let dy = simulate(&t, &inflow, &run, &Progress::new()).unwrap();
    let k_after = (2.2 / run.dt_s) as usize;
    let end = qs.len() - 1;
    println!(
        "just after the step: qs {:.0} dyn {:.0}; end: qs {:.0} dyn {:.0}",
        qs.hub_torque_n_m[k_after],
        dy.hub_torque_n_m[k_after],
        qs.hub_torque_n_m[end],
        dy.hub_torque_n_m[end]
    );
    assert!(dy.hub_torque_n_m[k_after] > 1.02 * qs.hub_torque_n_m[k_after]);
    assert!(
        (dy.hub_torque_n_m[end] - qs.hub_torque_n_m[end]).abs() < 1e-3 * qs.hub_torque_n_m[end]
    );
    // before the step both start from the same equilibrium
    assert!((dy.hub_torque_n_m[1] - qs.hub_torque_n_m[1]).abs() < 1e-6 * qs.hub_torque_n_m[1]);
}

#[test]
fn paper_turbine_makes_1_5_mw_at_12_m_s_and_11_rpm() {
    let t = Turbine::paper().unwrap();
    let at = |v: f64| {
        steady_point(
            &t,
            &OperatingPoint {
                wind_speed_m_s: v,
                rotor_speed_rpm: 11.0,
                pitch_rad: 0.0,
            },
        )
        .unwrap()
    };
    let s12 = at(12.0);
    println!(
        "12 m/s: P {:.4} MW Q {:.4} MN m Cp {:.4}",
        s12.power_w / 1e6,
        s12.torque_n_m / 1e6,
        s12.cp
    );
    // paper: 1.5 MW rated at 12 m/s, 11 rpm; "within a few percent": 3 %
    assert!((s12.power_w / 1.5e6 - 1.0).abs() < 0.03);
    assert!((s12.tsr - 3.72).abs() < 0.01);
    // 11 m/s (the paper's steady case): torque below the 1.30 MN m rated torque but of that size
    // (P ~ V^2.4 at fixed speed: about 1.06 MN m expected)
    let s11 = at(11.0);
    println!("11 m/s: Q {:.4} MN m", s11.torque_n_m / 1e6);
    assert!(s11.torque_n_m > 0.95e6 && s11.torque_n_m < 1.302e6);
}
