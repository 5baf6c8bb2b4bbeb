//! FEM modes of a model with a preconed rotor: the blades' Coriolis terms
//! (`coupled::precone`) make the equations M q_tt + G q_t + K q = 0 with
//! the skew G coupling lag and the hub with flap.
//!
//! # Frequencies
//! The frequencies are the real omega of (K - omega^2 M + i omega G) x = 0
//! (`linalg::gyroscopic`), which needs K positive definite. The drive
//! train's rigid-body motions R (K R = 0) are cyclic coordinates: with
//! q = R s + E y (E the unit columns of every coordinate but one pivot per
//! rigid motion) the momentum M_ss s_t + M_sy y_t + G_sy y = 0 is conserved
//! (zero in a vibration; `G_ss` = R^T G R = 0, the rigid motions move no
//! blade), and eliminating s (Routh) leaves, with P = M_ss^-1,
//!
//! ```text
//! M_r = M_yy - M_sy^T P M_sy
//! G_r = G_yy - M_sy^T P G_sy + G_sy^T P M_sy
//! K_r = K_yy + G_sy^T P G_sy
//! ```
//!
//! (K_sy = R^T K E = 0), a gyroscopic system with K_r positive definite:
//! the last term is the stiffening of collective flap by the rotor speed
//! change it causes. Coordinates without inertia are condensed out of K
//! first (they carry neither mass nor Coriolis terms).
//!
//! # Mode shapes
//! G couples only in-plane coordinates (lag, hub, drive train) with flap
//! ones, and K and M couple none of them (a preconed blade has no pitch or
//! offset coupling, see `elements::rotor`). With the flap coordinates
//! written w = i u, the dynamic stiffness T^H (K - omega^2 M + i omega G) T,
//! T = diag(1 in-plane, i flap), is the real symmetric
//! K - omega^2 M + omega S with `S[a][f]` = -`G[a][f]` for an in-plane a and
//! a flap f (and S symmetric). A mode is its null vector, reported real:
//! the in-plane motion is v cos(omega t), the flap motion
//! w = -u sin(omega t), a quarter period ahead of it for u > 0
//! (docs/conventions.md). Its frequency from the vector is the positive
//! root of x^T (K - omega^2 M + omega S) x = 0, the gyroscopic Rayleigh
//! quotient.

use super::modes::AnalysisError;
use crate::assembly::constrained::ConstrainedSystem;
use crate::linalg::gyroscopic::{gyroscopic_frequencies, routh_reduction};
use crate::linalg::symmetric::LinalgError;

/// The real-form Coriolis matrix S of the module docs as triplets on the
/// generalized coordinates of `system`.
pub(super) fn real_coriolis(system: &ConstrainedSystem) -> Vec<(usize, usize, f64)> {
    let flap = system.flap_coordinates();
    system
        .gyroscopic_triplets()
        .into_iter()
        .map(|(i, j, g)| (i, j, real_form(flap[i], flap[j], g)))
        .filter(|t| t.2 != 0.0)
        .collect()
}

/// K + omega S as triplets: the real-form dynamic stiffness at `omega`
/// (rad/s) less its mass term, from the stiffness triplets `k` and the
/// [`real_coriolis`] triplets `s`.
pub(super) fn with_coriolis(
    k: &[(usize, usize, f64)],
    s: &[(usize, usize, f64)],
    omega: f64,
) -> Vec<(usize, usize, f64)> {
    k.iter()
        .copied()
        .chain(s.iter().map(|&(i, j, v)| (i, j, omega * v)))
        .collect()
}

/// The entry of S for the entry `g` of G between a coordinate that is flap
/// (`flap_i`) or in-plane and one that is flap (`flap_j`) or in-plane
/// (module docs); same-kind entries are zero in a preconed blade.
pub(super) fn real_form(flap_i: bool, flap_j: bool, g: f64) -> f64 {
    match (flap_i, flap_j) {
        (false, true) => -g,
        (true, false) => g,
        _ => 0.0,
    }
}

/// The squared natural frequencies (rad/s)^2, ascending, the rigid-body
/// motions first (as zeros), of the gyroscopic system (K, M, G) whose
/// rigid-body motions are `rigid` (K's null space; any number, possibly
/// none), on coordinates that all carry inertia; `dofs` names the model's
/// size in errors.
pub(super) fn frequencies_squared(
    [k, m, g]: [&[Vec<f64>]; 3],
    rigid: &[Vec<f64>],
    dofs: usize,
) -> Result<Vec<f64>, AnalysisError> {
    let [k, m, g] =
        routh_reduction(k, m, g, rigid).map_err(|_| AnalysisError::MassNotPositive { dofs })?;
    let omegas = gyroscopic_frequencies(&k, &m, &g).map_err(|e| match e {
        LinalgError::NotPositiveDefinite => AnalysisError::GyroscopicNotDefinite { dofs },
        LinalgError::NoConvergence => AnalysisError::EigenSolver { dofs },
    })?;
    let mut values = vec![0.0; rigid.len()];
    values.extend(omegas.iter().map(|w| w * w));
    Ok(values)
}

/// The natural frequency (rad/s) of the real-form mode `q`: the positive
/// root of k - omega^2 m + omega s = 0 with k = q^T K q (`strain2`),
/// m = q^T M q (`kinetic2`) and s = q^T S q over the triplets `coriolis`.
pub(super) fn frequency_of(
    strain2: f64,
    kinetic2: f64,
    coriolis: &[(usize, usize, f64)],
    q: &[f64],
) -> Option<f64> {
    let s: f64 = coriolis.iter().map(|&(i, j, v)| q[i] * v * q[j]).sum();
    let omega = (s + (s * s + 4.0 * kinetic2 * strain2.max(0.0)).sqrt()) / (2.0 * kinetic2);
    (omega.is_finite() && kinetic2 > 0.0).then_some(omega)
}
