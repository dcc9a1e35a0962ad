//! `windtrain gear modes|static|simulate`: JSON summaries, files written, validated overrides.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

fn windtrain() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windtrain"))
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn modes_json_lists_classified_modes() {
    let v = json(
        &windtrain()
            .args(["gear", "modes", "--format", "json", "--quiet"])
            .output()
            .unwrap(),
    );
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 44);
    let doubles = modes.iter().filter(|m| m["multiplicity"] == 2).count();
    assert_eq!(doubles, 26, "13 double frequencies for N = 3");
    assert_eq!(modes[0]["class"], "rigid-body");
    // Modal damping ratios: none for the rigid-body mode, positive for every elastic one.
    assert!(modes[0].get("damping_ratio").is_none());
    assert!(
        modes[1..]
            .iter()
            .all(|m| m["damping_ratio"].as_f64().is_some_and(|z| z > 0.0))
    );
    // --planets changes the model like --set gearbox.planet_count would (teeth must assemble).
    let v = json(
        &windtrain()
            .args([
                "gear",
                "modes",
                "--format",
                "json",
                "--quiet",
                "--planets",
                "4",
            ])
            .args([
                "--set",
                "gearbox.sun_teeth=20",
                "--set",
                "gearbox.planet_teeth=40",
            ])
            .args(["--set", "gearbox.ring_teeth=100"])
            .output()
            .unwrap(),
    );
    assert_eq!(v["modes"].as_array().unwrap().len(), 52);
}

#[test]
fn static_json_gives_equal_sharing_and_bad_teeth_fail() {
    let v = json(
        &windtrain()
            .args(["gear", "static", "--format", "json", "--quiet"])
            .output()
            .unwrap(),
    );
    for k in ["sp_left", "sp_right", "rp_left", "rp_right"] {
        assert!((v["global"][k].as_f64().unwrap() - 1.0).abs() < 1e-9);
    }
    assert_eq!(v["meshes"].as_array().unwrap().len(), 12);
    let out = windtrain()
        .args(["gear", "static", "--set", "gearbox.ring_teeth=105"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("gearbox.ring_teeth"), "{err}");
}

#[test]
fn simulate_writes_series_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("torque.csv");
    std::fs::write(&csv, "time_s,torque_n_m\n0,1.2e6\n0.1,1.4e6\n0.2,1.3e6\n").unwrap();
    let out_dir = dir.path().join("out");
    let out = windtrain()
        .args(["gear", "simulate", "--quiet", "--torque"])
        .arg(&csv)
        // RK4 by name (the default, auto, runs this linear gearbox exactly, with no limit).
        .args(["--duration-s", "0.2", "--transient-s", "0.05"])
        .args(["--set", "gear_solver.integrator=rk4", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert!(s["step_s"].as_f64().unwrap() <= s["step_limit_s"].as_f64().unwrap());
    assert!(s["step_count"].as_u64().unwrap() > 1000);
    assert!(s["global"]["sp_left"].as_f64().unwrap() >= 1.0);
    let forces = std::fs::read_to_string(out_dir.join("mesh_forces.csv")).unwrap();
    // The study's one CSV convention: time_s, then `Name [unit]`.
    assert!(
        forces.starts_with("time_s,sp_L_planet1 [N]"),
        "{forces:.60}"
    );
    assert_eq!(forces.lines().count(), 1 + 201);
    // A forced step above the stability limit is refused with the limit in the message.
    let out = windtrain()
        .args([
            "gear",
            "simulate",
            "--quiet",
            "--torque-n-m",
            "1e6",
            "--duration-s",
            "0.1",
        ])
        .args([
            "--step-s",
            "1e-3",
            "--set",
            "gear_solver.integrator=rk4",
            "--out",
        ])
        // Another configuration: another folder (the first one records its run).
        .arg(dir.path().join("out2"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stability limit"));
}

/// `gear simulate` into a fresh folder under `dir` with `args`; the summary.json and stdout.
fn simulate(dir: &std::path::Path, name: &str, args: &[&str]) -> (serde_json::Value, String) {
    let out_dir = dir.join(name);
    let out = windtrain()
        .args(["gear", "simulate", "--quiet", "--out"])
        .arg(&out_dir)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
        .unwrap();
    (s, String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn pulling_contacts_are_flagged_in_text_and_json() {
    // Review H1's stiff-support case: 4.02 / 4.24 "SL" for 3 planets used to print as results.
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "--duration-s",
        "0.3",
        "--transient-s",
        "0.1",
        "--torque-n-m",
        "2e5",
    ];
    for s in [
        "gearbox.te_ring_planet_m=[40e-6]",
        "gearbox.te_sun_planet_m=[40e-6]",
        "gearbox.sun_support_n_per_m=1e10",
        "gearbox.planet_support_n_per_m=1e10",
        "gearbox.ring_support_n_per_m=1e10",
        "gearbox.carrier_support_n_per_m=1e10",
        "gearbox.planet_coupling_n_per_m=1e10",
        "gearbox.te_stagger_rad=3.14159",
        "gear_solver.integrator=exact",
    ] {
        args.extend(["--set", s]);
    }
    let (s, text) = simulate(dir.path(), "pull", &args);
    assert_eq!(s["valid"], false);
    assert!(s["tensile_samples"].as_u64().unwrap() > 0);
    // No number where the SL would be: null in JSON, the computed value under its own name.
    assert!(s["global"]["rp_left"].is_null(), "{}", s["global"]);
    assert!(s["load_sharing"]["rp_left"]["global_sl"].is_null());
    assert!(
        s["load_sharing"]["rp_left"]["computed_sl"]
            .as_f64()
            .unwrap()
            > 3.0
    );
    assert!(s["planet_sharing"]["k_gamma"].is_null());
    assert!(text.contains("global SL: INVALID"), "{text}");
    assert!(text.contains("exact-discretisation steps"), "{text}");
    assert!(!text.contains("RK4"), "{text}");
    // The default case is valid and says which integrator auto chose (exact) and why; RK4 by
    // name says RK4.
    let (s, text) = simulate(
        dir.path(),
        "default",
        &["--duration-s", "0.3", "--transient-s", "0.1"],
    );
    assert_eq!(s["valid"], true);
    assert_eq!(s["tensile_samples"], 0);
    assert!(s["global"]["rp_left"].as_f64().unwrap() > 1.0);
    assert!(
        text.contains("exact-discretisation steps")
            && text.contains("\"auto\" chose it")
            && !text.contains("INVALID"),
        "{text}"
    );
    let (_, text) = simulate(
        dir.path(),
        "rk4",
        &[
            "--duration-s",
            "0.3",
            "--transient-s",
            "0.1",
            "--set",
            "gear_solver.integrator=rk4",
        ],
    );
    assert!(text.contains("RK4 steps"), "{text}");
}

#[test]
fn absurd_torque_is_refused_naming_the_field() {
    // Issue 21: 1e33 N m gave mesh forces of 1.8e32 N and SL 1.000000 with exit 0.
    let dir = tempfile::tempdir().unwrap();
    let out = windtrain()
        .args([
            "gear",
            "simulate",
            "--quiet",
            "--torque-n-m",
            "1e33",
            "--out",
        ])
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("torque_n_m") && err.contains("1.3022e8"),
        "{err}"
    );
    let out = windtrain()
        .args(["gear", "static", "--quiet", "--torque-n-m", "1e33"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("carrier_torque_n_m") && err.contains("1.3022e8"),
        "{err}"
    );
}

#[test]
fn modes_with_the_gyroscopic_option_split_the_pairs() {
    // Review L2: with gearbox.gyroscopic on, `gear modes` said "neglected" and kept the 55.433 Hz
    // pair double. The review's independent first-order perturbation (Lin & Parker) gives
    // 55.304 / 55.561 Hz; the quadratic eigenproblem must agree to its second-order remainder
    // ((Omega / w)^2 ~ 1e-5 of w, far inside 0.005 Hz).
    let v = json(
        &windtrain()
            .args(["gear", "modes", "--format", "json", "--quiet"])
            .args(["--set", "gearbox.gyroscopic=true"])
            .output()
            .unwrap(),
    );
    assert!(
        v["gyroscopic_terms"]
            .as_str()
            .unwrap()
            .starts_with("included")
    );
    let modes = v["modes"].as_array().unwrap();
    let pair: Vec<f64> = modes
        .iter()
        .filter(|m| (m["frequency_hz"].as_f64().unwrap() - 55.433).abs() < 0.01)
        .map(|m| m["gyroscopic_frequency_hz"].as_f64().unwrap())
        .collect();
    assert_eq!(pair.len(), 2, "{pair:?}");
    assert!((pair[0] - 55.304).abs() < 5e-3, "{pair:?}");
    assert!((pair[1] - 55.561).abs() < 5e-3, "{pair:?}");
    let per_speed = v["campbell"]["natural_frequencies_hz"].as_array().unwrap();
    assert_eq!(per_speed.len(), 13);
    // Off: said so, and no gyroscopic column.
    let v = json(
        &windtrain()
            .args(["gear", "modes", "--format", "json", "--quiet"])
            .output()
            .unwrap(),
    );
    assert!(
        v["gyroscopic_terms"]
            .as_str()
            .unwrap()
            .starts_with("neglected")
    );
    assert!(v["modes"][1].get("gyroscopic_frequency_hz").is_none());
}

#[test]
fn gear_commands_read_a_full_scenario_file() {
    // Review L9: `--config data/scenarios/paper-calibrated.toml` failed with "unknown field
    // `aero`". The scenario's gearbox must be the one used: its stiffer supports move the modes.
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/scenarios/paper-calibrated.toml"
    );
    let v = json(
        &windtrain()
            .args(["gear", "modes", "--format", "json", "--quiet", "--config"])
            .arg(scenario)
            .output()
            .unwrap(),
    );
    let d = json(
        &windtrain()
            .args(["gear", "modes", "--format", "json", "--quiet"])
            .output()
            .unwrap(),
    );
    let f = |v: &serde_json::Value| v["modes"][1]["frequency_hz"].as_f64().unwrap();
    assert!(f(&v) > 1.05 * f(&d), "{} vs {}", f(&v), f(&d));
    // A gear-only file with a misspelt key is still named as such.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("g.toml");
    std::fs::write(&bad, "[gearbox]\nsun_suport_n_per_m = 1e9\n").unwrap();
    let out = windtrain()
        .args(["gear", "static", "--quiet", "--config"])
        .arg(&bad)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("sun_suport_n_per_m"), "{err}");
}
