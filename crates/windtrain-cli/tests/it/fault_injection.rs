//! Fault injection: a sweep and a short campaign are started as child processes and killed with
//! SIGKILL at pseudo-random points (fixed seed), resumed each time. After every kill each file
//! under a final name must be whole (CSV rows of one width and newline-terminated, JSON that
//! parses, a report that ends its document); anything else must be marked partial
//! (`.NAME.partial-PID`, the one temporary name `windtrain_core::fsio` writes). The run that
//! finishes must leave no partial file and results byte-identical to an uninterrupted run's
//! (wall time excepted: the campaign keeps it under `timing/`, summaries in `timing_s`/`wall_s`).
//! `WINDTRAIN_KILL_SEED=N` picks other kill points for a longer local hunt.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("windtrain-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn command(cwd: &Path, args: &[String]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_windtrain"));
    c.current_dir(cwd)
        .args(args)
        .arg("--quiet")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// Run to the end; the wall time it took.
fn run_to_end(cwd: &Path, args: &[String]) -> Duration {
    let t = Instant::now();
    let out = command(cwd, args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    t.elapsed()
}

/// Start, SIGKILL after `after` (if still running); whether it was killed.
fn run_and_kill(cwd: &Path, args: &[String], after: Duration) -> bool {
    let mut child = command(cwd, args).spawn().unwrap();
    let t = Instant::now();
    while t.elapsed() < after {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    // Child::kill is SIGKILL on Unix.
    let killed = child.kill().is_ok();
    let _ = child.wait();
    killed
}

/// Every file under `root`, recursively.
fn files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn is_partial(p: &Path) -> bool {
    p.file_name()
        .is_some_and(|n| n.to_string_lossy().contains(".partial-"))
}

/// Every file under a final name is whole; returns the partial files.
fn check_whole(root: &Path, when: &str) -> Vec<PathBuf> {
    let mut partial = Vec::new();
    for p in files(root) {
        if is_partial(&p) {
            partial.push(p);
            continue;
        }
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name == ".windtrain-output.lock" {
            continue;
        }
        let bytes = std::fs::read(&p).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let what = format!("{when}: {}", p.display());
        match p.extension().and_then(|e| e.to_str()) {
            Some("json") => {
                serde_json::from_slice::<serde_json::Value>(&bytes)
                    .unwrap_or_else(|e| panic!("{what} does not parse: {e}"));
            }
            Some("csv") => {
                assert!(text.ends_with('\n'), "{what} is not newline-terminated");
                let widths: Vec<usize> = text
                    .lines()
                    .filter(|l| !l.starts_with('#'))
                    .map(|l| l.split(',').count())
                    .collect();
                assert!(!widths.is_empty(), "{what} is empty");
                assert!(
                    widths.iter().all(|w| *w == widths[0]),
                    "{what} has rows of different widths"
                );
            }
            Some("html") => assert!(text.trim_end().ends_with("</html>"), "{what} is cut"),
            Some("bts") => {
                windtrain_wind::read_bts(&p).unwrap_or_else(|e| panic!("{what}: {e}"));
            }
            _ => assert!(
                bytes.is_empty() || text.ends_with('\n'),
                "{what} is not newline-terminated"
            ),
        }
    }
    partial
}

/// The comparable contents of a finished folder: wall time left out (timing/, timing and wall
/// keys of JSON files), the manifest and lock skipped.
fn snapshot(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !(k.contains("timing") || k.contains("wall")));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut out = BTreeMap::new();
    for p in files(root) {
        let rel = p.strip_prefix(root).unwrap().display().to_string();
        if rel.starts_with("timing") || rel.starts_with(".windtrain-output") {
            continue;
        }
        let bytes = std::fs::read(&p).unwrap();
        let bytes = if p.extension().is_some_and(|e| e == "json") {
            let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
            strip(&mut v);
            serde_json::to_vec(&v).unwrap()
        } else {
            bytes
        };
        out.insert(rel, bytes);
    }
    out
}

/// Fixed-seed kill points in (0, 1.1) of the uninterrupted run's wall time (a 64-bit LCG).
fn kill_fractions(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            0.05 + 1.05 * ((s >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect()
}

/// Kill `args` (each resumed) at the seed's points, checking the folder after each kill; then
/// finish it and compare with an uninterrupted run.
fn kill_and_resume(work: &Path, name: &str, args: &[String], seed: u64) {
    let reference = work.join(format!("{name}-ref"));
    std::fs::create_dir_all(&reference).unwrap();
    let t_ref = run_to_end(&reference, args);
    let killed_dir = work.join(format!("{name}-killed"));
    std::fs::create_dir_all(&killed_dir).unwrap();
    let mut kills = 0;
    for (i, f) in kill_fractions(seed, 5).iter().enumerate() {
        if run_and_kill(&killed_dir, args, t_ref.mul_f64(*f)) {
            kills += 1;
            let partial = check_whole(&killed_dir.join("out"), &format!("{name} after kill {i}"));
            eprintln!(
                "{name}: killed at {:.0} % of the uninterrupted time: {} files, {} partial",
                f * 100.0,
                files(&killed_dir.join("out")).len(),
                partial.len()
            );
        } else {
            // It finished before the kill: start the next one from an empty folder.
            std::fs::remove_dir_all(killed_dir.join("out")).unwrap();
        }
    }
    assert!(
        kills > 0,
        "{name}: no kill landed (reference took {t_ref:?})"
    );
    run_to_end(&killed_dir, args);
    let partial = check_whole(&killed_dir.join("out"), &format!("{name} resumed"));
    assert!(
        partial.is_empty(),
        "{name}: partial files left: {partial:?}"
    );
    let (a, b) = (
        snapshot(&reference.join("out")),
        snapshot(&killed_dir.join("out")),
    );
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "{name}: other files after the resume"
    );
    for (f, bytes) in &a {
        assert!(*bytes == b[f], "{name}: {f} differs after kills and resume");
    }
}

#[test]
fn a_killed_sweep_resumes_to_the_uninterrupted_result() {
    let work = scratch("sweep");
    let scenario = work.join("sweep.toml");
    std::fs::write(
        &scenario,
        "[simulation]\nduration_s = 1.5\ntransient_s = 0.5\noutput_rate_hz = 50.0\n\
         [wind]\ngrid_ny = 8\ngrid_nz = 8\n\
         [[study.sweep]]\nparameter = \"gearbox.sun_support_n_per_m\"\nvalues = [1e7, 1e8, 1e9]\n\
         [[study.sweep]]\nparameter = \"wind.mean_speed_m_s\"\nvalues = [9.0, 11.0]\n",
    )
    .unwrap();
    let args: Vec<String> = [
        "run",
        scenario.to_str().unwrap(),
        "--out",
        "out",
        "--resume",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let seed = std::env::var("WINDTRAIN_KILL_SEED").map_or(7, |s| s.parse().unwrap());
    kill_and_resume(&work, "sweep", &args, seed);
}

#[test]
fn a_killed_campaign_resumes_to_the_uninterrupted_result() {
    let work = scratch("campaign");
    let cfg = work.join("campaign.toml");
    std::fs::write(
        &cfg,
        "seed = 11\nseeds_per_bin = 2\nduration_s = 3.0\ntransient_s = 1.0\n\
         [climate]\ncut_in_m_s = 8.0\ncut_out_m_s = 16.0\nbin_width_m_s = 4.0\n\
         [base.wind]\ngrid_ny = 8\ngrid_nz = 8\n[base.simulation]\noutput_rate_hz = 50.0\n\
         [base.aero.control]\nmode = \"fixed-speed-pitch\"\n",
    )
    .unwrap();
    let args: Vec<String> = [
        "campaign",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        "out",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let seed = std::env::var("WINDTRAIN_KILL_SEED").map_or(11, |s| s.parse().unwrap());
    kill_and_resume(&work, "campaign", &args, seed);
}
