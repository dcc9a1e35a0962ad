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
        .args(["--duration-s", "0.2", "--transient-s", "0.05", "--out"])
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
        .args(["--step-s", "1e-3", "--out"])
        // Another configuration: another folder (the first one records its run).
        .arg(dir.path().join("out2"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stability limit"));
}
