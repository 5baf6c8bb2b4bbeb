//! LU factors with partial pivoting of a dense-stored matrix that is zero
//! outside a band, kept for the repeated solves of inverse iteration
//! (`analysis::rotor_coupled::MotionSplit` and `simulate::blades_coupled`:
//! the coupled blade FEM shifted by omega^2,
//! node-major cubic-Hermite DOFs, so a half-bandwidth of two nodes' DOFs).
//!
//! The elimination is the dense one with its loops cut to where entries can
//! be nonzero. At step k only rows k..=k + kl hold a nonzero in column k (kl
//! the lower bandwidth), and after the row interchange the pivot row reaches
//! column k + kl + ku at most: every skipped update subtracts an exact zero.
//! The pivots, the multipliers and every nonzero sum are those of the full
//! loops in the same order, so the factors and solutions are the dense LU's
//! to the last bit (up to the sign of zeros), at O(n kl (kl + ku)) instead of
//! O(n^3) operations: 240 DOF with a half-bandwidth of 11 take about 60
//! thousand instead of 4.6 million multiply-adds.

/// The factors of one matrix.
pub(crate) struct BandLu {
    n: usize,
    lu: Vec<f64>,
    /// Row of the original matrix at each pivot position.
    rows: Vec<usize>,
    /// First column of each row's stored multipliers that may be nonzero.
    lower_start: Vec<usize>,
    /// One past the last column of each row of U that may be nonzero.
    upper_end: Vec<usize>,
}

/// The lower and upper bandwidths of the n x n matrix `entry`: the largest
/// i - j and j - i of a nonzero entry.
pub(crate) fn bandwidths(n: usize, entry: impl Fn(usize, usize) -> f64) -> (usize, usize) {
    let (mut lower, mut upper) = (0, 0);
    for i in 0..n {
        for j in 0..n {
            if entry(i, j) != 0.0 {
                lower = lower.max(i.saturating_sub(j));
                upper = upper.max(j.saturating_sub(i));
            }
        }
    }
    (lower, upper)
}

/// A x for a dense-stored A that is zero outside `band` (lower, upper
/// bandwidths); the nonzero terms are summed in column order, as over the
/// full row.
pub(crate) fn band_product(a: &[Vec<f64>], band: (usize, usize), x: &[f64]) -> Vec<f64> {
    let n = x.len();
    a.iter()
        .enumerate()
        .map(|(i, row)| {
            let columns = i.saturating_sub(band.0)..(i + band.1 + 1).min(n);
            columns.map(|j| row[j] * x[j]).sum()
        })
        .collect()
}

impl BandLu {
    /// The factors of the n x n matrix with entries `entry(i, j)` inside
    /// `band` (lower and upper bandwidths, as from [`bandwidths`]; entries
    /// outside it are zero and not read), or `None` for an exactly singular
    /// one (a zero pivot).
    pub(crate) fn new(
        n: usize,
        band: (usize, usize),
        entry: impl Fn(usize, usize) -> f64,
    ) -> Option<Self> {
        let (kl, ku) = band;
        let mut lu = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(kl)..(i + ku + 1).min(n) {
                lu[i * n + j] = entry(i, j);
            }
        }
        let mut rows: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let last_row = (k + kl + 1).min(n);
            let last_col = (k + kl + ku + 1).min(n);
            let p = (k..last_row)
                .max_by(|&i, &j| lu[i * n + k].abs().total_cmp(&lu[j * n + k].abs()))
                .unwrap_or(k);
            if lu[p * n + k] == 0.0 {
                return None;
            }
            if p != k {
                let (upper, lower) = lu.split_at_mut(p * n);
                upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
                rows.swap(k, p);
            }
            let (top, rest) = lu.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n..(k + 1) * n];
            for row in rest.chunks_exact_mut(n).take(last_row - k - 1) {
                let f = row[k] / pivot_row[k];
                row[k] = f;
                if f != 0.0 {
                    for (x, y) in row[k + 1..last_col]
                        .iter_mut()
                        .zip(&pivot_row[k + 1..last_col])
                    {
                        *x -= f * y;
                    }
                }
            }
        }
        let lower_start = (0..n)
            .map(|i| (0..i).find(|&j| lu[i * n + j] != 0.0).unwrap_or(i))
            .collect();
        // The pivot row of step i reaches column i + kl + ku at most.
        let upper_end = (0..n)
            .map(|i| {
                (i + 1..(i + kl + ku + 1).min(n))
                    .rev()
                    .find(|&j| lu[i * n + j] != 0.0)
                    .map_or(i + 1, |j| j + 1)
            })
            .collect();
        Some(BandLu {
            n,
            lu,
            rows,
            lower_start,
            upper_end,
        })
    }

    /// The solution of A x = `b`, or `None` if it is not finite.
    pub(crate) fn solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        let n = self.n;
        let mut x: Vec<f64> = self.rows.iter().map(|&r| b[r]).collect();
        for i in 0..n {
            let start = self.lower_start[i];
            let row = &self.lu[i * n + start..i * n + i];
            let sum: f64 = row.iter().zip(&x[start..i]).map(|(l, v)| l * v).sum();
            x[i] -= sum;
        }
        for i in (0..n).rev() {
            let end = self.upper_end[i];
            let row = &self.lu[i * n..i * n + end];
            let sum: f64 = row[i + 1..]
                .iter()
                .zip(&x[i + 1..end])
                .map(|(u, v)| u * v)
                .sum();
            x[i] = (x[i] - sum) / row[i];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pentadiagonal matrix with a small diagonal (pivoting moves rows
    /// down the band) and one entry pair further out (bandwidth 6): the
    /// factors solve it with a residual at rounding and agree to 1e-14 with
    /// Gaussian elimination written out over every row and column.
    #[test]
    fn band_solve_is_the_full_elimination() {
        let n = 30;
        let entry = |i: usize, j: usize| -> f64 {
            let d = i.abs_diff(j);
            match d {
                0 => 1e-3 * (1.0 + i as f64),
                1 => 2.0 + ((i + j) % 5) as f64,
                2 => -1.0 - (i.min(j) % 3) as f64,
                _ if (i, j) == (3, 9) || (i, j) == (9, 3) => 0.5,
                _ => 0.0,
            }
        };
        let band = bandwidths(n, entry);
        assert_eq!(band, (6, 6));
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 2.0).collect();
        let x = BandLu::new(n, band, entry).unwrap().solve(&b).unwrap();
        let residual = (0..n)
            .map(|i| (b[i] - (0..n).map(|j| entry(i, j) * x[j]).sum::<f64>()).abs())
            .fold(0.0f64, f64::max);
        assert!(residual < 1e-12, "residual {residual:e}");
        // Gaussian elimination with partial pivoting over every row and column.
        let mut a: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| entry(i, j)).collect())
            .collect();
        let mut y = b.clone();
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
                .unwrap();
            a.swap(k, p);
            y.swap(k, p);
            let (top, rest) = a.split_at_mut(k + 1);
            let pivot = &top[k];
            let y_k = y[k];
            for (row, yi) in rest.iter_mut().zip(&mut y[k + 1..]) {
                let f = row[k] / pivot[k];
                for (x, p) in row[k + 1..].iter_mut().zip(&pivot[k + 1..]) {
                    *x -= f * p;
                }
                *yi -= f * y_k;
            }
        }
        for i in (0..n).rev() {
            let sum: f64 = (i + 1..n).map(|j| a[i][j] * y[j]).sum();
            y[i] = (y[i] - sum) / a[i][i];
        }
        for (u, v) in x.iter().zip(&y) {
            assert!((u - v).abs() <= 1e-14 * v.abs().max(1.0), "{u} against {v}");
        }
    }

    /// An exactly singular matrix (a zero column) is refused.
    #[test]
    fn a_zero_pivot_is_refused() {
        let entry = |i: usize, j: usize| if j == 2 { 0.0 } else { (1 + i + 2 * j) as f64 };
        assert!(BandLu::new(4, bandwidths(4, entry), entry).is_none());
    }
}
