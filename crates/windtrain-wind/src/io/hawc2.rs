//! HAWC2 turbulence boxes: `u.bin`, `v.bin`, `w.bin`, raw little-endian f32 without header,
//! shape (nt, ny, nz) with z fastest, plus a `windtrain.hawc` text block with the box dimensions.
//!
//! Conventions as TurbSim's HAWC2 output: u is written as u_total - U_hub (turbulence plus shear
//! deviation), y is written in reverse order (HAWC2's lateral axis points the other way), the time
//! axis becomes the box's x axis with dx = U_hub dt. No variance rescaling is applied.
//!
//! The three components are one set: a box must never hold `u.bin` of one field and `v.bin` of
//! another. A write therefore stages all three under partial names (`.u.bin.partial-PID`, each
//! synced: the long part), then removes the record `windtrain.hawc`, renames the three into place
//! and writes the record last, naming the seed and the FNV-1a hash of each file. A process killed
//! while staging leaves the old box and its record untouched (the next write replaces the stale
//! partial files); one killed between the first and the last rename (three rename calls) leaves no
//! record. [`hawc2_complete_seed`] answers which seed a folder holds completely, if any.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::WindError;
use crate::field::WindField;

/// The component files of a box, in component order u, v, w.
const COMPONENTS: [&str; 3] = ["u.bin", "v.bin", "w.bin"];

/// The record file: box dimensions for HAWC2's `mann` block and the completeness line.
const RECORD: &str = "windtrain.hawc";

/// Opening of the record's completeness line.
const COMPLETE_TAG: &str = "; complete set: seed ";

/// Steps of a write after which a test can stop it as a kill would (no clean-up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step {
    /// Component `c` is staged under its partial name.
    Staged(usize),
    /// Component `c` is renamed into place (the record was removed before the first rename).
    Renamed(usize),
}

/// Write `field` as a HAWC2 box into folder `dir` (created if needed), the three components as
/// one set (module docs).
pub fn write_hawc2(field: &WindField, dir: &Path) -> Result<(), WindError> {
    write_hawc2_until(field, dir, None)
}

/// FNV-1a (64 bit) of `bytes`: the per-file hash of the record.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// The bytes of component `c`: (nt, ny reversed, nz) little-endian f32, u less U_hub.
fn component_bytes(field: &WindField, data: &[f32], nt: usize, c: usize) -> Vec<u8> {
    let g = field.grid();
    let (ny, nz) = (g.ny(), g.nz());
    let n = ny * nz;
    let u_hub = field.config().mean_speed_m_s as f32;
    let mut bytes = Vec::with_capacity(4 * nt * n);
    for t in 0..nt {
        for iy in (0..ny).rev() {
            for iz in 0..nz {
                let mut v = data[(c * nt + t) * n + iy * nz + iz];
                if c == 0 {
                    v -= u_hub;
                }
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    bytes
}

/// Write `bytes` to the partial name of `path` and sync it (no rename).
fn stage(path: &Path, bytes: &[u8]) -> Result<PathBuf, WindError> {
    let tmp = windtrain_core::fsio::partial_path(path);
    let r = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    r.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        WindError::io(path, e)
    })?;
    Ok(tmp)
}

/// Remove the partial files of the box's components that a killed process left.
fn remove_dead_partials(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = COMPONENTS
            .iter()
            .any(|c| name.starts_with(&format!(".{c}.partial-")));
        if ours
            && let Some(pid) = windtrain_core::fsio::partial_pid(&name)
            && pid != std::process::id()
            && !windtrain_core::fsio::process_alive(pid)
        {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// [`write_hawc2`], returning early after step `stop` as a killed process would (tests).
pub(crate) fn write_hawc2_until(
    field: &WindField,
    dir: &Path,
    stop: Option<Step>,
) -> Result<(), WindError> {
    std::fs::create_dir_all(dir).map_err(|e| WindError::io(dir, e))?;
    let (data, nt) = field.node_totals(false);
    let mut staged = Vec::with_capacity(3);
    let mut hashes = [0u64; 3];
    for (c, name) in COMPONENTS.iter().enumerate() {
        let bytes = component_bytes(field, &data, nt, c);
        hashes[c] = fnv1a(&bytes);
        let p = dir.join(name);
        match stage(&p, &bytes) {
            Ok(tmp) => staged.push((tmp, p)),
            Err(e) => {
                for (tmp, _) in &staged {
                    let _ = std::fs::remove_file(tmp);
                }
                return Err(e);
            }
        }
        if stop == Some(Step::Staged(c)) {
            return Ok(());
        }
    }
    let record = dir.join(RECORD);
    match std::fs::remove_file(&record) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(WindError::io(&record, e));
        }
        _ => {}
    }
    for (c, (tmp, p)) in staged.iter().enumerate() {
        std::fs::rename(tmp, p).map_err(|e| WindError::io(p, e))?;
        if stop == Some(Step::Renamed(c)) {
            return Ok(());
        }
    }
    write_record(field, &record, nt, hashes)?;
    remove_dead_partials(dir);
    Ok(())
}

/// Write the record: the `mann` block HAWC2 reads, then the completeness line.
fn write_record(
    field: &WindField,
    path: &Path,
    nt: usize,
    hashes: [u64; 3],
) -> Result<(), WindError> {
    let g = field.grid();
    let (ny, nz) = (g.ny(), g.nz());
    let u_hub = field.config().mean_speed_m_s as f32;
    let dy = if ny > 1 { g.y_m[1] - g.y_m[0] } else { 0.0 };
    let dz = if nz > 1 { g.z_m[1] - g.z_m[0] } else { 0.0 };
    let seed = field.config().seed;
    windtrain_core::fsio::write_with(path, |f| {
        writeln!(
        f,
        "; {}\n; mean wind speed {} m/s at hub height {} m; lowest row z = {} m\n\
         begin mann;\n  filename_u ./u.bin;\n  filename_v ./v.bin;\n  filename_w ./w.bin;\n  \
         box_dim_u {nt} {};\n  box_dim_v {ny} {dy};\n  box_dim_w {nz} {dz};\n  std_scaling 1.0 1.0 1.0;\nend mann;",
        super::provenance(field),
        u_hub,
        field.config().hub_height_m,
        g.z_m[0],
        u_hub as f64 * g.dt_s,
        )?;
        writeln!(
            f,
            "{COMPLETE_TAG}{seed}; u.bin fnv1a64 {:016x}; v.bin fnv1a64 {:016x}; w.bin fnv1a64 {:016x}",
            hashes[0], hashes[1], hashes[2]
        )
    })
    .map_err(|e| WindError::io(path, e))
}

/// The seed of the box that folder `dir` holds as one complete set: `Some(seed)` when
/// `windtrain.hawc` carries the completeness line and `u.bin`, `v.bin` and `w.bin` match its
/// hashes; `None` when the record or its line is missing (a write was interrupted between its
/// renames, or the box was not written by windtrain) or a file differs from it. Errors name the
/// file that cannot be read.
pub fn hawc2_complete_seed(dir: &Path) -> Result<Option<u64>, WindError> {
    let record = dir.join(RECORD);
    let text = match std::fs::read(&record) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(WindError::io(&record, e)),
    };
    let Some(line) = text.lines().find_map(|l| l.strip_prefix(COMPLETE_TAG)) else {
        return Ok(None);
    };
    let mut parts = line.split(';').map(str::trim);
    let Some(seed) = parts.next().and_then(|s| s.parse::<u64>().ok()) else {
        return Ok(None);
    };
    for (name, part) in COMPONENTS.iter().zip(parts.by_ref()) {
        let want = part
            .strip_prefix(name)
            .and_then(|r| r.trim().strip_prefix("fnv1a64 "))
            .and_then(|h| u64::from_str_radix(h.trim(), 16).ok());
        let p = dir.join(name);
        let bytes = match std::fs::read(&p) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(WindError::io(&p, e)),
        };
        if want != Some(fnv1a(&bytes)) {
            return Ok(None);
        }
    }
    Ok(Some(seed))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::config::WindConfig;
    use windtrain_core::Progress;

    fn field(seed: u64) -> WindField {
        let cfg = WindConfig {
            grid_ny: 4,
            grid_nz: 3,
            duration_s: 3.2,
            dt_s: 0.1,
            seed,
            ..WindConfig::default()
        };
        crate::generate(&cfg, &Progress::new()).unwrap()
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wt-hawc2-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn files(dir: &Path) -> [Vec<u8>; 3] {
        COMPONENTS.map(|c| std::fs::read(dir.join(c)).unwrap())
    }

    fn partials(dir: &Path) -> usize {
        std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains(".partial-"))
            .count()
    }

    /// A kill at any step of a write over another seed's box (simulated in-process: the writer
    /// stops after that step and cleans nothing up, as SIGKILL would) never leaves the folder
    /// answering for a mixed set: while staging the old box and its record stay whole; between
    /// the renames the record is gone, so no seed is claimed; the next write makes it whole.
    #[test]
    fn a_killed_write_never_passes_for_a_mixed_box() {
        let (f1, f2) = (field(1), field(2));
        let dir = scratch("kill");
        write_hawc2(&f1, &dir).unwrap();
        let old = files(&dir);
        assert_eq!(hawc2_complete_seed(&dir).unwrap(), Some(1));
        let ref_dir = scratch("kill-ref");
        write_hawc2(&f2, &ref_dir).unwrap();
        let new = files(&ref_dir);
        assert_ne!(old, new);
        for c in 0..3 {
            write_hawc2_until(&f2, &dir, Some(Step::Staged(c))).unwrap();
            assert_eq!(files(&dir), old, "killed after staging component {c}");
            assert_eq!(hawc2_complete_seed(&dir).unwrap(), Some(1));
            assert_eq!(partials(&dir), c + 1);
        }
        // Killed after the first rename: u is seed 2, v and w seed 1, and no seed is claimed.
        write_hawc2_until(&f2, &dir, Some(Step::Renamed(0))).unwrap();
        let mixed = files(&dir);
        assert_eq!(mixed[0], new[0]);
        assert_eq!(mixed[1], old[1]);
        assert_eq!(hawc2_complete_seed(&dir).unwrap(), None);
        // The next write replaces the whole set and leaves no partial file.
        write_hawc2(&f2, &dir).unwrap();
        assert_eq!(files(&dir), new);
        assert_eq!(hawc2_complete_seed(&dir).unwrap(), Some(2));
        assert_eq!(partials(&dir), 0);
        // A component changed after the write is caught by its hash.
        std::fs::write(dir.join("w.bin"), &old[2]).unwrap();
        assert_eq!(hawc2_complete_seed(&dir).unwrap(), None);
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::remove_dir_all(&ref_dir);
    }

    #[test]
    fn a_folder_without_a_record_holds_no_complete_seed() {
        let dir = scratch("norecord");
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(hawc2_complete_seed(&dir).unwrap(), None);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
