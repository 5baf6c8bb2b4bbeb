//! The `check` report: where the inertia and the flexibility sit.

use serde_json::{json, Value};

use super::number::{sig, table};
use crate::analysis::reduction::{series_compliance, ReductionRow, RowKind};
use crate::model::Model;

fn unit(kind: RowKind) -> &'static str {
    match kind {
        RowKind::Inertia | RowKind::ShaftInertia => "kg m^2",
        RowKind::Stiffness => "N m/rad",
        RowKind::IdealGear => "ratio",
    }
}

fn what(kind: RowKind) -> &'static str {
    match kind {
        RowKind::Inertia => "inertia",
        RowKind::ShaftInertia => "shaft inertia",
        RowKind::Stiffness => "stiffness",
        RowKind::IdealGear => "ideal gear",
    }
}

/// Text table of the reduction.
pub fn to_table(model: &Model, rows: &[ReductionRow]) -> String {
    let to_rpm = 60.0 / (2.0 * std::f64::consts::PI);
    let mut out = format!(
        "{}: {} nodes, {} shafts, {} gears; reference `{}` at {} rpm\n\
         values reduced to the reference speed: J_red = (Omega/Omega_ref)^2 J, k_red = (Omega/Omega_ref)^2 k\n\
         share: of the total reduced inertia, or of the total reduced compliance (sum of 1/k_red)\n\n",
        model.name,
        model.nodes.len(),
        model.shafts.len(),
        model.gears.len(),
        model.nodes[model.reference.node].name,
        sig(model.reference.speed * to_rpm, 5)
    );
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let ideal = r.kind == RowKind::IdealGear;
            vec![
                r.element.to_string(),
                r.name.clone(),
                what(r.kind).to_string(),
                sig(r.speed * to_rpm, 6),
                sig(r.value, 5),
                if ideal { "-".into() } else { sig(r.reduced, 5) },
                unit(r.kind).to_string(),
                match r.share_percent {
                    Some(share) => format!("{share:.2}"),
                    None => "-".into(),
                },
            ]
        })
        .collect();
    out.push_str(&table(
        &[
            "element",
            "name",
            "quantity",
            "speed [rpm]",
            "value",
            "reduced",
            "unit",
            "share [%]",
        ],
        &body,
        &[false, false, false, true, true, true, false, true],
    ));
    let total_j: f64 = rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::Inertia | RowKind::ShaftInertia))
        .map(|r| r.reduced)
        .sum();
    let compliance = series_compliance(rows);
    out.push_str(&format!(
        "\ntotal reduced inertia {} kg m^2; all flexible elements in series {} N m/rad\n",
        sig(total_j, 5),
        if compliance > 0.0 {
            sig(1.0 / compliance, 5)
        } else {
            "-".into()
        }
    ));
    out
}

/// JSON form of the reduction table.
pub fn to_json(model: &Model, rows: &[ReductionRow]) -> Value {
    json!({
        "model": model.name,
        "reference": {"node": model.nodes[model.reference.node].name, "speed_rad_s": model.reference.speed},
        "elements": rows.iter().map(|r| json!({
            "element": r.element,
            "name": r.name,
            "quantity": what(r.kind),
            "speed_rad_s": r.speed,
            "value": r.value,
            "reduced": r.reduced,
            "unit": unit(r.kind),
            "share_percent": r.share_percent,
        })).collect::<Vec<_>>(),
    })
}
