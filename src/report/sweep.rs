//! Parameter sweeps as a table, JSON, CSV and SVG.

use serde_json::{json, Value};

use super::chart::{Chart, Series, Stroke};
use super::number::table;
use crate::analysis::sweep::Sweep;
use crate::analysis::RotorSymmetry;
use crate::model::Model;

/// One row per value, one column per tracked mode (Hz).
pub fn to_table(model: &Model, s: &Sweep) -> String {
    let mut out = format!(
        "{}: modes against {} ({} values), frequencies in Hz\n\n",
        model.name,
        s.path,
        s.values.len()
    );
    let mut header = vec![s.path.clone()];
    header.extend(s.lines.iter().map(|l| {
        let cyclic = if l.symmetry == Some(RotorSymmetry::Cyclic) {
            " cyclic"
        } else {
            ""
        };
        if l.multiplicity > 1 {
            format!("{}{cyclic} (x{})", l.label, l.multiplicity)
        } else {
            format!("{}{cyclic}", l.label)
        }
    }));
    let head: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows: Vec<Vec<String>> = s
        .values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let mut r = vec![format!("{v:e}")];
            r.extend(
                s.lines
                    .iter()
                    .map(|l| l.frequency_hz[i].map_or("-".to_string(), |f| format!("{f:.4}"))),
            );
            r
        })
        .collect();
    let align: Vec<bool> = header.iter().map(|_| true).collect();
    out.push_str(&table(&head, &rows, &align));
    out
}

/// JSON: values, and per tracked mode its frequencies (null where absent).
pub fn to_json(model: &Model, s: &Sweep) -> Value {
    let finite = |v: f64| {
        if v.is_finite() {
            json!(v)
        } else {
            json!("inf")
        }
    };
    let lines: Vec<Value> = s
        .lines
        .iter()
        .map(|l| {
            let per_rev: Vec<Option<f64>> = l
                .frequency_hz
                .iter()
                .zip(&s.reference_frequency_hz)
                .map(|(f, r)| f.map(|f| f / r))
                .collect();
            json!({
                "label": l.label,
                "blade_motion": l.blade_motion.map(|b| b.name()),
                "rotor_symmetry": l.symmetry.map(|x| x.name()),
                "rotor": l.rotor.map(|r| model.rotors.get(r).map(|x| x.name.clone())),
                "multiplicity": l.multiplicity,
                "frequency_hz": l.frequency_hz,
                "frequency_per_rev": per_rev,
            })
        })
        .collect();
    json!({
        "model": model.name,
        "parameter": s.path,
        "values": s.values.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
        "reference_frequency_hz": s.reference_frequency_hz,
        "modes": lines,
    })
}

/// CSV: one row per value.
pub fn to_csv(s: &Sweep) -> String {
    let mut out = super::modes::csv_field(&s.path);
    for l in &s.lines {
        out.push_str(&format!(",{}", super::modes::csv_field(&l.label)));
    }
    out.push('\n');
    for (i, v) in s.values.iter().enumerate() {
        out.push_str(&format!("{v:e}"));
        for l in &s.lines {
            match l.frequency_hz[i] {
                Some(f) => out.push_str(&format!(",{f:e}")),
                None => out.push(','),
            }
        }
        out.push('\n');
    }
    out
}

/// Frequencies against the value; a log axis when the finite positive
/// values span more than a factor 100 (0 and inf are left out of the plot).
pub fn to_chart(model: &Model, s: &Sweep) -> Chart {
    let shown: Vec<usize> = (0..s.values.len())
        .filter(|&i| s.values[i].is_finite())
        .collect();
    let positive: Vec<f64> = shown
        .iter()
        .map(|&i| s.values[i])
        .filter(|v| *v > 0.0)
        .collect();
    let (lo, hi) = positive
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(*v), b.max(*v)));
    let log_x = positive.len() > 1 && hi / lo > 100.0;
    let shown: Vec<usize> = shown
        .into_iter()
        .filter(|&i| !log_x || s.values[i] > 0.0)
        .collect();
    Chart {
        title: format!("{}: modes against {}", model.name, s.path),
        x_label: s.path.clone(),
        y_label: "frequency [Hz]".to_string(),
        log_x,
        series: s
            .lines
            .iter()
            .map(|l| Series {
                name: l.label.clone(),
                points: shown
                    .iter()
                    .map(|&i| (s.values[i], l.frequency_hz[i]))
                    .collect(),
                stroke: Stroke::Solid,
            })
            .collect(),
        marks: Vec::new(),
        y_range: None,
    }
}
