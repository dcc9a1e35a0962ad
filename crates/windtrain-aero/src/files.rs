//! Turbine files: the project's own TOML description and OpenFAST decks (placeholder until the
//! readers land).

use std::path::Path;

use crate::{AeroError, Turbine};

/// Load a turbine from a file (project TOML or OpenFAST `.fst`).
pub fn load_turbine_file(path: &Path) -> Result<Turbine, AeroError> {
    Err(AeroError::Io {
        path: path.display().to_string(),
        message: "turbine files are not supported yet".into(),
    })
}

impl Turbine {
    /// The NREL 5 MW reference rotor (ROSCO test deck).
    pub fn nrel5mw() -> Result<Turbine, AeroError> {
        Err(AeroError::Turbine("nrel5mw not available yet".into()))
    }
}
