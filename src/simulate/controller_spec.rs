//! The `[controller]` block of a scenario as read: the design weights, the schedule
//! and the machines' limits, validated and in SI. The controller built from it runs in
//! [`super::controller`]; the scenario holds this plain description.

use crate::control::drive_train::DesignSpec;
use crate::model::{NodeId, Origin};

use super::command_notch::DEFAULT_NOTCH_QUALITY;
use super::dc_link::BatterySpec;

/// The `[controller]` block, validated and in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSpec {
    /// Name, the prefix of its output columns.
    pub name: String,
    /// Nodes where a machine torque acts (one machine each).
    pub inputs: Vec<NodeId>,
    /// One torque shared equally by all machines.
    pub equal_torques: bool,
    /// Targeted elastic mode (1 = lowest) of the design.
    pub target_mode: usize,
    /// Weight on twice the targeted mode's energy.
    pub target_weight: f64,
    /// Weight on twice every other kept mode's energy.
    pub other_weight: f64,
    /// Weight on the rigid spin (free drive trains only).
    pub speed_weight: f64,
    /// R = input_weight I.
    pub input_weight: f64,
    /// Modes above this multiple of the target frequency are left out of the design.
    pub max_frequency_ratio: f64,
    /// Scheduled rotor speeds, ratios of the reference speed, ascending.
    pub speeds: Vec<f64>,
    /// Controller period, s (`None`: the output step).
    pub sample: Option<f64>,
    /// Torque limit of each machine, N m (`None`: none).
    pub max_torque: Option<f64>,
    /// Power limit of each machine, W (`None`: none).
    pub max_power: Option<f64>,
    /// First-order time constant of the machine torque, s (0: immediate).
    pub time_constant: f64,
    /// Electric efficiency of each machine, 0 < eta <= 1.
    pub efficiency: f64,
    /// Switch-on time, s: no torque before it.
    pub start: f64,
    /// Rotor orders (per revolution of the reference node) notched out of the command.
    pub notch_orders: Vec<f64>,
    /// Quality factor of each notch (centre over -3 dB width).
    pub notch_quality: f64,
    /// False: the machines stay at zero torque (open loop), columns still written.
    pub enabled: bool,
    /// A battery on the machines' DC link (`None`: an ideal link).
    pub battery: Option<BatterySpec>,
    /// Where `[controller]` was written.
    pub origin: Origin,
}

impl ControllerSpec {
    /// The controller period, s: `sample`, or the scenario's output step `step`.
    pub fn period(&self, step: f64) -> f64 {
        self.sample.unwrap_or(step)
    }

    /// The LQR weights and structure of this block, tracking the speeds of `tracked`
    /// (none on a clamped design model: a pure regulator).
    pub fn design_spec(&self, tracked: Vec<NodeId>) -> DesignSpec {
        DesignSpec {
            target_mode: self.target_mode,
            target_weight: self.target_weight,
            other_weight: self.other_weight,
            speed_weight: self.speed_weight,
            input_weight: self.input_weight,
            equal_inputs: self.equal_torques,
            tracked,
            max_frequency_ratio: self.max_frequency_ratio,
        }
    }

    /// The defaults of `rotordrive control-design` on these input nodes.
    pub fn new(inputs: Vec<NodeId>) -> Self {
        ControllerSpec {
            name: "controller".into(),
            inputs,
            equal_torques: true,
            target_mode: 1,
            target_weight: 1.0,
            other_weight: 1e-3,
            speed_weight: 1e-2,
            input_weight: 1e-2,
            max_frequency_ratio: 10.0,
            speeds: vec![1.0],
            sample: None,
            max_torque: None,
            max_power: None,
            time_constant: 0.0,
            efficiency: 1.0,
            start: 0.0,
            notch_orders: Vec::new(),
            notch_quality: DEFAULT_NOTCH_QUALITY,
            enabled: true,
            battery: None,
            origin: Origin::default(),
        }
    }
}
