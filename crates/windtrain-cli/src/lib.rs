//! The `windtrain` command-line tool: one subcommand per stage and for the whole study.
//!
//! Conventions every command keeps: `--config FILE` (TOML or JSON), repeatable
//! `--set path.to.field=value` overrides validated exactly like the file, `--format json` for a
//! machine-readable summary on stdout, `--threads N` (1 to 1024). `--seed N` is offered by the
//! commands that generate turbulence (`wind`, `aero`, `run`, `paper`). An error ends with a
//! one-line message on stderr and the exit code of its kind (`common::exit_code`: 2 bad input,
//! 1 a failed run or an unwritable file, 130 cancelled).
//!
//! The tool is a library with one entry point, [`run_from_args`], so that the `windtrain` binary
//! and the console script the Python package installs behave the same.

mod aero;
mod calibrate;
mod campaign;
mod common;
mod config;
mod gear;
mod rate;
mod study;
mod wind;

use clap::{Parser, Subcommand};

/// windtrain: turbulent wind -> BEM rotor -> herringbone planetary gearbox.
#[derive(Debug, Parser)]
#[command(name = "windtrain", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print or check scenario configuration (the paper's defaults, TOML or JSON).
    Config(config::Args),
    /// Generate a turbulent wind field (.bts, .npz or a HAWC2 folder).
    Wind(wind::Args),
    /// Steady rotor operating points and Cp/Ct/Cq tables.
    Rotor(aero::RotorArgs),
    /// Time-marching rotor aerodynamics through a wind field: hub torque and thrust in time.
    Aero(aero::AeroArgs),
    /// Herringbone planetary gear model: modes, static load sharing, time simulation.
    Gear(gear::Args),
    /// Run one scenario end to end: wind -> aero -> gear, writing time series and a summary.
    Run(study::RunArgs),
    /// Run the paper's analyses on the default scenario and write report.html and summary.json.
    Paper(study::PaperArgs),
    /// Fit free parameters (error amplitudes, stiffnesses) to target load-sharing values and write
    /// the calibrated scenario.
    Calibrate(calibrate::Args),
    /// IEC 61400-1 design-load campaign (DLC 1.2): run, plan, run one case, collect.
    Campaign(campaign::Args),
    /// ISO 6336 safety factors per mesh and ISO 281 planet-bearing life, at rated torque or over
    /// a campaign's load duration distribution.
    Rate(rate::Args),
}

/// Parse `args` (the program name first, as `std::env::args_os` gives them), run the command,
/// and turn any error into a one-line message on stderr; returns the process exit code.
pub fn run_from_args<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help and version on stdout and usage errors on stderr.
            let _ = e.print();
            return u8::try_from(e.exit_code()).unwrap_or(2);
        }
    };
    let result = common::check_address_space()
        .and_then(|()| common::catch_internal(|| dispatch(cli.command)));
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("windtrain: error: {e}");
            e.exit_code()
        }
    }
}

/// Run one command.
fn dispatch(command: Command) -> common::CliResult {
    match command {
        Command::Config(a) => config::run(a),
        Command::Wind(a) => wind::run(a),
        Command::Rotor(a) => aero::run_rotor(a),
        Command::Aero(a) => aero::run_aero(a),
        Command::Gear(a) => gear::run(a),
        Command::Run(a) => study::run(a),
        Command::Paper(a) => study::paper(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Campaign(a) => campaign::run(a),
        Command::Rate(a) => rate::run(a),
    }
}
