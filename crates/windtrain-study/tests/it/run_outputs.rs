//! What `windtrain run` writes for issue 19: every warning of the run in `summary.json`, the
//! OpenFAST controller and drivetrain channels in `rotor.csv`, `windtrain.out` and the binary
//! `windtrain.outb`.
#![allow(clippy::unwrap_used)]

use windtrain_core::Progress;
use windtrain_study::{Scenario, Warning, run_scenario, write_run};

fn steady(duration_s: f64) -> Scenario {
    let mut s = Scenario::default();
    s.wind.turbulence = false;
    s.wind.wind_shear = false;
    s.wind.tower_shadow = false;
    s.simulation.duration_s = duration_s;
    s.simulation.transient_s = 0.5 * duration_s;
    s.gear_solver.integrator = windtrain_gear::GearIntegrator::Exact;
    s
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("wt-run-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn csv_header(path: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect()
}

/// The run's warnings reach summary.json (they were printed on stderr only), including the gear
/// stage's: the paper rotor's 1.3 MN m on a gearbox rated for a fifth of it is more than
/// `TORQUE_WARN_RATIO` times its nominal torque (that warning was dropped by `run_scenario`).
#[test]
fn every_warning_of_the_run_is_in_summary_json() {
    let mut s = steady(0.4);
    s.gearbox.input_power_w = 0.3e6;
    let mut r = run_scenario(&s, &Progress::new()).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.section == "gearbox" && w.message.contains("nominal carrier torque")),
        "{:?}",
        r.warnings
    );
    // A wind-stage warning as the wind stage words it (a short field cannot raise it cheaply).
    let wind = Warning {
        section: "wind".into(),
        message: "hub sigma_u 0.85 x the NTM sigma_1: below target".into(),
    };
    r.warnings.push(wind.clone());
    let d = scratch("warn");
    write_run(&r, &d).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let got: Vec<Warning> = serde_json::from_value(v["warnings"].clone()).unwrap();
    assert_eq!(got, r.warnings);
    assert!(got.contains(&wind));
}

/// A controlled run's rotor.csv carries the OpenFAST channels with OpenFAST's units, and
/// windtrain.out / windtrain.outb carry them on the gear's time column. Checked against
/// independent relations: the paper turbine's fixed-speed pitch mode turns the rotor at its
/// 11 rpm and the generator at 11 x the gear ratio; GenPwr = GenTq x GenSpeed x eta_gen;
/// RotTorq = LSShftTq; the .outb reads back within its int16 step of the .out's values.
#[test]
fn a_controlled_run_writes_the_openfast_channels_everywhere() {
    let mut s = steady(1.0);
    s.aero.control.mode = windtrain_aero::ControlMode::FixedSpeedPitch;
    let r = run_scenario(&s, &Progress::new()).unwrap();
    let d = scratch("ctl");
    let files = write_run(&r, &d).unwrap();
    assert!(files.iter().any(|f| f.ends_with("windtrain.outb")));
    let h = csv_header(&d.join("rotor.csv"));
    for c in [
        "RotSpeed [rpm]",
        "GenSpeed [rpm]",
        "BldPitch1 [deg]",
        "BldPitch3 [deg]",
        "GenTq [kN m]",
        "GenPwr [kW]",
        "RotTorq [kN m]",
        "LSShftTq [kN m]",
    ] {
        assert!(h.iter().any(|x| x == c), "{c} not in {h:?}");
    }
    let t = r.aero_table().unwrap();
    let ch = |n: &str| &t.channel(n).unwrap().values;
    let cfg = s.stage_configs().unwrap();
    let dt = cfg.turbine.drivetrain.clone().unwrap();
    for (k, w) in ch("RotSpeed").iter().enumerate() {
        assert!((w - 11.0).abs() < 1e-9, "{w}");
        assert!((ch("GenSpeed")[k] - 11.0 * dt.gearbox_ratio).abs() < 1e-6);
        // kW = kN m x rad/s
        let p = ch("GenTq")[k] * ch("GenSpeed")[k] * std::f64::consts::PI / 30.0
            * dt.generator_efficiency;
        assert!((ch("GenPwr")[k] - p).abs() < 1e-9 * p.abs().max(1.0), "{k}");
        assert_eq!(ch("RotTorq")[k], ch("LSShftTq")[k]);
    }
    let text = windtrain_study::openfast_out::read(&d.join("windtrain.out")).unwrap();
    let bin = windtrain_study::openfast_out::read(&d.join("windtrain.outb")).unwrap();
    assert_eq!(text.names, bin.names);
    for n in [
        "RotSpeed",
        "BldPitch1",
        "GenTq",
        "GenPwr",
        "RotTorq",
        "Fsp1_L",
    ] {
        let (a, _) = text.channel(n).unwrap();
        let (b, _) = bin.channel(n).unwrap();
        let (lo, hi) = a
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(*x), h.max(*x))
            });
        // one int16 step of the channel's range, the .out's 7 significant digits, and the
        // float32 offset's spacing of a constant channel (2^-23 of the value)
        let tol = (hi - lo) / 65535.0 + 1e-6 * hi.abs().max(lo.abs()) * 1.01;
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol, "{n}: {x} vs {y} (tol {tol})");
        }
    }
    // A prescribed run's tables keep their columns (the golden files do not change).
    let p = run_scenario(&steady(0.4), &Progress::new()).unwrap();
    let table = p.aero_table().unwrap();
    let names: Vec<&str> = table.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "Azimuth",
            "HubTorque",
            "Blade1Torque",
            "Blade2Torque",
            "Blade3Torque",
            "Thrust",
            "Power"
        ]
    );
}
