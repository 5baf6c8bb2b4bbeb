//! Fuel control: open-loop fuel schedules, and the closed-loop governor that
//! holds the power-turbine speed (isochronous PI with collective/load-demand
//! anticipation, as the T700 ECU/HMU pair described by Ballin 1988,
//! literature-and-data.md 2.2), with min-selected temperature and
//! gas-generator speed limiters and acceleration/deceleration limits on
//! Wf/P3 against corrected gas-generator speed. It is a sampled controller,
//! called once per step.

use super::data::interpolate;
use super::model::Engine;

/// Open-loop fuel flow against time, kg/s.
#[derive(Clone, Debug, PartialEq)]
pub enum FuelSchedule {
    /// Constant.
    Constant(f64),
    /// `before` until `at`, then `after`.
    Step {
        /// Fuel flow before the step.
        before: f64,
        /// Fuel flow after it.
        after: f64,
        /// Time of the step, s.
        at: f64,
    },
    /// Linear from `from` at `start` to `to` at `end`, constant outside.
    Ramp {
        /// Initial fuel flow.
        from: f64,
        /// Final fuel flow.
        to: f64,
        /// Start, s.
        start: f64,
        /// End, s.
        end: f64,
    },
    /// Linear interpolation in (time, fuel flow) points, constant outside.
    Table(Vec<(f64, f64)>),
}

impl FuelSchedule {
    /// Smallest and largest fuel flow the schedule commands, kg/s.
    pub fn bounds(&self) -> (f64, f64) {
        let values: Vec<f64> = match self {
            FuelSchedule::Constant(w) => vec![*w],
            FuelSchedule::Step { before, after, .. } => vec![*before, *after],
            FuelSchedule::Ramp { from, to, .. } => vec![*from, *to],
            FuelSchedule::Table(points) => points.iter().map(|p| p.1).collect(),
        };
        // NaN compares false, so it is caught by the callers' range checks.
        values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &w| {
                (
                    if w < lo || w.is_nan() { w } else { lo },
                    if w > hi || w.is_nan() { w } else { hi },
                )
            })
    }

    /// Fuel flow at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            FuelSchedule::Constant(w) => *w,
            FuelSchedule::Step { before, after, at } => {
                if t < *at {
                    *before
                } else {
                    *after
                }
            }
            FuelSchedule::Ramp {
                from,
                to,
                start,
                end,
            } => {
                if t <= *start {
                    *from
                } else if t >= *end {
                    *to
                } else {
                    from + (to - from) * (t - start) / (end - start)
                }
            }
            FuelSchedule::Table(points) => interpolate(points, t),
        }
    }
}

/// Which loop sets the fuel flow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limiter {
    /// The power-turbine speed governor.
    Governor,
    /// The acceleration limit (maximum Wf/P3).
    Acceleration,
    /// The deceleration limit (minimum Wf/P3).
    Deceleration,
    /// The power-turbine inlet temperature limiter.
    Temperature,
    /// The gas-generator speed limiter.
    GasGeneratorSpeed,
}

impl Limiter {
    /// Name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Limiter::Governor => "governor",
            Limiter::Acceleration => "acceleration_limit",
            Limiter::Deceleration => "deceleration_limit",
            Limiter::Temperature => "temperature_limit",
            Limiter::GasGeneratorSpeed => "gas_generator_speed_limit",
        }
    }
}

/// What the control measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Power-turbine speed, rad/s.
    pub power_turbine_speed: f64,
    /// Gas-generator speed, rad/s.
    pub gas_generator_speed: f64,
    /// Compressor delivery pressure, Pa.
    pub p3: f64,
    /// Power-turbine inlet temperature, K.
    pub t45: f64,
}

/// The sampled fuel control.
#[derive(Clone, Debug, PartialEq)]
pub struct Governor {
    speed_reference: f64,
    design_gas_generator_speed: f64,
    design_fuel: f64,
    design_wf_p3: f64,
    kp: f64,
    ki: f64,
    k_temperature: f64,
    k_speed: f64,
    t45_limit: f64,
    ng_limit: f64,
    acceleration: Vec<(f64, f64)>,
    deceleration: Vec<(f64, f64)>,
    /// Load demand (power fraction) -> steady fuel flow; `None`: no anticipation.
    feedforward: Option<Vec<(f64, f64)>>,
    /// Fuel held when there is no anticipation, kg/s.
    base_fuel: f64,
    load_sharing_gain: f64,
    load_sharing_authority: f64,
    /// Load-sharing rise of the reference (fraction), set by [`Governor::share_load`].
    trim: f64,
    integral: f64,
    command: f64,
    active: Limiter,
}

impl Governor {
    /// A governor holding the design power-turbine speed, starting in
    /// balance at fuel flow `initial_fuel` and load demand `initial_demand`.
    /// `feedforward` maps load demand (power fraction) to steady fuel flow.
    pub fn new(
        engine: &Engine,
        feedforward: Option<Vec<(f64, f64)>>,
        initial_fuel: f64,
        initial_demand: f64,
    ) -> Self {
        let g = &engine.data.governor;
        let d = &engine.design.state;
        let p3_design = d.combustor_pressure / (1.0 - engine.data.combustor.pressure_loss);
        let mut gov = Governor {
            speed_reference: engine.design.power_turbine_speed,
            design_gas_generator_speed: d.gas_generator_speed,
            design_fuel: d.fuel_flow,
            design_wf_p3: d.fuel_flow / p3_design,
            kp: g.proportional_gain,
            ki: g.integral_gain,
            k_temperature: g.temperature_limiter_gain,
            k_speed: g.speed_limiter_gain,
            t45_limit: engine.data.limits.power_turbine_inlet_temperature,
            ng_limit: engine.data.limits.gas_generator_speed,
            acceleration: g.acceleration_limit.clone(),
            deceleration: g.deceleration_limit.clone(),
            feedforward,
            base_fuel: initial_fuel,
            load_sharing_gain: g.load_sharing_gain,
            load_sharing_authority: g.load_sharing_authority,
            trim: 0.0,
            integral: 0.0,
            command: initial_fuel,
            active: Limiter::Governor,
        };
        gov.integral = (initial_fuel - gov.anticipation(initial_demand)) / gov.design_fuel;
        gov
    }

    /// The same governor holding `1 + offset` times its reference (an ECU's reference
    /// tolerance or rigging; `offset` a fraction).
    pub fn with_reference_offset(mut self, offset: f64) -> Self {
        self.speed_reference *= 1.0 + offset;
        self
    }

    /// The power-turbine speed the governor holds, rad/s, load-sharing rise included.
    pub fn speed_reference(&self) -> f64 {
        self.speed_reference * (1.0 + self.trim)
    }

    /// Load sharing (the T700 ECU's torque matching, literature-and-data.md 2.2): raise the
    /// reference by the gain times `deficit`, this engine's torque below the most loaded
    /// engine's (fractions of design torque), within the authority. Two isochronous
    /// governors on one shaft leave the split of the load undetermined (any split holds the
    /// speed); this makes the lower engine take up load until the deficit times the gain
    /// equals the difference of the references.
    pub fn share_load(&mut self, deficit: f64) {
        self.trim = (self.load_sharing_gain * deficit).clamp(0.0, self.load_sharing_authority);
    }

    /// Whether [`Governor::share_load`] acts (a positive gain and authority).
    pub fn shares_load(&self) -> bool {
        self.load_sharing_gain > 0.0 && self.load_sharing_authority > 0.0
    }

    /// The loop that set the last command.
    pub fn active(&self) -> Limiter {
        self.active
    }

    fn anticipation(&self, demand: f64) -> f64 {
        match &self.feedforward {
            Some(table) => interpolate(table, demand),
            None => self.base_fuel,
        }
    }

    /// Acceleration and deceleration fuel limits at a measurement, kg/s.
    pub fn fuel_limits(&self, m: &Measurement) -> (f64, f64) {
        let speed = m.gas_generator_speed / self.design_gas_generator_speed;
        let scale = self.design_wf_p3 * m.p3;
        (
            interpolate(&self.deceleration, speed) * scale,
            interpolate(&self.acceleration, speed) * scale,
        )
    }

    /// Fuel command for the next `dt` seconds.
    pub fn update(&mut self, dt: f64, m: &Measurement, demand: f64) -> f64 {
        let error = (self.speed_reference() - m.power_turbine_speed) / self.speed_reference;
        let ff = self.anticipation(demand);
        let integral = self.integral + self.ki * error * dt;
        let governor = ff + self.design_fuel * (self.kp * error + integral);
        let temperature =
            self.command * (1.0 + self.k_temperature * (self.t45_limit - m.t45) / self.t45_limit);
        let ng = m.gas_generator_speed / self.design_gas_generator_speed;
        let speed = self.command * (1.0 + self.k_speed * (self.ng_limit - ng) / self.ng_limit);
        let (mut wf, mut active) = (governor, Limiter::Governor);
        if temperature < wf {
            (wf, active) = (temperature, Limiter::Temperature);
        }
        if speed < wf {
            (wf, active) = (speed, Limiter::GasGeneratorSpeed);
        }
        let (lo, hi) = self.fuel_limits(m);
        if wf > hi {
            (wf, active) = (hi, Limiter::Acceleration);
        }
        if wf < lo {
            (wf, active) = (lo, Limiter::Deceleration);
        }
        // Clamping anti-windup: while a limit holds the fuel below (above) the
        // governor's demand, the integral stops rising (falling), so the fuel
        // rides the limit schedule as N_g and P3 change and the governor takes
        // over when its demand comes back inside the limits.
        let holds_down = matches!(
            active,
            Limiter::Acceleration | Limiter::Temperature | Limiter::GasGeneratorSpeed
        );
        let frozen =
            (holds_down && error > 0.0) || (active == Limiter::Deceleration && error < 0.0);
        if !frozen {
            self.integral = integral;
        }
        self.command = wf;
        self.active = active;
        wf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedules_are_piecewise_linear() {
        let ramp = FuelSchedule::Ramp {
            from: 0.05,
            to: 0.09,
            start: 1.0,
            end: 3.0,
        };
        assert_eq!(ramp.at(0.0), 0.05);
        assert!((ramp.at(2.0) - 0.07).abs() < 1e-15);
        assert_eq!(ramp.at(5.0), 0.09);
        let step = FuelSchedule::Step {
            before: 0.05,
            after: 0.06,
            at: 1.0,
        };
        assert_eq!((step.at(0.999), step.at(1.0)), (0.05, 0.06));
        let table = FuelSchedule::Table(vec![(0.0, 0.05), (1.0, 0.07), (2.0, 0.06)]);
        assert!((table.at(1.5) - 0.065).abs() < 1e-15);
    }
}
