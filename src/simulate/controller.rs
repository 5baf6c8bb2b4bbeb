//! The `[controller]` of a scenario: the scheduled drive-train LQR
//! ([`crate::control::drive_train`]) acting on machine torques in the time loop.
//!
//! At every sampling instant (period `sample`, zero-order hold) the controller reads the
//! simulate state through the sensors of [`super::controller_gains`] and commands
//!
//! ```text
//! u = -K(sigma) (x - x_ss) = -G(sigma) y + H(sigma) f
//! ```
//!
//! with x the linear model's state mapped from the simulate state y (`x = T y`,
//! `G = K T`), x_ss the model's static equilibrium under the current external torques f
//! at the current rigid spin (`K x_ss = H f`) and sigma the current rotor speed ratio;
//! G and H are interpolated linearly between the scheduled speeds. In a steady state the
//! simulated state is that equilibrium, so u = 0: the machine is a pure damper of the
//! oscillation about the operating point and carries no steady torque (the speed is the
//! business of the engines or of a prescribed speed). The command is clipped to
//! `max_torque` and to `max_power / |omega|`, and the machine torque follows it with the
//! first-order lag `time_constant` (exact over each integration step: the step receives
//! the lag's mean torque over the step, so its impulse is exact).
//! Derivation and validation: docs/control.md, "Closed loop in time".

use crate::control::drive_train::ScheduledController;
use crate::model::{Model, NodeId};

use super::command_notch::CommandNotch;
use super::controller_gains::{scheduled_gains, RigidSpin, Sensor};
use super::controller_spec::ControllerSpec;
use super::dc_link::{electric_power, DcLink};
use super::integrate::{Constraint, Integrator, State};
use super::scenario::Scenario;
use super::system::System;
use super::SimulateError;

/// The controller in the time loop.
pub struct Controller {
    spec: ControllerSpec,
    /// `None` when disabled.
    gains: Option<ScheduledController>,
    sensors: Vec<Sensor>,
    notch: Option<CommandNotch>,
    rigid: RigidSpin,
    reference_speed: f64,
    period: f64,
    next_sample: f64,
    values: Vec<f64>,
    command: Vec<f64>,
    torque: Vec<f64>,
    sigma: f64,
    clipped_now: bool,
    clipped_torque: usize,
    clipped_power: usize,
    samples: usize,
    summary: Vec<String>,
    maps: Vec<Vec<Vec<f64>>>,
    dc_link: Option<DcLink>,
}

impl Controller {
    /// Design the schedule (when enabled) and lay out the sensors.
    ///
    /// # Errors
    /// [`SimulateError::Setup`] naming the `[controller]` when an input's speed is
    /// prescribed, the prescribed speeds leave a speed of a planetary model free or a
    /// `[[ratio]]` schedules one of its gears, the model cannot be linearized or a design
    /// fails.
    pub fn new(
        model: &Model,
        scenario: &Scenario,
        spec: &ControllerSpec,
        system: &System,
        constraints: &[Constraint],
    ) -> Result<Self, SimulateError> {
        for &node in &spec.inputs {
            if let Some(c) = constraints.iter().find(|c| Some(c.q) == system.q_of(node)) {
                return Err(SimulateError::setup(
                    format!(
                        "[controller] at {}: input node `{}` turns with node `{}`, whose speed is \
                         prescribed: a machine torque there does nothing",
                        spec.origin, model.nodes[node].name, model.nodes[c.dof].name
                    ),
                    "put the machine on a node that is free to move",
                ));
            }
        }
        if let (Some(p), Some(r)) = (model.planetaries.first(), scenario.ratios.first()) {
            // The kinematic spin below is built with the model's gear ratios.
            return Err(SimulateError::setup(
                format!(
                    "[controller] at {}: a [[ratio]] schedule (gear `{}`) on a model with a \
                     planetary gear set (`{}`, {}): the controller's spin uses fixed gear ratios",
                    spec.origin, model.gears[r.gear].name, p.name, p.origin
                ),
                "set the rotor speed through prescribed machine speeds ([[speed]]), or run the \
                 [[ratio]] schedule without [controller]",
            ));
        }
        let rigid = RigidSpin::new(model, scenario, system, constraints);
        if let (Some(p), false) = (model.planetaries.first(), rigid.is_kinematic()) {
            // Behind a planetary the steady spin has several free speeds: the sensors'
            // rigid-spin speeds need them all given.
            return Err(SimulateError::setup(
                format!(
                    "[controller] at {}: the prescribed speeds leave a steady speed of the drive \
                     train with the planetary gear set (`{}`, {}) free, so the controller cannot \
                     separate the vibration from the spin",
                    spec.origin, p.name, p.origin
                ),
                "prescribe by [[speed]] enough speeds (engines, the machines' speed-loop \
                 references) to fix every node's speed, as \
                 models/scenarios/uh60a_compound_split_closed_loop.toml",
            ));
        }
        let (gains, sensors, summary, maps) = if spec.enabled {
            let s = scheduled_gains(model, scenario, spec, system)?;
            (Some(s.controller), s.sensors, s.summary, s.maps)
        } else {
            (None, Vec::new(), Vec::new(), Vec::new())
        };
        let m = spec.inputs.len();
        let period = spec.period(scenario.settings.step);
        Ok(Controller {
            period,
            next_sample: 0.0,
            values: vec![0.0; sensors.len()],
            command: vec![0.0; m],
            torque: vec![0.0; m],
            sigma: 1.0,
            clipped_now: false,
            clipped_torque: 0,
            clipped_power: 0,
            samples: 0,
            reference_speed: model.reference.speed,
            spec: spec.clone(),
            gains,
            sensors,
            notch: (!spec.notch_orders.is_empty())
                .then(|| CommandNotch::new(&spec.notch_orders, spec.notch_quality, period)),
            rigid,
            summary,
            maps,
            dc_link: spec.battery.as_ref().map(DcLink::new),
        })
    }

    /// The linear model's state x = T y mapped from the simulate state with the map of
    /// scheduled speed number `point` (`None` when disabled or out of range): the
    /// perturbation about the rigid spin, angles up to a rigid rotation.
    pub fn mapped_state(
        &self,
        integ: &Integrator<'_>,
        st: &State,
        point: usize,
    ) -> Option<Vec<f64>> {
        let t = self.maps.get(point)?;
        let omega_ref = self.rigid.reference_speed(integ, st);
        let y: Vec<f64> = self
            .sensors
            .iter()
            .take(t.first()?.len())
            .map(|s| s.read(integ, st, &self.rigid, omega_ref))
            .collect();
        Some(
            t.iter()
                .map(|row| row.iter().zip(&y).map(|(a, b)| a * b).sum())
                .collect(),
        )
    }

    /// The command u of the last sample (before the machine lag), N m per input.
    pub fn command(&self) -> &[f64] {
        &self.command
    }

    /// One line per scheduled speed: the design's open- and closed-loop targeted pole.
    pub fn summary(&self) -> &[String] {
        &self.summary
    }

    /// The scheduled speed ratio of the last sample.
    pub fn scheduled_speed(&self) -> f64 {
        self.sigma
    }

    /// Take the first sample at the start of the run (the next one is a period later).
    pub fn prime(&mut self, integ: &Integrator<'_>, st: &State) {
        self.sample(integ, st);
        self.next_sample = st.t + self.period;
    }

    /// Sample the state when a sampling instant is due and set the machine torques of
    /// the next integration step of length `h` (`integ.control_torques`).
    pub fn before_step(&mut self, integ: &mut Integrator<'_>, st: &State, h: f64) {
        if st.t >= self.next_sample - 1e-9 * h {
            self.sample(integ, st);
            while self.next_sample <= st.t + 1e-9 * h {
                self.next_sample += self.period;
            }
        }
        if !self.spec.enabled {
            return;
        }
        let n_nodes = integ.model.nodes.len();
        integ.control_torques.resize(n_nodes, 0.0);
        integ.control_torques.iter_mut().for_each(|x| *x = 0.0);
        let tc = self.spec.time_constant;
        for (i, &node) in self.spec.inputs.iter().enumerate() {
            let (u, tau0) = (self.command[i], self.torque[i]);
            let (mean, end) = if tc > 0.0 {
                let decay = (-h / tc).exp();
                // Mean of u + (tau0 - u) e^(-t/T) over the step, and its end value.
                (
                    u + (tau0 - u) * tc / h * (1.0 - decay),
                    u + (tau0 - u) * decay,
                )
            } else {
                (u, u)
            };
            integ.control_torques[node] += mean;
            self.torque[i] = end;
        }
        if let Some(link) = &mut self.dc_link {
            let integ = &*integ;
            let applied = self
                .spec
                .inputs
                .iter()
                .map(|&node| integ.control_torques[node]);
            let demand =
                net_electric_power(integ, st, &self.spec.inputs, applied, self.spec.efficiency);
            link.draw(demand, h);
        }
    }

    /// Read the sensors and compute the clipped command (zero before `start`).
    pub fn sample(&mut self, integ: &Integrator<'_>, st: &State) {
        let omega_ref = self.rigid.reference_speed(integ, st);
        self.sigma = omega_ref / self.reference_speed;
        self.samples += 1;
        self.clipped_now = false;
        let Some(gains) = &self.gains else {
            return;
        };
        if st.t < self.spec.start {
            self.command.iter_mut().for_each(|u| *u = 0.0);
            return;
        }
        for (value, sensor) in self.values.iter_mut().zip(&self.sensors) {
            *value = sensor.read(integ, st, &self.rigid, omega_ref);
        }
        gains.control(self.sigma.abs(), &self.values, &mut self.command);
        if let Some(notch) = &mut self.notch {
            notch.apply(omega_ref, &mut self.command);
        }
        let (mut by_torque, mut by_power) = (false, false);
        for (i, &node) in self.spec.inputs.iter().enumerate() {
            let u = self.command[i];
            let mut limit = self.spec.max_torque.unwrap_or(f64::INFINITY);
            let mut power_bound = false;
            if let Some(p) = self.spec.max_power {
                let omega = integ.node_speed(st, node).abs();
                if omega > 0.0 && p / omega < limit {
                    limit = p / omega;
                    power_bound = true;
                }
            }
            if u.abs() > limit {
                self.command[i] = limit.copysign(u);
                by_power |= power_bound;
                by_torque |= !power_bound;
            }
        }
        let mut by_battery = false;
        if let Some(link) = &mut self.dc_link {
            let commanded = self.command.iter().copied();
            let demand = net_electric_power(
                integ,
                st,
                &self.spec.inputs,
                commanded,
                self.spec.efficiency,
            );
            by_battery = link.limit(&mut self.command, demand, self.period);
        }
        self.clipped_torque += usize::from(by_torque);
        self.clipped_power += usize::from(by_power);
        self.clipped_now = by_torque || by_power || by_battery;
    }

    /// Output column names.
    pub fn column_names(&self, model: &Model) -> Vec<String> {
        let c = &self.spec.name;
        let mut names = vec![format!("{c}.speed")];
        for &node in &self.spec.inputs {
            let n = &model.nodes[node].name;
            names.push(format!("{c}.{n}.torque"));
            names.push(format!("{c}.{n}.power"));
            names.push(format!("{c}.{n}.electric_power"));
        }
        names.push(format!("{c}.clipped"));
        if self.dc_link.is_some() {
            names.push(format!("{c}.battery_soc"));
            names.push(format!("{c}.battery_power"));
        }
        names
    }

    /// This sample's values of [`Self::column_names`].
    pub fn columns(&self, integ: &Integrator<'_>, st: &State, push: &mut dyn FnMut(f64)) {
        push(self.sigma);
        let eta = self.spec.efficiency;
        for (i, &node) in self.spec.inputs.iter().enumerate() {
            // + 0.0: no "-0" in the CSV.
            let torque = self.torque[i] + 0.0;
            let power = torque * integ.node_speed(st, node);
            push(torque);
            push(power);
            push(electric_power(power, eta));
        }
        push(if self.clipped_now { 1.0 } else { 0.0 });
        if let Some(link) = &self.dc_link {
            push(link.state_of_charge());
            push(link.power() + 0.0);
        }
    }

    /// How often the limits clipped the command, for the run's notes (`None`: never).
    pub fn clipping_note(&self) -> Option<String> {
        (self.clipped_torque + self.clipped_power > 0).then(|| {
            format!(
                "controller `{}`: the command was clipped at {} of {} samples by max_torque and \
                 at {} by max_power",
                self.spec.name, self.clipped_torque, self.samples, self.clipped_power
            )
        })
    }

    /// What the battery limited, for the run's notes (`None`: nothing, or no battery).
    pub fn battery_note(&self) -> Option<String> {
        self.dc_link
            .as_ref()
            .and_then(|link| link.note(&self.spec.name, self.samples))
    }
}

/// Net electric power (W) the machines on `inputs` draw from the DC link with `torques`
/// at the state's speeds.
fn net_electric_power(
    integ: &Integrator<'_>,
    st: &State,
    inputs: &[NodeId],
    torques: impl Iterator<Item = f64>,
    eta: f64,
) -> f64 {
    inputs
        .iter()
        .zip(torques)
        .map(|(&node, torque)| electric_power(torque * integ.node_speed(st, node), eta))
        .sum()
}
