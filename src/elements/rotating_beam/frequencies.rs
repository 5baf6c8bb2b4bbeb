//! Natural frequencies from a count and a characteristic function:
//! bisection on the Wittrick-Williams count isolates each root (and its
//! multiplicity), Brent's method on the signed characteristic refines
//! it. Used for the blade alone (hub fixed) and for the collective modes of
//! N blades on a free hub; the torsional TMM does the same on its tree.

use super::blade::{Bending, Blade};
use super::branch::{BladeBranch, Characteristic};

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

impl From<Characteristic> for Trial {
    /// A held-hub frequency equation as a trial: its count below omega and
    /// its determinant (held hub: no poles of its own).
    fn from(c: Characteristic) -> Trial {
        Trial {
            count: c.below,
            poles: 0,
            negative: c.negative,
            log_abs: c.log_det,
        }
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
        |omega| branch.characteristic(omega).into(),
        index,
        estimate,
        spread,
    )
}

/// Brent's method (Brent 1973, "zeroin": inverse quadratic interpolation
/// and secant steps, bisection whenever they do not shrink the bracket
/// fast enough) on sign * exp(ln|f| - ref) for the single root in (a, b);
/// returns once the bracket is within 4 ulps of the root. It replaced the
/// Illinois method here, which needed 1.6 times the evaluations (14.7
/// against 9.3 per root on the UH-60A fan plot's TMM correction): a
/// regula falsi keeps one end fixed until its weight is halved enough, and
/// every evaluation is a full blade (or tree) transfer.
pub(crate) fn refine(
    eval: &mut impl FnMut(f64) -> Trial,
    lo: (f64, Trial),
    hi: (f64, Trial),
) -> f64 {
    let ((a0, ta), (b0, tb)) = (lo, hi);
    let reference = ta.log_abs.max(tb.log_abs);
    let value = |t: &Trial| {
        let v = (t.log_abs - reference).clamp(-700.0, 700.0).exp();
        if t.negative {
            -v
        } else {
            v
        }
    };
    let (mut a, mut fa) = (a0, value(&ta));
    let (mut b, mut fb) = (b0, value(&tb));
    if (fa < 0.0) == (fb < 0.0) {
        // No sign change to follow (the counts said one root): the middle.
        return 0.5 * (a + b);
    }
    // b: best estimate; c: the other end of the bracket; a: previous b.
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb < 0.0) == (fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs();
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let (qa, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = value(&eval(b));
    }
    b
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
    find_frequencies(|omega| branch.characteristic(omega).into(), count, scale)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A trial of a plain function f: sign and ln |f|, no count.
    fn trial_of(f: f64) -> Trial {
        Trial {
            count: 0,
            poles: 0,
            negative: f < 0.0,
            log_abs: f.abs().ln(),
        }
    }

    /// Brent's refinement finds closed-form roots to 4 ulps: a cubic
    /// (root 2^(1/3)), cos (pi/2) and a steep exponential ramp with a root
    /// near one end (e^(40 (x - 1)) - e^(-4), root 0.9); the bracket width
    /// it stops at (4 ulps) is the tolerance. Evaluations are counted too:
    /// far fewer than the ~52 of a bisection to the same width.
    #[test]
    fn refine_finds_closed_form_roots() {
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 3] = [
            (|x| x * x * x - 2.0, 1.0, 2.0, 2f64.cbrt()),
            (f64::cos, 1.0, 2.5, std::f64::consts::FRAC_PI_2),
            (
                |x| (40.0 * (x - 1.0)).exp() - (-4.0f64).exp(),
                0.0,
                1.5,
                0.9,
            ),
        ];
        for (f, a, b, root) in cases {
            let mut evaluations = 0;
            let mut eval = |x: f64| {
                evaluations += 1;
                trial_of(f(x))
            };
            let (ta, tb) = (trial_of(f(a)), trial_of(f(b)));
            let got = refine(&mut eval, (a, ta), (b, tb));
            assert!(
                (got - root).abs() <= 4.0 * f64::EPSILON * root,
                "{got} vs {root}"
            );
            assert!(evaluations < 30, "{evaluations} evaluations");
        }
    }
}
