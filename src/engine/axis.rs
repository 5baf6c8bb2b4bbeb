//! A strictly rising table axis that remembers the segment of its last lookup.
//!
//! An engine step looks the maps up at nearly the same point again and again (the RK4
//! stages, the interturbine iterations), so the remembered segment is tried first and
//! the binary search runs only when it misses. Both give the same segment, so a lookup
//! returns the same bits either way.

use std::ops::Deref;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Axis values (strictly rising, at least two; checked on reading) and the last segment.
#[derive(Debug, Default)]
pub(super) struct Axis {
    values: Vec<f64>,
    last: AtomicUsize,
}

impl Axis {
    pub(super) fn new(values: Vec<f64>) -> Self {
        Axis {
            values,
            last: AtomicUsize::new(0),
        }
    }

    /// Index `i` of the segment [x_i, x_i+1] holding `x` (edge segments outside) and the
    /// weight of x_i+1.
    pub(super) fn segment(&self, x: f64) -> (usize, f64) {
        let xs = &self.values;
        let edge = xs.len() - 2;
        let hint = self.last.load(Ordering::Relaxed).min(edge);
        // Segment i holds x when x_i <= x < x_i+1, the edge segments open outwards: the
        // same i as the binary search for the first value above x, clamped to 1..len-1.
        let holds = |i: usize| (i == 0 || xs[i] <= x) && (i == edge || x < xs[i + 1]);
        let i = if holds(hint) {
            hint
        } else {
            let i = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1) - 1;
            self.last.store(i, Ordering::Relaxed);
            i
        };
        (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
    }
}

impl Deref for Axis {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values
    }
}

impl Clone for Axis {
    fn clone(&self) -> Self {
        Axis {
            values: self.values.clone(),
            last: AtomicUsize::new(self.last.load(Ordering::Relaxed)),
        }
    }
}

/// Axes are equal when their values are (the remembered segment is a cache).
impl PartialEq for Axis {
    fn eq(&self, other: &Self) -> bool {
        self.values == other.values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The binary search alone: the segment rule the remembered segment must reproduce.
    fn searched(xs: &[f64], x: f64) -> usize {
        xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1) - 1
    }

    #[test]
    fn remembered_segment_gives_the_binary_search_answer_in_any_order() {
        let xs = vec![0.5, 0.6, 0.75, 0.9, 1.0, 1.1];
        let axis = Axis::new(xs.clone());
        // Knots, midpoints, both outsides, repeats and jumps, in an order that hits and
        // misses the remembered segment.
        let mut probes = vec![0.0, 0.5, 0.5, 0.55, 1.2, 1.1, 1.05, 0.6, 0.6, 0.59999, 0.9];
        probes.extend((0..200).map(|k| 0.4 + 0.8 * ((k * 37) % 200) as f64 / 200.0));
        probes.push(f64::NAN);
        for x in probes {
            let (i, w) = axis.segment(x);
            let j = searched(&xs, x);
            assert_eq!(i, j, "x = {x}");
            let expect = (x - xs[j]) / (xs[j + 1] - xs[j]);
            assert!(w.to_bits() == expect.to_bits() || (w.is_nan() && expect.is_nan()));
        }
    }

    #[test]
    fn two_values_have_one_segment() {
        let axis = Axis::new(vec![1.0, 2.0]);
        assert_eq!(axis.segment(-5.0), (0, -6.0));
        assert_eq!(axis.segment(3.0), (0, 2.0));
        assert_eq!(axis.segment(1.5).0, 0);
    }
}
