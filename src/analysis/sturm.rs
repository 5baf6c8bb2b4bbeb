//! Eigenvalues of a symmetric tridiagonal pencil (K, M) by Sturm counts
//! and bisection: the number of negative pivots of K - lambda M (its
//! inertia, Sylvester) is the number of eigenvalues below lambda. Used for
//! blade torsion, whose linear elements give tridiagonal matrices.

/// A symmetric tridiagonal pencil: diagonals and first off-diagonals.
#[derive(Clone, Debug, PartialEq)]
pub struct Tridiagonal {
    /// K diagonal.
    pub k_diagonal: Vec<f64>,
    /// K off-diagonal (one shorter).
    pub k_off: Vec<f64>,
    /// M diagonal.
    pub m_diagonal: Vec<f64>,
    /// M off-diagonal (one shorter).
    pub m_off: Vec<f64>,
}

impl Tridiagonal {
    /// Eigenvalues of K x = lambda M x strictly below `lambda`.
    pub fn count_below(&self, lambda: f64) -> usize {
        let mut negative = 0;
        let mut d_prev = 1.0;
        let mut b_prev = 0.0;
        for i in 0..self.k_diagonal.len() {
            let a = self.k_diagonal[i] - lambda * self.m_diagonal[i];
            let mut d = a - b_prev * b_prev / d_prev;
            if d == 0.0 {
                d = -f64::EPSILON * (a.abs() + b_prev.abs()).max(f64::MIN_POSITIVE);
            }
            negative += usize::from(d < 0.0);
            d_prev = d;
            b_prev = self
                .k_off
                .get(i)
                .map_or(0.0, |k| k - lambda * self.m_off[i]);
        }
        negative
    }

    /// The lowest `count` eigenvalues, ascending, each to a relative 1e-15.
    pub fn lowest(&self, count: usize) -> Vec<f64> {
        let count = count.min(self.k_diagonal.len());
        if count == 0 {
            return Vec::new();
        }
        // An upper bound: doubling from the scale of the diagonal ratio.
        let scale = self
            .k_diagonal
            .iter()
            .zip(&self.m_diagonal)
            .map(|(k, m)| (k / m).abs())
            .fold(0.0_f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let mut hi = scale;
        while self.count_below(hi) < count && hi.is_finite() {
            hi *= 2.0;
        }
        (0..count)
            .map(|j| {
                let (mut a, mut b) = (0.0_f64, hi);
                // The smallest lambda with more than j eigenvalues below it.
                for _ in 0..200 {
                    let mid = 0.5 * (a + b);
                    if mid <= a || mid >= b || b - a <= 1e-15 * b {
                        break;
                    }
                    if self.count_below(mid) > j {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                0.5 * (a + b)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed-free chain of n unit springs and unit masses (lumped):
    /// lambda_j = 4 sin^2((2j - 1) pi / (2 (2n + 1))), a closed form.
    #[test]
    fn spring_chain_matches_closed_form() {
        let n = 50;
        let mut kd = vec![2.0; n];
        kd[n - 1] = 1.0;
        let p = Tridiagonal {
            k_diagonal: kd,
            k_off: vec![-1.0; n - 1],
            m_diagonal: vec![1.0; n],
            m_off: vec![0.0; n - 1],
        };
        let got = p.lowest(10);
        for (j, l) in got.iter().enumerate() {
            let theta = (2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64);
            let exact = 4.0 * theta.sin().powi(2);
            assert!((l - exact).abs() < 1e-13 * exact, "{j}: {l} vs {exact}");
        }
        assert_eq!(p.count_below(got[3] * (1.0 + 1e-9)), 4);
    }
}
