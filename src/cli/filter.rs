//! `rotordrive filter FILE.csv --column NAME --lowpass HZ --output OUT.csv`.

use std::path::PathBuf;

use clap::Args;
use rotordrive::signal::{
    butter, sosfilt, sosfiltfilt, to_csv, uniform_step, Band, Table, DEFAULT_STEP_TOLERANCE,
};

use super::output::{emit, in_file, read_input, refuse_overwriting_input, CliError};

/// Arguments of `filter`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("band").required(true).args(["lowpass", "highpass", "bandstop", "bandpass"])))]
pub struct FilterArgs {
    /// CSV file with a `time` column (as written by `simulate`).
    pub file: PathBuf,
    /// Column to filter.
    #[arg(long)]
    pub column: String,
    /// Butterworth low-pass with this -3 dB cut-off, Hz.
    #[arg(long, value_name = "HZ")]
    pub lowpass: Option<f64>,
    /// Butterworth high-pass with this -3 dB cut-off, Hz.
    #[arg(long, value_name = "HZ")]
    pub highpass: Option<f64>,
    /// Butterworth band-stop between these -3 dB edges, Hz.
    #[arg(long, num_args = 2, value_names = ["LOW_HZ", "HIGH_HZ"])]
    pub bandstop: Option<Vec<f64>>,
    /// Butterworth band-pass between these -3 dB edges, Hz.
    #[arg(long, num_args = 2, value_names = ["LOW_HZ", "HIGH_HZ"])]
    pub bandpass: Option<Vec<f64>>,
    /// Filter order (band filters have twice as many poles, as in scipy).
    #[arg(long, default_value_t = 4)]
    pub order: usize,
    /// Forward-backward filtering (scipy.signal.sosfiltfilt): zero phase, squared magnitude.
    #[arg(long)]
    pub zero_phase: bool,
    /// Name of the time column.
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// Output CSV: time, the input column and `<column>.filtered`.
    #[arg(long, short)]
    pub output: PathBuf,
}

/// Filter the column and write the result.
pub fn run(args: &FilterArgs) -> Result<(), CliError> {
    refuse_overwriting_input(&args.file, Some(&args.output))?;
    let label = args.file.display().to_string();
    let table = Table::parse(&label, &read_input(&args.file)?)?;
    let t = table.column(&args.time_column)?;
    let x = table.column(&args.column)?;
    let signal = in_file(&label);
    let dt = uniform_step(t, DEFAULT_STEP_TOLERANCE).map_err(&signal)?;
    let band = match (args.lowpass, args.highpass, &args.bandstop, &args.bandpass) {
        (Some(f), _, _, _) => Band::Lowpass(f),
        (_, Some(f), _, _) => Band::Highpass(f),
        (_, _, Some(e), _) => Band::Bandstop(e[0], e[1]),
        (_, _, _, Some(e)) => Band::Bandpass(e[0], e[1]),
        _ => {
            return Err(CliError::Usage(
                "error: give one of --lowpass, --highpass, --bandstop, --bandpass".into(),
            ))
        }
    };
    let sos = butter(args.order, band, 1.0 / dt).map_err(&signal)?;
    let y = if args.zero_phase {
        sosfiltfilt(&sos, x).map_err(&signal)?
    } else {
        sosfilt(&sos, x).map_err(&signal)?
    };
    let filtered = format!("{}.filtered", args.column);
    let text = to_csv(
        &[args.time_column.as_str(), args.column.as_str(), &filtered],
        &[t, x, &y],
    );
    emit(Some(&args.output), &text)
}
