//! Reduction to the reference speed (seed 001, footnotes to Table 2 and
//! Fig. 3): J_red = (Omega_J / Omega_ref)^2 J, k_red = (Omega_k / Omega_ref)^2 k.
//! The table behind `rotordrive check`.

use crate::model::{Model, ShaftKind};

/// What a row describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowKind {
    /// A node's lumped inertia (kg m^2).
    Inertia,
    /// A shaft's distributed inertia (kg m^2).
    ShaftInertia,
    /// A shaft's or compliant mesh's stiffness (N m/rad); its share is of the total compliance.
    Stiffness,
    /// An ideal gear (no value of its own).
    IdealGear,
}

/// One element of the model at its own and at the reference speed.
#[derive(Clone, Debug, PartialEq)]
pub struct ReductionRow {
    /// Element kind as written (`node`, `shaft`, `gear`).
    pub element: &'static str,
    /// Element name.
    pub name: String,
    /// What the value is.
    pub kind: RowKind,
    /// Own speed, rad/s.
    pub speed: f64,
    /// Value at its own speed (SI).
    pub value: f64,
    /// Value referred to the reference speed (SI).
    pub reduced: f64,
    /// Share of the total reduced inertia, or of the total reduced
    /// compliance (sum of 1/k_red, the series flexibility), in percent;
    /// `None` for an ideal gear and for a stiffness at standstill (a
    /// planetary's housing side or a variator at its mechanical point: no
    /// reduced value, left out of the total).
    pub share_percent: Option<f64>,
}

/// Per-element table of own-speed and reduced values.
pub fn reduction_table(model: &Model) -> Vec<ReductionRow> {
    let mut rows = Vec::new();
    let speed = |n: usize| model.node_speed(n);
    let s2 = |n: usize| model.speed_ratio[n].powi(2);
    for (i, node) in model.nodes.iter().enumerate() {
        rows.push(ReductionRow {
            element: "node",
            name: node.name.clone(),
            kind: RowKind::Inertia,
            speed: speed(i),
            value: node.inertia,
            reduced: s2(i) * node.inertia,
            share_percent: None,
        });
    }
    for shaft in &model.shafts {
        let f = s2(shaft.first);
        rows.push(ReductionRow {
            element: "shaft",
            name: shaft.name.clone(),
            kind: RowKind::Stiffness,
            speed: speed(shaft.first),
            value: shaft.kind.stiffness(),
            reduced: f * shaft.kind.stiffness(),
            share_percent: None,
        });
        if let ShaftKind::Continuous { inertia, .. } = shaft.kind {
            rows.push(ReductionRow {
                element: "shaft",
                name: shaft.name.clone(),
                kind: RowKind::ShaftInertia,
                speed: speed(shaft.first),
                value: inertia,
                reduced: f * inertia,
                share_percent: None,
            });
        }
    }
    for gear in &model.gears {
        let (kind, value, reduced) = match gear.mesh_stiffness {
            Some(k) => (RowKind::Stiffness, k, s2(gear.first) * k),
            None => (RowKind::IdealGear, gear.ratio, gear.ratio),
        };
        rows.push(ReductionRow {
            element: "gear",
            name: gear.name.clone(),
            kind,
            speed: speed(gear.first),
            value,
            reduced,
            share_percent: None,
        });
    }
    let total_inertia: f64 = rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::Inertia | RowKind::ShaftInertia))
        .map(|r| r.reduced)
        .sum();
    let total_compliance = series_compliance(&rows);
    for r in &mut rows {
        r.share_percent = match r.kind {
            RowKind::Inertia | RowKind::ShaftInertia if total_inertia > 0.0 => {
                Some(100.0 * r.reduced / total_inertia)
            }
            RowKind::Inertia | RowKind::ShaftInertia => Some(0.0),
            RowKind::Stiffness if r.reduced > 0.0 && total_compliance > 0.0 => {
                Some(100.0 / r.reduced / total_compliance)
            }
            RowKind::Stiffness | RowKind::IdealGear => None,
        };
    }
    rows
}

/// The sum of 1/k_red over the stiffness rows that turn (k_red > 0), N m/rad^-1.
pub fn series_compliance(rows: &[ReductionRow]) -> f64 {
    rows.iter()
        .filter(|r| r.kind == RowKind::Stiffness && r.reduced > 0.0)
        .map(|r| 1.0 / r.reduced)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The share of the stiffness row whose name holds `name`.
    fn share(rows: &[ReductionRow], name: &str) -> Option<f64> {
        rows.iter()
            .find(|r| r.kind == RowKind::Stiffness && r.name.contains(name))
            .unwrap()
            .share_percent
    }

    /// A chain rotor - k1 - gearbox - k2 - engine at ratios 1, 2, 2: the
    /// shares are of the reduced inertia (1, 4, 4 times J) and of the series
    /// compliance (1/k1 + 1/(4 k2)). With the engine side at standstill (as
    /// a variator at its mechanical point) its shaft has no reduced value:
    /// no share, left out of the total, and no NaN.
    #[test]
    fn shares_leave_a_standstill_stiffness_out() {
        let text = r#"
            [reference]
            node = "rotor"
            speed = 10.0
            [[node]]
            name = "rotor"
            inertia = 4.0
            [[node]]
            name = "gearbox"
            inertia = 1.0
            [[node]]
            name = "engine"
            inertia = 1.0
            [[gear]]
            between = ["gearbox", "rotor"]
            ratio = 2.0
            [[shaft]]
            between = ["gearbox", "engine"]
            stiffness = 100.0
            [[shaft]]
            between = ["rotor", "hub"]
            stiffness = 300.0
            [[node]]
            name = "hub"
            inertia = 8.0
        "#;
        let mut model = crate::input::load_str("chain.toml", text).unwrap();
        let rows = reduction_table(&model);
        // Reduced: gearbox-engine 4 x 100 = 400, rotor-hub 300.
        let total = 1.0 / 400.0 + 1.0 / 300.0;
        assert!((series_compliance(&rows) - total).abs() < 1e-15);
        let engine_side = share(&rows, "engine").unwrap();
        assert!(
            (engine_side - 100.0 / 400.0 / total).abs() < 1e-12,
            "{engine_side}"
        );
        let engine = model.nodes.iter().position(|n| n.name == "engine").unwrap();
        let gearbox = model
            .nodes
            .iter()
            .position(|n| n.name == "gearbox")
            .unwrap();
        model.speed_ratio[engine] = 0.0;
        model.speed_ratio[gearbox] = 0.0;
        let rows = reduction_table(&model);
        assert_eq!(share(&rows, "engine"), None);
        // 1e-12: 100 / k / (1 / k) in floating point.
        assert!((share(&rows, "hub").unwrap() - 100.0).abs() < 1e-12);
        assert!((series_compliance(&rows) - 1.0 / 300.0).abs() < 1e-15);
        assert!(rows
            .iter()
            .all(|r| r.share_percent.is_none_or(f64::is_finite)));
    }
}
