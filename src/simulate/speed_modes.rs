//! The one-rotor speed correction of [`super::speed_update`] in the eigenbasis of
//! `C = K_cf W`.
//!
//! With one elastic rotor `D = sigma K_cf` carries a single scalar sigma, so the
//! correction `y = (I + sigma C)^-1 sigma K_cf g` (g = E^T x0) is a function of C
//! alone. When the iteration matrix H_f is symmetric (a drive train without
//! gyroscopic or nonsymmetric control terms), `W = E^T H_f^-1 E` is symmetric, and
//! positive definite in practice (the mass-dominated matrix restricted to the blade
//! coordinates). With `W = R R^T` (Cholesky) and `R^T K_cf R = Q Lambda Q^T`:
//!
//! ```text
//! C = R^-T Q Lambda Q^T R^T
//! y = V diag(sigma / (1 + sigma lambda_i)) U g,   V = R^-T Q,   U = Q^T R^T K_cf
//! x -= Z y = (Z V) t,   t = diag(sigma / (1 + sigma lambda_i)) U g
//! ```
//!
//! A step then costs m^2 + order m products and m divisions, instead of building
//! `I + D W`, eliminating it with pivoting and the order m products (about a fifth
//! of an elastic-rotor step, BENCHMARKS.md). The basis is built only when it
//! reproduces C to `RECONSTRUCTION` of its size; otherwise the caller keeps the
//! elimination (a nonsymmetric H_f, or K_cf and W too ill-conditioned).

use super::blades::ONE_ROTOR;
use crate::linalg::dense::{cholesky_lower, symmetric_eigen};
use crate::linalg::matrix::Matrix;

/// Largest entry of `V Lambda V^-1 - C`, relative to the largest of C, for which
/// the eigenbasis is used: a few hundred eps of a well-conditioned m x m basis.
const RECONSTRUCTION: f64 = 1e-12;

/// `Z V`, `U` and `Lambda` of one factorization.
#[derive(Clone, Debug)]
pub(super) struct SpeedModes {
    /// Eigenvalues lambda_i of C.
    lambda: Vec<f64>,
    /// U = Q^T R^T K_cf, row-major m x m.
    u: Vec<f64>,
    /// Z V by rows (order x m).
    zv: Vec<f64>,
    /// Scratch: t.
    t: Vec<f64>,
}

impl SpeedModes {
    /// The eigenbasis for `z_rows` (Z by rows, `order` x m), `w` = E^T Z and `kcf`
    /// (both row-major m x m), or `None` if it does not reproduce `C = K_cf W`.
    pub(super) fn new(
        z_rows: &[f64],
        order: usize,
        m: usize,
        w: &[f64],
        kcf: &[f64],
    ) -> Option<Self> {
        let w = Matrix::from_vec(m, m, w.to_vec());
        let kcf = Matrix::from_vec(m, m, kcf.to_vec());
        let scale = |a: &Matrix| a.max_abs();
        if asymmetry(&w) > RECONSTRUCTION * scale(&w)
            || asymmetry(&kcf) > RECONSTRUCTION * scale(&kcf)
        {
            return None;
        }
        let r = cholesky_lower(&w)?;
        let (lambda, q) = symmetric_eigen(&r.t().mul(&kcf).mul(&r))?;
        // V = R^-T Q and V^-1 = Q^T R^T.
        let v = upper_solve(&r, &q);
        let v_inv = q.t().mul(&r.t());
        let c = kcf.mul(&w);
        let lambda_v_inv = Matrix::from_fn(m, m, |i, j| lambda[i] * v_inv[(i, j)]);
        let error = v.mul(&lambda_v_inv).axpby(1.0, &c, -1.0).max_abs();
        if !error.is_finite() || error > RECONSTRUCTION * scale(&c) {
            return None;
        }
        let u = v_inv.mul(&kcf);
        let z = Matrix::from_vec(order, m, z_rows.to_vec());
        let zv = z.mul(&v);
        Some(SpeedModes {
            lambda,
            u: u.as_slice().to_vec(),
            zv: zv.as_slice().to_vec(),
            t: vec![0.0; m],
        })
    }

    /// `x -= Z y` for the speed change `sigma` and `gathered` = E^T x0.
    pub(super) fn apply(&mut self, sigma: f64, gathered: &[f64], x: &mut [f64]) {
        match self.lambda.len() {
            ONE_ROTOR => self.apply_fixed::<ONE_ROTOR>(sigma, gathered, x),
            m => self.apply_sized(m, sigma, gathered, x),
        }
    }

    /// [`Self::apply_sized`] compiled for m = M.
    #[inline(never)]
    fn apply_fixed<const M: usize>(&mut self, sigma: f64, gathered: &[f64], x: &mut [f64]) {
        self.apply_sized(M, sigma, gathered, x);
    }

    /// The correction with m coordinates (inlined, so that a constant m specializes it).
    #[inline(always)]
    fn apply_sized(&mut self, m: usize, sigma: f64, gathered: &[f64], x: &mut [f64]) {
        let (t, u, g) = (&mut self.t[..m], &self.u[..m * m], &gathered[..m]);
        for ((ti, u_row), &l) in t.iter_mut().zip(u.chunks_exact(m)).zip(&self.lambda) {
            let ug: f64 = u_row.iter().zip(g).map(|(a, b)| a * b).sum();
            *ti = sigma / (1.0 + sigma * l) * ug;
        }
        for (xi, zv_row) in x.iter_mut().zip(self.zv.chunks_exact(m)) {
            let zt: f64 = zv_row.iter().zip(&*t).map(|(a, b)| a * b).sum();
            *xi -= zt;
        }
    }
}

/// `R^-T b` for the lower triangular `r` (back substitution; the diagonal of a
/// Cholesky factor is positive).
fn upper_solve(r: &Matrix, b: &Matrix) -> Matrix {
    let (m, cols) = (r.rows(), b.cols());
    let mut x = b.clone();
    for j in 0..cols {
        for i in (0..m).rev() {
            let known: f64 = (i + 1..m).map(|k| r[(k, i)] * x[(k, j)]).sum();
            x[(i, j)] = (x[(i, j)] - known) / r[(i, i)];
        }
    }
    x
}

/// Largest |a_ij - a_ji|.
fn asymmetry(a: &Matrix) -> f64 {
    let n = a.rows();
    (0..n)
        .flat_map(|i| (0..i).map(move |j| (i, j)))
        .fold(0.0, |worst, (i, j)| {
            worst.max((a[(i, j)] - a[(j, i)]).abs())
        })
}
