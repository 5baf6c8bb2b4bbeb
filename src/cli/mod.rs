//! Argument definitions and dispatch.

mod campbell;
mod chart_output;
mod check;
mod control_design;
mod critical_speeds;
mod engine;
mod filter;
mod fit;
mod kinematics;
mod linearize;
mod lqr;
mod modes;
mod output;
mod performance;
mod ranges;
mod simulate;
mod spectrum;
mod sweep;

use std::io::Write;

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
    /// Fan plot: frequencies against rotor speed, crossings with n/rev.
    Campbell(campbell::CampbellArgs),
    /// Modes against one model value (inertia, stiffness, hinge spring, speed ...).
    Sweep(sweep::SweepArgs),
    /// Condensed drive train J_DT, k_DT reproducing RD_L1 and RD_L2 (seed 001 Table 4).
    FitDrivetrain(fit::FitArgs),
    /// Bending critical speeds of bearing-supported drive shafts ([[drive_shaft]] blocks).
    CriticalSpeeds(critical_speeds::CriticalSpeedsArgs),
    /// Turboshaft engine: design point, steady operating line, governed transient, linear model.
    Engine(engine::EngineArgs),
    /// Time-domain simulation of a scenario (TOML naming a model file); writes a CSV.
    Simulate(simulate::SimulateArgs),
    /// One-sided amplitude spectrum of a CSV column, with its peaks.
    Spectrum(spectrum::SpectrumArgs),
    /// Butterworth filtering of a CSV column (low-pass, high-pass, band-stop, band-pass).
    Filter(filter::FilterArgs),
    /// LQR state feedback u = -K x for a state-space system file (a, b, q, r).
    Lqr(lqr::LqrArgs),
    /// Speeds, torques and power flow of a variable-ratio transmission at one output speed.
    Kinematics(kinematics::KinematicsArgs),
    /// State-space model (A, B, C, E) of the drive train about a steady spin.
    Linearize(linearize::LinearizeArgs),
    /// Modal-weighted LQR on the drive train, pre-gain, disturbance feed-forward, speed schedule.
    ControlDesign(control_design::ControlDesignArgs),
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
                // A closed pipe (`--help | head`) is not an error of ours, as in `emit`.
                let _ = write!(std::io::stdout().lock(), "{e}");
                return Ok(());
            }
            return Err(output::CliError::Usage(e.to_string()));
        }
    };
    match cli.command {
        Command::Modes(a) => modes::run(&a),
        Command::Check(a) => check::run(&a),
        Command::Campbell(a) => campbell::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::FitDrivetrain(a) => fit::run(&a),
        Command::CriticalSpeeds(a) => critical_speeds::run(&a),
        Command::Engine(a) => engine::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Spectrum(a) => spectrum::run(&a),
        Command::Filter(a) => filter::run(&a),
        Command::Lqr(a) => lqr::run(&a),
        Command::Kinematics(a) => kinematics::run(&a),
        Command::Performance(a) => performance::run(&a),
        Command::Linearize(a) => linearize::run(&a),
        Command::ControlDesign(a) => control_design::run(&a),
    }
}
