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
use crate::linalg::gyroscopic::gyroscopic_frequencies;
use crate::linalg::symmetric::{Dense, LinalgError};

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
    let [k, m, g] = routh(k, m, g, rigid);
    let omegas = gyroscopic_frequencies(&k, &m, &g).map_err(|e| match e {
        LinalgError::NotPositiveDefinite => AnalysisError::GyroscopicNotDefinite { dofs },
        LinalgError::NoConvergence => AnalysisError::EigenSolver { dofs },
    })?;
    let mut values = vec![0.0; rigid.len()];
    values.extend(omegas.iter().map(|w| w * w));
    Ok(values)
}

/// One pivot coordinate per rigid motion, the rigid motions' restriction to
/// the pivots well conditioned (Gaussian elimination with complete
/// pivoting on the columns of `rigid`).
fn pivots(rigid: &[Vec<f64>]) -> Vec<usize> {
    let mut columns: Vec<Vec<f64>> = rigid.to_vec();
    let mut chosen = Vec::new();
    for j in 0..columns.len() {
        let (p, _) = columns[j..].iter().flat_map(|c| c.iter().enumerate()).fold(
            (0, 0.0),
            |best, (i, v)| {
                if v.abs() > best.1 && !chosen.contains(&i) {
                    (i, v.abs())
                } else {
                    best
                }
            },
        );
        let column = (j..columns.len())
            .max_by(|&a, &b| columns[a][p].abs().total_cmp(&columns[b][p].abs()))
            .unwrap_or(j);
        columns.swap(j, column);
        let pivot = columns[j].clone();
        for c in columns[j + 1..].iter_mut() {
            let f = c[p] / pivot[p];
            c.iter_mut().zip(&pivot).for_each(|(x, y)| *x -= f * y);
        }
        chosen.push(p);
    }
    chosen
}

/// The Routh reduction of the module docs: [K_r, M_r, G_r] on the
/// coordinates that are not pivots of the rigid motions `rigid`.
fn routh(k: &[Vec<f64>], m: &[Vec<f64>], g: &[Vec<f64>], rigid: &[Vec<f64>]) -> [Dense; 3] {
    let n = k.len();
    let pivot = pivots(rigid);
    let rest: Vec<usize> = (0..n).filter(|i| !pivot.contains(i)).collect();
    let r = rigid.len();
    // R^T A restricted to the columns `rest`.
    let left = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
        rigid
            .iter()
            .map(|x| {
                rest.iter()
                    .map(|&j| (0..n).map(|i| x[i] * a[i][j]).sum())
                    .collect()
            })
            .collect()
    };
    let (m_sy, g_sy) = (left(m), left(g));
    let m_ss: Vec<Vec<f64>> = rigid
        .iter()
        .map(|a| {
            rigid
                .iter()
                .map(|b| {
                    (0..n)
                        .map(|i| a[i] * (0..n).map(|j| m[i][j] * b[j]).sum::<f64>())
                        .sum()
                })
                .collect()
        })
        .collect();
    let p = inverse(&m_ss);
    // P M_sy and P G_sy.
    let times_p = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..r)
            .map(|s| {
                (0..rest.len())
                    .map(|j| (0..r).map(|t| p[s][t] * a[t][j]).sum())
                    .collect()
            })
            .collect()
    };
    let (p_m, p_g) = (times_p(&m_sy), times_p(&g_sy));
    // sum_s A[s][i] B[s][j].
    let inner = |a: &[Vec<f64>], b: &[Vec<f64>], i: usize, j: usize| -> f64 {
        (0..r).map(|s| a[s][i] * b[s][j]).sum()
    };
    let size = rest.len();
    [
        Dense::from_fn(size, |i, j| k[rest[i]][rest[j]] + inner(&g_sy, &p_g, i, j)),
        Dense::from_fn(size, |i, j| m[rest[i]][rest[j]] - inner(&m_sy, &p_m, i, j)),
        Dense::from_fn(size, |i, j| {
            g[rest[i]][rest[j]] - inner(&m_sy, &p_g, i, j) + inner(&g_sy, &p_m, i, j)
        }),
    ]
}

/// The inverse of a small symmetric positive definite matrix (the rigid
/// motions' inertia) by Gauss-Jordan elimination.
fn inverse(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let r = a.len();
    let mut work: Vec<Vec<f64>> = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut w = row.clone();
            w.extend((0..r).map(|j| if i == j { 1.0 } else { 0.0 }));
            w
        })
        .collect();
    for c in 0..r {
        let pivot = work[c][c];
        work[c].iter_mut().for_each(|v| *v /= pivot);
        let row = work[c].clone();
        for (i, w) in work.iter_mut().enumerate() {
            if i != c {
                let f = w[c];
                w.iter_mut().zip(&row).for_each(|(x, y)| *x -= f * y);
            }
        }
    }
    work.into_iter().map(|w| w[r..].to_vec()).collect()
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
