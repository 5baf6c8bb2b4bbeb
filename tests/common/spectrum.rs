//! Spectral peaks of sampled signals (Hann-windowed DTFT), for frequency checks.

use std::f64::consts::PI;

/// |DTFT| of the Hann-windowed signal at frequency f (Hz).
pub fn hann_dtft(x: &[f64], dt: f64, f: f64) -> f64 {
    let n = x.len();
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos();
        let ph = 2.0 * PI * f * k as f64 * dt;
        re += w * v * ph.cos();
        im -= w * v * ph.sin();
    }
    (re * re + im * im).sqrt()
}

/// Local maxima of the Hann DTFT: FFT-bin maxima refined by golden-section search
/// within one bin (the frequency of an isolated undamped tone is found exactly; the
/// bias from neighbours more than 3 bins away stays below a tenth of a bin, Hann
/// side lobes falling as 1/d^3). Returns (Hz, amplitude), largest first.
pub fn peaks(x: &[f64], dt: f64, below_hz: f64) -> Vec<(f64, f64)> {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let df = 1.0 / (x.len() as f64 * dt);
    let bins: Vec<f64> = (0..(below_hz / df) as usize)
        .map(|k| hann_dtft(&x, dt, k as f64 * df))
        .collect();
    let mut out = Vec::new();
    for k in 2..bins.len() - 1 {
        if bins[k] > bins[k - 1] && bins[k] >= bins[k + 1] {
            let (mut a, mut b) = ((k - 1) as f64 * df, (k + 1) as f64 * df);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..40 {
                let (c, d) = (b - g * (b - a), a + g * (b - a));
                if hann_dtft(&x, dt, c) > hann_dtft(&x, dt, d) {
                    b = d;
                } else {
                    a = c;
                }
            }
            let f = 0.5 * (a + b);
            out.push((f, hann_dtft(&x, dt, f)));
        }
    }
    out.sort_by(|p, q| q.1.total_cmp(&p.1));
    // Hann side lobes: -31 dB at 2.5 bins, falling 18 dB per octave (below 1e-2 of the
    // main lobe beyond 5 bins). Keep the maxima that are not side lobes of a larger one.
    let mut kept: Vec<(f64, f64)> = Vec::new();
    for p in out {
        if kept.iter().all(|q| (q.0 - p.0).abs() > 5.0 * df) {
            kept.push(p);
        }
    }
    kept
}
