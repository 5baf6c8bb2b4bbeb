//! Following modes across a fan plot of rotors whose blades' lag, flap and
//! torsion are coupled (pitch, mass-axis offset): the lines must be whole
//! and their crossings with the n/rev lines must be those the per-speed
//! mode counts imply.

use rotordrive::analysis::campbell::{campbell, Campbell};
use rotordrive::analysis::{Method, Selection};

/// Modes below this frequency, Hz.
const LIMIT_HZ: f64 = 45.0;

/// The fan of `name` over 0.75:1.10:0.005 (71 speeds), harmonics 1-8.
fn fan(name: &str, method: Method) -> Campbell {
    let path = format!("{}/models/{name}", env!("CARGO_MANIFEST_DIR"));
    let model = rotordrive::input::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let speeds: Vec<f64> = (0..71).map(|i| 0.75 + 0.005 * i as f64).collect();
    let harmonics: Vec<u32> = (1..=8).collect();
    campbell(
        &model,
        method,
        &speeds,
        Selection::MaxFrequency(LIMIT_HZ),
        &harmonics,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Every line is whole: it exists at one unbroken run of speeds, and it
/// starts late or ends early only within 5 % of the limit (a mode entering
/// or leaving the selection; the highest modes here move by 0.1 Hz per
/// speed step, 2.25 Hz is 5 %). Its frequency is smooth: second
/// differences below 0.02 Hz, ten times the largest of these fans (2.2e-3
/// Hz, where the offset blade's flap 3 and torsion 1 veer); following a
/// neighbouring mode instead jumps by the gap between them (2 Hz where a
/// pitched blade's lag 2 and flap 3 veer).
fn assert_whole_lines(fan: &Campbell) {
    let steps = fan.speed_ratio.len();
    for line in &fan.lines {
        let present: Vec<usize> = (0..steps)
            .filter(|&s| line.frequency_hz[s].is_some())
            .collect();
        let (first, last) = (present[0], *present.last().unwrap());
        assert_eq!(present.len(), last - first + 1, "{} is broken", line.label);
        let f = |s: usize| line.frequency_hz[s].unwrap();
        for (end, at) in [(first, 0), (last, steps - 1)] {
            assert!(
                end == at || f(end) > 0.95 * LIMIT_HZ,
                "{} ends at step {end} at {} Hz, below the limit",
                line.label,
                f(end)
            );
        }
        for s in first + 1..last {
            let second = f(s + 1) - 2.0 * f(s) + f(s - 1);
            assert!(
                second.abs() < 0.02,
                "{} at step {s}: second difference {second} Hz",
                line.label
            );
        }
    }
}

/// The crossings with each n/rev line are as many as the modes that pass
/// below it from one speed to the next, counted from each speed's set of
/// frequencies alone (no tracking). Every frequency here grows more slowly
/// than the rotor speed, so modes only pass below the n/rev lines: the
/// count never falls. The 8/rev line stays below the limit (37.8 Hz at
/// 1.1 x), so no mode enters or leaves below it.
fn assert_crossings_match_counts(fan: &Campbell) {
    let x = &fan.speed_ratio;
    let top = fan.harmonics.iter().max().copied().unwrap_or(0) as f64;
    assert!(top * x[x.len() - 1] * fan.reference_frequency_hz < LIMIT_HZ);
    for &n in &fan.harmonics {
        let below = |s: usize| {
            let line = n as f64 * x[s] * fan.reference_frequency_hz;
            fan.lines
                .iter()
                .filter(|l| l.frequency_hz[s].is_some_and(|f| f < line))
                .count()
        };
        let mut passed = 0;
        for s in 1..x.len() {
            let (a, b) = (below(s - 1), below(s));
            assert!(b >= a, "{n}/rev: fewer modes below it at step {s}");
            passed += b - a;
        }
        let crossings = fan.crossings.iter().filter(|c| c.harmonic == n).count();
        assert_eq!(crossings, passed, "{n}/rev");
    }
}

/// The pitched UH-60A: lag and flap veer (lag 2 with flap 3 near 0.88 x,
/// the second collective lag with flap 2 near 1.08 x); the lines follow
/// the modes by their blades' shapes through the veerings. Until
/// 2026-12-24 they followed the dominant motion and broke there: 23 lines
/// and 28 crossings instead of 19 and 14.
#[test]
fn pitched_fan_lines_are_whole_through_the_veerings() {
    for method in [Method::Fem, Method::Tmm] {
        let fan = fan("uh60a_elastic_hover_pitch.toml", method);
        assert_whole_lines(&fan);
        assert_crossings_match_counts(&fan);
    }
}

/// The UH-60A with its mass-axis offset at zero pitch: flap 3 and torsion
/// 1 veer (until 2026-12-24: 23 lines and 23 crossings instead of 19 and
/// 13).
#[test]
fn offset_fan_lines_are_whole_through_the_veerings() {
    let fan = fan("uh60a_elastic_offset.toml", Method::Fem);
    assert_whole_lines(&fan);
    assert_crossings_match_counts(&fan);
}
