//! Control design on the drive-train linear model
//! ([`crate::assembly::linear`]): modal-weighted LQR with equal machine
//! torques, the reference pre-gain and the disturbance feed-forward
//! ([`design()`]), gain scheduling along the rotor speed ([`schedule()`],
//! [`ScheduledController`]) and the closed-loop step response by the
//! matrix exponential ([`closed_loop_step`]) that checks the steady state.

mod design;
mod expm;
mod modal;
mod schedule;

pub(crate) use design::design_gains;
pub use design::{damping_ratio, design, poles, Design, DesignError, DesignSpec, ReducedModel};
pub use schedule::{schedule, SchedulePoint, ScheduledController};

use crate::assembly::linear::LinearModel;
use crate::linalg::matrix::Matrix;

/// The full state after `t` seconds of the closed loop
/// `x' = (A - B K) x + B (N r - F d) + E d` from rest, for constant r and d,
/// by the exponential of the augmented matrix (no inverse of A - B K, which
/// is singular on the full state: the rigid angle keeps turning).
/// Returns the state x(t).
pub fn closed_loop_step(
    lin: &LinearModel,
    design: &Design,
    reference: &[f64],
    disturbance: &[f64],
    t: f64,
) -> Vec<f64> {
    let ns = lin.a.len();
    let m = lin.b.first().map_or(0, Vec::len);
    let a = Matrix::from_rows(&lin.a, ns);
    let b = Matrix::from_fn(ns, m, |i, j| lin.b[i][j]);
    let k = Matrix::from_fn(m, ns, |i, j| design.k[i][j]);
    let acl = a.sub(&b.mul(&k));
    let u: Vec<f64> = (0..m)
        .map(|i| {
            let nr: f64 = design.pre_gain[i]
                .iter()
                .zip(reference)
                .map(|(n, r)| n * r)
                .sum();
            let fd: f64 = design.feed_forward[i]
                .iter()
                .zip(disturbance)
                .map(|(f, d)| f * d)
                .sum();
            nr - fd
        })
        .collect();
    let g: Vec<f64> = (0..ns)
        .map(|i| {
            let bu: f64 = (0..m).map(|j| lin.b[i][j] * u[j]).sum();
            let ed: f64 = disturbance
                .iter()
                .enumerate()
                .map(|(j, d)| lin.e[i][j] * d)
                .sum();
            bu + ed
        })
        .collect();
    expm::step_response(&acl, &g, &vec![0.0; ns], t)
}
