//! `rotordrive sweep FILE --set PATH=VALUES`: modes against one model value.

use std::path::PathBuf;

use clap::Args;
use rotordrive::analysis::sweep::{sweep, SweepError};
use rotordrive::analysis::Selection;
use rotordrive::report::sweep as report;

use super::chart_output::ChartOutput;
use super::output::CliError;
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
    /// Solver and output.
    #[command(flatten)]
    pub out: ChartOutput,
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
    let s = sweep(
        &model,
        super::modes::choose_method(args.out.method, &model),
        path.trim(),
        &values,
        selection,
    )
    .map_err(|e: SweepError| CliError::Usage(format!("error: {e}")))?;
    args.out.finish(
        || report::to_chart(&model, &s),
        || report::to_table(&model, &s),
        || report::to_json(&model, &s),
        || report::to_csv(&s),
    )
}
