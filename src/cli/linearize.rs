//! `rotordrive linearize MODEL.toml --input NODE[,NODE..]`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::assembly::linear::{linearize, LinearParams};
use rotordrive::report::linear as report;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum LinearFormat {
    Json,
    Csv,
}

/// The model and linearization options shared with `control-design`.
#[derive(Args, Debug)]
pub struct LinearArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Nodes that receive a control torque (comma-separated), e.g. the variator shaft.
    #[arg(long, value_delimiter = ',', required = true)]
    pub input: Vec<String>,
    /// Nodes that receive a disturbance torque (comma-separated), e.g. the rotor hub.
    #[arg(long, value_delimiter = ',')]
    pub disturbance: Vec<String>,
    /// Linear elements per continuous shaft.
    #[arg(long, default_value_t = 4)]
    pub shaft_elements: usize,
    /// Cubic beam elements per blade of an elastic rotor.
    #[arg(long, default_value_t = 10)]
    pub blade_elements: usize,
}

impl LinearArgs {
    /// Linearization parameters at `speed` with `outputs`.
    pub fn params(&self, speed: f64, outputs: &[String]) -> LinearParams {
        LinearParams {
            speed,
            inputs: self.input.clone(),
            disturbances: self.disturbance.clone(),
            outputs: outputs.to_vec(),
            shaft_elements: self.shaft_elements,
            blade_elements: self.blade_elements,
        }
    }
}

/// Arguments of `linearize`.
#[derive(Args, Debug)]
pub struct LinearizeArgs {
    #[command(flatten)]
    pub model: LinearArgs,
    /// Shafts whose torque is an output (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub output_shaft: Vec<String>,
    /// Rotor speed as a ratio of the reference speed.
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: LinearFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Build the state-space model and print it.
pub fn run(args: &LinearizeArgs) -> Result<(), CliError> {
    let model = rotordrive::input::load_file(&args.model.file)?;
    let lin = linearize(&model, &args.model.params(args.speed, &args.output_shaft))
        .map_err(|e| CliError::Control(format!("{}: {e}", args.model.file.display())))?;
    rotordrive::analysis::modes::check_rotor_speeds(&model, args.speed)?;
    let text = match args.format {
        LinearFormat::Json => format!("{:#}\n", report::linear_to_json(&lin)),
        LinearFormat::Csv => report::linear_to_csv(&lin),
    };
    emit(args.output.as_deref(), &text)
}
