//! Natural frequencies of a pitched blade with the hub held: bisection on
//! the coupled Wittrick-Williams count isolates each frequency, Brent's
//! method on the signed characteristic determinant refines it
//! (`frequencies::find_frequencies`, as for the scalar blade).

use super::super::frequencies::{find_frequencies, Trial};
use super::branch::{frequency_scale, CoupledBranch};
use super::CoupledBlade;

/// One trial of the held-hub coupled frequency equation at `omega`.
fn coupled_trial(branch: &mut CoupledBranch, omega: f64) -> Trial {
    let c = branch.characteristic(omega);
    Trial {
        count: c.below,
        poles: 0,
        negative: c.negative,
        log_abs: c.log_det,
    }
}

/// The first `count` coupled lag-flap natural frequencies (rad/s,
/// ascending, repeated by multiplicity) of `blade` with the hub held, at
/// rotor speed `omega_rot` (rad/s). Rigid modes (a free hinge without
/// rotation) are returned as 0.
pub fn coupled_blade_frequencies(blade: &CoupledBlade, omega_rot: f64, count: usize) -> Vec<f64> {
    let scale = frequency_scale(blade);
    let mut branch = CoupledBranch::new(blade, omega_rot, scale);
    find_frequencies(|omega| coupled_trial(&mut branch, omega), count, scale)
}

/// Coupled natural frequencies of `blade` below `omega` (rad/s) with the
/// hub held (J0 of the blade branch), rotor speed `omega_rot` (rad/s).
pub fn coupled_modes_below(blade: &CoupledBlade, omega_rot: f64, omega: f64) -> usize {
    CoupledBranch::new(blade, omega_rot, omega).modes_below(omega)
}
