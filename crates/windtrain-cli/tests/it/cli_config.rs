//! The command-line conventions every command keeps: strict configuration files, `--set`
//! overrides validated like the file, one-line errors and non-zero exit codes.

#![allow(clippy::unwrap_used)] // test helpers: a failed write is a failed test

use std::process::Command;

fn windtrain() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windtrain"))
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn help_lists_every_subcommand() {
    let out = windtrain().arg("--help").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in ["config", "wind", "rotor", "aero", "gear", "run", "paper"] {
        assert!(text.contains(cmd), "--help lacks `{cmd}`:\n{text}");
    }
}

#[test]
fn print_default_round_trips_through_a_file() {
    let out = windtrain()
        .args(["config", "--print-default"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "default.toml", &String::from_utf8_lossy(&out.stdout));
    let check = windtrain()
        .args(["config", "--format", "json", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // JSON works the same way.
    let out = windtrain()
        .args(["config", "--print-default", "--syntax", "json"])
        .output()
        .unwrap();
    let p = write(&dir, "default.json", &String::from_utf8_lossy(&out.stdout));
    let check = windtrain()
        .args(["config", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}

#[test]
fn misspelt_key_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "typo.toml", "[simulation]\nduraton_s = 10.0\n");
    let out = windtrain()
        .args(["config", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("simulation.duraton_s"), "{err}");
    assert!(
        err.contains("duration_s"),
        "the message should list the expected keys: {err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "one-line message: {err}");
    // The same typo through --set.
    let out = windtrain()
        .args(["config", "--set", "simulation.duraton_s=10"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("simulation.duraton_s"));
}

#[test]
fn out_of_range_value_names_field_value_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "bad.json", r#"{"simulation": {"duration_s": -5.0}}"#);
    let out = windtrain()
        .args(["config", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("simulation.duration_s = -5"), "{err}");
    assert!(err.contains("allowed"), "{err}");
    // --set is validated exactly like the file.
    let out = windtrain()
        .args(["config", "--set", "simulation.duration_s=-5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("simulation.duration_s = -5"));
}

#[test]
fn wrong_type_and_missing_file_are_clean_errors() {
    let out = windtrain()
        .args(["config", "--set", "simulation.seed=abc"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("simulation.seed"));
    let out = windtrain()
        .args(["config", "--config", "/nonexistent/scenario.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/scenario.toml"));
}
