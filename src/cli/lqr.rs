//! `rotordrive lqr SYSTEM.toml`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::control;
use rotordrive::input::state_space::{load_system_file, SystemFile};
use rotordrive::input::LoadError;
use rotordrive::report::control as report;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum LqrFormat {
    Table,
    Json,
}

/// Arguments of `lqr`.
#[derive(Args, Debug)]
pub struct LqrArgs {
    /// System file (TOML): matrices a, b, q, r row by row; optional c for the pre-gain.
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: LqrFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

fn located(sys: &SystemFile, e: &control::ControlError) -> CliError {
    CliError::Load(LoadError::Invalid {
        diagnostics: vec![sys.diagnose(e)],
    })
}

fn default_names(given: &Option<Vec<String>>, prefix: &str, n: usize) -> Vec<String> {
    given
        .clone()
        .unwrap_or_else(|| (1..=n).map(|i| format!("{prefix}{i}")).collect())
}

/// Design the regulator and print it.
pub fn run(args: &LqrArgs) -> Result<(), CliError> {
    let sys = load_system_file(&args.file)?;
    let design = control::lqr(&sys.a.rows, &sys.b.rows, &sys.q.rows, &sys.r.rows)
        .map_err(|e| located(&sys, &e))?;
    let pre_gain = match &sys.c {
        Some(c) => Some(
            design
                .pre_gain(&sys.a.rows, &sys.b.rows, &c.rows)
                .map_err(|e| located(&sys, &e))?,
        ),
        None => None,
    };
    let text = match args.format {
        LqrFormat::Json => format!("{:#}\n", report::lqr_to_json(&design, pre_gain.as_deref())),
        LqrFormat::Table => {
            let states = default_names(&sys.states, "x", sys.a.rows.len());
            let inputs = default_names(&sys.inputs, "u", sys.b.rows[0].len());
            let outputs = default_names(
                &sys.outputs,
                "y",
                sys.c.as_ref().map_or(0, |c| c.rows.len()),
            );
            report::lqr_to_table(
                &design,
                &states,
                &inputs,
                pre_gain.as_deref().map(|n| (n, outputs.as_slice())),
            )
        }
    };
    emit(args.output.as_deref(), &text)
}
