//! Every writer is deterministic: the same command with `--threads 1`, `--threads 2` and again
//! with `--threads 2` writes byte-identical files (wind .bts / .npz / HAWC2, aero CSV, gear CSVs,
//! the run folder with its OpenFAST .out and .bts, a sweep folder, a campaign folder with its
//! results and report). Wall time is the one thing allowed to differ: the campaign keeps it apart
//! under `timing/`, which is skipped, and the `timing_s` of a summary.json is removed before the
//! comparison. Cheap cases (8 x 8 grids, 1.5-3 s runs).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windtrain-det-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cwd: &Path, args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_windtrain"))
        .current_dir(cwd)
        .args(args)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Drop wall-time fields (`timing_s`, `wall_time_s`, ...) from a JSON tree.
fn strip_timing(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !(k.contains("timing") || k.contains("wall")));
            m.values_mut().for_each(strip_timing);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_timing),
        _ => {}
    }
}

/// Every file under `root` (relative path -> comparable bytes), `timing/` left out.
fn snapshot(root: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        let meta = std::fs::metadata(&d).unwrap();
        if meta.is_file() {
            let rel = d.strip_prefix(root).unwrap().display().to_string();
            let bytes = std::fs::read(&d).unwrap();
            let bytes = if d.extension().is_some_and(|e| e == "json") {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                strip_timing(&mut v);
                serde_json::to_vec(&v).unwrap()
            } else {
                bytes
            };
            out.insert(rel, bytes);
            continue;
        }
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.file_name().is_some_and(|n| n == "timing") {
                continue;
            }
            stack.push(p);
        }
    }
    out
}

/// Run `args` (`OUT` is the output folder) at 1 and 2 threads and repeated, each in a folder of
/// its own (a summary names the output folder), and compare what they wrote.
fn same_for_any_thread_count(work: &Path, name: &str, args: &[&str]) {
    let mut snaps = Vec::new();
    for (i, threads) in ["1", "2", "2"].iter().enumerate() {
        let cwd = work.join(format!("{name}-{i}"));
        std::fs::create_dir_all(&cwd).unwrap();
        let a: Vec<&str> = args
            .iter()
            .map(|s| if *s == "OUT" { "out" } else { s })
            .chain(["--threads", threads])
            .collect();
        run(&cwd, &a);
        snaps.push(snapshot(&cwd.join("out")));
    }
    assert!(!snaps[0].is_empty(), "{name}: nothing written");
    for (i, s) in snaps.iter().enumerate().skip(1) {
        assert_eq!(
            s.keys().collect::<Vec<_>>(),
            snaps[0].keys().collect::<Vec<_>>(),
            "{name}: run {i} wrote other files"
        );
        for (f, bytes) in s {
            assert!(
                *bytes == snaps[0][f],
                "{name}: {f} differs between --threads 1 and run {i}"
            );
        }
    }
}

const SHORT: [&str; 10] = [
    "--set",
    "simulation.duration_s=1.5",
    "--set",
    "simulation.transient_s=0.5",
    "--set",
    "simulation.output_rate_hz=50",
    "--set",
    "wind.grid_ny=8",
    "--set",
    "wind.grid_nz=8",
];

#[test]
fn wind_writers_are_deterministic() {
    let work = scratch("wind");
    for (name, out) in [("bts", "w.bts"), ("npz", "w.npz"), ("hawc2", "h2")] {
        let mut snaps = Vec::new();
        for (i, threads) in ["1", "2", "2"].iter().enumerate() {
            let dir = work.join(format!("{name}-{i}"));
            std::fs::create_dir_all(&dir).unwrap();
            run(
                &dir,
                &[
                    "wind",
                    "--grid",
                    "8x8",
                    "--duration-s",
                    "20",
                    "--coherence",
                    "iec",
                    "--out",
                    out,
                    "--threads",
                    threads,
                ],
            );
            snaps.push(snapshot(&dir));
        }
        assert!(snaps[1] == snaps[0] && snaps[2] == snaps[0], "{name}");
    }
}

#[test]
fn aero_gear_and_run_folders_are_deterministic() {
    let work = scratch("stages");
    let mut aero = vec!["aero"];
    aero.extend(SHORT);
    aero.extend(["--out", "OUT"]);
    same_for_any_thread_count(&work, "aero", &aero);
    same_for_any_thread_count(
        &work,
        "gear",
        &[
            "gear",
            "simulate",
            "--duration-s",
            "0.3",
            "--transient-s",
            "0.1",
            "--out",
            "OUT",
        ],
    );
    let mut run = vec!["run", "--bts"];
    run.extend(SHORT);
    run.extend(["--out", "OUT"]);
    same_for_any_thread_count(&work, "run", &run);
}

#[test]
fn sweep_and_campaign_folders_are_deterministic() {
    let work = scratch("studies");
    std::fs::write(
        work.join("sweep.toml"),
        "[simulation]\nduration_s = 1.5\ntransient_s = 0.5\noutput_rate_hz = 50.0\n\
         [wind]\ngrid_ny = 8\ngrid_nz = 8\n\
         [[study.sweep]]\nparameter = \"gearbox.sun_support_n_per_m\"\nvalues = [1e7, 1e9]\n\
         [[study.sweep]]\nparameter = \"wind.mean_speed_m_s\"\nvalues = [9.0, 11.0]\n",
    )
    .unwrap();
    let sweep = work.join("sweep.toml").display().to_string();
    same_for_any_thread_count(&work, "sweep", &["run", &sweep, "--out", "OUT"]);
    std::fs::write(work.join("campaign.toml"), CAMPAIGN).unwrap();
    let campaign = work.join("campaign.toml").display().to_string();
    same_for_any_thread_count(
        &work,
        "campaign",
        &["campaign", "--config", &campaign, "--out", "OUT"],
    );
}

/// A campaign of 2 bins x 2 seeds of 3 s on an 8 x 8 field (about 2 s in all).
pub const CAMPAIGN: &str = "seed = 11\nseeds_per_bin = 2\nduration_s = 3.0\ntransient_s = 1.0\n\
    [climate]\ncut_in_m_s = 8.0\ncut_out_m_s = 16.0\nbin_width_m_s = 4.0\n\
    [base.wind]\ngrid_ny = 8\ngrid_nz = 8\n[base.simulation]\noutput_rate_hz = 50.0\n\
    [base.aero.control]\nmode = \"fixed-speed-pitch\"\n";
