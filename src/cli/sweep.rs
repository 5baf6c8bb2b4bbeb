//! `rotordrive sweep FILE --set PATH=VALUES`: modes against one model value.

use std::path::PathBuf;

use clap::Args;
use rotordrive::analysis::sweep::{sweep, SweepError};
use rotordrive::analysis::Selection;
use rotordrive::report::chart::write_svg;
use rotordrive::report::sweep as report;

use super::modes::{Format, MethodArg};
use super::output::{emit, CliError};
use super::ranges::parse_values;

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// PATH=VALUES, e.g. shaft.mast.stiffness=1e5:1e8:log31 or node.hub.inertia=10,100,inf.
    #[arg(long = "set", value_name = "PATH=VALUES")]
    pub set: String,
    /// Number of elastic modes followed (rigid-body modes are left out).
    #[arg(long, default_value_t = 8, conflicts_with = "max_frequency")]
    pub count: usize,
    /// Instead of --count: every mode below this frequency, Hz.
    #[arg(long, value_name = "HZ")]
    pub max_frequency: Option<f64>,
    /// Solver.
    #[arg(long, value_enum, default_value = "tmm")]
    pub method: MethodArg,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Draw frequencies against the value to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Run the sweep.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let (path, values) = args.set.split_once('=').ok_or_else(|| {
        CliError::Usage(format!(
            "error: --set {}: write PATH=VALUES, e.g. shaft.mast.stiffness=1e5:1e8:log31",
            args.set
        ))
    })?;
    let values =
        parse_values(values).map_err(|e| CliError::Usage(format!("error: --set {path}: {e}")))?;
    let model = rotordrive::input::load_file(&args.file)?;
    let selection = match args.max_frequency {
        Some(f) => Selection::MaxFrequency(f),
        None => Selection::Count(args.count),
    };
    let s = sweep(&model, args.method.into(), path.trim(), &values, selection)
        .map_err(|e: SweepError| CliError::Usage(format!("error: {e}")))?;
    if let Some(p) = &args.plot {
        write_svg(&report::to_chart(&model, &s), p).map_err(|e| CliError::Plot(e.to_string()))?;
    }
    let text = match args.format {
        Format::Table => report::to_table(&model, &s),
        Format::Json => format!("{:#}\n", report::to_json(&model, &s)),
        Format::Csv => report::to_csv(&s),
    };
    emit(args.output.as_deref(), &text)
}
