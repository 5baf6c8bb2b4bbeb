//! Small dense kernels of the coupled elimination: N x N products and
//! inverse (N = 4 for lag-flap nodes, 5 with torsion), and the symmetric eigen decomposition (cyclic Jacobi) that
//! gives the inertia, ln |det| and inverse of each symmetric pivot.
//!
//! Jacobi rather than an LDL^T: a 4x4 pivot of the node elimination is
//! indefinite above the first frequency, and an LDL^T without pivoting can
//! meet a zero leading minor although the pivot is regular. Jacobi's
//! eigenvalues carry an absolute error of a few ulps of ||P||, so the sign
//! count is exact except within rounding of a pivot eigenvalue crossing 0
//! (then the frequency sits on a root of a partial span, the same
//! measure-zero case as in the scalar elimination).

/// An N x N matrix, row-major.
pub type M<const N: usize> = [[f64; N]; N];

/// A 4x4 matrix, row-major.
pub type M4 = M<4>;

/// Product a b.
pub fn mul<const N: usize>(a: &M<N>, b: &M<N>) -> M<N> {
    let mut c = [[0.0; N]; N];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (k, bk) in b.iter().enumerate() {
            for (cij, bkj) in ci.iter_mut().zip(bk) {
                *cij += ai[k] * bkj;
            }
        }
    }
    c
}

/// Product a v.
pub fn mul_vec<const N: usize>(a: &M<N>, v: &[f64; N]) -> [f64; N] {
    a.map(|row| row.iter().zip(v).map(|(x, y)| x * y).sum())
}

/// Transpose.
pub fn transpose<const N: usize>(a: &M<N>) -> M<N> {
    let mut t = [[0.0; N]; N];
    for (i, row) in a.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            t[j][i] = *v;
        }
    }
    t
}

/// a - b.
pub fn sub<const N: usize>(a: &M<N>, b: &M<N>) -> M<N> {
    let mut c = *a;
    for (ci, bi) in c.iter_mut().zip(b) {
        for (x, y) in ci.iter_mut().zip(bi) {
            *x -= y;
        }
    }
    c
}

/// (a + a^T) / 2: removes the rounding asymmetry of a matrix that is
/// symmetric in exact arithmetic.
pub fn symmetric_part<const N: usize>(a: &M<N>) -> M<N> {
    let mut s = *a;
    for i in 0..N {
        for j in 0..i {
            let m = 0.5 * (a[i][j] + a[j][i]);
            s[i][j] = m;
            s[j][i] = m;
        }
    }
    s
}

/// Inverse by Gauss-Jordan elimination with partial pivoting (callers
/// guarantee a regular matrix: a segment's B block, which is regular
/// because no segment has a clamped-clamped frequency below the mesh limit).
pub fn inverse<const N: usize>(a: &M<N>) -> M<N> {
    let mut m = *a;
    let mut inv = [[0.0; N]; N];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for k in 0..N {
        let p = (k..N)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        m.swap(k, p);
        inv.swap(k, p);
        let pivot = m[k][k];
        for c in 0..N {
            m[k][c] /= pivot;
            inv[k][c] /= pivot;
        }
        for i in 0..N {
            if i != k {
                let f = m[i][k];
                if f != 0.0 {
                    for c in 0..N {
                        m[i][c] -= f * m[k][c];
                        inv[i][c] -= f * inv[k][c];
                    }
                }
            }
        }
    }
    inv
}

/// A symmetric matrix as Q diag(values) Q^T (columns of Q: eigenvectors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetricEigen<const N: usize> {
    /// Eigenvalues (unordered).
    pub values: [f64; N],
    /// Orthogonal Q, row-major.
    pub vectors: [[f64; N]; N],
}

impl<const N: usize> SymmetricEigen<N> {
    /// Cyclic Jacobi rotations (Golub and Van Loan, Matrix Computations,
    /// 4th ed., alg. 8.5.3) until the off-diagonal part is below rounding of
    /// the norm. An exactly zero eigenvalue (the frequency on an eigenvalue
    /// of a partial span) is moved by one ulp of the norm so that the
    /// inverse stays finite.
    pub fn new(a: &[[f64; N]; N]) -> Self {
        let mut a = *a;
        let mut q = [[0.0; N]; N];
        for (i, row) in q.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let norm: f64 = a.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        for _ in 0..30 {
            let off: f64 = (0..N)
                .flat_map(|i| (0..N).filter(move |&j| j != i).map(move |j| (i, j)))
                .map(|(i, j)| a[i][j] * a[i][j])
                .sum::<f64>()
                .sqrt();
            if off <= 1e-17 * norm {
                break;
            }
            for p in 0..N {
                for r in p + 1..N {
                    if a[p][r] == 0.0 {
                        continue;
                    }
                    let tau = (a[r][r] - a[p][p]) / (2.0 * a[p][r]);
                    let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                    let c = 1.0 / (1.0 + t * t).sqrt();
                    let s = t * c;
                    // A <- J^T A J with J the rotation in the (p, r) plane.
                    for row in a.iter_mut() {
                        let (akp, akr) = (row[p], row[r]);
                        row[p] = c * akp - s * akr;
                        row[r] = s * akp + c * akr;
                    }
                    let (ap, ar) = (a[p], a[r]);
                    a[p] = std::array::from_fn(|k| c * ap[k] - s * ar[k]);
                    a[r] = std::array::from_fn(|k| s * ap[k] + c * ar[k]);
                    for row in q.iter_mut() {
                        let (qp, qr) = (row[p], row[r]);
                        row[p] = c * qp - s * qr;
                        row[r] = s * qp + c * qr;
                    }
                }
            }
        }
        let tiny = f64::EPSILON * norm.max(f64::MIN_POSITIVE);
        let values = std::array::from_fn(|i| if a[i][i] == 0.0 { tiny } else { a[i][i] });
        SymmetricEigen { values, vectors: q }
    }

    /// Number of negative eigenvalues (the inertia of Sylvester's law).
    pub fn negative(&self) -> usize {
        self.values.iter().filter(|v| **v < 0.0).count()
    }

    /// ln |det|.
    pub fn log_abs_det(&self) -> f64 {
        self.values.iter().map(|v| v.abs().ln()).sum()
    }

    /// The inverse Q diag(1/values) Q^T.
    pub fn inverse(&self) -> [[f64; N]; N] {
        let q = &self.vectors;
        std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..N).map(|k| q[i][k] * q[j][k] / self.values[k]).sum())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against closed forms: a symmetric 4x4 built as Q diag(d) Q^T from a
    /// known orthogonal Q (a product of two plane rotations) must return d
    /// (1e-14 relative to the norm: a few rotations' rounding), its
    /// inverse must multiply back to the identity, and `inverse` of a
    /// general matrix too.
    #[test]
    fn eigen_and_inverse_reproduce_known_matrices() {
        let (c1, s1) = (0.8, 0.6);
        let (c2, s2) = (0.28, 0.96);
        let r1 = [
            [c1, -s1, 0.0, 0.0],
            [s1, c1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let r2 = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, c2, 0.0, -s2],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, s2, 0.0, c2],
        ];
        let q = mul(&r1, &r2);
        let d = [3.0, -2.0, 0.5, -7.0];
        let mut qd = q;
        for row in qd.iter_mut() {
            for (v, dj) in row.iter_mut().zip(d) {
                *v *= dj;
            }
        }
        let a = mul(&qd, &transpose(&q));
        let e = SymmetricEigen::new(&a);
        let mut got = e.values;
        got.sort_by(f64::total_cmp);
        let mut want = d;
        want.sort_by(f64::total_cmp);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-14 * 7.0, "{got:?}");
        }
        assert_eq!(e.negative(), 2);
        assert!((e.log_abs_det() - (3.0f64 * 2.0 * 0.5 * 7.0).ln()).abs() < 1e-13);
        let general = [
            [0.0, 2.0, 1.0, 0.5],
            [1.0, 0.0, 3.0, 0.0],
            [4.0, 1.0, 0.0, 2.0],
            [0.0, 1.0, 1.0, 1.0],
        ];
        for (m, inv) in [(a, e.inverse()), (general, inverse(&general))] {
            let p = mul(&m, &inv);
            for (i, row) in p.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((v - want).abs() < 1e-14, "{p:?}");
                }
            }
        }
    }
}
