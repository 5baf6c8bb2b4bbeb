//! Undamped gyroscopic systems M q_tt + G q_t + K q = 0 (M, K symmetric
//! positive definite, G skew): the Coriolis terms of preconed blades.
//!
//! With q = x e^(i omega t) the frequencies are the real omega of
//! (K - omega^2 M + i omega G) x = 0, in pairs +-omega. The first-order form
//! in u = L_K^T x, w = L_M^T (i omega x) (K = L_K L_K^T, M = L_M L_M^T) is
//! i omega [u; w] = N [u; w] with the real skew-symmetric
//!
//! ```text
//! N = [  0                C           ]     C = L_K^T L_M^-T
//!     [ -C^T   -L_M^-1 G L_M^-T       ]
//! ```
//!
//! so -i N is Hermitian with the eigenvalues +-omega: faer's Hermitian
//! eigen-solver, the symmetric path that is accurate here (the general QZ
//! is not, see `mod.rs`). Only M is factored into triangular solves (C^T =
//! L_M^-1 L_K), and M is well conditioned. The eigenvalues' absolute error
//! is rounding times the largest omega, so the first mode's relative error
//! is rounding times omega_max / omega_1: the square root of the spread of
//! the pencil in omega^2. (The inverted form, eigenvalues 1/omega, needs
//! solves with L_K, whose condition is that spread: on a 40-element blade
//! it agreed with this form to 1e-13.)

use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{c64, Mat, Par, Side};

use super::dense::symmetric_inverse_logdet;
use super::matrix::Matrix;
use super::symmetric::{Dense, LinalgError};

/// The natural frequencies omega > 0 (rad/s, ascending, n of them) of the
/// gyroscopic system (K, M, G) of the module docs; `g` is made exactly
/// skew ((G - G^T) / 2). Fails if K or M is not positive definite or the
/// eigen-solver does not converge.
pub fn gyroscopic_frequencies(k: &Dense, m: &Dense, g: &Dense) -> Result<Vec<f64>, LinalgError> {
    let n = k.n();
    if n == 0 {
        return Ok(Vec::new());
    }
    let factor = |a: &Dense| {
        a.to_faer()
            .llt(Side::Lower)
            .map(|f| f.L().to_owned())
            .map_err(|_| LinalgError::NotPositiveDefinite)
    };
    let (lk, lm) = (factor(k)?, factor(m)?);
    // C^T = L_M^-1 L_K.
    let mut ct = lk;
    solve_lower_triangular_in_place(lm.as_ref(), ct.as_mut(), Par::Seq);
    // L_M^-1 G^T L_M^-T = -L_M^-1 G L_M^-T.
    let mut y = Mat::from_fn(n, n, |i, j| 0.5 * (g.get(i, j) - g.get(j, i)));
    solve_lower_triangular_in_place(lm.as_ref(), y.as_mut(), Par::Seq);
    let mut minus_g = y.transpose().to_owned();
    solve_lower_triangular_in_place(lm.as_ref(), minus_g.as_mut(), Par::Seq);
    let skew = |i: usize, j: usize| 0.5 * (minus_g[(i, j)] - minus_g[(j, i)]);
    // -i N, Hermitian: [0, -i C; i C^T, i G_hat].
    let h = Mat::<c64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => c64::new(0.0, 0.0),
        (true, false) => c64::new(0.0, -ct[(j - n, i)]),
        (false, true) => c64::new(0.0, ct[(i - n, j)]),
        (false, false) => c64::new(0.0, -skew(i - n, j - n)),
    });
    let values = h
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| LinalgError::NoConvergence)?;
    let mut omegas: Vec<f64> = values.iter().rev().take(n).copied().collect();
    if omegas.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(LinalgError::NoConvergence);
    }
    omegas.sort_by(f64::total_cmp);
    Ok(omegas)
}

/// One pivot coordinate per rigid motion, the rigid motions' restriction to
/// the pivots well conditioned (Gaussian elimination with complete
/// pivoting on the columns of `rigid`).
pub(crate) fn pivots(rigid: &[Vec<f64>]) -> Vec<usize> {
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

/// Routh elimination of the cyclic coordinates of M q'' + G q' + K q = 0:
/// `rigid` spans K's null space (any number of vectors, none included) and
/// `G_ss` = R^T G R is zero. With q = R s + E y (E the unit columns of
/// every coordinate but one pivot per rigid motion) the momentum
/// M_ss s' + M_sy y' + G_sy y is conserved (zero in a vibration), and
/// eliminating s leaves, with P = M_ss^-1 (K_sy = R^T K E = 0):
///
/// ```text
/// M_r = M_yy - M_sy^T P M_sy
/// G_r = G_yy - M_sy^T P G_sy + G_sy^T P M_sy
/// K_r = K_yy + G_sy^T P G_sy
/// ```
///
/// [K_r, M_r, G_r] on the coordinates that are not pivots. Fails if M_ss
/// is singular.
pub fn routh_reduction(
    k: &[Vec<f64>],
    m: &[Vec<f64>],
    g: &[Vec<f64>],
    rigid: &[Vec<f64>],
) -> Result<[Dense; 3], LinalgError> {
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
    let p = symmetric_inverse_logdet(&Matrix::from_rows(&m_ss, r))
        .ok_or(LinalgError::NotPositiveDefinite)?
        .0;
    // P M_sy and P G_sy.
    let times_p = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..r)
            .map(|s| {
                (0..rest.len())
                    .map(|j| (0..r).map(|t| p[(s, t)] * a[t][j]).sum())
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
    Ok([
        Dense::from_fn(size, |i, j| k[rest[i]][rest[j]] + inner(&g_sy, &p_g, i, j)),
        Dense::from_fn(size, |i, j| m[rest[i]][rest[j]] - inner(&m_sy, &p_m, i, j)),
        Dense::from_fn(size, |i, j| {
            g[rest[i]][rest[j]] - inner(&m_sy, &p_g, i, j) + inner(&g_sy, &p_m, i, j)
        }),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two unit masses on springs k1, k2 coupled by G = [0 -g; g 0]: the
    /// frequencies solve omega^4 - (k1 + k2 + g^2) omega^2 + k1 k2 = 0.
    #[test]
    fn two_coupled_oscillators_meet_the_closed_form() {
        let (k1, k2, gc) = (4.0, 9.0, 1.5);
        let k = Dense::from_fn(2, |i, j| if i == j { [k1, k2][i] } else { 0.0 });
        let m = Dense::from_fn(2, |i, j| if i == j { 1.0 } else { 0.0 });
        let g = Dense::from_fn(2, |i, j| match (i, j) {
            (0, 1) => -gc,
            (1, 0) => gc,
            _ => 0.0,
        });
        let got = gyroscopic_frequencies(&k, &m, &g).unwrap();
        let b = k1 + k2 + gc * gc;
        let disc = (b * b - 4.0 * k1 * k2).sqrt();
        let expect = [((b - disc) / 2.0).sqrt(), ((b + disc) / 2.0).sqrt()];
        for (a, e) in got.iter().zip(expect) {
            assert!((a / e - 1.0).abs() < 1e-14, "{a} against {e}");
        }
    }

    /// Without G the frequencies are those of the symmetric pencil.
    #[test]
    fn zero_coupling_gives_the_pencil_frequencies() {
        let n = 6;
        let k = Dense::from_fn(n, |i, j| match i.abs_diff(j) {
            0 => 2.0 + i as f64,
            1 => -1.0,
            _ => 0.0,
        });
        let m = Dense::from_fn(n, |i, j| match i.abs_diff(j) {
            0 => 4.0,
            1 => 1.0,
            _ => 0.0,
        });
        let g = Dense::zeros(n);
        let got = gyroscopic_frequencies(&k, &m, &g).unwrap();
        let expect = super::super::symmetric::symmetric_definite_eigenvalues(&k, &m).unwrap();
        for (a, e) in got.iter().zip(&expect) {
            assert!(
                (a / e.sqrt() - 1.0).abs() < 1e-13,
                "{a} against {}",
                e.sqrt()
            );
        }
    }

    #[test]
    fn an_indefinite_stiffness_is_reported() {
        let k = Dense::from_fn(2, |i, j| if i == j { [1.0, -1.0][i] } else { 0.0 });
        let m = Dense::from_fn(2, |i, j| f64::from(u8::from(i == j)));
        assert_eq!(
            gyroscopic_frequencies(&k, &m, &Dense::zeros(2)),
            Err(LinalgError::NotPositiveDefinite)
        );
    }
}
