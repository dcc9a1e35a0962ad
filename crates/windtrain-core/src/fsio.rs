//! Whole files only: every writer puts its bytes in a temporary file beside the target and renames
//! it over the final name once everything is written and flushed, so a full disk, an I/O error or
//! a killed process leaves either the old file, the complete new one, or a temporary file whose
//! name says it is partial (`.name.partial-PID`), never a truncated file under the final name. A
//! failed write removes its temporary file, and a write removes the temporary files of the same
//! target that a killed process left (its PID no longer exists), so a resumed run does not keep
//! them.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written: `.NAME.partial-PID` in the same folder
/// (same file system, so the rename is atomic).
pub fn partial_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Whether process `pid` exists (Linux: `/proc/PID`; elsewhere assumed alive, so nothing of
/// another process is ever removed there).
pub fn process_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return true;
    }
    proc.join(pid.to_string()).exists()
}

/// The soft address-space limit of this process in bytes (`ulimit -v`, Linux: "Max address
/// space" of `/proc/self/limits`); `None` when unlimited or unknown.
pub fn address_space_limit_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    let soft = line
        .trim_start_matches("Max address space")
        .split_whitespace()
        .next()?;
    soft.parse::<f64>().ok()
}

/// The process id in a partial file name `.NAME.partial-PID`, if `file_name` is one.
pub fn partial_pid(file_name: &str) -> Option<u32> {
    file_name
        .strip_prefix('.')
        .and_then(|n| n.rsplit_once(".partial-"))
        .and_then(|(_, pid)| pid.parse::<u32>().ok())
}

/// Remove the partial files of `path` (`.NAME.partial-PID`) whose process no longer exists.
fn remove_dead_partials_of(path: &Path) {
    let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
        return;
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let prefix = format!(".{}.partial-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if n.starts_with(&prefix)
            && let Some(pid) = partial_pid(&n)
            && pid != std::process::id()
            && !process_alive(pid)
        {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Write `path` whole: `fill` writes into a buffered temporary file, which is flushed, synced and
/// renamed to `path` on success and removed on any error. A target that exists and is not a
/// regular file (a device such as `/dev/null` or `/dev/full`, a FIFO, a link to one) is written
/// directly: renaming over it would replace the device with a regular file.
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
        && !meta.is_dir()
    {
        let mut w = io::BufWriter::new(std::fs::OpenOptions::new().write(true).open(path)?);
        fill(&mut w)?;
        return w.flush();
    }
    let tmp = partial_path(path);
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut w = io::BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    } else {
        remove_dead_partials_of(path);
    }
    result
}

/// Write `bytes` to `path` whole (see [`write_with`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_with(path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A FIFO stays a FIFO and gets the bytes (renaming over it would replace it with a regular
    /// file; the reliability probes found `--out /dev/full` replacing the device).
    #[cfg(unix)]
    #[test]
    fn a_special_file_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let d = scratch("fifo");
        let fifo = d.join("pipe");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !matches!(made, Ok(s) if s.success()) {
            return; // no mkfifo on this system
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(&fifo).unwrap())
        };
        write_atomic(&fifo, b"abc").unwrap();
        assert_eq!(reader.join().unwrap(), b"abc");
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        let _ = std::fs::remove_file(&fifo);
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("windtrain-fsio-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_write_removes_the_partial_files_a_dead_process_left_for_it() {
        let d = scratch("stale");
        let p = d.join("report.html");
        let dead = d.join(".report.html.partial-4294967294");
        let other = d.join(".other.csv.partial-4294967294");
        std::fs::write(&dead, "cut").unwrap();
        std::fs::write(&other, "cut").unwrap();
        write_atomic(&p, b"whole").unwrap();
        assert!(
            !dead.exists(),
            "the dead writer's partial file of this target is removed"
        );
        assert!(
            other.exists(),
            "another target's partial file is left to its own writer"
        );
        assert_eq!(partial_pid(".a.partial-12"), Some(12));
        assert_eq!(partial_pid("a.partial-x"), None);
    }

    #[test]
    fn a_written_file_is_whole_and_no_partial_file_remains() {
        let d = scratch("ok");
        let p = d.join("a.bin");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
        assert!(!partial_path(&p).exists());
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_removes_the_partial_one() {
        let d = scratch("fail");
        let p = d.join("a.bin");
        std::fs::write(&p, b"old").unwrap();
        let e = write_with(&p, |w| {
            w.write_all(b"half of the new")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "disk full");
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert!(!partial_path(&p).exists());
    }

    /// The limit is read from the same file `ulimit -v` sets; this test process has none unless
    /// its shell set one, so both answers are checked for plausibility only.
    #[test]
    fn the_address_space_limit_is_read_or_absent() {
        if let Some(b) = address_space_limit_bytes() {
            assert!(b >= 1048576.0, "{b}");
        }
    }

    #[test]
    fn a_folder_that_does_not_exist_is_an_error() {
        let p = scratch("nofolder").join("missing").join("a.bin");
        assert!(write_atomic(&p, b"x").is_err());
    }
}
