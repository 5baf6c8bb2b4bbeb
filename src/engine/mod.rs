//! Turboshaft engine (issue 7): a two-spool aero-thermal transient model of a
//! gas generator and a free power turbine, its fuel control, and the hooks
//! a drive-train simulator needs to drive it through a freewheel.
//!
//! Workflow:
//!
//! 1. [`load_engine_file`] reads an engine data file (TOML, docs/engine.md)
//!    and its CSV maps into [`EngineData`];
//! 2. [`Engine::new`] sizes the maps to the published design point;
//! 3. [`steady::operating_point`] matches the engine at a fuel flow,
//!    [`steady::operating_line`] sweeps it;
//! 4. [`transient::simulate`] runs the engine on its own, governed, against a
//!    rotor-like load; [`linear::linearize`] gives (A, B, C, D) around a point.
//!
//! For coupling, [`Engine::evaluate`] is the whole interface: it takes the
//! engine's four states, the fuel command and the power-turbine speed (owned
//! by the caller: the drive-train integrator while the freewheel is engaged)
//! and returns the state rates and the net power-turbine torque.

mod axis;
pub mod control;
pub mod data;
pub mod error;
pub mod gas;
pub mod integrate;
mod interturbine;
pub mod linear;
pub mod maps;
pub mod model;
pub mod steady;
pub mod transient;

pub use data::{load_engine_file, EngineData};
pub use error::EngineError;
pub use model::{DesignPoint, Engine, EngineInput, EngineState, Evaluation, Stations};

/// The engines of a drive-train model (`[[engine]]` blocks), read and sized,
/// with the node each one drives.
pub fn mounted(
    model: &crate::model::Model,
) -> Result<Vec<(crate::model::EngineMount, Engine)>, EngineError> {
    model
        .engines
        .iter()
        .map(|m| Ok((m.clone(), Engine::new(load_engine_file(&m.file)?)?)))
        .collect()
}
