//! Output folders that know what wrote them.
//!
//! A folder written by windtrain holds a small manifest, `.windtrain-output.json`: the kind of
//! result (`run`, `sweep`, `paper`, `gear-simulate`, `aero`), a hash of the scenario that
//! produced it, the tool version and the files the last run wrote. Opening a folder for writing
//! ([`OutDir::open`]):
//! - refuses a folder that holds another kind of result or another scenario's result
//!   ([`OutDirError::Mismatch`], naming the folder and what is there) unless the caller asks to
//!   overwrite; the same kind and scenario (a repeated run, a resumed sweep) is accepted;
//! - takes an advisory lock, `.windtrain-output.lock`, created exclusively and holding the
//!   process id; a second run into the folder gets [`OutDirError::Locked`]; a lock whose process
//!   no longer exists (a killed run) is taken over; the lock is removed on drop;
//! - removes the partial files (`.NAME.partial-PID`, see [`crate::fsio::partial_path`]) that a
//!   killed earlier run left in the folder or its sub-folders: the lock is held, so no live
//!   writer owns them;
//! - on [`OutDir::finish`], records the files written and removes the files an earlier run
//!   recorded that this run did not write again (stale results), so the folder never mixes runs.
//!
//! Files the manifest does not list (the user's own, or from before manifests existed) are never
//! removed. No new dependency: the lock is a file created with `create_new`, and liveness of the
//! holder is read from `/proc` (on systems without `/proc` a lock is assumed held; the message
//! says which file to delete).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// Name of the manifest file in an output folder.
pub const MANIFEST: &str = ".windtrain-output.json";
/// Name of the lock file in an output folder.
pub const LOCK: &str = ".windtrain-output.lock";

/// What a folder holds (the manifest's content).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// Kind of result: `run`, `sweep`, `paper`, `gear-simulate`, `aero`.
    pub kind: String,
    /// 64-bit FNV-1a hash (hex) of the scenario's canonical JSON ([`scenario_hash`]).
    pub scenario_hash: String,
    /// The tool and version that wrote it, e.g. `windtrain 0.1.0`.
    pub tool: String,
    /// Files written by the last run, relative to the folder.
    #[serde(default)]
    pub files: Vec<String>,
    /// False while a run is writing (a folder left `complete: false` was interrupted).
    #[serde(default)]
    pub complete: bool,
}

/// Why a folder cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutDirError {
    /// The folder holds a different kind of result or another scenario's result.
    #[error(
        "{folder} holds a {found_kind} result of scenario {found_hash}; this is a {kind} of scenario {hash}: use another folder or --overwrite (overwrite=True in Python)"
    )]
    Mismatch {
        /// The folder.
        folder: String,
        /// Kind found in the manifest.
        found_kind: String,
        /// Scenario hash found in the manifest.
        found_hash: String,
        /// Kind being written.
        kind: String,
        /// Scenario hash being written.
        hash: String,
    },
    /// Another live process is writing into the folder.
    #[error(
        "{folder} is being written by another windtrain run (process {pid}); wait for it or delete {lock} if no run is active"
    )]
    Locked {
        /// The folder.
        folder: String,
        /// Process id in the lock file.
        pid: u32,
        /// The lock file.
        lock: String,
    },
    /// The folder cannot be created, read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file or folder.
        path: String,
        /// Operating-system message.
        message: String,
    },
}

impl crate::HasKind for OutDirError {
    fn kind(&self) -> crate::ErrorKind {
        match self {
            OutDirError::Mismatch { .. } | OutDirError::Locked { .. } => crate::ErrorKind::Input,
            OutDirError::Io { .. } => crate::ErrorKind::Io,
        }
    }
}

fn io_err(path: &Path, e: std::io::Error) -> OutDirError {
    OutDirError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// 64-bit FNV-1a hash (16 hex digits) of a JSON value's text: the same scenario gives the same
/// hash on every platform and run (serde_json writes fields in struct order).
pub fn scenario_hash(value: &serde_json::Value) -> String {
    let text = value.to_string();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// An output folder opened for writing: locked until dropped.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    manifest: Manifest,
    previous: Option<Manifest>,
    lock: PathBuf,
    opened: std::time::SystemTime,
    finished: bool,
}

impl OutDir {
    /// Create or open `path` for a result of `kind` from the scenario hashed `hash`; refuse a
    /// mismatching folder unless `overwrite`, and lock it. Checked before any computation, so an
    /// unwritable folder fails at once rather than after the run.
    pub fn open(path: &Path, kind: &str, hash: &str, overwrite: bool) -> Result<Self, OutDirError> {
        std::fs::create_dir_all(path).map_err(|e| io_err(path, e))?;
        let lock = path.join(LOCK);
        take_lock(path, &lock)?;
        let release = |e| {
            let _ = std::fs::remove_file(&lock);
            e
        };
        // A record of a run that failed before it wrote anything claims nothing.
        let previous = read_manifest(path)
            .map_err(release)?
            .filter(|m| m.complete || !m.files.is_empty());
        if let Some(prev) = &previous
            && !overwrite
            && (prev.kind != kind || prev.scenario_hash != hash)
        {
            return Err(release(OutDirError::Mismatch {
                folder: path.display().to_string(),
                found_kind: prev.kind.clone(),
                found_hash: prev.scenario_hash.clone(),
                kind: kind.to_string(),
                hash: hash.to_string(),
            }));
        }
        let manifest = Manifest {
            kind: kind.to_string(),
            scenario_hash: hash.to_string(),
            tool: format!("windtrain {}", env!("CARGO_PKG_VERSION")),
            files: previous
                .as_ref()
                .filter(|p| p.kind == kind && p.scenario_hash == hash)
                .map(|p| p.files.clone())
                .unwrap_or_default(),
            complete: false,
        };
        remove_stale_partials(path).map_err(release)?;
        let d = OutDir {
            path: path.to_path_buf(),
            manifest,
            previous,
            lock,
            opened: std::time::SystemTime::now(),
            finished: false,
        };
        d.write_manifest()?;
        Ok(d)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Record `files` (paths inside the folder, or relative to it) as this run's result and mark
    /// the folder complete. After a different kind or scenario (an overwrite), the files the
    /// earlier run recorded that are not among them are removed (stale); after the same kind and
    /// scenario (a repeat, a resumed sweep) the earlier files that still exist are kept on the
    /// list. Returns the stale files removed.
    pub fn finish<P: AsRef<Path>>(mut self, files: &[P]) -> Result<Vec<PathBuf>, OutDirError> {
        let mut rel: Vec<String> = files
            .iter()
            .map(|f| {
                let f = f.as_ref();
                f.strip_prefix(&self.path)
                    .unwrap_or(f)
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        let mut removed = Vec::new();
        let same = self.previous.as_ref().is_some_and(|p| {
            p.kind == self.manifest.kind && p.scenario_hash == self.manifest.scenario_hash
        });
        if same {
            for old in &self.manifest.files {
                if !rel.contains(old) && self.path.join(old).is_file() {
                    rel.push(old.clone());
                }
            }
        } else if let Some(prev) = &self.previous {
            for old in &prev.files {
                if !rel.contains(old) && is_plain_relative(old) {
                    let p = self.path.join(old);
                    if p.is_file() && std::fs::remove_file(&p).is_ok() {
                        removed.push(p);
                    }
                }
            }
        }
        self.manifest.files = rel;
        self.manifest.complete = true;
        self.write_manifest()?;
        self.finished = true;
        Ok(removed)
    }

    /// [`OutDir::finish`] with the files written since the folder was opened (every regular file
    /// under it modified since then, except the manifest, the lock and partial files): for
    /// writers that do not list their files (sweeps, the paper's case files).
    pub fn finish_written(self) -> Result<Vec<PathBuf>, OutDirError> {
        let mut files = Vec::new();
        let mut stack = vec![self.path.clone()];
        while let Some(dir) = stack.pop() {
            let entries = std::fs::read_dir(&dir).map_err(|e| io_err(&dir, e))?;
            for entry in entries.flatten() {
                let p = entry.path();
                let Ok(meta) = entry.metadata() else { continue };
                let name = entry.file_name().to_string_lossy().into_owned();
                if meta.is_dir() {
                    stack.push(p);
                } else if meta.is_file()
                    && name != MANIFEST
                    && name != LOCK
                    && !name.contains(".partial-")
                    && meta.modified().is_ok_and(|m| m >= self.opened)
                {
                    files.push(p);
                }
            }
        }
        files.sort();
        self.finish(&files)
    }

    fn write_manifest(&self) -> Result<(), OutDirError> {
        let p = self.path.join(MANIFEST);
        let text = serde_json::to_string_pretty(&self.manifest).map_err(|e| OutDirError::Io {
            path: p.display().to_string(),
            message: e.to_string(),
        })?;
        crate::fsio::write_atomic(&p, text.as_bytes()).map_err(|e| io_err(&p, e))
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        // A run that failed or was cancelled before finishing leaves no claim on a folder that
        // had none (a folder that had one keeps it, marked incomplete).
        if !self.finished && self.previous.is_none() {
            let _ = std::fs::remove_file(self.path.join(MANIFEST));
        }
        let _ = std::fs::remove_file(&self.lock);
    }
}

/// A manifest entry that stays inside the folder (no absolute path, no `..`).
fn is_plain_relative(s: &str) -> bool {
    let p = Path::new(s);
    p.is_relative()
        && p.components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
}

fn read_manifest(folder: &Path) -> Result<Option<Manifest>, OutDirError> {
    let p = folder.join(MANIFEST);
    match std::fs::read_to_string(&p) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| OutDirError::Io {
                path: p.display().to_string(),
                message: format!("unreadable manifest ({e}); delete it to reuse the folder"),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_err(&p, e)),
    }
}

/// Remove the partial files of processes that no longer exist under `folder` (two levels of
/// sub-folders: `cases/`, `results/`, ...); a partial file of a live process is kept.
fn remove_stale_partials(folder: &Path) -> Result<(), OutDirError> {
    fn walk(dir: &Path, depth: usize) -> Result<(), OutDirError> {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return Ok(());
        };
        for e in entries.flatten() {
            let p = e.path();
            let Ok(t) = e.file_type() else { continue };
            if t.is_dir() && depth > 0 {
                walk(&p, depth - 1)?;
                continue;
            }
            let pid = crate::fsio::partial_pid(&e.file_name().to_string_lossy());
            if t.is_file()
                && let Some(pid) = pid
                && pid != std::process::id()
                && !crate::fsio::process_alive(pid)
            {
                std::fs::remove_file(&p).map_err(|e| io_err(&p, e))?;
            }
        }
        Ok(())
    }
    walk(folder, 2)
}

fn take_lock(folder: &Path, lock: &Path) -> Result<(), OutDirError> {
    for _ in 0..3 {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(lock)
        {
            Ok(mut f) => {
                f.write_all(std::process::id().to_string().as_bytes())
                    .map_err(|e| io_err(lock, e))?;
                return Ok(());
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let text = std::fs::read_to_string(lock).unwrap_or_default();
                match text.trim().parse::<u32>() {
                    Ok(pid) if crate::fsio::process_alive(pid) => {
                        return Err(OutDirError::Locked {
                            folder: folder.display().to_string(),
                            pid,
                            lock: lock.display().to_string(),
                        });
                    }
                    // A dead holder, or a lock being written this instant (empty): a dead
                    // holder's lock is removed; an empty one gets another look.
                    Ok(_) => {
                        let _ = std::fs::remove_file(lock);
                    }
                    Err(_) => std::thread::sleep(std::time::Duration::from_millis(20)),
                }
            }
            Err(e) => return Err(io_err(lock, e)),
        }
    }
    Err(OutDirError::Locked {
        folder: folder.display().to_string(),
        pid: 0,
        lock: lock.display().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("windtrain-outdir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn another_kind_or_scenario_is_refused_unless_overwrite() {
        let d = scratch("kind");
        let o = OutDir::open(&d, "run", "aaaa", false).unwrap();
        std::fs::write(d.join("gear.csv"), "x").unwrap();
        std::fs::write(d.join("wind.bts"), "x").unwrap();
        o.finish(&[d.join("gear.csv"), d.join("wind.bts")]).unwrap();
        // The same kind and scenario: fine (a repeated run, a resume).
        OutDir::open(&d, "run", "aaaa", false).unwrap();
        let e = OutDir::open(&d, "sweep", "aaaa", false).unwrap_err();
        let s = e.to_string();
        assert!(
            s.contains("holds a run") && s.contains("--overwrite"),
            "{s}"
        );
        let e = OutDir::open(&d, "run", "bbbb", false).unwrap_err();
        assert!(e.to_string().contains("scenario aaaa"), "{e}");
        assert!(!d.join(LOCK).exists(), "a refused open releases the lock");
        // Overwrite: the earlier run's wind.bts, not written again, is removed as stale.
        let o = OutDir::open(&d, "run", "bbbb", true).unwrap();
        std::fs::write(d.join("gear.csv"), "y").unwrap();
        let removed = o.finish(&["gear.csv"]).unwrap();
        assert_eq!(removed, vec![d.join("wind.bts")]);
        assert!(!d.join("wind.bts").exists() && d.join("gear.csv").exists());
        let m = read_manifest(&d).unwrap().unwrap();
        assert_eq!((m.kind.as_str(), m.complete), ("run", true));
        assert_eq!(m.files, vec!["gear.csv".to_string()]);
    }

    #[test]
    fn a_live_lock_refuses_and_a_dead_one_is_taken_over() {
        let d = scratch("lock");
        let held = OutDir::open(&d, "run", "aaaa", false).unwrap();
        let e = OutDir::open(&d, "run", "aaaa", false).unwrap_err();
        assert!(e.to_string().contains("another windtrain run"), "{e}");
        assert!(matches!(e, OutDirError::Locked { pid, .. } if pid == std::process::id()));
        drop(held);
        assert!(!d.join(LOCK).exists());
        // A lock left by a killed process (a pid that cannot exist) is stale.
        std::fs::write(d.join(LOCK), "4294967294").unwrap();
        OutDir::open(&d, "run", "aaaa", false).unwrap();
    }

    #[test]
    fn partial_files_of_dead_processes_are_removed_on_open() {
        let d = scratch("partials");
        std::fs::create_dir_all(d.join("cases")).unwrap();
        let dead = d.join("cases/.case-0001.json.partial-4294967294");
        let live = d.join(format!(".gear.csv.partial-{}", std::process::id()));
        let user = d.join("notes.partial-1.txt");
        for p in [&dead, &live, &user] {
            std::fs::write(p, "x").unwrap();
        }
        OutDir::open(&d, "sweep", "aaaa", false).unwrap();
        assert!(!dead.exists() && live.exists() && user.exists());
    }

    #[test]
    fn a_run_that_failed_before_finishing_claims_nothing() {
        let d = scratch("failed");
        drop(OutDir::open(&d, "run", "aaaa", false).unwrap());
        assert!(!d.join(MANIFEST).exists());
        OutDir::open(&d, "sweep", "bbbb", false).unwrap();
    }

    #[test]
    fn the_hash_is_stable_and_separates_scenarios() {
        let a = serde_json::json!({"seed": 5});
        assert_eq!(scenario_hash(&a), scenario_hash(&a.clone()));
        assert_ne!(
            scenario_hash(&a),
            scenario_hash(&serde_json::json!({"seed": 6}))
        );
        assert_eq!(scenario_hash(&serde_json::json!({})).len(), 16);
    }

    #[test]
    fn manifest_entries_outside_the_folder_are_never_removed() {
        assert!(is_plain_relative("cases/case-0001.json"));
        assert!(!is_plain_relative("../x"));
        assert!(!is_plain_relative("/etc/passwd"));
    }
}
