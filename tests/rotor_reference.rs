//! Rotors with elastic blades through `rotordrive modes FILE --max-frequency HZ --format
//! json`, against an independent solution of the whole system: the FEM of
//! tests/reference/rotor_refs.py (its own equations, quadrature, mesh and scipy's
//! symmetric eigen solver, all N blades and the hub and drive train in one pencil,
//! Richardson-extrapolated over three meshes). Cases: a tapered blade on a condensed
//! drive train, a uniform blade on a held hub, five tapered blades on a free hub, and two
//! articulated blades with a lag spring on a drive train. And blades whose lag, flap and
//! torsion are coupled by pitch, twist and a mass-axis offset, against the same kind of
//! whole-system FEM with torsion (tests/reference/coupled_refs.py), by both methods.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

const CASES: [&str; 4] = [
    "tapered_drive_train",
    "uniform_hub_held",
    "tapered_free_hub",
    "articulated_two_blades",
];

fn number(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().unwrap(),
        other => other.as_f64().unwrap(),
    }
}

/// The coupled cases of tests/reference/coupled_refs.py.
const COUPLED_CASES: [&str; 2] = ["pitched_offset_drive_train", "articulated_offset_free_hub"];

fn check(case: &str) {
    check_in("rotor", case, "tmm");
}

/// `case` of tests/reference/`set` through `modes --method method`.
fn check_in(set: &str, case: &str, method: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(set);
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{case}.json"))).unwrap())
            .unwrap();
    let limit = number(&reference["max_frequency_hz"]);
    let out = Command::new(env!("CARGO_BIN_EXE_rotordrive"))
        .arg("modes")
        .arg(dir.join(format!("{case}.toml")))
        .args(["--max-frequency", &limit.to_string(), "--format", "json"])
        .args(["--method", method])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{case}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let result: Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = result["modes"].as_array().unwrap();
    let expected: Vec<f64> = reference["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(number)
        .collect();
    let estimate: Vec<f64> = reference["error_estimate"]
        .as_array()
        .unwrap()
        .iter()
        .map(number)
        .collect();
    // Every mode below the limit, repeated ones once per multiplicity.
    assert_eq!(modes.len(), expected.len(), "{case}: mode count");
    for ((mode, &f_ref), &err) in modes.iter().zip(&expected).zip(&estimate) {
        let f = mode["frequency_hz"].as_f64().unwrap();
        if f_ref == 0.0 {
            // The rigid rotation of a free system.
            assert!(f.abs() < 1e-6, "{case}: rigid mode at {f} Hz");
            continue;
        }
        // 1e-6: the reference's own error (its two extrapolations differ by at most
        // 2.5e-7 of a frequency, `error_estimate`) plus the transfer-matrix solution's
        // 1e-8, with margin; the issue asks 2e-4.
        assert!(
            err < 3e-7 * f_ref,
            "{case}: reference not converged at {f_ref} Hz"
        );
        let rel = (f - f_ref).abs() / f_ref;
        assert!(
            rel < 1e-6,
            "{case}: {} at {f} Hz against {f_ref} Hz ({rel:.1e})",
            mode["label"]
        );
    }
    let count = |motion: &str, symmetry: Option<&str>| {
        modes
            .iter()
            .filter(|m| m["blade_motion"] == motion)
            .filter(|m| symmetry.map_or(true, |s| m["rotor_symmetry"] == s))
            .count() as u64
    };
    if let Some(counts) = reference["motion_counts"].as_object() {
        for (motion, n) in counts {
            assert_eq!(
                count(motion, None),
                n.as_u64().unwrap(),
                "{case} ({method}): {motion} modes"
            );
        }
        return;
    }
    assert_eq!(
        count("lag", None),
        reference["lag_modes"].as_u64().unwrap(),
        "{case}: lag modes"
    );
    assert_eq!(
        count("flap", None),
        reference["flap_modes"].as_u64().unwrap(),
        "{case}: flap modes"
    );
    if let Some(collective) = reference["collective_lag"].as_u64() {
        assert_eq!(
            count("lag", Some("collective")),
            collective,
            "{case}: collective lag modes"
        );
    }
}

#[test]
fn tapered_blade_on_a_condensed_drive_train() {
    check(CASES[0]);
}

#[test]
fn uniform_blade_on_a_held_hub() {
    check(CASES[1]);
}

#[test]
fn five_tapered_blades_on_a_free_hub() {
    check(CASES[2]);
}

#[test]
fn two_articulated_blades_on_a_drive_train() {
    check(CASES[3]);
}

#[test]
fn pitched_twisted_offset_blades_on_a_drive_train_by_both_methods() {
    for method in ["tmm", "fem"] {
        check_in("coupled", COUPLED_CASES[0], method);
    }
}

#[test]
fn articulated_offset_blades_with_a_pitch_link_on_a_free_hub_by_both_methods() {
    for method in ["tmm", "fem"] {
        check_in("coupled", COUPLED_CASES[1], method);
    }
}
