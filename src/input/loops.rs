//! The last step of resolving: node speeds and constraint checks for models
//! with planetary gear sets (whose graph may hold loops), and the check of
//! any `speed` given on a node.
//!
//! Tree models have their speeds from the gear ratios already; a given
//! `speed` must agree with them. With planetaries the speeds come from the
//! general constraint set ([`crate::assembly::kinematic::speed_ratios`]),
//! and the ideal constraints must be neither redundant nor locked.

use super::document::RawModel;
use super::raw::RawName;
use crate::assembly::kinematic::{check_angles, speed_ratios, KinematicError, Source};
use crate::model::Model;

/// Largest magnitude of a node's speed ratio to the reference (and smallest
/// of its inverse, in a tree): a chain of gears or a given node speed that
/// reaches it is mistyped, and the reduced inertias (the ratio squared)
/// would leave the range.
const MAX_SPEED_RATIO: f64 = 1e12;

/// Fill in the speeds of a planetary model and check its constraints;
/// problems go into `raw.diags` (then `None`).
pub fn finish(raw: &mut RawModel, mut model: Model) -> Option<Model> {
    let reference_speed = model.reference.speed;
    let given: Vec<(usize, f64)> = raw
        .nodes
        .iter()
        .enumerate()
        .filter_map(|(i, n)| n.speed.as_ref().map(|(w, _)| (i, w / reference_speed)))
        .collect();
    if model.planetaries.is_empty() {
        // A tree has no standstill: every speed within the range both ways.
        if !speeds_in_range(raw, &model, &model.speed_ratio, 1.0 / MAX_SPEED_RATIO) {
            return None;
        }
        for &(i, ratio) in &given {
            let implied = model.speed_ratio[i];
            // 1e-9: ratios from tooth counts and rpm strings carry ~1e-12 rounding.
            if (implied - ratio).abs() > 1e-9 * implied.abs().max(ratio.abs()) {
                let e = KinematicError::SpeedContradiction {
                    at: Source::Node(i),
                    node: model.nodes[i].name.clone(),
                    given: ratio,
                    implied,
                };
                report(raw, &e);
            }
        }
        return raw.diags.is_empty().then_some(model);
    }
    let checked = check_angles(&model).and_then(|()| speed_ratios(&model, &given));
    match checked {
        // Standstill (0) is a planetary's right (its housing, a variator at
        // its mechanical point).
        Ok(speeds) if speeds_in_range(raw, &model, &speeds, 0.0) => {
            model.speed_ratio = speeds;
            Some(model)
        }
        Ok(_) => None,
        Err(e) => {
            report(raw, &e);
            None
        }
    }
}

/// Whether every node's speed ratio in `speeds` lies within `lower` and
/// [`MAX_SPEED_RATIO`] in magnitude; the first that does not is reported at
/// the node (a gear ratio, the reference speed or a node's given speed is
/// mistyped).
fn speeds_in_range(raw: &mut RawModel, model: &Model, speeds: &[f64], lower: f64) -> bool {
    let Some(i) = speeds
        .iter()
        .position(|r| r.is_nan() || r.abs() > MAX_SPEED_RATIO || r.abs() < lower)
    else {
        return true;
    };
    let at = raw.nodes[i].name.clone();
    let range = if lower > 0.0 { "1e-12..1e12" } else { "1e12" };
    raw.error(
        &at,
        Some(format!("node `{}`", model.nodes[i].name)),
        format!(
            "its speed ratio to the reference, {:.3e}, is beyond {range} in magnitude",
            speeds[i]
        ),
        "check the gear ratios on its path to the reference node, the reference `speed` and any `speed` given on a node",
    );
    false
}

fn label(kind: &str, name: &Option<RawName>, between: &[RawName; 2]) -> String {
    match name {
        Some(n) => format!("{kind} `{}`", n.text),
        None => format!("{kind} `{}-{}`", between[0].text, between[1].text),
    }
}

fn report(raw: &mut RawModel, e: &KinematicError) {
    let (at, element) = match e.at() {
        Source::Shaft(i) => {
            let s = &raw.shafts[i];
            (s.at.clone(), label("shaft", &s.name, &s.between))
        }
        Source::Gear(i) => {
            let g = &raw.gears[i];
            (g.at.clone(), label("gear", &g.name, &g.between))
        }
        Source::Planetary(i) => (
            raw.planetaries[i].name.clone(),
            format!("planetary `{}`", raw.planetaries[i].name.text),
        ),
        Source::Node(i) => {
            let n = &raw.nodes[i];
            let at = match (&n.speed, e) {
                (Some((_, span)), KinematicError::SpeedContradiction { .. }) => RawName {
                    text: n.name.text.clone(),
                    file: n.name.file,
                    span: span.clone(),
                },
                _ => n.name.clone(),
            };
            (at, format!("node `{}`", n.name.text))
        }
    };
    raw.error(&at, Some(element), e.to_string(), e.help());
}
