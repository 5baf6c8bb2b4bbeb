//! Filtering with second-order sections: causal (`sosfilt`) and zero-phase (`sosfiltfilt`),
//! as `scipy.signal.sosfilt`, `sosfilt_zi` and `sosfiltfilt` with their defaults.

use super::series::check_finite;
use super::{Section, SignalError};

/// Checks that there is at least one section and every section is finite with `a0 = 1`.
fn check_sos(sos: &[Section]) -> Result<(), SignalError> {
    if sos.is_empty() {
        return Err(SignalError::EmptyFilter);
    }
    match sos
        .iter()
        .position(|s| s[3] != 1.0 || s.iter().any(|c| !c.is_finite()))
    {
        Some(index) => Err(SignalError::BadSection { index }),
        None => Ok(()),
    }
}

/// Runs the cascade over `samples` in place, direct form II transposed, from `state`
/// (one `[z0, z1]` per section), which is left at the final state.
fn run<'a>(sos: &[Section], state: &mut [[f64; 2]], samples: impl Iterator<Item = &'a mut f64>) {
    for v in samples {
        let mut x = *v;
        for (s, z) in sos.iter().zip(state.iter_mut()) {
            let y = s[0] * x + z[0];
            z[0] = s[1] * x - s[4] * y + z[1];
            z[1] = s[2] * x - s[5] * y;
            x = y;
        }
        *v = x;
    }
}

/// One sample through the cascade from `state`, which is advanced: the per-sample form of
/// [`sosfilt_with_state`] for filters running inside a time loop. The sections are not
/// checked here (check them once with [`sosfilt_zi`] or [`sosfilt`]).
pub fn sosfilt_sample(sos: &[Section], state: &mut [[f64; 2]], x: f64) -> f64 {
    let mut y = x;
    run(sos, state, std::iter::once(&mut y));
    y
}

/// Causal filtering of `x` through the sections from rest (zero initial state).
///
/// Each section is direct form II transposed: `y = b0 x + z0`,
/// `z0 <- b1 x - a1 y + z1`, `z1 <- b2 x - a2 y`; the same arithmetic as
/// `scipy.signal.sosfilt(sos, x)`.
///
/// # Errors
/// [`SignalError::EmptyFilter`], [`SignalError::BadSection`] for a non-finite
/// coefficient or `a0 != 1`, [`SignalError::NonFinite`] for a NaN or infinite sample.
pub fn sosfilt(sos: &[Section], x: &[f64]) -> Result<Vec<f64>, SignalError> {
    let mut state = vec![[0.0; 2]; sos.len()];
    sosfilt_with_state(sos, x, &mut state)
}

/// Causal filtering of `x` from the initial state `state` (`zi` of scipy, one `[z0, z1]`
/// per section), which is updated to the final state (`zf`).
///
/// # Errors
/// As [`sosfilt`]; [`SignalError::StateMismatch`] if `state` has not one entry per
/// section.
pub fn sosfilt_with_state(
    sos: &[Section],
    x: &[f64],
    state: &mut [[f64; 2]],
) -> Result<Vec<f64>, SignalError> {
    check_sos(sos)?;
    check_finite(x)?;
    if state.len() != sos.len() {
        return Err(SignalError::StateMismatch {
            states: state.len(),
            sections: sos.len(),
        });
    }
    let mut y = x.to_vec();
    run(sos, state, y.iter_mut());
    Ok(y)
}

/// Initial state for which a unit step input is at steady state (`scipy.signal.sosfilt_zi`).
///
/// Section i sees the DC gain `g` of the sections before it as its steady input and holds
/// `z1 = g (b2 - a2 h)`, `z0 = g (b1 - a1 h) + z1`, where `h = sum(b) / sum(a)` is its own
/// DC gain. Multiply by the first sample to start a signal without a transient.
///
/// # Errors
/// As [`sosfilt`] for the sections; [`SignalError::BadSection`] for a section with a pole
/// at z = 1 (`sum(a) = 0`), which has no steady state.
pub fn sosfilt_zi(sos: &[Section]) -> Result<Vec<[f64; 2]>, SignalError> {
    check_sos(sos)?;
    let mut scale = 1.0;
    let mut zi = Vec::with_capacity(sos.len());
    for (index, s) in sos.iter().enumerate() {
        let den = s[3] + s[4] + s[5];
        if den == 0.0 {
            return Err(SignalError::BadSection { index });
        }
        let h = (s[0] + s[1] + s[2]) / den;
        let z1 = s[2] - s[5] * h;
        let z0 = s[1] - s[4] * h + z1;
        zi.push([scale * z0, scale * z1]);
        scale *= h;
    }
    Ok(zi)
}

/// Samples of odd extension that [`sosfiltfilt`] adds at each end, as scipy's default
/// `padlen = 3 * (2 * len(sos) + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))`.
pub fn filtfilt_padlen(sos: &[Section]) -> usize {
    let b2_zero = sos.iter().filter(|s| s[2] == 0.0).count();
    let a2_zero = sos.iter().filter(|s| s[5] == 0.0).count();
    3 * (2 * sos.len() + 1 - b2_zero.min(a2_zero))
}

/// Zero-phase filtering: forward then backward through the sections, as
/// `scipy.signal.sosfiltfilt(sos, x)` with its defaults (`padtype="odd"`, default padlen).
///
/// The signal is extended at each end by `p =` [`filtfilt_padlen`] samples of odd
/// extension, `2 x[0] - x[p], .., 2 x[0] - x[1]` before and
/// `2 x[N-1] - x[N-2], .., 2 x[N-1] - x[N-1-p]` after; the forward pass
/// starts from [`sosfilt_zi`] times the first extended sample, the backward pass from
/// `sosfilt_zi` times the last forward output; the padding is then removed. The
/// magnitude response is squared and the phase is zero.
///
/// # Errors
/// As [`sosfilt`] and [`sosfilt_zi`]; [`SignalError::TooShortForPadding`] unless the
/// signal is longer than the padding.
pub fn sosfiltfilt(sos: &[Section], x: &[f64]) -> Result<Vec<f64>, SignalError> {
    check_sos(sos)?;
    check_finite(x)?;
    let zi = sosfilt_zi(sos)?;
    let n = x.len();
    let pad = filtfilt_padlen(sos);
    if n <= pad {
        return Err(SignalError::TooShortForPadding {
            len: n,
            padlen: pad,
        });
    }
    let (first, last) = (x[0], x[n - 1]);
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|i| 2.0 * first - x[i]));
    ext.extend_from_slice(x);
    ext.extend((1..=pad).map(|i| 2.0 * last - x[n - 1 - i]));

    let scaled = |v: f64| zi.iter().map(|z| [z[0] * v, z[1] * v]).collect::<Vec<_>>();
    let mut state = scaled(ext[0]);
    run(sos, &mut state, ext.iter_mut());
    let mut state = scaled(ext[ext.len() - 1]);
    run(sos, &mut state, ext.iter_mut().rev());
    ext.truncate(n + pad);
    ext.drain(..pad);
    Ok(ext)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{butter, magnitude_response, Band};
    use std::f64::consts::PI;

    const FS: f64 = 1000.0;

    #[test]
    fn first_order_section_is_the_difference_equation() {
        // y[n] = b0 x[n] + b1 x[n-1] - a1 y[n-1], evaluated by hand; exact (1e-15).
        let sos = [[0.5, 0.25, 0.0, 1.0, -0.5, 0.0]];
        let x = [1.0, 0.0, 2.0, -1.0];
        let y = sosfilt(&sos, &x).unwrap();
        let mut expect = [0.0; 4];
        for i in 0..4 {
            let prev_x = if i > 0 { x[i - 1] } else { 0.0 };
            let prev_y = if i > 0 { expect[i - 1] } else { 0.0 };
            expect[i] = 0.5 * x[i] + 0.25 * prev_x + 0.5 * prev_y;
        }
        for (a, b) in y.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15);
        }
    }

    #[test]
    fn one_sample_at_a_time_follows_the_difference_equation() {
        // Second-order section y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 by hand; exact (1e-15).
        let s = [0.2, 0.3, 0.1, 1.0, -0.6, 0.25];
        let x = [1.0, -2.0, 0.5, 3.0, 0.0, -1.0];
        let mut state = [[0.0; 2]];
        let mut expect = [0.0; 6];
        for i in 0..x.len() {
            let xi = |k: usize| if i >= k { x[i - k] } else { 0.0 };
            let yi = |k: usize| if i >= k { expect[i - k] } else { 0.0 };
            let hand = s[0] * x[i] + s[1] * xi(1) + s[2] * xi(2) - s[4] * yi(1) - s[5] * yi(2);
            expect[i] = hand;
            let y = sosfilt_sample(&[s], &mut state, x[i]);
            assert!(
                (y - expect[i]).abs() < 1e-15,
                "sample {i}: {y} vs {}",
                expect[i]
            );
        }
    }

    #[test]
    fn zi_makes_a_step_steady() {
        // A constant input started from zi * c stays at DC gain * c from the first sample.
        for band in [
            Band::Lowpass(30.0),
            Band::Highpass(30.0),
            Band::Bandstop(20.0, 90.0),
        ] {
            let sos = butter(5, band, FS).unwrap();
            let mut state: Vec<[f64; 2]> = sosfilt_zi(&sos)
                .unwrap()
                .iter()
                .map(|z| [2.5 * z[0], 2.5 * z[1]])
                .collect();
            let dc = magnitude_response(&sos, 0.0, FS); // 1 or 0: no sign ambiguity here
            let y = sosfilt_with_state(&sos, &[2.5; 200], &mut state).unwrap();
            for v in y {
                assert!((v - 2.5 * dc).abs() < 1e-12, "{band:?}: {v}");
            }
        }
    }

    #[test]
    fn filtfilt_of_a_passband_sine_is_the_sine_times_gain_squared() {
        // Zero phase, magnitude |H|^2: a long sine well inside the record is returned as
        // |H(f)|^2 times itself, with no delay. Tolerance 1e-9 away from the ends.
        let sos = butter(4, Band::Lowpass(50.0), FS).unwrap();
        let f = 40.0;
        let g2 = magnitude_response(&sos, f, FS).powi(2);
        let x: Vec<f64> = (0..4000)
            .map(|i| (2.0 * PI * f * i as f64 / FS).sin())
            .collect();
        let y = sosfiltfilt(&sos, &x).unwrap();
        for i in 1000..3000 {
            assert!(
                (y[i] - g2 * x[i]).abs() < 1e-9,
                "i = {i}: {} vs {}",
                y[i],
                g2 * x[i]
            );
        }
    }

    #[test]
    fn filtfilt_keeps_a_straight_line_away_from_the_ends() {
        // A lowpass has unit DC gain, so at steady state the forward pass delays a ramp by
        // the group delay at DC and the backward pass undoes it: zero phase returns the
        // line itself. The start transient (initial state fitted to a constant, not a
        // ramp) decays as the pole radius^n (< 0.93^n here); 1e-9 relative to the values
        // (up to 4e3) after 500 samples.
        let sos = butter(4, Band::Lowpass(50.0), FS).unwrap();
        let x: Vec<f64> = (0..2000).map(|i| 3.0 + 2.0 * i as f64).collect();
        let y = sosfiltfilt(&sos, &x).unwrap();
        for i in 500..1500 {
            assert!((y[i] - x[i]).abs() < 1e-9 * x[i], "{} vs {}", y[i], x[i]);
        }
    }

    #[test]
    fn padding_and_errors_follow_scipy() {
        let sos4 = butter(4, Band::Lowpass(50.0), FS).unwrap(); // 2 biquads
        let sos3 = butter(3, Band::Lowpass(50.0), FS).unwrap(); // first-order + biquad
        assert_eq!(filtfilt_padlen(&sos4), 15);
        assert_eq!(filtfilt_padlen(&sos3), 12);
        assert_eq!(
            sosfiltfilt(&sos4, &[0.0; 15]),
            Err(SignalError::TooShortForPadding {
                len: 15,
                padlen: 15
            })
        );
        assert_eq!(sosfiltfilt(&sos4, &[1.0; 16]).unwrap().len(), 16);
        assert!(matches!(
            sosfiltfilt(&sos4, &[0.0, 1.0, f64::NAN]),
            Err(SignalError::NonFinite { index: 2, .. })
        ));
        assert_eq!(sosfilt(&[], &[1.0]), Err(SignalError::EmptyFilter));
        let bad = [[1.0, 0.0, 0.0, 2.0, 0.0, 0.0]];
        assert_eq!(
            sosfilt(&bad, &[1.0]),
            Err(SignalError::BadSection { index: 0 })
        );
        let integrator = [[1.0, 0.0, 0.0, 1.0, -1.0, 0.0]];
        assert_eq!(
            sosfilt_zi(&integrator),
            Err(SignalError::BadSection { index: 0 })
        );
        let mut wrong = vec![[0.0; 2]; 3];
        assert_eq!(
            sosfilt_with_state(&sos4, &[1.0], &mut wrong),
            Err(SignalError::StateMismatch {
                states: 3,
                sections: 2
            })
        );
    }
}
