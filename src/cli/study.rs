//! `windtrain run` and `windtrain paper`: the whole study (issue 6).

use std::path::PathBuf;

use windtrain_study::Scenario;

use super::common::{CliError, CliResult, Common};

/// Run one scenario end to end.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML or JSON); without it the paper's default scenario runs.
    #[arg(value_name = "SCENARIO")]
    scenario: Option<PathBuf>,
    /// Output folder for time series and summary.json.
    #[arg(long, value_name = "DIR", default_value = "windtrain-run")]
    out: PathBuf,
    #[command(flatten)]
    common: Common,
}

/// Run the paper's analyses.
#[derive(Debug, clap::Args)]
pub struct PaperArgs {
    /// Output folder for report.html and summary.json.
    #[arg(long, value_name = "DIR", default_value = "windtrain-paper")]
    out: PathBuf,
    #[command(flatten)]
    common: Common,
}

/// Run `windtrain run`.
pub fn run(mut a: RunArgs) -> CliResult {
    if a.scenario.is_some() && a.common.config.is_some() {
        return Err(CliError::input(
            "give the scenario either as SCENARIO or as --config, not both",
        ));
    }
    if a.scenario.is_some() {
        a.common.config = a.scenario.take();
    }
    let _scenario: Scenario = a.common.load()?;
    let _ = a.out;
    Err(CliError::failed(
        "`windtrain run` is not implemented yet (issue 6)",
    ))
}

/// Run `windtrain paper`.
pub fn paper(a: PaperArgs) -> CliResult {
    let _scenario: Scenario = a.common.load()?;
    let _ = a.out;
    Err(CliError::failed(
        "`windtrain paper` is not implemented yet (issue 6)",
    ))
}
