//! Field transfer of a blade whose torsion is coupled to its bending: the
//! 10-state lag-flap-torsion system integrated over a span by
//! Gauss-Legendre collocation.
//!
//! # State and equations
//! y = (v, w, phi, v', w', M_v, M_w, Q, S_v, S_w): the displacements
//! U = (v, w, phi, v', w') and the loads V = (M_v, M_w, Q, S_v, S_w), with
//! M = E u'' (E the rotor-frame tensor of [`CoupledBlade::tensor_in`]),
//! Q = GJ phi' and the shears of the module docs of `coupled`
//! (s, c the sine and cosine of the structural pitch theta, e the mass
//! offset, r = r0 + x, psi the hub rotation):
//!
//! ```text
//! (v, w)'   = (v', w')         phi' = Q / GJ        (v', w')' = E^-1 M
//! M_v' = S_v + T v' - Omega^2 m e r s phi
//! M_w' = S_w + T w' + Omega^2 m e r c phi
//! Q'   = (Omega^2 c_p cos 2theta - omega^2 I_p) phi + Omega^2 m e r (c w' - s v')
//!        + (omega^2 + Omega^2) m e s v - omega^2 m e c w + omega^2 m e r s psi
//! S_v' = (omega^2 + Omega^2) m (v - e s phi) + omega^2 m r psi
//! S_w' = omega^2 m (w + e c phi)
//! ```
//!
//! These are the Euler-Lagrange equations of the energies of the module
//! docs (variation of v, w and phi, checked term by term), written with the
//! shears S_v = M_v' - T v' + Omega^2 m e r s phi and
//! S_w = M_w' - T w' - Omega^2 m e r c phi that the boundary terms of the
//! variation, [M.du' - S.du + Q dphi], make conjugate to u. With e = 0 the
//! system splits into the 8-state lag-flap system of `transfer.rs` and the
//! torsion pair (phi, Q). The transfer is symplectic for the form
//! U1.G V2 - V1.G U2, G = diag(1, 1, -1, -1, -1) on the pairs
//! (v, S_v), (w, S_w), (phi, Q), (v', M_v), (w', M_w) (test
//! `transfer_is_symplectic`).
//!
//! # Method
//! The s-stage Gauss collocation method as in `transfer.rs`, but with the
//! stage equations solved as one dense 10 s x 10 s system (the
//! coefficient matrix has no block structure worth condensing once phi
//! couples every row). Steps: k h <= `phase` with k the largest of the
//! bending wave number of `transfer.rs`, the torsion wave number
//! sqrt(|omega^2 I_p - Omega^2 c_p cos 2theta| / GJ) and the coupling wave
//! number sqrt(Omega^2 m |e| r / sqrt(GJ EI_min)) (the size of the
//! offset terms next to the stiffnesses); at most `phase` change of theta
//! per step; at most 0.25 `phase` of the distance to the nearest pole of
//! 1/EI_lag, 1/EI_flap, 1/GJ. Each step works in the scaled variables
//! y = diag(1, 1, k, k, k, E0 k^2, E0 k^2, E0 k^2, E0 k^3, E0 k^3) y^
//! (phi scaled as a slope, Q as a moment).

use super::super::blade::Interval;
use super::super::gauss::GaussRule;
use super::transfer::{DEFAULT_PHASE, DEFAULT_STAGES};
use super::{rotor_frame_tensor, CoupledBlade, TorsionSection};

/// Number of states.
pub const STATES: usize = 10;

/// Columns of a propagator: the states and the hub rotation.
const COLUMNS: usize = STATES + 1;

/// Transfer over a span: y(x_b) = `matrix` y(x_a) + `load` psi.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorsionTransfer {
    /// 10x10 transfer of (v, w, phi, v', w', M_v, M_w, Q, S_v, S_w).
    pub matrix: [[f64; STATES]; STATES],
    /// State at x_b from a zero state at x_a and unit hub rotation psi = 1.
    pub load: [f64; STATES],
}

/// Propagator with the psi column (its constant row implicit).
type P11 = [[f64; COLUMNS]; STATES];

/// Largest step as a fraction of `phase` times the distance to the nearest
/// pole of 1/EI or 1/GJ (as `transfer.rs`).
const POLE_FRACTION: f64 = 0.25;

/// Gauss collocation integrator of the lag-flap-torsion field equations.
#[derive(Clone, Debug)]
pub struct TorsionIntegrator {
    rule: GaussRule,
    phase: f64,
}

impl Default for TorsionIntegrator {
    fn default() -> Self {
        TorsionIntegrator::new(DEFAULT_STAGES, DEFAULT_PHASE)
    }
}

/// Frequency-dependent constants of the field equations.
struct Problem {
    r0: f64,
    omega_rot2: f64,
    omega2: f64,
}

impl TorsionIntegrator {
    /// `stages`-point Gauss collocation (order 2 `stages`, at least 1) with
    /// steps of at most `phase` radians of k h and of change of theta.
    pub fn new(stages: usize, phase: f64) -> Self {
        TorsionIntegrator {
            rule: GaussRule::new(stages.max(1)),
            phase: phase.max(1e-6),
        }
    }

    /// Transfer of `blade` (which must carry torsion) over [x_a, x_b] (m
    /// from the root) at omega^2 = `omega2` (negative allowed) and rotor
    /// speed `omega_rot` (rad/s). Spans crossing stations are split there.
    pub fn transfer_squared(
        &self,
        blade: &CoupledBlade,
        omega_rot: f64,
        omega2: f64,
        x_a: f64,
        x_b: f64,
    ) -> TorsionTransfer {
        let problem = Problem {
            r0: blade.lag().root_radius(),
            omega_rot2: omega_rot * omega_rot,
            omega2,
        };
        let lag = blade.lag();
        let mut total = identity();
        for i in lag.interval_index(x_a)..=lag.interval_index(x_b) {
            let iv = &lag.intervals()[i];
            let (s0, s1) = (x_a.max(iv.x0), x_b.min(iv.x1));
            if s1 > s0 {
                total = compose(&self.span(blade, &problem, i, s0, s1), &total);
            }
        }
        TorsionTransfer {
            matrix: std::array::from_fn(|r| std::array::from_fn(|c| total[r][c])),
            load: std::array::from_fn(|r| total[r][STATES]),
        }
    }

    /// Propagator over [s0, s1] inside station interval `i`.
    fn span(&self, blade: &CoupledBlade, p: &Problem, i: usize, s0: f64, s1: f64) -> P11 {
        let span = s1 - s0;
        let (lag, flap) = (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        let wave = p.wave_number(blade, i, s0).max(p.wave_number(blade, i, s1));
        let k = wave.max(1.0 / span);
        let gj = [s0, s1].map(|x| section(blade, i, x).rigidity);
        let slope = |v: [f64; 2]| (v[1] - v[0]) / span;
        let (lag_slope, flap_slope) = (
            slope([lag.stiffness_at(s0), lag.stiffness_at(s1)]),
            slope([flap.stiffness_at(s0), flap.stiffness_at(s1)]),
        );
        let gj_slope = slope(gj);
        let pitch_rate = (blade.pitch_in(i, s1) - blade.pitch_in(i, s0)).abs() / span;
        let mid = 0.5 * (s0 + s1);
        let e0 = (lag.stiffness_at(mid) * flap.stiffness_at(mid)).sqrt();
        let (k2, k3) = (e0 * k * k, e0 * k * k * k);
        let scale = [1.0, 1.0, k, k, k, k2, k2, k2, k3, k3];
        let mut y = identity();
        let mut x = s0;
        while x < s1 {
            let gj_x = gj[0] + (x - s0) * gj_slope;
            let pole = (lag.stiffness_at(x) / lag_slope.abs())
                .min(flap.stiffness_at(x) / flap_slope.abs())
                .min(gj_x / gj_slope.abs());
            let limit = (self.phase / wave)
                .min(self.phase / pitch_rate)
                .min(POLE_FRACTION * self.phase * pole);
            let left = s1 - x;
            let h = super::super::transfer::step_length(limit, left);
            y = compose(&self.step(blade, p, i, &scale, x, h), &y);
            x = if h == left { s1 } else { x + h };
        }
        for (r, row) in y.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().take(STATES).enumerate() {
                *v *= scale[r] / scale[c];
            }
            row[STATES] *= scale[r];
        }
        y
    }

    /// One collocation step [x, x + h] in scaled variables: the stage
    /// slopes K_i = A_i (Y0 + h sum_j a_ij K_j) + b_i psi for the unit
    /// columns Y0 = I and psi = 1, as one dense system, then
    /// Y1 = Y0 + h sum_i b_i K_i.
    fn step(
        &self,
        blade: &CoupledBlade,
        p: &Problem,
        i: usize,
        scale: &[f64; STATES],
        x: f64,
        h: f64,
    ) -> P11 {
        let st = self.rule.len();
        let n = STATES * st;
        let stages: Vec<_> = self
            .rule
            .nodes
            .iter()
            .map(|c| p.scaled(blade, i, scale, x + c * h))
            .collect();
        let mut g = vec![0.0; n * n];
        let mut rhs = vec![0.0; n * COLUMNS];
        for (si, (a, b)) in stages.iter().enumerate() {
            for r in 0..STATES {
                let row = STATES * si + r;
                g[row * n + row] += 1.0;
                // Only A's nonzeros: an entry starts at +0 or 1, which
                // subtracting a zero product leaves bit for bit.
                for (q, arq) in a[r].iter().enumerate().filter(|(_, v)| **v != 0.0) {
                    for (sj, tab) in self.rule.tableau[si].iter().enumerate() {
                        g[row * n + STATES * sj + q] -= h * tab * arq;
                    }
                }
                rhs[row * COLUMNS..row * COLUMNS + STATES].copy_from_slice(&a[r]);
                rhs[row * COLUMNS + STATES] = b[r];
            }
        }
        solve_in_place(n, &mut g, &mut rhs);
        let mut y = identity();
        for (si, weight) in self.rule.weights.iter().enumerate() {
            for (r, yr) in y.iter_mut().enumerate() {
                let k = &rhs[(STATES * si + r) * COLUMNS..(STATES * si + r + 1) * COLUMNS];
                for (v, kc) in yr.iter_mut().zip(k) {
                    *v += h * weight * kc;
                }
            }
        }
        y
    }
}

/// The torsion section at x of interval `i` (the blade carries torsion).
fn section(blade: &CoupledBlade, i: usize, x: f64) -> TorsionSection {
    blade
        .torsion_in(i, x)
        .expect("the torsion transfer needs a blade with torsion")
}

/// System matrix A and hub load b at one point.
type Coefficients = ([[f64; STATES]; STATES], [f64; STATES]);

impl Problem {
    /// Largest local wave number at x in interval `i`, 1/m (module docs).
    fn wave_number(&self, blade: &CoupledBlade, i: usize, x: f64) -> f64 {
        let (lag, flap) = (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        let ei = lag.stiffness_at(x).min(flap.stiffness_at(x));
        let m = lag.mass_at(x);
        let t = self.omega_rot2 * lag.tension_per_omega2(self.r0, x);
        let w2 = (self.omega2 + self.omega_rot2).abs().max(self.omega2.abs());
        let s = section(blade, i, x);
        let cos2 = (2.0 * blade.pitch_in(i, x)).cos();
        let torsion = self.omega2 * s.polar - self.omega_rot2 * s.propeller * cos2;
        let coupling = self.omega_rot2 * m * s.mass_offset.abs() * (self.r0 + x);
        (m * w2 / ei)
            .powf(0.25)
            .max((t.max(0.0) / ei).sqrt())
            .max((torsion.abs() / s.rigidity).sqrt())
            .max((coupling / (s.rigidity * ei).sqrt()).sqrt())
    }

    /// A and b at x (module docs), unscaled.
    fn coefficients(&self, blade: &CoupledBlade, i: usize, x: f64) -> Coefficients {
        let (lag, flap): (&Interval, &Interval) =
            (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        let m = lag.mass_at(x);
        let r = self.r0 + x;
        let t = self.omega_rot2 * lag.tension_per_omega2(self.r0, x);
        let theta = blade.pitch_in(i, x);
        let (s, c) = theta.sin_cos();
        let sec = section(blade, i, x);
        let me = m * sec.mass_offset;
        let (w2, o2) = (self.omega2, self.omega_rot2);
        let compliance =
            rotor_frame_tensor(1.0 / lag.stiffness_at(x), 1.0 / flap.stiffness_at(x), theta);
        let mut a = [[0.0; STATES]; STATES];
        a[0][3] = 1.0;
        a[1][4] = 1.0;
        a[2][7] = 1.0 / sec.rigidity;
        a[3][5] = compliance[0][0];
        a[3][6] = compliance[0][1];
        a[4][5] = compliance[1][0];
        a[4][6] = compliance[1][1];
        a[5][8] = 1.0;
        a[5][3] = t;
        a[5][2] = -o2 * me * r * s;
        a[6][9] = 1.0;
        a[6][4] = t;
        a[6][2] = o2 * me * r * c;
        a[7][2] = o2 * sec.propeller * (2.0 * theta).cos() - w2 * sec.polar;
        a[7][3] = -o2 * me * r * s;
        a[7][4] = o2 * me * r * c;
        a[7][0] = (w2 + o2) * me * s;
        a[7][1] = -w2 * me * c;
        a[8][0] = (w2 + o2) * m;
        a[8][2] = -(w2 + o2) * me * s;
        a[9][1] = w2 * m;
        a[9][2] = w2 * me * c;
        let mut b = [0.0; STATES];
        b[7] = w2 * me * s * r;
        b[8] = w2 * m * r;
        (a, b)
    }

    /// A and b in the scaled variables y = diag(`scale`) y^.
    fn scaled(
        &self,
        blade: &CoupledBlade,
        i: usize,
        scale: &[f64; STATES],
        x: f64,
    ) -> Coefficients {
        let (mut a, mut b) = self.coefficients(blade, i, x);
        for (r, row) in a.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v *= scale[c] / scale[r];
            }
            b[r] /= scale[r];
        }
        (a, b)
    }
}

/// Solve G X = R in place by LU with partial pivoting (G n x n, R n x
/// `COLUMNS`, both row-major): `dense::lu_solve` on row slices, so that
/// the inner loops run without index checks. A zero pivot (a step far
/// beyond the stability region) leaves non-finite values that the caller
/// propagates.
fn solve_in_place(n: usize, g: &mut [f64], r: &mut [f64]) {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| g[i * n + k].abs().total_cmp(&g[j * n + k].abs()))
            .unwrap_or(k);
        if p != k {
            let (upper, lower) = g.split_at_mut(p * n);
            upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
            let (upper, lower) = r.split_at_mut(p * COLUMNS);
            upper[k * COLUMNS..(k + 1) * COLUMNS].swap_with_slice(&mut lower[..COLUMNS]);
        }
        let (top, rest) = g.split_at_mut((k + 1) * n);
        let (rtop, rrest) = r.split_at_mut((k + 1) * COLUMNS);
        let pivot_row = &top[k * n + k + 1..(k + 1) * n];
        let pivot_rhs = &rtop[k * COLUMNS..];
        let pivot = top[k * n + k];
        for (gi, ri) in rest
            .chunks_exact_mut(n)
            .zip(rrest.chunks_exact_mut(COLUMNS))
        {
            let f = gi[k] / pivot;
            if f == 0.0 {
                continue;
            }
            for (x, y) in gi[k + 1..].iter_mut().zip(pivot_row) {
                *x -= f * y;
            }
            for (x, y) in ri.iter_mut().zip(pivot_rhs) {
                *x -= f * y;
            }
        }
    }
    for k in (0..n).rev() {
        let (top, below) = r.split_at_mut((k + 1) * COLUMNS);
        let row = &mut top[k * COLUMNS..];
        for (f, rj) in g[k * n + k + 1..(k + 1) * n]
            .iter()
            .zip(below.chunks_exact(COLUMNS))
        {
            if *f != 0.0 {
                for (x, y) in row.iter_mut().zip(rj) {
                    *x -= f * y;
                }
            }
        }
        let d = g[k * n + k];
        for x in row.iter_mut() {
            *x /= d;
        }
    }
}

fn identity() -> P11 {
    std::array::from_fn(|r| std::array::from_fn(|c| if r == c { 1.0 } else { 0.0 }))
}

/// a after b for propagators with the implicit constant psi row.
fn compose(a: &P11, b: &P11) -> P11 {
    let mut c = [[0.0; COLUMNS]; STATES];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (k, bk) in b.iter().enumerate() {
            for (cij, bkj) in ci.iter_mut().zip(bk) {
                *cij += ai[k] * bkj;
            }
        }
        ci[STATES] += ai[STATES];
    }
    c
}

#[cfg(test)]
mod tests {
    use super::super::super::blade::Root;
    use super::super::fixtures::{blade, torsion_blade};
    use super::super::transfer::CoupledIntegrator;
    use super::*;

    const LAG: [f64; 3] = [4.0e6, 2.5e6, 1.0e6];
    const FLAP: [f64; 3] = [6.0e5, 3.0e5, 1.5e5];
    const OFFSET: [f64; 3] = [0.04, -0.02, 0.06];
    const PITCH: [[f64; 2]; 2] = [[0.35, 0.2], [0.2, -0.1]];

    /// (Omega, omega): static, low, high, imaginary.
    const CASES: [(f64, f64); 4] = [(0.0, 3.0), (27.0, 40.0), (27.0, 400.0), (10.0, 1e-3)];

    fn fixture(offset: [f64; 3]) -> CoupledBlade {
        let b = blade([LAG, FLAP], [Root::Clamped, Root::Clamped], PITCH);
        torsion_blade(b, offset, None)
    }

    /// Largest difference relative to each row's largest entry of `b`.
    fn rel(a: &TorsionTransfer, b: &TorsionTransfer) -> f64 {
        let mut worst: f64 = 0.0;
        for r in 0..STATES {
            let scale = b.matrix[r].iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for c in 0..STATES {
                worst = worst.max((a.matrix[r][c] - b.matrix[r][c]).abs() / scale);
            }
            worst = worst.max((a.load[r] - b.load[r]).abs() / b.load[r].abs().max(scale));
        }
        worst
    }

    /// e = 0: the 10-state transfer is the 8-state lag-flap transfer on
    /// (v, w, v', w', M_v, M_w, S_v, S_w) (condensed collocation, another
    /// implementation of the same method: 1e-12 of each row's largest
    /// entry), no coupling to the torsion pair, whose transfer is that of
    /// phi'' GJ-form with the closed-form check left to the spectrum tests.
    #[test]
    fn zero_offset_splits_into_lag_flap_and_torsion() {
        let b = fixture([0.0; 3]);
        let map = [0, 1, 3, 4, 5, 6, 8, 9];
        for (omega_rot, omega) in CASES {
            let t = TorsionIntegrator::default().transfer_squared(
                &b,
                omega_rot,
                omega * omega,
                0.0,
                5.0,
            );
            let c = CoupledIntegrator::default().transfer(&b, omega_rot, omega, 0.0, 5.0);
            let mut worst: f64 = 0.0;
            for (p, &rp) in map.iter().enumerate() {
                let scale = c.matrix[p].iter().fold(0.0f64, |s, v| s.max(v.abs()));
                for (q, &rq) in map.iter().enumerate() {
                    worst = worst.max((t.matrix[rp][rq] - c.matrix[p][q]).abs() / scale);
                }
                worst = worst.max((t.load[rp] - c.load[p]).abs() / c.load[p].abs().max(scale));
                assert_eq!(t.matrix[rp][2], 0.0);
                assert_eq!(t.matrix[rp][7], 0.0);
                assert_eq!(t.matrix[2][rp], 0.0);
                assert_eq!(t.matrix[7][rp], 0.0);
            }
            assert!(worst < 1e-12, "Omega {omega_rot} omega {omega}: {worst:e}");
        }
    }

    /// Phi^T J Phi = J for U1.G V2 - V1.G U2 (module docs), with pitch and
    /// offset; each entry relative to the sum of the magnitudes of its
    /// terms (the rounding scale).
    #[test]
    fn transfer_is_symplectic() {
        let b = fixture(OFFSET);
        let mut j = [[0.0; STATES]; STATES];
        for (d, g) in [1.0, 1.0, -1.0, -1.0, -1.0].iter().enumerate() {
            // Pairs (v, S_v), (w, S_w), (phi, Q), (v', M_v), (w', M_w).
            let partner = [8, 9, 7, 5, 6][d];
            j[d][partner] = *g;
            j[partner][d] = -g;
        }
        for (omega_rot, omega) in CASES {
            let phi = TorsionIntegrator::default()
                .transfer_squared(&b, omega_rot, omega * omega, 0.0, 5.0)
                .matrix;
            let mut worst: f64 = 0.0;
            for r in 0..STATES {
                for c in 0..STATES {
                    let (mut v, mut size) = (0.0, 0.0);
                    for p in 0..STATES {
                        for q in 0..STATES {
                            v += phi[p][r] * j[p][q] * phi[q][c];
                            size += (phi[p][r] * j[p][q] * phi[q][c]).abs();
                        }
                    }
                    worst = worst.max((v - j[r][c]).abs() / size.max(1.0));
                }
            }
            assert!(worst < 1e-12, "Omega {omega_rot} omega {omega}: {worst:e}");
        }
    }

    /// At the default stages and phase the transfer is converged to
    /// rounding: halving every step changes it by < 1e-12.
    #[test]
    fn step_halving_changes_nothing() {
        let b = fixture(OFFSET);
        let full = TorsionIntegrator::default();
        let half = TorsionIntegrator::new(DEFAULT_STAGES, 0.5 * DEFAULT_PHASE);
        for (omega_rot, omega) in CASES {
            let w2 = omega * omega;
            let e = rel(
                &full.transfer_squared(&b, omega_rot, w2, 0.0, 5.0),
                &half.transfer_squared(&b, omega_rot, w2, 0.0, 5.0),
            );
            assert!(e < 1e-12, "Omega {omega_rot} omega {omega}: {e:e}");
        }
    }
}
