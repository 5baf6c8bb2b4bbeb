//! Argument definitions and dispatch.

mod check;
mod modes;
mod output;
mod performance;

use clap::{Parser, Subcommand};

/// Rotorcraft drive-train dynamics.
#[derive(Parser, Debug)]
#[command(name = "rotordrive", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Natural frequencies and mode shapes of a drive-train model.
    Modes(modes::ModesArgs),
    /// Validate a model and show each element at its own and at the reference speed.
    Check(check::CheckArgs),
    /// Rotor power against rotor speed at constant thrust, the optimum speed, optimum-speed maps.
    Performance(performance::PerformanceArgs),
}

/// Parse the command line and run it.
pub fn run() -> Result<(), output::CliError> {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version are not errors.
            if matches!(
                e.kind(),
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion
            ) {
                print!("{e}");
                return Ok(());
            }
            return Err(output::CliError::Usage(e.to_string()));
        }
    };
    match cli.command {
        Command::Modes(a) => modes::run(&a),
        Command::Check(a) => check::run(&a),
        Command::Performance(a) => performance::run(&a),
    }
}
