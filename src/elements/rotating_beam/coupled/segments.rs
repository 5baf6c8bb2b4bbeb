//! The segment mesh of a coupled blade branch: segment ends such that no
//! segment, clamped at both ends, has a natural frequency below the mesh
//! limit (the bound is derived in the module docs of `branch.rs`).

use super::super::blade::{Bending, Blade};
use super::super::branch::BladeMesh;

/// Largest k h of a segment, as `branch::SEGMENT_PHASE` (below the 4.73 of
/// the first clamped-clamped frequency, with a margin).
const SEGMENT_PHASE: f64 = 3.0;

/// Segment ends for frequencies up to `omega_max`: the lag mesh of the
/// envelope beam, with a last segment shorter than half the one before
/// (a sliver: its EI/h^3-sized stiffness costs the elimination digits,
/// 3e-10 of the hub torque measured) merged with it into two equal halves
/// where the outer half still meets the segment bound. The inner half is a
/// part of a valid segment, so valid (clamping a part only raises the
/// Rayleigh quotient).
pub(super) fn segment_ends(envelope: &Blade, omega_rot: f64, omega_max: f64) -> Vec<f64> {
    let mut nodes = BladeMesh::new(envelope, Bending::Lag, omega_rot, omega_max)
        .nodes()
        .to_vec();
    let n = nodes.len();
    if n >= 3 {
        let (a, b, c) = (nodes[n - 3], nodes[n - 2], nodes[n - 1]);
        let mid = 0.5 * (a + c);
        if c - b < 0.5 * (b - a) && segment_fits(envelope, omega_rot, omega_max, mid, c) {
            nodes[n - 2] = mid;
        }
    }
    nodes
}

/// Whether [x_a, x_b] meets the segment bound k h <= `SEGMENT_PHASE` at
/// `omega_max`, k = max((m_max (omega^2 + Omega^2) / EI_min)^(1/4),
/// sqrt(T(x_a) / EI_min)) over the intervals it touches.
fn segment_fits(envelope: &Blade, omega_rot: f64, omega_max: f64, x_a: f64, x_b: f64) -> bool {
    let (m, ei) = envelope
        .intervals()
        .iter()
        .filter(|iv| iv.x1 > x_a && iv.x0 < x_b)
        .fold((0.0f64, f64::INFINITY), |(m, e), iv| {
            (
                m.max(iv.mass[0]).max(iv.mass[1]),
                e.min(iv.stiffness[0]).min(iv.stiffness[1]),
            )
        });
    let wf2 = Bending::Lag.effective_frequency_squared(omega_rot, omega_max);
    let k = (m * wf2 / ei)
        .powf(0.25)
        .max((envelope.tension(omega_rot, x_a) / ei).sqrt());
    k * (x_b - x_a) <= SEGMENT_PHASE
}
