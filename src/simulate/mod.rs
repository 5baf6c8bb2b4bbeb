//! Time-domain simulation of a drive-train model in a scenario.
//!
//! - [`scenario`]: what to simulate ([`Scenario`]), in SI with names resolved;
//! - [`read`]: the scenario TOML file ([`load_scenario`]), diagnostics as for model files;
//! - [`profile`]: half-cosine, table and constant time laws with exact integrals;
//! - [`system`]: the time-varying first-order system (velocities and strains);
//! - [`alpha`]: the generalized-alpha method and its closed-form spectral properties;
//! - [`dense`]: small dense LU for the per-step solves;
//! - [`integrate`]: the step, prescribed speeds, freewheel events located in the step;
//! - [`run`]: checks before the first step ([`prepare`]), the loop and the samples;
//! - [`engines`]: the model's `[[engine]]`s in the time loop (trimmed at the start by
//!   `engine_trim`).
//! - [`controller`], [`controller_gains`]: the `[controller]`, a scheduled LQR on machine
//!   torques, and its gains on the simulate state.
//!
//! ```
//! use rotordrive::simulate::{self, scenario::*, profile::Profile};
//! let model = rotordrive::input::load_str("m.toml", r#"
//!     [reference]
//!     node = "rotor"
//!     speed = 27.0
//!     [[node]]
//!     name = "engine"
//!     inertia = 1.0
//!     [[node]]
//!     name = "rotor"
//!     inertia = 4.0
//!     [[shaft]]
//!     name = "mast"
//!     between = ["engine", "rotor"]
//!     stiffness = 2.0e4
//! "#).unwrap();
//! let mut scenario = Scenario::new(Settings::new(0.5, 1e-3));
//! scenario.torques.push(TorqueSource::constant(0, 100.0));
//! scenario.output.nodes = vec![0, 1];
//! let result = simulate::prepare(&model, &scenario).unwrap().run(&mut |_| {}).unwrap();
//! // Rigid-body acceleration 100 / (1 + 4) = 20 rad/s^2: the mean speed after 0.5 s is 10 rad/s.
//! let (we, wr) = (result.column("engine.speed").unwrap(), result.column("rotor.speed").unwrap());
//! let mean = (1.0 * we[500] + 4.0 * wr[500]) / 5.0;
//! assert!((mean - 10.0).abs() < 1e-9);
//! ```

pub mod alpha;
mod band_modes;
mod banded;
pub mod blades;
mod blades_coupled;
pub mod command_notch;
pub mod controller;
pub mod controller_gains;
pub mod controller_spec;
pub mod dc_link;
pub mod dense;
mod engine_trim;
pub mod engines;
mod error;
pub mod integrate;
pub mod planetary;
pub mod profile;
pub mod read;
mod reduced_blade;
pub mod run;
pub mod scenario;
mod speed_modes;
mod speed_update;
mod step_plan;
pub mod system;

pub use error::SimulateError;
pub use read::{load_scenario, load_scenario_text};
pub use run::{prepare, Prepared, SimResult};
pub use scenario::Scenario;
