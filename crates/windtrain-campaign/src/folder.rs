//! Who may write into a campaign folder, and under which names.
//!
//! - **Case ids** are names, not paths: `b{bin}-y{yaw}-s{seed}` with each index written with at
//!   least two digits (`b03-y00-s05`). A case file or a manifest whose `case.id` is anything
//!   else (`../../x`, an absolute path, an empty string) is refused naming the file and the
//!   field, before any path is built from it; every function that joins an id into a path
//!   ([`crate::run::result_path`], [`crate::run::error_path`], [`crate::plan::plan_path`], the
//!   timing and claim paths) checks it again.
//! - **The folder lock.** `windtrain campaign`, `plan` and `collect` (and their Python
//!   functions) hold the output folder's lock ([`windtrain_core::OutDir`], kind `campaign`) for
//!   as long as they write, so a second campaign, a concurrent `--overwrite` or a `collect` into
//!   a running campaign is refused naming the process that holds it.
//! - **Case claims.** `run-case` workers (a SLURM array writing into one folder) share the folder,
//!   so each takes a claim on its case instead: `cases/<id>.claim`, created exclusively
//!   (`create_new`) and holding the process id, while the folder lock is held for the instant of
//!   the claim (and a claim left by a process that no longer exists is taken over under that
//!   lock, so exactly one of any number of rivals gets it). A claim of a live process refuses
//!   another worker of the same case, and refuses a campaign or `--overwrite` that would compute
//!   or delete the case; it is removed when the case's result (or failure record) is written.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use windtrain_core::{OutDir, OutDirError};
use windtrain_study::StudyError;

/// The output-folder kind a campaign records in `.windtrain-output.json`.
pub const FOLDER_KIND: &str = "campaign";

/// How long a `run-case` waits for the folder lock held by a rival claiming its own case, s.
const CLAIM_LOCK_WAIT_S: f64 = 20.0;

/// The id of case (`bin`, `yaw`, `seed`) (0-based indices).
pub fn case_id(bin: usize, yaw: usize, seed: usize) -> String {
    format!("b{bin:02}-y{yaw:02}-s{seed:02}")
}

/// Whether `id` is a case id: `b`, `-y`, `-s` each followed by two or more ASCII digits.
pub fn is_case_id(id: &str) -> bool {
    let digits = |s: &str| s.len() >= 2 && s.len() <= 9 && s.bytes().all(|b| b.is_ascii_digit());
    let Some(rest) = id.strip_prefix('b') else {
        return false;
    };
    let mut parts = rest.split('-');
    let (Some(b), Some(y), Some(s), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return false;
    };
    digits(b) && y.strip_prefix('y').is_some_and(digits) && s.strip_prefix('s').is_some_and(digits)
}

/// Refuse an id that is not a case id, naming `source` (the file it came from) and `field`.
pub fn check_case_id(id: &str, source: &str, field: &str) -> Result<(), StudyError> {
    if is_case_id(id) {
        return Ok(());
    }
    Err(StudyError::Config(windtrain_core::ConfigError::Parse {
        source_name: source.to_string(),
        message: format!(
            "{field} = {id:?} is not a case id (b{{bin}}-y{{yaw}}-s{{seed}}, e.g. \"b03-y00-s05\"): a case id names files in the campaign folder and may not be a path"
        ),
    }))
}

/// `dir/sub/<id><suffix>` for a checked case id.
pub(crate) fn id_path(
    dir: &Path,
    sub: &str,
    id: &str,
    suffix: &str,
) -> Result<PathBuf, StudyError> {
    check_case_id(id, &dir.display().to_string(), "case.id")?;
    Ok(dir.join(sub).join(format!("{id}{suffix}")))
}

/// An output-folder error as the study error a campaign reports: a folder that is locked or holds
/// another result is input (exit 2, the message names the folder and the holder), an unreadable
/// one stays I/O.
pub fn outdir_error(e: OutDirError) -> StudyError {
    match e {
        OutDirError::Io { path, message } => StudyError::Io { path, message },
        other => StudyError::Data(other.to_string()),
    }
}

/// Open `dir` for the campaign `hash` under the folder lock (module doc).
pub fn lock_folder(dir: &Path, hash: &str, overwrite: bool) -> Result<OutDir, StudyError> {
    OutDir::open(dir, FOLDER_KIND, hash, overwrite).map_err(|e| lock_folder_error(dir, e))
}

/// [`outdir_error`], with another campaign's record refused as the campaign refuses it (naming
/// the manifest).
fn lock_folder_error(dir: &Path, e: OutDirError) -> StudyError {
    match e {
        OutDirError::Mismatch { found_kind, .. } if found_kind == FOLDER_KIND => {
            StudyError::Resume {
                path: crate::run::manifest_path(dir).display().to_string(),
                message: "the folder holds a different campaign (its hash differs); use another --out folder or --overwrite to replace it".into(),
            }
        }
        e => outdir_error(e),
    }
}

/// Path of the claim of case `id` under `dir`.
pub fn claim_path(dir: &Path, id: &str) -> Result<PathBuf, StudyError> {
    id_path(dir, "cases", id, ".claim")
}

/// The process id a claim file holds (None: unreadable, e.g. being written).
fn claim_pid(path: &Path) -> Option<u32> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

/// The claims of live processes other than this one under `dir/cases/`: (file, pid).
pub fn live_claims(dir: &Path) -> Vec<(PathBuf, u32)> {
    let Ok(entries) = std::fs::read_dir(dir.join("cases")) else {
        return Vec::new();
    };
    let mut out: Vec<(PathBuf, u32)> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "claim"))
        .filter_map(|p| claim_pid(&p).map(|pid| (p, pid)))
        .filter(|(_, pid)| *pid != std::process::id() && windtrain_core::fsio::process_alive(*pid))
        .collect();
    out.sort();
    out
}

/// Refuse to go on while `run-case` workers of other processes hold claims in `dir` (what a
/// campaign or an `--overwrite` would compute again or delete under them).
pub fn refuse_live_claims(dir: &Path, what: &str) -> Result<(), StudyError> {
    let live = live_claims(dir);
    let Some((p, pid)) = live.first() else {
        return Ok(());
    };
    Err(StudyError::Resume {
        path: dir.display().to_string(),
        message: format!(
            "{} case(s) are being computed by `run-case` workers (e.g. process {pid}, {}); {what} would compute them twice or delete them under their workers: wait for them, or stop them first",
            live.len(),
            p.display()
        ),
    })
}

/// A case claimed by this process: removed on drop (after its result or failure is written, or
/// when the run stops).
#[derive(Debug)]
pub struct Claim {
    path: PathBuf,
}

impl Drop for Claim {
    fn drop(&mut self) {
        // Remove only our own claim (never one a rival took over after we were presumed dead).
        if claim_pid(&self.path) == Some(std::process::id()) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Claim case `id` of campaign `hash` in `dir` for this process (module doc): under the folder
/// lock (waited for up to `CLAIM_LOCK_WAIT_S` while rivals claim theirs), an exclusive
/// `cases/<id>.claim`; a live rival's claim is an error naming it, a dead one's is taken over.
pub fn claim_case(dir: &Path, hash: &str, id: &str) -> Result<Claim, StudyError> {
    let path = claim_path(dir, id)?;
    let t0 = Instant::now();
    let lock = loop {
        match OutDir::open(dir, FOLDER_KIND, hash, false) {
            Ok(l) => break l,
            Err(OutDirError::Locked { .. }) if t0.elapsed().as_secs_f64() < CLAIM_LOCK_WAIT_S => {
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(e) => return Err(lock_folder_error(dir, e)),
        }
    };
    let parent = dir.join("cases");
    std::fs::create_dir_all(&parent).map_err(|e| StudyError::io(&parent, e))?;
    let me = std::process::id();
    let busy = |pid: u32| StudyError::Resume {
        path: path.display().to_string(),
        message: format!(
            "case {id} is being computed by process {pid} (its claim file); wait for it, or delete the claim if that process is not a windtrain run"
        ),
    };
    let taken = match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
    {
        Ok(mut f) => f
            .write_all(me.to_string().as_bytes())
            .map_err(|e| StudyError::io(&path, e)),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match claim_pid(&path) {
            // This process or another live one computes it (a thread of this process counts).
            Some(pid) if windtrain_core::fsio::process_alive(pid) => Err(busy(pid)),
            // A dead holder (or an unreadable claim: its writer died mid-write): take it over,
            // atomically (a whole new claim renamed over it) and under the folder lock.
            _ => windtrain_core::fsio::write_atomic(&path, me.to_string().as_bytes())
                .map_err(|e| StudyError::io(&path, e)),
        },
        Err(e) => Err(StudyError::io(&path, e)),
    };
    let claim = taken.map(|()| Claim { path });
    lock.finish_written().map_err(outdir_error)?;
    claim
}

/// Path of the wall-time record of case `id` under `dir`.
pub(crate) fn timing_path(dir: &Path, id: &str) -> Result<PathBuf, StudyError> {
    id_path(dir, "timing", id, ".json")
}
