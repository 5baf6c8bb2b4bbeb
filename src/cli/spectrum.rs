//! `rotordrive spectrum FILE.csv --column NAME`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::signal::{
    amplitude_spectrum, find_peaks, select_time_range, uniform_step, PeakInterpolation,
    PeakOptions, SignalError, Spectrum, Table, Window, DEFAULT_STEP_TOLERANCE,
};
use rotordrive::units::{parse_quantity, Quantity};
use serde_json::json;

use super::output::{emit, in_file, read_input, refuse_overwriting_input, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Table,
    Json,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum WindowArg {
    Hann,
    None,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum InterpolationArg {
    /// Bin frequency and amplitude.
    None,
    /// Parabola through three bins.
    Parabolic,
    /// Exact for one tone with the chosen window.
    Matched,
}

/// Arguments of `spectrum`.
#[derive(Args, Debug)]
pub struct SpectrumArgs {
    /// CSV file with a `time` column (as written by `simulate`).
    pub file: PathBuf,
    /// Column to analyse.
    #[arg(long)]
    pub column: String,
    /// Start of the analysed time range, s (inclusive).
    #[arg(long, value_name = "T0")]
    pub from: Option<f64>,
    /// End of the analysed time range, s (inclusive).
    #[arg(long, value_name = "T1")]
    pub to: Option<f64>,
    /// Window applied before the FFT (its coherent gain is corrected).
    #[arg(long, value_enum, default_value = "hann")]
    pub window: WindowArg,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Rotor speed for n/rev labels of the peaks: rad/s, or a unit string ("4.3 Hz", "258 rpm").
    #[arg(long, value_name = "SPEED")]
    pub rotor_speed: Option<String>,
    /// Keep peaks at least this fraction of the highest peak.
    #[arg(long, default_value_t = 0.1)]
    pub threshold: f64,
    /// Keep at most this many peaks.
    #[arg(long)]
    pub max_peaks: Option<usize>,
    /// Sub-bin refinement of peak frequency and amplitude.
    #[arg(long, value_enum, default_value = "matched")]
    pub interpolation: InterpolationArg,
    /// Name of the time column.
    #[arg(long, default_value = "time")]
    pub time_column: String,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Compute and print the spectrum.
pub fn run(args: &SpectrumArgs) -> Result<(), CliError> {
    refuse_overwriting_input(&args.file, args.output.as_deref())?;
    let label = args.file.display().to_string();
    let table = Table::parse(&label, &read_input(&args.file)?)?;
    let t = table.column(&args.time_column)?;
    let x = table.column(&args.column)?;
    let signal = in_file(&label);
    // The time step needs two samples; the time-range selection alone would ask
    // for one, and a header-only file was told "at least 1 are needed".
    if t.len() < 2 {
        return Err(signal(SignalError::TooShort {
            len: t.len(),
            min: 2,
        }));
    }
    let range = select_time_range(
        t,
        args.from.unwrap_or(f64::NEG_INFINITY),
        args.to.unwrap_or(f64::INFINITY),
    )
    .map_err(&signal)?;
    let (t, x) = (&t[range.clone()], &x[range]);
    let dt = uniform_step(t, DEFAULT_STEP_TOLERANCE).map_err(&signal)?;
    let window = match args.window {
        WindowArg::Hann => Window::Hann,
        WindowArg::None => Window::Rectangular,
    };
    let spectrum = amplitude_spectrum(x, dt, window).map_err(&signal)?;
    let rotor_hz = match &args.rotor_speed {
        None => None,
        Some(s) => Some(rotor_hz(s)?),
    };
    let options = PeakOptions {
        threshold: args.threshold,
        interpolation: match args.interpolation {
            InterpolationArg::None => PeakInterpolation::None,
            InterpolationArg::Parabolic => PeakInterpolation::Parabolic,
            InterpolationArg::Matched => PeakInterpolation::Matched,
        },
        max_peaks: args.max_peaks,
        rotor_hz,
    };
    let peaks = find_peaks(&spectrum, &options).map_err(&signal)?;
    let text = match args.format {
        Format::Json => format!("{:#}\n", to_json(&spectrum, &peaks, rotor_hz)),
        Format::Table => to_table(&args.column, &spectrum, &peaks),
    };
    emit(args.output.as_deref(), &text)
}

fn rotor_hz(text: &str) -> Result<f64, CliError> {
    let omega = match text.trim().parse::<f64>() {
        Ok(v) => v,
        Err(_) => parse_quantity(text, Quantity::AngularSpeed)
            .map_err(|e| CliError::Usage(format!("error: --rotor-speed {text}: {e}")))?,
    };
    if !(omega.is_finite() && omega > 0.0) {
        return Err(CliError::Usage(format!(
            "error: --rotor-speed {text} must be a positive speed (rad/s, or e.g. \"4.3 Hz\")"
        )));
    }
    Ok(omega / (2.0 * std::f64::consts::PI))
}

fn to_json(
    s: &Spectrum,
    peaks: &[rotordrive::signal::Peak],
    rotor_hz: Option<f64>,
) -> serde_json::Value {
    let peaks: Vec<serde_json::Value> = peaks
        .iter()
        .map(|p| {
            let mut v = json!({"frequency_hz": p.frequency, "amplitude": p.amplitude});
            if let Some(o) = p.order {
                v["order"] = json!(o.order);
                v["nearest_order"] = json!(o.nearest);
                v["order_deviation_hz"] = json!(o.deviation_hz);
            }
            v
        })
        .collect();
    let mut v = json!({
        "resolution_hz": s.resolution,
        "samples": s.samples,
        "step_s": s.dt,
        "window": s.window.name(),
        "peaks": peaks,
        "frequencies_hz": s.frequencies,
        "amplitudes": s.amplitudes,
    });
    if let Some(hz) = rotor_hz {
        v["rotor_hz"] = json!(hz);
    }
    v
}

fn to_table(column: &str, s: &Spectrum, peaks: &[rotordrive::signal::Peak]) -> String {
    use rotordrive::report::number::{sig, table};
    let mut out = format!(
        "amplitude spectrum of `{column}`: {} samples, step {} s, window {}, resolution {} Hz\n\n",
        s.samples,
        sig(s.dt, 6),
        s.window.name(),
        sig(s.resolution, 6)
    );
    let rows: Vec<Vec<String>> = peaks
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let order = p.order.map_or(String::new(), |o| {
                format!("{}/rev ({:+} Hz)", o.nearest, sig(o.deviation_hz, 3))
            });
            vec![
                (i + 1).to_string(),
                sig(p.frequency, 6),
                sig(p.amplitude, 6),
                order,
            ]
        })
        .collect();
    out.push_str(&table(
        &["peak", "frequency [Hz]", "amplitude", "nearest order"],
        &rows,
        &[true, true, true, false],
    ));
    out
}
