//! The engine data file (TOML, docs/engine.md): design point, component maps
//! (CSV files relative to the engine file), spools, combustor, governor and
//! limits. Read with source spans; every problem is reported at once.

use std::path::Path;

use toml::de::{DeTable, DeValue};

use super::error::EngineError;
use super::maps::{CompressorMap, TurbineMap};
use crate::input::fields::{number_of, parse_document, Fields, Sink};
use crate::input::SourceFile;
use crate::text::sig;
use crate::units::Quantity;

/// Ambient (compressor inlet) conditions.
#[derive(Clone, Debug, PartialEq)]
pub struct Ambient {
    /// Total temperature, K.
    pub temperature: f64,
    /// Total pressure, Pa.
    pub pressure: f64,
}

/// Published design point the engine is sized to.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignData {
    /// Compressor total pressure ratio.
    pub pressure_ratio: f64,
    /// Gas-generator speed, rad/s.
    pub gas_generator_speed: f64,
    /// Power-turbine speed, rad/s.
    pub power_turbine_speed: f64,
    /// Power-turbine shaft power after friction, W.
    pub power: f64,
    /// Gas-generator turbine inlet (combustor exit) temperature, K.
    pub turbine_inlet_temperature: f64,
}

/// Compressor: map and where the design point sits on it.
#[derive(Clone, Debug, PartialEq)]
pub struct CompressorData {
    /// The map (map units).
    pub map: CompressorMap,
    /// Map speed of the design point.
    pub map_design_speed: f64,
    /// Beta of the design point.
    pub map_design_beta: f64,
    /// Isentropic efficiency at the design point.
    pub efficiency: f64,
}

/// Combustor.
#[derive(Clone, Debug, PartialEq)]
pub struct CombustorData {
    /// Gas volume, m^3 (mass and energy accumulate in it).
    pub volume: f64,
    /// Total pressure loss as a fraction of the inlet pressure.
    pub pressure_loss: f64,
    /// Combustion efficiency.
    pub efficiency: f64,
    /// Fuel lower heating value, J/kg.
    pub heating_value: f64,
    /// Lean flame-out limit of the fuel-air ratio.
    pub lean_limit: f64,
}

/// Free power turbine: map and design point on it.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerTurbineData {
    /// The map (map units).
    pub map: TurbineMap,
    /// Map speed of the design point.
    pub map_design_speed: f64,
    /// Map pressure ratio of the design point.
    pub map_design_pressure_ratio: f64,
    /// Isentropic efficiency at the design point.
    pub efficiency: f64,
    /// Power-turbine exit total pressure over ambient pressure.
    pub exhaust_pressure_ratio: f64,
}

/// Spool inertias and friction.
#[derive(Clone, Debug, PartialEq)]
pub struct SpoolData {
    /// Gas-generator polar inertia, kg m^2.
    pub gas_generator_inertia: f64,
    /// Power-turbine rotor polar inertia, kg m^2 (drive train not included).
    pub power_turbine_inertia: f64,
    /// Gas-generator bearing friction at design, fraction of compressor power.
    pub gas_generator_friction: f64,
    /// Power-turbine friction at design, fraction of its gross power.
    pub power_turbine_friction: f64,
}

/// Fuel control: actuator, isochronous power-turbine governor and fuel limits.
#[derive(Clone, Debug, PartialEq)]
pub struct GovernorData {
    /// Fuel metering first-order lag, s.
    pub actuator_time_constant: f64,
    /// Fuel change (fraction of design fuel flow) per unit relative speed error.
    pub proportional_gain: f64,
    /// Integral gain, 1/s, same units.
    pub integral_gain: f64,
    /// Temperature limiter: fuel fraction per unit relative over-temperature.
    pub temperature_limiter_gain: f64,
    /// Gas-generator speed limiter: fuel fraction per unit relative over-speed.
    pub speed_limiter_gain: f64,
    /// Acceleration limit: (corrected gas-generator speed fraction, (Wf/P3)/(Wf/P3)_design).
    pub acceleration_limit: Vec<(f64, f64)>,
    /// Deceleration limit, same layout.
    pub deceleration_limit: Vec<(f64, f64)>,
    /// Load sharing (ECU torque matching): the governed-speed reference rises by this
    /// fraction per unit of the torque deficit against the most loaded engine (torques as
    /// fractions of design torque); 0 switches it off.
    pub load_sharing_gain: f64,
    /// Largest load-sharing rise of the governed-speed reference, fraction.
    pub load_sharing_authority: f64,
}

/// Limits reported as events (and acted on by the governor).
#[derive(Clone, Debug, PartialEq)]
pub struct LimitData {
    /// Power-turbine inlet temperature T45, K.
    pub power_turbine_inlet_temperature: f64,
    /// Gas-generator speed as a fraction of design.
    pub gas_generator_speed: f64,
    /// Power-turbine speed as a fraction of design (overspeed event).
    pub power_turbine_speed: f64,
}

/// Everything in an engine data file, in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineData {
    /// Name.
    pub name: String,
    /// Inlet conditions.
    pub ambient: Ambient,
    /// Design point.
    pub design: DesignData,
    /// Compressor.
    pub compressor: CompressorData,
    /// Combustor.
    pub combustor: CombustorData,
    /// Gas-generator turbine isentropic efficiency (choked nozzle flow).
    pub gas_generator_turbine_efficiency: f64,
    /// Power turbine.
    pub power_turbine: PowerTurbineData,
    /// Spools.
    pub spools: SpoolData,
    /// Fuel control.
    pub governor: GovernorData,
    /// Limits.
    pub limits: LimitData,
    /// Inertia of the driven load referred to the power-turbine shaft, kg m^2,
    /// for runs of the engine on its own (`rotordrive engine --transient`).
    pub load_inertia: f64,
}

const TOP: &[&str] = &[
    "name",
    "description",
    "source",
    "note",
    "ambient",
    "design",
    "compressor",
    "combustor",
    "gas_generator_turbine",
    "power_turbine",
    "spools",
    "governor",
    "limits",
    "load",
];

/// Read an engine data file and the maps it names.
pub fn load_engine_file(path: impl AsRef<Path>) -> Result<EngineData, EngineError> {
    let path = path.as_ref();
    let label = path.to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).map_err(|source| EngineError::Io {
        path: label.clone(),
        source,
    })?;
    parse_engine(&label, &text, path.parent().unwrap_or(Path::new("")))
}

/// What a section key holds.
enum Kind {
    /// A quantity > 0.
    Positive(Quantity),
    /// A fraction in [0, 1).
    Fraction,
    /// A number in (0, 1].
    Efficiency,
}

/// Read an engine file from text; maps are found relative to `dir`.
pub fn parse_engine(label: &str, text: &str, dir: &Path) -> Result<EngineData, EngineError> {
    let src = SourceFile::new(label, text);
    let doc = match parse_document(&src, "fix the TOML syntax at this point") {
        Ok(d) => d,
        Err(diagnostics) => return Err(EngineError::Data { diagnostics }),
    };
    let mut diags = Vec::new();
    let mut sink = Sink::without_parameters(&src, &mut diags);
    let mut top = Fields::new(&doc, 0..0, "engine file");
    let name = top
        .string(&mut sink, "name")
        .map(|n| n.0)
        .unwrap_or_else(|| {
            Path::new(label)
                .file_stem()
                .map_or("engine".into(), |s| s.to_string_lossy().into_owned())
        });
    for k in ["description", "source", "note"] {
        top.string(&mut sink, k);
    }
    let get =
        |sink: &mut Sink<'_>, section: &str, keys: &[(&str, Kind, Option<f64>)]| -> Vec<f64> {
            let out: Vec<f64> = keys.iter().map(|k| k.2.unwrap_or(f64::NAN)).collect();
            let Some(v) = doc.get(section) else {
                if keys.iter().any(|k| k.2.is_none()) {
                    sink.error(
                        0..1,
                        None,
                        format!("the engine file has no [{section}] table"),
                        format!(
                            "add [{section}] with {}",
                            keys.iter().map(|k| k.0).collect::<Vec<_>>().join(", ")
                        ),
                    );
                }
                return out;
            };
            let DeValue::Table(t) = v.get_ref() else {
                sink.error(
                    v.span(),
                    None,
                    format!("`{section}` must be a table"),
                    format!("write [{section}]"),
                );
                return out;
            };
            let mut f = Fields::new(t, v.span(), format!("[{section}]"));
            let mut out = out;
            for (i, (key, kind, default)) in keys.iter().enumerate() {
                let value = match kind {
                    Kind::Positive(q) => f.positive(sink, key, *q).map(|x| x.0),
                    Kind::Fraction | Kind::Efficiency => f
                        .quantity(sink, key, Quantity::Dimensionless)
                        .and_then(|(x, span)| {
                            let ok = match kind {
                                Kind::Fraction => (0.0..1.0).contains(&x),
                                _ => x > 0.0 && x <= 1.0,
                            };
                            if !ok {
                                let range = if matches!(kind, Kind::Fraction) {
                                    "0 <= x < 1"
                                } else {
                                    "0 < x <= 1"
                                };
                                sink.error(
                                    span,
                                    Some(&format!("[{section}]")),
                                    format!("`{key}` = {} is outside {range}", sig(x, 4)),
                                    "give a fraction such as 0.05 or \"5 %\"",
                                );
                                return None;
                            }
                            Some(x)
                        }),
                };
                match value {
                    Some(x) => out[i] = x,
                    None if default.is_none() && !f.has(key) => {
                        f.missing(sink, key, format!("add {key} = ... (see docs/engine.md)"))
                    }
                    None => {}
                }
            }
            let mut known: Vec<&str> = keys.iter().map(|k| k.0).collect();
            known.extend(["source", "note"]);
            match section {
                "compressor" | "power_turbine" => known.push("map"),
                "governor" => known.extend(["acceleration_limit", "deceleration_limit"]),
                _ => {}
            }
            for k in ["source", "note"] {
                f.string(sink, k);
            }
            f.finish(sink, &known);
            out
        };
    use Kind::*;
    use Quantity as Q;
    let amb = get(
        &mut sink,
        "ambient",
        &[
            ("temperature", Positive(Q::Temperature), Some(288.15)),
            ("pressure", Positive(Q::Pressure), Some(101_325.0)),
        ],
    );
    let des = get(
        &mut sink,
        "design",
        &[
            ("pressure_ratio", Positive(Q::Dimensionless), None),
            ("gas_generator_speed", Positive(Q::AngularSpeed), None),
            ("power_turbine_speed", Positive(Q::AngularSpeed), None),
            ("power", Positive(Q::Power), None),
            ("turbine_inlet_temperature", Positive(Q::Temperature), None),
        ],
    );
    let comp = get(
        &mut sink,
        "compressor",
        &[
            ("map_design_speed", Positive(Q::Dimensionless), None),
            ("map_design_beta", Fraction, None),
            ("efficiency", Efficiency, None),
        ],
    );
    let comb = get(
        &mut sink,
        "combustor",
        &[
            ("volume", Positive(Q::Volume), None),
            ("pressure_loss", Fraction, None),
            ("efficiency", Efficiency, None),
            ("fuel_heating_value", Positive(Q::SpecificEnergy), None),
            ("lean_limit", Fraction, None),
        ],
    );
    let hpt = get(
        &mut sink,
        "gas_generator_turbine",
        &[("efficiency", Efficiency, None)],
    );
    let pt = get(
        &mut sink,
        "power_turbine",
        &[
            ("map_design_speed", Positive(Q::Dimensionless), None),
            (
                "map_design_pressure_ratio",
                Positive(Q::Dimensionless),
                None,
            ),
            ("efficiency", Efficiency, None),
            ("exhaust_pressure_ratio", Positive(Q::Dimensionless), None),
        ],
    );
    let sp = get(
        &mut sink,
        "spools",
        &[
            ("gas_generator_inertia", Positive(Q::Inertia), None),
            ("power_turbine_inertia", Positive(Q::Inertia), None),
            ("gas_generator_friction", Fraction, None),
            ("power_turbine_friction", Fraction, None),
        ],
    );
    let gov = get(
        &mut sink,
        "governor",
        &[
            ("fuel_actuator_time_constant", Positive(Q::Time), None),
            ("proportional_gain", Positive(Q::Dimensionless), None),
            ("integral_gain", Positive(Q::Dimensionless), None),
            ("temperature_limiter_gain", Positive(Q::Dimensionless), None),
            ("speed_limiter_gain", Positive(Q::Dimensionless), None),
            ("load_sharing_gain", Fraction, Some(0.0)),
            ("load_sharing_authority", Fraction, Some(0.0)),
        ],
    );
    let lim = get(
        &mut sink,
        "limits",
        &[
            (
                "power_turbine_inlet_temperature",
                Positive(Q::Temperature),
                None,
            ),
            ("gas_generator_speed", Positive(Q::Dimensionless), None),
            ("power_turbine_speed", Positive(Q::Dimensionless), None),
        ],
    );
    let load = get(
        &mut sink,
        "load",
        &[("inertia", Positive(Q::Inertia), Some(0.0))],
    );
    let accel = schedule(&mut sink, &doc, "acceleration_limit");
    let decel = schedule(&mut sink, &doc, "deceleration_limit");
    if des[0] <= 1.0 {
        sink.error(
            span_of(&doc, "design", "pressure_ratio"),
            Some("[design]"),
            format!("`pressure_ratio` = {} must exceed 1", sig(des[0], 4)),
            "give the compressor total pressure ratio, e.g. 17.5",
        );
    }
    let comp_map = map_path(&mut sink, &doc, "compressor");
    let pt_map = map_path(&mut sink, &doc, "power_turbine");
    for key in TOP {
        top.raw(key);
    }
    top.finish(&mut sink, TOP);
    if let (Some(a), Some(d)) = (&accel, &decel) {
        for &(s, lo) in d {
            let hi = interpolate(a, s);
            if lo >= hi {
                sink.error(span_of(&doc, "governor", "deceleration_limit"), Some("[governor]"), format!("deceleration limit {lo} at speed {s} is not below the acceleration limit {hi:.4}"), "the deceleration schedule must lie below the acceleration schedule at every speed");
            }
        }
    }
    if !diags.is_empty() {
        return Err(EngineError::Data { diagnostics: diags });
    }
    let (Some(comp_map), Some(pt_map), Some(accel), Some(decel)) = (comp_map, pt_map, accel, decel)
    else {
        unreachable!("missing values are reported as diagnostics")
    };
    let comp_map = CompressorMap::from_file(&dir.join(comp_map).to_string_lossy())?;
    let pt_map = TurbineMap::from_file(&dir.join(pt_map).to_string_lossy())?;
    Ok(EngineData {
        name,
        ambient: Ambient {
            temperature: amb[0],
            pressure: amb[1],
        },
        design: DesignData {
            pressure_ratio: des[0],
            gas_generator_speed: des[1],
            power_turbine_speed: des[2],
            power: des[3],
            turbine_inlet_temperature: des[4],
        },
        compressor: CompressorData {
            map: comp_map,
            map_design_speed: comp[0],
            map_design_beta: comp[1],
            efficiency: comp[2],
        },
        combustor: CombustorData {
            volume: comb[0],
            pressure_loss: comb[1],
            efficiency: comb[2],
            heating_value: comb[3],
            lean_limit: comb[4],
        },
        gas_generator_turbine_efficiency: hpt[0],
        power_turbine: PowerTurbineData {
            map: pt_map,
            map_design_speed: pt[0],
            map_design_pressure_ratio: pt[1],
            efficiency: pt[2],
            exhaust_pressure_ratio: pt[3],
        },
        spools: SpoolData {
            gas_generator_inertia: sp[0],
            power_turbine_inertia: sp[1],
            gas_generator_friction: sp[2],
            power_turbine_friction: sp[3],
        },
        governor: GovernorData {
            actuator_time_constant: gov[0],
            proportional_gain: gov[1],
            integral_gain: gov[2],
            temperature_limiter_gain: gov[3],
            speed_limiter_gain: gov[4],
            load_sharing_gain: gov[5],
            load_sharing_authority: gov[6],
            acceleration_limit: accel,
            deceleration_limit: decel,
        },
        limits: LimitData {
            power_turbine_inlet_temperature: lim[0],
            gas_generator_speed: lim[1],
            power_turbine_speed: lim[2],
        },
        load_inertia: load[0],
    })
}

/// Linear interpolation in a (x, y) table with constant extrapolation.
pub fn interpolate(table: &[(f64, f64)], x: f64) -> f64 {
    let n = table.len();
    if x <= table[0].0 {
        return table[0].1;
    }
    if x >= table[n - 1].0 {
        return table[n - 1].1;
    }
    let i = table.iter().position(|p| p.0 > x).unwrap_or(n - 1) - 1;
    let (a, b) = (table[i], table[i + 1]);
    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
}

fn span_of(doc: &DeTable<'_>, section: &str, key: &str) -> std::ops::Range<usize> {
    match doc.get(section).map(|v| v.get_ref()) {
        Some(DeValue::Table(t)) => t.get(key).map_or(0..1, |v| v.span()),
        _ => 0..1,
    }
}

fn map_path(sink: &mut Sink<'_>, doc: &DeTable<'_>, section: &str) -> Option<String> {
    let Some(DeValue::Table(t)) = doc.get(section).map(|v| v.get_ref()) else {
        return None;
    };
    match t.get("map").map(|v| (v.get_ref(), v.span())) {
        Some((DeValue::String(s), _)) => Some(s.to_string()),
        Some((_, span)) => {
            sink.error(
                span,
                Some(&format!("[{section}]")),
                "`map` must be a string",
                "write map = \"file.csv\" (relative to this file)",
            );
            None
        }
        None => {
            sink.error(
                span_of(doc, section, ""),
                Some(&format!("[{section}]")),
                "`map` is missing",
                "add map = \"<CSV file relative to this file>\"",
            );
            None
        }
    }
}

/// `[[speed, value], ...]` under [governor], speeds strictly rising, values > 0.
fn schedule(sink: &mut Sink<'_>, doc: &DeTable<'_>, key: &str) -> Option<Vec<(f64, f64)>> {
    let Some(DeValue::Table(t)) = doc.get("governor").map(|v| v.get_ref()) else {
        return None;
    };
    let help = format!("write {key} = [[0.6, 1.5], [1.0, 1.2]] (corrected gas-generator speed fraction, (Wf/P3)/(Wf/P3)_design), speeds rising");
    let Some(v) = t.get(key) else {
        sink.error(
            span_of(doc, "governor", ""),
            Some("[governor]"),
            format!("`{key}` is missing"),
            help,
        );
        return None;
    };
    let mut out = Vec::new();
    let ok = match v.get_ref() {
        DeValue::Array(items) => items.iter().all(|item| match item.get_ref() {
            DeValue::Array(pair) if pair.len() == 2 => {
                match (number_of(pair[0].get_ref()), number_of(pair[1].get_ref())) {
                    (Some(x), Some(y)) if x.is_finite() && y.is_finite() && y > 0.0 => {
                        out.push((x, y));
                        true
                    }
                    _ => false,
                }
            }
            _ => false,
        }),
        _ => false,
    };
    if !ok || out.is_empty() || out.windows(2).any(|w| w[1].0 <= w[0].0) {
        sink.error(
            v.span(),
            Some("[governor]"),
            format!("`{key}` is not a table of [speed, positive value] pairs with rising speed"),
            help,
        );
        return None;
    }
    Some(out)
}
