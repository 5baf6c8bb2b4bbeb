//! Continuous algebraic Riccati equation
//! `A^T S + S A - S B R^-1 B^T S + Q = 0`, stabilizing solution.
//!
//! Method:
//! 1. validate (shapes, finiteness, Q = Q^T >= 0, R = R^T > 0), factor
//!    `R = L L^T` and form `G = Bt Bt^T`, `Bt = B L^-T` (G is PSD by
//!    construction);
//! 2. scale exactly by powers of two (symplectic balancing of the
//!    Hamiltonian plus a scalar balancing `||G|| ~ ||Q||`, `scaling.rs`);
//! 3. Hamiltonian matrix sign function with determinant scaling (`sign.rs`)
//!    for a first stabilizing S; if its first step shows a stiff problem
//!    (at least 30 states), the stable eigenvectors of the Hamiltonian
//!    instead (`eigvec.rs`), refined as in step 5 with the Lyapunov
//!    equations solved in the closed loop's eigenbasis, and kept only if the
//!    residual reaches the rounding floor and `A - B K` is clearly Hurwitz
//!    (otherwise the sign function runs after all);
//! 4. (only if steps 3, 5 or 6 fail) PBH tests on the scaled problem for
//!    stabilizability of (A, B) and for imaginary-axis modes unobserved by
//!    Q (`pbh.rs`), to report the offending mode;
//! 5. Newton-Kleinman refinement in defect-correction form: with
//!    `F = A - G S` and the residual `Res(S)`, solve the Lyapunov equation
//!    `F^T D + D F + Res(S) = 0` (a sign iteration replayed from the stored
//!    steps of step 3, `replay.rs`) and set `S += D`,
//!    until the relative residual of the *unscaled* problem stops improving;
//! 6. check that `A - G S` is Hurwitz; a closed-loop pole within
//!    `1e-9 ||A_bal||_F` of the axis gets a PBH test at that pole, since an
//!    unreachable marginal mode of A stays where it is under any feedback.

use super::eigvec;
use super::error::ControlError;
use super::pbh;
use super::scaling::{self, Scaled};
use super::sign::{self, SignOutcome};
use super::validate;
use crate::linalg::dense;
use crate::linalg::matrix::Matrix;

/// Upper bound on Newton-Kleinman refinement steps.
const MAX_REFINE: usize = 10;
/// Refinement stops once the relative residual is below this (a few
/// rounding units; further steps only shuffle rounding errors): the residual
/// of the exactly rounded solution, evaluated in floating point, is already
/// up to ~`n eps` (each entry is a sum of ~n products, error bound `gamma_n`),
/// so `4 n eps` (at least 1e-14) is the floor. Measured: n = 60 random
/// systems stop at 2-3e-14 and a further step does not improve them.
fn target_residual(n: usize) -> f64 {
    (4.0 * n as f64 * f64::EPSILON).max(1e-14)
}

/// Stabilizing solution of the CARE.
#[derive(Clone, Debug, PartialEq)]
pub struct CareSolution {
    /// `S`, symmetric positive semidefinite, `n x n`, such that `A - B K`
    /// (`K = R^-1 B^T S`) is Hurwitz.
    pub s: Vec<Vec<f64>>,
    /// Relative residual
    /// `||A^T S + S A - S G S + Q||_F / (||A^T S||_F + ||S A||_F + ||S G S||_F + ||Q||_F)`,
    /// `G = B R^-1 B^T`, evaluated in the original (unscaled) coordinates.
    pub residual: f64,
    /// Newton steps of the Hamiltonian sign-function iteration (0 when the
    /// eigenvector path solved the problem).
    pub sign_iterations: usize,
    /// Newton-Kleinman refinement steps whose result was kept.
    pub refinement_steps: usize,
    /// Relative residual after the sign function (entry 0) and after each
    /// refinement step tried (the last one may be worse and was then
    /// discarded).
    pub residual_history: Vec<f64>,
}

/// Validated problem: original matrices plus the Cholesky-weighted input.
pub(crate) struct Problem {
    /// A, `n x n`.
    pub a: Matrix,
    /// Q, symmetrised.
    pub q: Matrix,
    /// Cholesky factor of R (lower).
    pub l: Matrix,
    /// `Bt = B L^-T`, so `G = Bt Bt^T = B R^-1 B^T`.
    pub bt: Matrix,
}

impl Problem {
    /// Validate the four matrices.
    pub(crate) fn new(
        a: &[Vec<f64>],
        b: &[Vec<f64>],
        q: &[Vec<f64>],
        r: &[Vec<f64>],
    ) -> Result<Problem, ControlError> {
        let a = validate::matrix("A", a)?;
        let b = validate::matrix("B", b)?;
        let q = validate::matrix("Q", q)?;
        let r = validate::matrix("R", r)?;
        let n = a.rows();
        validate::shape("A", &a, n, n, "A must be square: n x n with n states")?;
        let m = b.cols();
        validate::shape("B", &b, n, m, "B must have one row per state of A")?;
        validate::shape("Q", &q, n, n, "Q weights the n states of A")?;
        validate::shape("R", &r, m, m, "R weights the m inputs, the columns of B")?;
        let q = validate::state_weight(&q)?;
        let (_r, l) = validate::input_weight(&r)?;
        // Bt^T = L^-1 B^T.
        let bt = lower_solve(&l, &b.t()).t();
        Ok(Problem { a, q, l, bt })
    }

    /// `K = R^-1 B^T S = L^-T (Bt^T S)`.
    pub(crate) fn gain(&self, s: &Matrix) -> Matrix {
        upper_t_solve(&self.l, &self.bt.tmul(s))
    }
}

/// Forward substitution `L x = rhs` (L lower triangular, small: m x m).
fn lower_solve(l: &Matrix, rhs: &Matrix) -> Matrix {
    let m = l.rows();
    let mut x = rhs.clone();
    for c in 0..rhs.cols() {
        for i in 0..m {
            let mut v = x[(i, c)];
            for k in 0..i {
                v -= l[(i, k)] * x[(k, c)];
            }
            x[(i, c)] = v / l[(i, i)];
        }
    }
    x
}

/// Back substitution `L^T x = rhs`.
fn upper_t_solve(l: &Matrix, rhs: &Matrix) -> Matrix {
    let m = l.rows();
    let mut x = rhs.clone();
    for c in 0..rhs.cols() {
        for i in (0..m).rev() {
            let mut v = x[(i, c)];
            for k in i + 1..m {
                v -= l[(k, i)] * x[(k, c)];
            }
            x[(i, c)] = v / l[(i, i)];
        }
    }
    x
}

/// Residual matrix `A^T S + S A - (S Bt)(S Bt)^T + Q` and the relative
/// residual `||Res|| / (||A^T S|| + ||S A|| + ||S G S|| + ||Q||)` (Frobenius).
pub(crate) fn residual(a: &Matrix, bt: &Matrix, q: &Matrix, s: &Matrix) -> (Matrix, f64) {
    let sa = s.mul(a);
    let ats = sa.t();
    let sb = s.mul(bt);
    let sgs = sb.mul(&sb.t());
    let res = ats.add(&sa).sub(&sgs).add(q).symmetrize();
    let denom = ats.norm_fro() + sa.norm_fro() + sgs.norm_fro() + q.norm_fro();
    let rel = if denom > 0.0 {
        res.norm_fro() / denom
    } else {
        0.0
    };
    (res, rel)
}

/// Eigenvalues `(re, im)` of `A - Bt Bt^T S` (= `A - B K`), computed on the
/// balanced matrix.
fn closed_loop_eigenvalues(a: &Matrix, bt: &Matrix, s: &Matrix) -> Option<Vec<(f64, f64)>> {
    let f = a.sub(&bt.mul(&bt.tmul(s)));
    dense::eigenvalues(&scaling::balanced(&f))
}

/// The eigenvalue with the largest real part.
fn worst(ev: &[(f64, f64)]) -> (f64, f64) {
    ev.iter()
        .copied()
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .unwrap_or((f64::NAN, f64::NAN))
}

/// S, the solution record, the closed-loop eigenvalues.
pub(crate) type Solved = (Matrix, CareSolution, Vec<(f64, f64)>);

/// Smallest problem for which the eigenvector path is tried: measured with
/// the path forced on the stiff chains (wall time, loaded machine), it takes
/// 0.29x (n = 40) and 0.46x (n = 60) the time of the sign function but 1.2x
/// at n = 20 and more below (faer's eigendecomposition has a large fixed
/// cost), so the threshold lies between.
const EIGEN_MIN_STATES: usize = 30;
/// First sign step (relative size) above which a problem counts as stiff
/// and goes to the eigenvector path (`sign::care_sign_unless_stiff`):
/// measured 55-105 on the stiff chains, at most 1.06 on the other reference
/// cases.
pub(crate) const STIFF_FIRST_STEP: f64 = 10.0;

/// Solve the validated problem; returns S as a [`Matrix`], the solution
/// record and the closed-loop eigenvalues `(re, im)` of `A - B K`.
///
/// The sign function's first step decides: a stiff problem with at least
/// [`EIGEN_MIN_STATES`] states goes to the eigenvector path (`eigvec.rs`),
/// and whenever one of that path's checks fails the sign function solves
/// the problem from the start.
pub(crate) fn solve(p: &Problem) -> Result<Solved, ControlError> {
    let stiff = if p.a.rows() >= EIGEN_MIN_STATES {
        STIFF_FIRST_STEP
    } else {
        f64::INFINITY
    };
    solve_with(p, stiff)
}

/// Solve by the sign function alone.
#[cfg(test)]
pub(crate) fn solve_sign(p: &Problem) -> Result<Solved, ControlError> {
    solve_with(p, f64::INFINITY)
}

/// The eigenvector path alone; `None` where [`solve`] would fall back.
#[cfg(test)]
pub(crate) fn solve_eigen(p: &Problem) -> Option<Solved> {
    attempt_eigen(p, &Scaled::new(&p.a, &p.bt, &p.q))
}

fn solve_with(p: &Problem, stiff_first_step: f64) -> Result<Solved, ControlError> {
    let sc = Scaled::new(&p.a, &p.bt, &p.q);
    // The PBH tests cost an SVD per marginal mode, so they run only to
    // explain a failure (an unreachable unstable or imaginary-axis mode
    // always makes the attempt fail: feedback cannot move it). Weights far
    // out of scale spoil both the solve and the PBH margins (they are
    // relative to the weighted B), so they are looked at first.
    attempt(p, &sc, stiff_first_step).map_err(|e| {
        if let Some(diag) = weight_scaling(p, stiff_first_step) {
            return diag;
        }
        match pbh::check(&sc) {
            Err(
                diag @ (ControlError::NotStabilizable { .. } | ControlError::NotDetectable { .. }),
            ) => diag,
            _ => e,
        }
    })
}

/// Weights further than this factor from balance with the system,
/// `|Q| |Bt|^2 / |A|^2` (max-norms), are suspected when a solve fails. The
/// solver handles 1e-20 .. 1e29 on a two-state unstable plant (measured),
/// so a plain failure nearer to balance is not blamed on the weights.
const WEIGHT_BALANCE: f64 = 1e10;

/// `ln(|Q| |Bt|^2 / |A|^2)` by max-norms (`Bt = B L^-T` carries R), without
/// forming the product (it may leave the floating-point range); `None` when a
/// norm is zero.
fn weight_balance_ln(p: &Problem) -> Option<f64> {
    let (a, bt, q) = (p.a.max_abs(), p.bt.max_abs(), p.q.max_abs());
    (a > 0.0 && bt > 0.0 && q > 0.0).then(|| q.ln() + 2.0 * bt.ln() - 2.0 * a.ln())
}

/// A failed solve blamed on the weights, if they are far from balance and
/// the same system with R multiplied by that imbalance (`L` by its square
/// root, `Bt` by the inverse) is solved.
fn weight_scaling(p: &Problem, stiff_first_step: f64) -> Option<ControlError> {
    let ln_balance = weight_balance_ln(p)?;
    if ln_balance.abs() < WEIGHT_BALANCE.ln() {
        return None;
    }
    let exponent = (ln_balance / std::f64::consts::LN_10).round();
    let half = 10f64.powf(0.5 * exponent);
    let rescaled = Problem {
        a: p.a.clone(),
        q: p.q.clone(),
        l: p.l.scale(half),
        bt: p.bt.scale(1.0 / half),
    };
    if !(rescaled.l.max_abs().is_finite() && rescaled.bt.max_abs().is_finite()) {
        return None;
    }
    let sc = Scaled::new(&rescaled.a, &rescaled.bt, &rescaled.q);
    attempt(&rescaled, &sc, stiff_first_step).ok()?;
    Some(ControlError::WeightScaling {
        balance_exponent: exponent as i32,
    })
}

/// A refined solution: S (unscaled), its relative residual, the residual
/// history and the number of kept refinement steps.
struct Refined {
    s: Matrix,
    best: f64,
    history: Vec<f64>,
    steps: usize,
}

/// Newton-Kleinman refinement from the scaled `s_sc`: `correct(S, Res)`
/// returns the solution D of `F^T D + D F + Res = 0` (`F = A - G S`, scaled
/// problem) or `None`; steps are kept while the unscaled relative residual
/// falls, until it reaches the rounding floor or stops halving.
fn refine(
    p: &Problem,
    sc: &Scaled,
    mut s_sc: Matrix,
    mut correct: impl FnMut(&Matrix, &Matrix) -> Option<Matrix>,
) -> Refined {
    let mut s = sc.unscale(&s_sc);
    let (_, mut best) = residual(&p.a, &p.bt, &p.q, &s);
    let mut history = vec![best];
    let mut steps = 0;
    let target = target_residual(p.a.rows());
    if best >= target {
        for _ in 0..MAX_REFINE {
            let (res_sc, _) = residual(&sc.a, &sc.bt, &sc.q, &s_sc);
            let Some(delta) = correct(&s_sc, &res_sc) else {
                break;
            };
            let cand_sc = s_sc.add(&delta).symmetrize();
            let cand = sc.unscale(&cand_sc);
            let (_, rel) = residual(&p.a, &p.bt, &p.q, &cand);
            history.push(rel);
            if rel.is_nan() || rel >= best {
                break;
            }
            let gain = best / rel;
            s_sc = cand_sc;
            s = cand;
            best = rel;
            steps += 1;
            if gain < 2.0 || best < target {
                break; // at the rounding floor
            }
        }
    }
    Refined {
        s,
        best,
        history,
        steps,
    }
}

fn no_eigenvalues() -> ControlError {
    ControlError::Numerical {
        operation: "closed-loop eigenvalues",
        detail: "the eigenvalue iteration did not converge".into(),
    }
}

/// The eigenvector path: `None` unless its refined residual reaches the
/// rounding floor and every closed-loop pole is clearly stable (anything
/// else, including a pole the PBH test would have to look at, is left to
/// the sign function).
fn attempt_eigen(p: &Problem, sc: &Scaled) -> Option<Solved> {
    let start = eigvec::eigen_start(sc)?;
    let r = refine(p, sc, start.s.clone(), |_, res| start.lyapunov(res));
    if r.best.is_nan() || r.best >= target_residual(p.a.rows()) {
        return None;
    }
    let poles = closed_loop_eigenvalues(&p.a, &p.bt, &r.s)?;
    let margin = pbh::marginal_tol(sc);
    if poles.iter().any(|&(re, _)| re.is_nan() || re >= -margin) {
        return None;
    }
    let sol = CareSolution {
        s: r.s.to_rows(),
        residual: r.best,
        sign_iterations: 0,
        refinement_steps: r.steps,
        residual_history: r.history,
    };
    Some((r.s, sol, poles))
}

/// Sign function (or, for a stiff problem, the eigenvector path),
/// refinement and the closed-loop check.
fn attempt(p: &Problem, sc: &Scaled, stiff_first_step: f64) -> Result<Solved, ControlError> {
    let outcome = sign::care_sign_unless_stiff(&sc.a, &sc.g, &sc.q, stiff_first_step)?;
    let (s_sc, sign_iterations, sign_steps) = match outcome {
        SignOutcome::Solved(solution) => solution,
        SignOutcome::Stiff => match attempt_eigen(p, sc) {
            Some(done) => return Ok(done),
            None => sign::care_sign(&sc.a, &sc.g, &sc.q)?,
        },
    };
    // Refinement needs a stabilizing start, A - G S Hurwitz: the replayed
    // Lyapunov iteration checks that itself (its F converges to -I only
    // then) and fails otherwise, which ends the refinement.
    let r = refine(p, sc, s_sc, |s, res| sign_steps.lyapunov(s, res).ok());
    let (s, best) = (r.s, r.best);
    let poles = closed_loop_eigenvalues(&p.a, &p.bt, &s).ok_or_else(no_eigenvalues)?;
    let (re, im) = worst(&poles);
    if re.is_nan() || re >= 0.0 {
        return Err(ControlError::NoStabilizingSolution {
            detail: format!("A - B K is not Hurwitz (relative residual {best:e})"),
            re,
            im,
        });
    }
    // A pole within rounding distance of the axis may be an unreachable
    // marginal mode of A (feedback cannot move it): PBH test at that pole.
    let margin = pbh::marginal_tol(sc);
    for &(re, im) in poles.iter().filter(|(re, im)| *re >= -margin && *im >= 0.0) {
        let pbh_margin = pbh::reachability_margin(sc, re, im)?;
        if pbh_margin < pbh::PBH_TOL {
            return Err(ControlError::NotStabilizable { re, im, pbh_margin });
        }
    }
    let sol = CareSolution {
        s: s.to_rows(),
        residual: best,
        sign_iterations,
        refinement_steps: r.steps,
        residual_history: r.history,
    };
    Ok((s, sol, poles))
}

/// Stabilizing solution S of `A^T S + S A - S B R^-1 B^T S + Q = 0`.
///
/// `a` is `n x n`, `b` is `n x m`, `q` is `n x n` symmetric positive
/// semidefinite, `r` is `m x m` symmetric positive definite; matrices are
/// given as rows. The problem is balanced, solved by the Hamiltonian sign
/// function and refined by Newton-Kleinman steps until the relative residual
/// (see [`CareSolution::residual`]) stops improving, typically at ~1e-15.
///
/// # Errors
/// [`ControlError`] for empty, ragged, mis-shaped or non-finite inputs, a Q
/// that is not symmetric PSD, an R that is not symmetric PD, a mode that is
/// not stabilizable, an imaginary-axis mode not weighted by Q, or a failed
/// iteration.
///
/// ```
/// # use rotordrive::control::care;
/// // x' = -x + 2u, q = 3, r = 1: S = (-1 + sqrt(13)) / 4.
/// let sol = care(&[vec![-1.0]], &[vec![2.0]], &[vec![3.0]], &[vec![1.0]]).unwrap();
/// assert!((sol.s[0][0] - 0.651388).abs() < 1e-6);
/// ```
pub fn care(
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    q: &[Vec<f64>],
    r: &[Vec<f64>],
) -> Result<CareSolution, ControlError> {
    let p = Problem::new(a, b, q, r)?;
    solve(&p).map(|(_, sol, _)| sol)
}
