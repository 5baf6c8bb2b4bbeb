//! Options and output shared by the commands that follow modes over a
//! sequence (`campbell`, `sweep`): solver, format, output file, SVG chart.

use std::path::PathBuf;

use clap::Args;
use rotordrive::report::chart::{write_svg, Chart};

use super::modes::{Format, MethodArg};
use super::output::{emit, CliError};

/// Solver and output options.
#[derive(Args, Debug)]
pub struct ChartOutput {
    /// Solver [default: tmm; fem for models with planetary gear sets or a preconed rotor].
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Draw frequencies against the varied quantity to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

impl ChartOutput {
    /// Draw the chart if asked, then print or write the result in the chosen format.
    pub fn finish(
        &self,
        chart: impl FnOnce() -> Chart,
        table: impl FnOnce() -> String,
        json: impl FnOnce() -> serde_json::Value,
        csv: impl FnOnce() -> String,
    ) -> Result<(), CliError> {
        if let Some(p) = &self.plot {
            write_svg(&chart(), p).map_err(|e| CliError::Plot(e.to_string()))?;
        }
        let text = match self.format {
            Format::Table => table(),
            Format::Json => format!("{:#}\n", json()),
            Format::Csv => csv(),
        };
        emit(self.output.as_deref(), &text)
    }
}
