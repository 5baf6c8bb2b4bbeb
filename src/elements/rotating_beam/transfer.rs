//! Rotating-beam field transfer over a span by Taylor series, with Gauss
//! collocation as an independent reference.
//!
//! The state y = (w, w', M, S), M = EI w'', S = (EI w'')' - T w', obeys the
//! first-order system (derivation in the module docs)
//!
//! ```text
//! w'    = w'              M' = S + T w'
//! (w')' = M / EI          S' = m Wf^2 w + m omega^2 (r0 + x) phi
//! ```
//!
//! with Wf^2 = [`Bending::effective_frequency_squared`] and the hub-rotation
//! load on the right (lag only; the hub rotation amplitude `phi` is carried
//! as a fifth, constant state). Over [x_a, x_b]: y(x_b) = Phi y(x_a) + p phi.
//!
//! # Method
//! Within a station interval m and EI are linear and T is cubic, so with
//! EI multiplying (w')' the system has polynomial coefficients and its
//! Taylor coefficients follow from an explicit recurrence (the Frobenius
//! series of the benchmarks' method A, restarted step by step in double
//! precision). Each step is summed until two successive terms fall below
//! 1e-17 of the sum, so the truncation error is below rounding; the step
//! only has to lie inside the radius of convergence with few terms:
//! h <= min(1.5 / k, EI / (3 |EI'|)), k = max((m Wf^2 / EI)^(1/4), sqrt(T / EI))
//! the largest local wave number (about 25 terms) and EI/|EI'| the distance
//! to the pole of 1/EI (at most 34 terms). Each step is computed in the
//! dimensionless variables of `Problem::taylor_step` (lengths in 1/k),
//! so no term overflows in any units and the fastest growing solution
//! gains at most e^1.5 per step.
//!
//! The exact transfer is symplectic for the energy-flux form
//! w1 S2 - w1' M2 + M1 w2' - S1 w2; the computed one is to rounding
//! (test `transfer_is_symplectic`), so the derived dynamic stiffness is
//! symmetric. The reference, [`Method::Collocation`], is the s-stage
//! Gauss-Legendre method (order 2s, also symplectic), integrated in a
//! variable in which 1/EI is regular; the two agree to 1e-13 (test
//! `taylor_agrees_with_collocation`), the collocation error falls at
//! order 2s under step halving (test `collocation_converges_at_order_2s`),
//! and halving the Taylor step changes the result by < 1e-14 (test
//! `taylor_is_step_independent`).

use super::blade::{Bending, Blade, Interval};
use super::dense::lu_solve;
use super::gauss::GaussRule;
use std::sync::OnceLock;

/// Transfer over a span: y(x_b) = `matrix` y(x_a) + `load` phi.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldTransfer {
    /// 4x4 field transfer matrix Phi for the state (w, w', M, S).
    pub matrix: [[f64; 4]; 4],
    /// State at x_b from a zero state at x_a and unit hub rotation phi = 1
    /// (lag only; zero for flap).
    pub load: [f64; 4],
}

/// Integration scheme of a [`FieldIntegrator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Taylor (power) series in each step, summed to rounding.
    Taylor,
    /// Gauss-Legendre collocation with `stages` points, order 2 `stages`
    /// (implicit, fixed order: a slower independent reference).
    Collocation {
        /// Stages s.
        stages: usize,
    },
}

/// The integrator: a scheme and its largest step.
#[derive(Clone, Debug)]
pub struct FieldIntegrator {
    method: Method,
    rule: GaussRule,
    phase: f64,
}

/// Default largest k h per step of the Taylor method.
pub const DEFAULT_PHASE: f64 = 1.5;

/// Largest Taylor step as a fraction of the distance to the pole of 1/EI
/// (the series then converges at least like (1/3)^n).
const POLE_FRACTION: f64 = 1.0 / 3.0;

/// Highest Taylor order; not reached within the step limits above.
const MAX_ORDER: usize = 90;

type M5 = [[f64; 5]; 5];

impl Default for FieldIntegrator {
    fn default() -> Self {
        FieldIntegrator::new(Method::Taylor, DEFAULT_PHASE)
    }
}

impl FieldIntegrator {
    /// An integrator using `method` with steps of at most `phase` radians
    /// of local wave-number phase k h (for collocation also at most `phase`
    /// change of ln EI per step).
    pub fn new(method: Method, phase: f64) -> Self {
        let points = match method {
            Method::Taylor => 1,
            Method::Collocation { stages } => stages.max(1),
        };
        FieldIntegrator {
            method,
            rule: GaussRule::new(points),
            phase: phase.max(1e-6),
        }
    }

    /// A shared default integrator (Taylor, phase 1.5).
    pub fn shared() -> &'static FieldIntegrator {
        static SHARED: OnceLock<FieldIntegrator> = OnceLock::new();
        SHARED.get_or_init(FieldIntegrator::default)
    }

    /// Transfer of `blade` over [x_a, x_b] (m from the root, x_a <= x_b) at
    /// frequency `omega` and rotor speed `omega_rot` (rad/s). Spans crossing
    /// stations are split at them.
    pub fn transfer(
        &self,
        blade: &Blade,
        bending: Bending,
        omega_rot: f64,
        omega: f64,
        x_a: f64,
        x_b: f64,
    ) -> FieldTransfer {
        self.transfer_squared(blade, bending, omega_rot, omega * omega, x_a, x_b)
    }

    /// [`FieldIntegrator::transfer`] at omega^2 = `omega2`. The equations hold
    /// omega only as omega^2; a negative `omega2` (imaginary frequency) is
    /// allowed and serves difference quotients in omega^2 about 0.
    pub fn transfer_squared(
        &self,
        blade: &Blade,
        bending: Bending,
        omega_rot: f64,
        omega2: f64,
        x_a: f64,
        x_b: f64,
    ) -> FieldTransfer {
        let problem = Problem::new(blade, bending, omega_rot, omega2);
        self.propagate(blade, &problem, x_a, x_b)
    }

    /// [`FieldIntegrator::transfer_squared`] without the hub-rotation load
    /// (`load` zero): the matrix is the same to the last bit, and a lag
    /// step then sums four columns instead of five. For the held-hub
    /// frequency equation, which does not read the load.
    pub fn transfer_squared_unloaded(
        &self,
        blade: &Blade,
        bending: Bending,
        omega_rot: f64,
        omega2: f64,
        x_a: f64,
        x_b: f64,
    ) -> FieldTransfer {
        let problem = Problem {
            load2: 0.0,
            ..Problem::new(blade, bending, omega_rot, omega2)
        };
        self.propagate(blade, &problem, x_a, x_b)
    }

    /// Transfer of `problem` over [x_a, x_b], split at the stations.
    fn propagate(&self, blade: &Blade, problem: &Problem, x_a: f64, x_b: f64) -> FieldTransfer {
        let mut total = identity();
        let first = blade.interval_index(x_a);
        let last = blade.interval_index(x_b);
        for iv in &blade.intervals()[first..=last] {
            let s0 = x_a.max(iv.x0);
            let s1 = x_b.min(iv.x1);
            if s1 > s0 {
                let p = match self.method {
                    Method::Taylor => self.taylor_span(problem, iv, s0, s1),
                    Method::Collocation { .. } => self.collocation_span(problem, iv, s0, s1),
                };
                total = mul5(&p, &total);
            }
        }
        let mut out = FieldTransfer {
            matrix: [[0.0; 4]; 4],
            load: [0.0; 4],
        };
        for (p, row) in total.iter().take(4).enumerate() {
            out.matrix[p].copy_from_slice(&row[..4]);
            out.load[p] = row[4];
        }
        out
    }

    /// Physical propagator over [s0, s1] (inside one interval) by Taylor steps.
    fn taylor_span(&self, p: &Problem, iv: &Interval, s0: f64, s1: f64) -> M5 {
        let span = s1 - s0;
        let k = p
            .wave_number(iv, s0)
            .max(p.wave_number(iv, s1))
            .max(1.0 / span);
        let slope = (iv.stiffness[1] - iv.stiffness[0]) / iv.length();
        let mut total = identity();
        let mut x = s0;
        while x < s1 {
            let pole = if slope == 0.0 {
                f64::INFINITY
            } else {
                iv.stiffness_at(x) / slope.abs()
            };
            let limit = (self.phase / k).min(POLE_FRACTION * pole);
            let left = s1 - x;
            let h = step_length(limit, left);
            total = mul5(&p.taylor_step(iv, x, h, k), &total);
            x = if h == left { s1 } else { x + h };
        }
        total
    }

    /// Physical propagator over [s0, s1] by Gauss collocation, integrated in
    /// u in [0, 1] with EI(x(u)) geometric in u (see [`Map`]).
    fn collocation_span(&self, p: &Problem, iv: &Interval, s0: f64, s1: f64) -> M5 {
        let span = s1 - s0;
        let k = p
            .wave_number(iv, s0)
            .max(p.wave_number(iv, s1))
            .max(1.0 / span);
        let (e0, e1) = (iv.stiffness_at(s0), iv.stiffness_at(s1));
        let map = Map {
            s0,
            span,
            log_ratio: (e1 / e0).ln(),
        };
        let n = ((k * span / self.phase).ceil())
            .max((map.log_ratio.abs() / self.phase).ceil())
            .max(1.0) as usize;
        let ei = iv.stiffness_at(0.5 * (s0 + s1));
        // y = diag(scale) y_hat, phi unscaled.
        let scale = [1.0, k, ei * k * k, ei * k * k * k, 1.0];
        let h = 1.0 / n as f64;
        let mut y = identity();
        for step in 0..n {
            let e = self.collocation_step(p, iv, &map, &scale, step as f64 * h, h);
            y = mul5(&e, &y);
        }
        for (r, row) in y.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v *= scale[r] / scale[c];
            }
        }
        y
    }

    /// One Gauss collocation step in u: E = I + h sum_i b_i K_i with
    /// (I - h a (x) A) K = [A_i]_i, A_i = S^-1 A(x(u_i)) S dx/du.
    fn collocation_step(
        &self,
        p: &Problem,
        iv: &Interval,
        map: &Map,
        scale: &[f64; 5],
        u: f64,
        h: f64,
    ) -> M5 {
        let st = self.rule.len();
        let dim = 5 * st;
        let a: Vec<M5> = self
            .rule
            .nodes
            .iter()
            .map(|c| {
                let (x, dxdu) = map.at(u + c * h);
                let mut m = p.scaled_matrix(iv, scale, x);
                m.iter_mut().flatten().for_each(|v| *v *= dxdu);
                m
            })
            .collect();
        let mut g = vec![0.0; dim * dim];
        let mut rhs = vec![0.0; dim * 5];
        for i in 0..st {
            for j in 0..st {
                let f = h * self.rule.tableau[i][j];
                for r in 0..5 {
                    for c in 0..5 {
                        g[(5 * i + r) * dim + 5 * j + c] = -f * a[i][r][c];
                    }
                }
            }
            for r in 0..5 {
                g[(5 * i + r) * dim + 5 * i + r] += 1.0;
                rhs[(5 * i + r) * 5..(5 * i + r) * 5 + 5].copy_from_slice(&a[i][r]);
            }
        }
        lu_solve(dim, &mut g, &mut rhs, 5);
        let mut e = identity();
        for i in 0..st {
            let w = h * self.rule.weights[i];
            // Row 4 (phi) of every stage is zero: phi is constant.
            for r in 0..4 {
                for c in 0..5 {
                    e[r][c] += w * rhs[(5 * i + r) * 5 + c];
                }
            }
        }
        e
    }
}

/// Transfer with the shared default integrator; see [`FieldIntegrator::transfer`].
pub fn field_transfer(
    blade: &Blade,
    bending: Bending,
    omega_rot: f64,
    omega: f64,
    x_a: f64,
    x_b: f64,
) -> FieldTransfer {
    FieldIntegrator::shared().transfer(blade, bending, omega_rot, omega, x_a, x_b)
}

/// x(u) on [s0, s0 + span] with EI geometric in u:
/// x = s0 + span expm1(u l) / expm1(l), l = ln(EI(s1)/EI(s0)) (linear if l = 0).
/// Then (1/EI) dx/du is constant and the other coefficients are entire in u.
struct Map {
    s0: f64,
    span: f64,
    log_ratio: f64,
}

impl Map {
    /// (x, dx/du) at u.
    fn at(&self, u: f64) -> (f64, f64) {
        let l = self.log_ratio;
        if l == 0.0 {
            return (self.s0 + u * self.span, self.span);
        }
        let d = l.exp_m1();
        (
            self.s0 + self.span * (u * l).exp_m1() / d,
            self.span * l * (u * l).exp() / d,
        )
    }
}

/// Frequency-dependent constants of the field equations.
struct Problem {
    r0: f64,
    omega_rot2: f64,
    /// Wf^2, multiplying m w in S'.
    wf2: f64,
    /// omega^2 for the hub load (lag), 0 for flap.
    load2: f64,
}

impl Problem {
    fn new(blade: &Blade, bending: Bending, omega_rot: f64, omega2: f64) -> Self {
        let omega_rot2 = omega_rot * omega_rot;
        let (wf2, load2) = match bending {
            Bending::Flap => (omega2, 0.0),
            Bending::Lag => (omega2 + omega_rot2, omega2),
        };
        Problem {
            r0: blade.root_radius(),
            omega_rot2,
            wf2,
            load2,
        }
    }

    /// Largest local wave number at x, 1/m.
    fn wave_number(&self, iv: &Interval, x: f64) -> f64 {
        let ei = iv.stiffness_at(x);
        let t = self.omega_rot2 * iv.tension_per_omega2(self.r0, x);
        (iv.mass_at(x) * self.wf2.abs() / ei)
            .powf(0.25)
            .max((t.max(0.0) / ei).sqrt())
    }

    /// Physical propagator of one Taylor step [x, x + h] inside `iv`.
    ///
    /// Dimensionless form, l = 1/k, sigma = (x' - x)/h in [0, 1], H = h/l,
    /// EI0 = EI(x): w = l w^, M = (EI0/l) M^, S = (EI0/l^2) S^, and
    ///
    /// ```text
    /// dw^/ds = H th          e(s) dth/ds = H M^         e = EI/EI0 = 1 + e1 s
    /// dM^/ds = H (S^ + t(s) th)                          t = T l^2/EI0 (cubic)
    /// dS^/ds = H (u(s) w^ + b(s) phi)                    u = Wf^2 m l^4/EI0 (linear),
    ///                                                    b = omega^2 m (r0+x) l^3/EI0 (quadratic)
    /// ```
    ///
    /// Powers of s give (n+1) c_{n+1} explicitly from c_n .. c_{n-3}.
    fn taylor_step(&self, iv: &Interval, x: f64, h: f64, k: f64) -> M5 {
        let l = 1.0 / k;
        let big_h = h / l;
        let ei0 = iv.stiffness_at(x);
        let len = iv.length();
        let dei = (iv.stiffness[1] - iv.stiffness[0]) / len;
        let dm = (iv.mass[1] - iv.mass[0]) / len;
        let m0 = iv.mass_at(x);
        let r = self.r0 + x;
        let e1 = dei * h / ei0;
        // T' = -W^2 m (r0+x), T'' = -W^2 (m' (r0+x) + m), T''' = -2 W^2 m' (W: rotor speed).
        let ts = self.omega_rot2 * l * l / ei0;
        let tp = [
            ts * iv.tension_per_omega2(self.r0, x),
            -ts * m0 * r * h,
            -ts * (dm * r + m0) * h * h / 2.0,
            -ts * dm * h * h * h / 3.0,
        ];
        let us = self.wf2 * l.powi(4) / ei0;
        let up = [us * m0, us * dm * h];
        let bs = self.load2 * l.powi(3) / ei0;
        let bp = [bs * m0 * r, bs * (m0 + dm * r) * h, bs * dm * h * h];
        let step = Step {
            big_h,
            e1,
            tension: tp,
            inertia: up,
            load: bp,
        };
        let mut out = [[0.0; 5]; 5];
        // Columns (w, th, M, S, phi) of the propagator, two at a time (the
        // state of a pair fits the vector registers); the phi column is
        // zero unless the step is loaded (lag).
        for first in [0, 2] {
            let pair = step.columns::<2>(first);
            for (row, s) in out.iter_mut().zip(pair) {
                row[first..first + 2].copy_from_slice(&s);
            }
        }
        if self.load2 != 0.0 {
            let phi = step.columns::<1>(4);
            for (row, s) in out.iter_mut().zip(phi) {
                row[4] = s[0];
            }
        }
        out[4][4] = 1.0;
        // y = diag(s) y^, s = (l, 1, EI0/l, EI0/l^2, 1).
        let s = [l, 1.0, ei0 / l, ei0 / (l * l), 1.0];
        for (q, row) in out.iter_mut().enumerate() {
            for (col, v) in row.iter_mut().enumerate() {
                *v *= s[q] / s[col];
            }
        }
        out
    }

    /// Augmented system matrix S^-1 A S at x (row 4 zero: phi is constant).
    fn scaled_matrix(&self, iv: &Interval, s: &[f64; 5], x: f64) -> M5 {
        let m = iv.mass_at(x);
        let ei = iv.stiffness_at(x);
        let t = self.omega_rot2 * iv.tension_per_omega2(self.r0, x);
        let mut a = [[0.0; 5]; 5];
        a[0][1] = s[1] / s[0];
        a[1][2] = s[2] / (ei * s[1]);
        a[2][1] = t * s[1] / s[2];
        a[2][3] = s[3] / s[2];
        a[3][0] = m * self.wf2 * s[0] / s[3];
        a[3][4] = m * self.load2 * (self.r0 + x) * s[4] / s[3];
        a
    }
}

/// Dimensionless coefficients of one Taylor step (see `Problem::taylor_step`):
/// dw^/ds = H th, e(s) dth/ds = H M^, dM^/ds = H (S^ + t(s) th),
/// dS^/ds = H (u(s) w^ + b(s) phi).
struct Step {
    /// H = h k.
    big_h: f64,
    /// e(s) = 1 + e1 s.
    e1: f64,
    /// t(s) by powers of s.
    tension: [f64; 4],
    /// u(s) by powers of s.
    inertia: [f64; 2],
    /// b(s) by powers of s.
    load: [f64; 3],
}

impl Step {
    /// The sums over [0, 1] of the `L` columns `first..first + L` of the
    /// propagator (rows w^, th, M^, S^; column q < 4 started from the unit
    /// state q, column 4 from phi = 1), advanced together (the recurrence
    /// is the same for each) so that the order loop and its bookkeeping
    /// are shared and the lanes vectorise. Each column stops adding terms
    /// once two in a row fall below 1e-17 of its sum (a single one can be
    /// a zero of an odd/even pattern).
    fn columns<const L: usize>(&self, first: usize) -> [[f64; L]; 4] {
        let [t0, t1, t2, t3] = self.tension;
        let [u0, u1] = self.inertia;
        let h = self.big_h;
        // Current coefficient c_n by row and column; history of th (n-1..n-3) and w (n-1).
        let mut c = [[0.0; L]; 4];
        for j in 0..L {
            if first + j < 4 {
                c[first + j][j] = 1.0;
            }
        }
        // The lane of phi, if any: the only one the hub-rotation load drives.
        let loaded = (first..first + L).position(|col| col == 4);
        let mut sum = c;
        let mut th_hist = [[0.0; L]; 3];
        let mut w_prev = [0.0; L];
        // Consecutive small terms of each column (a count kept as a number to vectorise).
        let mut small = [0.0f64; L];
        let mut active = [1.0; L];
        for n in 0..MAX_ORDER {
            // The same operations, in the same order, as one column at a time.
            let d = n as f64 + 1.0;
            let en = self.e1 * n as f64;
            let mut load = [0.0; L];
            if let Some(j) = loaded {
                load[j] = self.load.get(n).copied().unwrap_or(0.0);
            }
            let mut next = [[0.0; L]; 4];
            for j in 0..L {
                let tension =
                    t0 * c[1][j] + t1 * th_hist[0][j] + t2 * th_hist[1][j] + t3 * th_hist[2][j];
                next[0][j] = h * c[1][j] / d;
                next[1][j] = (h * c[2][j] - en * c[1][j]) / d;
                next[2][j] = h * (c[3][j] + tension) / d;
                next[3][j] = h * (u0 * c[0][j] + u1 * w_prev[j] + load[j]) / d;
            }
            th_hist = [c[1], th_hist[0], th_hist[1]];
            w_prev = c[0];
            c = next;
            for q in 0..4 {
                for j in 0..L {
                    sum[q][j] += active[j] * c[q][j];
                }
            }
            if n < 3 {
                continue;
            }
            // Lane-wise and branch-free, so that the check vectorises too.
            let mut size = [0.0f64; L];
            let mut total = [0.0f64; L];
            for q in 0..4 {
                for j in 0..L {
                    size[j] = larger(size[j], c[q][j].abs());
                    total[j] = larger(total[j], sum[q][j].abs());
                }
            }
            let mut done = true;
            for j in 0..L {
                let is_small = if size[j] <= 1e-17 * total[j] {
                    1.0
                } else {
                    0.0
                };
                small[j] = (small[j] + 1.0) * is_small;
                active[j] *= if small[j] >= 2.0 { 0.0 } else { 1.0 };
                done &= active[j] == 0.0;
            }
            if done {
                break;
            }
        }
        sum
    }
}

/// max(a, b) for numbers (one vector instruction; `f64::max` adds NaN handling).
#[inline]
fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

fn identity() -> M5 {
    let mut e = [[0.0; 5]; 5];
    for (i, row) in e.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    e
}

/// Product of two augmented propagators, both with last row (0, 0, 0, 0, 1)
/// (phi is constant): that row is not multiplied out, and the products
/// are summed in the order of the full 5x5 product.
fn mul5(a: &M5, b: &M5) -> M5 {
    debug_assert!(a[4] == [0.0, 0.0, 0.0, 0.0, 1.0] && b[4] == a[4]);
    let mut c = [[0.0; 5]; 5];
    for (ci, ai) in c.iter_mut().zip(a).take(4) {
        for (k, bk) in b.iter().enumerate().take(4) {
            for (cij, bkj) in ci.iter_mut().zip(bk) {
                *cij += ai[k] * bkj;
            }
        }
        ci[4] += ai[4];
    }
    c[4][4] = 1.0;
    c
}

/// The next step over `left` (m) with at most `limit` (m) per step: the
/// rest in one step when it fits, two equal halves when it fits in two,
/// rather than a long step and a sliver.
pub(super) fn step_length(limit: f64, left: f64) -> f64 {
    if limit >= left {
        left
    } else if 2.0 * limit >= left {
        0.5 * left
    } else {
        limit
    }
}

#[cfg(test)]
mod tests {
    use super::super::blade::{Root, Station};
    use super::*;

    /// EI 1 -> 0.5 -> 0.2, m 1 -> 0.7 -> 0.3, hub radius 0.1: a strong taper.
    fn tapered() -> Blade {
        let st = |radius, mass, stiffness| Station {
            radius,
            mass,
            stiffness,
        };
        Blade::new(
            &[st(0.1, 1.0, 1.0), st(0.6, 0.7, 0.5), st(1.1, 0.3, 0.2)],
            Root::Clamped,
        )
        .unwrap()
    }

    /// Largest difference, relative to each row's largest entry.
    fn rel(a: &FieldTransfer, b: &FieldTransfer) -> f64 {
        let mut worst: f64 = 0.0;
        for r in 0..4 {
            let scale: f64 = b.matrix[r].iter().map(|v| v.abs()).fold(0.0, f64::max);
            for c in 0..4 {
                worst = worst.max((a.matrix[r][c] - b.matrix[r][c]).abs() / scale);
            }
            worst = worst.max((a.load[r] - b.load[r]).abs() / b.load[r].abs().max(scale));
        }
        worst
    }

    const CASES: [(Bending, f64, f64); 5] = [
        (Bending::Flap, 0.0, 3.0),
        (Bending::Flap, 12.0, 40.0),
        (Bending::Lag, 12.0, 220.0),
        (Bending::Lag, 4.0, 0.0),
        (Bending::Lag, 10.0, 1e-3),
    ];

    /// Non-rotating uniform beam: the closed form (Krylov functions),
    /// beta^4 = m omega^2 / EI.
    #[test]
    fn uniform_nonrotating_matches_closed_form() {
        let (m, ei, l) = (2.0, 3.0, 1.7);
        let blade = Blade::uniform(0.0, l, m, ei, Root::Clamped).unwrap();
        let omega = 9.0;
        let t = field_transfer(&blade, Bending::Flap, 0.0, omega, 0.0, l);
        let beta = (m * omega * omega / ei).powf(0.25);
        let z = beta * l;
        let expect = [
            0.5 * (z.cosh() + z.cos()),
            0.5 * (z.sinh() + z.sin()) / beta,
            0.5 * (z.cosh() - z.cos()) / (beta * beta) / ei,
            0.5 * (z.sinh() - z.sin()) / beta.powi(3) / ei,
        ];
        for (q, e) in expect.iter().enumerate() {
            assert!(
                (t.matrix[0][q] - e).abs() < 1e-14 * e.abs().max(1.0),
                "q={q}"
            );
        }
    }

    /// Krylov functions of z: (cosh + cos, sinh + sin, cosh - cos, sinh - sin) / 2.
    fn krylov(z: f64) -> [f64; 4] {
        [
            0.5 * (z.cosh() + z.cos()),
            0.5 * (z.sinh() + z.sin()),
            0.5 * (z.cosh() - z.cos()),
            0.5 * (z.sinh() - z.sin()),
        ]
    }

    /// The whole transfer (every column, computed in pairs, and the hub
    /// load, computed alone) of a non-rotating uniform beam against the
    /// closed form. With beta^4 = m omega^2 / EI, K_i' = beta K_(i-1)
    /// (cyclic): row w is (K1, K2/beta, K3/(beta^2 EI), K4/(beta^3 EI)),
    /// the other rows are its derivatives times (1, EI, EI). The load:
    /// u = w + (r0 + x) phi obeys the free equation, so from a zero state
    /// at 0 the load is Phi (r0, 1, 0, 0) - (r0 + x, 1, 0, 0) in lag and
    /// zero in flap (no hub load). Tolerance 1e-13 of each row's largest
    /// entry: the Taylor sums are exact to rounding (a few ulps over the
    /// ~10 steps here, entries up to cosh(4.6) ~ 50).
    #[test]
    fn uniform_nonrotating_transfer_and_load_match_closed_form() {
        let (r0, m, ei, l, omega) = (0.4, 2.0, 3.0, 1.7, 9.0);
        let blade = Blade::uniform(r0, l, m, ei, Root::Clamped).unwrap();
        let beta = (m * omega * omega / ei).powf(0.25);
        let [k1, k2, k3, k4] = krylov(beta * l);
        let b = beta;
        let expect = [
            [k1, k2 / b, k3 / (b * b * ei), k4 / (b * b * b * ei)],
            [b * k4, k1, k2 / (b * ei), k3 / (b * b * ei)],
            [ei * b * b * k3, ei * b * k4, k1, k2 / b],
            [ei * b * b * b * k2, ei * b * b * k3, b * k4, k1],
        ];
        let close = |got: &[f64; 4], want: &[f64; 4], what: &str| {
            let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for q in 0..4 {
                assert!(
                    (got[q] - want[q]).abs() <= 1e-13 * scale,
                    "{what}[{q}]: {} against {}",
                    got[q],
                    want[q]
                );
            }
        };
        for bending in [Bending::Flap, Bending::Lag] {
            let t = field_transfer(&blade, bending, 0.0, omega, 0.0, l);
            for (p, row) in expect.iter().enumerate() {
                close(&t.matrix[p], row, &format!("{bending:?} row {p}"));
            }
            let load = match bending {
                Bending::Flap => [0.0; 4],
                Bending::Lag => {
                    let rows = expect.map(|row| r0 * row[0] + row[1]);
                    [rows[0] - (r0 + l), rows[1] - 1.0, rows[2], rows[3]]
                }
            };
            let scale = [r0 + l, 1.0, ei * b * b, ei * b * b * b];
            for q in 0..4 {
                assert!(
                    (t.load[q] - load[q]).abs() <= 1e-13 * scale[q] * k1,
                    "{bending:?} load[{q}]: {} against {}",
                    t.load[q],
                    load[q]
                );
            }
        }
    }

    /// Without the hub load a transfer keeps its matrix to the last bit
    /// (the load column is summed in its own lane) and has no load.
    #[test]
    fn unloaded_transfer_keeps_the_matrix() {
        let integrator = FieldIntegrator::default();
        for (bending, omega_rot, omega) in CASES {
            let w2 = omega * omega;
            let full = integrator.transfer_squared(&tapered(), bending, omega_rot, w2, 0.0, 1.0);
            let held =
                integrator.transfer_squared_unloaded(&tapered(), bending, omega_rot, w2, 0.0, 1.0);
            assert_eq!(held.matrix, full.matrix, "{bending:?} {omega_rot} {omega}");
            assert_eq!(held.load, [0.0; 4]);
        }
    }

    /// Phi^T J Phi = J for the energy-flux form.
    #[test]
    fn transfer_is_symplectic() {
        let j = [
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
        ];
        for (bending, omega_rot, omega) in CASES {
            let phi = field_transfer(&tapered(), bending, omega_rot, omega, 0.0, 1.0).matrix;
            let mut worst: f64 = 0.0;
            for r in 0..4 {
                for c in 0..4 {
                    let mut v = 0.0;
                    for p in 0..4 {
                        for q in 0..4 {
                            v += phi[p][r] * j[p][q] * phi[q][c];
                        }
                    }
                    let scale: f64 = (0..4).map(|p| phi[p][r].abs()).sum::<f64>()
                        * (0..4).map(|q| phi[q][c].abs()).sum::<f64>();
                    worst = worst.max((v - j[r][c]).abs() / scale);
                }
            }
            assert!(worst < 1e-14, "{bending:?} {omega_rot} {omega}: {worst:e}");
        }
    }

    /// Collocation error falls by 2^(2s) under step halving (s = 2, 3).
    #[test]
    fn collocation_converges_at_order_2s() {
        let blade = tapered();
        let reference = field_transfer(&blade, Bending::Lag, 8.0, 40.0, 0.0, 1.0);
        for s in [2usize, 3] {
            let err = |phase| {
                let t = FieldIntegrator::new(Method::Collocation { stages: s }, phase);
                rel(
                    &t.transfer(&blade, Bending::Lag, 8.0, 40.0, 0.0, 1.0),
                    &reference,
                )
            };
            let (e1, e2) = (err(0.5), err(0.25));
            let rate = (e1 / e2).log2();
            assert!(
                (rate - 2.0 * s as f64).abs() < 0.5,
                "s={s}: {e1:e} {e2:e} rate {rate}"
            );
        }
    }

    /// The Taylor transfer against order-16 collocation, on a strong taper
    /// up to the fifth flap frequency at lambda = 12 and at omega -> 0.
    #[test]
    fn taylor_agrees_with_collocation() {
        let blade = tapered();
        let oracle = FieldIntegrator::new(Method::Collocation { stages: 8 }, 0.1);
        for (bending, omega_rot, omega) in CASES {
            let a = field_transfer(&blade, bending, omega_rot, omega, 0.0, 1.0);
            let b = oracle.transfer(&blade, bending, omega_rot, omega, 0.0, 1.0);
            let e = rel(&a, &b);
            assert!(e < 1e-13, "{bending:?} {omega_rot} {omega}: {e:e}");
        }
    }

    /// Summed to rounding: halving the Taylor step changes nothing beyond 1e-14.
    #[test]
    fn taylor_is_step_independent() {
        let blade = tapered();
        for (bending, omega_rot, omega) in CASES {
            let a = FieldIntegrator::new(Method::Taylor, 1.5)
                .transfer(&blade, bending, omega_rot, omega, 0.0, 1.0);
            let b = FieldIntegrator::new(Method::Taylor, 0.75)
                .transfer(&blade, bending, omega_rot, omega, 0.0, 1.0);
            let e = rel(&a, &b);
            assert!(e < 1e-14, "{bending:?} {omega_rot} {omega}: {e:e}");
        }
    }
}
