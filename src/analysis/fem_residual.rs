//! The backward-error check on every eigenpair the FEM returns.
//!
//! A symmetric-definite solver that is backward stable returns pairs with a
//! relative residual of a few n eps. When the model's stiffness or inertia
//! ratios span more than double precision resolves (k = 1e300 on inertias
//! of 1, or one inertia of 1e300 beside one of 4), the reduction to standard
//! form loses the small terms entirely and the solver returns a value and a
//! vector that belong to a different matrix; without this check such a mode
//! was printed (0 Hz, exit 0).

use super::modes::AnalysisError;
use crate::linalg::symmetric::SparseSymmetric;

/// Largest relative residual accepted. A backward-stable dense solve gives
/// about n eps (1e-13 at 500 DOFs); inverse iteration and the Lanczos
/// residual test (1e-10 on the inverse operator) stay well below 1e-8, while
/// the failures this check exists for have residuals of order 1.
pub const RESIDUAL_TOLERANCE: f64 = 1e-8;

/// Smallest M-cosine tolerance between an elastic mode and a rigid-body
/// motion. Exact eigenvectors of distinct eigenvalues are M-orthogonal; a
/// computed one with relative backward error eta leans towards the rigid
/// motion by at most about eta ||A|| / lambda (Davis-Kahan, the gap to the
/// rigid eigenvalue 0 being lambda; A the standard form). The tolerance is
/// that bound with eta = [`RESIDUAL_TOLERANCE`] and ||A|| estimated by
/// ||K|| / ||M||, but never below this floor (largest cosine on the
/// tested models outside stiff planetary meshes: 6e-7; stiff meshes of
/// 1e12 times the shaft stiffness reach 3e-6, inside their bound).
pub const RIGID_COSINE_FLOOR: f64 = 1e-6;

/// Smallest M-cosine tolerance between two elastic modes. The failure it
/// exists for returns an earlier mode again at a wrong eigenvalue (cosine
/// 1); correct pairs on a clamped chain with an inertia ratio of 1e50 reach
/// 3.9e-6 (frequencies right to 1e-11: the heavy coordinate's rounding,
/// weighted by its inertia), so the floor sits between the two with margin.
pub const ELASTIC_COSINE_FLOOR: f64 = 1e-3;

/// Euclidean norm, scaled by the largest entry so that squares of entries
/// near 1e300 do not overflow.
fn norm2<'a>(x: impl IntoIterator<Item = &'a f64> + Clone) -> f64 {
    let big = x.clone().into_iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    big * x.into_iter().map(|v| (v / big).powi(2)).sum::<f64>().sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Frobenius norm of a matrix given by triplets (summed per entry first,
/// so that assembled element contributions cancel as in the matrix).
fn frobenius(triplets: &[(usize, usize, f64)]) -> f64 {
    // A stable sort keeps each entry's contributions in their assembly order.
    let mut sorted = triplets.to_vec();
    sorted.sort_by_key(|&(i, j, _)| (i, j));
    let entries: Vec<f64> = sorted
        .chunk_by(|a, b| (a.0, a.1) == (b.0, b.1))
        .map(|run| run.iter().map(|t| t.2).sum())
        .collect();
    norm2(&entries)
}

/// ||r(x)|| / (norm ||x||) for the residual and matrix norm `(r, norm)`
/// that `of` gives for x scaled to unit largest entry (the ratio is scale
/// invariant, and the products stay finite for entries up to the
/// floating-point range). Zero for a zero residual with zero matrices;
/// infinite for a zero vector (no mode at all).
fn residual_ratio(x: &[f64], of: impl FnOnce(&[f64]) -> (Vec<f64>, f64)) -> f64 {
    let big = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if big == 0.0 {
        return f64::INFINITY;
    }
    let x: Vec<f64> = x.iter().map(|v| v / big).collect();
    let (r, norm) = of(&x);
    let scale = norm * norm2(&x);
    let residual = norm2(&r);
    if scale > 0.0 {
        residual / scale
    } else if residual == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The gyroscopic pencil K + w S - w^2 M (S the real-form Coriolis matrix
/// of a preconed model, `fem_gyroscopic`) with the norms its residual is
/// measured against, built once for every mode.
pub struct GyroscopicPencil {
    pencil: Pencil,
    s: SparseSymmetric,
    s_norm: f64,
}

impl GyroscopicPencil {
    /// From the assembled triplets (both triangles).
    pub fn new(
        n: usize,
        k: &[(usize, usize, f64)],
        m: &[(usize, usize, f64)],
        s: &[(usize, usize, f64)],
    ) -> Self {
        GyroscopicPencil {
            pencil: Pencil::new(n, k, m),
            s: SparseSymmetric::new(n, s),
            s_norm: frobenius(s),
        }
    }

    /// ||(K + w S - w^2 M) x|| / ((||K|| + |w| ||S|| + w^2 ||M||) ||x||),
    /// norms as in [`Pencil::relative_residual`] (the sum of the three
    /// Frobenius norms bounds that of K + w S - w^2 M).
    pub fn relative_residual(&self, omega: f64, x: &[f64]) -> f64 {
        let p = &self.pencil;
        residual_ratio(x, |x| {
            let (kx, sx, mx) = (p.k.apply(x), self.s.apply(x), p.m.apply(x));
            let r = kx
                .iter()
                .zip(&sx)
                .zip(&mx)
                .map(|((k, s), m)| k + omega * s - omega * omega * m)
                .collect();
            let norm = p.k_norm + omega.abs() * self.s_norm + omega * omega * p.m_norm;
            (r, norm)
        })
    }
}

/// A mode vector prepared for M-cosines.
struct Weighted {
    unit: Vec<f64>,
    m_unit: Vec<f64>,
    m_norm: f64,
}

/// |a^T M b| / (||a||_M ||b||_M) (NaN when either has no mass); divided one
/// norm at a time, since the product of two M norms of 1e150 overflows.
fn m_cosine(a: &Weighted, b: &Weighted) -> f64 {
    dot(&a.unit, &b.m_unit).abs() / a.m_norm / b.m_norm
}

/// The pencil K x = lambda M x in generalized coordinates, with the norms
/// the residual is measured against.
pub struct Pencil {
    k: SparseSymmetric,
    m: SparseSymmetric,
    k_norm: f64,
    m_norm: f64,
}

impl Pencil {
    /// From the assembled triplets (both triangles).
    pub fn new(n: usize, k: &[(usize, usize, f64)], m: &[(usize, usize, f64)]) -> Self {
        Pencil {
            k: SparseSymmetric::new(n, k),
            m: SparseSymmetric::new(n, m),
            k_norm: frobenius(k),
            m_norm: frobenius(m),
        }
    }

    /// ||K x - lambda M x|| / (||K|| ||x|| + |lambda| ||M|| ||x||), vector
    /// 2-norms and matrix Frobenius norms (an upper bound of the 2-norm, so
    /// the ratio never exceeds the normwise backward error by more than
    /// sqrt(n)). Zero for a zero vector with zero matrices; infinite for a
    /// zero vector otherwise (no mode at all).
    pub fn relative_residual(&self, lambda: f64, x: &[f64]) -> f64 {
        residual_ratio(x, |x| {
            let (kx, mx) = (self.k.apply(x), self.m.apply(x));
            let r = kx.iter().zip(&mx).map(|(a, b)| a - lambda * b).collect();
            (r, self.k_norm + lambda.abs() * self.m_norm)
        })
    }

    /// `x` scaled to unit largest entry with its M product and M norm, once
    /// per mode for all the cosines it takes part in.
    fn weighted(&self, x: &[f64]) -> Weighted {
        let big = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let unit: Vec<f64> = x.iter().map(|v| v / big).collect();
        let m_unit = self.m.apply(&unit);
        let m_norm = dot(&unit, &m_unit).sqrt();
        Weighted {
            unit,
            m_unit,
            m_norm,
        }
    }

    /// The M-cosine tolerance between two computed elastic modes whose
    /// eigenvalues lie `gap` apart: the Davis-Kahan bound of
    /// [`RIGID_COSINE_FLOOR`] with that gap, never below
    /// [`ELASTIC_COSINE_FLOOR`]; `None` where the gap gives no bound (a
    /// repeated eigenvalue, whose eigenvectors may mix).
    fn pair_tolerance(&self, gap: f64) -> Option<f64> {
        let bound = RESIDUAL_TOLERANCE * self.k_norm / (self.m_norm * gap);
        (bound.is_finite() && gap > 0.0).then(|| bound.max(ELASTIC_COSINE_FLOOR))
    }

    /// The first earlier elastic mode (0-based index, cosine, tolerance) to
    /// which elastic mode `index` is not M-orthogonal within the bound of
    /// their gap. On a clamped model (no rigid motion) with one inertia of
    /// 1e100 beside one of 1 the solver returned mode 1 twice, the second
    /// time at a wrong eigenvalue (4e-19 Hz for 15.9 Hz): both pairs have
    /// residuals at rounding, since |lambda| ||M|| swamps them.
    fn leaning_on_earlier(
        &self,
        pairs: &[(f64, &[f64], bool)],
        weighted: &[Weighted],
        index: usize,
    ) -> Option<(usize, f64, f64)> {
        let lambda = pairs[index].0;
        pairs[..index]
            .iter()
            .enumerate()
            .filter(|(_, p)| !p.2)
            .find_map(|(j, &(other, _, _))| {
                let tolerance = self.pair_tolerance((lambda - other).abs())?;
                let cosine = m_cosine(&weighted[j], &weighted[index]);
                (cosine.is_nan() || cosine > tolerance).then_some((j, cosine, tolerance))
            })
    }

    /// Refuse the first pair (1-based mode number `index + 1`) whose
    /// relative residual exceeds [`RESIDUAL_TOLERANCE`], or, for an elastic
    /// pair, whose vector is not M-orthogonal to the rigid-body motions to
    /// the cosine tolerance ([`RIGID_COSINE_FLOOR`]): a solver that cannot tell the elastic
    /// eigenvalue from zero returns the rigid motion again, an exact
    /// eigenpair that only the orthogonality exposes. The same holds between
    /// two elastic modes, with the bound of their gap. Each pair is
    /// (lambda, vector, rigid).
    pub fn check(&self, pairs: &[(f64, &[f64], bool)]) -> Result<(), AnalysisError> {
        let weighted: Vec<Weighted> = pairs.iter().map(|p| self.weighted(p.1)).collect();
        let rigid: Vec<&Weighted> = pairs
            .iter()
            .zip(&weighted)
            .filter(|(p, _)| p.2)
            .map(|(_, w)| w)
            .collect();
        for (index, &(lambda, x, is_rigid)) in pairs.iter().enumerate() {
            let residual = self.relative_residual(lambda, x);
            // An elastic mode at lambda = 0 has no gap to the rigid motion:
            // the floor applies.
            let bound = RESIDUAL_TOLERANCE * self.k_norm / (self.m_norm * lambda.abs());
            let tolerance = if bound.is_finite() {
                bound.max(RIGID_COSINE_FLOOR)
            } else {
                RIGID_COSINE_FLOOR
            };
            let cosine = if is_rigid {
                0.0
            } else {
                rigid
                    .iter()
                    .map(|r| m_cosine(r, &weighted[index]))
                    .fold(0.0_f64, |m, c| if c.is_nan() { c } else { m.max(c) })
            };
            let detail = if !x.iter().any(|v| *v != 0.0) || x.iter().any(|v| !v.is_finite()) {
                "the solver returned no usable vector".to_string()
            } else if residual.is_nan() || residual > RESIDUAL_TOLERANCE {
                format!(
                    "relative residual ||K x - lambda M x|| / ((||K|| + |lambda| ||M||) ||x||) = {residual:.1e}, at most {RESIDUAL_TOLERANCE:.0e} accepted"
                )
            } else if cosine.is_nan() || cosine > tolerance {
                format!(
                    "its M-cosine to the rigid-body motion is {cosine:.1e}, at most {tolerance:.1e} accepted"
                )
            } else if let Some((j, cosine, tolerance)) = (!is_rigid)
                .then(|| self.leaning_on_earlier(pairs, &weighted, index))
                .flatten()
            {
                format!(
                    "its M-cosine to mode {} is {cosine:.1e}, at most {tolerance:.1e} accepted (distinct eigenvalues have M-orthogonal modes)",
                    j + 1
                )
            } else {
                continue;
            };
            return Err(AnalysisError::InaccurateMode {
                mode: index + 1,
                frequency_hz: lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                detail,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two disks J1 = 1, J2 = 4 on k = 2e4: the exact pair lambda =
    /// k (J1 + J2) / (J1 J2), x = (4, -1) (M-orthogonal to the rigid (1, 1))
    /// has a residual at rounding; a wrong lambda or the rigid vector at the
    /// elastic lambda has a residual of order 1.
    #[test]
    fn exact_pairs_pass_and_wrong_pairs_fail() {
        let k = 2.0e4;
        let pencil = Pencil::new(
            2,
            &[(0, 0, k), (0, 1, -k), (1, 0, -k), (1, 1, k)],
            &[(0, 0, 1.0), (1, 1, 4.0)],
        );
        let lambda = k * 5.0 / 4.0;
        // Rounding of a 2x2 product: a few eps; 1e-14 leaves room.
        assert!(pencil.relative_residual(lambda, &[4.0, -1.0]) < 1e-14);
        assert!(pencil.relative_residual(0.0, &[1.0, 1.0]) < 1e-14);
        assert!(pencil.relative_residual(0.0, &[4.0, -1.0]) > 0.1);
        assert!(pencil.relative_residual(lambda, &[1.0, 1.0]) > 0.1);
        assert!(pencil
            .check(&[
                (0.0, &[1.0, 1.0][..], true),
                (lambda, &[4.0, -1.0][..], false)
            ])
            .is_ok());
        let err = pencil
            .check(&[(0.0, &[1.0, 1.0][..], true), (0.0, &[4.0, -1.0][..], false)])
            .unwrap_err();
        assert!(
            matches!(err, AnalysisError::InaccurateMode { mode: 2, .. }),
            "{err}"
        );
    }
}
