//! Wind-field files users already use: TurbSim `.bts` (write and read), HAWC2 `u.bin`/`v.bin`/
//! `w.bin` boxes, and a numpy `.npz` archive. Layouts: `reference/wind.md` section 5 (no peer code
//! or text copied).
//!
//! What the files hold: total velocities at the grid nodes = turbulence + sheared mean (TurbSim and
//! HAWC2 conventions). The tower shadow is not baked in, since the tools that read these files
//! (AeroDyn, HAWC2) apply their own tower influence; the `.npz` stores the shadow factor separately.

pub mod bts;
pub mod hawc2;
pub mod npz;

pub use bts::{BtsField, read_bts, read_bts_bytes, write_bts};
pub use hawc2::write_hawc2;
pub use npz::write_npz;

use crate::error::WindError;
use crate::field::WindField;
use std::path::Path;

/// Output format chosen from a path: `.bts`, `.npz`, or anything else a HAWC2 folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TurbSim binary full field.
    Bts,
    /// numpy archive of .npy arrays.
    Npz,
    /// HAWC2 folder with u.bin, v.bin, w.bin.
    Hawc2,
}

impl FileFormat {
    /// Format from the extension of `path`.
    pub fn from_path(path: &Path) -> Self {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("bts") => FileFormat::Bts,
            Some("npz") => FileFormat::Npz,
            _ => FileFormat::Hawc2,
        }
    }
}

/// Write `field` to `path` in the format its extension names (`.bts` periodic, ID 8).
pub fn write_any(field: &WindField, path: &Path) -> Result<FileFormat, WindError> {
    let f = FileFormat::from_path(path);
    match f {
        FileFormat::Bts => write_bts(field, path, true)?,
        FileFormat::Npz => write_npz(field, path)?,
        FileFormat::Hawc2 => write_hawc2(field, path)?,
    }
    Ok(f)
}

/// Short provenance string for file descriptions: crate version, seed, models.
pub(crate) fn provenance(field: &WindField) -> String {
    let c = field.config();
    format!(
        "windtrain-wind {} seed={} spectrum={:?} coherence={:?} path={} shear={}",
        env!("CARGO_PKG_VERSION"),
        c.seed,
        c.spectrum,
        c.coherence,
        field.report().path,
        if c.wind_shear { c.shear_exponent } else { 0.0 }
    )
}
