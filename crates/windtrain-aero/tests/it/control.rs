//! Steady checks of the controlled march (issue 11), each against something the controller does
//! not compute itself: the stage's own steady solver (pitch for rated power, Cp maximum), the
//! rated values of the NREL 5 MW definition (5 MW electrical at 12.1 rpm, Jonkman et al. 2009),
//! and the angular-momentum balance of the rotor-speed degree of freedom.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use windtrain_aero::control::ControlMode;
use windtrain_aero::{
    AeroRunConfig, AeroTimeSeries, ControlConfig, OperatingPoint, Turbine, simulate, steady_point,
};
use windtrain_core::Progress;
use windtrain_wind::UniformInflow;

fn mean_tail(x: &[f64], tail: usize) -> f64 {
    let s = &x[x.len() - tail..];
    s.iter().sum::<f64>() / s.len() as f64
}

fn run_nrel(wind: f64, pitch0_deg: f64, rpm0: f64, duration: f64) -> (Turbine, AeroTimeSeries) {
    run_turbine(
        Turbine::nrel5mw().unwrap(),
        wind,
        pitch0_deg,
        rpm0,
        duration,
    )
}

/// [`run_nrel`] with a rigid shaft (no DTTorSpr).
fn run_nrel_rigid(
    wind: f64,
    pitch0_deg: f64,
    rpm0: f64,
    duration: f64,
) -> (Turbine, AeroTimeSeries) {
    let mut t = Turbine::nrel5mw().unwrap();
    t.drivetrain
        .as_mut()
        .unwrap()
        .torsional_stiffness_n_m_per_rad = None;
    run_turbine(t, wind, pitch0_deg, rpm0, duration)
}

fn run_turbine(
    t: Turbine,
    wind: f64,
    pitch0_deg: f64,
    rpm0: f64,
    duration: f64,
) -> (Turbine, AeroTimeSeries) {
    let run = AeroRunConfig {
        dt_s: 0.02,
        duration_s: duration,
        control: ControlConfig {
            mode: ControlMode::VariableSpeed,
            initial_rotor_speed_rpm: Some(rpm0),
            initial_pitch_deg: Some(pitch0_deg),
            ..Default::default()
        },
        ..Default::default()
    };
    let ts = simulate(
        &t,
        &UniformInflow { speed_m_s: wind },
        &run,
        &Progress::new(),
    )
    .unwrap();
    (t, ts)
}

/// Pitch (rad) at which the steady rotor gives `power_w` at `rpm` and `wind` (bisection on the
/// feathering branch, where power falls with pitch).
fn steady_pitch_for_power(t: &Turbine, wind: f64, rpm: f64, power_w: f64) -> f64 {
    let p = |b: f64| {
        steady_point(
            t,
            &OperatingPoint {
                wind_speed_m_s: wind,
                rotor_speed_rpm: rpm,
                pitch_rad: b,
            },
        )
        .unwrap()
        .power_w
    };
    let (mut lo, mut hi) = (0.0f64, 25f64.to_radians());
    assert!(p(lo) > power_w && p(hi) < power_w);
    for _ in 0..50 {
        let m = 0.5 * (lo + hi);
        if p(m) > power_w { lo = m } else { hi = m }
    }
    0.5 * (lo + hi)
}

#[test]
fn nrel5mw_above_rated_holds_5_mw_at_12_1_rpm_at_the_steady_pitch() {
    // start 2 deg away from the answer and 3 % slow; average the last 30 s of 90 s
    let (t, ts) = run_nrel(16.0, 9.0, 11.7, 90.0);
    let tail = (30.0 / 0.02) as usize;
    let p = mean_tail(&ts.electrical_power_w, tail);
    let rpm = mean_tail(&ts.rotor_speed_series_rad_s, tail) * 30.0 / std::f64::consts::PI;
    let pitch = mean_tail(&ts.pitch_rad, tail);
    let d = t.drivetrain.clone().unwrap();
    // the steady rotor's pitch for the mechanical power of 5 MW electrical at the mean speed
    let steady = steady_pitch_for_power(&t, 16.0, rpm, p / d.generator_efficiency);
    println!(
        "16 m/s: P_el {:.4} MW, {rpm:.4} rpm, pitch {:.3} deg (steady solver {:.3} deg)",
        p / 1e6,
        pitch.to_degrees(),
        steady.to_degrees()
    );
    assert!((p / 5e6 - 1.0).abs() < 0.01, "{p}");
    assert!((rpm / 12.1 - 1.0).abs() < 0.01, "{rpm}");
    assert!((pitch - steady).abs().to_degrees() < 0.3);
}

#[test]
fn nrel5mw_below_rated_tracks_the_optimal_tip_speed_ratio() {
    let (t, ts) = run_nrel(8.0, 0.0, 8.0, 90.0);
    let tail = (30.0 / 0.02) as usize;
    let w = mean_tail(&ts.rotor_speed_series_rad_s, tail);
    let u = mean_tail(&ts.rotor_wind_speed_m_s, tail);
    assert!((u - 8.0).abs() < 1e-12, "uniform inflow: {u}");
    let tsr = w * 63.0 / u; // ROSCO's WE_BladeRadius
    let pitch = mean_tail(&ts.pitch_rad, tail);
    // Cp at the reached point against the steady solver's Cp maximum over TSR at that pitch
    let cp = |tsr: f64| {
        steady_point(
            &t,
            &OperatingPoint::from_tsr(&t, 8.0, tsr * 62.94 / 63.0, pitch),
        )
        .unwrap()
        .cp
    };
    let cp_max = (0..=60)
        .map(|i| cp(6.0 + 0.05 * i as f64))
        .fold(f64::MIN, f64::max);
    let cp_here = cp(tsr);
    println!("8 m/s: TSR {tsr:.4} (VS_TSRopt 7.5), Cp {cp_here:.4} vs max {cp_max:.4}");
    // integral action removes the speed error in steady wind: 0.1 %
    assert!((tsr / 7.5 - 1.0).abs() < 0.001);
    // and the point is at the peak of the steady Cp curve (flat there): 1 %
    assert!(cp_here > 0.99 * cp_max);
    assert!(pitch.abs() < 1e-9, "fine pitch below rated: {pitch}");
}

#[test]
fn paper_turbine_holds_1_5_mw_from_12_to_25_m_s_at_11_rpm() {
    let t = Turbine::paper().unwrap();
    for v in [12.0, 14.0, 16.0, 20.0, 25.0] {
        let run = AeroRunConfig {
            dt_s: 0.02,
            duration_s: 40.0,
            control: ControlConfig {
                mode: ControlMode::FixedSpeedPitch,
                ..Default::default()
            },
            ..Default::default()
        };
        let ts = simulate(&t, &UniformInflow { speed_m_s: v }, &run, &Progress::new()).unwrap();
        let tail = (10.0 / 0.02) as usize;
        let p = mean_tail(&ts.electrical_power_w, tail);
        let pitch = mean_tail(&ts.pitch_rad, tail).to_degrees();
        let rpm = mean_tail(&ts.rotor_speed_series_rad_s, tail) * 30.0 / std::f64::consts::PI;
        println!(
            "{v} m/s: P {:.4} MW at pitch {pitch:.2} deg, {rpm:.3} rpm",
            p / 1e6
        );
        assert!((p / 1.5e6 - 1.0).abs() < 0.02, "{v}: {p}");
        assert!((rpm - 11.0).abs() < 1e-9);
    }
}

#[test]
fn rotor_speed_obeys_the_angular_momentum_balance() {
    // J (Omega_N - Omega_0) = sum dt (T_aero - i T_gen / eta_gb) and the azimuth advances by the
    // trapezoid of the speeds: both to rounding (1e-9 relative) over a 20 s transient
    // (the rigid shaft: the built-in deck's DTTorSpr is removed by `run_nrel_rigid`)
    let (t, ts) = run_nrel_rigid(14.0, 5.0, 10.0, 20.0);
    let d = t.drivetrain.clone().unwrap();
    let dt = 0.02;
    let n = ts.len();
    let w = &ts.rotor_speed_series_rad_s;
    let impulse: f64 = (0..n - 1)
        .map(|k| {
            dt * (ts.hub_torque_n_m[k]
                - d.gearbox_ratio * ts.generator_torque_n_m[k] / d.gearbox_efficiency)
        })
        .sum();
    let dl = d.lss_inertia_kg_m2() * (w[n - 1] - w[0]);
    println!("J dOmega {dl:.6e}, impulse {impulse:.6e}");
    assert!((dl - impulse).abs() <= 1e-9 * impulse.abs().max(dl.abs()));
    assert!(dl.abs() > 1e5, "the test needs a real transient");
    let turned: f64 = (0..n - 1).map(|k| dt * 0.5 * (w[k] + w[k + 1])).sum();
    let unwrapped = {
        let mut acc = 0.0;
        for k in 1..n {
            acc +=
                (ts.azimuth_rad[k] - ts.azimuth_rad[k - 1]).rem_euclid(2.0 * std::f64::consts::PI);
        }
        acc
    };
    assert!((turned - unwrapped).abs() < 1e-9 * turned);
}

#[test]
fn controlled_run_needs_drivetrain_data_and_a_valid_config() {
    let mut t = Turbine::paper().unwrap();
    t.drivetrain = None;
    let run = AeroRunConfig {
        duration_s: 1.0,
        control: ControlConfig {
            mode: ControlMode::FixedSpeedPitch,
            ..Default::default()
        },
        ..Default::default()
    };
    let e = simulate(
        &t,
        &UniformInflow { speed_m_s: 12.0 },
        &run,
        &Progress::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("drivetrain"), "{e}");
    let mut bad = run.clone();
    bad.control.fixed_speed.max_pitch_rate_deg_s = 0.0;
    let e = simulate(
        &Turbine::paper().unwrap(),
        &UniformInflow { speed_m_s: 12.0 },
        &bad,
        &Progress::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("control.fixed_speed.max_pitch_rate_deg_s") && e.contains('0'),
        "{e}"
    );
    let mut bad = run;
    bad.control.mode = ControlMode::VariableSpeed;
    bad.control.discon = "/nonexistent/DISCON.IN".into();
    let e = simulate(
        &Turbine::paper().unwrap(),
        &UniformInflow { speed_m_s: 12.0 },
        &bad,
        &Progress::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("/nonexistent/DISCON.IN"), "{e}");
}
