//! The machines' DC link under a `[controller]`: the electric power each machine draws
//! and, optionally, a battery that buffers their sum (seed 003: the variator power path
//! with a battery buffer).
//!
//! Without a battery the link is an ideal source and sink: the net electric power is
//! reported, never limited. With one, the battery delivers the net power (positive:
//! discharging) within its power limit and its charge. Before each sample is held, the
//! commanded torques are scaled by one factor so that their net electric power at the
//! sample's speeds is what the battery can deliver or take over the held period; the
//! electric power of each machine is linear in a positive factor (motoring P / eta,
//! generating P eta keeps its sign), so the scaling meets the limit exactly and keeps
//! equal torques equal. The state of charge integrates the power of the torques actually
//! applied over each integration step; a machine lag (`time_constant`) can ask for more
//! than the limit allows, which is counted and reported (the battery is clamped empty or
//! full, the torque is not changed again).

use crate::transmission::Battery;

/// `[controller] battery`, validated and in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct BatterySpec {
    /// Usable energy, J.
    pub capacity: f64,
    /// Largest charge or discharge power, W (`None`: none).
    pub max_power: Option<f64>,
    /// State of charge at the start, in [0, 1].
    pub state_of_charge: f64,
}

/// Electric power a machine draws from the link for mechanical power `p` (W, positive
/// motoring): `p / eta` motoring, `p eta` generating.
pub fn electric_power(p: f64, eta: f64) -> f64 {
    if p > 0.0 {
        p / eta
    } else {
        p * eta
    }
}

/// The battery in the time loop, with what it limited.
#[derive(Clone, Debug)]
pub struct DcLink {
    battery: Battery,
    /// Power the battery delivered over the last integration step, W (negative: charging).
    power: f64,
    /// Samples whose command the battery scaled down.
    limited: usize,
    /// Integration steps whose applied torques asked for more than the battery had.
    overrun: usize,
}

impl DcLink {
    /// The battery of `spec` at its initial charge.
    pub fn new(spec: &BatterySpec) -> Self {
        DcLink {
            battery: Battery {
                capacity: spec.capacity,
                soc: spec.state_of_charge,
                max_power: spec.max_power.unwrap_or(f64::INFINITY),
            },
            power: 0.0,
            limited: 0,
            overrun: 0,
        }
    }

    /// Scale `commands` so that their net electric power `demand` (W, at the sample's
    /// speeds) can be delivered or stored for the `period` they are held. Returns whether
    /// it scaled them.
    pub fn limit(&mut self, commands: &mut [f64], demand: f64, period: f64) -> bool {
        let b = &self.battery;
        let stored = b.soc * b.capacity;
        let discharge = b.max_power.min(stored / period);
        let charge = b.max_power.min((b.capacity - stored) / period);
        let scale = if demand > discharge {
            discharge / demand
        } else if -demand > charge {
            charge / -demand
        } else {
            return false;
        };
        commands.iter_mut().for_each(|u| *u *= scale);
        self.limited += 1;
        true
    }

    /// Deliver the net electric power `demand` (W) of the applied torques for `h` seconds.
    pub fn draw(&mut self, demand: f64, h: f64) {
        self.power = self.battery.step(demand, h);
        if (self.power - demand).abs() > 1e-9 * demand.abs().max(1.0) {
            self.overrun += 1;
        }
    }

    /// State of charge, in [0, 1].
    pub fn state_of_charge(&self) -> f64 {
        self.battery.soc
    }

    /// Power delivered over the last integration step, W (negative: charging).
    pub fn power(&self) -> f64 {
        self.power
    }

    /// What the battery limited, for the run's notes (`None`: nothing).
    pub fn note(&self, controller: &str, samples: usize) -> Option<String> {
        (self.limited + self.overrun > 0).then(|| {
            format!(
                "controller `{controller}`: the battery limited the command at {} of {samples} \
                 samples; the machines' torque lag asked for more than it had in {} integration \
                 steps (state of charge at the end {:.4})",
                self.limited, self.overrun, self.battery.soc
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(soc: f64) -> DcLink {
        DcLink::new(&BatterySpec {
            capacity: 1000.0,
            max_power: Some(50.0),
            state_of_charge: soc,
        })
    }

    #[test]
    fn commands_are_scaled_to_the_power_limit_and_the_charge() {
        // Power limit: 80 W asked, 50 W allowed, both torques scaled by 5/8.
        let mut l = link(0.5);
        let mut u = [8.0, 8.0];
        assert!(l.limit(&mut u, 80.0, 1.0));
        assert_eq!(u, [5.0, 5.0]);
        // Charge: 20 J left over a 1 s hold allows 20 W of discharge.
        let mut l = link(0.02);
        let mut u = [4.0];
        assert!(l.limit(&mut u, 40.0, 1.0));
        assert_eq!(u, [2.0]);
        // Full: no charging at all; within the limits nothing changes.
        let mut l = link(1.0);
        let mut u = [-3.0];
        assert!(l.limit(&mut u, -10.0, 1.0));
        assert_eq!(u, [0.0]);
        let mut u = [3.0];
        assert!(!l.limit(&mut u, 10.0, 1.0));
        assert_eq!(u, [3.0]);
    }

    #[test]
    fn drawing_integrates_the_charge_and_counts_overruns() {
        // 40 W for 5 s from 500 J of 1000: 300 J left, soc 0.3.
        let mut l = link(0.5);
        for _ in 0..5 {
            l.draw(40.0, 1.0);
        }
        assert!((l.state_of_charge() - 0.3).abs() < 1e-15);
        assert_eq!(l.power(), 40.0);
        assert!(l.note("c", 5).is_none());
        // 60 W exceeds the 50 W limit: delivered 50 W, counted.
        l.draw(60.0, 1.0);
        assert_eq!(l.power(), 50.0);
        assert!(l.note("c", 6).unwrap().contains("in 1 integration"));
        assert!((electric_power(94.5, 0.945) - 100.0).abs() < 1e-12);
        assert!((electric_power(-100.0, 0.945) + 94.5).abs() < 1e-12);
    }
}
