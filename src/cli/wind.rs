//! `windtrain wind`: turbulent wind field generation (issue 3).

use super::common::{CliError, CliResult, Common};

/// Generate a turbulent wind field.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
}

/// Run `windtrain wind`.
pub fn run(a: Args) -> CliResult {
    let _ = a.common;
    Err(CliError::failed(
        "`windtrain wind` is not implemented yet (issue 3)",
    ))
}
