//! Planetary gear sets in the time domain: their Willis rows as velocity constraints,
//! the check that no constraint repeats what the others already impose, the null space
//! of all constraints (for the resolution check) and the steady start of a model with
//! loops.
//!
//! Sun, carrier and ring keep their own coordinates (ideal gears still share one); each
//! planetary adds the row `z_s w_s - (z_s + z_r) w_c + z_r w_r = 0`, enforced like a
//! prescribed speed by a Lagrange multiplier ([`super::integrate::WillisRow`]).

use crate::assembly::elimination::{eliminate, Row};
use crate::assembly::kinematic::{speed_ratios, KinematicError};
use crate::model::Model;

use super::integrate::{Constraint, WillisRow};
use super::scenario::Scenario;
use super::system::{Coefficient, System};
use super::SimulateError;

/// The Willis rows of the model's planetaries.
///
/// # Errors
/// [`SimulateError::Setup`] for a planetary with a compliant mesh (not simulated).
pub fn willis_rows(model: &Model) -> Result<Vec<WillisRow>, SimulateError> {
    if let Some(p) = model.planetaries.iter().find(|p| !p.is_ideal()) {
        return Err(SimulateError::setup(
            format!(
                "planetary `{}` ({}) has a compliant mesh (sun_mesh_stiffness / ring_mesh_stiffness); \
                 `simulate` takes planetaries with ideal meshes only",
                p.name, p.origin
            ),
            "remove the mesh stiffnesses for the time-domain run (the meshes are then rigid), or \
             study the compliant meshes with `modes --method fem`, `linearize` or `control-design`",
        ));
    }
    Ok((0..model.planetaries.len())
        .map(|i| WillisRow::of(model, i))
        .collect())
}

/// Every constraint as a row over the generalized velocities at one time: the prescribed
/// speeds (`c v_q`) first, then the Willis rows.
pub fn constraint_rows(
    constraints: &[Constraint],
    loops: &[WillisRow],
    coefficients: &[Coefficient],
) -> Vec<Row> {
    let speeds = constraints.iter().map(|c| {
        let coeff = coefficients[c.dof].map_or(1.0, |x| x.1);
        Row::homogeneous(vec![(c.q, coeff)])
    });
    let willis = loops.iter().map(|w| {
        Row::homogeneous(
            w.in_coordinates(coefficients)
                .map(|(q, ac, _)| (q, ac))
                .collect(),
        )
    });
    speeds.chain(willis).collect()
}

/// Check that no constraint follows from the others (the saddle matrix would be
/// singular): the Willis rows are taken first, then the prescribed speeds in their
/// order, and the first row that adds nothing is reported with its nodes.
///
/// # Errors
/// [`SimulateError::Setup`] naming the redundant `[[speed]]` or planetary.
pub fn check_independent(
    model: &Model,
    scenario: &Scenario,
    system: &System,
    constraints: &[Constraint],
    loops: &[WillisRow],
) -> Result<(), SimulateError> {
    if loops.is_empty() {
        // Prescribed speeds alone are checked one per gear group where they are read.
        return Ok(());
    }
    let coefficients = system.coefficients(0.0);
    let rows = constraint_rows(constraints, loops, &coefficients);
    let nc = constraints.len();
    // Willis rows first: a [[speed]] is what the user adds on top of the model.
    let order: Vec<usize> = (nc..rows.len()).chain(0..nc).collect();
    for (taken, &r) in order.iter().enumerate() {
        let set: Vec<Row> = order[..=taken].iter().map(|&k| rows[k].clone()).collect();
        if eliminate(&set, system.n).dependent.is_empty() {
            continue;
        }
        let planetaries: Vec<String> = loops
            .iter()
            .map(|w| format!("`{}`", model.planetaries[w.planetary].name))
            .collect();
        let (message, help) = if r < nc {
            let sp = &scenario.speeds[constraints[r].speed];
            (
                format!(
                    "[[speed]] at {}: the speed of node `{}` already follows from the other \
                     prescribed speeds through the Willis relations of planetary {}; the \
                     constraints are redundant",
                    sp.origin,
                    model.nodes[sp.node].name,
                    planetaries.join(", ")
                ),
                "prescribe as many speeds as the planetaries leave free (remove this [[speed]])",
            )
        } else {
            let p = &model.planetaries[loops[r - nc].planetary];
            let members: Vec<String> = [p.sun, p.carrier, p.ring]
                .iter()
                .map(|&i| format!("`{}`", model.nodes[i].name))
                .collect();
            (
                format!(
                    "planetary `{}` ({}): its Willis relation on nodes {} follows from the other \
                     planetaries and the ideal gears (or its members are clamped), so it adds no \
                     constraint",
                    p.name,
                    p.origin,
                    members.join(", ")
                ),
                "check which members are fixed or joined by ideal gears; one of them should not be",
            )
        };
        return Err(SimulateError::setup(message, help));
    }
    Ok(())
}

/// A null-space basis of the constraint rows: `basis[q]` holds the (k, c) of coordinate
/// q on the k free motions (`v = T y`), and the number of free motions.
pub fn null_space(
    n: usize,
    constraints: &[Constraint],
    loops: &[WillisRow],
    coefficients: &[Coefficient],
) -> (Vec<Vec<(usize, f64)>>, usize) {
    let e = eliminate(&constraint_rows(constraints, loops, coefficients), n);
    (e.columns, e.free.len())
}

/// Steady speed (rad/s) of every model node of a model with planetaries: rigid
/// kinematics ([`speed_ratios`]) with the reference node at `[initial] speed`, the
/// speeds of `[initial] nodes` and of every `[[speed]]` at t = 0 given, and the model's
/// own steady speeds (its `[[node]] speed`) on whatever these leave free. Gear ratios
/// are those of t = 0. All zero when the scenario starts at rest.
///
/// # Errors
/// [`SimulateError::Setup`] when speeds are given without a reference speed, contradict
/// each other, or leave a speed free.
pub fn steady_node_speeds(
    model: &Model,
    scenario: &Scenario,
    system: &System,
) -> Result<Vec<f64>, SimulateError> {
    let at_start: Vec<(usize, f64)> = scenario
        .initial
        .node_speeds
        .iter()
        .copied()
        .chain(
            scenario
                .speeds
                .iter()
                .map(|s| (s.node, s.profile.value(0.0))),
        )
        .collect();
    let Some(omega) = scenario.initial.speed else {
        if let Some(&(node, _)) = at_start.iter().find(|x| x.1 != 0.0) {
            return Err(SimulateError::setup(
                format!(
                    "node `{}` starts turning, but [initial] gives no speed: a model with \
                     planetaries needs the reference speed to find the steady speeds of the others",
                    model.nodes[node].name
                ),
                format!(
                    "give [initial] speed = <speed of the reference node `{}`>",
                    model.nodes[model.reference.node].name
                ),
            ));
        }
        return Ok(vec![0.0; model.nodes.len()]);
    };
    if omega == 0.0 {
        return Err(SimulateError::setup(
            "[initial] speed = 0 with planetaries: the node speeds are ratios of the reference speed",
            "leave out [initial] speed to start at rest",
        ));
    }
    let mut kinematic = model.clone();
    for (g, gear) in kinematic.gears.iter_mut().enumerate() {
        gear.ratio = system.ratio(g, 0.0).0;
    }
    let mut given: Vec<(usize, f64)> = at_start.iter().map(|&(i, w)| (i, w / omega)).collect();
    let refuse = |e: KinematicError| {
        SimulateError::setup(
            format!("the steady start at [initial] speed = {omega} rad/s: {e}"),
            format!(
                "{}; the speeds of [initial] nodes and of every [[speed]] at t = 0 count as given",
                e.help()
            ),
        )
    };
    let mut result = speed_ratios(&kinematic, &given);
    // Fill the free speeds from the model's steady state, node by node; a model speed the
    // scenario's speeds already contradict is skipped.
    for node in 0..model.nodes.len() {
        if !matches!(result, Err(KinematicError::SpeedsFree { .. })) {
            break;
        }
        if given.iter().any(|g| g.0 == node) || model.nodes[node].fixed {
            continue;
        }
        given.push((node, model.speed_ratio[node]));
        match speed_ratios(&kinematic, &given) {
            r @ (Ok(_) | Err(KinematicError::SpeedsFree { .. })) => result = r,
            Err(_) => {
                given.pop();
            }
        }
    }
    result
        .map(|r| r.iter().map(|x| x * omega).collect())
        .map_err(refuse)
}

/// The rigid kinematics of a model with planetaries driven by the speeds of `nodes`
/// (`start`: their speeds at one time, consistent): column i holds every node's speed
/// per unit speed of `nodes[i]`, so that the node speeds are `sum_i a_i w_i` (the
/// relations are linear and homogeneous). A speed the others already determine (two
/// engines on one input) gets a zero column. Gear ratios are the model's. `None` when
/// the speeds leave a speed free, contradict each other, or all start at zero.
pub fn kinematic_speed_map(model: &Model, nodes: &[usize], start: &[f64]) -> Option<Vec<Vec<f64>>> {
    // The first node turning at the start is the kinematics' reference: the speeds are
    // w_pivot S(w_others / w_pivot) with S affine, so a_pivot = S(0), a_i = S(e_i) - S(0).
    let pivot = start.iter().position(|&w| w != 0.0)?;
    let mut kinematic = model.clone();
    kinematic.reference.node = nodes[pivot];
    let solve = |given: &[(usize, f64)]| speed_ratios(&kinematic, given).ok();
    // A minimal set of the others that, with the pivot, determines every speed.
    let mut chosen: Vec<usize> = (0..nodes.len()).filter(|&i| i != pivot).collect();
    let ratios = |set: &[usize]| -> Vec<(usize, f64)> {
        set.iter()
            .map(|&i| (nodes[i], start[i] / start[pivot]))
            .collect()
    };
    solve(&ratios(&chosen))?;
    let mut k = 0;
    while k < chosen.len() {
        let mut fewer = chosen.clone();
        fewer.remove(k);
        if solve(&ratios(&fewer)).is_some() {
            chosen = fewer;
        } else {
            k += 1;
        }
    }
    let at = |unit: Option<usize>| {
        let given: Vec<(usize, f64)> = chosen
            .iter()
            .map(|&i| (nodes[i], if Some(i) == unit { 1.0 } else { 0.0 }))
            .collect();
        solve(&given)
    };
    let base = at(None)?;
    let mut columns = vec![vec![0.0; model.nodes.len()]; nodes.len()];
    columns[pivot] = base.clone();
    for &i in &chosen {
        let with = at(Some(i))?;
        columns[i] = with.iter().zip(&base).map(|(a, b)| a - b).collect();
    }
    Some(columns)
}

/// [`kinematic_speed_map`] of the scenario's `[[speed]]`s, column i for `speeds[i]`,
/// from their values at t = 0. `None` without planetaries or where that map is `None`.
pub fn prescribed_speed_map(model: &Model, scenario: &Scenario) -> Option<Vec<Vec<f64>>> {
    if model.planetaries.is_empty() {
        return None;
    }
    let nodes: Vec<usize> = scenario.speeds.iter().map(|s| s.node).collect();
    let start: Vec<f64> = scenario
        .speeds
        .iter()
        .map(|s| s.profile.value(0.0))
        .collect();
    kinematic_speed_map(model, &nodes, &start)
}

/// Rotor (reference-node) speeds, rad/s, that the prescribed speeds of a model with
/// planetaries impose by rigid kinematics ([`kinematic_speed_map`]), at `SAMPLES + 1`
/// times over the run (the controller's schedule must cover them). Empty without
/// planetaries or when the prescribed speeds leave the reference free.
pub fn kinematic_rotor_speeds(model: &Model, scenario: &Scenario) -> Vec<f64> {
    /// Enough for smooth profiles of a run; each sample is a sum over the speeds.
    const SAMPLES: usize = 400;
    let Some(map) = prescribed_speed_map(model, scenario) else {
        return Vec::new();
    };
    let duration = scenario.settings.duration;
    (0..=SAMPLES)
        .map(|i| {
            let t = duration * i as f64 / SAMPLES as f64;
            scenario
                .speeds
                .iter()
                .zip(&map)
                .map(|(s, a)| a[model.reference.node] * s.profile.value(t))
                .sum()
        })
        .collect()
}
