//! Wind-field files users already use: TurbSim `.bts` (write and read), HAWC2 `u.bin`/`v.bin`/
//! `w.bin` boxes, and a numpy `.npz` archive; [`FileFormat`] maps a path to one of them. Layouts: `reference/wind.md` section 5 (no peer code
//! or text copied).
//!
//! What the files hold: total velocities at the grid nodes = turbulence + sheared mean (TurbSim and
//! HAWC2 conventions). The tower shadow is not baked in, since the tools that read these files
//! (AeroDyn, HAWC2) apply their own tower influence; the `.npz` stores the shadow factor separately.

pub mod bts;
pub mod hawc2;
pub mod npz;

pub use bts::{BtsField, read_bts, read_bts_bytes, write_bts};
pub use hawc2::{hawc2_complete_seed, write_hawc2};
pub use npz::write_npz;

use crate::error::WindError;
use crate::field::WindField;
use std::path::Path;

/// Wind-file formats by path, the one table both front ends use (`windtrain wind --out`, Python's
/// `WindField.write`): `.bts` TurbSim, `.npz` numpy, `.nc` netCDF, and a path without extension
/// or ending in `/` a HAWC2 folder. Any other extension is refused (a typo must not become a
/// folder named `field.xyz`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TurbSim binary full field.
    Bts,
    /// numpy archive of .npy arrays.
    Npz,
    /// HAWC2 folder with u.bin, v.bin, w.bin.
    Hawc2,
    /// netCDF with CF names and units: written by the Python module (through xarray), not here.
    NetCdf,
}

/// The path forms [`FileFormat::from_path`] knows, for messages.
pub const KNOWN_FORMATS: &str = "`.bts` (TurbSim), `.npz` (numpy), `.nc` (netCDF, written by the \
                                 Python module), or a name without extension or ending in `/` (a \
                                 HAWC2 folder of u.bin, v.bin, w.bin)";

impl FileFormat {
    /// Format of `path` by the table above; an unknown extension is an `InvalidArgument` error
    /// naming the path and the known forms.
    pub fn from_path(path: &Path) -> Result<Self, WindError> {
        let raw = path.as_os_str().to_string_lossy();
        if raw.ends_with('/') || raw.ends_with(std::path::MAIN_SEPARATOR) {
            return Ok(FileFormat::Hawc2);
        }
        match path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .as_deref()
        {
            None => Ok(FileFormat::Hawc2),
            Some("bts") => Ok(FileFormat::Bts),
            Some("npz") => Ok(FileFormat::Npz),
            Some("nc") => Ok(FileFormat::NetCdf),
            Some(other) => Err(WindError::invalid(
                "path",
                format!(
                    "{}: unknown extension `.{other}`; known are {KNOWN_FORMATS}",
                    path.display()
                ),
            )),
        }
    }

    /// [`FileFormat::from_path`] for the writers of this crate: netCDF is refused with the
    /// message that the Python module writes it.
    pub fn writable_from_path(path: &Path) -> Result<Self, WindError> {
        match Self::from_path(path)? {
            FileFormat::NetCdf => Err(WindError::invalid(
                "path",
                format!(
                    "{}: netCDF (`.nc`) is written by the Python module \
                     (`windtrain.WindField.write(\"x.nc\")`, needs xarray); this writer knows \
                     `.bts`, `.npz` and HAWC2 folders",
                    path.display()
                ),
            )),
            f => Ok(f),
        }
    }

    /// Short name: `bts`, `npz`, `hawc2`, `netcdf`.
    pub fn name(self) -> &'static str {
        match self {
            FileFormat::Bts => "bts",
            FileFormat::Npz => "npz",
            FileFormat::Hawc2 => "hawc2",
            FileFormat::NetCdf => "netcdf",
        }
    }
}

/// Write `field` to `path` in the format the path names (`.bts` periodic, ID 8); `.nc` and
/// unknown extensions are refused ([`FileFormat::writable_from_path`]).
pub fn write_any(field: &WindField, path: &Path) -> Result<FileFormat, WindError> {
    let f = FileFormat::writable_from_path(path)?;
    match f {
        FileFormat::Bts => write_bts(field, path, true)?,
        FileFormat::Npz => write_npz(field, path)?,
        FileFormat::Hawc2 => write_hawc2(field, path)?,
        // Refused by writable_from_path.
        FileFormat::NetCdf => {}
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
