//! Frequencies of a gyroscopic FEM (a preconed rotor, `fem_gyroscopic`)
//! by Sturm counts on its real-form dynamic stiffness, without a dense
//! eigen-solve.
//!
//! # The count
//! With the flap coordinates written w = i u the dynamic stiffness is the
//! real symmetric D(omega) = K - omega^2 M + omega S (`fem_gyroscopic`).
//! Its eigenvalues cross zero exactly at the natural frequencies, and only
//! downwards: at a crossing with null vector x, x^T D x = 0 gives
//! omega x^T S x = omega^2 x^T M x - x^T K x, so
//! d(x^T D x)/d omega = -2 omega x^T M x + x^T S x
//! = -(omega x^T M x + x^T K x / omega) < 0. With K positive definite
//! (D(0) = K has no negative eigenvalue) the number of negative eigenvalues
//! of D(omega), its negative pivots (Sylvester), is the number of natural
//! frequencies below omega, multiplicities included: the Wittrick-Williams
//! count of the TMM, on the FEM.
//!
//! # Rigid motions
//! A free drive train has K R = 0. With q = R s + E y (E the unit columns of
//! every coordinate but one pivot per rigid motion, `linalg::gyroscopic`)
//! D becomes [D_yy, D_ys; D_sy, D_ss] with D_ys = (-omega^2 M + omega S) R
//! restricted to y (K R = 0 is used exactly, so no rounding of K enters)
//! and D_ss = -omega^2 R^T M R (R^T S R = 0: the rigid motions move no
//! blade). D_ss is negative definite, and its Schur complement is the
//! real form of the Routh-reduced system, whose stiffness is positive
//! definite (`fem_gyroscopic`), so (Haynsworth) the negative pivots of the
//! transformed D are the rigid motions plus the frequencies below omega.
//! Coordinates without inertia stay in: K restricted to them is positive
//! definite and adds no negative pivot.
//!
//! # Cost
//! D is sparse: each blade coordinate couples with its neighbours along the
//! blade, the hub with every blade coordinate, the rigid motions with every
//! coordinate they or the hub move. The blade coordinates are ordered by
//! reverse Cuthill-McKee and the widely coupled ones (hub, rigid motions)
//! put last, so the L D L^T of `linalg::envelope` fills only narrow rows
//! and a few full last rows: on the Bo105 collective system
//! (`bo105_precone_condensed.toml`, 322 coordinates) the envelope holds
//! 2,387 entries and a count (assembly and factorization) takes 17 us,
//! where the dense Hermitian solve of the first-order form (2 x 322 states)
//! took about 100 ms.
//!
//! The roots are then isolated by the count and refined by Brent's method
//! on the determinant's sign and logarithm (`rotating_beam::frequencies`),
//! to a few ulps.

use std::collections::VecDeque;

use super::modes::AnalysisError;
use crate::elements::rotating_beam::frequencies::{find_frequencies, Trial, RIGID_FLOOR};
use crate::linalg::envelope::Envelope;
use crate::linalg::gyroscopic::pivots;

/// A coordinate coupled with more than this many others is ordered last
/// (a hub couples with every coordinate of its blade: 160 and more on the
/// meshes here; blade and drive-train coordinates with 5 to 15).
const WIDE_DEGREE: usize = 40;

/// Times the search floor is lowered (by 1e-3 each) below a frequency
/// before the stiffness is called not definite: down to 1e-24 of the
/// search scale, where a frequency is a mechanism to rounding.
const FLOOR_STEPS: usize = 7;

/// What the count says it cannot answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum CountError {
    /// D has negative pivots at a frequency near zero: K (without its
    /// rigid motions) is not positive definite.
    NotDefinite,
}

impl CountError {
    /// The analysis error of a count on a system of `dofs` coordinates.
    pub(super) fn in_system(self, dofs: usize) -> AnalysisError {
        match self {
            CountError::NotDefinite => AnalysisError::GyroscopicNotDefinite { dofs },
        }
    }
}

/// The row of one rigid motion R_r in the transformed D.
struct RigidRow {
    /// Its envelope index.
    row: usize,
    /// (envelope index j, (M R_r)_j, (S R_r)_j) over the y coordinates.
    entries: Vec<(usize, f64, f64)>,
}

/// The real-form dynamic stiffness of a gyroscopic FEM in envelope
/// storage, ready to be counted at any frequency.
pub(super) struct GyroscopicCount {
    /// K, M and S on envelope indices (y coordinates, one triangle each).
    k: Vec<(usize, usize, f64)>,
    m: Vec<(usize, usize, f64)>,
    s: Vec<(usize, usize, f64)>,
    /// The rows of the rigid motions, and R_q^T M R_r.
    border: Vec<RigidRow>,
    rigid_mass: Vec<Vec<f64>>,
    envelope: Envelope,
    /// Envelope index of each coordinate (`None` for the rigid pivots).
    order: Vec<Option<usize>>,
    /// sqrt of the smallest K_ii / M_ii over coordinates with inertia, rad/s:
    /// where the search for the lowest frequencies starts.
    scale: f64,
}

impl GyroscopicCount {
    /// The count of the n-coordinate system K, M, S (triplets of both
    /// triangles, summed; S the real form of `fem_gyroscopic`) whose
    /// stiffness has the null space spanned by `rigid` (possibly empty).
    pub(super) fn new(
        n: usize,
        [k, m, s]: [&[(usize, usize, f64)]; 3],
        rigid: &[Vec<f64>],
    ) -> Self {
        let pivot = pivots(rigid);
        let rest: Vec<usize> = (0..n).filter(|i| !pivot.contains(i)).collect();
        let order = ordering(n, &rest, [k, m, s]);
        let y = rest.len();
        // One triangle of each (the stored slot takes both).
        let lower = |t: &[(usize, usize, f64)]| -> Vec<(usize, usize, f64)> {
            t.iter()
                .filter(|e| e.0 >= e.1 && e.2 != 0.0)
                .filter_map(|&(i, j, v)| Some((order[i]?, order[j]?, v)))
                .collect()
        };
        let apply = |t: &[(usize, usize, f64)], x: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; n];
            for &(i, j, v) in t {
                out[i] += v * x[j];
            }
            out
        };
        // M R_r, once per rigid motion: its row entries and R_q^T M R_r.
        let m_rigid: Vec<Vec<f64>> = rigid.iter().map(|x| apply(m, x)).collect();
        let border: Vec<RigidRow> = rigid
            .iter()
            .zip(&m_rigid)
            .enumerate()
            .map(|(r, (x, mx))| {
                let sx = apply(s, x);
                let row = (0..n)
                    .filter_map(|i| order[i].map(|e| (e, mx[i], sx[i])))
                    .filter(|e| e.1 != 0.0 || e.2 != 0.0)
                    .collect();
                RigidRow {
                    row: y + r,
                    entries: row,
                }
            })
            .collect();
        let rigid_mass = m_rigid
            .iter()
            .map(|ma| {
                rigid
                    .iter()
                    .map(|b| b.iter().zip(ma).map(|(x, y)| x * y).sum())
                    .collect()
            })
            .collect();
        let (k, m, s) = (lower(k), lower(m), lower(s));
        let pattern = k
            .iter()
            .chain(&m)
            .chain(&s)
            .map(|t| (t.0, t.1))
            .chain(border.iter().enumerate().flat_map(|(r, b)| {
                b.entries
                    .iter()
                    .map(move |t| (b.row, t.0))
                    .chain((0..=r).map(move |q| (b.row, y + q)))
            }))
            .collect::<Vec<_>>();
        let envelope = Envelope::new(y + rigid.len(), pattern);
        let diagonal = |t: &[(usize, usize, f64)]| {
            let mut d = vec![0.0; y];
            t.iter().filter(|e| e.0 == e.1).for_each(|e| d[e.0] += e.2);
            d
        };
        let (kd, md) = (diagonal(&k), diagonal(&m));
        let scale = kd
            .iter()
            .zip(&md)
            .filter(|(_, &mi)| mi > 0.0)
            .map(|(&ki, &mi)| (ki / mi).max(0.0).sqrt())
            .filter(|w| *w > 0.0)
            .fold(f64::INFINITY, f64::min);
        Self {
            k,
            m,
            s,
            border,
            rigid_mass,
            envelope,
            order,
            scale: if scale.is_finite() { scale } else { 1.0 },
        }
    }

    /// The count below `omega` (rad/s, > 0) with D's determinant.
    pub(super) fn trial(&mut self, omega: f64) -> Trial {
        self.fill(omega);
        let inertia = self.envelope.factor();
        Trial {
            count: inertia.negative.saturating_sub(self.border.len()),
            poles: 0,
            negative: inertia.det_negative,
            log_abs: inertia.log_abs_det,
        }
    }

    /// Factors D(omega) for [`GyroscopicCount::solve`]. For a count
    /// without rigid motions only, where D is the dynamic stiffness itself
    /// (the shifted solves of inverse iteration).
    pub(super) fn factor_at(&mut self, omega: f64) {
        debug_assert!(self.border.is_empty(), "a count with rigid motions");
        self.fill(omega);
        self.envelope.factor();
    }

    /// Solves D(omega) x = b in place (generalized coordinates) with the
    /// factors of the last [`GyroscopicCount::factor_at`].
    pub(super) fn solve(&self, b: &mut [f64]) {
        let mut work = vec![0.0; self.order.len()];
        for (i, e) in self.order.iter().enumerate() {
            if let Some(e) = *e {
                work[e] = b[i];
            }
        }
        self.envelope.solve_in_place(&mut work);
        for (i, e) in self.order.iter().enumerate() {
            if let Some(e) = *e {
                b[i] = work[e];
            }
        }
    }

    /// Puts D(omega) (transformed, with its rigid rows) into the envelope.
    fn fill(&mut self, omega: f64) {
        let e = &mut self.envelope;
        e.clear();
        let w2 = omega * omega;
        for &(i, j, v) in &self.k {
            e.add(i, j, v);
        }
        for &(i, j, v) in &self.m {
            e.add(i, j, -w2 * v);
        }
        for &(i, j, v) in &self.s {
            e.add(i, j, omega * v);
        }
        for (r, b) in self.border.iter().enumerate() {
            for &(j, mr, sr) in &b.entries {
                e.add(b.row, j, omega * sr - w2 * mr);
            }
            for (q, other) in self.border[..=r].iter().enumerate() {
                e.add(b.row, other.row, -w2 * self.rigid_mass[r][q]);
            }
        }
    }

    /// Every natural frequency (rad/s, ascending, repeated by multiplicity)
    /// below `limit` rad/s.
    pub(super) fn below(&mut self, limit: f64) -> Result<Vec<f64>, CountError> {
        let count = self.trial(limit).count;
        self.lowest_from(count, 0.5 * limit)
    }

    /// The lowest `count` natural frequencies (rad/s, ascending), or all
    /// the system has if fewer.
    pub(super) fn lowest(&mut self, count: usize) -> Result<Vec<f64>, CountError> {
        let scale = self.scale;
        self.lowest_from(count, scale)
    }

    /// The search of [`find_frequencies`] from `scale`, whose floor
    /// (`RIGID_FLOOR` x scale) must have no frequency below it: a floor
    /// above a frequency (a drive train on a very soft spring) is lowered
    /// by 1e-3 at a time, [`FLOOR_STEPS`] times at most, before the
    /// stiffness is called not definite.
    fn lowest_from(&mut self, count: usize, scale: f64) -> Result<Vec<f64>, CountError> {
        if count == 0 {
            return Ok(Vec::new());
        }
        let mut scale = scale;
        for _ in 0..FLOOR_STEPS {
            if self.trial(RIGID_FLOOR * scale).count == 0 {
                return Ok(find_frequencies(|w| self.trial(w), count, scale));
            }
            scale *= 1e-3;
        }
        Err(CountError::NotDefinite)
    }
}

/// The envelope index of each coordinate of `rest` (the others `None`):
/// narrow coordinates by reverse Cuthill-McKee on their coupling graph, then
/// the wide ones ([`WIDE_DEGREE`]) in their given order.
fn ordering(n: usize, rest: &[usize], matrices: [&[(usize, usize, f64)]; 3]) -> Vec<Option<usize>> {
    let mut kept = vec![false; n];
    rest.iter().for_each(|&i| kept[i] = true);
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &(i, j, v) in matrices.iter().flat_map(|t| t.iter()) {
        if i != j && v != 0.0 && kept[i] && kept[j] {
            neighbours[i].push(j);
            neighbours[j].push(i);
        }
    }
    for list in neighbours.iter_mut() {
        list.sort_unstable();
        list.dedup();
    }
    let wide = |i: usize| neighbours[i].len() > WIDE_DEGREE;
    let mut visited: Vec<bool> = (0..n).map(|i| !kept[i] || wide(i)).collect();
    let mut sequence = Vec::with_capacity(rest.len());
    // Each connected part from a node of least degree, breadth first, the
    // neighbours by increasing degree (Cuthill-McKee).
    let mut starts: Vec<usize> = rest.iter().copied().filter(|&i| !visited[i]).collect();
    starts.sort_by_key(|&i| neighbours[i].len());
    for start in starts {
        if visited[start] {
            continue;
        }
        visited[start] = true;
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            sequence.push(i);
            let mut next: Vec<usize> = neighbours[i]
                .iter()
                .copied()
                .filter(|&j| !visited[j])
                .collect();
            next.sort_by_key(|&j| neighbours[j].len());
            for j in next {
                visited[j] = true;
                queue.push_back(j);
            }
        }
    }
    sequence.reverse();
    sequence.extend(rest.iter().copied().filter(|&i| wide(i)));
    let mut order = vec![None; n];
    for (position, &i) in sequence.iter().enumerate() {
        order[i] = Some(position);
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::gyroscopic::{gyroscopic_frequencies, routh_reduction};
    use crate::linalg::symmetric::Dense;

    /// The real-form S of a skew G between in-plane and flap coordinates
    /// (`fem_gyroscopic`), both triangles.
    fn real_form(g: &[(usize, usize, f64)], flap: &[bool]) -> Vec<(usize, usize, f64)> {
        g.iter()
            .map(|&(i, j, v)| {
                (
                    i,
                    j,
                    super::super::fem_gyroscopic::real_form(flap[i], flap[j], v),
                )
            })
            .collect()
    }

    fn symmetric(entries: &[(usize, usize, f64)]) -> Vec<(usize, usize, f64)> {
        entries
            .iter()
            .flat_map(|&(i, j, v)| {
                let mirror = (i != j).then_some((j, i, v));
                std::iter::once((i, j, v)).chain(mirror)
            })
            .collect()
    }

    fn skew(entries: &[(usize, usize, f64)]) -> Vec<(usize, usize, f64)> {
        entries
            .iter()
            .flat_map(|&(i, j, v)| [(i, j, v), (j, i, -v)])
            .collect()
    }

    #[test]
    fn two_coordinates_meet_the_closed_form() {
        // Lag v (m1, k1) and flap w (m2, k2) coupled by G[v][w] = g:
        // (k1 - w^2 m1)(k2 - w^2 m2) = w^2 g^2, a quadratic in w^2.
        let (m1, k1, m2, k2, g) = (2.0, 50.0, 3.0, 90.0, 4.0);
        let k = symmetric(&[(0, 0, k1), (1, 1, k2)]);
        let m = symmetric(&[(0, 0, m1), (1, 1, m2)]);
        let s = real_form(&skew(&[(0, 1, g)]), &[false, true]);
        let got = GyroscopicCount::new(2, [&k, &m, &s], &[])
            .lowest(2)
            .unwrap();
        let (a, b, c) = (m1 * m2, -(k1 * m2 + k2 * m1 + g * g), k1 * k2);
        let root = |sign: f64| ((-b + sign * (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)).sqrt();
        for (w, want) in got.iter().zip([root(-1.0), root(1.0)]) {
            // 1e-13: a few ulps of Brent's bracket and of the closed form.
            assert!((w / want - 1.0).abs() < 1e-13, "{w} against {want}");
        }
    }

    type Triplets = Vec<(usize, usize, f64)>;

    /// A chain of `blades` lag-flap pairs on a free hub: every lag
    /// coordinate moves with the hub (M[hub][v] = c), every flap couples
    /// with its lag and with the hub by Coriolis terms; springs between
    /// neighbours. The hub has no stiffness: one rigid motion.
    fn free_chain(blades: usize) -> (usize, [Triplets; 3], Vec<Vec<f64>>) {
        let n = 1 + 2 * blades;
        let (mut k, mut m, mut g) = (Vec::new(), Vec::new(), Vec::new());
        // The hub's own inertia plus twice the blades' share (c^2 / m_v):
        // M positive definite.
        let mut hub = 10.0;
        let mut flap = vec![false; n];
        for b in 0..blades {
            let (v, w) = (1 + 2 * b, 2 + 2 * b);
            flap[w] = true;
            let x = 1.0 + 0.37 * b as f64;
            m.extend([
                (v, v, 1.0 + 0.1 * x),
                (w, w, 0.8 + 0.05 * x),
                (0, v, 0.3 * x),
            ]);
            hub += 2.0 * (0.3 * x).powi(2) / (1.0 + 0.1 * x);
            k.extend([(v, v, 300.0 * x), (w, w, 120.0 + 40.0 * x)]);
            if b + 1 < blades {
                k.extend([(v, v + 2, -50.0), (w, w + 2, -20.0)]);
                k.extend([(v + 2, v + 2, 50.0), (w + 2, w + 2, 20.0)]);
                k.extend([(v, v, 50.0), (w, w, 20.0)]);
            }
            g.extend([(v, w, 1.5 + 0.2 * x), (0, w, 0.7 * x)]);
        }
        m.push((0, 0, hub));
        let s = real_form(&skew(&g), &flap);
        let mut rigid = vec![0.0; n];
        rigid[0] = 1.0;
        (n, [symmetric(&k), symmetric(&m), s], vec![rigid])
    }

    #[test]
    fn a_free_hub_meets_the_hermitian_first_order_form() {
        // Independent reference: the Routh elimination of the spin and the
        // dense Hermitian eigenproblem of `linalg::gyroscopic`.
        let blades = 60;
        let (n, [k, m, s], rigid) = free_chain(blades);
        let mut flap = vec![false; n];
        (0..blades).for_each(|b| flap[2 + 2 * b] = true);
        // G back from S (S[a][f] = -G[a][f] for in-plane a, flap f).
        let g: Vec<(usize, usize, f64)> = s
            .iter()
            .map(|&(i, j, v)| match (flap[i], flap[j]) {
                (false, true) => (i, j, -v),
                (true, false) => (i, j, v),
                _ => (i, j, 0.0),
            })
            .collect();
        let rows = |t: &[(usize, usize, f64)]| -> Vec<Vec<f64>> {
            let d = Dense::from_triplets(n, t);
            (0..n)
                .map(|i| (0..n).map(|j| d.get(i, j)).collect())
                .collect()
        };
        let [kr, mr, gr] = routh_reduction(&rows(&k), &rows(&m), &rows(&g), &rigid).unwrap();
        let want = gyroscopic_frequencies(&kr, &mr, &gr).unwrap();
        let mut count = GyroscopicCount::new(n, [&k, &m, &s], &rigid);
        let limit = 0.5 * (want[40] + want[41]);
        let got = count.below(limit).unwrap();
        assert_eq!(got.len(), 41);
        for (a, b) in got.iter().zip(&want) {
            // 1e-11: rounding of two solvers on matrices of spread 1e3.
            assert!((a / b - 1.0).abs() < 1e-11, "{a} against {b}");
        }
        // The lowest twelve from their own brackets: the same roots to a
        // few ulps.
        for (a, b) in count.lowest(12).unwrap().iter().zip(&got) {
            assert!((a / b - 1.0).abs() < 1e-14, "{a} against {b}");
        }
    }

    #[test]
    fn a_frequency_far_below_the_limit_is_found() {
        // The two coordinates above with a lag spring of 1e-12: the low
        // root, 6.8e-7 rad/s, lies below the first search floor (5e-7 of
        // the limit). Its closed form from the product of the roots,
        // w_lo^2 = k1 k2 / (m1 m2 w_hi^2), keeps its digits.
        let (m1, k1, m2, k2, g) = (2.0, 1e-12, 3.0, 90.0, 4.0);
        let k = symmetric(&[(0, 0, k1), (1, 1, k2)]);
        let m = symmetric(&[(0, 0, m1), (1, 1, m2)]);
        let s = real_form(&skew(&[(0, 1, g)]), &[false, true]);
        let (a, b) = (m1 * m2, -(k1 * m2 + k2 * m1 + g * g));
        let high2 = (-b + (b * b - 4.0 * a * k1 * k2).sqrt()) / (2.0 * a);
        let low = (k1 * k2 / (a * high2)).sqrt();
        let got = GyroscopicCount::new(2, [&k, &m, &s], &[])
            .below(2.0 * high2.sqrt())
            .unwrap();
        assert_eq!(got.len(), 2);
        // 1e-12: Brent's bracket of a few ulps and the closed form's
        // rounding (measured 1e-16), with margin.
        assert!(
            (got[0] / low - 1.0).abs() < 1e-12,
            "{} against {low}",
            got[0]
        );
        assert!((got[1] / high2.sqrt() - 1.0).abs() < 1e-13);
    }

    #[test]
    fn a_stiffness_that_is_not_definite_is_refused() {
        // A lag coordinate without stiffness besides the rigid hub: a
        // second zero frequency, which the count reports as not definite.
        let k = symmetric(&[(2, 2, 10.0)]);
        let m = symmetric(&[(0, 0, 1.0), (1, 1, 1.0), (2, 2, 1.0)]);
        let s = real_form(&skew(&[(1, 2, 0.5)]), &[false, false, true]);
        let rigid = vec![vec![1.0, 0.0, 0.0]];
        let mut count = GyroscopicCount::new(3, [&k, &m, &s], &rigid);
        assert_eq!(count.lowest(1), Err(CountError::NotDefinite));
    }
}
