//! Fan plots: frequencies against rotor speed as a table, JSON, CSV and SVG.

use serde_json::{json, Value};

use super::chart::{Chart, Series, Stroke};
use super::number::{sig, table};
use crate::analysis::campbell::{Campbell, FanSolver};
use crate::analysis::tracking::Line;
use crate::model::Model;

fn kind(line: &Line) -> String {
    match (line.symmetry, line.blade_motion) {
        (Some(s), Some(b)) => format!("{} {}", s.name(), b.name()),
        _ => "drive train".to_string(),
    }
}

/// Crossings as a table, then the frequencies at the first, nominal and last speed.
pub fn to_table(model: &Model, c: &Campbell) -> String {
    let mut out = format!(
        "{}: fan plot over {} speeds, {:.4} to {:.4} x {} rad/s (1/rev = {} Hz at 100 %)\n\n",
        model.name,
        c.speed_ratio.len(),
        c.speed_ratio.first().copied().unwrap_or(0.0),
        c.speed_ratio.last().copied().unwrap_or(0.0),
        sig(model.reference.speed, 5),
        sig(c.reference_frequency_hz, 5)
    );
    let rows: Vec<Vec<String>> = c
        .crossings
        .iter()
        .map(|x| {
            let line = &c.lines[x.line];
            vec![
                format!("{}/rev", x.harmonic),
                line.label.clone(),
                kind(line),
                format!("{:.4}", x.speed_ratio),
                format!("{:.4}", x.frequency_hz),
            ]
        })
        .collect();
    out.push_str("crossings with n/rev:\n");
    out.push_str(&table(
        &["harmonic", "mode", "kind", "speed ratio", "frequency [Hz]"],
        &rows,
        &[false, false, false, true, true],
    ));
    out.push_str("\nmodes (frequency in Hz at the lowest, nominal and highest speed):\n");
    let nominal = nominal_index(c);
    let at = |l: &Line, i: usize| l.frequency_hz[i].map_or("-".to_string(), |f| format!("{f:.4}"));
    let last = c.speed_ratio.len().saturating_sub(1);
    let rows: Vec<Vec<String>> = c
        .lines
        .iter()
        .map(|l| {
            vec![
                l.label.clone(),
                kind(l),
                l.multiplicity.to_string(),
                at(l, 0),
                at(l, nominal),
                at(l, last),
            ]
        })
        .collect();
    let head = |i: usize| format!("x = {:.3}", c.speed_ratio[i]);
    let (h0, h1, h2) = (head(0), head(nominal), head(last));
    out.push_str(&table(
        &["mode", "kind", "multiplicity", &h0, &h1, &h2],
        &rows,
        &[false, false, true, true, true, true],
    ));
    out
}

fn nominal_index(c: &Campbell) -> usize {
    c.speed_ratio
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - 1.0).abs().total_cmp(&(b.1 - 1.0).abs()))
        .map_or(0, |(i, _)| i)
}

/// JSON: speeds, tracked modes and crossings.
pub fn to_json(model: &Model, c: &Campbell) -> Value {
    let lines: Vec<Value> = c
        .lines
        .iter()
        .map(|l| {
            json!({
                "label": l.label,
                "blade_motion": l.blade_motion.map(|b| b.name()),
                "rotor_symmetry": l.symmetry.map(|s| s.name()),
                "rotor": l.rotor.map(|r| model.rotors[r].name.clone()),
                "multiplicity": l.multiplicity,
                "frequency_hz": l.frequency_hz,
            })
        })
        .collect();
    let crossings: Vec<Value> = c
        .crossings
        .iter()
        .map(|x| {
            let l = &c.lines[x.line];
            json!({
                "speed_ratio": x.speed_ratio,
                "frequency_hz": x.frequency_hz,
                "harmonic": x.harmonic,
                "label": l.label,
                "blade_motion": l.blade_motion.map(|b| b.name()),
                "rotor_symmetry": l.symmetry.map(|s| s.name()),
            })
        })
        .collect();
    json!({
        "model": model.name,
        "reference": {
            "node": model.nodes[model.reference.node].name,
            "speed_rad_s": model.reference.speed,
        },
        "reference_frequency_hz": c.reference_frequency_hz,
        "conventions": "speed_ratio: rotor speed / reference speed; frequency_hz null where a mode is outside the selection at that speed; n/rev line: n * speed_ratio * reference_frequency_hz",
        "speed_ratio": c.speed_ratio,
        "harmonics": c.harmonics,
        "modes": lines,
        "crossings": crossings,
        "solver": solver_json(&c.solver),
    })
}

/// Which path computed the speeds, with its error bounds (docs/campbell.md).
fn solver_json(solver: &FanSolver) -> Value {
    match solver {
        FanSolver::Reduced(r) => json!({
            "kind": "reduced",
            "families": r.families.iter().map(|f| json!({
                "name": f.name,
                "order": f.order,
                "basis_dimension": f.dimension,
                "exact_solves": f.exact_solves,
                "worst_relative_bound_omega2": f.worst_relative_bound,
                "tmm_check_error": f.tmm_check_error,
            })).collect::<Vec<_>>(),
        }),
        FanSolver::PerSpeed(why) => json!({ "kind": "per_speed", "reason": why }),
    }
}

/// CSV: one row per speed, one column per tracked mode.
pub fn to_csv(c: &Campbell) -> String {
    let mut out = String::from("speed_ratio");
    for l in &c.lines {
        out.push_str(&format!(",{}", super::modes::csv_field(&l.label)));
    }
    out.push('\n');
    for (i, x) in c.speed_ratio.iter().enumerate() {
        out.push_str(&format!("{x}"));
        for l in &c.lines {
            match l.frequency_hz[i] {
                Some(f) => out.push_str(&format!(",{f:e}")),
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}

/// The fan plot of seed 002 Fig. 5: modes, n/rev rays and crossings.
pub fn to_chart(model: &Model, c: &Campbell) -> Chart {
    let mut series: Vec<Series> = c
        .lines
        .iter()
        .map(|l| Series {
            name: l.label.clone(),
            points: c
                .speed_ratio
                .iter()
                .zip(&l.frequency_hz)
                .map(|(x, f)| (*x, *f))
                .collect(),
            stroke: Stroke::Solid,
        })
        .collect();
    for &n in &c.harmonics {
        series.push(Series {
            name: format!("{n}/rev"),
            points: c
                .speed_ratio
                .iter()
                .map(|x| (*x, Some(n as f64 * x * c.reference_frequency_hz)))
                .collect(),
            stroke: Stroke::Dashed,
        });
    }
    Chart {
        title: format!("{}: fan plot", model.name),
        x_label: format!("rotor speed / {} rad/s", sig(model.reference.speed, 4)),
        y_label: "frequency [Hz]".to_string(),
        log_x: false,
        series,
        marks: c
            .crossings
            .iter()
            .map(|x| {
                (
                    x.speed_ratio,
                    x.frequency_hz,
                    format!("{} {}/rev", c.lines[x.line].label, x.harmonic),
                )
            })
            .collect(),
        y_range: None,
    }
}
