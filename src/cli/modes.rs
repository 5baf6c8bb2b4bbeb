//! `rotordrive modes FILE`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::analysis::{self, Method, ModalParams, Selection};
use rotordrive::report::modes as report;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum MethodArg {
    Tmm,
    Fem,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Tmm => Method::Tmm,
            MethodArg::Fem => Method::Fem,
        }
    }
}

/// The solver asked for, or by default the TMM for trees and the FEM for
/// models with planetary gear sets (the TMM needs a tree) or a preconed
/// rotor (the TMM has no coned blade).
pub fn choose_method(method: Option<MethodArg>, model: &rotordrive::model::Model) -> Method {
    let preconed = model.preconed_rotor().is_some();
    match method {
        Some(m) => m.into(),
        None if model.planetaries.is_empty() && !preconed => Method::Tmm,
        None => Method::Fem,
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// Arguments of `modes`.
#[derive(Args, Debug)]
pub struct ModesArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Solver: transfer matrices (exact for continuous shafts) or lumped FEM
    /// [default: tmm; fem for models with planetary gear sets or a preconed rotor].
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Number of elastic modes (rigid-body modes are listed in addition).
    #[arg(long, conflicts_with = "max_frequency")]
    pub count: Option<usize>,
    /// Every mode below this frequency, Hz.
    #[arg(long, value_name = "HZ")]
    pub max_frequency: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Also draw the mode shapes to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Table format: print the mode-shape matrix too.
    #[arg(long)]
    pub shapes: bool,
    /// FEM: fixed number of elements per continuous shaft (default: refine automatically).
    #[arg(long)]
    pub elements: Option<usize>,
    /// FEM: relative frequency tolerance of the automatic refinement.
    #[arg(long, default_value_t = 1e-4)]
    pub tolerance: f64,
}

/// Compute and print the modes.
pub fn run(args: &ModesArgs) -> Result<(), CliError> {
    let model = rotordrive::input::load_file(&args.file)?;
    let selection = match (args.count, args.max_frequency) {
        (_, Some(f)) => Selection::MaxFrequency(f),
        (Some(n), None) => Selection::Count(n),
        (None, None) => Selection::Count(10),
    };
    if !(args.tolerance > 0.0 && args.tolerance < 0.1) {
        return Err(CliError::Usage(format!(
            "error: --tolerance {} must lie between 0 and 0.1",
            args.tolerance
        )));
    }
    let params = ModalParams {
        selection,
        fem_elements: args.elements,
        fem_tolerance: args.tolerance,
    };
    let method = choose_method(args.method, &model);
    let result = analysis::modes(&model, method, &params)?;
    let text = match args.format {
        Format::Table => report::to_table(&model, &result, args.shapes),
        Format::Json => format!("{:#}\n", report::to_json(&model, &result)),
        Format::Csv => report::to_csv(&model, &result),
    };
    if let Some(plot) = &args.plot {
        rotordrive::report::plot::mode_shapes(&model, &result, plot, 8)
            .map_err(|e| CliError::Plot(e.to_string()))?;
    }
    emit(args.output.as_deref(), &text)?;
    if !matches!(args.format, Format::Table) {
        for w in &result.warnings {
            eprintln!("warning: {w}");
        }
    }
    Ok(())
}
