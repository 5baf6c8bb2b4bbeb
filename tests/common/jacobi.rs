//! A small dense symmetric-definite eigen solver written for the tests
//! (independent of the library's faer wrappers), and helpers to build hand
//! Lagrangians.

/// Eigenvalues of K x = lambda M x (symmetric, M positive definite), by
/// Cholesky M = L L^T and cyclic Jacobi on L^-1 K L^-T; ascending.
pub fn generalized_eigenvalues(k: &[Vec<f64>], m: &[Vec<f64>]) -> Vec<f64> {
    let n = k.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = m[i][j] - (0..j).map(|p| l[i][p] * l[j][p]).sum::<f64>();
            l[i][j] = if i == j { s.sqrt() } else { s / l[j][j] };
        }
    }
    // Y = L^-1 K (forward substitution per column), A = L^-1 Y^T.
    let forward = |b: &[f64]| -> Vec<f64> {
        let mut x = vec![0.0; n];
        for i in 0..n {
            x[i] = (b[i] - (0..i).map(|p| l[i][p] * x[p]).sum::<f64>()) / l[i][i];
        }
        x
    };
    let cols: Vec<Vec<f64>> = (0..n)
        .map(|j| forward(&(0..n).map(|i| k[i][j]).collect::<Vec<_>>()))
        .collect();
    // cols[j][i] = (L^-1 K)_{ij}; rows of (L^-1 K)^T are its columns.
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| forward(&(0..n).map(|j| cols[j][i]).collect::<Vec<_>>()))
        .collect();
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let norm: f64 = a.iter().flatten().map(|x| x * x).sum();
        if off <= 1e-32 * norm {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (arp, arq) = (row[p], row[q]);
                    row[p] = c * arp - s * arq;
                    row[q] = s * arp + c * arq;
                }
                let (row_p, row_q) = (a[p].clone(), a[q].clone());
                a[p] = row_p
                    .iter()
                    .zip(&row_q)
                    .map(|(x, y)| c * x - s * y)
                    .collect();
                a[q] = row_p
                    .iter()
                    .zip(&row_q)
                    .map(|(x, y)| s * x + c * y)
                    .collect();
            }
        }
    }
    let mut d: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    d.sort_by(f64::total_cmp);
    d
}

/// Add `w (v . x)^2` to a quadratic form.
pub fn add_rank_one(m: &mut [Vec<f64>], v: &[f64], w: f64) {
    for i in 0..v.len() {
        for j in 0..v.len() {
            m[i][j] += w * v[i] * v[j];
        }
    }
}

/// The i-th unit vector of length n.
pub fn unit(n: usize, i: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    v[i] = 1.0;
    v
}
