//! `windtrain campaign` with failing cases: every case runs, the failures are recorded and
//! listed with exit code 1; `collect` refuses an incomplete folder naming the failed case
//! (exit 2) unless `--allow-incomplete`; run-case of a broken case file records its failure.

#![allow(clippy::unwrap_used)] // test helpers: a failed write or parse is a failed test

use std::path::Path;
use std::process::Command;

fn windtrain() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windtrain"))
}

/// 2 bins x 2 seeds x 12 s on an 8 x 8 field, gear output at 50 Hz.
const SMALL: &str = r#"
seed = 3
seeds_per_bin = 2
duration_s = 12.0
transient_s = 2.0
[climate]
cut_in_m_s = 8.0
cut_out_m_s = 16.0
bin_width_m_s = 4.0
[base.simulation]
output_rate_hz = 50.0
[base.wind]
grid_ny = 8
grid_nz = 8
[base.aero.control]
mode = "fixed-speed-pitch"
"#;

/// A fixed gear step far above the RK4 stability limit (about 1.3e-5 s): the case is refused.
const BAD_STEP: &str = "\n[base.gear_solver]\nstep_s = 0.002\nintegrator = \"rk4\"\n";

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn failing_cases_are_listed_with_exit_1_and_collect_needs_allow_incomplete() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, format!("{SMALL}{BAD_STEP}")).unwrap();
    let out_bad = dir.path().join("bad");
    let o = windtrain()
        .args(["campaign", "--quiet", "--config"])
        .arg(&bad)
        .arg("--out")
        .arg(&out_bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(err.contains("4 of 4 campaign cases failed"), "{err}");
    for id in ["b00-y00-s00", "b00-y00-s01", "b01-y00-s00", "b01-y00-s01"] {
        assert!(err.contains(id), "{err}");
        assert!(out_bad.join(format!("cases/{id}.error.json")).exists());
    }

    // plan, run every case file with one broken, collect.
    let good = dir.path().join("good.toml");
    std::fs::write(&good, SMALL).unwrap();
    let out = dir.path().join("good");
    let o = windtrain()
        .args(["campaign", "plan", "--quiet", "--config"])
        .arg(&good)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let broken = out.join("plan/b01-y00-s01.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&broken).unwrap()).unwrap();
    v["scenario"]["gear_solver"]["step_s"] = serde_json::json!(0.002);
    v["scenario"]["gear_solver"]["integrator"] = serde_json::json!("rk4");
    let edited = dir.path().join("edited.json");
    std::fs::write(&edited, v.to_string()).unwrap();
    // An edited case file is refused (issue 21, exit 2) ...
    let run_case = |file: &Path, into: &Path| {
        windtrain()
            .args(["campaign", "run-case", "--quiet"])
            .arg(file)
            .arg("--out")
            .arg(into)
            .output()
            .unwrap()
    };
    assert_eq!(run_case(&edited, &out).status.code(), Some(2));
    // ... so the broken case, its hash made to match, fails in a folder of its own (an invalid
    // step: recorded, exit 2) and its record is moved into the campaign's.
    let mut f: windtrain_campaign::CaseFile = serde_json::from_value(v).unwrap();
    f.case_hash = windtrain_campaign::case_hash(&f).unwrap();
    std::fs::write(&edited, serde_json::to_string(&f).unwrap()).unwrap();
    let lone = dir.path().join("lone");
    let o = run_case(&edited, &lone);
    assert!(
        text(&o.stderr).contains("gear stage"),
        "{}",
        text(&o.stderr)
    );
    std::fs::create_dir_all(out.join("cases")).unwrap();
    std::fs::rename(
        lone.join("cases/b01-y00-s01.error.json"),
        out.join("cases/b01-y00-s01.error.json"),
    )
    .unwrap();
    for id in ["b00-y00-s00", "b00-y00-s01", "b01-y00-s00"] {
        let o = run_case(&out.join(format!("plan/{id}.json")), &out);
        assert!(o.status.success(), "{id}: {}", text(&o.stderr));
    }
    assert!(out.join("cases/b01-y00-s01.error.json").exists());
    let o = windtrain()
        .args(["campaign", "collect", "--quiet"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(err.contains("1 of 4 cases failed: b01-y00-s01"), "{err}");
    let o = windtrain()
        .args(["campaign", "collect", "--quiet", "--allow-incomplete"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.contains("Incomplete campaign"), "{s}");
    assert!(s.contains("b01-y00-s01"), "{s}");
}
