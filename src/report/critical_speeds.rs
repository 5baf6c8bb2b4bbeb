//! Tables, JSON and CSV of bending critical speeds.

use serde_json::{json, Value};

use super::number::{sig, table};
use crate::analysis::critical_speeds::{CriticalSpeeds, Method};
use crate::model::drive_shaft::DriveShaft;

fn method_name(m: Method) -> String {
    match m {
        Method::Tmm => "tmm".to_string(),
        Method::Fem { elements_per_span } => format!("fem ({elements_per_span} elements per span)"),
    }
}

const RPM: f64 = 30.0 / std::f64::consts::PI;

/// One text table per shaft.
pub fn to_table(results: &[(&DriveShaft, CriticalSpeeds)]) -> String {
    let mut out = String::new();
    for (shaft, r) in results {
        out.push_str(&format!(
            "drive shaft `{}`: bending critical speeds by {} (length {} m, mass {} kg{})\n",
            r.shaft,
            method_name(r.method),
            sig(shaft.length(), 5),
            sig(shaft.total_mass(), 5),
            r.operating_speed
                .map(|w| format!(", operating speed {} rpm", sig(w * RPM, 5)))
                .unwrap_or_default()
        ));
        if r.rigid_body_modes > 0 {
            out.push_str(&format!(
                "{} zero-frequency (rigid-body) mode{} per plane, not listed\n",
                r.rigid_body_modes,
                if r.rigid_body_modes == 1 { "" } else { "s" }
            ));
        }
        out.push('\n');
        let rows: Vec<Vec<String>> = r
            .speeds
            .iter()
            .map(|c| {
                vec![
                    c.index.to_string(),
                    sig(c.rpm(), 6),
                    sig(c.omega, 6),
                    sig(c.frequency_hz(), 6),
                    c.speed_ratio.map_or("-".to_string(), |x| sig(x, 4)),
                ]
            })
            .collect();
        out.push_str(&table(
            &[
                "critical",
                "speed [rpm]",
                "[rad/s]",
                "whirl [Hz]",
                "operating/critical",
            ],
            &rows,
            &[true, true, true, true, true],
        ));
        out.push('\n');
    }
    out
}

/// JSON: `{"shafts": [{"name", "method", "length_m", "mass_kg", "rigid_body_modes",
/// "operating_speed_rpm", "critical_speeds": [{"index", "rpm", "rad_per_s", "frequency_hz",
/// "operating_over_critical"}]}]}`.
pub fn to_json(results: &[(&DriveShaft, CriticalSpeeds)]) -> Value {
    let shafts: Vec<Value> = results
        .iter()
        .map(|(shaft, r)| {
            let speeds: Vec<Value> = r
                .speeds
                .iter()
                .map(|c| {
                    json!({
                        "index": c.index,
                        "rpm": c.rpm(),
                        "rad_per_s": c.omega,
                        "frequency_hz": c.frequency_hz(),
                        "operating_over_critical": c.speed_ratio,
                    })
                })
                .collect();
            json!({
                "name": r.shaft,
                "method": method_name(r.method),
                "length_m": shaft.length(),
                "mass_kg": shaft.total_mass(),
                "rigid_body_modes": r.rigid_body_modes,
                "operating_speed_rpm": r.operating_speed.map(|w| w * RPM),
                "critical_speeds": speeds,
                "evaluations": {
                    "counts": r.evaluations.counts,
                    "determinants": r.evaluations.determinants,
                    "count_bisection_fallbacks": r.evaluations.fallbacks,
                },
            })
        })
        .collect();
    json!({ "shafts": shafts })
}

/// CSV: one row per critical speed.
pub fn to_csv(results: &[(&DriveShaft, CriticalSpeeds)]) -> String {
    let mut out = String::from("shaft,index,rpm,rad_per_s,frequency_hz,operating_over_critical\n");
    for (_, r) in results {
        for c in &r.speeds {
            out.push_str(&format!(
                "\"{}\",{},{:.10e},{:.10e},{:.10e},{}\n",
                r.shaft.replace('"', "\"\""),
                c.index,
                c.rpm(),
                c.omega,
                c.frequency_hz(),
                c.speed_ratio.map_or(String::new(), |x| format!("{x:.6e}"))
            ));
        }
    }
    out
}
