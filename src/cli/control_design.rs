//! `rotordrive control-design MODEL.toml --input NODE[,NODE..] [--speeds ..]`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::assembly::linear::linearize;
use rotordrive::assembly::linear::LinearizeError;
use rotordrive::control::drive_train::{schedule, DesignError, DesignSpec};
use rotordrive::report::linear as report;

use super::linearize::LinearArgs;
use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum DesignFormat {
    Table,
    Json,
}

/// Arguments of `control-design`.
#[derive(Args, Debug)]
pub struct ControlDesignArgs {
    #[command(flatten)]
    pub model: LinearArgs,
    /// Nodes whose speed follows the reference (default: the reference node).
    #[arg(long, value_delimiter = ',')]
    pub track: Vec<String>,
    /// Targeted elastic mode, 1 = lowest.
    #[arg(long, default_value_t = 1)]
    pub target_mode: usize,
    /// Weight on twice the targeted mode's energy.
    #[arg(long, default_value_t = 1.0)]
    pub target_weight: f64,
    /// Weight on twice every other elastic mode's energy.
    #[arg(long, default_value_t = 1e-3)]
    pub other_weight: f64,
    /// Weight on twice the rigid spin's kinetic energy.
    #[arg(long, default_value_t = 1e-2)]
    pub speed_weight: f64,
    /// R = r I on the input torques.
    #[arg(long, default_value_t = 1e-2)]
    pub input_weight: f64,
    /// Leave elastic modes above this multiple of the targeted frequency out of the design.
    #[arg(long, default_value_t = 10.0)]
    pub max_frequency_ratio: f64,
    /// One torque shared equally by all input nodes (u = 1 v).
    #[arg(long)]
    pub equal_torques: bool,
    /// Rotor speed ratios to design at (comma-separated, ascending).
    #[arg(long, value_delimiter = ',', default_value = "1.0")]
    pub speeds: Vec<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: DesignFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Design at every speed and print the schedule.
pub fn run(args: &ControlDesignArgs) -> Result<(), CliError> {
    let file = args.model.file.display().to_string();
    let fail = |e: DesignError| CliError::Control(format!("{file}: {e}"));
    let model = rotordrive::input::load_file(&args.model.file)?;
    let track_names = if args.track.is_empty() {
        vec![model.nodes[model.reference.node].name.clone()]
    } else {
        args.track.clone()
    };
    let mut tracked = Vec::new();
    for name in &track_names {
        let id = model.node_id(name).ok_or_else(|| {
            fail(DesignError::Linearize(LinearizeError::UnknownNode {
                role: "tracked",
                name: name.clone(),
                hint: String::new(),
            }))
        })?;
        tracked.push(id);
    }
    let spec = DesignSpec {
        target_mode: args.target_mode,
        target_weight: args.target_weight,
        other_weight: args.other_weight,
        speed_weight: args.speed_weight,
        input_weight: args.input_weight,
        equal_inputs: args.equal_torques,
        tracked,
        max_frequency_ratio: args.max_frequency_ratio,
    };
    let first = args.speeds.first().copied().unwrap_or(1.0);
    let params = args.model.params(first, &[]);
    let lin = linearize(&model, &params).map_err(|e| fail(e.into()))?;
    // Speeds that are not positive and finite are refused by `schedule`.
    let fastest = args
        .speeds
        .iter()
        .copied()
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold(first, f64::max);
    rotordrive::analysis::modes::check_rotor_speeds(&model, fastest)?;
    let points = schedule(&model, &params, &spec, &args.speeds).map_err(fail)?;
    let text = match args.format {
        DesignFormat::Json => format!("{:#}\n", report::design_to_json(&lin, &points)),
        DesignFormat::Table => report::design_to_table(&points),
    };
    emit(args.output.as_deref(), &text)
}
