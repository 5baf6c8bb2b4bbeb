//! `rotordrive fit-drivetrain FILE`: the condensed J_DT, k_DT of seed 001 Table 4.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::analysis::condense::{fit_condensed, CondensedFit};
use rotordrive::analysis::Method;
use serde_json::json;

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FitFormat {
    Table,
    Json,
}

/// Arguments of `fit-drivetrain`.
#[derive(Args, Debug)]
pub struct FitArgs {
    /// Model file (TOML) with a rotor on a drive train.
    pub file: PathBuf,
    /// Rotor name (default: the first rotor).
    #[arg(long)]
    pub rotor: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: FitFormat,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Run the fit and print accumulated against fitted values.
pub fn run(args: &FitArgs) -> Result<(), CliError> {
    let model = rotordrive::input::load_file(&args.file)?;
    let index = match &args.rotor {
        None if model.rotors.is_empty() => {
            return Err(CliError::Usage(
                "error: the model has no [[rotor]]: a condensed drive train needs a rotor on a drive train".into(),
            ))
        }
        None => 0,
        Some(name) => model.rotors.iter().position(|r| &r.name == name).ok_or_else(|| {
            let names: Vec<&str> = model.rotors.iter().map(|r| r.name.as_str()).collect();
            CliError::Usage(format!(
                "error: no rotor `{name}` in the model; rotors: {}",
                names.join(", ")
            ))
        })?,
    };
    let fit = fit_condensed(&model, index).map_err(|e| CliError::Usage(format!("error: {e}")))?;
    let text = match args.format {
        FitFormat::Table => table(&model.rotors[index].name, &fit),
        FitFormat::Json => format!("{:#}\n", to_json(&model.rotors[index].name, &fit)),
    };
    emit(args.output.as_deref(), &text)
}

fn table(rotor: &str, f: &CondensedFit) -> String {
    format!(
        "condensed drive train below rotor `{rotor}` (referred to hub speed)\n\n\
         {:<22}{:>16}{:>16}\n\
         {:<22}{:>16.6e}{:>16.6e}\n\
         {:<22}{:>16.6e}{:>16.6e}\n\
         {:<22}{:>16.6}{:>16.6}\n\
         {:<22}{:>16.6}{:>16.6}\n\n\
         full model: RD_L1 {:.6} Hz, RD_L2 {:.6} Hz ({} Newton iterations, {})\n",
        "",
        "accumulated",
        "fitted",
        "J_DT [kg m^2]",
        f.accumulated.0,
        f.fitted.0,
        "k_DT [N m/rad]",
        f.accumulated.1,
        f.fitted.1,
        "RD_L1 [Hz]",
        f.accumulated_hz[0],
        f.fitted_hz[0],
        "RD_L2 [Hz]",
        f.accumulated_hz[1],
        f.fitted_hz[1],
        f.target_hz[0],
        f.target_hz[1],
        f.iterations,
        match f.method {
            Method::Tmm => "TMM",
            Method::Fem => "FEM: the rotor is preconed",
        }
    )
}

fn to_json(rotor: &str, f: &CondensedFit) -> serde_json::Value {
    json!({
        "rotor": rotor,
        "target_hz": {"rd_l1": f.target_hz[0], "rd_l2": f.target_hz[1]},
        "accumulated": {"j_dt": f.accumulated.0, "k_dt": f.accumulated.1,
                        "rd_l1_hz": f.accumulated_hz[0], "rd_l2_hz": f.accumulated_hz[1]},
        "fitted": {"j_dt": f.fitted.0, "k_dt": f.fitted.1,
                   "rd_l1_hz": f.fitted_hz[0], "rd_l2_hz": f.fitted_hz[1]},
        "iterations": f.iterations,
        "method": f.method.name(),
        "conventions": "J_DT, k_DT referred to the hub speed, whole rotor (not per blade)",
    })
}
