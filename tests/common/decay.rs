//! Free-decay fit of a simulated response.

/// Decay rate (1/s) and damped angular frequency (rad/s) of the positive peaks of `y` at
/// times in (`from`, `to`): peaks refined by a parabola through three samples, the log
/// amplitude fitted by least squares against time, the period from the first and last
/// peak.
pub fn decay(t: &[f64], y: &[f64], from: f64, to: f64) -> (f64, f64) {
    let h = t[1] - t[0];
    let mut peaks = Vec::new();
    for i in 1..y.len() - 1 {
        let inside = t[i] > from && t[i] < to;
        if inside && y[i] > 0.0 && y[i] >= y[i - 1] && y[i] > y[i + 1] {
            let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            peaks.push((t[i] + d * h, b - 0.25 * (a - c) * d));
        }
    }
    let n = peaks.len() as f64;
    let (st, sl) = peaks
        .iter()
        .fold((0.0, 0.0), |(s1, s2), &(ti, a)| (s1 + ti, s2 + a.ln()));
    let (mt, ml) = (st / n, sl / n);
    let (num, den) = peaks.iter().fold((0.0, 0.0), |(p, q), &(ti, a)| {
        (p + (ti - mt) * (a.ln() - ml), q + (ti - mt).powi(2))
    });
    let period = (peaks[peaks.len() - 1].0 - peaks[0].0) / (n - 1.0);
    (-num / den, 2.0 * std::f64::consts::PI / period)
}
