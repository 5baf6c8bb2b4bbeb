//! `rotordrive critical-speeds FILE`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::analysis::critical_speeds::{self as cs, Method, Selection};
use rotordrive::report::critical_speeds as report;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum MethodArg {
    Tmm,
    Fem,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// Arguments of `critical-speeds`.
#[derive(Args, Debug)]
pub struct CriticalSpeedsArgs {
    /// File with one or more [[drive_shaft]] blocks (a drive-train model file may hold them too).
    pub file: PathBuf,
    /// Number of critical speeds per shaft (default 5).
    #[arg(long, conflicts_with = "max_speed")]
    pub count: Option<usize>,
    /// Every critical speed up to this shaft speed, rpm.
    #[arg(long, value_name = "RPM")]
    pub max_speed: Option<f64>,
    /// Only the shaft of this name.
    #[arg(long)]
    pub shaft: Option<String>,
    /// Solver: exact transfer matrices, or cubic-Hermite finite elements (the check).
    #[arg(long, value_enum, default_value = "tmm")]
    pub method: MethodArg,
    /// FEM: elements per span between stations.
    #[arg(long, default_value_t = 8)]
    pub elements: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Compute and print the critical speeds.
pub fn run(args: &CriticalSpeedsArgs) -> Result<(), CliError> {
    let shafts = rotordrive::input::load_drive_shafts(&args.file)?;
    let selection = match (args.count, args.max_speed) {
        (_, Some(rpm)) => Selection::MaxSpeed(rpm * std::f64::consts::PI / 30.0),
        (Some(n), None) => Selection::Count(n),
        (None, None) => Selection::Count(5),
    };
    let method = match args.method {
        MethodArg::Tmm => Method::Tmm,
        MethodArg::Fem => Method::Fem {
            elements_per_span: args.elements,
        },
    };
    let chosen: Vec<_> = match &args.shaft {
        Some(name) => {
            let found: Vec<_> = shafts.iter().filter(|s| &s.name == name).collect();
            if found.is_empty() {
                let names: Vec<&str> = shafts.iter().map(|s| s.name.as_str()).collect();
                return Err(CliError::Usage(format!(
                    "error: no drive shaft `{name}` in {}; the file has: {}",
                    args.file.display(),
                    names.join(", ")
                )));
            }
            found
        }
        None => shafts.iter().collect(),
    };
    let mut results = Vec::with_capacity(chosen.len());
    for shaft in chosen {
        results.push((shaft, cs::critical_speeds(shaft, method, selection)?));
    }
    let text = match args.format {
        Format::Table => report::to_table(&results),
        Format::Json => format!("{:#}\n", report::to_json(&results)),
        Format::Csv => report::to_csv(&results),
    };
    emit(args.output.as_deref(), &text)
}
