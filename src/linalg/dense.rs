//! General dense kernels over faer, in terms of the crate-internal [`Matrix`].
//!
//! Used: partial-pivoting LU (inverse, log-determinant, solve),
//! Bunch-Kaufman `LBL^T` with a unit-triangular inverse and a triangular
//! product (symmetric inverse), Householder QR (least squares), Cholesky, the
//! symmetric eigen-solver, SVD, and the general eigen-solver (eigenvalues,
//! and real right eigenvectors for the CARE's eigenvector path). Matrices are passed to faer as zero-copy views of the
//! row-major storage where faer accepts strided input. faer's general QZ
//! (`generalized_eigen`) is NOT used: it was measured wrong by up to 0.8 % at
//! 200 x 200 and NaN beyond 300 states. faer 0.24 keeps its real Schur form
//! crate-private, so the Riccati solver does not rely on a Schur form at all
//! (see `sign.rs`).

use super::matrix::{gemm_product, Matrix};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::lblt::factor::{
    cholesky_in_place as lblt_in_place, cholesky_in_place_scratch as lblt_scratch, LbltParams,
};
use faer::linalg::matmul::triangular::{matmul as triangular_matmul, BlockStructure};
use faer::linalg::solvers::{Solve, SolveLstsq};
use faer::linalg::triangular_inverse::invert_unit_lower_triangular;
use faer::{c64, Accum, Mat, MatMut, Par, Side, Spec};

fn to_faer(m: &Matrix) -> Mat<f64> {
    m.view().to_owned()
}

fn from_faer(m: &Mat<f64>) -> Matrix {
    let mut out = Matrix::zeros(m.nrows(), m.ncols());
    MatMut::from_row_major_slice_mut(out.as_mut_slice(), m.nrows(), m.ncols()).copy_from(m);
    out
}

/// The transpose of the column-major `m` as a row-major [`Matrix`]: a copy
/// of contiguous columns.
#[cfg(test)]
fn from_faer_t(m: &Mat<f64>) -> Matrix {
    let (r, c) = (m.nrows(), m.ncols());
    let mut data = Vec::with_capacity(r * c);
    for j in 0..c {
        data.extend_from_slice(m.col_as_slice(j));
    }
    Matrix::from_vec(c, r, data)
}

/// The congruence `m^T w m` of a symmetric `w` (n x n, both): `y = w m` by
/// GEMM, then only the lower half of `m^T y` (faer's triangular product,
/// half the flops of a second GEMM), mirrored, so the result is exactly
/// symmetric.
pub(crate) fn congruence(m: &Matrix, w: &Matrix) -> Matrix {
    let n = m.rows();
    let y = gemm_product(w, m, false);
    let mut out = Matrix::zeros(n, n);
    let dst = MatMut::from_row_major_slice_mut(out.as_mut_slice(), n, n);
    triangular_matmul(
        dst,
        BlockStructure::TriangularLower,
        Accum::Replace,
        m.view_t(),
        BlockStructure::Rectangular,
        y.view(),
        BlockStructure::Rectangular,
        1.0,
        Par::Seq,
    );
    let data = out.as_mut_slice();
    for i in 0..n {
        for j in 0..i {
            data[j * n + i] = data[i * n + j];
        }
    }
    out
}

/// Inverse by LU with partial pivoting, and `ln |det|`. `None` if a pivot is
/// zero or anything is not finite.
///
/// The row-major storage of `m` read column-major is `m^T`; its inverse
/// `m^-T`, column-major, read row-major is `m^-1`. So LU runs on `m^T`
/// (same determinant, same stability) and nothing is copied strided.
/// (Used by the Lyapunov sign iteration the refinement is tested against.)
#[cfg(test)]
pub(crate) fn inverse_logdet(m: &Matrix) -> Option<(Matrix, f64)> {
    use faer::linalg::solvers::DenseSolveCore;
    let lu = m.view_t().partial_piv_lu();
    let u = lu.U();
    let mut logdet = 0.0;
    for i in 0..u.nrows() {
        let p = u[(i, i)].abs();
        if p == 0.0 || !p.is_finite() {
            return None;
        }
        logdet += p.ln();
    }
    let inv = from_faer_t(&lu.inverse());
    inv.max_abs().is_finite().then_some((inv, logdet))
}

/// Inverse of a symmetric (indefinite) matrix by the Bunch-Kaufman
/// factorisation `W = P^T L B L^T P` (L unit lower, B block diagonal with
/// 1 x 1 and 2 x 2 blocks), and `ln |det|` from the blocks of B. The upper
/// triangle is read (as the lower triangle of the column-major view, with no
/// strided copy; the matrices of the sign iteration are exactly symmetric);
/// the inverse is exactly symmetric. `None` if a block is singular or
/// anything is not finite.
///
/// `W^-1 = P^T (L^-T B^-1 L^-1) P` is formed as LAPACK `sytri` does: invert
/// L (`n^3/3` flops), scale its rows by `B^-1`, and only the lower half of
/// the symmetric product `L^-T (B^-1 L^-1)` (`n^3/3`): with the factorisation
/// `n^3` flops in all, against `2.3 n^3` for solving with the identity.
pub(crate) fn symmetric_inverse_logdet(m: &Matrix) -> Option<(Matrix, f64)> {
    let n = m.rows();
    // Exactly symmetric, so the row-major storage read column-major (faer's
    // preferred layout, a contiguous copy) is m itself.
    let mut f = m.view_t().to_owned();
    let mut subdiag = Diag::<f64>::zeros(n);
    let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
    let params: Spec<LbltParams, f64> = Default::default();
    let mut mem = MemBuffer::new(lblt_scratch::<usize, f64>(n, Par::Seq, params));
    lblt_in_place(
        f.as_mut(),
        subdiag.as_mut(),
        &mut perm,
        &mut perm_inv,
        Par::Seq,
        MemStack::new(&mut mem),
        params,
    );
    let e = subdiag.column_vector();
    // L is the strict lower triangle of f (unit diagonal implied).
    let mut linv = Mat::<f64>::zeros(n, n);
    invert_unit_lower_triangular(linv.as_mut(), f.as_ref(), Par::Seq);
    for i in 0..n {
        linv[(i, i)] = 1.0;
    }
    // Y = B^-1 L^-1, block by block; ln |det W| = sum of ln |det block|.
    let mut y = linv.clone();
    let mut logdet = 0.0;
    let mut i = 0;
    while i < n {
        if i + 1 < n && e[i] != 0.0 {
            // 2 x 2 block [[a, b], [b, c]]: inverse [[c, -b], [-b, a]] / det.
            let (a, b, c) = (f[(i, i)], e[i], f[(i + 1, i + 1)]);
            let det = a * c - b * b;
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            logdet += det.abs().ln();
            for j in 0..=i + 1 {
                let (r0, r1) = (linv[(i, j)], linv[(i + 1, j)]);
                y[(i, j)] = (c * r0 - b * r1) / det;
                y[(i + 1, j)] = (a * r1 - b * r0) / det;
            }
            i += 2;
        } else {
            let a = f[(i, i)];
            if a == 0.0 || !a.is_finite() {
                return None;
            }
            logdet += a.abs().ln();
            for j in 0..=i {
                y[(i, j)] /= a;
            }
            i += 1;
        }
    }
    let mut z = Mat::<f64>::zeros(n, n);
    triangular_matmul(
        z.as_mut(),
        BlockStructure::TriangularLower,
        Accum::Replace,
        linv.transpose(),
        BlockStructure::UnitTriangularUpper,
        y.as_ref(),
        BlockStructure::Rectangular,
        1.0,
        Par::Seq,
    );
    // (P b)_i = b_perm[i], so W^-1[perm[i], perm[j]] = Z[i, j].
    let mut inv = Matrix::zeros(n, n);
    for j in 0..n {
        for i in j..n {
            let v = z[(i, j)];
            inv[(perm[i], perm[j])] = v;
            inv[(perm[j], perm[i])] = v;
        }
    }
    inv.max_abs().is_finite().then_some((inv, logdet))
}

/// Solve `m x = rhs` by LU with partial pivoting. `None` on a zero pivot or
/// a non-finite result.
pub(crate) fn solve(m: &Matrix, rhs: &Matrix) -> Option<Matrix> {
    let lu = to_faer(m).partial_piv_lu();
    let u = lu.U();
    if (0..u.nrows()).any(|i| u[(i, i)] == 0.0) {
        return None;
    }
    let x = from_faer(&lu.solve(to_faer(rhs)));
    x.max_abs().is_finite().then_some(x)
}

/// Least-squares solution of the overdetermined `m x = rhs` (Householder QR).
pub(crate) fn least_squares(m: &Matrix, rhs: &Matrix) -> Matrix {
    let x = to_faer(m).qr().solve_lstsq(to_faer(rhs));
    from_faer(&x)
}

/// Lower Cholesky factor `L` (`m = L L^T`), or `None` if `m` is not
/// numerically positive definite.
pub(crate) fn cholesky_lower(m: &Matrix) -> Option<Matrix> {
    let llt = to_faer(m).llt(Side::Lower).ok()?;
    let l = llt.L();
    Some(Matrix::from_fn(m.rows(), m.cols(), |i, j| {
        if j <= i {
            l[(i, j)]
        } else {
            0.0
        }
    }))
}

/// Eigenvalues of a symmetric matrix (lower triangle read), ascending.
pub(crate) fn symmetric_eigenvalues(m: &Matrix) -> Option<Vec<f64>> {
    to_faer(m).self_adjoint_eigenvalues(Side::Lower).ok()
}

/// Eigenvalues (ascending) and orthonormal eigenvectors (columns) of a
/// symmetric matrix (lower triangle read). For the small modal bases of the
/// control design (faer's vectors lose digits only beyond a few hundred DOF).
pub(crate) fn symmetric_eigen(m: &Matrix) -> Option<(Vec<f64>, Matrix)> {
    let evd = to_faer(m).self_adjoint_eigen(Side::Lower).ok()?;
    let n = m.rows();
    let values: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    let vectors = Matrix::from_fn(n, n, |i, j| evd.U()[(i, j)]);
    (values.iter().all(|v| v.is_finite()) && vectors.max_abs().is_finite())
        .then_some((values, vectors))
}

/// Singular values, descending.
pub(crate) fn singular_values(m: &Matrix) -> Option<Vec<f64>> {
    to_faer(m).singular_values().ok()
}

/// Smallest singular value of the complex matrix `re + i im`.
pub(crate) fn complex_min_singular_value(re: &Matrix, im: &Matrix) -> Option<f64> {
    let z = Mat::<c64>::from_fn(re.rows(), re.cols(), |i, j| {
        c64::new(re[(i, j)], im[(i, j)])
    });
    z.singular_values().ok()?.last().copied()
}

/// Eigenvalues `(re, im)` and right eigenvectors (one per eigenvalue, as
/// `(re, im)` components) of a general real square matrix.
pub(crate) fn eigen(m: &Matrix) -> Option<EigenPairs> {
    let (values, v) = real_eigen(m)?;
    let n = m.rows();
    let mut vectors = Vec::with_capacity(n);
    let mut k = 0;
    while k < n {
        if values[k].1 == 0.0 {
            vectors.push((0..n).map(|i| (v[(i, k)], 0.0)).collect());
            k += 1;
        } else {
            // The pair k, k + 1: V[:, k] +- i V[:, k + 1].
            let column = |sign: f64| -> Vec<(f64, f64)> {
                (0..n).map(|i| (v[(i, k)], sign * v[(i, k + 1)])).collect()
            };
            vectors.push(column(1.0));
            vectors.push(column(-1.0));
            k += 2;
        }
    }
    Some((values, vectors))
}

/// faer's real Schur iteration without its blocked path: the blocked
/// multishift QR with aggressive early deflation ran for more than 10 minutes
/// on a 766 x 766 closed-loop state matrix (a coupled-blade UH-60A at 85 %
/// speed) where the unblocked double-shift QR took 0.6 s. The unblocked
/// iteration stops with an error after its iteration limit, so a hard matrix
/// fails instead of hanging; it is about 2x slower at that size.
fn unblocked() -> Spec<faer::linalg::evd::EvdParams, f64> {
    let mut params: Spec<faer::linalg::evd::EvdParams, f64> = Default::default();
    params.schur.blocking_threshold = usize::MAX;
    params
}

/// Eigenvalues of a general real square matrix, and its real right
/// eigenvectors when `vectors` is given (`evd_real`, unblocked).
fn real_evd(m: &Matrix, vectors: Option<&mut Mat<f64>>) -> Option<Vec<(f64, f64)>> {
    use faer::linalg::evd::{evd_real, evd_scratch, ComputeEigenvectors};
    let n = m.rows();
    let params = unblocked();
    let right = if vectors.is_some() {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut s_re = Diag::<f64>::zeros(n);
    let mut s_im = Diag::<f64>::zeros(n);
    let mut mem = MemBuffer::new(evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        right,
        Par::Seq,
        params,
    ));
    evd_real(
        m.view(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        vectors.map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut mem),
        params,
    )
    .ok()?;
    let (re, im) = (s_re.column_vector(), s_im.column_vector());
    let values: Vec<(f64, f64)> = (0..n).map(|i| (re[i], im[i])).collect();
    values
        .iter()
        .all(|(r, i)| r.is_finite() && i.is_finite())
        .then_some(values)
}

/// Real eigendecomposition of a general real square matrix, LAPACK
/// `geev`-style: eigenvalues `(re, im)` with each complex pair stored
/// consecutively (positive imaginary part first) and the real matrix `V`
/// whose columns are the real eigenvectors, and for a pair `k, k + 1` the
/// real and imaginary parts of the eigenvector of eigenvalue `k`. `None` if
/// the iteration fails or anything is not finite.
pub(crate) fn real_eigen(m: &Matrix) -> Option<(Vec<(f64, f64)>, Matrix)> {
    let n = m.rows();
    let mut u = Mat::<f64>::zeros(n, n);
    let values = real_evd(m, Some(&mut u))?;
    let vectors = from_faer(&u);
    vectors.max_abs().is_finite().then_some((values, vectors))
}

/// Eigenvalues and eigenvectors of [`eigen`].
pub(crate) type EigenPairs = (Vec<(f64, f64)>, Vec<Vec<(f64, f64)>>);

/// Eigenvalues `(re, im)` of a general real square matrix.
pub(crate) fn eigenvalues(m: &Matrix) -> Option<Vec<(f64, f64)>> {
    real_evd(m, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_inverse_matches_hand_inverses_with_both_pivot_sizes() {
        // [[0, 1], [1, 0]] forces a 2 x 2 pivot: it is its own inverse, |det| 1.
        let swap = Matrix::from_rows(&[vec![0.0, 1.0], vec![1.0, 0.0]], 2);
        let (inv, ld) = symmetric_inverse_logdet(&swap).unwrap();
        assert_eq!(inv, swap);
        assert!(ld.abs() < 1e-15);
        // [[2, 1, 0], [1, 0, 3], [0, 3, -1]]: det = 2 (0 - 9) - 1 (-1) = -17,
        // inverse = adj / det with the cofactors below (exact rationals).
        let m = Matrix::from_rows(
            &[
                vec![2.0, 1.0, 0.0],
                vec![1.0, 0.0, 3.0],
                vec![0.0, 3.0, -1.0],
            ],
            3,
        );
        let adj = [[-9.0, 1.0, 3.0], [1.0, -2.0, -6.0], [3.0, -6.0, -1.0]];
        let (inv, ld) = symmetric_inverse_logdet(&m).unwrap();
        assert!((ld - 17f64.ln()).abs() < 1e-14);
        for i in 0..3 {
            for j in 0..3 {
                // Backward-stable factorisation of an O(1) matrix: a few ulps of 0.5.
                assert!((inv[(i, j)] - adj[i][j] / -17.0).abs() < 4e-15, "{i}{j}");
                assert_eq!(inv[(i, j)], inv[(j, i)], "exactly symmetric");
            }
        }
        assert!(symmetric_inverse_logdet(&Matrix::zeros(2, 2)).is_none());
    }

    #[test]
    fn symmetric_inverse_agrees_with_lu_on_a_40_state_indefinite_matrix() {
        // Zero diagonal forces 2 x 2 pivots and row exchanges. Second method:
        // the LU inverse; both are backward stable, so they agree and
        // X W = I to ~ n eps cond(W) (a factor 100 of slack on that bound).
        let n = 40;
        let w = Matrix::from_fn(n, n, |i, j| {
            if i == j {
                0.0
            } else {
                ((i + j) as f64).sin() + ((i * j) as f64).cos()
            }
        });
        let sv = singular_values(&w).unwrap();
        let bound = 100.0 * n as f64 * f64::EPSILON * sv[0] / sv[n - 1];
        let (x, ld) = symmetric_inverse_logdet(&w).unwrap();
        let (x_lu, ld_lu) = inverse_logdet(&w).unwrap();
        assert!(
            (ld - ld_lu).abs() < 1e-10 * ld_lu.abs().max(1.0),
            "{ld} vs {ld_lu}"
        );
        assert!(
            x.sub(&x_lu).norm_fro() <= bound * x_lu.norm_fro(),
            "vs LU, bound {bound:e}"
        );
        let off = x.mul(&w).sub(&Matrix::identity(n)).norm_fro();
        assert!(off <= bound, "||X W - I|| = {off:e}, bound {bound:e}");
        assert_eq!(x, x.t(), "exactly symmetric");
    }

    #[test]
    fn views_give_the_same_products_and_inverse_as_the_plain_loops() {
        // 3 x 2 times 2 x 4 (and its transpose product) against the
        // definition, and the transposed-view LU inverse against [[4, 1], [2, 3]]^-1.
        let a = Matrix::from_fn(3, 2, |i, j| (1 + i + 3 * j) as f64);
        let b = Matrix::from_fn(2, 4, |i, j| (i as f64) - 0.5 * j as f64);
        let c = gemm_product(&a, &b, false);
        let ct = gemm_product(&a, &Matrix::from_fn(3, 4, |i, j| (i * j) as f64), true);
        for i in 0..3 {
            for j in 0..4 {
                let want: f64 = (0..2).map(|k| a[(i, k)] * b[(k, j)]).sum();
                assert_eq!(c[(i, j)], want);
            }
        }
        for i in 0..2 {
            for j in 0..4 {
                let want: f64 = (0..3).map(|k| a[(k, i)] * (k * j) as f64).sum();
                assert_eq!(ct[(i, j)], want);
            }
        }
        let m = Matrix::from_rows(&[vec![4.0, 1.0], vec![2.0, 3.0]], 2);
        let (inv, _) = inverse_logdet(&m).unwrap();
        let want = [[0.3, -0.1], [-0.2, 0.4]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((inv[(i, j)] - want[i][j]).abs() < 1e-15, "{i}{j}");
            }
        }
    }

    #[test]
    fn congruence_is_the_exactly_symmetric_triple_product() {
        // Second method: the two plain products. Same sums in a different
        // order: a few ulps of the O(n^2) entries (1e-13 relative).
        let n = 7;
        let m = Matrix::from_fn(n, n, |i, j| {
            ((i * n + j) as f64 * 0.37).sin() + (i == j) as u8 as f64
        });
        let w = Matrix::from_fn(n, n, |i, j| ((i + j) as f64).cos() + (i * j) as f64 * 0.1);
        let want = m.t().mul(&w).mul(&m);
        let got = congruence(&m, &w);
        assert_eq!(got, got.t(), "exactly symmetric");
        assert!(got.sub(&want).max_abs() <= 1e-13 * want.max_abs());
        // 2 x 2 by hand: m = [[1, 2], [0, 1]], w = [[1, 0], [0, -1]]:
        // m^T w m = [[1, 2], [2, 3]].
        let m = Matrix::from_rows(&[vec![1.0, 2.0], vec![0.0, 1.0]], 2);
        let w = Matrix::from_rows(&[vec![1.0, 0.0], vec![0.0, -1.0]], 2);
        let want = Matrix::from_rows(&[vec![1.0, 2.0], vec![2.0, 3.0]], 2);
        assert_eq!(congruence(&m, &w), want);
    }

    #[test]
    fn wrapper_round_trips_small_hand_cases() {
        // [[4, 1], [2, 3]]: det 10, eigenvalues 2 and 5, inverse [[0.3, -0.1], [-0.2, 0.4]].
        let a = Matrix::from_rows(&[vec![4.0, 1.0], vec![2.0, 3.0]], 2);
        let (inv, ld) = inverse_logdet(&a).unwrap();
        assert!((ld - 10.0_f64.ln()).abs() < 1e-14);
        assert!((inv[(0, 0)] - 0.3).abs() < 1e-15 && (inv[(1, 0)] + 0.2).abs() < 1e-15);
        let mut ev = eigenvalues(&a).unwrap();
        ev.sort_by(|x, y| x.0.total_cmp(&y.0));
        assert!((ev[0].0 - 2.0).abs() < 1e-14 && (ev[1].0 - 5.0).abs() < 1e-14);
        let x = solve(&a, &Matrix::from_rows(&[vec![5.0], vec![5.0]], 1)).unwrap();
        assert!((x[(0, 0)] - 1.0).abs() < 1e-15 && (x[(1, 0)] - 1.0).abs() < 1e-15);
        let spd = Matrix::from_rows(&[vec![4.0, 2.0], vec![2.0, 3.0]], 2);
        let l = cholesky_lower(&spd).unwrap();
        assert!((l.mul(&l.t()).sub(&spd)).max_abs() < 1e-15);
        assert!(cholesky_lower(&Matrix::from_rows(&[vec![1.0, 2.0], vec![2.0, 1.0]], 2)).is_none());
        let sev = symmetric_eigenvalues(&Matrix::from_rows(&[vec![1.0, 2.0], vec![2.0, 1.0]], 2))
            .unwrap();
        assert!((sev[0] + 1.0).abs() < 1e-15 && (sev[1] - 3.0).abs() < 1e-15);
        // [1, i; 0, 0] has singular values sqrt(2) and 0.
        let re = Matrix::from_rows(&[vec![1.0, 0.0], vec![0.0, 0.0]], 2);
        let im = Matrix::from_rows(&[vec![0.0, 1.0], vec![0.0, 0.0]], 2);
        assert!(complex_min_singular_value(&re, &im).unwrap() < 1e-15);
        let ls = least_squares(
            &Matrix::from_rows(&[vec![1.0], vec![1.0]], 1),
            &Matrix::from_rows(&[vec![1.0], vec![3.0]], 1),
        );
        assert!((ls[(0, 0)] - 2.0).abs() < 1e-15);
    }
}
