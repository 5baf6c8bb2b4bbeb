//! Engines at the start of a run: each trimmed to its share of the scenario's load
//! (steady operating point at the node's initial speed, governor in balance), and the
//! drive train pre-twisted to carry those torques, so that nothing moves at t = 0.

use crate::engine::control::{Governor, Limiter};
use crate::engine::steady::operating_point_at_power;
use crate::engine::transient::anticipation_table;
use crate::model::Model;

use super::dense::{Lu, Matrix};
use super::engines::{failure_times, load_power, Engines, Unit};
use super::integrate::{Integrator, State};
use super::scenario::Scenario;
use super::SimulateError;

/// Relative distance of an engine's initial speed from its governor's reference above
/// which the start is not steady (the governor corrects it at once), warned about.
const SPEED_WARNING: f64 = 1e-3;

/// The engines of the model in this scenario, trimmed; `st` gets the static twist.
/// `None` when the model has no engines or the scenario switches them off.
///
/// # Errors
/// [`SimulateError::Setup`] for an unreadable engine file, engines that do not turn at
/// the start, a scenario without load, a load the engines cannot deliver, or a drive
/// train that cannot carry the torques statically.
pub(super) fn start(
    model: &Model,
    scenario: &Scenario,
    integ: &mut Integrator<'_>,
    st: &mut State,
    warnings: &mut Vec<String>,
) -> Result<Option<Engines>, SimulateError> {
    let fail_at = failure_times(model, scenario)?;
    if model.engines.is_empty() || !scenario.engines.enabled {
        if !scenario.output.engines.is_empty() && !model.engines.is_empty() {
            warnings.push("[output] engines are ignored: [engines] enabled = false".into());
        }
        return Ok(None);
    }
    let mounted = crate::engine::mounted(model).map_err(|e| {
        SimulateError::setup(
            format!("the engines of model `{}` cannot be set up: {e}", model.name),
            "fix the engine data file named by the [[engine]] block, or set [engines] enabled = false in the scenario",
        )
    })?;
    let coeff = integ.system.coefficients(0.0);
    let nominal: Vec<f64> = (0..model.nodes.len())
        .map(|i| coeff[i].map_or(0.0, |(q, c, _)| c * st.v[q]))
        .collect();
    let load = load_power(scenario, 0.0, &nominal);
    let total_design_power: f64 = mounted.iter().map(|(_, e)| e.design.power).sum();
    if load.is_nan() || load <= 0.0 {
        return Err(SimulateError::setup(
            format!(
                "model `{}` has engines, but the scenario's torques absorb no power at the start \
                 ({:.1} kW): the engines are trimmed to the rotor's load at t = 0",
                model.name,
                load / 1e3
            ),
            "add a [[torque]] with a negative value on the rotor (e.g. node = \"blades\", \
             value = \"-30 kN m\"), or set [engines] enabled = false",
        ));
    }
    let mut units = Vec::new();
    let mut held = vec![0.0; model.nodes.len()];
    for ((mount, engine), fail_at) in mounted.into_iter().zip(fail_at) {
        let w = nominal[mount.node];
        let np_d = engine.design.power_turbine_speed;
        if w.is_nan() || w <= 0.0 {
            return Err(SimulateError::setup(
                format!(
                    "engine `{}` drives node `{}`, which does not turn at the start ({w} rad/s)",
                    mount.name, model.nodes[mount.node].name
                ),
                format!(
                    "give [initial] speed = <reference speed> so that the node turns near the \
                     engine's design speed {np_d:.1} rad/s"
                ),
            ));
        }
        if (w / np_d - 1.0).abs() > SPEED_WARNING {
            warnings.push(format!(
                "engine `{}` starts at {:.2} % of its governed speed {np_d:.1} rad/s; the \
                 governor pulls it back from t = 0 (not a steady start)",
                mount.name,
                100.0 * w / np_d
            ));
        }
        let share = load * engine.design.power / total_design_power;
        let setup = |e: crate::engine::EngineError| {
            SimulateError::setup(
                format!(
                    "engine `{}` cannot be trimmed to {:.1} kW at {w:.1} rad/s: {e}",
                    mount.name,
                    share / 1e3
                ),
                format!(
                    "give a rotor load the engines can deliver (design power {:.0} kW each)",
                    engine.design.power / 1e3
                ),
            )
        };
        let point = operating_point_at_power(&engine, share, w).map_err(setup)?;
        let table = if scenario.engines.anticipation {
            Some(anticipation_table(&engine).map_err(setup)?)
        } else {
            None
        };
        let governor = Governor::new(
            &engine,
            table,
            point.state.fuel_flow,
            load / total_design_power,
        )
        .with_reference_offset(mount.speed_reference_offset);
        held[mount.node] = point.evaluation.power_turbine_torque;
        units.push(Unit {
            mount,
            governor,
            state: point.state.to_array(),
            lit: true,
            failed: false,
            stopped: false,
            fail_at,
            now: None,
            limiter: Limiter::Governor,
            engine,
        });
    }
    integ.held_torques = held;
    static_twist(integ, st)?;
    let mut engines = Engines {
        units,
        nominal,
        total_design_power,
        notes: Vec::new(),
    };
    engines.observe(integ, st)?;
    Ok(Some(engines))
}

/// Strains of every elastic row such that the springs carry the torques at t = 0:
/// `K x = f` with x orthogonal (through M) to the steady spin `v` (or, with prescribed
/// speeds, with those coordinates held) and x obeying the planetaries' Willis rows,
/// strains `s = B x`.
fn static_twist(integ: &Integrator<'_>, st: &mut State) -> Result<(), SimulateError> {
    let sys = &integ.system;
    let mats = sys.matrices(0.0, &integ.active, &integ.rotor_speeds(st, 0.0));
    let n = sys.n;
    let mut rhs = integ.forcing(0.0, st, &mats.coefficients);
    let held = integ.constraints.len().max(1);
    let mut a = Matrix::zeros(n + held + integ.loops.len());
    for i in 0..n {
        for j in 0..n {
            a.add(i, j, mats.stiffness.get(i, j));
        }
    }
    if integ.constraints.is_empty() {
        let mut m_v = vec![0.0; n];
        mats.mass.mul_add(1.0, &st.v, &mut m_v);
        for (i, &x) in m_v.iter().enumerate() {
            a.add(i, n, x);
            a.add(n, i, x);
        }
        rhs.push(0.0);
    } else {
        for (k, c) in integ.constraints.iter().enumerate() {
            a.add(n + k, c.q, 1.0);
            a.add(c.q, n + k, 1.0);
            rhs.push(0.0);
        }
    }
    for (k, w) in integ.loops.iter().enumerate() {
        for (q, ac, _) in w.in_coordinates(&mats.coefficients) {
            a.add(n + held + k, q, ac);
            a.add(q, n + held + k, ac);
        }
        rhs.push(0.0);
    }
    let lu = Lu::new(&a).map_err(|e| {
        SimulateError::setup(
            format!(
                "the drive train cannot be pre-twisted to carry the engines' torques at the start: \
                 coordinate {} ({}) is not held by any spring",
                e.column,
                integ.nodes_of_q(e.column.min(n.saturating_sub(1)))
            ),
            "connect every part of the model to the rotor by shafts or gears",
        )
    })?;
    lu.solve(&mut rhs);
    for (k, terms) in mats.rows_q.iter().enumerate() {
        if sys.rows[k].stiffness == 0.0 {
            continue;
        }
        st.s[k] = terms
            .iter()
            .filter(|x| x.0 != usize::MAX)
            .map(|&(q, c)| c * rhs[q])
            .sum();
    }
    Ok(())
}
