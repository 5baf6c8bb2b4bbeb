//! The blade stiffness `K_el + Omega^2 K_cf` follows the rotor speed at every step; the
//! iteration matrix is factorized at one speed and the step's solve is corrected to the
//! step's speed exactly by the Sherman-Morrison-Woodbury identity on the blade block:
//!
//! ```text
//! (H_f + E D E^T) x = b,   D = blockdiag(sigma_b K_cf,b),  sigma_b = scale (Omega_b^2 - Omega_f,b^2)
//! x = x0 - Z (I + D W)^-1 D E^T x0,   x0 = H_f^-1 b,  Z = H_f^-1 E,  W = E^T Z
//! ```
//!
//! E selects the m blade coordinates (m = 5 per rotor). Z and C = K_cf W are computed
//! once per factorization (m solves); a step then costs one m x m solve and two
//! m-column products instead of the up to seven full defect-correction solves of the
//! previous scheme, and is exact to rounding for any speed change (the refactorization
//! threshold [`super::integrate::SPEED_REFACTOR`], 10 % of Omega^2, keeps `I + D W`
//! within about 0.1 % of the identity on the shipped rotors, so the small solve is well
//! conditioned). With one rotor the small solve
//! runs in the eigenbasis of C instead ([`super::speed_modes`]) when H_f allows it.

use super::blades::ONE_ROTOR;
use super::dense::ColumnLu;
#[cfg(test)]
use super::dense::Lu;
#[cfg(test)]
use super::dense::Matrix;
use super::speed_modes::SpeedModes;
use super::system::BladeCoords;

/// `Z = H_f^-1 E` and `C = K_cf E^T Z` for one factorization, and scratch space.
#[derive(Clone, Debug)]
pub struct SpeedUpdate {
    /// Generalized coordinate of each stacked blade coordinate.
    coords: Vec<usize>,
    /// (offset of the first stacked coordinate, number of coordinates) of each block.
    blocks: Vec<(usize, usize)>,
    /// Each block's K_cf, row-major, one after the other.
    centrifugal: Vec<f64>,
    /// Order of the factorized system (coordinates plus constraints).
    order: usize,
    /// Z by rows (order x m): the correction `x -= Z y` then runs row by row, each row
    /// a dot product of length m.
    z: Vec<f64>,
    /// C = blockdiag(K_cf) W, row-major m x m.
    c: Vec<f64>,
    /// I + D W for the current step, row-major.
    s: Vec<f64>,
    /// Right-hand side and solution of the small system.
    r: Vec<f64>,
    /// The solution at the stacked coordinates, E^T x0.
    gathered: Vec<f64>,
    /// The correction in the eigenbasis of C (one rotor, symmetric H_f), built at the
    /// first step that needs a correction: a factorization per step (a gear-ratio
    /// schedule) never does, since each is made at its step's speeds.
    basis: Basis,
}

/// How the small solve runs.
#[derive(Clone, Debug)]
enum Basis {
    /// One rotor: the eigenbasis is tried when first needed.
    Untried,
    /// In the eigenbasis of C.
    Eigen(SpeedModes),
    /// By elimination of `I + D W` (several rotors, or no usable eigenbasis).
    Elimination,
}

impl SpeedUpdate {
    /// Precompute for the factors `lu` (order `order`) of the blade blocks `blades`.
    pub fn new(lu: &ColumnLu, order: usize, blades: &[BladeCoords]) -> Self {
        let mut coords = Vec::new();
        let mut blocks = Vec::new();
        let mut centrifugal = Vec::new();
        for coords_b in blades {
            blocks.push((coords.len(), coords_b.q.len()));
            coords.extend(&coords_b.q);
            centrifugal.extend(coords_b.reduced.centrifugal.iter().flatten());
        }
        let m = coords.len();
        let mut z = vec![0.0; m * order];
        for (col, &q) in z.chunks_exact_mut(order).zip(&coords) {
            col[q] = 1.0;
            lu.solve(col);
        }
        // W[k][j] = Z[coords[k]][j]; C[i][j] = sum_k K_cf[i][k] W[k][j] within a block.
        let mut c = vec![0.0; m * m];
        for (block, &(first, _)) in blades.iter().zip(&blocks) {
            let block_coords = &coords[first..first + block.q.len()];
            for (li, cf_row) in block.reduced.centrifugal.iter().enumerate() {
                for j in 0..m {
                    c[(first + li) * m + j] = cf_row
                        .iter()
                        .zip(block_coords)
                        .map(|(cv, &q)| cv * z[j * order + q])
                        .sum();
                }
            }
        }
        let z: Vec<f64> = (0..order * m).map(|e| z[(e % m) * order + e / m]).collect();
        let basis = if blocks.len() == 1 {
            Basis::Untried
        } else {
            Basis::Elimination
        };
        SpeedUpdate {
            coords,
            blocks,
            centrifugal,
            order,
            z,
            c,
            s: vec![0.0; m * m],
            r: vec![0.0; m],
            gathered: vec![0.0; m],
            basis,
        }
    }

    /// Turn `x = H_f^-1 b` into the solution for the stiffness changed by
    /// `scale (Omega_b^2 - Omega_f,b^2) K_cf,b` on each block b (`sigma[b]`).
    pub fn apply(&mut self, sigma: &[f64], x: &mut [f64]) {
        let m = self.coords.len();
        if m == 0 || sigma.iter().all(|&s| s == 0.0) {
            return;
        }
        if let Basis::Untried = self.basis {
            self.basis = self.eigenbasis();
        }
        if let Basis::Eigen(modes) = &mut self.basis {
            for (e, &q) in self.gathered.iter_mut().zip(&self.coords) {
                *e = x[q];
            }
            modes.apply(sigma[0], &self.gathered, &mut x[..self.order]);
            return;
        }
        // With the size known at compile time the loops unroll: for one rotor the general
        // loops spent several times the arithmetic on their own set-up.
        if m == ONE_ROTOR {
            self.apply_fixed::<ONE_ROTOR>(sigma, x);
        } else {
            self.apply_sized(m, sigma, x);
        }
    }

    /// The eigenbasis of one rotor's C, or the elimination if it is not usable.
    fn eigenbasis(&self) -> Basis {
        let m = self.coords.len();
        // W[k][j] = Z[coords[k]][j], Z by rows.
        let w: Vec<f64> = (0..m * m)
            .map(|e| self.z[self.coords[e / m] * m + e % m])
            .collect();
        SpeedModes::new(&self.z, self.order, m, &w, &self.centrifugal)
            .map_or(Basis::Elimination, Basis::Eigen)
    }

    /// [`Self::apply_sized`] compiled for m = M.
    #[inline(never)]
    fn apply_fixed<const M: usize>(&mut self, sigma: &[f64], x: &mut [f64]) {
        self.apply_sized(M, sigma, x);
    }

    /// The correction with m stacked coordinates (inlined, so that a constant m
    /// specializes it).
    #[inline(always)]
    fn apply_sized(&mut self, m: usize, sigma: &[f64], x: &mut [f64]) {
        let (s, r, c) = (&mut self.s[..m * m], &mut self.r[..m], &self.c[..m * m]);
        let gathered = &mut self.gathered[..m];
        for (e, &q) in gathered.iter_mut().zip(&self.coords) {
            *e = x[q];
        }
        let mut rest = self.centrifugal.as_slice();
        for (&(first, mb), &sb) in self.blocks.iter().zip(sigma) {
            let (block_cf, tail) = rest.split_at(mb * mb);
            rest = tail;
            // The block's rows of I + D W and of D E^T x0.
            let rows = first * m..(first + mb) * m;
            for (sv, cv) in s[rows.clone()].iter_mut().zip(&c[rows]) {
                *sv = sb * cv;
            }
            let x_block = &gathered[first..first + mb];
            for (ri, cf_row) in r[first..first + mb]
                .iter_mut()
                .zip(block_cf.chunks_exact(mb))
            {
                let acc: f64 = cf_row.iter().zip(x_block).map(|(cv, xv)| cv * xv).sum();
                *ri = sb * acc;
            }
        }
        for i in 0..m {
            s[i * m + i] += 1.0;
        }
        eliminate(s, m, r);
        for (xi, z_row) in x[..self.order].iter_mut().zip(self.z.chunks_exact(m)) {
            for (zv, y) in z_row.iter().zip(&*r) {
                *xi -= zv * y;
            }
        }
    }
}

/// Solve the row-major m x m system `a y = r` in place (Gaussian elimination with
/// partial pivoting; `a` is overwritten). For `I + D W` near the identity. Inlined, so
/// that a constant m specializes it.
// Index loops on purpose: the iterator forms of the row loop measured 13 % slower
// (callgrind, BENCHMARKS.md third round), the loops unroll less.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn eliminate(a: &mut [f64], m: usize, r: &mut [f64]) {
    let (a, r) = (&mut a[..m * m], &mut r[..m]);
    for k in 0..m {
        // The largest magnitude so far kept in a register (the first of equal ones wins).
        let (mut p, mut largest) = (k, a[k * m + k].abs());
        for i in k + 1..m {
            let size = a[i * m + k].abs();
            if size > largest {
                (p, largest) = (i, size);
            }
        }
        if p != k {
            for j in 0..m {
                a.swap(k * m + j, p * m + j);
            }
            r.swap(k, p);
        }
        // Pivot and its right-hand side read once (the rows below do not change them).
        let (d, r_k) = (a[k * m + k], r[k]);
        for i in k + 1..m {
            // Row i and the pivot row as separate slices: the writes to one cannot change
            // the other, so the pivot row is not read again after each write.
            let (upper, lower) = a.split_at_mut(i * m);
            let (pivot_row, row) = (&upper[k * m..(k + 1) * m], &mut lower[..m]);
            let f = row[k] / d;
            if f != 0.0 {
                for j in k + 1..m {
                    row[j] -= f * pivot_row[j];
                }
                r[i] -= f * r_k;
            }
        }
    }
    for i in (0..m).rev() {
        let mut s = -0.0;
        for j in i + 1..m {
            s += a[i * m + j] * r[j];
        }
        r[i] = (r[i] - s) / a[i * m + i];
    }
}

/// `a + sigma_b E K_cf,b E^T` as a new matrix (the refactorized reference for tests).
#[cfg(test)]
fn updated(a: &Matrix, blades: &[BladeCoords], sigma: &[f64]) -> Matrix {
    let mut out = a.clone();
    for (b, &s) in blades.iter().zip(sigma) {
        for (i, &qi) in b.q.iter().enumerate() {
            for (j, &qj) in b.q.iter().enumerate() {
                out.add(qi, qj, s * b.reduced.centrifugal[i][j]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::dense::tests::uniform_sequence;
    use super::*;
    use crate::simulate::blades::ReducedBlade;

    fn block(q: Vec<usize>, cf: Vec<Vec<f64>>) -> BladeCoords {
        let m = q.len();
        BladeCoords {
            reduced: ReducedBlade {
                rotor: 0,
                hub: 0,
                mass: vec![vec![0.0; m]; m],
                elastic: vec![vec![0.0; m]; m],
                centrifugal: cf,
                damping: vec![vec![0.0; m]; m],
                coupling: vec![0.0; m],
                rigid_inertia: 0.0,
                tip: vec![0.0; m],
                length: 1.0,
                load: vec![0.0; m],
                reference_speed: 1.0,
                basis_hz: vec![],
                shapes: vec![],
            },
            rows: (0..m).collect(),
            q,
        }
    }

    /// A symmetric m x m matrix: `scale` times uniform entries plus `diagonal` on the diagonal.
    fn symmetric(
        m: usize,
        scale: f64,
        diagonal: f64,
        rnd: &mut dyn FnMut() -> f64,
    ) -> Vec<Vec<f64>> {
        let mut s = vec![vec![0.0; m]; m];
        for (i, j) in (0..m).flat_map(|i| (0..=i).map(move |j| (i, j))) {
            let v = scale * rnd() + if i == j { diagonal } else { 0.0 };
            s[i][j] = v;
            s[j][i] = v;
        }
        s
    }

    /// The 9 x 9 saddle matrix of the tests: a diagonally dominant block (symmetric or
    /// not) and a constraint row and column with zero diagonal.
    fn saddle(symmetric_block: bool, rnd: &mut dyn FnMut() -> f64) -> Matrix {
        let n = 9;
        let block = if symmetric_block {
            symmetric(n - 1, 1.0, 4.0, rnd)
        } else {
            (0..n - 1)
                .map(|i| {
                    (0..n - 1)
                        .map(|j| rnd() + if i == j { 4.0 } else { 0.0 })
                        .collect()
                })
                .collect()
        };
        let mut a = Matrix::zeros(n);
        for (i, row) in block.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                a.add(i, j, v);
            }
        }
        a.add(n - 1, 0, 1.0);
        a.add(0, n - 1, 1.0);
        a
    }

    /// The corrected solve of `a x = b` against the LU of the updated matrix itself
    /// (second method). Both are backward-stable solves of a well-conditioned 9 x 9
    /// system: agreement to a few hundred eps of the solution's size.
    fn assert_matches_refactorization(
        update: &mut SpeedUpdate,
        a: &Matrix,
        blades: &[BladeCoords],
        sigma: &[f64],
        b: &[f64],
    ) {
        let lu = Lu::new(a).unwrap().by_columns();
        let mut x = b.to_vec();
        lu.solve(&mut x);
        update.apply(sigma, &mut x);
        let mut reference = b.to_vec();
        Lu::new(&updated(a, blades, sigma))
            .unwrap()
            .solve(&mut reference);
        let size = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (u, v) in x.iter().zip(&reference) {
            assert!(
                (u - v).abs() <= 1e-13 * size,
                "sigma {sigma:?}: {x:?} vs {reference:?}"
            );
        }
    }

    #[test]
    fn one_rotor_on_a_symmetric_matrix_uses_the_eigenbasis_and_matches_a_refactorization() {
        // One rotor's five coordinates with a symmetric positive definite K_cf on the
        // symmetric saddle matrix: the eigenbasis path must be chosen and agree with
        // the refactorization. On a nonsymmetric copy the elimination must be kept.
        let mut rnd = uniform_sequence(5);
        let mut a = saddle(true, &mut rnd);
        let cf = symmetric(ONE_ROTOR, 0.3, 2.0, &mut rnd);
        let blades = vec![block(vec![1, 2, 4, 6, 7], cf)];
        let n = a.n();
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let lu = Lu::new(&a).unwrap().by_columns();
        for sigma in [1e-3, -4e-3, 0.2] {
            let mut update = SpeedUpdate::new(&lu, n, &blades);
            assert_matches_refactorization(&mut update, &a, &blades, &[sigma], &b);
            assert!(
                matches!(update.basis, Basis::Eigen(_)),
                "eigenbasis not used"
            );
        }
        a.add(3, 5, 0.5);
        let lu = Lu::new(&a).unwrap().by_columns();
        let mut update = SpeedUpdate::new(&lu, n, &blades);
        assert_matches_refactorization(&mut update, &a, &blades, &[1e-3], &b);
        assert!(matches!(update.basis, Basis::Elimination));
    }

    #[test]
    fn matches_a_refactorized_matrix_for_small_and_large_speed_changes() {
        // The nonsymmetric saddle matrix, two blade blocks with symmetric K_cf: 3 + 2
        // coordinates (the small solve compiled for one rotor's size) and 3 + 3 (the
        // general one).
        let mut rnd = uniform_sequence(7);
        let a = saddle(false, &mut rnd);
        let mut sym = |m: usize| symmetric(m, 1.0, 2.0, &mut rnd);
        let one_rotor = vec![block(vec![2, 4, 5], sym(3)), block(vec![6, 7], sym(2))];
        let general = vec![block(vec![1, 2, 4], sym(3)), block(vec![5, 6, 7], sym(3))];
        assert_eq!(ONE_ROTOR, 5);
        let n = a.n();
        let lu = Lu::new(&a).unwrap().by_columns();
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let cases = [[1e-3, -2e-3], [0.3, 0.5], [0.0, 1e-9]];
        for (blades, sigma) in [&one_rotor, &general]
            .into_iter()
            .flat_map(|blades| cases.iter().map(move |s| (blades, s)))
        {
            let mut update = SpeedUpdate::new(&lu, n, blades);
            assert_matches_refactorization(&mut update, &a, blades, sigma, &b);
        }
    }
}
