//! Electric machines of the variators and the optional battery buffer.
//!
//! A machine sits on a network shaft through a variator gearbox
//! (`machine speed = gear_ratio x shaft speed`, ideal, so the torque on the
//! shaft is `gear_ratio x machine torque`). It has torque, speed and power
//! limits, one efficiency for both directions (seed 003: electric variators
//! up to 94.5 %) and a first-order torque response to its command.
//! Electric power drawn from the DC link: `P_m / eta` when motoring
//! (`P_m = T w > 0` delivered to the shaft), `P_m eta` when generating.

use super::error::TransmissionError;

/// One electric machine.
#[derive(Clone, Debug, PartialEq)]
pub struct Machine {
    /// Element name.
    pub name: String,
    /// Network shaft it drives.
    pub shaft: String,
    /// Machine speed over shaft speed (variator gearbox).
    pub gear_ratio: f64,
    /// Largest torque magnitude at the machine, N m.
    pub max_torque: f64,
    /// Largest speed magnitude, rad/s.
    pub max_speed: f64,
    /// Largest power magnitude, W.
    pub max_power: f64,
    /// Efficiency in (0, 1], both directions.
    pub efficiency: f64,
    /// Time constant of the torque response, s (0: instantaneous).
    pub time_constant: f64,
}

impl Machine {
    /// Check the parameters.
    ///
    /// # Errors
    /// [`TransmissionError::Parameter`] naming the machine and the field.
    pub fn validate(&self) -> Result<(), TransmissionError> {
        let bad = |detail: String| {
            Err(TransmissionError::Parameter {
                element: format!("machine `{}`", self.name),
                detail,
            })
        };
        if !(self.gear_ratio.is_finite() && self.gear_ratio != 0.0) {
            return bad(format!(
                "gear_ratio {} must be finite and non-zero",
                self.gear_ratio
            ));
        }
        for (key, v) in [
            ("max_torque", self.max_torque),
            ("max_speed", self.max_speed),
            ("max_power", self.max_power),
        ] {
            if v.is_nan() || v <= 0.0 {
                return bad(format!("{key} {v} must be positive"));
            }
        }
        if !(self.efficiency > 0.0 && self.efficiency <= 1.0) {
            return bad(format!(
                "efficiency {} must lie in (0, 1] (seed 003: up to 0.945 for electric variators)",
                self.efficiency
            ));
        }
        if !(self.time_constant >= 0.0 && self.time_constant.is_finite()) {
            return bad(format!(
                "time_constant {} must be zero or positive",
                self.time_constant
            ));
        }
        Ok(())
    }

    /// Electric power drawn for mechanical power `p_mech` delivered to the
    /// shaft (negative when generating).
    pub fn electric_power(&self, p_mech: f64) -> f64 {
        if p_mech >= 0.0 {
            p_mech / self.efficiency
        } else {
            p_mech * self.efficiency
        }
    }

    /// Torque after one step `dt` of the first-order response
    /// `tau T' = T_cmd - T` with the command clipped to the torque limit and
    /// to the power limit at `speed` (machine side): exact for a command
    /// held over the step, `T + (T_cmd - T)(1 - e^(-dt/tau))`.
    pub fn torque_step(&self, torque: f64, command: f64, speed: f64, dt: f64) -> f64 {
        let mut limit = self.max_torque;
        if speed.abs() > 0.0 {
            limit = limit.min(self.max_power / speed.abs());
        }
        let cmd = command.clamp(-limit, limit);
        if self.time_constant == 0.0 {
            return cmd;
        }
        torque + (cmd - torque) * (-(-dt / self.time_constant).exp_m1())
    }
}

/// A battery on the DC link: energy store with a power limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Battery {
    /// Usable energy, J.
    pub capacity: f64,
    /// State of charge in [0, 1].
    pub soc: f64,
    /// Largest charge or discharge power, W.
    pub max_power: f64,
}

impl Battery {
    /// Deliver `power` (W, negative: charge) for `dt` seconds; returns the
    /// power actually delivered (limited by `max_power` and by the charge
    /// left or the room to full).
    pub fn step(&mut self, power: f64, dt: f64) -> f64 {
        let mut p = power.clamp(-self.max_power, self.max_power);
        let energy = self.soc * self.capacity;
        if p * dt > energy {
            p = energy / dt;
        }
        if -p * dt > self.capacity - energy {
            p = -(self.capacity - energy) / dt;
        }
        self.soc = ((energy - p * dt) / self.capacity).clamp(0.0, 1.0);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn machine() -> Machine {
        Machine {
            name: "em".into(),
            shaft: "s".into(),
            gear_ratio: 2.0,
            max_torque: 100.0,
            max_speed: 1000.0,
            max_power: 5.0e4,
            efficiency: 0.945,
            time_constant: 0.01,
        }
    }

    #[test]
    fn first_order_torque_step_is_exact_and_limited() {
        let m = machine();
        // 100 steps of 0.1 ms from 0 towards 80 N m: 80 (1 - e^(-t/tau)) at t = 10 ms.
        let mut t = 0.0;
        for _ in 0..100 {
            t = m.torque_step(t, 80.0, 100.0, 1e-4);
        }
        let exact = 80.0 * (1.0 - (-1.0f64).exp());
        assert!((t - exact).abs() < 1e-12 * exact, "{t} vs {exact}");
        // the command is clipped to max_power / speed = 50 N m at 1000 rad/s
        let mut t = 0.0;
        for _ in 0..2000 {
            t = m.torque_step(t, 80.0, 1000.0, 1e-4);
        }
        assert!((t - 50.0).abs() < 1e-6, "{t}");
        assert_eq!(m.electric_power(945.0), 1000.0);
        assert!((m.electric_power(-1000.0) + 945.0).abs() < 1e-12);
        let mut bad = machine();
        bad.efficiency = 1.2;
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("efficiency"));
    }

    #[test]
    fn battery_integrates_energy_and_stops_at_empty_and_full() {
        let mut b = Battery {
            capacity: 3.6e6,
            soc: 0.5,
            max_power: 1.0e4,
        };
        // 1 kW for 600 s takes 0.6 MJ: soc 0.5 - 0.6/3.6.
        for _ in 0..600 {
            assert_eq!(b.step(1.0e3, 1.0), 1.0e3);
        }
        assert!((b.soc - (0.5 - 0.6 / 3.6)).abs() < 1e-12);
        // asking 20 kW gives the 10 kW limit
        assert_eq!(b.step(2.0e4, 1.0), 1.0e4);
        // draining: the last step delivers only what is left
        let mut b = Battery {
            capacity: 100.0,
            soc: 0.01,
            max_power: 1e3,
        };
        assert_eq!(b.step(10.0, 1.0), 1.0);
        assert_eq!(b.soc, 0.0);
        let mut b = Battery {
            capacity: 100.0,
            soc: 0.99,
            max_power: 1e3,
        };
        assert!((b.step(-10.0, 1.0) + 1.0).abs() < 1e-12);
        assert_eq!(b.soc, 1.0);
    }
}
