//! The inertia (Sylvester: the number of negative pivots of A = L D L^T)
//! and the log-determinant of a sparse symmetric matrix held in envelope
//! (profile) storage: each row from its first nonzero column to the
//! diagonal. The factorization has no pivoting, so it fills only inside the
//! envelope: O(sum of squared row widths) operations, which is small when
//! the caller orders the coordinates so that the few coordinates coupled to
//! many (a hub, the rigid motions) come last. Used by the Sturm counts of
//! gyroscopic systems (`analysis::gyroscopic_count`), where A is indefinite
//! and refactored at every trial frequency.
//!
//! Without pivoting a pivot can come out exactly zero (A's leading
//! principal minor singular). It is then replaced by a tiny negative
//! number, the convention of the tridiagonal Sturm count
//! (`analysis::sturm`): the count at such a point is that of a point a
//! rounding away.

/// One evaluation: what the pivots of A say.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Inertia {
    /// Negative pivots: A's negative eigenvalues.
    pub negative: usize,
    /// Sign of det A: true if negative.
    pub det_negative: bool,
    /// ln |det A|.
    pub log_abs_det: f64,
}

/// A symmetric matrix of fixed sparsity in envelope storage, refilled and
/// factored in place.
pub(crate) struct Envelope {
    /// First stored column of each row.
    first: Vec<usize>,
    /// Offset of each row's first stored entry in `values`.
    start: Vec<usize>,
    /// Rows first..=i of the lower triangle, row after row; after
    /// [`Envelope::factor`] the multipliers L (diagonal slots: D).
    values: Vec<f64>,
}

impl Envelope {
    /// The n x n envelope holding every `(i, j)` of `pattern` (either
    /// triangle), zero-filled.
    pub(crate) fn new(n: usize, pattern: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let mut first: Vec<usize> = (0..n).collect();
        for (i, j) in pattern {
            let (row, col) = (i.max(j), i.min(j));
            first[row] = first[row].min(col);
        }
        let mut start = Vec::with_capacity(n);
        let mut size = 0;
        for (i, &f) in first.iter().enumerate() {
            start.push(size);
            size += i - f + 1;
        }
        Self {
            first,
            start,
            values: vec![0.0; size],
        }
    }

    /// Stored entries (the factorization's memory).
    #[cfg(test)]
    fn stored(&self) -> usize {
        self.values.len()
    }

    /// Sets every entry to zero.
    pub(crate) fn clear(&mut self) {
        self.values.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Adds `v` to A[i][j] and, off the diagonal, to A[j][i] (one stored
    /// entry). The entry must lie in the envelope of the pattern.
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        let (row, col) = (i.max(j), i.min(j));
        debug_assert!(col >= self.first[row], "({i}, {j}) outside the envelope");
        self.values[self.start[row] + col - self.first[row]] += v;
    }

    /// Factors A = L D L^T in place and returns its inertia and
    /// log-determinant (a zero pivot counts as a tiny negative one, module
    /// docs). The entries must be refilled before the next call.
    pub(crate) fn factor(&mut self) -> Inertia {
        let n = self.first.len();
        let mut diagonal = vec![0.0; n];
        let mut negative = 0;
        let mut log_abs_det = 0.0;
        // t_k = L[i][k] D[k] of the row being factored.
        let mut t = vec![0.0; n];
        for i in 0..n {
            let (fi, si) = (self.first[i], self.start[i]);
            for j in fi..i {
                let (fj, sj) = (self.first[j], self.start[j]);
                let from = fi.max(fj);
                let row_j = &self.values[sj + from - fj..sj + j - fj];
                let dot: f64 = t[from..j].iter().zip(row_j).map(|(a, b)| a * b).sum();
                let a = self.values[si + j - fi] - dot;
                t[j] = a;
                self.values[si + j - fi] = a / diagonal[j];
            }
            let row_i = &self.values[si..si + i - fi];
            let mut d = self.values[si + i - fi]
                - t[fi..i].iter().zip(row_i).map(|(a, b)| a * b).sum::<f64>();
            if d == 0.0 {
                d = -f64::EPSILON * f64::MIN_POSITIVE.max(self.values[si + i - fi].abs());
            }
            self.values[si + i - fi] = d;
            diagonal[i] = d;
            negative += usize::from(d < 0.0);
            log_abs_det += d.abs().ln();
        }
        Inertia {
            negative,
            det_negative: negative % 2 == 1,
            log_abs_det,
        }
    }
}

impl Envelope {
    /// Solves A x = b in place (b in, x out) with the factors of the last
    /// [`Envelope::factor`].
    pub(crate) fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.first.len();
        // L y = b, L unit lower: row by row.
        for i in 0..n {
            let (fi, si) = (self.first[i], self.start[i]);
            let row = &self.values[si..si + i - fi];
            let sum: f64 = row.iter().zip(&x[fi..i]).map(|(l, y)| l * y).sum();
            x[i] -= sum;
        }
        // D z = y.
        for (i, xi) in x.iter_mut().enumerate().take(n) {
            *xi /= self.values[self.start[i] + i - self.first[i]];
        }
        // L^T x = z: each solved x_i leaves its column of L^T, row i of L.
        for i in (0..n).rev() {
            let (fi, si) = (self.first[i], self.start[i]);
            let xi = x[i];
            for (k, l) in (fi..i).zip(&self.values[si..si + i - fi]) {
                x[k] -= l * xi;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::dense::symmetric_eigenvalues;
    use crate::linalg::matrix::Matrix;

    /// A symmetric matrix of arrow shape: a band of half-width 2 and a
    /// last row and column full, with entries from a fixed sequence, shifted
    /// by `shift` on the diagonal.
    fn arrow(n: usize, shift: f64) -> Vec<(usize, usize, f64)> {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut out = Vec::new();
        for i in 0..n {
            for j in i.saturating_sub(2)..=i {
                let v = next() + if i == j { shift } else { 0.0 };
                out.push((i, j, v));
            }
            if i + 1 < n && i + 3 < n {
                out.push((n - 1, i, next()));
            }
        }
        out
    }

    fn filled(n: usize, entries: &[(usize, usize, f64)]) -> Envelope {
        let mut e = Envelope::new(n, entries.iter().map(|t| (t.0, t.1)));
        for &(i, j, v) in entries {
            e.add(i, j, v);
        }
        e
    }

    #[test]
    fn the_inertia_is_the_count_of_negative_eigenvalues() {
        // Independent reference: faer's symmetric eigenvalues of the same
        // matrix, held dense. Shifts put 0 to all eigenvalues below zero.
        let n = 40;
        for shift in [-2.0, -0.7, -0.2, 0.0, 0.15, 0.5, 1.2, 3.0] {
            let entries = arrow(n, shift);
            let mut dense = Matrix::zeros(n, n);
            for &(i, j, v) in &entries {
                dense.as_mut_slice()[i * n + j] += v;
                if i != j {
                    dense.as_mut_slice()[j * n + i] += v;
                }
            }
            let eigen = symmetric_eigenvalues(&dense).unwrap();
            let inertia = filled(n, &entries).factor();
            let negative = eigen.iter().filter(|&&l| l < 0.0).count();
            assert_eq!(inertia.negative, negative, "shift {shift}");
            assert_eq!(inertia.det_negative, negative % 2 == 1);
            // ln |det| = sum ln |lambda|, to rounding of the pivots (1e-9
            // absolute over 40 terms of order 1).
            let log_det: f64 = eigen.iter().map(|l| l.abs().ln()).sum();
            assert!(
                (inertia.log_abs_det - log_det).abs() < 1e-9,
                "{} {log_det}",
                inertia.log_abs_det
            );
        }
    }

    #[test]
    fn the_solve_inverts_the_matrix() {
        // A x = b for an indefinite arrow matrix: the residual against the
        // product with the original entries, relative to |A| |x| (1e-12:
        // rounding of 40 unpivoted steps with moderate growth).
        let n = 40;
        let entries = arrow(n, 0.3);
        let mut e = filled(n, &entries);
        e.factor();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut x = b.clone();
        e.solve_in_place(&mut x);
        let mut ax = vec![0.0; n];
        let mut size = 0.0_f64;
        for &(i, j, v) in &entries {
            ax[i] += v * x[j];
            size = size.max(v.abs());
            if i != j {
                ax[j] += v * x[i];
            }
        }
        let big = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (a, b) in ax.iter().zip(&b) {
            assert!(
                (a - b).abs() < 1e-12 * size * big * n as f64,
                "{a} against {b}"
            );
        }
    }

    #[test]
    fn the_envelope_holds_rows_from_their_first_nonzero() {
        // Rows 0..3 of a band of half-width 2 and a full last row of 5.
        let entries = arrow(5, 1.0);
        let e = filled(5, &entries);
        assert_eq!(e.first, vec![0, 0, 0, 1, 0]);
        assert_eq!(e.stored(), 1 + 2 + 3 + 3 + 5);
    }
}
