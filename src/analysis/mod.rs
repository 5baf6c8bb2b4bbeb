//! Analyses on a validated model.
//!
//! - [`modes`]: parameters, results and errors of modal analysis;
//! - [`tmm`]: Transfer Matrix Method (Riccati form, Wittrick-Williams counting);
//! - [`fem`]: lumped finite elements, the independent cross-check;
//! - [`reduction`]: every element's value at its own and at the reference speed.

pub mod fem;
mod lanczos;
pub(crate) mod linalg;
pub mod modes;
pub mod reduction;
pub mod tmm;

pub use modes::{AnalysisError, Method, ModalParams, ModalResult, Mode, Selection};

use crate::model::Model;

/// Natural modes of `model` by the chosen method.
pub fn modes(
    model: &Model,
    method: Method,
    params: &ModalParams,
) -> Result<ModalResult, AnalysisError> {
    match method {
        Method::Tmm => tmm::modes(model, params.selection),
        Method::Fem => fem::modes(model, params),
    }
}
