//! Relative paths in a scenario file name files next to that file (probes REL1, REL1-run): the
//! same scenario runs from any working directory, through `run DIR/scenario.toml` and `--config`,
//! and the scenario a run folder records re-runs to the same result from anywhere.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windtrain-rel-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    // canonical, as the recorded paths are (a symlinked temp folder is resolved)
    std::fs::canonicalize(&d).unwrap()
}

/// Run windtrain in `cwd`; (exit code, stdout, stderr).
fn run(cwd: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_windtrain"))
        .current_dir(cwd)
        .args(args)
        .arg("--quiet")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        err,
    )
}

/// `work/sub/scenario.toml` naming `tt/ok.toml`, a project turbine file whose polars sit beside
/// it (the REL1 layout of scripts/probes), and an empty `work/elsewhere`.
fn layout(work: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let tt = work.join("sub/tt");
    std::fs::create_dir_all(&tt).unwrap();
    for n in ["naca63421.csv", "naca63418.csv", "naca63415.csv"] {
        std::fs::copy(root.join("data/turbines/paper").join(n), tt.join(n)).unwrap();
    }
    let list = |f: &dyn Fn(f64) -> f64| {
        (0..12)
            .map(|i| format!("{:.6}", f(f64::from(i))))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let turbine = format!(
        "name = \"rel\"\nn_blades = 3\nhub_radius_m = 1.5\ntip_radius_m = 38.75\n\
         hub_height_m = 83.0\noverhang_m = 3.3\nrotor_speed_rpm = 11.0\n\
         polar_files = [\"naca63421.csv\", \"naca63418.csv\", \"naca63415.csv\"]\n\
         r_m = [{}]\nchord_m = [{}]\ntwist_deg = [{}]\npolar = [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]\n",
        list(&|i| 3.0 + 35.0 * i / 11.0),
        list(&|i| 3.0 - 2.0 * i / 11.0),
        list(&|i| 10.0 - 10.0 * i / 11.0),
    );
    std::fs::write(tt.join("ok.toml"), turbine).unwrap();
    // A short, coarse case: 1.5 s on an 8 x 8 grid at 50 Hz output keeps the three runs cheap.
    std::fs::write(
        work.join("sub/scenario.toml"),
        "[turbine]\nkind = \"tt/ok.toml\"\n[simulation]\nduration_s = 1.5\ntransient_s = 0.5\n\
         output_rate_hz = 50.0\n[wind]\ngrid_ny = 8\ngrid_nz = 8\n",
    )
    .unwrap();
    std::fs::create_dir_all(work.join("elsewhere")).unwrap();
}

#[test]
fn config_resolves_against_the_file_from_any_directory() {
    let work = scratch("config");
    layout(&work);
    let want = work.join("sub/tt/ok.toml");
    // REL1: --config from another folder.
    let (rc, out, err) = run(
        &work.join("elsewhere"),
        &["config", "--config", "../sub/scenario.toml", "--print"],
    );
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains(&want.display().to_string()), "{out}");
    // From the scenario's own folder and from its parent the same absolute path is recorded.
    for (cwd, arg) in [("sub", "scenario.toml"), (".", "sub/scenario.toml")] {
        let (rc, out2, err) = run(&work.join(cwd), &["config", "--config", arg, "--print"]);
        assert_eq!(rc, 0, "{err}");
        assert_eq!(out2, out, "from {cwd}");
    }
    // Keywords are not paths, an absolute path is kept, and `--set` stays relative to the working
    // directory (a command-line path), as every other flag's path is.
    std::fs::write(
        work.join("sub/kw.toml"),
        "[turbine]\nkind = \"paper\"\n[aero.control]\ndiscon = \"ctl/DISCON.IN\"\n",
    )
    .unwrap();
    let (rc, out, err) = run(
        &work.join("elsewhere"),
        &["config", "--config", "../sub/kw.toml", "--print"],
    );
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("kind = \"paper\""), "{out}");
    let discon = work.join("sub/ctl/DISCON.IN").display().to_string();
    assert!(out.contains(&discon), "{out}");
    let (rc, out, err) = run(
        &work.join("elsewhere"),
        &[
            "config",
            "--config",
            "../sub/kw.toml",
            "--set",
            "turbine.kind=../sub/tt/ok.toml",
            "--print",
        ],
    );
    assert_eq!(rc, 0, "{err}");
    assert!(out.contains("kind = \"../sub/tt/ok.toml\""), "{out}");
}

#[test]
fn campaign_base_and_embedded_paths_resolve_against_the_campaign_file() {
    let work = scratch("campaign");
    layout(&work);
    std::fs::write(
        work.join("sub/embedded.toml"),
        "[base.turbine]\nkind = \"tt/ok.toml\"\n",
    )
    .unwrap();
    std::fs::write(work.join("sub/by_path.toml"), "base = \"scenario.toml\"\n").unwrap();
    let want = work.join("sub/tt/ok.toml").display().to_string();
    for f in ["embedded.toml", "by_path.toml"] {
        let c = windtrain_campaign::CampaignConfig::from_path(&work.join("sub").join(f)).unwrap();
        let r = c.resolve(None).unwrap();
        assert_eq!(r.base.turbine.kind, want, "{f}");
    }
}

#[test]
fn run_reproduces_from_any_directory_and_from_its_saved_scenario() {
    let work = scratch("run");
    layout(&work);
    // REL1-run: the positional scenario from another folder.
    let (rc, _, err) = run(
        &work.join("elsewhere"),
        &["run", "../sub/scenario.toml", "--out", "../rel1"],
    );
    assert_eq!(rc, 0, "{err}");
    let saved = work.join("rel1/scenario.toml");
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(
        text.contains(&work.join("sub/tt/ok.toml").display().to_string()),
        "{text}"
    );
    // The recorded scenario, moved away from the turbine's folder and run from a third folder,
    // gives the same time series byte for byte.
    let moved = work.join("elsewhere/copy.toml");
    std::fs::copy(&saved, &moved).unwrap();
    let third = work.join("third");
    std::fs::create_dir_all(&third).unwrap();
    let (rc, _, err) = run(
        &third,
        &["run", "--config", moved.to_str().unwrap(), "--out", "rel2"],
    );
    assert_eq!(rc, 0, "{err}");
    for f in ["gear.csv", "rotor.csv"] {
        let a = std::fs::read(work.join("rel1").join(f)).unwrap();
        let b = std::fs::read(third.join("rel2").join(f)).unwrap();
        assert!(a == b, "{f} differs between the two runs");
    }
}
