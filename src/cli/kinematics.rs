//! `rotordrive kinematics FILE --output-speed R`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::input::planetary::load_transmission_file;
use rotordrive::input::LoadError;
use rotordrive::report::transmission::KinematicsReport;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum KinematicsFormat {
    Table,
    Json,
}

/// Arguments of `kinematics`.
#[derive(Args, Debug)]
pub struct KinematicsArgs {
    /// Transmission file (TOML): [transmission], [[planetary]], [[coupling]], [[machine]].
    pub file: PathBuf,
    /// Output speed as a ratio of the nominal output speed (e.g. 0.8 for 80 %).
    #[arg(long, default_value_t = 1.0)]
    pub output_speed: f64,
    /// Number of points of the sweep over the design range.
    #[arg(long, default_value_t = 9)]
    pub points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: KinematicsFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Evaluate and print.
pub fn run(args: &KinematicsArgs) -> Result<(), CliError> {
    let file = load_transmission_file(&args.file)?;
    let t = &file.transmission;
    let located = |e: &rotordrive::transmission::TransmissionError, help: &str| {
        CliError::Load(LoadError::Invalid {
            diagnostics: vec![file.diagnose(e, help)],
        })
    };
    let point = t.checked_point(args.output_speed).map_err(|e| {
        located(
            &e,
            "choose an --output-speed inside the design range, or raise the limit that is exceeded",
        )
    })?;
    let sweep = t
        .sweep(args.points.clamp(2, 10_001))
        .map_err(|e| located(&e, "check the transmission"))?;
    let report = KinematicsReport {
        transmission: t,
        point: &point,
        sweep: &sweep,
    };
    let text = match args.format {
        KinematicsFormat::Json => format!("{:#}\n", report.to_json()),
        KinematicsFormat::Table => report.to_table(),
    };
    emit(args.output.as_deref(), &text)
}
