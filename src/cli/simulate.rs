//! `rotordrive simulate SCENARIO [--output FILE.csv] [--plot FILE.svg]`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rotordrive::signal::{to_csv, CsvStream};
use rotordrive::simulate;

use super::output::{emit, CliError};

/// Arguments of `simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Scenario file (TOML) naming the model file.
    pub scenario: PathBuf,
    /// Write the CSV here instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Also plot the output columns to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// No progress bar even on a terminal.
    #[arg(long)]
    pub quiet: bool,
    /// Run the scenario's `[controller]` with its machines at zero torque (open loop).
    #[arg(long)]
    pub open_loop: bool,
}

/// Run the scenario and write its CSV.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let (model, mut scenario) = simulate::load_scenario(&args.scenario)?;
    if args.open_loop {
        if let Some(c) = &mut scenario.controller {
            c.enabled = false;
        }
    }
    let prepared = simulate::prepare(&model, &scenario)?;
    for w in prepared.warnings() {
        eprintln!("warning: {w}");
    }
    if !args.quiet {
        for line in prepared.controller_summary() {
            eprintln!("{line}");
        }
    }
    let bar = progress_bar(!args.quiet && std::io::stderr().is_terminal());
    let mut progress = |fraction: f64| bar.set_position((fraction * 1000.0).round() as u64);
    // The CSV is formatted as the rows come, on a second thread when there is a
    // second core (the same text as `to_csv`); it is written below, atomically, only if the run succeeds.
    let mut csv = None;
    let rows = prepared.output_rows();
    let result = prepared.run_with_rows(&mut progress, &mut |row| {
        csv.get_or_insert_with(|| CsvStream::new(row.len(), rows))
            .push(row)
    });
    bar.finish_and_clear();
    let result = result?;
    if !args.quiet {
        eprintln!(
            "{} steps ({} per output step), {} factorizations; highest mode {:.1} Hz",
            result.steps, result.substeps, result.factorizations, result.highest_mode_hz
        );
    }
    let names: Vec<&str> = result.names.iter().map(String::as_str).collect();
    // Should the formatter thread have failed, the table is written from the result.
    let text = csv
        .unwrap_or_else(|| CsvStream::new(names.len(), 0))
        .finish(&names)
        .unwrap_or_else(|| {
            let columns: Vec<&[f64]> = result.columns.iter().map(Vec::as_slice).collect();
            to_csv(&names, &columns)
        });
    if let Some(plot) = &args.plot {
        let title = format!("{}: {}", model.name, args.scenario.display());
        rotordrive::report::history::time_histories(plot, &title, &result.names, &result.columns)
            .map_err(|e| CliError::Plot(e.to_string()))?;
    }
    emit(args.output.as_deref(), &text)?;
    for ev in &result.events {
        eprintln!(
            "freewheel on shaft `{}` {} at t = {} s",
            model.shafts[ev.shaft].name,
            if ev.engaged { "engaged" } else { "released" },
            ev.time
        );
    }
    for note in &result.engine_events {
        eprintln!(
            "engine `{}` {} at t = {} s",
            note.engine, note.what, note.time
        );
    }
    Ok(())
}

/// Progress in tenths of a percent with the time left, on stderr; hidden unless `shown`
/// (a terminal, not `--quiet`). indicatif redraws at most 20 times a second.
fn progress_bar(shown: bool) -> ProgressBar {
    if !shown {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("[{bar:50}] {percent:>3} %  {elapsed} elapsed, {eta} left")
    {
        bar.set_style(style.progress_chars("#> "));
    }
    bar
}
