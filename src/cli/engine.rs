//! `rotordrive engine FILE`: design point, steady operating line, governed
//! load-step transient and linear model of a turboshaft engine data file.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rotordrive::engine::control::FuelSchedule;
use rotordrive::engine::linear::{self, linearize};
use rotordrive::engine::steady::{self, OperatingPoint};
use rotordrive::engine::transient::{self, Fueling, LoadStep, TransientParams, TransientResult};
use rotordrive::engine::{load_engine_file, Engine, EngineError};
use rotordrive::signal::number::number_text;
use serde_json::{json, Value};

use super::output::{emit, CliError};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum EngineFormat {
    Table,
    Json,
    Csv,
}

/// Arguments of `engine`.
#[derive(Args, Debug)]
pub struct EngineArgs {
    /// Engine data file (TOML, docs/engine.md).
    pub file: PathBuf,
    /// The design point, matched through the maps at the design fuel flow.
    #[arg(long, conflicts_with_all = ["steady", "transient", "linearize"])]
    pub design_point: bool,
    /// The steady operating line (power turbine at design speed).
    #[arg(long, conflicts_with_all = ["transient", "linearize"])]
    pub steady: bool,
    /// A load step on the power turbine, governed (or open loop with --fuel-step).
    #[arg(long, conflicts_with = "linearize")]
    pub transient: bool,
    /// The linear model (A, B, C, D) around the steady point at --load.
    #[arg(long)]
    pub linearize: bool,
    /// Steady: fuel flows in kg/s, comma separated (default: 40-110 % of design).
    #[arg(long, value_delimiter = ',', value_name = "KG_S")]
    pub fuel_flow: Vec<f64>,
    /// Transient: load demand before and after the step, fractions of design power.
    #[arg(long, value_delimiter = ',', default_values_t = [0.5, 0.8], value_name = "FROM,TO")]
    pub load_step: Vec<f64>,
    /// Transient: time of the step, s.
    #[arg(long, default_value_t = 1.0)]
    pub step_time: f64,
    /// Transient: run time, s.
    #[arg(long, default_value_t = 8.0)]
    pub duration: f64,
    /// Transient: integration step, s.
    #[arg(long, default_value_t = 0.001)]
    pub dt: f64,
    /// Transient: write every n-th step.
    #[arg(long, default_value_t = 10)]
    pub every: usize,
    /// Transient: no load-demand anticipation (speed feedback only).
    #[arg(long)]
    pub no_anticipation: bool,
    /// Transient: open loop, fuel steps from the initial steady flow to this one (kg/s) at --step-time.
    #[arg(long, value_name = "KG_S")]
    pub fuel_step: Option<f64>,
    /// Linearize: load (fraction of design power) of the operating point.
    #[arg(long, default_value_t = 1.0)]
    pub load: f64,
    /// Output format (transient: csv by default).
    #[arg(long, value_enum)]
    pub format: Option<EngineFormat>,
    /// Write the result to this file instead of standard output.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

impl From<EngineError> for CliError {
    fn from(e: EngineError) -> Self {
        CliError::Engine(e.to_string())
    }
}

/// Run the command.
pub fn run(args: &EngineArgs) -> Result<(), CliError> {
    let data = load_engine_file(&args.file)?;
    let engine = Engine::new(data)?;
    let text = if args.steady {
        steady_text(&engine, args)?
    } else if args.transient {
        transient_text(&engine, args)?
    } else if args.linearize {
        linear_text(&engine, args)?
    } else {
        design_text(&engine, args)?
    };
    emit(args.output.as_deref(), &text)
}

fn finite(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn rpm(w: f64) -> f64 {
    w * 60.0 / (2.0 * std::f64::consts::PI)
}

fn point_json(p: &OperatingPoint) -> Value {
    let s = &p.evaluation.stations;
    json!({
        "power_kw": finite(p.power / 1000.0),
        "pressure_ratio": finite(s.pressure_ratio),
        "gas_generator_rpm": finite(rpm(p.state.gas_generator_speed)),
        "power_turbine_rpm": finite(rpm(p.power_turbine_speed)),
        "fuel_flow_kg_s": finite(p.state.fuel_flow),
        "sfc_kg_per_kwh": finite(p.sfc),
        "air_flow_kg_s": finite(s.air_flow),
        "fuel_air_ratio": finite(s.fuel_air_ratio),
        "t3_k": finite(s.t3),
        "turbine_inlet_temperature_k": finite(p.state.combustor_temperature),
        "t45_k": finite(s.t45),
        "t5_k": finite(s.t5),
        "p3_kpa": finite(s.p3 / 1000.0),
        "p45_kpa": finite(s.p45 / 1000.0),
        "power_turbine_pressure_ratio": finite(s.power_turbine_pressure_ratio),
        "compressor_beta": finite(s.compressor_beta),
        "compressor_efficiency": finite(s.compressor_efficiency),
        "power_turbine_torque_nm": finite(p.evaluation.power_turbine_torque),
        "mass_balance": finite(p.mass_balance),
        "energy_balance": finite(p.energy_balance),
        "spool_balance": finite(p.spool_balance),
        "off_map": s.compressor_off_map.is_some() || s.power_turbine_off_map.is_some(),
    })
}

fn design_text(engine: &Engine, args: &EngineArgs) -> Result<String, CliError> {
    let d = &engine.design;
    let p = steady::operating_point(engine, d.state.fuel_flow, d.power_turbine_speed)?;
    let data = &engine.data.design;
    let mut v = point_json(&p);
    v["name"] = json!(engine.data.name);
    v["design_data"] = json!({
        "power_kw": data.power / 1000.0,
        "pressure_ratio": data.pressure_ratio,
        "gas_generator_rpm": rpm(data.gas_generator_speed),
        "power_turbine_rpm": rpm(data.power_turbine_speed),
        "turbine_inlet_temperature_k": data.turbine_inlet_temperature,
    });
    Ok(match args.format.unwrap_or(EngineFormat::Table) {
        EngineFormat::Json => format!("{v:#}\n"),
        EngineFormat::Csv => points_csv(&[p]),
        EngineFormat::Table => {
            let mut s = format!(
                "{}: design point matched through the maps at the design fuel flow\n\n",
                engine.data.name
            );
            for (label, key, unit, target) in [
                ("shaft power", "power_kw", "kW", Some(data.power / 1000.0)),
                (
                    "pressure ratio",
                    "pressure_ratio",
                    "-",
                    Some(data.pressure_ratio),
                ),
                (
                    "gas-generator speed",
                    "gas_generator_rpm",
                    "rpm",
                    Some(rpm(data.gas_generator_speed)),
                ),
                (
                    "power-turbine speed",
                    "power_turbine_rpm",
                    "rpm",
                    Some(rpm(data.power_turbine_speed)),
                ),
                (
                    "turbine inlet temperature",
                    "turbine_inlet_temperature_k",
                    "K",
                    Some(data.turbine_inlet_temperature),
                ),
                ("fuel flow", "fuel_flow_kg_s", "kg/s", None),
                ("air flow", "air_flow_kg_s", "kg/s", None),
                ("SFC", "sfc_kg_per_kwh", "kg/(kW h)", None),
                ("T45", "t45_k", "K", None),
                (
                    "power-turbine pressure ratio",
                    "power_turbine_pressure_ratio",
                    "-",
                    None,
                ),
            ] {
                let got = v[key].as_f64().unwrap_or(f64::NAN);
                let _ = match target {
                    Some(t) => writeln!(
                        s,
                        "{label:<30} {got:>12.4} {unit:<10} data {t:.4} ({:+.4} %)",
                        100.0 * (got - t) / t
                    ),
                    None => writeln!(s, "{label:<30} {got:>12.4} {unit}"),
                };
            }
            s
        }
    })
}

fn points_csv(points: &[OperatingPoint]) -> String {
    let mut s = String::from("fuel_flow_kg_s,power_kw,sfc_kg_per_kwh,gas_generator_rpm,pressure_ratio,air_flow_kg_s,t3_k,t4_k,t45_k,t5_k,compressor_beta,mass_balance,energy_balance\n");
    for p in points {
        let st = &p.evaluation.stations;
        let _ = writeln!(
            s,
            "{:.6},{:.3},{:.5},{:.1},{:.4},{:.5},{:.2},{:.2},{:.2},{:.2},{:.4},{:.2e},{:.2e}",
            p.state.fuel_flow,
            p.power / 1000.0,
            p.sfc,
            rpm(p.state.gas_generator_speed),
            st.pressure_ratio,
            st.air_flow,
            st.t3,
            p.state.combustor_temperature,
            st.t45,
            st.t5,
            st.compressor_beta,
            p.mass_balance,
            p.energy_balance
        );
    }
    s
}

fn steady_text(engine: &Engine, args: &EngineArgs) -> Result<String, CliError> {
    let wf_d = engine.design.state.fuel_flow;
    let flows = if args.fuel_flow.is_empty() {
        (0..=7).map(|k| wf_d * (0.4 + 0.1 * k as f64)).collect()
    } else {
        args.fuel_flow.clone()
    };
    let points = steady::operating_line(engine, &flows)?;
    Ok(match args.format.unwrap_or(EngineFormat::Table) {
        EngineFormat::Json => format!(
            "{:#}\n",
            json!({ "name": engine.data.name, "points": points.iter().map(point_json).collect::<Vec<_>>() })
        ),
        EngineFormat::Csv => points_csv(&points),
        EngineFormat::Table => {
            let mut s = format!(
                "{}: steady operating line, power turbine at {:.0} rpm\n\n",
                engine.data.name,
                rpm(engine.design.power_turbine_speed)
            );
            s.push_str("fuel [kg/s]  power [kW]  SFC [kg/kWh]  N_g [rpm]  PR      W2 [kg/s]  T4 [K]   T45 [K]  beta\n");
            for p in &points {
                let st = &p.evaluation.stations;
                let _ = writeln!(s, "{:>11.5}  {:>10.1}  {:>12.4}  {:>9.0}  {:>6.3}  {:>9.4}  {:>7.1}  {:>7.1}  {:>5.3}", p.state.fuel_flow, p.power / 1000.0, p.sfc, rpm(p.state.gas_generator_speed), st.pressure_ratio, st.air_flow, p.state.combustor_temperature, st.t45, st.compressor_beta);
            }
            s
        }
    })
}

fn transient_text(engine: &Engine, args: &EngineArgs) -> Result<String, CliError> {
    let [before, after] = args.load_step[..] else {
        return Err(CliError::Usage(format!(
            "error: --load-step takes two fractions FROM,TO of design power, got {:?}",
            args.load_step
        )));
    };
    let load = LoadStep {
        before,
        after,
        at: args.step_time,
    };
    let fueling = match args.fuel_step {
        Some(after) => {
            let start = steady::operating_point_at_power(
                engine,
                load.before * engine.design.power,
                engine.design.power_turbine_speed,
            )?;
            Fueling::Schedule(FuelSchedule::Step {
                before: start.state.fuel_flow,
                after,
                at: args.step_time,
            })
        }
        None => Fueling::Governed {
            anticipation: !args.no_anticipation,
        },
    };
    let params = TransientParams {
        duration: args.duration,
        dt: args.dt,
        load,
        fueling,
        output_every: args.every,
    };
    let result = transient::simulate(engine, &params)?;
    let summary = summary_json(&result);
    if let Some(reason) = &result.stopped {
        eprintln!("warning: the run stopped early {reason}");
    }
    Ok(match args.format.unwrap_or(EngineFormat::Csv) {
        EngineFormat::Json => format!("{:#}\n", summary),
        EngineFormat::Table => format!(
            "{}\n",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        ),
        EngineFormat::Csv => {
            let mut s = String::from("time_s,power_turbine_rpm,gas_generator_rpm,fuel_flow_kg_s,fuel_command_kg_s,load_demand,shaft_power_kw,load_power_kw,t4_k,t45_k,pressure_ratio,compressor_beta,fuel_control\n");
            for r in &result.samples {
                let _ = writeln!(
                    s,
                    "{:.4},{:.2},{:.1},{:.6},{:.6},{:.4},{:.3},{:.3},{:.2},{:.2},{:.4},{:.4},{}",
                    r.time,
                    rpm(r.power_turbine_speed),
                    rpm(r.state.gas_generator_speed),
                    r.state.fuel_flow,
                    r.fuel_command,
                    r.demand,
                    r.shaft_power / 1000.0,
                    r.load_power / 1000.0,
                    r.state.combustor_temperature,
                    r.t45,
                    r.pressure_ratio,
                    r.beta,
                    r.limiter.name()
                );
            }
            for e in &result.events {
                eprintln!(
                    "event: {} from {:.3} s to {}",
                    e.kind.name(),
                    e.start,
                    e.end.map_or("the end".into(), |t| format!("{t:.3} s"))
                );
            }
            let r = &result.response;
            eprintln!(
                "response: peak speed deviation {:+.3} % at {:.3} s after the step, recovery (within 0.5 %) {}, fuel {:.5} -> peak {:.5} -> {:.5} kg/s",
                100.0 * r.peak_speed_deviation, r.peak_time, r.recovery_time.map_or("not reached".into(), |t| format!("{t:.3} s")), r.fuel_initial, r.fuel_peak, r.fuel_final
            );
            s
        }
    })
}

fn summary_json(result: &TransientResult) -> Value {
    let r = &result.response;
    json!({
        "peak_speed_deviation": finite(r.peak_speed_deviation),
        "peak_time_s": finite(r.peak_time),
        "recovery_time_s": r.recovery_time.map_or(Value::Null, finite),
        "final_speed_deviation": finite(r.final_speed_deviation),
        "fuel_initial_kg_s": finite(r.fuel_initial),
        "fuel_peak_kg_s": finite(r.fuel_peak),
        "fuel_final_kg_s": finite(r.fuel_final),
        "t45_peak_k": finite(r.t45_peak),
        "stopped": result.stopped,
        "events": result.events.iter().map(|e| json!({"kind": e.kind.name(), "start_s": e.start, "end_s": e.end})).collect::<Vec<_>>(),
    })
}

fn linear_text(engine: &Engine, args: &EngineArgs) -> Result<String, CliError> {
    if !(args.load > 0.0 && args.load <= transient::MAX_LOAD_DEMAND) {
        return Err(CliError::Usage(format!(
            "error: --load {} must lie in (0, {}] of design power",
            number_text(args.load),
            transient::MAX_LOAD_DEMAND
        )));
    }
    let op = steady::operating_point_at_power(
        engine,
        args.load * engine.design.power,
        engine.design.power_turbine_speed,
    )?;
    let lin = linearize(engine, &op)?;
    let v = json!({
        "states": linear::STATES, "inputs": linear::INPUTS, "outputs": linear::OUTPUTS,
        "a": lin.a, "b": lin.b, "c": lin.c, "d": lin.d,
        "eigenvalues": lin.eigenvalues.iter().map(|(re, im)| json!({"re": re, "im": im})).collect::<Vec<_>>(),
        "operating_point": point_json(&op),
    });
    Ok(format!("{v:#}\n"))
}
