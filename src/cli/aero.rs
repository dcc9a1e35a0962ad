//! `windtrain rotor` and `windtrain aero`: rotor aerodynamics (issue 4).

use super::common::{CliError, CliResult, Common};

/// Steady rotor operating points and performance tables.
#[derive(Debug, clap::Args)]
pub struct RotorArgs {
    #[command(flatten)]
    common: Common,
}

/// Time-marching aerodynamics through a wind field.
#[derive(Debug, clap::Args)]
pub struct AeroArgs {
    #[command(flatten)]
    common: Common,
}

/// Run `windtrain rotor`.
pub fn run_rotor(a: RotorArgs) -> CliResult {
    let _ = a.common;
    Err(CliError::failed(
        "`windtrain rotor` is not implemented yet (issue 4)",
    ))
}

/// Run `windtrain aero`.
pub fn run_aero(a: AeroArgs) -> CliResult {
    let _ = a.common;
    Err(CliError::failed(
        "`windtrain aero` is not implemented yet (issue 4)",
    ))
}
