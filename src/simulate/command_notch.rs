//! Notch filters at rotor harmonics on the controller's command.
//!
//! The LQR is a static gain on the state; the forced n/rev response of the blades and the
//! drive train is part of that state, so the machines answer it at n/rev and put an n/rev
//! torque into the drive train that the open loop does not have (docs/control.md, "Closed
//! loop in time"). A notch at each listed order of the reference node's speed removes
//! those lines from the command while leaving the low-frequency drive-train mode (about
//! 1 Hz against a 4/rev of 13.8-17.2 Hz on the UH-60A) nearly untouched; its centre follows
//! the speed sample by sample, as in the torsional notch of an engine governor.
//!
//! Each notch is the second-order bilinear design of Orfanidis ("Introduction to Signal
//! Processing", 1996, sect. 11.3; the one of `scipy.signal.iirnotch`): for the centre w0
//! and the -3 dB width dw = w0 / Q (rad per sample), with g = 1 / (1 + tan(dw / 2)),
//! `H(z) = g (1 - 2 cos w0 z^-1 + z^-2) / (1 - 2 g cos w0 z^-1 + (2 g - 1) z^-2)`:
//! zero at w0, unit gain at DC (so u = 0 in steady state is kept) and at Nyquist, and the
//! two half-power frequencies exactly dw apart.

use crate::signal::{sosfilt_sample, Section};

/// Default quality factor of a notch (centre over -3 dB width).
pub const DEFAULT_NOTCH_QUALITY: f64 = 2.0;

/// The notch of centre `w0` and quality `q`, both per sample (`w0` in (0, pi)).
pub fn notch_section(w0: f64, q: f64) -> Section {
    let g = 1.0 / (1.0 + (0.5 * w0 / q).tan());
    let c = w0.cos();
    [g, -2.0 * g * c, g, 1.0, -2.0 * g * c, 2.0 * g - 1.0]
}

/// Notches at rotor orders on every machine command.
#[derive(Clone, Debug)]
pub(crate) struct CommandNotch {
    orders: Vec<f64>,
    quality: f64,
    period: f64,
    /// Per input, one state per order; empty until the first sample.
    states: Vec<Vec<[f64; 2]>>,
    sections: Vec<Section>,
}

impl CommandNotch {
    /// Notches at `orders` per revolution, quality `quality`, for samples `period` s apart.
    pub(crate) fn new(orders: &[f64], quality: f64, period: f64) -> Self {
        CommandNotch {
            orders: orders.to_vec(),
            quality,
            period,
            states: Vec::new(),
            sections: Vec::with_capacity(orders.len()),
        }
    }

    /// Filter this sample's `command` (one per machine) with the notches centred on the
    /// orders of `speed` (rad/s of the reference node). A centre is kept below the Nyquist
    /// frequency (the reader refuses schedules whose lines reach it); at standstill a notch
    /// is the identity.
    pub(crate) fn apply(&mut self, speed: f64, command: &mut [f64]) {
        self.sections.clear();
        for &n in &self.orders {
            let w0 = (n * speed.abs() * self.period).min(std::f64::consts::PI * (1.0 - 1e-9));
            self.sections.push(notch_section(w0, self.quality));
        }
        if self.states.is_empty() {
            // Start at the steady state of the first command: `sosfilt_zi`'s state for a
            // unit DC gain, written out because `sosfilt_zi` refuses the standstill notch
            // (w0 = 0: numerator and denominator both (1 - z^-1)^2, DC gain 0/0).
            self.states = command
                .iter()
                .map(|&u| {
                    self.sections
                        .iter()
                        .map(|s| [u * (s[1] - s[4]) + u * (s[2] - s[5]), u * (s[2] - s[5])])
                        .collect()
                })
                .collect();
        }
        for (u, state) in command.iter_mut().zip(&mut self.states) {
            *u = sosfilt_sample(&self.sections, state, *u);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::magnitude_response;
    use std::f64::consts::PI;

    const FS: f64 = 1000.0;

    fn gain(s: Section, f: f64) -> f64 {
        magnitude_response(&[s], f, FS)
    }

    #[test]
    fn the_notch_has_its_zero_unit_ends_and_exact_width() {
        // Independent of the formula: the response evaluated on the unit circle. Zero at
        // the centre to 1e-12 (the numerator's rounding, about 1e-16, over the denominator's
        // distance from zero, about 1 - r), unit gain at DC and Nyquist to 1e-12; the two
        // half-power frequencies, found by bisection, are dw = w0 / Q apart (1e-9 Hz:
        // the bisection's resolution).
        for (f0, q) in [(13.78, 2.0), (17.2, 5.0), (120.0, 1.0)] {
            let s = notch_section(2.0 * PI * f0 / FS, q);
            assert!(gain(s, f0) < 1e-12, "{}", gain(s, f0));
            assert!((gain(s, 0.0) - 1.0).abs() < 1e-12);
            assert!((gain(s, 0.5 * FS - 1e-9) - 1.0).abs() < 1e-12);
            let half = |lo: f64, hi: f64, rising: bool| {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if (gain(s, m).powi(2) > 0.5) == rising {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                0.5 * (a + b)
            };
            let (f1, f2) = (half(0.0, f0, false), half(f0, 0.5 * FS, true));
            assert!(((f2 - f1) - f0 / q).abs() < 1e-9, "{f1} {f2} {}", f0 / q);
        }
    }

    #[test]
    fn a_constant_command_passes_and_the_order_line_is_removed() {
        // Rotor at 21.6 rad/s, 4/rev = 13.75 Hz, 1 kHz samples. A constant command passes
        // from the first sample (to 1e-12, rounding); a 4/rev command decays to below 1e-3
        // of its amplitude within 1 s (the notch's transient decays as r^n, r^2 = 2 g - 1);
        // a 1 Hz command keeps its amplitude to the analytic |H(1 Hz)| (1e-3: sampled crest).
        let speed = 21.6;
        let f4 = 4.0 * speed / (2.0 * PI);
        let mut notch = CommandNotch::new(&[4.0], 2.0, 1.0 / FS);
        for _ in 0..500 {
            let mut u = [350.0];
            notch.apply(speed, &mut u);
            assert!((u[0] - 350.0).abs() < 1e-12 * 350.0, "{}", u[0]);
        }
        for (f, expect) in [
            (f4, 0.0),
            (1.0, gain(notch_section(2.0 * PI * f4 / FS, 2.0), 1.0)),
        ] {
            let mut notch = CommandNotch::new(&[4.0], 2.0, 1.0 / FS);
            let mut peak: f64 = 0.0;
            for n in 0..4000 {
                let mut u = [(2.0 * PI * f * n as f64 / FS).sin()];
                notch.apply(speed, &mut u);
                if n >= 2000 {
                    peak = peak.max(u[0].abs());
                }
            }
            assert!((peak - expect).abs() < 1e-3, "{f} Hz: {peak} vs {expect}");
        }
    }
}
