//! Field transfer of a pitched blade: the 8-state coupled lag-flap system
//! integrated over a span by Gauss-Legendre collocation.
//!
//! # State and equations
//! u = (v, w) (lag, flap), E(x) the rotor-frame stiffness tensor of
//! [`CoupledBlade::tensor_in`]. With M = E u'' (2-vector moment) and
//! S = M' - T u' (the shear conjugate to u), the field equations
//! (E u'')'' - (T u')' = m W u + [m omega^2 (r0 + x) phi, 0],
//! W = diag(omega^2 + Omega^2, omega^2), read as the first-order system
//!
//! ```text
//! u'    = u'               M' = S + T u'
//! (u')' = E^-1 M           S' = m W u + (m omega^2 (r0 + x) phi, 0)
//! ```
//!
//! State order y = (v, w, v', w', M_v, M_w, S_v, S_w): the first four are
//! the displacements U = (u, u'), the last four the loads V = (M, S). At
//! theta = 0, E is diagonal and the system splits into the scalar lag
//! states (0, 2, 4, 6) and flap states (1, 3, 5, 7) of `transfer.rs`.
//! E^-1 = R diag(1/EI_lag, 1/EI_flap) R^T is the rotated tensor of the
//! compliances. For two solutions (hub held),
//!
//! ```text
//! d/dx (u1.S2 - u1'.M2 + M1.u2' - S1.u2)
//!   = u1'.S2 + u1.m W u2 - (E^-1 M1).M2 - u1'.(S2 + T u2')
//!     + (S1 + T u1').u2' + M1.E^-1 M2 - m W u1.u2 - S1.u2' = 0
//! ```
//!
//! term by term, because E^-1 and W are symmetric (T is a scalar): the
//! transfer is symplectic for that form.
//!
//! # Method
//! theta is linear in x, so E^-1 holds cos and sin of a linear function
//! and the Taylor recurrence of the scalar transfer does not close. The
//! coefficients are entire in x except for the poles of 1/EI_lag and
//! 1/EI_flap (EI linear), so the s-stage Gauss-Legendre collocation
//! method (order 2s, A-stable and symplectic: it keeps every quadratic
//! invariant of a linear system) converges at its full order once the step
//! resolves every scale: h k <= phase with k the largest local wave number
//! (below), at most `phase` change of theta per step, and a step at most
//! 0.25 `phase` of the distance to the nearer pole of 1/EI_lag, 1/EI_flap
//! (5.3 steps at the default phase; the steps shrink towards a pole as in
//! the Taylor steps of `transfer.rs`). The s-stage method is the (s, s) Pade approximant of exp(z) on
//! constant coefficients, with a local error of
//! (s!)^2 / ((2s)! (2s + 1)!) z^(2s+1): for s = 6 and z = 0.75 that is
//! 4e-15 per step, below the rounding of the step itself, so the
//! defaults (`DEFAULT_STAGES`, `DEFAULT_PHASE`) give the transfer to
//! rounding (test `step_halving_changes_nothing`).
//!
//! Each step works in scaled variables
//! y = diag(1, 1, k, k, E0 k^2, E0 k^2, E0 k^3, E0 k^3) y^ (E0 the
//! geometric mean of the principal stiffnesses at the span middle, k the
//! wave number or 1/span if larger: the floor scales only the variables,
//! so a short span of small wave number is one step), in
//! which the system reads u' = P p, p' = C M, M' = T p + Q S,
//! S' = W u + b phi with the constants P = Q = k and the scaled E^-1 (C),
//! T, m W and load (b) all O(1), so that no elimination loses digits to
//! units.
//!
//! # Condensed stage equations
//! The s stage values Y_i = Y_0 + h sum_j a_ij Y'_j of the Gauss method
//! would make a dense 8s x 8s system. Stacking each block over the stages
//! (Ah = h a (x) I2; Cd, Td, Wd block-diagonal over the stages; B the
//! stacked load), the stage equations are
//!
//! ```text
//! U = U0 + P Ah p             S = S0 + Ah (Wd U + B)
//! M = M0 + Ah (Td p + Q S)    p = p0 + Ah Cd M
//! ```
//!
//! and substituting the first three into the last leaves 2s equations for
//! the slopes alone:
//!
//! ```text
//! [I - Ah Cd (Ah Td + P Q Ah Ah Wd Ah)] p = p0 + Ah Cd (M0 + Q Ah (S0 + Ah (Wd U0 + B)))
//! ```
//!
//! (12 x 12 for s = 6, with the 8 unit states and phi as 9 right-hand
//! sides). U, S and M follow, and the step is Y_0 + h sum_i b_i Y'_i. This
//! is the same collocation solution, found by block elimination: a
//! singular reduced matrix would mean a singular full one (a step beyond
//! the stability region, excluded by k h <= phase). It cut the cost of a
//! hub contribution from 5.2e6 to 1.8e6 instructions (BENCHMARKS.md).
//!
//! The reduced matrix is built from its structure: Td and Wd are diagonal
//! and a (x) I2 acts on v and w alike, so G_de = d_de I - h a diag(C_de) N_e
//! with the s x s N_e = h a diag(T) + P Q h^3 a^2 diag(W_e) a. The
//! right-hand sides are built column by column from the unit inputs
//! (constant over the stages), and the step follows from the slopes
//! alone: sum_j b_j W_j U_j through the weights b W a, sum_j b_j S_j
//! through b a, and h sum_j b_j C_j M_j = sum_j beta_j (p_j - p0) with
//! beta = b a^-1 (the slope equation p = p0 + Ah Cd M), so no other stage
//! value is formed. Fixed-size arrays keep the step off the heap.
//!
//! Local wave number: k = max((m max(|omega^2 + Omega^2|, |omega^2|) /
//! EI_min)^(1/4), sqrt(T / EI_min)), EI_min = min(EI_lag, EI_flap): the
//! largest root of det(E s^4 - T s^2 - m W) = 0 is at most about that.

use super::super::blade::Interval;
use super::super::dense::lu_solve;
use super::super::gauss::GaussRule;
use super::CoupledBlade;

/// Transfer over a span: y(x_b) = `matrix` y(x_a) + `load` phi.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoupledTransfer {
    /// 8x8 transfer of (v, w, v', w', M_v, M_w, S_v, S_w).
    pub matrix: [[f64; 8]; 8],
    /// State at x_b from a zero state at x_a and unit hub rotation phi = 1.
    pub load: [f64; 8],
}

/// Default Gauss stages (order 12).
pub const DEFAULT_STAGES: usize = 6;

/// Default largest k h (and change of theta and ln EI) per step.
pub const DEFAULT_PHASE: f64 = 0.75;

/// Largest step as a fraction of `phase` times the distance to the nearer
/// pole of 1/EI: at the default phase a pole stays 5.3 steps away, where
/// the Bernstein-ellipse bound of the s = 6 Gauss rule, rho^(-2s) with
/// rho = 23, is 4e-17 (0.4, a pole 3.3 steps away, left 1e-12 under step
/// halving on the test taper).
const POLE_FRACTION: f64 = 0.25;

/// Propagator with the phi column: rows of the 8 states, columns the 8
/// unit states and phi (the row of phi, constant, is implicit).
type P9 = [[f64; 9]; 8];

/// Gauss collocation integrator of the coupled field equations.
#[derive(Clone, Debug)]
pub struct CoupledIntegrator {
    stages: usize,
    /// Boxed: the padded tables are large next to the other tree branches.
    tables: Box<Tables>,
    phase: f64,
}

/// The Gauss rule's tables, padded to `MAX_STAGES`.
#[derive(Clone, Debug)]
struct Tables {
    /// Nodes c, weights b and tableau a.
    nodes: [f64; MAX_STAGES],
    weights: [f64; MAX_STAGES],
    tableau: [[f64; MAX_STAGES]; MAX_STAGES],
    /// a a, for the condensed stage matrix.
    tableau_squared: [[f64; MAX_STAGES]; MAX_STAGES],
    /// b a (= b (1 - c) for Gauss), the weights of the stage values.
    weights_tableau: [f64; MAX_STAGES],
    /// beta = b a^-1: h sum_j b_j f_j = sum_j beta_j (h a f)_j.
    inverse_weights: [f64; MAX_STAGES],
}

/// Most Gauss stages of a [`CoupledIntegrator`] (order 16): the stage
/// arrays live on the stack.
pub const MAX_STAGES: usize = 8;

/// Size of the condensed stage system at `MAX_STAGES`.
const MAX_N: usize = 2 * MAX_STAGES;

impl Default for CoupledIntegrator {
    fn default() -> Self {
        CoupledIntegrator::new(DEFAULT_STAGES, DEFAULT_PHASE)
    }
}

/// Frequency-dependent constants of the field equations.
struct Problem {
    r0: f64,
    omega_rot2: f64,
    /// omega^2 + Omega^2 (lag) and omega^2 (flap), multiplying m u in S'.
    w2: [f64; 2],
    /// omega^2 for the hub load on S_v.
    load2: f64,
}

impl CoupledIntegrator {
    /// `stages`-point Gauss collocation (order 2 `stages`) with steps of at
    /// most `phase` radians of k h and of change of theta and ln EI.
    /// `stages` is clamped to 1..=`MAX_STAGES`.
    pub fn new(stages: usize, phase: f64) -> Self {
        let st = stages.clamp(1, MAX_STAGES);
        let rule = GaussRule::new(st);
        let mut nodes = [0.0; MAX_STAGES];
        let mut weights = [0.0; MAX_STAGES];
        let mut tableau = [[0.0; MAX_STAGES]; MAX_STAGES];
        nodes[..st].copy_from_slice(&rule.nodes);
        weights[..st].copy_from_slice(&rule.weights);
        for (row, r) in tableau.iter_mut().zip(&rule.tableau) {
            row[..st].copy_from_slice(r);
        }
        let tableau_squared = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..st).map(|k| tableau[i][k] * tableau[k][j]).sum())
        });
        let weights_tableau =
            std::array::from_fn(|j| (0..st).map(|i| weights[i] * tableau[i][j]).sum());
        // beta solves a^T beta = b.
        let mut at: Vec<f64> = (0..st * st).map(|k| tableau[k % st][k / st]).collect();
        let mut beta = rule.weights.clone();
        lu_solve(st, &mut at, &mut beta, 1);
        let mut inverse_weights = [0.0; MAX_STAGES];
        inverse_weights[..st].copy_from_slice(&beta);
        CoupledIntegrator {
            stages: st,
            tables: Box::new(Tables {
                nodes,
                weights,
                tableau,
                tableau_squared,
                weights_tableau,
                inverse_weights,
            }),
            phase: phase.max(1e-6),
        }
    }

    /// Transfer of `blade` over [x_a, x_b] (m from the root, x_a <= x_b) at
    /// omega^2 = `omega2` (negative allowed: the equations hold omega only
    /// as omega^2) and rotor speed `omega_rot` (rad/s). Spans crossing
    /// stations are split at them.
    pub fn transfer_squared(
        &self,
        blade: &CoupledBlade,
        omega_rot: f64,
        omega2: f64,
        x_a: f64,
        x_b: f64,
    ) -> CoupledTransfer {
        let omega_rot2 = omega_rot * omega_rot;
        let problem = Problem {
            r0: blade.lag().root_radius(),
            omega_rot2,
            w2: [omega2 + omega_rot2, omega2],
            load2: omega2,
        };
        let lag = blade.lag();
        let mut total = identity();
        let first = lag.interval_index(x_a);
        let last = lag.interval_index(x_b);
        for i in first..=last {
            let iv = &lag.intervals()[i];
            let (s0, s1) = (x_a.max(iv.x0), x_b.min(iv.x1));
            if s1 > s0 {
                total = compose(&self.span(blade, &problem, i, s0, s1), &total);
            }
        }
        CoupledTransfer {
            matrix: std::array::from_fn(|r| std::array::from_fn(|c| total[r][c])),
            load: std::array::from_fn(|r| total[r][8]),
        }
    }

    /// Transfer at `omega` (rad/s); see [`CoupledIntegrator::transfer_squared`].
    pub fn transfer(
        &self,
        blade: &CoupledBlade,
        omega_rot: f64,
        omega: f64,
        x_a: f64,
        x_b: f64,
    ) -> CoupledTransfer {
        self.transfer_squared(blade, omega_rot, omega * omega, x_a, x_b)
    }

    /// Propagator over [s0, s1] inside station interval `i`.
    fn span(&self, blade: &CoupledBlade, p: &Problem, i: usize, s0: f64, s1: f64) -> P9 {
        let span = s1 - s0;
        let (lag, flap) = (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        // The wave number bounds the step; its floor 1/span only sets the
        // variable scales (a slowly varying short span is one step).
        let wave = p.wave_number(blade, i, s0).max(p.wave_number(blade, i, s1));
        let k = wave.max(1.0 / span);
        let slope = |iv: &Interval| (iv.stiffness[1] - iv.stiffness[0]) / iv.length();
        let (lag_slope, flap_slope) = (slope(lag), slope(flap));
        let pitch_rate = (blade.pitch_in(i, s1) - blade.pitch_in(i, s0)).abs() / span;
        let mid = 0.5 * (s0 + s1);
        let e0 = (lag.stiffness_at(mid) * flap.stiffness_at(mid)).sqrt();
        let scale = [
            1.0,
            1.0,
            k,
            k,
            e0 * k * k,
            e0 * k * k,
            e0 * k * k * k,
            e0 * k * k * k,
        ];
        let mut y = identity();
        let mut x = s0;
        while x < s1 {
            // Distance to the nearer pole of 1/EI (EI linear in the interval).
            let pole = (lag.stiffness_at(x) / lag_slope.abs())
                .min(flap.stiffness_at(x) / flap_slope.abs());
            let limit = (self.phase / wave)
                .min(self.phase / pitch_rate)
                .min(POLE_FRACTION * self.phase * pole);
            let left = s1 - x;
            let h = super::super::transfer::step_length(limit, left);
            y = compose(&self.step(blade, p, i, &scale, x, h), &y);
            x = if h == left { s1 } else { x + h };
        }
        for (r, row) in y.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().take(8).enumerate() {
                *v *= scale[r] / scale[c];
            }
            row[8] *= scale[r];
        }
        y
    }

    /// One collocation step [x, x + h] in scaled variables, condensed on
    /// the slopes (see "Condensed stage equations" in the module docs).
    fn step(
        &self,
        blade: &CoupledBlade,
        p: &Problem,
        i: usize,
        scale: &[f64; 8],
        x: f64,
        h: f64,
    ) -> P9 {
        let st = self.stages;
        let n = 2 * st;
        let mut c: [Stage; MAX_STAGES] = std::array::from_fn(|_| Stage::default());
        for (stage, node) in c.iter_mut().zip(&self.tables.nodes[..st]) {
            *stage = p.stage(blade, i, scale, x + node * h);
        }
        let c = &c[..st];
        let (pk, qk) = (scale[2] / scale[0], scale[6] / scale[4]);
        let a = &self.tables.tableau;
        // G = I - Ah Cd (Ah Td + P Q Ah Ah Wd Ah): the inner operator is
        // diagonal in the direction, N_e = h a diag(T) + P Q h^3 a^2 diag(W_e) a.
        let h3 = pk * qk * h * h * h;
        let mut inner = [[[0.0; MAX_STAGES]; MAX_STAGES]; 2];
        for (e, ne) in inner.iter_mut().enumerate() {
            let mut a2w = [[0.0; MAX_STAGES]; MAX_STAGES];
            for (row, a2row) in a2w.iter_mut().zip(&self.tables.tableau_squared).take(st) {
                for ((v, a2), stage) in row.iter_mut().zip(a2row).zip(c) {
                    *v = a2 * stage.inertia[e];
                }
            }
            for (j, nrow) in ne.iter_mut().enumerate().take(st) {
                for (k, v) in nrow.iter_mut().enumerate().take(st) {
                    let mut sum = 0.0;
                    for (l, arow) in a.iter().enumerate().take(st) {
                        sum += a2w[j][l] * arow[k];
                    }
                    *v = h * a[j][k] * c[k].tension + h3 * sum;
                }
            }
        }
        let mut g = [[0.0; MAX_N]; MAX_N];
        for d in 0..2 {
            for e in 0..2 {
                // H_de = diag(C_j[d][e]) N_e, then G_de = I - h a H_de.
                let mut hde = [[0.0; MAX_STAGES]; MAX_STAGES];
                for (j, row) in hde.iter_mut().enumerate().take(st) {
                    let f = c[j].compliance[d][e];
                    for (v, nv) in row.iter_mut().zip(&inner[e][j]).take(st) {
                        *v = f * nv;
                    }
                }
                for (ii, arow) in a.iter().enumerate().take(st) {
                    let grow = &mut g[2 * ii + d];
                    for k in 0..st {
                        let mut sum = 0.0;
                        for (j, hrow) in hde.iter().enumerate().take(st) {
                            sum += arow[j] * hrow[k];
                        }
                        grow[2 * k + e] = f64::from(u8::from(ii == k && d == e)) - h * sum;
                    }
                }
            }
        }
        // R = Y0p + Ah Cd (Y0M + Q Ah (Y0S + Ah (Wd Y0u + B))), column by
        // column; the unit inputs are constant over the stages.
        let column = |col: usize| -> Pairs {
            let unit = |base: usize| -> [f64; 2] {
                std::array::from_fn(|d| f64::from(u8::from(col == base + d)))
            };
            let (u0, p0, m0, s0) = (unit(0), unit(2), unit(4), unit(6));
            let mut t = [[0.0; 2]; MAX_STAGES];
            let mut live = false;
            if col < 2 || col == 8 {
                for (tj, stage) in t.iter_mut().zip(c) {
                    *tj = [
                        stage.inertia[0] * u0[0] + if col == 8 { stage.load } else { 0.0 },
                        stage.inertia[1] * u0[1],
                    ];
                }
                t = self.tableau_times(h, &t);
                live = true;
            }
            if live || col >= 6 {
                for tj in t.iter_mut().take(st) {
                    *tj = [tj[0] + s0[0], tj[1] + s0[1]];
                }
                t = self.tableau_times(qk * h, &t);
                live = true;
            }
            if live || col >= 4 {
                for (tj, stage) in t.iter_mut().zip(c) {
                    let m = [tj[0] + m0[0], tj[1] + m0[1]];
                    let cm = stage.compliance;
                    *tj = [
                        cm[0][0] * m[0] + cm[0][1] * m[1],
                        cm[1][0] * m[0] + cm[1][1] * m[1],
                    ];
                }
                t = self.tableau_times(h, &t);
            }
            for tj in t.iter_mut().take(st) {
                *tj = [tj[0] + p0[0], tj[1] + p0[1]];
            }
            t
        };
        let columns: [Pairs; 9] = std::array::from_fn(column);
        let mut slope = [[0.0; 9]; MAX_N];
        for (row, values) in slope.iter_mut().enumerate().take(n) {
            for (v, col) in values.iter_mut().zip(&columns) {
                *v = col[row / 2][row % 2];
            }
        }
        solve_in_place(n, &mut g, &mut slope);
        // The step y1 = y0 + h sum_j b_j Y'_j from the slopes alone:
        // u' = P p; S' = W U + B with U_j = U0 + P h sum_k a_jk p_k, so
        // sum_j b_j W_j U_j = sum_j b_j W_j U0 + P h sum_k (b W a)_k p_k;
        // M' = T p + Q S with sum_j b_j S_j = S0 + h sum_j (b a)_j S'_j;
        // p' = C M with h a (C M) = p - p0 (the slope equation), so
        // h sum_j b_j C_j M_j = sum_j beta_j (p_j - p0), beta = b a^-1.
        let b = &self.tables.weights;
        let mut bw = [[0.0; MAX_STAGES]; 2];
        let mut gw = [[0.0; MAX_STAGES]; 2];
        let (mut sum_bw, mut sum_gw) = ([0.0; 2], [0.0; 2]);
        for d in 0..2 {
            for (j, stage) in c.iter().enumerate() {
                let w = stage.inertia[d];
                sum_bw[d] += b[j] * w;
                sum_gw[d] += self.tables.weights_tableau[j] * w;
                for (k, (bwk, gwk)) in bw[d].iter_mut().zip(gw[d].iter_mut()).enumerate().take(st) {
                    *bwk += b[j] * w * a[j][k];
                    *gwk += self.tables.weights_tableau[j] * w * a[j][k];
                }
            }
        }
        let (sum_b_load, sum_g_load) =
            c.iter()
                .enumerate()
                .fold((0.0, 0.0), |(sb, sg), (j, stage)| {
                    (
                        sb + b[j] * stage.load,
                        sg + self.tables.weights_tableau[j] * stage.load,
                    )
                });
        let sum_beta: f64 = self.tables.inverse_weights[..st].iter().sum();
        let mut e = identity();
        for col in 0..9 {
            for d in 0..2 {
                let (mut pb, mut pbeta, mut pbt, mut pbw, mut pgw) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for (j, stage) in c.iter().enumerate() {
                    let v = slope[2 * j + d][col];
                    pb += b[j] * v;
                    pbeta += self.tables.inverse_weights[j] * v;
                    pbt += b[j] * stage.tension * v;
                    pbw += bw[d][j] * v;
                    pgw += gw[d][j] * v;
                }
                let u0 = f64::from(u8::from(col == d));
                let p0 = f64::from(u8::from(col == 2 + d));
                let s0 = f64::from(u8::from(col == 6 + d));
                let load = if col == 8 && d == 0 { 1.0 } else { 0.0 };
                // h sum_j b_j S'_j and h sum_j (b a)_j S'_j.
                let ds_b = h * (sum_bw[d] * u0 + pk * h * pbw + load * sum_b_load);
                let ds_g = h * (sum_gw[d] * u0 + pk * h * pgw + load * sum_g_load);
                e[d][col] += pk * h * pb;
                e[2 + d][col] += pbeta - sum_beta * p0;
                e[4 + d][col] += h * pbt + qk * h * (s0 + ds_g);
                e[6 + d][col] += ds_b;
            }
        }
        e
    }

    /// h (a (x) I2) v: the tableau acting on the stage index of each (v, w) pair.
    fn tableau_times(&self, h: f64, v: &Pairs) -> Pairs {
        let mut out = [[0.0; 2]; MAX_STAGES];
        for (o, arow) in out.iter_mut().zip(&self.tables.tableau).take(self.stages) {
            let (mut s0, mut s1) = (0.0, 0.0);
            for (t, vj) in arow.iter().zip(v).take(self.stages) {
                s0 += t * vj[0];
                s1 += t * vj[1];
            }
            *o = [h * s0, h * s1];
        }
        out
    }
}

/// Stage values of a (v, w) pair.
type Pairs = [[f64; 2]; MAX_STAGES];

/// Scaled coefficients of the field equations at one stage.
#[derive(Clone, Copy, Default)]
struct Stage {
    /// E^-1 in scaled variables.
    compliance: [[f64; 2]; 2],
    /// T in scaled variables.
    tension: f64,
    /// m W (diagonal) in scaled variables.
    inertia: [f64; 2],
    /// Hub load on S_v per unit phi, scaled.
    load: f64,
}

impl Problem {
    /// Largest local wave number at x in interval `i`, 1/m.
    fn wave_number(&self, blade: &CoupledBlade, i: usize, x: f64) -> f64 {
        let (lag, flap) = (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        let ei = lag.stiffness_at(x).min(flap.stiffness_at(x));
        let t = self.omega_rot2 * lag.tension_per_omega2(self.r0, x);
        let w2 = self.w2[0].abs().max(self.w2[1].abs());
        (lag.mass_at(x) * w2 / ei)
            .powf(0.25)
            .max((t.max(0.0) / ei).sqrt())
    }

    /// The scaled coefficients at x (y = diag(s) y^): E^-1 s_M / s_u',
    /// T s_u' / s_M, m W s_u / s_S and the load / s_S.
    fn stage(&self, blade: &CoupledBlade, i: usize, s: &[f64; 8], x: f64) -> Stage {
        let (lag, flap) = (&blade.lag().intervals()[i], &blade.flap().intervals()[i]);
        let m = lag.mass_at(x);
        let t = self.omega_rot2 * lag.tension_per_omega2(self.r0, x);
        let compliance = super::rotor_frame_tensor(
            1.0 / lag.stiffness_at(x),
            1.0 / flap.stiffness_at(x),
            blade.pitch_in(i, x),
        );
        Stage {
            compliance: compliance.map(|row| row.map(|v| v * s[4] / s[2])),
            tension: t * s[2] / s[4],
            inertia: self.w2.map(|w| m * w * s[0] / s[6]),
            load: m * self.load2 * (self.r0 + x) / s[6],
        }
    }
}

/// Solve G X = R in place (G the leading n x n block, R n x 9) by LU
/// with partial pivoting; the fixed row stride lets the inner loops run
/// without index checks. A zero pivot (a step far beyond the stability
/// region) leaves non-finite values that the caller propagates.
fn solve_in_place(n: usize, g: &mut [[f64; MAX_N]; MAX_N], r: &mut [[f64; 9]; MAX_N]) {
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if g[i][k].abs() > g[p][k].abs() {
                p = i;
            }
        }
        g.swap(k, p);
        r.swap(k, p);
        let (top, rest) = g[..n].split_at_mut(k + 1);
        let (rtop, rrest) = r[..n].split_at_mut(k + 1);
        let (pivot_row, pivot_rhs) = (&top[k][k + 1..n], &rtop[k]);
        let pivot = top[k][k];
        for (gi, ri) in rest.iter_mut().zip(rrest.iter_mut()) {
            let f = gi[k] / pivot;
            if f == 0.0 {
                continue;
            }
            for (x, y) in gi[k + 1..n].iter_mut().zip(pivot_row) {
                *x -= f * y;
            }
            for (x, y) in ri.iter_mut().zip(pivot_rhs) {
                *x -= f * y;
            }
        }
    }
    for k in (0..n).rev() {
        let (top, below) = r[..n].split_at_mut(k + 1);
        let row = &mut top[k];
        for (f, rj) in g[k][k + 1..n].iter().zip(below.iter()) {
            for (x, y) in row.iter_mut().zip(rj) {
                *x -= f * y;
            }
        }
        let d = g[k][k];
        for x in row.iter_mut() {
            *x /= d;
        }
    }
}

fn identity() -> P9 {
    std::array::from_fn(|r| std::array::from_fn(|c| if r == c { 1.0 } else { 0.0 }))
}

/// a after b for propagators with the implicit constant phi row.
fn compose(a: &P9, b: &P9) -> P9 {
    let mut c = [[0.0; 9]; 8];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (k, bk) in b.iter().enumerate() {
            for (cij, bkj) in ci.iter_mut().zip(bk) {
                *cij += ai[k] * bkj;
            }
        }
        ci[8] += ai[8];
    }
    c
}

#[cfg(test)]
mod tests {
    use super::super::super::blade::{Bending, Blade, Root, Station};
    use super::super::super::transfer::{FieldIntegrator, FieldTransfer};
    use super::*;

    /// A strong taper (EI_lag 6 -> 3 -> 1.5, EI_flap 1 -> 0.5 -> 0.2,
    /// m 1 -> 0.7 -> 0.3, hub radius 0.1) with the given pitch per interval.
    pub(crate) fn tapered(pitch: [[f64; 2]; 2]) -> CoupledBlade {
        let beam = |ei: [f64; 3]| {
            let st = |radius, mass, stiffness| Station {
                radius,
                mass,
                stiffness,
            };
            Blade::new(
                &[
                    st(0.1, 1.0, ei[0]),
                    st(0.6, 0.7, ei[1]),
                    st(1.1, 0.3, ei[2]),
                ],
                Root::Clamped,
            )
            .unwrap()
        };
        CoupledBlade::new(beam([6.0, 3.0, 1.5]), beam([1.0, 0.5, 0.2]), pitch.to_vec()).unwrap()
    }

    /// (Omega, omega): static, low, around the fifth flap mode, imaginary.
    const CASES: [(f64, f64); 4] = [(0.0, 3.0), (12.0, 40.0), (12.0, 220.0), (4.0, 1e-3)];

    /// Largest difference, relative to each row's largest entry of `b`
    /// (the load compared against the same row scale or its own size).
    fn rel(a: &CoupledTransfer, b: &CoupledTransfer) -> f64 {
        let mut worst: f64 = 0.0;
        for r in 0..8 {
            let scale = b.matrix[r].iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for c in 0..8 {
                worst = worst.max((a.matrix[r][c] - b.matrix[r][c]).abs() / scale);
            }
            worst = worst.max((a.load[r] - b.load[r]).abs() / b.load[r].abs().max(scale));
        }
        worst
    }

    /// At theta = 0 the coupled transfer is the scalar lag transfer on the
    /// states (0, 2, 4, 6) and the scalar flap transfer on (1, 3, 5, 7),
    /// zero across, with the hub load on lag only. The scalar transfers are
    /// Taylor series summed to rounding (another method); 1e-12 of each
    /// row's largest entry allows the rounding of both over ~20 steps.
    #[test]
    fn untwisted_transfer_is_the_scalar_lag_and_flap_transfers() {
        let blade = tapered([[0.0, 0.0], [0.0, 0.0]]);
        let coupled = CoupledIntegrator::default();
        let scalar = FieldIntegrator::default();
        for (omega_rot, omega) in CASES {
            let c = coupled.transfer(&blade, omega_rot, omega, 0.0, 1.0);
            let mut worst: f64 = 0.0;
            for (d, beam, bending) in [
                (0, blade.lag(), Bending::Lag),
                (1, blade.flap(), Bending::Flap),
            ] {
                let s: FieldTransfer = scalar.transfer(beam, bending, omega_rot, omega, 0.0, 1.0);
                for p in 0..4 {
                    let scale = s.matrix[p].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    for q in 0..4 {
                        let got = c.matrix[2 * p + d][2 * q + d];
                        worst = worst.max((got - s.matrix[p][q]).abs() / scale);
                        // The other direction's columns: exactly uncoupled.
                        assert_eq!(c.matrix[2 * p + d][2 * q + 1 - d], 0.0);
                    }
                    let load = c.load[2 * p + d];
                    worst = worst.max((load - s.load[p]).abs() / s.load[p].abs().max(scale));
                }
            }
            assert!(worst < 1e-12, "Omega {omega_rot} omega {omega}: {worst:e}");
        }
    }

    /// Phi^T J Phi = J for the form u1.S2 - u1'.M2 + M1.u2' - S1.u2, on a
    /// twisted (0.3 -> -0.2 -> 0.6 rad) tapered blade; each entry relative
    /// to the product of the column norms involved (the rounding scale).
    #[test]
    fn transfer_is_symplectic() {
        let blade = tapered([[0.3, -0.2], [-0.2, 0.6]]);
        let mut j = [[0.0; 8]; 8];
        for d in 0..2 {
            j[d][6 + d] = 1.0;
            j[2 + d][4 + d] = -1.0;
            j[4 + d][2 + d] = 1.0;
            j[6 + d][d] = -1.0;
        }
        for (omega_rot, omega) in CASES {
            let phi = CoupledIntegrator::default()
                .transfer(&blade, omega_rot, omega, 0.0, 1.0)
                .matrix;
            let mut worst: f64 = 0.0;
            for r in 0..8 {
                for c in 0..8 {
                    let mut v = 0.0;
                    let mut size = 0.0;
                    for p in 0..8 {
                        for q in 0..8 {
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
    /// rounding: halving every step changes it by < 1e-12 (relative to
    /// each row's largest entry).
    #[test]
    fn step_halving_changes_nothing() {
        let blade = tapered([[0.3, -0.2], [-0.2, 0.6]]);
        let full = CoupledIntegrator::default();
        let half = CoupledIntegrator::new(DEFAULT_STAGES, 0.5 * DEFAULT_PHASE);
        for (omega_rot, omega) in CASES {
            let e = rel(
                &full.transfer(&blade, omega_rot, omega, 0.0, 1.0),
                &half.transfer(&blade, omega_rot, omega, 0.0, 1.0),
            );
            assert!(e < 1e-12, "Omega {omega_rot} omega {omega}: {e:e}");
        }
    }

    /// With s = 2 and 3 stages the error against the converged default
    /// falls by 2^(2s) when the step is halved (rate within 0.5 of 2s).
    #[test]
    fn collocation_converges_at_order_2s() {
        let blade = tapered([[0.3, -0.2], [-0.2, 0.6]]);
        let reference = CoupledIntegrator::default().transfer(&blade, 8.0, 40.0, 0.0, 1.0);
        for s in [2usize, 3] {
            let err = |phase| {
                rel(
                    &CoupledIntegrator::new(s, phase).transfer(&blade, 8.0, 40.0, 0.0, 1.0),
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
}
