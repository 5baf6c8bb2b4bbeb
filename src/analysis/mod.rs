//! Analyses on a validated model.
//!
//! - [`mod@modes`]: parameters, results and errors of modal analysis;
//! - [`tmm`]: Transfer Matrix Method (Riccati form, Wittrick-Williams counting);
//! - [`fem`]: lumped finite elements, the independent cross-check;
//! - [`reduction`]: every element's value at its own and at the reference speed;
//! - [`critical_speeds`]: bending critical speeds of bearing-supported drive shafts;
//! - [`fan`] (with the crate-internal `ritz`): the fast fan plot on reduced parametric models with error bounds.

pub mod campbell;
pub mod condense;
pub mod critical_speeds;
pub mod fan;
pub mod fan_correction;
pub mod fem;
mod fem_gyroscopic;
mod fem_residual;
mod gyroscopic_count;
mod hub_branch;
mod lanczos;
pub mod modes;
pub mod reduction;
pub(crate) mod ritz;
pub mod rotor;
mod rotor_coupled;
mod sturm;
pub mod sweep;
pub mod tmm;
mod torsion_fan;
pub mod tracking;

pub use modes::{
    AnalysisError, BladeMotion, Method, ModalParams, ModalResult, Mode, ModeKind, RotorSymmetry,
    Selection,
};

use crate::model::Model;

/// Natural modes of `model` by the chosen method.
pub fn modes(
    model: &Model,
    method: Method,
    params: &ModalParams,
) -> Result<ModalResult, AnalysisError> {
    modes::check_rotor_speeds(model, 1.0)?;
    let mut result = match method {
        Method::Tmm => tmm::modes(model, params.selection),
        Method::Fem => fem::modes(model, params),
    }?;
    if method == Method::Fem {
        result
            .warnings
            .extend(modes::fem_rotor_warnings(model, 1.0));
    }
    rotor::complete(model, method, params.selection, &mut result)?;
    Ok(result)
}
