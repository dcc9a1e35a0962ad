//! The two-mass torsional drivetrain (issue 19), each against something it does not compute:
//! the rigid one-mass model of before (bit for bit), the closed-form two-mass modes from the
//! ElastoDyn file's own constants, ROSCO's `WE_Jtot`, the rotor's angular-momentum balance, the
//! steady operating points of the rigid model, and the resonance in the shaft-torque response.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use windtrain_aero::control::ControlMode;
use windtrain_aero::discon::Discon;
use windtrain_aero::files::load_fst;
use windtrain_aero::{AeroRunConfig, AeroTimeSeries, ControlConfig, Turbine, simulate};
use windtrain_core::{Inflow, Progress};
use windtrain_wind::UniformInflow;

const ELASTODYN: &str =
    include_str!("../../../../data/turbines/nrel5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat");

fn value(text: &str, key: &str) -> f64 {
    text.lines()
        .find(|l| l.split_whitespace().nth(1) == Some(key))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|w| w.parse().ok())
        .expect(key)
}

fn config(mode: ControlMode, pitch0: f64, rpm0: f64, duration: f64) -> AeroRunConfig {
    AeroRunConfig {
        dt_s: 0.02,
        duration_s: duration,
        control: ControlConfig {
            mode,
            initial_rotor_speed_rpm: Some(rpm0),
            initial_pitch_deg: Some(pitch0),
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Run `t` for `duration` s at dt 0.02 s in uniform `wind`, controller `mode`.
fn run(
    t: &Turbine,
    mode: ControlMode,
    wind: f64,
    pitch0: f64,
    rpm0: f64,
    duration: f64,
) -> AeroTimeSeries {
    let r = config(mode, pitch0, rpm0, duration);
    simulate(t, &UniformInflow { speed_m_s: wind }, &r, &Progress::new()).unwrap()
}

fn fingerprint(ts: &AeroTimeSeries) -> [u64; 5] {
    let s = |x: &[f64]| x.iter().sum::<f64>().to_bits();
    [
        s(&ts.rotor_speed_series_rad_s),
        s(&ts.pitch_rad),
        s(&ts.hub_torque_n_m),
        s(&ts.generator_torque_n_m),
        s(&ts.azimuth_rad),
    ]
}

fn rigid_nrel() -> Turbine {
    let mut t = Turbine::nrel5mw().unwrap();
    t.drivetrain
        .as_mut()
        .unwrap()
        .torsional_stiffness_n_m_per_rad = None;
    t
}

#[test]
fn a_rigid_shaft_is_the_one_mass_model_of_before_bit_for_bit() {
    // fingerprints printed by the code before the two-mass drivetrain (commit 6b23858) for the
    // same runs: NREL 5 MW with the old rotor inertia (trapezoid, 38 551 173 kg m^2), variable
    // speed; the paper turbine in fixed-speed pitch and in variable speed
    let mut t = rigid_nrel();
    t.drivetrain.as_mut().unwrap().rotor_inertia_kg_m2 = 3.0 * 12_811_749.0 + 115_926.0;
    let ts = run(&t, ControlMode::VariableSpeed, 14.0, 5.0, 10.0, 20.0);
    assert_eq!(
        fingerprint(&ts),
        [
            4653195386129647793,
            4639150447068896626,
            4751507739401629843,
            4720826570698586972,
            4659007861940287961
        ]
    );
    let p = Turbine::paper().unwrap();
    let ts = run(&p, ControlMode::FixedSpeedPitch, 16.0, 3.0, 11.0, 20.0);
    assert_eq!(
        fingerprint(&ts),
        [
            4652786067522366558,
            4641839531732055697,
            4743334409683305793,
            4732025409062122116,
            4658714647071922962
        ]
    );
    // fixed speed, rigid: the shaft carries the aerodynamic torque exactly
    assert_eq!(ts.shaft_torque_n_m, ts.hub_torque_n_m);
    let ts = run(&p, ControlMode::VariableSpeed, 9.0, 0.0, 10.0, 20.0);
    assert_eq!(
        fingerprint(&ts),
        [
            4655942548567915357,
            0,
            4733837962372374879,
            4710880366656487110,
            4658891295901291758
        ]
    );
}

#[test]
fn nrel5mw_deck_modes_equal_the_two_mass_closed_form_and_jtot() {
    // the deck read from disk: its drivetrain against the ElastoDyn file's constants, the rotor
    // inertia of ElastoDyn's summary file (38 677 040.613 kg m^2, review section 4.1) and ROSCO's
    // WE_Jtot (both to the digits printed)
    let t = load_fst(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/turbines/nrel5mw/NREL-5MW.fst"
    )))
    .unwrap();
    let d = t.drivetrain.clone().unwrap();
    assert!((d.rotor_inertia_kg_m2 - 38_677_040.613).abs() < 1e-3);
    let jtot = Discon::nrel5mw().unwrap().number("WE_Jtot").unwrap();
    assert!(
        (d.lss_inertia_kg_m2() - jtot).abs() < 1e-3,
        "{}",
        d.lss_inertia_kg_m2()
    );
    // the built-in preset is the same numbers from the same (embedded) files
    let mut b = Turbine::nrel5mw().unwrap().drivetrain.unwrap();
    assert_eq!(b.controller_file, None);
    b.controller_file = d.controller_file.clone();
    assert_eq!(b, d);
    let (k, c) = (value(ELASTODYN, "DTTorSpr"), value(ELASTODYN, "DTTorDmp"));
    let jr = 38_677_040.613;
    let jg = value(ELASTODYN, "GBRatio").powi(2) * value(ELASTODYN, "GenIner");
    let mu = jr * jg / (jr + jg);
    let f_free = (k / mu).sqrt() / (2.0 * PI);
    let zeta = c / (2.0 * (k * mu).sqrt());
    let f_locked = (k / jr).sqrt() / (2.0 * PI);
    let m = d.torsional_modes().unwrap();
    println!(
        "NREL 5 MW drivetrain: free-free {:.4} Hz, zeta {:.4} %, generator locked {:.4} Hz (zeta {:.4} %)",
        m.free_free_hz,
        100.0 * m.free_free_damping_ratio,
        m.locked_hz,
        100.0 * m.locked_damping_ratio
    );
    // 1e-9: the same arithmetic in a different order, with the summary's 3 printed decimals
    assert!((m.free_free_hz / f_free - 1.0).abs() < 1e-9);
    assert!((m.free_free_damping_ratio / zeta - 1.0).abs() < 1e-9);
    assert!((m.locked_hz / f_locked - 1.0).abs() < 1e-9);
    // the review's figures, to its 4 digits
    assert!((m.free_free_hz - 2.223).abs() < 5e-4);
    assert!((m.free_free_damping_ratio - 0.0500).abs() < 5e-5);
    assert!((m.locked_hz - 0.754).abs() < 1e-3);
}

#[test]
fn flexible_steady_states_equal_the_rigid_ones() {
    // in a steady state the shaft is twisted but not moving: speed, pitch and power are those of
    // the rigid model (the transient, zeta 5 % at 2.2 Hz, has decayed by e^-42 after 60 s);
    // 1e-6 relative: what is left of the controller's own slow settling
    for (v, pitch0, rpm0) in [(8.0, 0.0, 9.0), (16.0, 11.0, 12.0)] {
        let flex = run(
            &Turbine::nrel5mw().unwrap(),
            ControlMode::VariableSpeed,
            v,
            pitch0,
            rpm0,
            80.0,
        );
        let rigid = run(
            &rigid_nrel(),
            ControlMode::VariableSpeed,
            v,
            pitch0,
            rpm0,
            80.0,
        );
        let last = |x: &[f64]| *x.last().unwrap();
        for (a, b, what) in [
            (
                &flex.rotor_speed_series_rad_s,
                &rigid.rotor_speed_series_rad_s,
                "speed",
            ),
            (&flex.electrical_power_w, &rigid.electrical_power_w, "power"),
            (
                &flex.generator_speed_rad_s,
                &rigid.generator_speed_rad_s,
                "gen speed",
            ),
        ] {
            assert!(
                (last(a) / last(b) - 1.0).abs() < 1e-6,
                "{v} m/s {what}: {} {}",
                last(a),
                last(b)
            );
        }
        assert!((last(&flex.pitch_rad) - last(&rigid.pitch_rad)).abs() < 1e-6);
        // steady: the shaft carries the aerodynamic torque on average (tilt and cone leave a
        // small 3P ripple, which the two masses share by inertia: 1e-4 over the last 10 s)
        let mean = |x: &[f64]| x[x.len() - 500..].iter().sum::<f64>() / 500.0;
        let r = mean(&flex.shaft_torque_n_m) / mean(&flex.hub_torque_n_m);
        println!("{v} m/s: mean shaft / aero torque {r:.8}");
        assert!((r - 1.0).abs() < 1e-4, "{r}");
    }
}

#[test]
fn shaft_torque_closes_the_rotor_momentum_balance() {
    // rigid: T_shaft = T_aero - J_r dOmega/dt of the step, to rounding. Flexible: the rotor mass
    // alone obeys J_r (Omega_N - Omega_0) = int (T_aero - T_shaft) dt; the shaft torque varies
    // inside a step (the 2.2 Hz mode), so the trapezoid of the sampled shaft torque is exact
    // only to O((w dt)^2) per step: 1e-3 of the impulse
    let rigid = rigid_nrel();
    let jr = rigid.drivetrain.as_ref().unwrap().rotor_inertia_kg_m2;
    let dt = 0.02;
    let ts = run(&rigid, ControlMode::VariableSpeed, 14.0, 5.0, 10.0, 20.0);
    let w = &ts.rotor_speed_series_rad_s;
    for k in 0..ts.len() - 1 {
        let expect = ts.hub_torque_n_m[k] - jr * (w[k + 1] - w[k]) / dt;
        assert!((ts.shaft_torque_n_m[k] - expect).abs() < 1e-6 * ts.hub_torque_n_m[k].abs());
    }
    let ts = run(
        &Turbine::nrel5mw().unwrap(),
        ControlMode::VariableSpeed,
        14.0,
        5.0,
        10.0,
        20.0,
    );
    let w = &ts.rotor_speed_series_rad_s;
    let n = ts.len();
    let impulse: f64 = (0..n - 1)
        .map(|k| {
            dt * (ts.hub_torque_n_m[k]
                - 0.5 * (ts.shaft_torque_n_m[k] + ts.shaft_torque_n_m[k + 1]))
        })
        .sum();
    let dl = jr * (w[n - 1] - w[0]);
    println!("J_r dOmega {dl:.6e}, impulse {impulse:.6e}");
    assert!(dl.abs() > 1e5, "the test needs a real transient");
    assert!((dl - impulse).abs() < 1e-3 * dl.abs().max(impulse.abs()));
}

/// Uniform wind with a multi-sine gust: 0.04 m/s at each of 0.1, 0.2, ... 5 Hz, random phases.
struct MultiSine {
    mean: f64,
    phases: Vec<f64>,
}

impl Inflow for MultiSine {
    fn velocity(&self, _y: f64, _z: f64, t: f64) -> [f64; 3] {
        let u: f64 = self
            .phases
            .iter()
            .enumerate()
            .map(|(j, p)| 0.04 * (2.0 * PI * 0.1 * (j + 1) as f64 * t + p).cos())
            .sum();
        [self.mean + u, 0.0, 0.0]
    }
    fn hub_mean_speed_m_s(&self) -> f64 {
        self.mean
    }
}

#[test]
fn the_drivetrain_mode_shows_in_the_shaft_torque_response() {
    // broadband wind (a multi-sine, all lines an integer number of cycles in the 40 s window):
    // the ratio of the shaft-torque to the aerodynamic-torque Fourier amplitude peaks at the
    // free-free mode, 2.22 Hz (the nearest lines 2.2 and 2.3 Hz); a rigid shaft has no peak there
    let mut seed = 12345u64;
    let phases = (0..50)
        .map(|_| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * PI
        })
        .collect();
    let inflow = MultiSine { mean: 16.0, phases };
    let r = config(ControlMode::VariableSpeed, 12.0, 12.1, 60.0);
    let ratio = |t: &Turbine| {
        let ts = simulate(t, &inflow, &r, &Progress::new()).unwrap();
        let start = ts.len() - 2000; // the last 40 s
        let amp = |x: &[f64], f: f64| {
            let (mut c, mut s) = (0.0, 0.0);
            for (i, v) in x[start..start + 2000].iter().enumerate() {
                let a = 2.0 * PI * f * ts.time_s[start + i];
                c += v * a.cos();
                s += v * a.sin();
            }
            c.hypot(s)
        };
        (1..=50)
            .map(|j| {
                let f = 0.1 * j as f64;
                (f, amp(&ts.shaft_torque_n_m, f) / amp(&ts.hub_torque_n_m, f))
            })
            .collect::<Vec<_>>()
    };
    let flex = ratio(&Turbine::nrel5mw().unwrap());
    let (f_peak, h_peak) = flex
        .iter()
        .filter(|(f, _)| *f > 1.0)
        .fold((0.0, 0.0), |a, &(f, h)| if h > a.1 { (f, h) } else { a });
    // closed form of the two masses driven by T_aero on the rotor (generator torque slow):
    // T_shaft / T_aero = (mu / J_r) (wn^2 + 2 i zeta wn w) / (wn^2 - w^2 + 2 i zeta wn w), at
    // w = wn (mu / J_r) sqrt(1 + 4 zeta^2) / (2 zeta); the rigid shaft gives mu / J_r = N^2 J_g / J
    let d = Turbine::nrel5mw().unwrap().drivetrain.unwrap();
    let m = d.torsional_modes().unwrap();
    let z = m.free_free_damping_ratio;
    let share = d.generator_lss_inertia_kg_m2() / d.lss_inertia_kg_m2();
    let h_theory = share * (1.0 + 4.0 * z * z).sqrt() / (2.0 * z);
    println!(
        "shaft / aero torque amplitude peaks at {f_peak:.1} Hz, ratio {h_peak:.3} (closed form {h_theory:.3} at {:.3} Hz)",
        m.free_free_hz
    );
    assert!((f_peak - m.free_free_hz).abs() < 0.1, "{flex:?}");
    // 10 %: the line is 0.02 Hz off the mode, and the aerodynamic damping of the rotor and the
    // controller are not in the closed form
    assert!((h_peak / h_theory - 1.0).abs() < 0.1, "{h_peak} {h_theory}");
    let rigid = ratio(&rigid_nrel());
    let h_rigid = rigid
        .iter()
        .find(|(f, _)| (*f - f_peak).abs() < 1e-9)
        .unwrap()
        .1;
    println!("rigid shaft at {f_peak:.1} Hz: {h_rigid:.4} (closed form {share:.4})");
    assert!((h_rigid / share - 1.0).abs() < 0.05, "{h_rigid} {share}");
}

/// A copy of the NREL 5 MW deck in a scratch folder, `edit` applied to `file` (or the file
/// removed when `edit` returns `None`).
fn deck_with(name: &str, file: &str, edit: impl Fn(&str) -> Option<String>) -> std::path::PathBuf {
    let src = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/turbines/nrel5mw"
    ));
    let dst =
        std::env::temp_dir().join(format!("windtrain-two-mass-{}-{name}", std::process::id()));
    std::fs::create_dir_all(dst.join("Airfoils")).unwrap();
    for dir in [src.to_path_buf(), src.join("Airfoils")] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, dst.join(p.strip_prefix(src).unwrap())).unwrap();
            }
        }
    }
    let target = dst.join(file);
    match edit(&std::fs::read_to_string(&target).unwrap()) {
        Some(t) => std::fs::write(&target, t).unwrap(),
        None => std::fs::remove_file(&target).unwrap(),
    }
    dst.join("NREL-5MW.fst")
}

const ED: &str = "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat";
const SD: &str = "NRELOffshrBsline5MW_Onshore_ServoDyn.dat";

#[test]
fn contradictory_or_missing_drivetrain_entries_name_file_and_line() {
    // DrTrDOF = True with no spring: ElastoDyn file, the DTTorSpr line (125)
    let fst = deck_with("spring0", ED, |t| {
        Some(t.replace("8.67637E+08   DTTorSpr", "0   DTTorSpr"))
    });
    let e = load_fst(&fst).unwrap_err().to_string();
    assert!(
        e.contains(ED) && e.contains(":125:") && e.contains("DTTorSpr"),
        "{e}"
    );
    // the controller's gearbox ratio contradicts GBRatio: DISCON.IN, its line (124)
    let fst = deck_with("ratio", "DISCON.IN", |t| {
        Some(t.replace(
            "97.0                ! WE_GearboxRatio",
            "96.0                ! WE_GearboxRatio",
        ))
    });
    let e = load_fst(&fst).unwrap_err().to_string();
    assert!(
        e.contains("DISCON.IN:124:") && e.contains("WE_GearboxRatio") && e.contains("GBRatio"),
        "{e}"
    );
    // ServoDyn without GenEff: named
    let fst = deck_with("geneff", SD, |t| {
        Some(t.replace("GenEff ", "GenEfficiency "))
    });
    let e = load_fst(&fst).unwrap_err().to_string();
    assert!(e.contains(SD) && e.contains("GenEff"), "{e}");
    // a GBoxEff out of range: the ElastoDyn line (123)
    let fst = deck_with("gbeff", ED, |t| {
        Some(t.replace("        100   GBoxEff", "        140   GBoxEff"))
    });
    let e = load_fst(&fst).unwrap_err().to_string();
    assert!(
        e.contains(&format!("{ED}:123:")) && e.contains("GBoxEff"),
        "{e}"
    );
}

#[test]
fn deck_flags_and_absent_files() {
    // no ServoDyn file: the aerodynamics load, the drivetrain is absent with the reason, and a
    // controlled run says so
    let fst = deck_with("nosd", SD, |_| None);
    let t = load_fst(&fst).unwrap();
    assert!(t.drivetrain.is_none());
    assert!(t.provenance.contains(SD), "{}", t.provenance);
    // DrTrDOF = False: a rigid shaft
    let fst = deck_with("rigid", ED, |t| {
        Some(t.replace("True          DrTrDOF", "False         DrTrDOF"))
    });
    let d = load_fst(&fst).unwrap().drivetrain.unwrap();
    assert_eq!(d.torsional_stiffness_n_m_per_rad, None);
    assert!(d.controller_file.unwrap().ends_with("DISCON.IN"));
    // GenDOF = False: variable speed is refused, naming GenDOF
    let fst = deck_with("gendof", ED, |t| {
        Some(t.replace("True          GenDOF", "False         GenDOF"))
    });
    let t = load_fst(&fst).unwrap();
    let r = config(ControlMode::VariableSpeed, 0.0, 9.0, 1.0);
    let e = simulate(&t, &UniformInflow { speed_m_s: 8.0 }, &r, &Progress::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("GenDOF"), "{e}");
}

#[test]
fn a_deck_variable_speed_run_uses_the_deck_controller_file() {
    // the disk deck with nothing typed in runs variable speed through its own DISCON.IN and gives
    // the built-in's results (the same files), bit for bit
    let disk = load_fst(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/turbines/nrel5mw/NREL-5MW.fst"
    )))
    .unwrap();
    let a = run(&disk, ControlMode::VariableSpeed, 12.0, 2.0, 11.0, 5.0);
    let b = run(
        &Turbine::nrel5mw().unwrap(),
        ControlMode::VariableSpeed,
        12.0,
        2.0,
        11.0,
        5.0,
    );
    assert_eq!(fingerprint(&a), fingerprint(&b));
    assert_eq!(a.shaft_torque_n_m, b.shaft_torque_n_m);
}
