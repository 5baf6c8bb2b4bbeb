//! FEM modes of a model with a preconed rotor: the blades' Coriolis terms
//! (`coupled::precone`) make the equations M q_tt + G q_t + K q = 0 with
//! the skew G coupling lag and the hub with flap.
//!
//! # Frequencies
//! The frequencies are the real omega of (K - omega^2 M + i omega G) x = 0.
//! In the real form below, the number of them under omega is the number of
//! negative pivots of K - omega^2 M + omega S once the drive train's rigid
//! motions are split off (their momentum is conserved: Routh), so they are
//! found by Sturm counts, bisection and Brent refinement on the sparse
//! matrix (`gyroscopic_count`). (Until 2026-12-25 they came from a dense
//! Hermitian eigenproblem of the Routh-reduced first-order form,
//! `linalg::gyroscopic`, which the library's `coupled::precone` functions
//! still use: the model-file tests compare the two.)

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

use crate::assembly::constrained::ConstrainedSystem;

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
