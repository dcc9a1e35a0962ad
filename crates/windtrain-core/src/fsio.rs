//! Whole files only: every writer puts its bytes in a temporary file beside the target and renames
//! it over the final name once everything is written and flushed, so a full disk, an I/O error or
//! a killed process leaves either the old file, the complete new one, or a temporary file whose
//! name says it is partial (`.name.partial-PID`), never a truncated file under the final name. A
//! failed write removes its temporary file, and a write removes the temporary files of the same
//! target that a killed process left (its PID no longer exists), so a resumed run does not keep
//! them.
//!
//! Reading goes through one door too: [`read_bytes`] and [`read_text`] refuse anything that is not
//! a regular file (a FIFO would block `open` until a writer comes, a character device such as
//! `/dev/zero` never ends, a folder is not a file) before opening it, and stop at a size bound;
//! [`decode_text`] reads UTF-8 and falls back to Latin-1 for files written by Windows tools
//! (OpenFAST decks, `DISCON.IN`, FAST v6 text outputs carry such bytes in comments and units);
//! [`read_utf8`] is for TOML and JSON, whose formats are UTF-8 only.

use std::fs::File;
use std::io::{self, Read, Write};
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

/// Largest text input read whole, bytes (1 GiB: a deck, a configuration or a text OpenFAST
/// output is far smaller; a larger file is refused instead of exhausting memory).
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// What kind of non-regular file `meta` describes, for a message (`a FIFO`, `a folder`, ...).
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The error for a path that is not a regular file: `is a FIFO (named pipe), not a regular file`.
fn not_regular(meta: &std::fs::Metadata) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("is {}, not a regular file", kind_of(meta)),
    )
}

/// Open `path` for reading only if it is a regular file (links followed): a FIFO, a device, a
/// socket or a folder is refused before `open`, which on a FIFO would wait for a writer forever.
/// The opened file is checked again, so a path swapped for a FIFO in between is refused too.
pub fn open_regular(path: &Path) -> io::Result<File> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let file = File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    Ok(file)
}

/// All bytes of the regular file `path`, refused beyond `max_bytes` (see [`open_regular`]).
pub fn read_bytes(path: &Path, max_bytes: u64) -> io::Result<Vec<u8>> {
    let file = open_regular(path)?;
    let len = file.metadata()?.len();
    if len > max_bytes {
        return Err(too_large(len, max_bytes));
    }
    let mut bytes = Vec::new();
    bytes.try_reserve_exact(len as usize).map_err(|_| {
        io::Error::new(
            io::ErrorKind::OutOfMemory,
            format!("{len} bytes do not fit in memory"),
        )
    })?;
    // The length can grow while reading (a file being written): stop one byte past the bound.
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64, max_bytes));
    }
    Ok(bytes)
}

fn too_large(len: u64, max_bytes: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("is {len} bytes, more than the {max_bytes} bytes an input may have"),
    )
}

/// Text of bytes: UTF-8 (a leading byte-order mark kept for the parsers that skip it), or, when
/// the bytes are not valid UTF-8, Latin-1 (ISO 8859-1: every byte is the code point of its value,
/// so `0xB7` is `·` and `0xB0` is `°`). Latin-1 is what Windows editors and FAST v6 wrote into
/// comments and units; it cannot fail, and ASCII text reads the same either way.
pub fn decode_text(bytes: Vec<u8>) -> String {
    match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => e.into_bytes().iter().map(|&b| char::from(b)).collect(),
    }
}

/// The text of the regular file `path` ([`read_bytes`] within [`MAX_TEXT_BYTES`], then
/// [`decode_text`]).
pub fn read_text(path: &Path) -> io::Result<String> {
    read_bytes(path, MAX_TEXT_BYTES).map(decode_text)
}

/// The text of the regular file `path` as strict UTF-8 (TOML and JSON files, whose formats
/// require it): invalid bytes are an error naming their offset, not a Latin-1 fallback.
pub fn read_utf8(path: &Path) -> io::Result<String> {
    String::from_utf8(read_bytes(path, MAX_TEXT_BYTES)?).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "is not UTF-8 text (invalid byte at offset {}); TOML and JSON files must be UTF-8",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A FIFO, a folder and a character device are refused at once, naming the kind (a FIFO
    /// blocked every reader forever: reliability review, defect 11). The read runs on a thread
    /// so a regression fails the test by timeout instead of hanging it.
    #[cfg(unix)]
    #[test]
    fn a_fifo_a_folder_and_a_device_are_refused_without_blocking() {
        let d = scratch("read-fifo");
        let fifo = d.join("in.bts");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(matches!(made, Ok(s) if s.success()), "mkfifo failed");
        let (tx, rx) = std::sync::mpsc::channel();
        let f2 = fifo.clone();
        std::thread::spawn(move || {
            let _ = tx.send(read_text(&f2).map_err(|e| e.to_string()));
        });
        let got = rx
            .recv_timeout(std::time::Duration::from_secs(10))
            .expect("reading a FIFO blocked");
        let e = got.unwrap_err();
        assert!(
            e.contains("FIFO") && e.contains("not a regular file"),
            "{e}"
        );
        let e = read_text(&d).unwrap_err().to_string();
        assert!(e.contains("a folder"), "{e}");
        let e = read_bytes(Path::new("/dev/zero"), 10)
            .unwrap_err()
            .to_string();
        assert!(e.contains("character device"), "{e}");
        let _ = std::fs::remove_file(&fifo);
    }

    #[test]
    fn a_file_beyond_the_bound_is_refused_and_one_within_it_read() {
        let d = scratch("bound");
        let p = d.join("big.txt");
        std::fs::write(&p, b"0123456789").unwrap();
        assert_eq!(read_bytes(&p, 10).unwrap(), b"0123456789");
        let e = read_bytes(&p, 9).unwrap_err().to_string();
        assert!(e.contains("10 bytes") && e.contains("9 bytes"), "{e}");
        assert!(read_bytes(&d.join("missing"), 10).is_err());
    }

    /// The reliability review's byte strings (defect 19): a CP1252 `°` (0xB0) in a DISCON
    /// comment, `é` (0xE9) in an ElastoDyn comment, and FAST v6's unit `(kN·m)` with 0xB7.
    #[test]
    fn latin1_bytes_decode_to_their_code_points_and_utf8_is_kept() {
        assert_eq!(decode_text(b"! 12 \xb0C\n".to_vec()), "! 12 °C\n");
        assert_eq!(
            decode_text(b"12.1 RotSpeed - Initial or fixed rotor speed \xe9".to_vec()),
            "12.1 RotSpeed - Initial or fixed rotor speed é"
        );
        assert_eq!(decode_text(b"(kN\xb7m)".to_vec()), "(kN·m)");
        assert_eq!(decode_text("(kN·m) °".as_bytes().to_vec()), "(kN·m) °");
        assert_eq!(decode_text(b"plain".to_vec()), "plain");
        let d = scratch("latin1");
        let p = d.join("DISCON.IN");
        std::fs::write(&p, b"2 ! VS_ControlMode \xb0\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "2 ! VS_ControlMode °\n");
        let e = read_utf8(&p).unwrap_err().to_string();
        assert!(e.contains("UTF-8") && e.contains("offset 19"), "{e}");
    }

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
