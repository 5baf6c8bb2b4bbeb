//! The model's engines in the time loop of the drive train.
//!
//! Coupling (docs/engine.md, "Engines in the drive-train simulation"): at the start of
//! each output step the governor samples the power-turbine speed (the speed of
//! the engine's node in the drive train) and sets the fuel command for the step; the
//! engine's four states (N_g, P4, T4, W_f) are advanced over the step by RK4 with the
//! node speed extrapolated linearly from its value and rate at the step start; the
//! drive train receives the step mean of the power-turbine torque (RK4 quadrature),
//! held constant over the step (and its integration substeps). The node's inertia is the power-turbine rotor: the
//! drive-train integrator owns N_p whether the freewheel is engaged or not. The
//! coupling error is first order in the step (the governor samples once per step);
//! `tests/engine_simulate.rs` measures it.

use crate::engine::control::{Governor, Limiter, Measurement};
use crate::engine::{Engine, EngineInput, EngineState, Evaluation};
use crate::model::{EngineMount, Model};

use super::integrate::{Integrator, State};
use super::scenario::{ramp_share, EngineAction, Scenario, TorqueLaw};
use super::SimulateError;

/// Something that happened to an engine (a limiter, a failure, a flame-out).
#[derive(Clone, Debug, PartialEq)]
pub struct EngineNote {
    /// When, s.
    pub time: f64,
    /// Engine name.
    pub engine: String,
    /// What, e.g. `failed (fuel cut)`, `flame_out`, `acceleration_limit on`.
    pub what: String,
}

/// One running engine.
pub(super) struct Unit {
    pub mount: EngineMount,
    pub engine: Engine,
    pub governor: Governor,
    /// N_g, P4, T4, W_f.
    pub state: [f64; 4],
    pub lit: bool,
    /// Fuel cut (by an event or a flame-out): no fuel, no relight.
    pub failed: bool,
    /// Run down beyond its maps after a failure: no torque from here.
    pub stopped: bool,
    /// Scheduled failure time, s.
    pub fail_at: Option<f64>,
    /// Evaluation at the current state and node speed.
    pub now: Option<Evaluation>,
    pub limiter: Limiter,
}

/// The engines of a scenario.
pub struct Engines {
    pub(super) units: Vec<Unit>,
    /// Steady speed of every model node at the start, rad/s (load demand weights).
    pub(super) nominal: Vec<f64>,
    /// Design power of all engines together, W.
    pub(super) total_design_power: f64,
    /// Events in time order.
    pub notes: Vec<EngineNote>,
}

/// Power the scenario's constant, tabulated and aerodynamic torques absorb at the
/// nominal node speeds (harmonic terms average out), W: the load demand the collective
/// signals.
pub(super) fn load_power(scenario: &Scenario, t: f64, nominal: &[f64]) -> f64 {
    let mut p = 0.0;
    for src in &scenario.torques {
        if t < src.start || src.duration.is_some_and(|d| t >= src.start + d) {
            continue;
        }
        let tau = match &src.law {
            TorqueLaw::Constant(v) => *v,
            TorqueLaw::Table(profile) => profile.value(t),
            TorqueLaw::Harmonic { .. } | TorqueLaw::Sine { .. } => 0.0,
            TorqueLaw::Aero { load, scale, ramp } => {
                ramp_share(*ramp, t - src.start) * scale * load.mean_torque(nominal[src.node])
            }
        };
        p -= tau * nominal[src.node];
    }
    p
}

/// Node speed and its rate from the drive-train state.
fn node_motion(integ: &Integrator<'_>, st: &State, node: usize) -> (f64, f64) {
    // This node's coefficient alone: all of them (`coefficients`) cost a Vec and a
    // powf per node, 9 % of a coupled run, for one value.
    integ
        .system
        .coefficient(node, st.t)
        .map_or((0.0, 0.0), |(q, c, cd)| {
            (c * st.v[q], c * st.vd[q] + cd * st.v[q])
        })
}

impl Unit {
    /// The torque of a running, load-sharing engine at the last evaluation, as a fraction
    /// of its design torque.
    fn torque_fraction(&self) -> Option<f64> {
        let design = &self.engine.design;
        self.now
            .as_ref()
            .filter(|_| !self.failed && self.governor.shares_load())
            .map(|e| e.power_turbine_torque * design.power_turbine_speed / design.power)
    }

    fn evaluate(&self, x: &[f64; 4], np: f64, fuel: f64) -> Result<Evaluation, String> {
        self.engine
            .evaluate(
                &EngineState::from_array(*x),
                &EngineInput {
                    fuel_command: fuel,
                    power_turbine_speed: np,
                    lit: self.lit,
                },
            )
            .map_err(|e| e.to_string())
    }

    /// RK4 over [t0, t0 + h] with N_p(t) = np0 + rate (t - t0 - offset), fuel held;
    /// returns the integral of the torque over the interval.
    fn rk4(
        &mut self,
        first: Evaluation,
        np_at: impl Fn(f64) -> f64,
        h: f64,
        fuel: f64,
    ) -> Result<f64, String> {
        let x = self.state;
        let along = |k: &[f64; 4], a: f64| -> [f64; 4] { std::array::from_fn(|i| x[i] + a * k[i]) };
        // The measured evaluation with the fuel command of this step.
        let mut k1 = first.rates;
        k1[3] = (fuel.max(0.0) - x[3]) / self.engine.data.governor.actuator_time_constant;
        let e2 = self.evaluate(&along(&k1, 0.5 * h), np_at(0.5 * h), fuel)?;
        let e3 = self.evaluate(&along(&e2.rates, 0.5 * h), np_at(0.5 * h), fuel)?;
        let e4 = self.evaluate(&along(&e3.rates, h), np_at(h), fuel)?;
        let (k2, k3, k4) = (e2.rates, e3.rates, e4.rates);
        self.state =
            std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
        Ok(h / 6.0
            * (first.power_turbine_torque
                + 2.0 * (e2.power_turbine_torque + e3.power_turbine_torque)
                + e4.power_turbine_torque))
    }
}

impl Engines {
    /// Evaluate every engine at the state `st` (the measurement of the next step and the
    /// output sample). A failed engine that left its maps stops (zero torque, noted).
    ///
    /// # Errors
    /// [`SimulateError::Failed`] when a running engine leaves its maps.
    pub fn observe(&mut self, integ: &Integrator<'_>, st: &State) -> Result<(), SimulateError> {
        for u in &mut self.units {
            if u.stopped {
                continue;
            }
            let (np, _) = node_motion(integ, st, u.mount.node);
            let fuel = if u.failed { 0.0 } else { u.state[3] };
            match u.evaluate(&u.state, np, fuel) {
                Ok(e) => u.now = Some(e),
                Err(message) if u.failed => {
                    u.stopped = true;
                    u.now = None;
                    self.notes.push(EngineNote {
                        time: st.t,
                        engine: u.mount.name.clone(),
                        what: format!(
                            "run down beyond its maps ({message}); its torque is zero from here"
                        ),
                    });
                }
                Err(message) => {
                    return Err(SimulateError::Failed {
                        time: st.t,
                        message: format!("engine `{}`: {message}", u.mount.name),
                    })
                }
            }
        }
        Ok(())
    }

    /// Sample the governors at `st`, advance the engines to `st.t + h` and hold the step
    /// mean of each power-turbine torque on its node for the drive train's step.
    ///
    /// # Errors
    /// [`SimulateError::Failed`] when a running engine leaves its maps.
    pub fn advance(
        &mut self,
        scenario: &Scenario,
        integ: &mut Integrator<'_>,
        st: &State,
        h: f64,
    ) -> Result<(), SimulateError> {
        let t = st.t;
        let demand_power = load_power(scenario, t, &self.nominal).max(0.0);
        if scenario.engines.load_sharing {
            self.share_load();
        }
        for u in &mut self.units {
            let node = u.mount.node;
            if u.stopped {
                integ.held_torques[node] = 0.0;
                continue;
            }
            let (np0, rate) = node_motion(integ, st, node);
            let Some(now) = u.now.take() else {
                integ.held_torques[node] = 0.0;
                continue;
            };
            let name = u.mount.name.clone();
            let mut note = |time: f64, what: String| {
                self.notes.push(EngineNote {
                    time,
                    engine: name.clone(),
                    what,
                })
            };
            let lean = u.engine.data.combustor.lean_limit;
            if u.lit && now.stations.fuel_air_ratio < lean {
                u.lit = false;
                u.failed = true;
                note(
                    t,
                    format!(
                        "flame_out: fuel-air ratio {:.5} below the lean limit {lean}",
                        now.stations.fuel_air_ratio
                    ),
                );
            }
            let fail_inside = u.fail_at.filter(|&tf| !u.failed && tf < t + h);
            let (first_len, now) = match fail_inside {
                Some(tf) if tf <= t => {
                    u.failed = true;
                    u.lit = false;
                    note(tf, "failed (fuel cut, flame-out)".into());
                    let fresh = u.evaluate(&u.state, np0, 0.0);
                    (h, fresh.map_err(|m| failure(t, &name, &m))?)
                }
                Some(tf) => (tf - t, now),
                None => (h, now),
            };
            let command = if u.failed {
                0.0
            } else {
                let m = Measurement {
                    power_turbine_speed: np0,
                    gas_generator_speed: u.state[0],
                    p3: now.stations.p3,
                    t45: now.stations.t45,
                };
                let demand = demand_power / self.total_design_power;
                let wf = u.governor.update(h, &m, demand);
                let active = u.governor.active();
                if active != u.limiter {
                    for (l, on) in [(u.limiter, false), (active, true)] {
                        if l != Limiter::Governor {
                            note(t, format!("{} {}", l.name(), if on { "on" } else { "off" }));
                        }
                    }
                    u.limiter = active;
                }
                wf
            };
            let mut impulse = u
                .rk4(now, |s| np0 + rate * s, first_len, command)
                .map_err(|m| failure(t, &name, &m));
            if let (Ok(first), Some(tf)) = (&impulse, fail_inside.filter(|&tf| tf > t)) {
                u.failed = true;
                u.lit = false;
                note(tf, "failed (fuel cut, flame-out)".into());
                let offset = tf - t;
                let np_f = np0 + rate * offset;
                let rest = u
                    .evaluate(&u.state, np_f, 0.0)
                    .and_then(|e| u.rk4(e, |s| np_f + rate * s, h - offset, 0.0));
                impulse = rest.map(|r| first + r).map_err(|m| failure(t, &name, &m));
            }
            integ.held_torques[node] = match impulse {
                Ok(j) => j / h,
                Err(_) if u.failed => {
                    u.stopped = true;
                    note(
                        t,
                        "run down beyond its maps; its torque is zero from here".into(),
                    );
                    0.0
                }
                Err(e) => return Err(e),
            };
        }
        Ok(())
    }

    /// Torque matching (docs/engine.md, "Load sharing"): each running engine's governor
    /// sees its torque deficit against the most loaded running engine, torques measured
    /// at the step start as fractions of each engine's design torque.
    fn share_load(&mut self) {
        // Two passes over the units, no per-step allocation: the highest fraction, then
        // each governor's deficit against it.
        let highest = self
            .units
            .iter()
            .filter_map(Unit::torque_fraction)
            .fold(f64::NEG_INFINITY, f64::max);
        for u in &mut self.units {
            if let Some(q) = u.torque_fraction() {
                u.governor.share_load(highest - q);
            }
        }
    }

    /// Output column names for the engines `which` (indices into the model's engines).
    pub fn column_names(&self, which: &[usize]) -> Vec<String> {
        let mut names = Vec::new();
        for &i in which {
            let n = &self.units[i].mount.name;
            for q in COLUMNS {
                names.push(format!("{n}.{q}"));
            }
        }
        names
    }

    /// Values of the columns of [`Self::column_names`] at the last [`Self::observe`].
    pub fn sample(
        &self,
        which: &[usize],
        integ: &Integrator<'_>,
        st: &State,
        push: &mut dyn FnMut(f64),
    ) {
        for &i in which {
            let u = &self.units[i];
            let d = &u.engine.design;
            let (np, _) = node_motion(integ, st, u.mount.node);
            let (torque, t45) = match &u.now {
                Some(e) => (e.power_turbine_torque, e.stations.t45),
                // Stopped: no torque; the gas path has cooled towards ambient.
                None => (0.0, u.engine.data.ambient.temperature),
            };
            push(100.0 * u.state[0] / d.state.gas_generator_speed);
            push(100.0 * np / d.power_turbine_speed);
            push(u.state[3]);
            push(torque);
            push(torque * np);
            push(t45);
        }
    }
}

/// Engine output quantities, in column order: N_g and N_p in % of design, fuel flow
/// kg/s, power-turbine torque N m and power W, T45 K.
pub const COLUMNS: [&str; 6] = ["ng", "np", "fuel_flow", "torque", "power", "t45"];

fn failure(t: f64, engine: &str, message: &str) -> SimulateError {
    SimulateError::Failed {
        time: t,
        message: format!("engine `{engine}`: {message}"),
    }
}

/// Scheduled failure time of each engine.
pub(super) fn failure_times(
    model: &Model,
    scenario: &Scenario,
) -> Result<Vec<Option<f64>>, SimulateError> {
    let mut out = vec![None; model.engines.len()];
    for ev in &scenario.engine_events {
        match ev.action {
            EngineAction::Fail => {
                if out[ev.engine].is_some() {
                    return Err(SimulateError::setup(
                        format!(
                            "engine `{}` fails twice ({})",
                            model.engines[ev.engine].name, ev.origin
                        ),
                        "give one failure per engine",
                    ));
                }
                out[ev.engine] = Some(ev.time);
            }
        }
    }
    Ok(out)
}
