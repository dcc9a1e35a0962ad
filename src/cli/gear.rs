//! `windtrain gear`: the herringbone planetary gear model (issue 5).

use super::common::{CliError, CliResult, Common};

/// Herringbone planetary gear model.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
}

/// Run `windtrain gear`.
pub fn run(a: Args) -> CliResult {
    let _ = a.common;
    Err(CliError::failed(
        "`windtrain gear` is not implemented yet (issue 5)",
    ))
}
