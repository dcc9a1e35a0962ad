//! `windtrain wind` end to end: the JSON summary, the written `.bts` read back by the wind crate,
//! and one-line errors naming the field for bad input.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

fn windtrain() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windtrain"))
}

#[test]
fn wind_json_summary_and_bts_file() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("f.bts");
    let out = windtrain()
        .args(["wind", "--out"])
        .arg(&out_path)
        .args([
            "--grid",
            "6x5",
            "--duration-s",
            "20",
            "--seed",
            "3",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["path"], "kronecker");
    assert_eq!(v["grid"], serde_json::json!([6, 5]));
    assert_eq!(v["n_steps"], 200);
    assert!(v["memory_estimate_mib"].as_f64().unwrap() > 0.0);
    assert!(v["seconds"]["total"].as_f64().is_some());
    assert!((v["hub"]["mean_m_s"][0].as_f64().unwrap() - 11.0).abs() < 1e-3);
    let f = windtrain_wind::read_bts(&out_path).unwrap();
    assert_eq!((f.grid.ny(), f.grid.nz(), f.grid.nt), (6, 5, 200));
    assert_eq!(f.file_id, 8);
}

#[test]
fn wind_bad_input_is_one_line_naming_the_field() {
    for (args, field) in [
        (vec!["--grid", "1x32"], "grid_ny"),
        (vec!["--dt-s", "0"], "dt_s"),
        (vec!["--duration-s", "-5"], "duration_s"),
        (
            vec!["--turbulence-intensity", "-0.1"],
            "turbulence_intensity",
        ),
        (vec!["--shear-exponent", "5"], "shear_exponent"),
        (
            vec!["--set", "wind.tower_base_radius_m=4"],
            "tower_base_radius_m",
        ),
        (vec!["--memory-limit-mib", "1"], "MiB"),
        (vec!["--coherence", "bogus"], "--coherence"),
    ] {
        let out = windtrain()
            .args(["wind", "--out", "/nonexistent/x.bts"])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(field), "{args:?}: {err}");
    }
}

/// The wind crate's one format table decides `--out`: `.nc` is refused naming the Python writer
/// (it once became a HAWC2 folder named `field.nc`), an unknown extension is refused naming the
/// known ones, both before any field is generated and without creating anything; a name without
/// extension is a HAWC2 folder.
#[test]
fn wind_out_format_follows_the_one_table() {
    let dir = tempfile::tempdir().unwrap();
    for (name, needle) in [("field.nc", "WindField.write"), ("field.xyz", ".bts")] {
        let p = dir.path().join(name);
        let out = windtrain()
            .args(["wind", "--out"])
            .arg(&p)
            .args(["--grid", "4x3", "--duration-s", "2"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("--out") && err.contains(needle),
            "{name}: {err}"
        );
        assert!(!p.exists(), "{name} was created");
    }
    let p = dir.path().join("folder");
    let out = windtrain()
        .args(["wind", "--out"])
        .arg(&p)
        .args([
            "--grid",
            "4x3",
            "--duration-s",
            "2",
            "--seed",
            "5",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["format"], "hawc2");
    for f in ["u.bin", "v.bin", "w.bin", "windtrain.hawc"] {
        assert!(p.join(f).is_file(), "{f}");
    }
    assert_eq!(windtrain_wind::hawc2_complete_seed(&p).unwrap(), Some(5));
}

/// Issue 24 item 2: `windtrain wind` keeps the Python module's folder rule
/// (`windtrain_core::outdir`): a single file that a recorded result lists is refused (exit 2,
/// one line, the file untouched) unless `--overwrite`, and a HAWC2 folder records a `wind`
/// result, so another field's folder is refused there too. Before, the CLI wrote over both.
#[test]
fn wind_out_keeps_the_folder_rule_of_both_front_ends() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = windtrain_core::OutDir::open(d, "run", "aaaa", false).unwrap();
    std::fs::write(d.join("wind.bts"), "x").unwrap();
    o.finish(&["wind.bts"]).unwrap();
    let wind = |out: &std::path::Path, extra: &[&str]| {
        windtrain()
            .args(["wind", "--out"])
            .arg(out)
            .args(["--grid", "4x3", "--duration-s", "2"])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = wind(&d.join("wind.bts"), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("wind.bts is one of its files"), "{err}");
    assert_eq!(std::fs::read(d.join("wind.bts")).unwrap(), b"x");
    let out = wind(&d.join("wind.bts"), &["--overwrite"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    windtrain_wind::read_bts(&d.join("wind.bts")).unwrap();
    let manifest = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(p.join(".windtrain-output.json")).unwrap()).unwrap()
    };
    assert_eq!(manifest(d)["files"], serde_json::json!([]));

    let h2 = d.join("h2");
    let out = wind(&h2, &["--seed", "5"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = manifest(&h2);
    assert_eq!(m["kind"], "wind");
    assert_eq!(m["complete"], true);
    let out = wind(&h2, &["--seed", "6"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("holds a wind result"), "{err}");
    assert_eq!(windtrain_wind::hawc2_complete_seed(&h2).unwrap(), Some(5));
    let out = wind(&h2, &["--seed", "6", "--overwrite"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(windtrain_wind::hawc2_complete_seed(&h2).unwrap(), Some(6));
}
