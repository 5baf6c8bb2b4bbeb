//! `rotordrive simulate SCENARIO [--output FILE.csv] [--plot FILE.svg]`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use clap::Args;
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
    let show = !args.quiet && std::io::stderr().is_terminal();
    let mut last = -1i64;
    let mut progress = |fraction: f64| {
        if !show {
            return;
        }
        let pct = (fraction * 100.0).floor() as i64;
        if pct != last {
            last = pct;
            let filled = (pct / 2) as usize;
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r[{:<50}] {pct:>3} %", "#".repeat(filled));
            let _ = err.flush();
        }
    };
    // The CSV is formatted as the rows come, on a second thread when there is a
    // second core (the same text as `to_csv`); it is written below, atomically, only if the run succeeds.
    let mut csv = None;
    let rows = prepared.output_rows();
    let result = prepared.run_with_rows(&mut progress, &mut |row| {
        csv.get_or_insert_with(|| CsvStream::new(row.len(), rows))
            .push(row)
    });
    if show {
        eprintln!();
    }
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
