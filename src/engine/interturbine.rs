//! The pressure between the turbines: the root of the power turbine's flow
//! mismatch in ln P45, started from the previous evaluation's root and slope.
//!
//! Consecutive evaluations of an integrator are close, so the last root is
//! within ~1e-5 (in ln P45) of the next one and the last slope within a few
//! per cent: one quasi-Newton step with the old slope and one or two secant
//! steps then meet the tolerance, instead of a finite-difference probe and
//! three or four secant steps. The bracketed Illinois method is the fallback
//! when the steps leave the interval or stall.

/// Where a solve started and what it learnt for the next one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    /// ln P45 to try first.
    pub ln_pressure: f64,
    /// d residual / d ln P45 near there (not positive or not finite: unknown).
    pub slope: f64,
}

/// Root of a residual increasing in `ln p` on (`la`, `lb`) (bounds of ln p), to
/// |residual| <= tol. `f` takes ln p. Returns the root and the secant slope of the last step
/// (`start.slope` when no step was taken), or `None` when the residual does not
/// change sign on the interval.
pub fn solve(
    f: impl Fn(f64) -> f64,
    la: f64,
    lb: f64,
    start: Start,
    tol: f64,
) -> Option<(f64, f64)> {
    let inside = |x: f64| x > la && x < lb;
    let mut slope = start.slope;
    if inside(start.ln_pressure) {
        let mut x0 = start.ln_pressure;
        let mut f0 = f(x0);
        if f0.abs() <= tol {
            return Some((x0, slope));
        }
        // First step: quasi-Newton with the old slope, else a probe for one.
        let mut x1 = if slope > 0.0 && slope.is_finite() {
            x0 - f0 / slope
        } else {
            x0 + 1e-5
        };
        for _ in 0..12 {
            if !inside(x1) {
                break;
            }
            let f1 = f(x1);
            // Keep a slope only from points far enough apart for rounding (1e-16
            // of a residual of order 1) to stay below 1e-7 of it.
            if f1 != f0 && (x1 - x0).abs() > 1e-9 {
                slope = (f1 - f0) / (x1 - x0);
            }
            if f1.abs() <= tol {
                return Some((x1, slope));
            }
            if f1 == f0 {
                break;
            }
            let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
            (x0, f0) = (x1, f1);
            x1 = x2;
        }
    }
    let (mut a, mut b) = (la, lb);
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa < 0.0 && fb > 0.0) {
        return None;
    }
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc.abs() <= tol || (b - a).abs() < 1e-15 {
            return Some((c, slope));
        }
        if fc > 0.0 {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A choked-turbine-like residual: flow ~ p sqrt(1 - (p5/p)^2) against a target.
    fn residual(x: f64) -> f64 {
        let p = x.exp();
        let r = 1.0 / p;
        p * (1.0 - r * r).max(0.0).sqrt() / 3.0 - 1.0
    }

    /// The root by bisection (second method), to the last bit.
    fn bisected() -> f64 {
        let (mut a, mut b) = (1.0001_f64.ln(), 10.0_f64.ln());
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if residual(m) < 0.0 {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    }

    #[test]
    fn warm_and_cold_starts_find_the_bisected_root() {
        let root = bisected();
        // |residual| <= 1e-13 and slope ~1 in ln p: the root to ~1e-13.
        for start in [
            Start {
                ln_pressure: root + 1e-5,
                slope: 1.05,
            },
            Start {
                ln_pressure: root - 1e-3,
                slope: f64::NAN,
            },
            Start {
                ln_pressure: 0.5,
                slope: 0.0,
            },
            Start {
                ln_pressure: 50.0,
                slope: 1.0,
            },
        ] {
            let (x, _) = solve(residual, 1e-9, 10.0_f64.ln(), start, 1e-13).unwrap();
            assert!((x - root).abs() < 2e-13, "{start:?}: {x} vs {root}");
        }
    }

    #[test]
    fn a_warm_start_needs_few_residuals_and_returns_the_slope() {
        let root = bisected();
        let calls = Cell::new(0);
        let counted = |x: f64| {
            calls.set(calls.get() + 1);
            residual(x)
        };
        let start = Start {
            ln_pressure: root + 1e-5,
            slope: 1.0,
        };
        let (x, slope) = solve(counted, 1e-9, 10.0_f64.ln(), start, 1e-13).unwrap();
        assert!((x - root).abs() < 2e-13);
        // Quasi-Newton then secant from 1e-5 away: error 1e-5 -> ~1e-7 -> ~1e-12 -> root.
        assert!(calls.get() <= 4, "{} residuals", calls.get());
        // The slope is a secant of the residual over at most 1e-5 next to the root:
        // against the derivative there (central difference, step 1e-6, error
        // ~1e-10) it differs by the curvature term |f''/f'| 1e-5 / 2 ~ 1e-5.
        let d = (residual(root + 1e-6) - residual(root - 1e-6)) / 2e-6;
        assert!((slope - d).abs() < 1e-4 * d, "{slope} vs {d}");
    }

    #[test]
    fn no_sign_change_is_no_root() {
        let start = Start {
            ln_pressure: 1.0,
            slope: 1.0,
        };
        assert!(solve(|x| x + 100.0, 1e-9, 10.0_f64.ln(), start, 1e-13).is_none());
    }
}
