//! The matrices of one factorization laid out for the step loop: incidence rows with
//! two fixed slots (no filtering of unused terms), the list of rows that carry a spring,
//! mass and damping (dense by columns up to order 16, else by their nonzero entries),
//! and each blade block's stiffness as flat arrays. Built once per factorization ([`super::integrate`]); a step then reads only
//! contiguous data. Every sum runs over the same terms in the same order as on the
//! matrices themselves, less or plus terms that are exactly zero, so the step's numbers
//! do not depend on the layout.

use super::blades::ONE_ROTOR;
use super::dense::Matrix;
use super::system::{BladeCoords, Matrices, Row};

/// `y += alpha A x` for a square matrix, laid out for its order.
///
/// A drive train with one elastic rotor has about ten coordinates: there the
/// products run dense by columns with the order known at compile time, so that each
/// column updates all rows at once (vectorized) and the sum of each row still runs
/// over j in order. The row-by-row product over the nonzero entries spent about 14
/// instructions per entry on indices and loop set-up (BENCHMARKS.md). Larger systems
/// keep the nonzero entries.
#[derive(Clone, Debug)]
pub enum MatrixProduct {
    /// Order n <= [`DENSE_UP_TO`], column-major n x n.
    Columns { n: usize, columns: Vec<f64> },
    /// Row i's entries are `start[i]..start[i + 1]`, each (column, value).
    Rows {
        start: Vec<usize>,
        entries: Vec<(usize, f64)>,
    },
}

/// Largest order multiplied dense by columns.
pub const DENSE_UP_TO: usize = 16;

/// Orders for which [`MatrixProduct::mul_add`] runs a kernel compiled for the order.
macro_rules! fixed_orders {
    ($n:expr, $columns:expr, $alpha:expr, $x:expr, $y:expr, $($order:literal)*) => {
        match $n {
            $($order => columns_fixed::<$order>($columns, $alpha, $x, $y),)*
            n => columns_sized(n, $columns, $alpha, $x, $y, &mut vec![0.0; n]),
        }
    };
}

impl MatrixProduct {
    /// The layout of `a` for its order.
    pub fn of(a: &Matrix) -> Self {
        let n = a.n();
        if n <= DENSE_UP_TO {
            let columns = (0..n * n).map(|e| a.get(e % n, e / n)).collect();
            return MatrixProduct::Columns { n, columns };
        }
        let mut start = Vec::with_capacity(n + 1);
        let mut entries = Vec::new();
        start.push(0);
        for i in 0..n {
            entries.extend((0..n).map(|j| (j, a.get(i, j))).filter(|e| e.1 != 0.0));
            start.push(entries.len());
        }
        MatrixProduct::Rows { start, entries }
    }

    /// `y += alpha * A x` (as [`Matrix::mul_add`]).
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        match self {
            MatrixProduct::Columns { n, columns } => {
                fixed_orders!(*n, columns, alpha, x, y, 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
            }
            MatrixProduct::Rows { start, entries } => {
                for (yi, range) in y.iter_mut().zip(start.windows(2)) {
                    let row = &entries[range[0]..range[1]];
                    *yi += alpha * row.iter().map(|&(j, a)| a * x[j]).sum::<f64>();
                }
            }
        }
    }
}

/// [`columns_sized`] compiled for n = N.
#[inline(never)]
fn columns_fixed<const N: usize>(columns: &[f64], alpha: f64, x: &[f64], y: &mut [f64]) {
    columns_sized(N, columns, alpha, x, y, &mut [0.0; N]);
}

/// `y += alpha * A x` by columns into the row sums `acc` (inlined, so that a constant
/// n specializes it). Each row's sum adds its terms for j = 0, 1, ... as the row
/// product does.
#[inline(always)]
fn columns_sized(n: usize, columns: &[f64], alpha: f64, x: &[f64], y: &mut [f64], acc: &mut [f64]) {
    let acc = &mut acc[..n];
    for (col, &xj) in columns[..n * n].chunks_exact(n).zip(&x[..n]) {
        for (s, &a) in acc.iter_mut().zip(col) {
            *s += a * xj;
        }
    }
    for (yi, s) in y[..n].iter_mut().zip(&*acc) {
        *yi += alpha * s;
    }
}

/// One blade block's coordinates and stiffness `K_el + Omega^2 K_cf` as flat row-major
/// m x m arrays.
#[derive(Clone, Debug)]
pub struct BladeStiffness {
    /// Generalized coordinate of each Ritz velocity.
    pub q: Vec<usize>,
    /// Row of each Ritz displacement.
    pub rows: Vec<usize>,
    /// K_el, row-major.
    pub elastic: Vec<f64>,
    /// K_cf, row-major.
    pub centrifugal: Vec<f64>,
}

impl BladeStiffness {
    /// The block `b` of the system.
    pub fn of(b: &BladeCoords) -> Self {
        let flat = |m: &[Vec<f64>]| m.iter().flatten().copied().collect();
        BladeStiffness {
            q: b.q.clone(),
            rows: b.rows.clone(),
            elastic: flat(&b.reduced.elastic),
            centrifugal: flat(&b.reduced.centrifugal),
        }
    }

    /// Subtract `K(omega) y` from `rhs` at the block's coordinates (`y` per Ritz
    /// coordinate, as [`super::blades::ReducedBlade::stiffness`] entry by entry).
    pub fn subtract_force(&self, omega: f64, y: &[f64], rhs: &mut [f64]) {
        // With the size known at compile time the row products unroll (as in
        // [`super::speed_update`]).
        match self.q.len() {
            ONE_ROTOR => self.subtract_fixed::<ONE_ROTOR>(omega, y, rhs),
            m => self.subtract_sized(m, omega, y, rhs),
        }
    }

    /// [`Self::subtract_sized`] compiled for m = M.
    #[inline(never)]
    fn subtract_fixed<const M: usize>(&self, omega: f64, y: &[f64], rhs: &mut [f64]) {
        self.subtract_sized(M, omega, y, rhs);
    }

    /// The force of an m x m block (inlined, so that a constant m specializes it).
    #[inline(always)]
    fn subtract_sized(&self, m: usize, omega: f64, y: &[f64], rhs: &mut [f64]) {
        let (elastic, centrifugal) = (&self.elastic[..m * m], &self.centrifugal[..m * m]);
        let rows = elastic.chunks_exact(m).zip(centrifugal.chunks_exact(m));
        let omega2 = omega * omega;
        for (&qi, (el, cf)) in self.q[..m].iter().zip(rows) {
            let f: f64 = el
                .iter()
                .zip(cf)
                .zip(&y[..m])
                .map(|((e, c), yj)| (e + omega2 * c) * yj)
                .sum();
            rhs[qi] -= f;
        }
    }
}

/// The step's view of one factorization's matrices.
#[derive(Clone, Debug)]
pub struct StepPlan {
    /// Each incidence row in generalized coordinates; an unused slot is `(0, 0.0)`.
    pub rows: Vec<[(usize, f64); 2]>,
    /// Active rows with a spring: (row, stiffness).
    pub springs: Vec<(usize, f64)>,
    /// Mass T^T M T.
    pub mass: MatrixProduct,
    /// Damping B^T C B + G.
    pub damping: MatrixProduct,
    /// Blade blocks.
    pub blades: Vec<BladeStiffness>,
}

impl StepPlan {
    /// The plan of `mats`, with the system's `rows`, their activity and its `blades`.
    pub fn new(mats: &Matrices, rows: &[Row], active: &[bool], blades: &[BladeCoords]) -> Self {
        let slots = mats
            .rows_q
            .iter()
            .map(|terms| terms.map(|t| if t.0 == usize::MAX { (0, 0.0) } else { t }))
            .collect();
        let springs = rows
            .iter()
            .enumerate()
            .filter(|&(k, r)| active[k] && r.stiffness != 0.0)
            .map(|(k, r)| (k, r.stiffness))
            .collect();
        StepPlan {
            rows: slots,
            springs,
            mass: MatrixProduct::of(&mats.mass),
            damping: MatrixProduct::of(&mats.damping),
            blades: blades.iter().map(BladeStiffness::of).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::dense::tests::uniform_sequence;
    use super::*;

    #[test]
    fn both_layouts_equal_the_dense_product() {
        // Orders on both sides of DENSE_UP_TO, matrices with about half their entries
        // zero: every layout adds the same nonzero terms of a row in the same order
        // (plus exact zeros), so all must agree with Matrix::mul_add exactly.
        let mut rnd = uniform_sequence(3);
        for n in [1, 7, DENSE_UP_TO, DENSE_UP_TO + 5] {
            let mut a = Matrix::zeros(n);
            for i in 0..n {
                for j in 0..n {
                    let v = rnd();
                    if v > 0.0 {
                        a.add(i, j, v);
                    }
                }
            }
            let x: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let (mut dense, mut laid_out) = (vec![0.5; n], vec![0.5; n]);
            a.mul_add(-0.7, &x, &mut dense);
            let product = MatrixProduct::of(&a);
            assert_eq!(
                matches!(product, MatrixProduct::Columns { .. }),
                n <= DENSE_UP_TO,
                "layout of order {n}"
            );
            product.mul_add(-0.7, &x, &mut laid_out);
            assert_eq!(dense, laid_out, "order {n}");
        }
        // The column kernel for an order without a compiled kernel.
        let n = 3;
        let columns: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
        let x: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let (mut general, mut fixed) = (vec![0.5; n], vec![0.5; n]);
        columns_sized(n, &columns, 1.3, &x, &mut general, &mut vec![0.0; n]);
        columns_fixed::<3>(&columns, 1.3, &x, &mut fixed);
        assert_eq!(general, fixed);
    }

    #[test]
    fn blade_force_equals_the_entry_by_entry_sum() {
        // One rotor's size (compiled for it) and a smaller block (general path): both
        // must add K_el + Omega^2 K_cf times y over the same terms in the same order as
        // the entry-by-entry formula of the reduced blade, so they agree exactly.
        let mut rnd = uniform_sequence(11);
        for m in [ONE_ROTOR, 3] {
            let mut entries = |count: usize| -> Vec<f64> { (0..count).map(|_| rnd()).collect() };
            let block = BladeStiffness {
                q: (0..m).map(|i| 2 * m - 1 - 2 * i).collect(),
                rows: (0..m).collect(),
                elastic: entries(m * m),
                centrifugal: entries(m * m),
            };
            let y = entries(m);
            let omega = 27.0;
            let mut expected = vec![0.25; 2 * m];
            for (i, &qi) in block.q.iter().enumerate() {
                let f: f64 = (0..m)
                    .map(|j| {
                        let k =
                            block.elastic[i * m + j] + omega * omega * block.centrifugal[i * m + j];
                        k * y[j]
                    })
                    .sum();
                expected[qi] -= f;
            }
            let mut rhs = vec![0.25; 2 * m];
            block.subtract_force(omega, &y, &mut rhs);
            assert_eq!(rhs, expected, "block of {m}");
        }
    }
}
