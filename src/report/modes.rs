//! Modal results as a text table, JSON and CSV.

use serde_json::{json, Map, Value};

use super::number::{sig, table};
use crate::analysis::{ModalResult, Mode};
use crate::model::Model;

/// Index of the node holding the largest share of the mode's kinetic energy.
fn dominant_node(model: &Model, own: &[f64]) -> usize {
    let energy = |i: usize| model.nodes[i].inertia * own[i].powi(2);
    (0..model.nodes.len())
        .max_by(|&a, &b| energy(a).total_cmp(&energy(b)))
        .unwrap_or(0)
}

/// Text table of frequencies (and optionally shapes) for a report.
pub fn to_table(model: &Model, result: &ModalResult, with_shapes: bool) -> String {
    let per_rev = model.reference_frequency_hz();
    let mut out = format!(
        "{}: torsional modes by {} (reference `{}` at {} rad/s = {} rpm)\n\n",
        model.name,
        result.method.name().to_uppercase(),
        model.nodes[model.reference.node].name,
        sig(model.reference.speed, 5),
        sig(
            model.reference.speed * 60.0 / (2.0 * std::f64::consts::PI),
            5
        )
    );
    let rows: Vec<Vec<String>> = result
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let dom = dominant_node(model, &m.shape_own_speed);
            vec![
                (i + 1).to_string(),
                m.kind.label.clone(),
                describe_kind(model, m),
                if m.rigid {
                    "0 (rigid)".to_string()
                } else {
                    format!("{:.4}", m.frequency_hz)
                },
                format!("{:.4}", m.frequency_hz / per_rev),
                if m.rigid || m.modal_inertia == 0.0 {
                    "-".to_string()
                } else {
                    model.nodes[dom].name.clone()
                },
                sig(m.modal_inertia, 5),
            ]
        })
        .collect();
    out.push_str(&table(
        &[
            "mode",
            "label",
            "blades",
            "frequency [Hz]",
            "per rev",
            "largest kinetic energy",
            "modal inertia [kg m^2]",
        ],
        &rows,
        &[true, false, false, true, true, false, true],
    ));
    if with_shapes {
        out.push_str("\nmode shapes, angle referred to the reference speed (max |.| = 1):\n");
        let mut header = vec!["node".to_string()];
        header.extend((1..=result.modes.len()).map(|i| format!("mode {i}")));
        let header_ref: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows: Vec<Vec<String>> = model
            .nodes
            .iter()
            .enumerate()
            .map(|(n, node)| {
                let mut r = vec![node.name.clone()];
                r.extend(result.modes.iter().map(|m| format!("{:+.4}", m.shape[n])));
                r
            })
            .collect();
        let mut align = vec![false];
        align.extend(result.modes.iter().map(|_| true));
        out.push_str(&table(&header_ref, &rows, &align));
    }
    for w in &result.warnings {
        out.push_str(&format!("\nwarning: {w}\n"));
    }
    out
}

/// "collective lag (main rotor)", "-" for drive-train modes.
fn describe_kind(model: &Model, m: &Mode) -> String {
    match (m.kind.symmetry, m.kind.blade_motion, m.kind.rotor) {
        (Some(s), Some(b), Some(r)) if model.rotors.len() > 1 => {
            format!("{} {} ({})", s.name(), b.name(), model.rotors[r].name)
        }
        (Some(s), Some(b), _) => format!("{} {}", s.name(), b.name()),
        _ => "-".to_string(),
    }
}

fn node_map(model: &Model, values: &[f64]) -> Value {
    let mut m = Map::new();
    for (node, v) in model.nodes.iter().zip(values) {
        m.insert(node.name.clone(), json!(v));
    }
    Value::Object(m)
}

/// JSON document `{"method": ..., "modes": [{"frequency_hz": f, "shape": {node: a}, ...}]}`.
pub fn to_json(model: &Model, result: &ModalResult) -> Value {
    let per_rev = model.reference_frequency_hz();
    let modes: Vec<Value> = result
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut torque = Map::new();
            for (s, t) in model.shafts.iter().zip(&m.shaft_torque) {
                torque.insert(s.name.clone(), json!({"first": t[0], "second": t[1]}));
            }
            for (g, t) in model.gears.iter().zip(&m.gear_torque) {
                if let Some(t) = t {
                    torque.insert(g.name.clone(), json!({"first": t, "second": t}));
                }
            }
            let mut mode = json!({
                "index": i + 1,
                "frequency_hz": m.frequency_hz,
                "frequency_per_rev": m.frequency_hz / per_rev,
                "rigid": m.rigid,
                "shape": node_map(model, &m.shape),
                "shape_own_speed": node_map(model, &m.shape_own_speed),
                "torque": Value::Object(torque),
                "modal_inertia": m.modal_inertia,
                "label": m.kind.label,
                "blade_motion": m.kind.blade_motion.map(|b| b.name()),
                "rotor_symmetry": m.kind.symmetry.map(|s| s.name()),
                "rotor": m.kind.rotor.map(|r| model.rotors[r].name.clone()),
            });
            if !model.planetaries.is_empty() {
                mode["planet_spin"] = planet_map(model, &m.planet_spin);
            }
            mode
        })
        .collect();
    json!({
        "method": result.method.name(),
        "model": model.name,
        "reference": {
            "node": model.nodes[model.reference.node].name,
            "speed_rad_s": model.reference.speed,
        },
        "conventions": "shape: node angles referred to the reference speed (theta/s), max |.| = 1, largest component positive; shape_own_speed: theta at each node's own speed; torque: N m per unit shape, positive when the shaft's first node leads",
        "modes": modes,
        "warnings": result.warnings,
        "solver": {
            "dofs": result.info.dofs,
            "count_evaluations": result.info.count_evaluations,
            "elements_per_shaft": result.info.elements_per_shaft,
        },
    })
}

/// CSV: one row per mode, node shapes as columns.
pub fn to_csv(model: &Model, result: &ModalResult) -> String {
    let per_rev = model.reference_frequency_hz();
    let mut out = String::from(
        "mode,frequency_hz,frequency_per_rev,rigid,modal_inertia,label,blade_motion,rotor_symmetry",
    );
    for n in &model.nodes {
        out.push_str(&format!(",shape.{}", csv_field(&n.name)));
    }
    out.push('\n');
    for (i, m) in result.modes.iter().enumerate() {
        out.push_str(&format!(
            "{},{:e},{:e},{},{:e}",
            i + 1,
            m.frequency_hz,
            m.frequency_hz / per_rev,
            m.rigid,
            m.modal_inertia
        ));
        out.push_str(&format!(
            ",{},{},{}",
            csv_field(&m.kind.label),
            m.kind.blade_motion.map_or("", |b| b.name()),
            m.kind.symmetry.map_or("", |s| s.name())
        ));
        for v in &m.shape {
            out.push_str(&format!(",{v:e}"));
        }
        out.push('\n');
    }
    out
}

/// Quote a CSV field if needed.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `{planetary: planet spin angle}`; empty without planetaries.
fn planet_map(model: &Model, spin: &[f64]) -> Value {
    let map: Map<String, Value> = model
        .planetaries
        .iter()
        .zip(spin)
        .map(|(p, x)| (p.name.clone(), json!(x)))
        .collect();
    Value::Object(map)
}
