//! Exact elimination of a linear constraint set `A x = b` by Gauss-Jordan
//! with full pivoting: every step pivots on the largest remaining entry, so
//! the multipliers are at most 1 in magnitude (well conditioned) and the
//! choice of independent unknowns does not follow the order of the rows or
//! columns but the sizes of the coefficients.
//!
//! The result expresses every unknown as an affine combination of the free
//! (non-pivot) unknowns, `x = C y + x0`: the columns of C are a null-space
//! basis of A, and the free unknowns are a subset of the original ones, so
//! each generalized coordinate keeps the name of an unknown.

/// One sparse row: `sum coeff x[col] = rhs`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// (column, coefficient) terms; repeated columns add.
    pub terms: Vec<(usize, f64)>,
    /// Right-hand side.
    pub rhs: f64,
}

impl Row {
    /// A homogeneous row.
    pub fn homogeneous(terms: Vec<(usize, f64)>) -> Row {
        Row { terms, rhs: 0.0 }
    }
}

/// The solution set of `A x = b`.
#[derive(Clone, Debug, PartialEq)]
pub struct Elimination {
    /// The unknowns left free, increasing; free unknown k is `y[k]`.
    pub free: Vec<usize>,
    /// For every unknown: its coefficients on the free unknowns, `(k, c)`
    /// with `x = sum c y[k] + offset` (empty when the unknown is fixed).
    pub columns: Vec<Vec<(usize, f64)>>,
    /// For every unknown: its value when all free unknowns are zero.
    pub offset: Vec<f64>,
    /// Rows that are combinations of the others, with what is left of
    /// their right-hand side (nonzero: the set is inconsistent).
    pub dependent: Vec<(usize, f64)>,
}

/// Relative size below which an entry counts as zero during elimination.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// Eliminate `rows` over `n` unknowns.
pub fn eliminate(rows: &[Row], n: usize) -> Elimination {
    let mut a: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            let mut dense = vec![0.0; n + 1];
            for &(c, v) in &r.terms {
                dense[c] += v;
            }
            dense[n] = r.rhs;
            dense
        })
        .collect();
    let scale = a
        .iter()
        .flat_map(|r| r[..n].iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let tol = PIVOT_TOLERANCE * scale;
    let mut row_used = vec![false; a.len()];
    let mut pivot_row: Vec<Option<usize>> = vec![None; n];
    loop {
        let mut best: Option<(usize, usize, f64)> = None;
        for (r, row) in a.iter().enumerate().filter(|(r, _)| !row_used[*r]) {
            for (c, &v) in row[..n].iter().enumerate() {
                if pivot_row[c].is_none() && v.abs() > best.map_or(tol, |b| b.2) {
                    best = Some((r, c, v.abs()));
                }
            }
        }
        let Some((r, c, _)) = best else { break };
        let p = a[r][c];
        a[r].iter_mut().for_each(|v| *v /= p);
        a[r][c] = 1.0;
        let pivot = a[r].clone();
        for (rr, row) in a.iter_mut().enumerate() {
            let f = row[c];
            if rr == r || f == 0.0 {
                continue;
            }
            row.iter_mut().zip(&pivot).for_each(|(v, pv)| *v -= f * pv);
            row[c] = 0.0;
        }
        row_used[r] = true;
        pivot_row[c] = Some(r);
    }
    let free: Vec<usize> = (0..n).filter(|&c| pivot_row[c].is_none()).collect();
    let mut columns = vec![Vec::new(); n];
    let mut offset = vec![0.0; n];
    for (k, &f) in free.iter().enumerate() {
        columns[f] = vec![(k, 1.0)];
    }
    for c in 0..n {
        if let Some(r) = pivot_row[c] {
            columns[c] = free
                .iter()
                .enumerate()
                .filter(|(_, &f)| a[r][f].abs() > tol)
                .map(|(k, &f)| (k, -a[r][f]))
                .collect();
            offset[c] = a[r][n];
        }
    }
    let dependent = (0..a.len())
        .filter(|&r| !row_used[r])
        .map(|r| (r, a[r][n]))
        .collect();
    Elimination {
        free,
        columns,
        offset,
        dependent,
    }
}

/// `sum c y[k]` of a column over the free unknowns.
pub fn evaluate(column: &[(usize, f64)], y: &[f64]) -> f64 {
    column.iter().map(|&(k, c)| c * y[k]).sum()
}

/// Substitute `x = C y` into a combination of the x: its coefficients on y.
pub fn substitute(terms: &[(usize, f64)], columns: &[Vec<(usize, f64)>]) -> Vec<(usize, f64)> {
    let mut out: Vec<(usize, f64)> = Vec::new();
    for &(x, a) in terms {
        for &(k, c) in &columns[x] {
            match out.iter_mut().find(|(kk, _)| *kk == k) {
                Some(t) => t.1 += a * c,
                None => out.push((k, a * c)),
            }
        }
    }
    out.retain(|&(_, c)| c != 0.0);
    out.sort_by_key(|t| t.0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_space_of_a_willis_row_and_a_clamp() {
        // 30 x0 - 108 x1 + 78 x2 = 0 and x2 = 0: one free unknown, x0 = 3.6 x1.
        let rows = [
            Row::homogeneous(vec![(0, 30.0), (1, -108.0), (2, 78.0)]),
            Row::homogeneous(vec![(2, 1.0)]),
        ];
        let e = eliminate(&rows, 3);
        assert_eq!(e.free.len(), 1);
        let y = [1.0];
        let x: Vec<f64> = e.columns.iter().map(|c| evaluate(c, &y)).collect();
        // Exact ratios up to rounding of a few operations: 1e-14.
        assert!((x[0] / x[1] - 3.6).abs() < 1e-14, "{x:?}");
        assert_eq!(x[2], 0.0);
        assert!(e.dependent.is_empty());
    }

    #[test]
    fn dependent_and_inconsistent_rows_are_reported() {
        // x0 - x1 = 0, x1 - x2 = 0, x0 - x2 = 0 (dependent), x0 = 1, x2 = 2 (contradiction).
        let rows = [
            Row::homogeneous(vec![(0, 1.0), (1, -1.0)]),
            Row::homogeneous(vec![(1, 1.0), (2, -1.0)]),
            Row::homogeneous(vec![(0, 1.0), (2, -1.0)]),
            Row {
                terms: vec![(0, 1.0)],
                rhs: 1.0,
            },
            Row {
                terms: vec![(2, 1.0)],
                rhs: 2.0,
            },
        ];
        let e = eliminate(&rows, 3);
        assert!(e.free.is_empty());
        assert_eq!(e.dependent.len(), 2);
        // One dependent row is consistent (0), the other leaves +-1.
        let mut residuals: Vec<f64> = e.dependent.iter().map(|d| d.1.abs()).collect();
        residuals.sort_by(f64::total_cmp);
        assert!(residuals[0] < 1e-15 && (residuals[1] - 1.0).abs() < 1e-15);
    }
}
