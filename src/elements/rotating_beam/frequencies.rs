//! Natural frequencies from a count and a characteristic function:
//! bisection on the Wittrick-Williams count isolates each root (and its
//! multiplicity), the Illinois method on the signed characteristic refines
//! it. Used for the blade alone (hub fixed) and for the collective modes of
//! N blades on a free hub; the torsional TMM does the same on its tree.

use super::blade::{Bending, Blade};
use super::branch::BladeBranch;

/// One evaluation of a frequency equation at a trial frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trial {
    /// Natural frequencies strictly below the trial frequency.
    pub count: usize,
    /// Poles of the characteristic below it (clamped-element frequencies, J0).
    pub poles: usize,
    /// Sign of the characteristic: true if negative.
    pub negative: bool,
    /// ln |characteristic|; continuous between poles, -> -inf at roots.
    pub log_abs: f64,
}

/// Frequencies (rad/s) below `floor` are reported as 0 (rigid modes): the
/// eigenvalue omega^2 of a rigid mode is only known to rounding of the
/// stiffness scale, i.e. to ~1e-7 of a characteristic frequency.
pub const RIGID_FLOOR: f64 = 1e-6;

/// The first `count` natural frequencies (rad/s, ascending, repeated by
/// multiplicity) of the frequency equation `eval`, starting the bracket
/// search at `scale` (rad/s, the order of the first frequency). Frequencies
/// below `RIGID_FLOOR * scale` are returned as 0.
pub fn find_frequencies(mut eval: impl FnMut(f64) -> Trial, count: usize, scale: f64) -> Vec<f64> {
    let floor = RIGID_FLOOR * scale;
    let low = eval(floor);
    let mut out = vec![0.0; low.count.min(count)];
    if out.len() == count {
        return out;
    }
    let mut hi = 2.0 * scale.max(floor);
    let mut top = eval(hi);
    let mut doublings = 0;
    while top.count < count && doublings < 200 {
        hi *= 2.0;
        top = eval(hi);
        doublings += 1;
    }
    // Re-evaluate the low end on the final mesh (the count is exact either way).
    let low = eval(floor);
    isolate(&mut eval, (floor, low), (hi, top), count, &mut out);
    out.truncate(count);
    out
}

fn isolate(
    eval: &mut impl FnMut(f64) -> Trial,
    lo: (f64, Trial),
    hi: (f64, Trial),
    target: usize,
    out: &mut Vec<f64>,
) {
    let ((a, ta), (b, tb)) = (lo, hi);
    if tb.count <= ta.count || ta.count >= target {
        return;
    }
    let mid = 0.5 * (a + b);
    if b - a <= 4.0 * f64::EPSILON * b {
        for _ in ta.count..tb.count.min(target) {
            out.push(mid);
        }
        return;
    }
    if tb.count - ta.count == 1 && ta.poles == tb.poles {
        out.push(refine(eval, (a, ta), (b, tb)));
        return;
    }
    let tm = eval(mid);
    isolate(eval, lo, (mid, tm), target, out);
    isolate(eval, (mid, tm), hi, target, out);
}

/// The root with number `index` (0-based, with multiplicity, in the
/// order of `eval`'s count) near `estimate` (rad/s): a bracket of relative
/// half-width `spread` around the estimate, widened until the count puts
/// the root in it, narrowed by bisection on the count until it holds that
/// root alone and no pole, then refined as in [`find_frequencies`]. `None`
/// if no bracket within a factor of two of the estimate holds the root.
pub fn root_number(
    mut eval: impl FnMut(f64) -> Trial,
    index: usize,
    estimate: f64,
    spread: f64,
) -> Option<f64> {
    let mut d = spread;
    let (mut lo, mut hi) = loop {
        let (a, b) = (estimate * (1.0 - d), estimate * (1.0 + d));
        let (ta, tb) = (eval(a), eval(b));
        if ta.count <= index && tb.count > index {
            break ((a, ta), (b, tb));
        }
        d *= 4.0;
        if !(d < 0.5 && estimate > 0.0) {
            return None;
        }
    };
    loop {
        let ((a, ta), (b, tb)) = (lo, hi);
        if ta.count == index && tb.count == index + 1 && ta.poles == tb.poles {
            return Some(refine(&mut eval, lo, hi));
        }
        let mid = 0.5 * (a + b);
        if b - a <= 4.0 * f64::EPSILON * b {
            return Some(mid);
        }
        let tm = eval(mid);
        if tm.count > index {
            hi = (mid, tm);
        } else {
            lo = (mid, tm);
        }
    }
}

/// One trial of a held-hub blade branch at `omega`: the number of its
/// frequencies below and its characteristic determinant.
fn branch_trial(branch: &mut BladeBranch, omega: f64) -> Trial {
    let c = branch.characteristic(omega);
    Trial {
        count: c.below,
        poles: 0,
        negative: c.negative,
        log_abs: c.log_det,
    }
}

/// Root number `index` of `blade`'s held-hub frequency equation (as in
/// [`blade_frequencies`]) near `estimate` rad/s; see [`root_number`].
pub fn blade_root_number(
    blade: &Blade,
    bending: Bending,
    omega_rot: f64,
    index: usize,
    estimate: f64,
    spread: f64,
) -> Option<f64> {
    let scale = blade.frequency_scale().max(estimate);
    let mut branch = BladeBranch::new(blade, bending, omega_rot, scale);
    root_number(
        |omega| branch_trial(&mut branch, omega),
        index,
        estimate,
        spread,
    )
}

/// Illinois on sign * exp(ln|f| - ref) for the single root in (a, b),
/// with a bisection step whenever the bracket shrinks by less than half.
fn refine(eval: &mut impl FnMut(f64) -> Trial, lo: (f64, Trial), hi: (f64, Trial)) -> f64 {
    let ((mut a, ta), (mut b, tb)) = (lo, hi);
    let reference = ta.log_abs.max(tb.log_abs);
    let value = |t: &Trial| {
        let v = (t.log_abs - reference).clamp(-700.0, 700.0).exp();
        if t.negative {
            -v
        } else {
            v
        }
    };
    let (mut fa, mut fb) = (value(&ta), value(&tb));
    let mut side = 0i8;
    for _ in 0..200 {
        if b - a <= 2.0 * f64::EPSILON * b {
            break;
        }
        let width = b - a;
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let fx = value(&eval(x));
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (fa < 0.0) {
            a = x;
            fa = fx;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if b - a > 0.5 * width {
            let m = 0.5 * (a + b);
            let fm = value(&eval(m));
            if (fm < 0.0) == (fa < 0.0) {
                a = m;
                fa = fm;
            } else {
                b = m;
                fb = fm;
            }
            side = 0;
        }
    }
    0.5 * (a + b)
}

/// The first `count` natural frequencies (rad/s) of `blade` with a fixed
/// hub (root clamped, or hinged with its spring), bending `bending`, at
/// rotor speed `omega_rot` (rad/s). A free hinge without rotation gives a
/// rigid mode, returned as 0.
pub fn blade_frequencies(
    blade: &Blade,
    bending: Bending,
    omega_rot: f64,
    count: usize,
) -> Vec<f64> {
    let scale = blade.frequency_scale();
    let mut branch = BladeBranch::new(blade, bending, omega_rot, scale);
    find_frequencies(|omega| branch_trial(&mut branch, omega), count, scale)
}

/// The first `count` collective lag frequencies (rad/s) of `blades`
/// identical blades on a free hub of inertia `hub_inertia` (kg m^2, the hub
/// alone), rotor speed `omega_rot`. The rigid rotation is the first, as 0.
///
/// Frequency equation: -omega^2 J_hub + N D(omega) = 0 with D the
/// [`hub_dynamic_stiffness`](super::branch::hub_dynamic_stiffness) of one
/// blade; count = J0 (one collective copy of each fixed-hub lag mode) +
/// (1 if pivot < 0). The N - 1 non-collective copies of each fixed-hub mode are
/// not coupled to the hub and not listed.
pub fn collective_frequencies(
    blade: &Blade,
    blades: usize,
    hub_inertia: f64,
    omega_rot: f64,
    count: usize,
) -> Vec<f64> {
    let scale = blade.frequency_scale();
    let n = blades as f64;
    let mut branch = BladeBranch::new(blade, Bending::Lag, omega_rot, scale);
    find_frequencies(
        |omega| {
            let h = branch.hub_contribution(omega);
            let pivot = -omega * omega * hub_inertia + n * h.stiffness;
            Trial {
                count: h.poles + usize::from(pivot < 0.0),
                poles: h.poles,
                negative: pivot < 0.0,
                log_abs: pivot.abs().ln(),
            }
        },
        count,
        scale,
    )
}
