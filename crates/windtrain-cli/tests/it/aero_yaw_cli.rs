//! `windtrain aero` with yaw misalignment (issue 11): `--set aero.yaw_misalignment_rad` is
//! validated by name, and the run writes the blade root moments to `aero.csv` and `aero.out`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

fn windtrain() -> Command {
    Command::new(env!("CARGO_BIN_EXE_windtrain"))
}

#[test]
fn yaw_is_checked_by_name_and_root_moments_are_written() {
    let dir = std::env::temp_dir().join(format!("windtrain-aero-yaw-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let base = [
        "aero",
        "--turbine",
        "paper",
        "--duration-s",
        "1",
        "--no-turbulence",
        "--quiet",
    ];
    for bad in ["1.0", "-0.8", "nan"] {
        let out = windtrain()
            .args(base)
            .args(["--set", &format!("aero.yaw_misalignment_rad={bad}")])
            .arg("--out")
            .arg(dir.join("bad"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{bad} accepted");
        assert!(err.contains("yaw_misalignment_rad"), "{bad}: {err}");
    }
    let out = windtrain()
        .args(base)
        .args(["--set", "aero.yaw_misalignment_rad=0.3", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("aero.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for c in [
        "RootMyc1 [N m]",
        "RootMyc3 [N m]",
        "RootMxc1 [N m]",
        "RootMxc3 [N m]",
    ] {
        assert!(header.contains(c), "{c} not in {header}");
    }
    let out_file = std::fs::read_to_string(dir.join("aero.out")).unwrap();
    assert!(out_file.contains("RootMyc1") && out_file.contains("RootMxc3"));
    assert!(out_file.contains("yaw misalignment 0.3 rad"));
    let _ = std::fs::remove_dir_all(&dir);
}
