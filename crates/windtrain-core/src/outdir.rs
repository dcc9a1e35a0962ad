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
//!   no longer exists (a killed run) is taken over, by exactly one of any number of rivals: the
//!   takeover rewrites the lock file in place under an exclusive `flock` of it, after checking
//!   that it still names the dead process, and never removes a lock it did not write; the lock
//!   is removed on drop;
//! - refuses a manifest that lists a path outside the folder: absolute, with `..`, or through a
//!   symbolic link (any component, the file itself included), naming the entry
//!   ([`OutDirError::UnsafeEntry`]), so no deletion ever follows a link;
//! - removes the partial files (`.NAME.partial-PID`, see [`crate::fsio::partial_path`]) that a
//!   killed earlier run left in the folder or its sub-folders: the lock is held, so no live
//!   writer owns them;
//! - on [`OutDir::finish`], records the files written and removes the files an earlier run
//!   recorded that this run did not write again (stale results), so the folder never mixes runs.
//!   Until then the record keeps the superseded run's list (`superseded`), so a run killed after
//!   an overwrite began still leaves the list to the next run, which removes them.
//!
//! Files the manifest does not list (the user's own, or from before manifests existed) are never
//! removed. No new dependency: the lock is a file created with `create_new` (taken over under
//! `File::try_lock`), and liveness of the holder is read from `/proc` (on systems without `/proc`
//! a lock is assumed held; the message says which file to delete).

use std::io::{Read, Seek, Write};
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
    /// Files of an earlier run that this one replaces and that are removed when it finishes
    /// (unless written again): kept in the record while the run writes, so a killed overwrite
    /// leaves them to the next run. Empty (and absent from the file) once a run finished.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub superseded: Vec<String>,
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
    /// The manifest lists a path that leaves the folder (absolute, `..`, or through a link).
    #[error(
        "{manifest} lists {entry:?}, which {reason}; nothing was removed: delete the manifest (and check the folder) to reuse it"
    )]
    UnsafeEntry {
        /// The manifest file.
        manifest: String,
        /// The entry as listed.
        entry: String,
        /// Why it is refused.
        reason: String,
    },
    /// A single file would replace one that a recorded result in its folder lists.
    #[error(
        "{folder} holds a {found_kind} result of scenario {found_hash} and {file} is one of its files; this is a {what}: use another file name or --overwrite (overwrite=True in Python)"
    )]
    RecordedFile {
        /// The folder.
        folder: String,
        /// Kind found in the manifest.
        found_kind: String,
        /// Scenario hash found in the manifest.
        found_hash: String,
        /// The file's name.
        file: String,
        /// What is being written (`wind field`, `calibrated scenario`).
        what: String,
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
            OutDirError::Mismatch { .. }
            | OutDirError::Locked { .. }
            | OutDirError::UnsafeEntry { .. }
            | OutDirError::RecordedFile { .. } => crate::ErrorKind::Input,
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

/// Check that the single file `path` (a `.bts`, a rotor table, a calibrated scenario) may be
/// written, by the rule both front ends share: a writer of one file does not claim its folder,
/// but it refuses to write into a folder another live run holds locked
/// ([`OutDirError::Locked`]) and to replace a file that a result recorded in the folder lists
/// ([`OutDirError::RecordedFile`]) unless `overwrite`, which takes the file off that record (so
/// that result's next run does not remove it as stale). `what` names what is being written, for
/// the message. A missing or unreadable record claims nothing.
pub fn check_single_file(path: &Path, what: &str, overwrite: bool) -> Result<(), OutDirError> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let lock = folder.join(LOCK);
    if let Ok(text) = std::fs::read_to_string(&lock)
        && let Ok(pid) = text.trim().parse::<u32>()
        && crate::fsio::process_alive(pid)
    {
        return Err(OutDirError::Locked {
            folder: folder.display().to_string(),
            pid,
            lock: lock.display().to_string(),
        });
    }
    let record = folder.join(MANIFEST);
    let Some(mut m) = std::fs::read_to_string(&record)
        .ok()
        .and_then(|t| serde_json::from_str::<Manifest>(&t).ok())
    else {
        return Ok(());
    };
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Ok(());
    };
    if !m.files.contains(&name) {
        return Ok(());
    }
    if !overwrite {
        return Err(OutDirError::RecordedFile {
            folder: folder.display().to_string(),
            found_kind: m.kind,
            found_hash: m.scenario_hash,
            file: name,
            what: what.to_string(),
        });
    }
    m.files.retain(|f| f != &name);
    let text = serde_json::to_string_pretty(&m).map_err(|e| OutDirError::Io {
        path: record.display().to_string(),
        message: e.to_string(),
    })?;
    crate::fsio::write_atomic(&record, text.as_bytes()).map_err(|e| io_err(&record, e))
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
        let record = read_manifest(path).map_err(release)?;
        if let Some(m) = &record {
            check_entries(path, m).map_err(release)?;
        }
        // Files an interrupted overwrite had still to remove stay on the list, whatever comes.
        let mut superseded = record
            .as_ref()
            .map(|m| m.superseded.clone())
            .unwrap_or_default();
        // A record of a run that failed before it wrote anything claims nothing.
        let previous = record.filter(|m| m.complete || !m.files.is_empty());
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
        let same = previous
            .as_ref()
            .is_some_and(|p| p.kind == kind && p.scenario_hash == hash);
        let mut files = Vec::new();
        if let Some(prev) = &previous {
            if same {
                files = prev.files.clone();
            } else {
                for f in &prev.files {
                    if !superseded.contains(f) {
                        superseded.push(f.clone());
                    }
                }
            }
        }
        let manifest = Manifest {
            kind: kind.to_string(),
            scenario_hash: hash.to_string(),
            tool: format!("windtrain {}", env!("CARGO_PKG_VERSION")),
            files,
            complete: false,
            superseded,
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
            // Only paths inside the folder are recorded (the next open refuses any other).
            .filter(|f| is_plain_relative(f))
            .collect();
        let same = self.previous.as_ref().is_some_and(|p| {
            p.kind == self.manifest.kind && p.scenario_hash == self.manifest.scenario_hash
        });
        if same {
            for old in &self.manifest.files {
                if !rel.contains(old) && self.path.join(old).is_file() {
                    rel.push(old.clone());
                }
            }
        }
        let mut removed = Vec::new();
        for old in &self.manifest.superseded {
            if !rel.contains(old)
                && let Some(p) = removable(&self.path, old)
                && std::fs::remove_file(&p).is_ok()
            {
                removed.push(p);
            }
        }
        self.manifest.superseded.clear();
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
        if !self.finished && self.previous.is_none() && self.manifest.superseded.is_empty() {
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

/// The first component of `entry` under `folder` that is a symbolic link, if any (a component
/// that does not exist ends the walk: nothing below it can be followed).
fn link_in(folder: &Path, entry: &str) -> Option<PathBuf> {
    let mut p = folder.to_path_buf();
    for c in Path::new(entry).components() {
        p.push(c);
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => return Some(p),
            Ok(_) => {}
            Err(_) => return None,
        }
    }
    None
}

/// Refuse a manifest with an entry that leaves the folder: not a plain relative path, or through
/// a symbolic link.
fn check_entries(folder: &Path, m: &Manifest) -> Result<(), OutDirError> {
    for entry in m.files.iter().chain(&m.superseded) {
        let reason = if !is_plain_relative(entry) {
            "is not a plain path inside the folder (absolute, empty or with `..`)".to_string()
        } else if let Some(link) = link_in(folder, entry) {
            format!("passes through the symbolic link {}", link.display())
        } else {
            continue;
        };
        return Err(OutDirError::UnsafeEntry {
            manifest: folder.join(MANIFEST).display().to_string(),
            entry: entry.clone(),
            reason,
        });
    }
    Ok(())
}

/// The file `entry` names under `folder` if it may be removed: a plain relative path, no link on
/// the way, a regular file, and (checked again at removal time, after resolving every link) its
/// parent inside the folder.
fn removable(folder: &Path, entry: &str) -> Option<PathBuf> {
    if !is_plain_relative(entry) || link_in(folder, entry).is_some() {
        return None;
    }
    let p = folder.join(entry);
    let meta = std::fs::symlink_metadata(&p).ok()?;
    let root = std::fs::canonicalize(folder).ok()?;
    let parent = std::fs::canonicalize(p.parent()?).ok()?;
    (meta.is_file() && parent.starts_with(&root)).then_some(p)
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

/// How many times [`take_lock`] looks at a lock being written or taken over before giving up.
const LOCK_ATTEMPTS: u32 = 200;

fn take_lock(folder: &Path, lock: &Path) -> Result<(), OutDirError> {
    let locked = |pid| OutDirError::Locked {
        folder: folder.display().to_string(),
        pid,
        lock: lock.display().to_string(),
    };
    for _ in 0..LOCK_ATTEMPTS {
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
                    Ok(pid) if crate::fsio::process_alive(pid) => return Err(locked(pid)),
                    Ok(dead) if take_over(lock, dead).map_err(|e| io_err(lock, e))? => {
                        return Ok(());
                    }
                    // A lock being written or taken over this instant: another look soon.
                    _ => std::thread::sleep(std::time::Duration::from_millis(10)),
                }
            }
            Err(e) => return Err(io_err(lock, e)),
        }
    }
    Err(locked(0))
}

/// Take over the lock of the dead process `dead`: under an exclusive `flock` of the lock file,
/// check that its path still names the file opened and that it still holds `dead`, then write
/// this process's id into it in place. Every rival does the same under the same `flock`, so only
/// the first sees `dead`; nothing is removed, so no rival's fresh lock can be lost. False when
/// the lock changed meanwhile (the caller looks again).
fn take_over(lock: &Path, dead: u32) -> std::io::Result<bool> {
    let Ok(mut f) = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(lock)
    else {
        return Ok(false);
    };
    if f.try_lock().is_err() || !same_file(&f, lock) {
        return Ok(false);
    }
    let mut text = String::new();
    if f.read_to_string(&mut text).is_err() || text.trim().parse::<u32>().ok() != Some(dead) {
        return Ok(false);
    }
    f.set_len(0)?;
    f.rewind()?;
    f.write_all(std::process::id().to_string().as_bytes())?;
    f.sync_all()?;
    Ok(true)
}

/// Whether the open file `f` is the file `path` names now (not one removed meanwhile).
fn same_file(f: &std::fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (f.metadata(), std::fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (f, path);
        std::fs::metadata(path).is_ok()
    }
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

    /// Issue 24 item 2: the single-file rule both front ends call. A file a recorded result
    /// lists is refused (naming folder, kind and file) unless overwrite, which takes it off the
    /// record so that result's next finish does not remove it; other names, a folder without a
    /// record and an unreadable record pass; a live lock refuses, a dead one does not.
    #[test]
    fn a_single_file_keeps_out_of_a_recorded_result() {
        let d = scratch("single");
        let o = OutDir::open(&d, "run", "aaaa", false).unwrap();
        std::fs::write(d.join("wind.bts"), "x").unwrap();
        o.finish(&["wind.bts"]).unwrap();
        let e = check_single_file(&d.join("wind.bts"), "wind field", false).unwrap_err();
        let s = e.to_string();
        assert!(
            matches!(e, OutDirError::RecordedFile { .. })
                && s.contains("holds a run result of scenario aaaa")
                && s.contains("wind.bts is one of its files")
                && s.contains("this is a wind field"),
            "{s}"
        );
        assert_eq!(crate::HasKind::kind(&e), crate::ErrorKind::Input);
        check_single_file(&d.join("other.bts"), "wind field", false).unwrap();
        check_single_file(&d.join("wind.bts"), "wind field", true).unwrap();
        let m = read_manifest(&d).unwrap().unwrap();
        assert!(m.files.is_empty(), "{m:?}");
        check_single_file(&d.join("wind.bts"), "wind field", false).unwrap();
        std::fs::write(d.join(LOCK), std::process::id().to_string()).unwrap();
        let e = check_single_file(&d.join("x.npz"), "wind field", false).unwrap_err();
        assert!(matches!(e, OutDirError::Locked { .. }), "{e}");
        std::fs::write(d.join(LOCK), "4294967294").unwrap();
        check_single_file(&d.join("x.npz"), "wind field", false).unwrap();
        std::fs::write(d.join(MANIFEST), "not json").unwrap();
        check_single_file(&d.join("wind.bts"), "wind field", false).unwrap();
        std::fs::remove_dir_all(&d).ok();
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
        // A file outside passed to finish is not recorded, so the folder stays openable.
        let d = scratch("outside");
        let o = OutDir::open(&d, "run", "aaaa", false).unwrap();
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("a.csv"), "x").unwrap();
        o.finish(&[d.join("a.csv"), PathBuf::from("/tmp/elsewhere.csv")])
            .unwrap();
        let m = read_manifest(&d).unwrap().unwrap();
        assert_eq!(m.files, vec!["a.csv".to_string()]);
        OutDir::open(&d, "run", "aaaa", false).unwrap();
        assert!(!is_plain_relative("../x"));
        assert!(!is_plain_relative("/etc/passwd"));
    }

    /// Defect 4 of the reliability review: a crafted manifest listed `sub/thesis.tex` with `sub`
    /// a link to a folder outside, and `--overwrite` deleted the target.
    #[cfg(unix)]
    #[test]
    fn a_manifest_entry_through_a_link_is_refused_and_never_removed() {
        let d = scratch("link");
        let outside = scratch("link-outside");
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(outside.join("thesis.tex"), "years of work").unwrap();
        std::os::unix::fs::symlink(&outside, d.join("sub")).unwrap();
        std::os::unix::fs::symlink(outside.join("thesis.tex"), d.join("leaf.tex")).unwrap();
        for entry in ["sub/thesis.tex", "leaf.tex", "../x", "/etc/passwd"] {
            let m = format!(
                r#"{{"kind":"aero","scenario_hash":"0","tool":"t","files":["{entry}"],"complete":true}}"#
            );
            std::fs::write(d.join(MANIFEST), m).unwrap();
            let e = OutDir::open(&d, "run", "aaaa", true).unwrap_err();
            assert!(matches!(e, OutDirError::UnsafeEntry { .. }), "{e}");
            assert!(e.to_string().contains(entry), "{e}");
            assert!(!d.join(LOCK).exists(), "a refused open releases the lock");
        }
        assert!(outside.join("thesis.tex").exists());
        // The removal itself checks again (a link put in after the open).
        assert!(removable(&d, "sub/thesis.tex").is_none());
        assert!(removable(&d, "leaf.tex").is_none());
        std::fs::write(d.join("plain.csv"), "x").unwrap();
        assert_eq!(removable(&d, "plain.csv"), Some(d.join("plain.csv")));
    }

    /// Defect 14: an `--overwrite` killed before it finished recorded `files: []`, so the next
    /// run forgot the earlier run's files and left them for ever.
    #[test]
    fn a_killed_overwrite_leaves_the_stale_list_to_the_next_run() {
        let d = scratch("killed");
        let o = OutDir::open(&d, "run", "seed5", false).unwrap();
        std::fs::write(d.join("wind.bts"), "5").unwrap();
        std::fs::write(d.join("gear.csv"), "5").unwrap();
        o.finish(&["wind.bts", "gear.csv"]).unwrap();
        // The overwrite starts, writes gear.csv, and is killed: no drop, its lock left behind
        // holding a pid that no longer exists.
        let o = OutDir::open(&d, "run", "seed6", true).unwrap();
        std::fs::write(d.join("gear.csv"), "6").unwrap();
        std::mem::forget(o);
        std::fs::write(d.join(LOCK), "4294967294").unwrap();
        let m = read_manifest(&d).unwrap().unwrap();
        assert!(!m.complete && m.superseded.contains(&"wind.bts".to_string()));
        // The rerun, without --overwrite, removes what the seed-5 run left.
        let o = OutDir::open(&d, "run", "seed6", false).unwrap();
        let removed = o.finish(&["gear.csv"]).unwrap();
        assert_eq!(removed, vec![d.join("wind.bts")]);
        let m = read_manifest(&d).unwrap().unwrap();
        assert!(m.complete && m.superseded.is_empty());
        assert_eq!(m.files, vec!["gear.csv".to_string()]);
        let text = std::fs::read_to_string(d.join(MANIFEST)).unwrap();
        assert!(!text.contains("superseded"), "{text}");
    }

    /// Defect 16: eight runs at once on a dead process's lock, two of them proceeded. Eight
    /// threads race (the lock check sees this process alive, so a thread holding the lock
    /// refuses the others exactly as another process would), 40 rounds.
    #[test]
    fn exactly_one_of_eight_rivals_takes_over_a_stale_lock() {
        let d = scratch("race");
        std::fs::create_dir_all(&d).unwrap();
        for round in 0..40 {
            std::fs::write(d.join(LOCK), "4294967294").unwrap();
            let barrier = std::sync::Barrier::new(8);
            let results: Vec<Result<OutDir, OutDirError>> = std::thread::scope(|s| {
                let hs: Vec<_> = (0..8)
                    .map(|_| {
                        s.spawn(|| {
                            barrier.wait();
                            OutDir::open(&d, "run", "aaaa", false)
                        })
                    })
                    .collect();
                hs.into_iter().map(|h| h.join().unwrap()).collect()
            });
            let won = results.iter().filter(|r| r.is_ok()).count();
            assert_eq!(won, 1, "round {round}: {won} winners");
            for r in &results {
                if let Err(e) = r {
                    assert!(matches!(e, OutDirError::Locked { .. }), "{e}");
                }
            }
            drop(results);
            assert!(!d.join(LOCK).exists());
        }
    }
}
