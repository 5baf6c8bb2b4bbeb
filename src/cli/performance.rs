//! `rotordrive performance FILE`: power against rotor speed, optimum speed, maps.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::aero::condition::{SEA_LEVEL_DENSITY, SEA_LEVEL_SPEED_OF_SOUND};
use rotordrive::aero::{optimum_map, power_sweep, AeroError, ReferenceState, Settings};
use rotordrive::input::aero::load_aero_file;
use rotordrive::report::performance as report;
use rotordrive::signal::number::number_text;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum PerfFormat {
    Table,
    Json,
}

/// Arguments of `performance`.
#[derive(Args, Debug)]
pub struct PerformanceArgs {
    /// Model file (TOML) with a [[rotor]] and its [rotor.aero] table.
    pub file: PathBuf,
    /// Advance ratio at the reference speed, mu_ref (with --map: a range START:END:STEP).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: Option<String>,
    /// Blade loading at the reference speed, (C_T/sigma)_ref (with --map: a range START:END:STEP).
    #[arg(long, allow_hyphen_values = true)]
    pub blade_loading: Option<String>,
    /// Speed ratios Omega/Omega_ref as START:END:STEP.
    #[arg(long, default_value = "0.7:1.15:0.01")]
    pub speed: String,
    /// Map the optimum over a grid of (mu_ref, (C_T/sigma)_ref) (defaults: 0:0.38:0.02 and 0.04:0.135:0.005).
    #[arg(long)]
    pub map: bool,
    /// Air density, kg/m^3.
    #[arg(long, default_value_t = SEA_LEVEL_DENSITY)]
    pub density: f64,
    /// Speed of sound, m/s.
    #[arg(long, default_value_t = SEA_LEVEL_SPEED_OF_SOUND)]
    pub speed_of_sound: f64,
    /// Rotor to use, by name (default: the first with aerodynamics).
    #[arg(long)]
    pub rotor: Option<String>,
    /// Gauss points along the blade.
    #[arg(long, default_value_t = 20)]
    pub radial_points: usize,
    /// Azimuth steps per revolution.
    #[arg(long, default_value_t = 24)]
    pub azimuth_points: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: PerfFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Also draw the power curve (or the maps) to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Values of `START:END:STEP` (or a single number), end included.
fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    let usage = |why: &str| {
        CliError::Usage(format!(
            "error: --{flag} `{text}`: {why}; write a number or START:END:STEP, e.g. 0.7:1.15:0.01"
        ))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let nums: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>().map_err(|_| usage("not a number")))
        .collect::<Result<_, _>>()?;
    if nums.iter().any(|v| !v.is_finite()) {
        return Err(usage("values must be finite"));
    }
    match nums.as_slice() {
        [v] => Ok(vec![*v]),
        [a, b, s] => {
            if *s <= 0.0 || s.is_nan() || b < a {
                return Err(usage("needs START <= END and a positive STEP"));
            }
            let n = ((b - a) / s + 1e-9).floor() as usize + 1;
            if n > 10_000 {
                return Err(usage("more than 10000 values"));
            }
            Ok((0..n).map(|k| a + k as f64 * s).collect())
        }
        _ => Err(usage("expected one or three numbers")),
    }
}

fn check_values(flag: &str, values: &[f64], lo: f64, hi: f64) -> Result<(), CliError> {
    match values.iter().find(|v| !(lo..=hi).contains(*v)) {
        Some(v) => Err(CliError::Usage(format!(
            "error: --{flag} value {} is outside {lo}..{hi}",
            number_text(*v)
        ))),
        None => Ok(()),
    }
}

/// Run the sweep or the map and print it.
pub fn run(args: &PerformanceArgs) -> Result<(), CliError> {
    let speeds = parse_range("speed", &args.speed)?;
    check_values("speed", &speeds, 0.3, 2.0)?;
    // Earth's atmosphere: ISA density is 0.018 kg/m^3 at 30 km and 1.66 kg/m^3 at sea
    // level and -60 degC; the speed of sound sqrt(1.4 R T) is 269 m/s at 180 K and
    // 370 m/s at 340 K. Values far outside are typing errors the trim would only
    // report as a stall or a non-finite power.
    check_values("density", &[args.density], 0.01, 2.0)?;
    check_values("speed-of-sound", &[args.speed_of_sound], 250.0, 400.0)?;
    if !(4..=1000).contains(&args.radial_points) || !(8..=4096).contains(&args.azimuth_points) {
        return Err(CliError::Usage(
            "error: --radial-points must be 4..1000 and --azimuth-points 8..4096".into(),
        ));
    }
    let model = load_aero_file(&args.file)?;
    let named = match &args.rotor {
        Some(name) => model
            .rotors
            .iter()
            .find(|r| &r.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = model.rotors.iter().map(|r| r.name.as_str()).collect();
                CliError::Usage(format!(
                    "error: no rotor `{name}` with aerodynamics in the model; rotors: {}",
                    names.join(", ")
                ))
            })?,
        None => &model.rotors[0],
    };
    let rotor = &named.aero;
    let labels = report::Labels {
        model: &model.name,
        rotor: &named.name,
    };
    let settings = Settings {
        radial_points: args.radial_points,
        azimuth_points: args.azimuth_points,
        ..Settings::default()
    };
    let base = ReferenceState {
        omega_ref: model.reference_speed,
        mu_ref: 0.0,
        blade_loading_ref: 0.0,
        density: args.density,
        speed_of_sound: args.speed_of_sound,
    };
    let aero = |e: AeroError| CliError::Aero(e.to_string());
    let (text, svg) = if args.map {
        let mu = parse_range("mu", args.mu.as_deref().unwrap_or("0:0.38:0.02"))?;
        let bl = parse_range(
            "blade-loading",
            args.blade_loading.as_deref().unwrap_or("0.04:0.135:0.005"),
        )?;
        check_values("mu", &mu, 0.0, 0.5)?;
        check_values("blade-loading", &bl, 0.001, 0.3)?;
        let map = optimum_map(rotor, &base, &mu, &bl, &speeds, &settings);
        let text = match args.format {
            PerfFormat::Table => report::map_table(&labels, &map),
            PerfFormat::Json => format!("{:#}\n", report::map_json(&labels, &map, &speeds)),
        };
        (
            text,
            args.plot.as_ref().map(|_| report::map_svg(&labels, &map)),
        )
    } else {
        let single = |flag: &str, v: Option<&str>| -> Result<f64, CliError> {
            let v = v.ok_or_else(|| {
                CliError::Usage(format!("error: --{flag} is required (or give --map)"))
            })?;
            match parse_range(flag, v)?.as_slice() {
                [x] => Ok(*x),
                _ => Err(CliError::Usage(format!(
                    "error: --{flag} takes one value without --map"
                ))),
            }
        };
        let state = ReferenceState {
            mu_ref: single("mu", args.mu.as_deref())?,
            blade_loading_ref: single("blade-loading", args.blade_loading.as_deref())?,
            ..base
        };
        check_values("mu", &[state.mu_ref], 0.0, 0.5)?;
        check_values("blade-loading", &[state.blade_loading_ref], 0.001, 0.3)?;
        let sweep = power_sweep(rotor, &state, &speeds, &settings).map_err(aero)?;
        let text = match args.format {
            PerfFormat::Table => report::sweep_table(&labels, rotor, &sweep),
            PerfFormat::Json => format!("{:#}\n", report::sweep_json(&labels, rotor, &sweep)),
        };
        (
            text,
            args.plot
                .as_ref()
                .map(|_| report::sweep_svg(&labels, &sweep)),
        )
    };
    if let (Some(path), Some(svg)) = (&args.plot, svg) {
        if path.extension().and_then(|e| e.to_str()) != Some("svg") {
            return Err(CliError::Plot(format!(
                "cannot write the plot `{}`: give a file name ending in .svg",
                path.display()
            )));
        }
        emit(Some(path), &svg)?;
    }
    emit(args.output.as_deref(), &text)
}
