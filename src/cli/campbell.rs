//! `rotordrive campbell FILE --speed A:B:STEP`: the fan plot.

use std::path::PathBuf;

use clap::Args;
use rotordrive::analysis::campbell::campbell;
use rotordrive::analysis::Selection;
use rotordrive::report::campbell as report;

use super::chart_output::ChartOutput;
use super::output::CliError;
use super::ranges::{parse_harmonics, parse_values};

/// Arguments of `campbell`.
#[derive(Args, Debug)]
pub struct CampbellArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Rotor speeds as ratios of the reference speed: start:end:step, or a list.
    #[arg(long, default_value = "0.75:1.10:0.005")]
    pub speed: String,
    /// Excitation orders n of the n/rev lines: 1-8 or 1,2,4.
    #[arg(long, default_value = "1-8")]
    pub harmonics: String,
    /// Modes below this frequency, Hz (default: the highest n/rev line at the top speed).
    #[arg(long, value_name = "HZ")]
    pub max_frequency: Option<f64>,
    /// Solver and output.
    #[command(flatten)]
    pub out: ChartOutput,
}

/// Compute and print the fan plot.
pub fn run(args: &CampbellArgs) -> Result<(), CliError> {
    let speeds =
        parse_values(&args.speed).map_err(|e| CliError::Usage(format!("error: --speed {e}")))?;
    let harmonics = parse_harmonics(&args.harmonics)
        .map_err(|e| CliError::Usage(format!("error: --harmonics {e}")))?;
    let model = rotordrive::input::load_file(&args.file)?;
    let top = speeds.iter().copied().fold(0.0, f64::max);
    let highest = harmonics.iter().copied().max().unwrap_or(1) as f64;
    let limit = args
        .max_frequency
        .unwrap_or(1.02 * highest * top * model.reference_frequency_hz());
    let c = campbell(
        &model,
        super::modes::choose_method(args.out.method, &model),
        &speeds,
        Selection::MaxFrequency(limit),
        &harmonics,
    )?;
    args.out.finish(
        || report::to_chart(&model, &c),
        || report::to_table(&model, &c),
        || report::to_json(&model, &c),
        || report::to_csv(&c),
    )
}
