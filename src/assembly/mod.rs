//! Assembly: from the validated model to the systems the solvers read.
//!
//! Two views of the same model, built independently so that the TMM and the
//! FEM cross-check each other:
//! - [`reduced`]: the tree referred to the reference speed (ideal gears merge
//!   nodes), ordered for leaf-to-root elimination, read by the TMM;
//! - [`constrained`]: physical angles, incidence matrix, ideal gears as
//!   constraints removed by a null-space basis, read by the FEM;
//! - [`kinematic`] with [`elimination`]: the general constraint set of
//!   models with planetary gear sets (loops), its null space and speeds.

pub mod constrained;
pub mod elimination;
pub mod kinematic;
pub mod linear;
pub mod reduced;
