//! Rotors with elastic blades through the model file: published rotating
//! beam tables, the lag/flap identity, TMM against FEM, collective and
//! cyclic counts.

mod common;

use common::{model, rel, solve};
use rotordrive::analysis::{BladeMotion, Method, ModalResult, RotorSymmetry, Selection};

/// A uniform blade (m = 1 kg/m, EI = 1 N m^2, L = 1 m) so that omega_bar = omega
/// and lambda = Omega, on a hub node of inertia `hub` (or held).
fn uniform_rotor(lambda: f64, delta: f64, blades: usize, hub: Option<f64>) -> String {
    let (inertia, fixed) = match hub {
        Some(j) => (j, false),
        None => (0.0, true),
    };
    format!(
        r#"
        [reference]
        node = "hub"
        speed = {lambda}
        [[node]]
        name = "hub"
        inertia = {inertia}
        fixed = {fixed}
        [[rotor]]
        name = "test rotor"
        hub = "hub"
        blades = {blades}
        root = {delta}
        tip = {tip}
        sections = [
          {{ r = {delta}, mass = 1.0, ei_lag = 1.0, ei_flap = 1.0 }},
          {{ r = {tip}, mass = 1.0, ei_lag = 1.0, ei_flap = 1.0 }},
        ]
        "#,
        tip = delta + 1.0
    )
}

/// Frequencies (rad/s) of one family, each listed once.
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

/// Wright et al. (1982) / Hodges & Rutkowski (1981), as tabulated in
/// shared/reference/benchmarks.md B1 (flap), B3 (lag), B4 (flap, delta = 0.1).
/// Printed to 4 decimals: the tolerance 1e-4 absolute is the table's own
/// rounding (0.5e-4) plus margin; relative it is below 3e-5.
#[test]
fn uniform_cantilever_matches_published_tables() {
    let cases: [(f64, f64, [f64; 4], [f64; 4]); 4] = [
        (
            1.0,
            0.0,
            [3.6816, 22.1810, 61.8418, 121.0509],
            [3.5432, 22.1585, 61.8337, 121.0468],
        ),
        (
            6.0,
            0.0,
            [7.3604, 26.8091, 66.6839, 126.1405],
            [4.2632, 26.1290, 66.4134, 125.9977],
        ),
        (
            12.0,
            0.0,
            [13.1702, 37.6031, 79.6145, 140.5344],
            [5.4270, 35.6370, 78.7049, 140.0211],
        ),
        (
            12.0,
            0.1,
            [13.9692, 39.1829, 81.7509, 143.0705],
            [f64::NAN; 4],
        ),
    ];
    for method in [Method::Tmm, Method::Fem] {
        for (lambda, delta, flap, lag) in cases {
            let m = model(&uniform_rotor(lambda, delta, 3, None));
            let r = solve(
                &m,
                method,
                Selection::MaxFrequency(150.0 / std::f64::consts::TAU),
            );
            let f = family(&r, BladeMotion::Flap, RotorSymmetry::Collective);
            let l = family(&r, BladeMotion::Lag, RotorSymmetry::Collective);
            assert!(
                f.len() >= 4 && l.len() >= 4,
                "{method:?} {lambda}: {f:?} {l:?}"
            );
            // The cyclic copies (N - 1 = 2) sit at the same frequencies.
            let cyclic = family(&r, BladeMotion::Lag, RotorSymmetry::Cyclic);
            assert!(rel(cyclic[0], l[0]) < 1e-6, "{cyclic:?} {l:?}");
            for (i, want) in flap.iter().enumerate() {
                assert!(
                    (f[i] - want).abs() < 1e-4,
                    "{method:?} lambda {lambda} delta {delta} flap {i}: {} vs {want}",
                    f[i]
                );
            }
            for (i, want) in lag.iter().enumerate().filter(|(_, w)| w.is_finite()) {
                assert!(
                    (l[i] - want).abs() < 1e-4,
                    "{method:?} lambda {lambda} lag {i}: {} vs {want}",
                    l[i]
                );
            }
        }
    }
}

/// For a uniform blade at the axis omega_lag^2 = omega_flap^2 - Omega^2
/// (the lag equation is the flap equation at a shifted frequency): exact,
/// so the TMM holds it to rounding of the root refinement (1e-9).
#[test]
fn lag_is_flap_shifted_by_the_rotor_speed() {
    for lambda in [0.5, 3.0, 8.0, 12.0] {
        let m = model(&uniform_rotor(lambda, 0.0, 2, None));
        let r = solve(
            &m,
            Method::Tmm,
            Selection::MaxFrequency(200.0 / std::f64::consts::TAU),
        );
        let f = family(&r, BladeMotion::Flap, RotorSymmetry::Collective);
        let l = family(&r, BladeMotion::Lag, RotorSymmetry::Collective);
        assert!(l.len() >= 3 && f.len() >= l.len(), "{l:?} {f:?}");
        for (fl, lg) in f.iter().zip(&l) {
            let expect = (fl * fl - lambda * lambda).sqrt();
            assert!(rel(*lg, expect) < 1e-9, "lambda {lambda}: {lg} vs {expect}");
        }
    }
}

/// B5: collective lag of N blades on a free hub, eta = J_h / (N m L^3),
/// benchmarks.md (two FEM meshes agreeing to 1e-5): 1e-4 absolute as above.
#[test]
fn collective_lag_on_a_free_hub_matches_b5() {
    // (lambda, delta, eta, first two nonzero collective frequencies)
    let cases = [
        (4.0, 0.0, 1.0, [4.4833, 24.0177]),
        (10.0, 0.0, 0.1, [10.3143, 32.5715]),
        (4.0, 0.1, 1.0, [4.9977, 24.4055]),
        (8.0, 0.1, 0.2, [9.6711, 30.5893]),
    ];
    for method in [Method::Tmm, Method::Fem] {
        for (lambda, delta, eta, want) in cases {
            let blades = 3;
            let m = model(&uniform_rotor(
                lambda,
                delta,
                blades,
                Some(eta * blades as f64),
            ));
            let r = solve(
                &m,
                method,
                Selection::MaxFrequency(40.0 / std::f64::consts::TAU),
            );
            let coupled: Vec<f64> = r
                .modes
                .iter()
                .filter(|m| !m.rigid && m.modal_inertia > 0.0)
                .map(|m| m.frequency_hz * 2.0 * std::f64::consts::PI)
                .collect();
            assert!(coupled.len() >= 2, "{coupled:?}");
            for (got, w) in coupled.iter().zip(want) {
                assert!(
                    (got - w).abs() < 1e-4,
                    "{method:?} {lambda} {delta} {eta}: {got} vs {w}"
                );
            }
        }
    }
}

/// A tapered hingeless rotor on a condensed drive train (hub - k_DT - J_DT):
/// TMM (transfer matrices) and FEM (80 cubic elements, h^4) agree to 1e-6 on
/// every mode below 10/rev; counts of collective and cyclic lag are right.
#[test]
fn tmm_and_fem_agree_on_a_tapered_rotor_with_a_drive_train() {
    let text = r#"
        [reference]
        node = "hub"
        speed = 40.0
        [[node]]
        name = "hub"
        inertia = 50.0
        [[node]]
        name = "drive train"
        inertia = 800.0
        [[shaft]]
        between = ["hub", "drive train"]
        stiffness = 3.0e6
        [[rotor]]
        name = "main rotor"
        hub = "hub"
        blades = 4
        root = 0.5
        tip = 5.5
        sections = [
          { r = 0.5, mass = 12.0, ei_lag = 6.0e5, ei_flap = 2.0e5 },
          { r = 5.5, mass = 8.0,  ei_lag = 2.4e5, ei_flap = 1.0e5 },
        ]
    "#;
    let m = model(text);
    let limit = Selection::MaxFrequency(10.0 * 40.0 / (2.0 * std::f64::consts::PI));
    let t = solve(&m, Method::Tmm, limit);
    let f = solve(&m, Method::Fem, limit);
    assert_eq!(t.modes.len(), f.modes.len());
    for (a, b) in t.modes.iter().zip(&f.modes) {
        if a.rigid {
            continue;
        }
        assert!(
            rel(b.frequency_hz, a.frequency_hz) < 1e-6,
            "{} {}: {} vs {}",
            a.kind.label,
            b.kind.label,
            a.frequency_hz,
            b.frequency_hz
        );
        assert_eq!(a.kind.blade_motion, b.kind.blade_motion);
        assert_eq!(a.kind.symmetry, b.kind.symmetry);
    }
    // Cyclic lag comes in threes (N - 1), flap in fours (N), and every
    // elastic coupled mode turns the rotor: collective lag.
    let count = |motion, sym| {
        t.modes
            .iter()
            .filter(|m| m.kind.blade_motion == Some(motion) && m.kind.symmetry == Some(sym))
            .count()
    };
    let cyclic_lag = count(BladeMotion::Lag, RotorSymmetry::Cyclic);
    let collective_flap = count(BladeMotion::Flap, RotorSymmetry::Collective);
    let cyclic_flap = count(BladeMotion::Flap, RotorSymmetry::Cyclic);
    assert!(cyclic_lag >= 3 && cyclic_lag % 3 == 0, "{cyclic_lag}");
    assert_eq!(cyclic_flap, 3 * collective_flap);
    let coupled = t.modes.iter().filter(|m| !m.rigid && m.modal_inertia > 0.0);
    for m in coupled {
        assert_eq!(
            m.kind.symmetry,
            Some(RotorSymmetry::Collective),
            "{}",
            m.kind.label
        );
    }
}
