//! Pitched and twisted blades through the model file: the structural pitch
//! (collective `pitch` plus section `twist`) in torsion and in lag-flap bending.

mod common;

use common::{model, rel, solve};
use rotordrive::analysis::{BladeMotion, Method, ModalResult, RotorSymmetry, Selection};

/// A held-hub rotor of `blades` blades with torsion data: two stations with
/// the given twist (rad), collective `pitch` (rad) and stiffnesses.
fn pitched_rotor(pitch: f64, twist: [f64; 2], ei: [f64; 2], blades: usize, speed: f64) -> String {
    format!(
        r#"
        [reference]
        node = "hub"
        speed = {speed}
        [[node]]
        name = "hub"
        inertia = 0.0
        fixed = true
        [[rotor]]
        name = "test rotor"
        hub = "hub"
        blades = {blades}
        root = 0.3
        tip = 5.3
        pitch = {pitch}
        sections = [
          {{ r = 0.3, mass = 10.0, ei_lag = {l0}, ei_flap = {f0}, gj = 4.0e4, polar_inertia = 0.5, twist = {t0} }},
          {{ r = 5.3, mass = 7.0, ei_lag = {l1}, ei_flap = {f1}, gj = 2.5e4, polar_inertia = 0.3, twist = {t1} }},
        ]
        "#,
        l0 = ei[0],
        f0 = ei[1],
        l1 = 0.6 * ei[0],
        f1 = 0.6 * ei[1],
        t0 = twist[0],
        t1 = twist[1],
    )
}

/// Frequencies (rad/s) of one blade motion and symmetry, each listed once.
fn family(r: &ModalResult, motion: BladeMotion, symmetry: RotorSymmetry) -> Vec<f64> {
    let mut out: Vec<f64> = r
        .modes
        .iter()
        .filter(|m| m.kind.blade_motion == Some(motion) && m.kind.symmetry == Some(symmetry))
        .map(|m| m.frequency_hz * 2.0 * std::f64::consts::PI)
        .collect();
    out.dedup_by(|a, b| rel(*a, *b) < 1e-9);
    out
}

fn torsion(text: &str) -> Vec<f64> {
    let r = solve(&model(text), Method::Fem, Selection::MaxFrequency(200.0));
    family(&r, BladeMotion::Torsion, RotorSymmetry::Collective)
}

/// The propeller moment Omega^2 cos(2 theta) I_prop takes the local pitch:
/// a twist that is the same at every station is the same as more collective
/// (to rounding of the sums, 1e-12), and a linear twist from 0 to -0.6 rad
/// lies strictly between the constant pitches 0 and -0.6: K is monotone in
/// cos(2 theta) (Rayleigh), and cos(2 theta) ranges over [cos 1.2, 1] along the
/// span. Ignoring the twist would give the upper bound itself.
#[test]
fn torsion_takes_the_local_structural_pitch() {
    let speed = 30.0;
    let ei = [6.0e5, 6.0e5];
    let shifted = torsion(&pitched_rotor(0.1, [0.2, 0.2], ei, 1, speed));
    let collective = torsion(&pitched_rotor(0.3, [0.0, 0.0], ei, 1, speed));
    assert!(!shifted.is_empty());
    for (a, b) in shifted.iter().zip(&collective) {
        assert!(rel(*a, *b) < 1e-12, "{a} vs {b}");
    }
    let twisted = torsion(&pitched_rotor(0.0, [0.0, -0.6], ei, 1, speed));
    let flat = torsion(&pitched_rotor(0.0, [0.0, 0.0], ei, 1, speed));
    let full = torsion(&pitched_rotor(-0.6, [0.0, 0.0], ei, 1, speed));
    for k in 0..3 {
        assert!(
            full[k] < twisted[k] && twisted[k] < flat[k],
            "mode {k}: {} < {} < {}",
            full[k],
            twisted[k],
            flat[k]
        );
        // Not at a bound: the twist moves the frequency by a visible fraction of the interval.
        let t = (twisted[k] - full[k]) / (flat[k] - full[k]);
        assert!(t > 0.05 && t < 0.95, "mode {k}: {t}");
    }
}

/// Equal lag and flap stiffness: turning the section's axes changes nothing, so
/// pitch and twist leave every bending frequency where it is (same solver, same
/// mesh: to rounding, 1e-12) and the blade is not treated as coupled.
#[test]
fn pitch_of_a_round_section_changes_no_bending_frequency() {
    let ei = [3.0e5, 3.0e5];
    let text = pitched_rotor(0.25, [0.1, -0.2], ei, 3, 25.0);
    let m = model(&text);
    assert!(m.rotors[0].beams.coupled.is_none());
    let flat = model(&pitched_rotor(0.0, [0.0, 0.0], ei, 3, 25.0));
    for method in [Method::Tmm, Method::Fem] {
        let a = solve(&m, method, Selection::MaxFrequency(60.0));
        let b = solve(&flat, method, Selection::MaxFrequency(60.0));
        for motion in [BladeMotion::Lag, BladeMotion::Flap] {
            let (fa, fb) = (
                family(&a, motion, RotorSymmetry::Cyclic),
                family(&b, motion, RotorSymmetry::Cyclic),
            );
            assert_eq!(fa.len(), fb.len());
            assert!(!fa.is_empty());
            for (x, y) in fa.iter().zip(&fb) {
                assert!(rel(*x, *y) < 1e-12, "{method:?} {motion:?}: {x} vs {y}");
            }
        }
    }
}

/// A rotor-level `twist` is refused at its line with the per-section form; precone
/// and mass offset stay refused.
#[test]
fn misplaced_twist_and_unmodelled_couplings_are_refused() {
    let base = pitched_rotor(0.0, [0.0, 0.0], [6.0e5, 2.0e5], 2, 20.0);
    for (key, expect) in [
        ("twist = \"-8 deg\"", "`twist` belongs to the sections"),
        (
            "precone = \"2 deg\"",
            "precone (torsion-lag coupling) is not modelled",
        ),
        (
            "mass_offset = 0.01",
            "mass-axis offset (flap-torsion coupling) is not modelled",
        ),
    ] {
        let text = base.replace("pitch = 0", &format!("pitch = 0\n        {key}"));
        let err = rotordrive::input::load_str("rotor.toml", &text)
            .unwrap_err()
            .to_string();
        assert!(err.contains(expect), "{key}: {err}");
        assert!(err.contains("rotor.toml:16:"), "{key}: {err}");
    }
}
