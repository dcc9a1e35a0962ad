//! Yaw misalignment in the time march (issue 11), checked against independent references: the
//! unyawed march (gamma = 0 is the same code path, bit for bit), the mirror symmetry of a yawed
//! rotor in uniform wind (+gamma and -gamma are the same flow turned by 180 deg about the wind
//! direction), the literature's cos^2..cos^3 band of yawed power, and the 1P cyclic blade torque
//! a yawed rotor has in uniform wind (and an aligned rotor has not).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use windtrain_aero::{AeroRunConfig, AeroTimeSeries, Turbine, simulate};
use windtrain_core::{Progress, UniformInflow};

/// The paper turbine without tilt or cone (it has neither; set so the symmetry holds whatever
/// the deck), so uniform wind along x is symmetric under a half turn about x.
fn turbine() -> Turbine {
    let mut t = Turbine::paper().unwrap();
    t.tilt_rad = 0.0;
    t.cone_rad = 0.0;
    t
}

/// Two revolutions at `n` steps per revolution; the second is the one measured (the first lets
/// the warm start settle).
fn run(t: &Turbine, n: usize, yaw_rad: f64) -> AeroRunConfig {
    let dt = 60.0 / t.rotor_speed_rpm / n as f64;
    AeroRunConfig {
        dt_s: dt,
        duration_s: dt * (2 * n - 1) as f64,
        yaw_misalignment_rad: yaw_rad,
        record_elements: true,
        ..Default::default()
    }
}

fn march(t: &Turbine, n: usize, yaw_rad: f64) -> AeroTimeSeries {
    let wind = UniformInflow { speed_m_s: 11.0 };
    simulate(t, &wind, &run(t, n, yaw_rad), &Progress::new()).unwrap()
}

/// Mean of the second revolution of `x` (`n` steps per revolution).
fn mean_last_turn(x: &[f64], n: usize) -> f64 {
    x[n..2 * n].iter().sum::<f64>() / n as f64
}

/// Amplitude of the 1P harmonic of `x` over the second revolution, against the azimuth `psi`.
fn one_p(x: &[f64], psi: &[f64], n: usize) -> f64 {
    let (mut c, mut s) = (0.0, 0.0);
    for k in n..2 * n {
        c += x[k] * psi[k].cos();
        s += x[k] * psi[k].sin();
    }
    2.0 * (c * c + s * s).sqrt() / n as f64
}

#[test]
fn zero_yaw_is_the_unyawed_march_bit_for_bit() {
    // `yaw_misalignment_rad = 0` (and -0) runs the unyawed code: the fingerprint test
    // (tests/fingerprint.rs) guards the recorded hashes of that march; here the explicit zero
    // must give the default configuration's results exactly, elements included.
    let t = Turbine::paper().unwrap();
    let base = march(&t, 90, 0.0);
    let neg = march(&t, 90, -0.0);
    let default = simulate(
        &t,
        &UniformInflow { speed_m_s: 11.0 },
        &AeroRunConfig {
            yaw_misalignment_rad: AeroRunConfig::default().yaw_misalignment_rad,
            ..run(&t, 90, 0.0)
        },
        &Progress::new(),
    )
    .unwrap();
    assert_eq!(AeroRunConfig::default().yaw_misalignment_rad, 0.0);
    assert_eq!(base, default);
    assert_eq!(base, neg);
}

#[test]
fn plus_and_minus_yaw_are_mirror_images_in_uniform_wind() {
    // A half turn about x maps the rotor yawed by +gamma onto the one yawed by -gamma, keeps the
    // sense of rotation and the uniform wind along x, and takes the blade at azimuth psi to
    // psi + pi. So mean thrust and power agree, and the blade torque of -gamma is that of +gamma
    // half a revolution later. The tolerance 1e-8 relative is the element solution's: Brent
    // stops at 1e-10 rad in phi, and the two runs reach their roots from different brackets.
    let t = turbine();
    let n = 120;
    for deg in [10.0_f64, 30.0] {
        let g = deg.to_radians();
        let (p, m) = (march(&t, n, g), march(&t, n, -g));
        for (name, a, b) in [
            ("power", &p.power_w, &m.power_w),
            ("thrust", &p.rotor_thrust_n, &m.rotor_thrust_n),
        ] {
            let (a, b) = (mean_last_turn(a, n), mean_last_turn(b, n));
            assert!(
                (a - b).abs() < 1e-8 * a.abs(),
                "{deg} deg {name}: {a} vs {b}"
            );
        }
        let q = &p.blade_torque_n_m[0];
        let qm = &m.blade_torque_n_m[0];
        let scale = mean_last_turn(q, n).abs();
        for k in n..n + n / 2 {
            assert!(
                (q[k] - qm[k + n / 2]).abs() < 1e-8 * scale,
                "{deg} deg step {k}: {} vs {}",
                q[k],
                qm[k + n / 2]
            );
        }
    }
}

#[test]
fn yawed_power_falls_inside_the_cos2_to_cos3_band() {
    // Measured and computed yawed rotors lose power as cos^p(gamma) with p between about 2 and 3
    // for moderate yaw (wind tunnel: Krogstad & Adaramola 2012, p ~ 3; field data: Dahlberg &
    // Montgomerie 2005, p ~ 2; BEM with Glauert's skewed wake lies in between). That band is the
    // reference; no tighter tolerance is claimed: the exponent depends on the rotor and the
    // operating point. Here: the paper rotor at its fixed 11 rpm and pitch in 11 m/s uniform
    // wind, 10..30 deg, mean over a revolution.
    let t = turbine();
    let n = 120;
    let p0 = mean_last_turn(&march(&t, n, 0.0).power_w, n);
    let mut prev = p0;
    for deg in [10.0_f64, 20.0, 30.0] {
        let g = deg.to_radians();
        let p = mean_last_turn(&march(&t, n, g).power_w, n);
        let ratio = p / p0;
        let exponent = ratio.ln() / g.cos().ln();
        println!("yaw {deg} deg: P/P0 = {ratio:.4} (cos^{exponent:.2})");
        assert!(p < prev, "{deg} deg: power must fall with yaw");
        assert!(
            ratio <= g.cos().powi(2) && ratio >= g.cos().powi(3),
            "{deg} deg: P/P0 = {ratio} outside [cos^3, cos^2] = [{}, {}]",
            g.cos().powi(3),
            g.cos().powi(2)
        );
        prev = p;
    }
}

#[test]
fn yaw_gives_a_1p_blade_torque_that_vanishes_when_aligned() {
    // In uniform wind an aligned rotor's blades see the same inflow at every azimuth: no 1P.
    // Yawed, the in-plane cross-flow adds to the blade's tangential inflow on one side of the disc
    // and subtracts on the other, and the skewed wake raises the induction on the downwind side:
    // the blade torque varies once per revolution. Thresholds: 1e-9 of the mean is rounding; 1 %
    // at 10 deg is far below the first-order estimate (the cross-flow V sin(gamma) against the
    // mean tangential speed at 2/3 span, Omega r ~ 8 V: a few % of the inflow).
    let t = turbine();
    let n = 120;
    for (deg, aligned) in [(0.0_f64, true), (10.0, false), (-10.0, false)] {
        let ts = march(&t, n, deg.to_radians());
        let q = &ts.blade_torque_n_m[0];
        let mean = mean_last_turn(q, n);
        let amp = one_p(q, &ts.azimuth_rad, n) / mean.abs();
        println!("yaw {deg} deg: blade 1P torque / mean = {amp:.3e}");
        if aligned {
            assert!(amp < 1e-9, "{deg} deg: 1P {amp}");
        } else {
            assert!(amp > 1e-2, "{deg} deg: 1P {amp}");
        }
    }
}

#[test]
fn yaw_misalignment_is_validated_by_name() {
    // finite and |gamma| <= 0.7854 rad (45 deg); 45 deg itself passes
    use windtrain_core::Validate;
    for ok in [0.0, PI / 4.0, -PI / 4.0, 0.3] {
        let r = AeroRunConfig {
            yaw_misalignment_rad: ok,
            ..Default::default()
        };
        assert!(r.validate().is_ok(), "{ok}");
    }
    for bad in [0.8, -0.8, f64::NAN, f64::INFINITY] {
        let r = AeroRunConfig {
            yaw_misalignment_rad: bad,
            ..Default::default()
        };
        let e = r.validate().unwrap_err().to_string();
        assert!(
            e.contains("yaw_misalignment_rad") && e.contains("0.7854"),
            "{bad}: {e}"
        );
    }
    // and from a file, as CLI --set and Python read it
    let e = windtrain_core::from_str_strict::<AeroRunConfig>(
        "yaw_misalignment_rad = 1.0",
        windtrain_core::ConfigFormat::Toml,
    );
    let msg = match e {
        Ok(r) => r.validate().unwrap_err().to_string(),
        Err(e) => e.to_string(),
    };
    assert!(msg.contains("yaw_misalignment_rad"), "{msg}");
}

#[test]
fn yawed_run_sees_less_axial_wind_at_the_hub() {
    // The hub-centre axial wind is the wind projected on the yawed axis: V cos(gamma).
    let t = turbine();
    let g = 0.5;
    let ts = march(&t, 60, g);
    let v = ts.hub_wind_speed_m_s[0];
    assert!((v - 11.0 * g.cos()).abs() < 1e-12, "{v}");
}

#[test]
fn skewed_wake_raises_the_induction_on_the_downwind_side_by_glauerts_factor() {
    // For gamma > 0 the in-plane wind blows towards -e_y (towards the blade at psi = 90 deg), the
    // downwind side of the disc. At psi = 90 and 270 deg the blade moves along -/+ e_up, normal to
    // that cross-flow, so both elements see the same inflow and the same unskewed induction a0;
    // only the skew factor differs: a(90) / a(270) = (1 + c) / (1 - c) with
    // c = 15 pi/32 tan((0.6 a0 + 1) gamma / 2) r / R and a0 their mean. Rounding tolerance (the
    // azimuth of the step is pi/2 to ~1e-15).
    let t = turbine();
    let n = 120;
    let g = 20.0_f64.to_radians();
    let ts = march(&t, n, g);
    let e = ts.elements.as_ref().unwrap();
    let (nb, ne) = (e.n_blades, e.n_elements);
    let i = (3 * ne) / 4;
    let at = |k: usize| e.a[(k * nb) * ne + i];
    let (k90, k270) = (n + n / 4, n + 3 * n / 4);
    assert!((ts.azimuth_rad[k90] - PI / 2.0).abs() < 1e-9);
    let (a90, a270) = (at(k90), at(k270));
    let a0 = 0.5 * (a90 + a270);
    let c = 15.0 * PI / 32.0 * ((0.6 * a0 + 1.0) * g / 2.0).tan() * e.r_m[i] / t.tip_radius_m;
    let want = (1.0 + c) / (1.0 - c);
    println!(
        "a(90) = {a90:.5}, a(270) = {a270:.5}, ratio {:.6}, Glauert {want:.6}",
        a90 / a270
    );
    assert!(a90 > a270);
    assert!(
        (a90 / a270 - want).abs() < 1e-9 * want,
        "{} vs {want}",
        a90 / a270
    );
}
