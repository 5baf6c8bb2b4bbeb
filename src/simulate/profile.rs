//! Time laws of prescribed speeds, gear-ratio schedules and torque tables: value,
//! rate and exact integral at any time.

use std::f64::consts::PI;

/// A scalar function of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// The same value at every time.
    Constant(f64),
    /// Seed 003's speed law: hold `from` until `start`, then
    /// `from + (to - from) (1 - cos(pi (t - start) / duration)) / 2` for `duration`,
    /// then hold `to`; with `back_at`, a second half-cosine of the same duration from
    /// `to` back to `from` starts at `back_at` (>= start + duration).
    HalfCosine {
        /// Initial value.
        from: f64,
        /// Value after the transition.
        to: f64,
        /// Start of the transition, s.
        start: f64,
        /// Transition time, s (> 0).
        duration: f64,
        /// Start of the return transition, s.
        back_at: Option<f64>,
    },
    /// Piecewise-linear through `(t, value)` points (times increasing), held constant
    /// before the first and after the last point.
    Table(Vec<(f64, f64)>),
}

impl Profile {
    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Profile::Constant(v) => *v,
            Profile::HalfCosine { .. } => self.half_cosine(t).0,
            Profile::Table(points) => table_value(points, t),
        }
    }

    /// Time derivative at `t` (the right derivative at a table corner).
    pub fn rate(&self, t: f64) -> f64 {
        match self {
            Profile::Constant(_) => 0.0,
            Profile::HalfCosine { .. } => self.half_cosine(t).1,
            Profile::Table(points) => table_rate(points, t),
        }
    }

    /// Exact integral from 0 to `t`.
    pub fn integral(&self, t: f64) -> f64 {
        match self {
            Profile::Constant(v) => v * t,
            Profile::HalfCosine { .. } => self.half_cosine(t).2,
            Profile::Table(points) => table_integral(points, t),
        }
    }

    /// Whether the value changes anywhere in the open interval (t0, t1).
    pub fn varies_between(&self, t0: f64, t1: f64) -> bool {
        match self {
            Profile::Constant(_) => false,
            Profile::HalfCosine {
                start,
                duration,
                back_at,
                from,
                to,
            } => {
                let overlaps = |a: f64| t1 > a && t0 < a + duration;
                from != to && (overlaps(*start) || back_at.is_some_and(overlaps))
            }
            Profile::Table(points) => points
                .windows(2)
                .any(|w| w[0].1 != w[1].1 && t1 > w[0].0 && t0 < w[1].0),
        }
    }

    /// Largest and smallest value taken over all times.
    pub fn range(&self) -> (f64, f64) {
        match self {
            Profile::Constant(v) => (*v, *v),
            Profile::HalfCosine { from, to, .. } => (from.min(*to), from.max(*to)),
            Profile::Table(points) => points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.1), hi.max(p.1))
                }),
        }
    }

    /// (value, rate, integral from 0) of the half-cosine law.
    fn half_cosine(&self, t: f64) -> (f64, f64, f64) {
        let Profile::HalfCosine {
            from,
            to,
            start,
            duration,
            back_at,
        } = *self
        else {
            return (0.0, 0.0, 0.0);
        };
        // One transition a -> b starting at s: value, rate and integral of (value - a) from s.
        let ramp = |t: f64, s: f64, a: f64, b: f64| -> (f64, f64, f64) {
            let d = b - a;
            if t <= s {
                return (a, 0.0, 0.0);
            }
            if t >= s + duration {
                return (b, 0.0, d * (t - s - duration / 2.0));
            }
            let x = PI * (t - s) / duration;
            let value = a + d * (1.0 - x.cos()) / 2.0;
            let rate = d * PI / (2.0 * duration) * x.sin();
            let excess = d / 2.0 * ((t - s) - duration / PI * x.sin());
            (value, rate, excess)
        };
        let (v1, r1, e1) = ramp(t, start, from, to);
        let (v, r, e) = match back_at {
            Some(b) if t > b => {
                let (v2, r2, e2) = ramp(t, b, to, from);
                (v2, r1 + r2, e1 + e2)
            }
            _ => (v1, r1, e1),
        };
        (v, r, from * t + e)
    }
}

fn table_value(p: &[(f64, f64)], t: f64) -> f64 {
    match p.iter().position(|q| q.0 > t) {
        None => p.last().map_or(0.0, |q| q.1),
        Some(0) => p[0].1,
        Some(i) => {
            let (a, b) = (p[i - 1], p[i]);
            a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
        }
    }
}

fn table_rate(p: &[(f64, f64)], t: f64) -> f64 {
    match p.iter().position(|q| q.0 > t) {
        None | Some(0) => 0.0,
        Some(i) => (p[i].1 - p[i - 1].1) / (p[i].0 - p[i - 1].0),
    }
}

fn table_integral(p: &[(f64, f64)], t: f64) -> f64 {
    // Integral from 0 to t of the held/interpolated table, by segments.
    let area = |a: f64, b: f64| -> f64 {
        // Trapezoid of the (linear) table between a and b, which lie in one piece.
        (b - a) * (table_value(p, a) + table_value(p, b)) / 2.0
    };
    let (lo, hi, sign) = if t >= 0.0 {
        (0.0, t, 1.0)
    } else {
        (t, 0.0, -1.0)
    };
    let mut cuts: Vec<f64> = vec![lo];
    cuts.extend(p.iter().map(|q| q.0).filter(|&x| x > lo && x < hi));
    cuts.push(hi);
    sign * cuts.windows(2).map(|w| area(w[0], w[1])).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numeric_integral(p: &Profile, t: f64) -> f64 {
        // Composite Simpson with 20 000 panels: error ~ h^4 f'''' << 1e-9 for these laws.
        let n = 20_000;
        let h = t / n as f64;
        let mut s = p.value(0.0) + p.value(t);
        for i in 1..n {
            s += p.value(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn half_cosine_holds_transitions_and_returns() {
        let p = Profile::HalfCosine {
            from: 27.0,
            to: 21.6,
            start: 1.0,
            duration: 3.0,
            back_at: Some(6.0),
        };
        assert_eq!(p.value(0.5), 27.0);
        // Midpoint of the transition: (1 - cos(pi/2))/2 = 1/2.
        assert!((p.value(2.5) - 24.3).abs() < 1e-12);
        assert_eq!(p.value(5.0), 21.6);
        assert!((p.value(7.5) - 24.3).abs() < 1e-12);
        assert_eq!(p.value(10.0), 27.0);
        // Peak rate (to - from) pi / (2 duration) at mid-transition.
        assert!((p.rate(2.5) + 5.4 * PI / 6.0).abs() < 1e-12);
        for t in [0.7, 2.0, 4.0, 5.5, 7.0, 9.5, 12.0] {
            let exact = p.integral(t);
            let simpson = numeric_integral(&p, t);
            assert!(
                (exact - simpson).abs() < 1e-8,
                "t = {t}: {exact} vs {simpson}"
            );
            // Rate against a central difference (h = 1e-6: error ~ 1e-10).
            let fd = (p.value(t + 1e-6) - p.value(t - 1e-6)) / 2e-6;
            assert!((p.rate(t) - fd).abs() < 1e-6, "t = {t}");
        }
    }

    #[test]
    fn tables_interpolate_hold_and_integrate() {
        let p = Profile::Table(vec![(1.0, 0.0), (2.0, 10.0), (4.0, 10.0), (5.0, -10.0)]);
        assert_eq!(p.value(0.0), 0.0);
        assert_eq!(p.value(1.5), 5.0);
        assert_eq!(p.value(4.5), 0.0);
        assert_eq!(p.value(9.0), -10.0);
        assert_eq!(p.rate(1.5), 10.0);
        // By hand: 0 + 5 + 20 + 0 + (6 - 5) * -10 = 15 at t = 6.
        assert!((p.integral(6.0) - 15.0).abs() < 1e-12);
        assert!((p.integral(3.3) - numeric_integral(&p, 3.3)).abs() < 1e-6);
        assert!(p.varies_between(1.5, 1.6));
        assert!(!p.varies_between(2.0, 4.0));
    }
}
