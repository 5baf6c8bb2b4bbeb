//! The engine on its own: gas generator, combustor, fuel actuator and the
//! power-turbine shaft with a rotor-like load (torque proportional to speed
//! squared at fixed collective, inertia of the driven train referred to the
//! power turbine), integrated by RK4 at a fixed step with the sampled fuel
//! control. Limits that act, excursions beyond the maps and flame-out are
//! reported as [`Event`]s.

use super::control::{FuelSchedule, Governor, Limiter, Measurement};
use super::error::EngineError;
use super::integrate::rk4_step_from;
use super::maps::OffMap;
use super::model::{Engine, EngineInput, EngineState, Evaluation};
use super::steady::{operating_line, operating_point_at_power, MAX_FUEL_FLOW_RATIO};
use crate::signal::number::number_text;
use crate::text::sig;

/// Largest load demand a transient or a linear model accepts, as a fraction of
/// design power (the steady line of the T700 data ends near 1.2, docs/engine.md).
pub const MAX_LOAD_DEMAND: f64 = 1.2;

/// Load demand: shaft power at design speed as a fraction of design power.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadStep {
    /// Demand before the step.
    pub before: f64,
    /// Demand after the step.
    pub after: f64,
    /// Time of the step, s.
    pub at: f64,
}

impl LoadStep {
    /// Demand at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        if t < self.at {
            self.before
        } else {
            self.after
        }
    }
}

/// How the fuel is set.
#[derive(Clone, Debug, PartialEq)]
pub enum Fueling {
    /// Closed loop; `anticipation` feeds the load demand forward.
    Governed {
        /// Use load-demand (collective) anticipation.
        anticipation: bool,
    },
    /// Open loop.
    Schedule(FuelSchedule),
}

/// Parameters of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientParams {
    /// End time, s.
    pub duration: f64,
    /// Fixed step, s.
    pub dt: f64,
    /// Load demand.
    pub load: LoadStep,
    /// Fuel control.
    pub fueling: Fueling,
    /// Keep every n-th step in the output.
    pub output_every: usize,
}

/// Kinds of reported events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A fuel-control loop other than the governor set the fuel.
    Limiter(Limiter),
    /// Compressor beyond its surge line.
    Surge,
    /// Compressor beyond its choke line.
    Choke,
    /// Compressor speed outside its speed lines.
    CompressorSpeedOffMap,
    /// Power turbine outside its map.
    PowerTurbineOffMap,
    /// T45 above its limit.
    OverTemperature,
    /// Gas-generator speed above its limit.
    GasGeneratorOverspeed,
    /// Power-turbine speed above its limit.
    PowerTurbineOverspeed,
    /// The fuel-air ratio fell below the lean limit: the flame went out.
    FlameOut,
}

impl EventKind {
    /// Name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Limiter(l) => l.name(),
            EventKind::Surge => "compressor_surge_line",
            EventKind::Choke => "compressor_choke_line",
            EventKind::CompressorSpeedOffMap => "compressor_speed_off_map",
            EventKind::PowerTurbineOffMap => "power_turbine_off_map",
            EventKind::OverTemperature => "t45_above_limit",
            EventKind::GasGeneratorOverspeed => "gas_generator_overspeed",
            EventKind::PowerTurbineOverspeed => "power_turbine_overspeed",
            EventKind::FlameOut => "flame_out",
        }
    }
}

/// An interval during which a condition held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// What.
    pub kind: EventKind,
    /// Start, s.
    pub start: f64,
    /// End, s (`None`: still active at the end of the run).
    pub end: Option<f64>,
}

/// One output row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Engine states.
    pub state: EngineState,
    /// Power-turbine speed, rad/s.
    pub power_turbine_speed: f64,
    /// Fuel command, kg/s.
    pub fuel_command: f64,
    /// Load demand (power fraction).
    pub demand: f64,
    /// Net power-turbine shaft power, W.
    pub shaft_power: f64,
    /// Power absorbed by the load, W.
    pub load_power: f64,
    /// T45, K.
    pub t45: f64,
    /// Compressor pressure ratio.
    pub pressure_ratio: f64,
    /// Compressor beta.
    pub beta: f64,
    /// Loop setting the fuel.
    pub limiter: Limiter,
}

/// Summary of the speed and fuel response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response {
    /// Lowest power-turbine speed after the load step over the reference (negative: droop).
    pub peak_speed_deviation: f64,
    /// Time of that extreme after the step, s.
    pub peak_time: f64,
    /// Time after the step until the speed is back within 0.5 % of the reference for good, s.
    pub recovery_time: Option<f64>,
    /// Final speed deviation (fraction).
    pub final_speed_deviation: f64,
    /// Fuel flow before the step, kg/s.
    pub fuel_initial: f64,
    /// Largest fuel flow, kg/s.
    pub fuel_peak: f64,
    /// Fuel flow at the end, kg/s.
    pub fuel_final: f64,
    /// Highest T45, K.
    pub t45_peak: f64,
}

/// A run's output.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientResult {
    /// Sampled rows.
    pub samples: Vec<Sample>,
    /// Events in order of start.
    pub events: Vec<Event>,
    /// Speed and fuel response.
    pub response: Response,
    /// Why the run stopped before `duration`, if it did.
    pub stopped: Option<String>,
}

/// Interval bookkeeping of events.
#[derive(Default)]
struct EventLog {
    events: Vec<Event>,
    open: Vec<(EventKind, usize)>,
}

impl EventLog {
    fn observe(&mut self, kind: EventKind, on: bool, t: f64) {
        let idx = self.open.iter().position(|(k, _)| *k == kind);
        match (on, idx) {
            (true, None) => {
                self.open.push((kind, self.events.len()));
                self.events.push(Event {
                    kind,
                    start: t,
                    end: None,
                });
            }
            (false, Some(i)) => {
                let (_, e) = self.open.remove(i);
                self.events[e].end = Some(t);
            }
            _ => {}
        }
    }
}

/// Load torque at power-turbine speed `np` for demand `demand`: the rotor's
/// torque at fixed collective grows with the square of its speed.
pub fn load_torque(engine: &Engine, demand: f64, np: f64) -> f64 {
    let np_d = engine.design.power_turbine_speed;
    demand * engine.design.power / np_d * (np / np_d).powi(2)
}

/// Steady fuel flow against power fraction along the operating line (the anticipation table).
pub fn anticipation_table(engine: &Engine) -> Result<Vec<(f64, f64)>, EngineError> {
    let wf_d = engine.design.state.fuel_flow;
    let flows: Vec<f64> = (0..=8).map(|k| wf_d * (0.4 + 0.0875 * k as f64)).collect();
    let line = operating_line(engine, &flows)?;
    Ok(line
        .iter()
        .map(|p| (p.power / engine.design.power, p.state.fuel_flow))
        .collect())
}

/// Run the engine with its load from the steady state at the initial demand.
pub fn simulate(engine: &Engine, params: &TransientParams) -> Result<TransientResult, EngineError> {
    if !(params.dt > 0.0
        && params.dt <= 0.01
        && params.duration > 0.0
        && params.duration / params.dt <= 1e8)
    {
        return Err(EngineError::InvalidArgument(format!(
            "step {} s must lie in (0, 0.01] and the duration {} s must be positive, \
             at most 1e8 steps",
            number_text(params.dt),
            number_text(params.duration)
        )));
    }
    let load = params.load;
    // A step at or after the end would leave a run without the step it was asked for.
    if !(load.at >= 0.0 && load.at < params.duration) {
        return Err(EngineError::InvalidArgument(format!(
            "the step time {} s is not inside the run [0, {}) s; give --step-time below --duration",
            number_text(load.at),
            number_text(params.duration)
        )));
    }
    if !(load.before > 0.0
        && load.after > 0.0
        && load.before <= MAX_LOAD_DEMAND
        && load.after <= MAX_LOAD_DEMAND)
    {
        return Err(EngineError::InvalidArgument(format!(
            "load demand {} -> {} must lie in (0, {MAX_LOAD_DEMAND}] of design power",
            number_text(load.before),
            number_text(load.after)
        )));
    }
    if let Fueling::Schedule(schedule) = &params.fueling {
        let (lowest, highest) = schedule.bounds();
        let top = MAX_FUEL_FLOW_RATIO * engine.design.state.fuel_flow;
        if !(lowest >= 0.0 && highest <= top) {
            return Err(EngineError::InvalidArgument(format!(
                "the fuel schedule runs from {} to {} kg/s; it must stay within 0..{} kg/s \
                 ({MAX_FUEL_FLOW_RATIO} times the design flow, beyond any operating point): \
                 give a --fuel-step in that range",
                sig(lowest, 4),
                sig(highest, 4),
                sig(top, 4)
            )));
        }
    }
    let np_d = engine.design.power_turbine_speed;
    let start = operating_point_at_power(engine, load.before * engine.design.power, np_d)?;
    let mut governor = match &params.fueling {
        Fueling::Governed { anticipation } => {
            let table = if *anticipation {
                Some(anticipation_table(engine)?)
            } else {
                None
            };
            Some(Governor::new(
                engine,
                table,
                start.state.fuel_flow,
                load.before,
            ))
        }
        Fueling::Schedule(_) => None,
    };
    let inertia = engine.data.spools.power_turbine_inertia + engine.data.load_inertia;
    let limits = &engine.data.limits;
    let mut x = [
        start.state.gas_generator_speed,
        start.state.combustor_pressure,
        start.state.combustor_temperature,
        start.state.fuel_flow,
        np_d,
    ];
    let mut lit = true;
    let mut log = EventLog::default();
    let mut samples = Vec::new();
    let steps = (params.duration / params.dt).round() as usize;
    let every = params.output_every.max(1);
    let mut stopped = None;
    let mut fuel_peak: f64 = x[3];
    let mut t45_peak: f64 = 0.0;
    let (mut peak_dev, mut peak_time) = (0.0_f64, 0.0);
    let mut last_outside = None;
    let evaluate = |x: &[f64; 5], cmd: f64, lit: bool| -> Result<Evaluation, EngineError> {
        let state = EngineState::from_array([x[0], x[1], x[2], x[3]]);
        engine.evaluate(
            &state,
            &EngineInput {
                fuel_command: cmd,
                power_turbine_speed: x[4],
                lit,
            },
        )
    };
    for k in 0..=steps {
        let t = k as f64 * params.dt;
        let demand = load.at(t);
        let here = match evaluate(&x, x[3], lit) {
            Ok(e) => e,
            Err(e) => {
                stopped = Some(format!("at t = {t:.3} s: {e}"));
                break;
            }
        };
        let s = here.stations;
        let m = Measurement {
            power_turbine_speed: x[4],
            gas_generator_speed: x[0],
            p3: s.p3,
            t45: s.t45,
        };
        let command = match (&mut governor, &params.fueling) {
            _ if !lit => 0.0,
            (Some(g), _) => g.update(params.dt, &m, demand),
            (None, Fueling::Schedule(schedule)) => schedule.at(t),
            (None, Fueling::Governed { .. }) => unreachable!("a governed run has a governor"),
        };
        let limiter = governor
            .as_ref()
            .map_or(Limiter::Governor, Governor::active);
        for l in [
            Limiter::Acceleration,
            Limiter::Deceleration,
            Limiter::Temperature,
            Limiter::GasGeneratorSpeed,
        ] {
            log.observe(EventKind::Limiter(l), limiter == l, t);
        }
        log.observe(
            EventKind::Surge,
            s.compressor_off_map == Some(OffMap::Surge),
            t,
        );
        log.observe(
            EventKind::Choke,
            s.compressor_off_map == Some(OffMap::Choke),
            t,
        );
        log.observe(
            EventKind::CompressorSpeedOffMap,
            matches!(
                s.compressor_off_map,
                Some(OffMap::SpeedBelow | OffMap::SpeedAbove)
            ),
            t,
        );
        log.observe(
            EventKind::PowerTurbineOffMap,
            s.power_turbine_off_map.is_some(),
            t,
        );
        log.observe(
            EventKind::OverTemperature,
            s.t45 > limits.power_turbine_inlet_temperature,
            t,
        );
        log.observe(
            EventKind::GasGeneratorOverspeed,
            x[0] > limits.gas_generator_speed * engine.design.state.gas_generator_speed,
            t,
        );
        log.observe(
            EventKind::PowerTurbineOverspeed,
            x[4] > limits.power_turbine_speed * np_d,
            t,
        );
        if lit && s.fuel_air_ratio < engine.data.combustor.lean_limit {
            lit = false;
            log.observe(EventKind::FlameOut, true, t);
        }
        fuel_peak = fuel_peak.max(x[3]);
        t45_peak = t45_peak.max(s.t45);
        let dev = x[4] / np_d - 1.0;
        if t >= load.at {
            if dev.abs() > peak_dev.abs() {
                (peak_dev, peak_time) = (dev, t - load.at);
            }
            if dev.abs() > 0.005 {
                last_outside = Some(t);
            }
        }
        if k % every == 0 || k == steps {
            samples.push(Sample {
                time: t,
                state: EngineState::from_array([x[0], x[1], x[2], x[3]]),
                power_turbine_speed: x[4],
                fuel_command: command,
                demand,
                shaft_power: here.power_turbine_torque * x[4],
                load_power: load_torque(engine, demand, x[4]) * x[4],
                t45: s.t45,
                pressure_ratio: s.pressure_ratio,
                beta: s.compressor_beta,
                limiter,
            });
        }
        if k == steps {
            break;
        }
        let mut rhs = |tau: f64, y: &[f64; 5]| -> Result<[f64; 5], EngineError> {
            let e = evaluate(y, command, lit)?;
            let q_load = load_torque(engine, load.at(tau), y[4]);
            let r = e.rates;
            Ok([
                r[0],
                r[1],
                r[2],
                r[3],
                (e.power_turbine_torque - q_load) / inertia,
            ])
        };
        // The first stage is the evaluation the control already measured.
        let r = here.rates;
        let tau = engine.data.governor.actuator_time_constant;
        let k1 = [
            r[0],
            r[1],
            r[2],
            (command.max(0.0) - x[3]) / tau,
            (here.power_turbine_torque - load_torque(engine, demand, x[4])) / inertia,
        ];
        match rk4_step_from(&mut rhs, t, &x, params.dt, &k1) {
            Ok(next) => x = next,
            Err(e) => {
                stopped = Some(format!("at t = {t:.3} s: {e}"));
                break;
            }
        }
    }
    let last = samples.last().copied();
    let end = last.map_or(0.0, |s| s.time);
    let recovery_time = match last_outside {
        None => Some(0.0),
        Some(t) if t < end - 1e-9 => Some(t + params.dt - load.at),
        Some(_) => None,
    };
    let response = Response {
        peak_speed_deviation: peak_dev,
        peak_time,
        recovery_time: if end >= load.at { recovery_time } else { None },
        final_speed_deviation: last.map_or(0.0, |s| s.power_turbine_speed / np_d - 1.0),
        fuel_initial: start.state.fuel_flow,
        fuel_peak,
        fuel_final: last.map_or(0.0, |s| s.state.fuel_flow),
        t45_peak,
    };
    Ok(TransientResult {
        samples,
        events: log.events,
        response,
        stopped,
    })
}
