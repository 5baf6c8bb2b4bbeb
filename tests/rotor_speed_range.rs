//! Rotor speeds beyond the blade solvers' range are refused with an error
//! that names the rotor, and the FEM warns where its fixed blade mesh
//! loses accuracy (the premise checked against the TMM).

mod common;

use common::rotor::RotorOnDriveTrain;
use common::{model, rel, rotordrive};
use rotordrive::analysis::condense::{fit_condensed, FitError};
use rotordrive::analysis::modes::{FEM_ROTATION_PARAMETER, MAX_ROTATION_PARAMETER};
use rotordrive::analysis::{self, AnalysisError, Method, ModalParams, Selection};

/// A uniform blade, L = 5 m, m = 10 kg/m, EI_min = 2e5 N m^2: rotation
/// parameter Omega L^2 sqrt(m / EI_min) = 0.1768 Omega.
fn rotor(speed: f64) -> RotorOnDriveTrain {
    RotorOnDriveTrain {
        speed,
        hub: 50.0,
        k_dt: 4.0e5,
        j_dt: 200.0,
        blades: 4,
        span: [0.5, 5.5],
        mass: [10.0; 2],
        ei_lag: [6.0e5; 2],
        ei_flap: [2.0e5; 2],
    }
}

/// The closed form of the uniform blade's rotation parameter.
fn parameter(speed: f64) -> f64 {
    speed * 25.0 * (10.0_f64 / 2.0e5).sqrt()
}

fn params(selection: Selection) -> ModalParams {
    ModalParams {
        selection,
        ..ModalParams::default()
    }
}

#[test]
fn a_rotor_beyond_the_limit_is_refused_by_name() {
    let speed = 1.01 * MAX_ROTATION_PARAMETER / parameter(1.0);
    let m = model(&rotor(speed).toml());
    for method in [Method::Tmm, Method::Fem] {
        match analysis::modes(&m, method, &params(Selection::Count(4))) {
            Err(AnalysisError::RotorTooFast {
                rotor,
                parameter: p,
                ..
            }) => {
                assert_eq!(rotor, "rotor");
                // 1e-12: the same product in another order.
                assert!(rel(p, parameter(speed)) < 1e-12, "{p}");
            }
            other => panic!("{method:?}: expected RotorTooFast, got {other:?}"),
        }
    }
    // The condensed drive-train fit solves the model itself.
    assert!(matches!(
        fit_condensed(&m, 0),
        Err(FitError::Analysis(AnalysisError::RotorTooFast { .. }))
    ));
    // Just inside the limit the FEM still solves (and warns).
    let inside = model(&rotor(0.99 * MAX_ROTATION_PARAMETER / parameter(1.0)).toml());
    let result = analysis::modes(&inside, Method::Fem, &params(Selection::Count(4))).unwrap();
    assert!(result
        .warnings
        .iter()
        .any(|w| w.contains("rotation parameter")));
}

/// Torsion has its own rotation parameter, Omega L sqrt(I_p / GJ): a GJ of
/// 1e-9 N m^2 (a mistyped exponent) put the torsion mesh beyond reach and
/// `fit-drivetrain` ran without end; it is refused like a speed.
#[test]
fn a_torsion_too_soft_for_the_rotor_speed_is_refused() {
    let speed = 70.0;
    let text = rotor(speed).toml().replace(
        "ei_flap = 200000 }",
        "ei_flap = 200000, gj = 1e-9, polar_inertia = 0.04 }",
    );
    assert_eq!(text.matches("gj = 1e-9").count(), 2, "{text}");
    let m = model(&text);
    // L = 5 m, I_p = 0.04 kg m, GJ = 1e-9 N m^2.
    let want = speed * 5.0 * (0.04_f64 / 1e-9).sqrt();
    match analysis::modes(&m, Method::Tmm, &params(Selection::Count(4))) {
        Err(AnalysisError::RotorTooFast { parameter, .. }) => {
            assert!(rel(parameter, want) < 1e-12, "{parameter} against {want}");
        }
        other => panic!("expected RotorTooFast, got {other:?}"),
    }
    assert!(matches!(
        fit_condensed(&m, 0),
        Err(FitError::Analysis(AnalysisError::RotorTooFast { .. }))
    ));
}

/// The warning's premise: above its threshold the FEM's blades are
/// measurably off the TMM's (by more than 1e-5), at a helicopter blade's
/// parameter they agree to 1e-6 and nothing is said.
#[test]
fn the_fem_warns_where_its_blade_mesh_loses_accuracy() {
    let deviation = |speed: f64| {
        let m = model(&rotor(speed).toml());
        let sel = Selection::Count(10);
        let fem = analysis::modes(&m, Method::Fem, &params(sel)).unwrap();
        let tmm = analysis::modes(&m, Method::Tmm, &params(sel)).unwrap();
        let d = fem
            .modes
            .iter()
            .zip(&tmm.modes)
            .filter(|(_, t)| !t.rigid)
            .map(|(f, t)| rel(f.frequency_hz, t.frequency_hz))
            .fold(0.0, f64::max);
        let warned = fem
            .warnings
            .iter()
            .any(|w| w.contains("rotation parameter"));
        (d, warned)
    };
    let (fast, fast_warned) = deviation(1.5 * FEM_ROTATION_PARAMETER / parameter(1.0));
    eprintln!("rotation parameter 300: FEM against TMM {fast:.2e}");
    assert!(fast_warned);
    assert!(fast > 1e-5, "{fast:e}");
    let (usual, usual_warned) = deviation(12.0 / parameter(1.0));
    eprintln!("rotation parameter 12: FEM against TMM {usual:.2e}");
    assert!(!usual_warned);
    assert!(usual < 1e-6, "{usual:e}");
}

#[test]
fn campbell_refuses_speed_ratios_that_turn_a_rotor_too_fast() {
    let dir = std::env::temp_dir().join(format!("rotordrive-speed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("rotor.toml");
    std::fs::write(&file, rotor(70.0).toml()).unwrap();
    // 70 rad/s is parameter 12.4; a speed ratio of 1000 takes it to 1.2e4.
    let (code, stdout, stderr) = rotordrive(&[
        "campbell",
        file.to_str().unwrap(),
        "--speed",
        "1:1000:999",
        "--max-frequency",
        "50",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("rotor `rotor`") && stderr.contains("rotation parameter"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn linearize_and_control_design_refuse_speeds_that_turn_a_rotor_too_fast() {
    let dir = std::env::temp_dir().join(format!("rotordrive-linear-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("rotor.toml");
    std::fs::write(&file, rotor(70.0).toml()).unwrap();
    let path = file.to_str().unwrap();
    // 70 rad/s is parameter 12.4: a speed ratio of 1000 takes it to 1.2e4,
    // beyond the limit; 1.0 is a helicopter's own speed and is taken.
    let runs: [(&[&str], i32); 4] = [
        (&["linearize", path, "--input", "hub", "--speed", "1000"], 2),
        (&["linearize", path, "--input", "hub", "--speed", "1"], 0),
        (
            &[
                "control-design",
                path,
                "--input",
                "hub",
                "--speeds",
                "1,1000",
            ],
            2,
        ),
        (
            &["control-design", path, "--input", "hub", "--speeds", "1"],
            0,
        ),
    ];
    for (args, expected) in runs {
        let (code, stdout, stderr) = rotordrive(args);
        assert_eq!(code, expected, "{args:?}: {stderr}");
        if expected == 2 {
            assert!(stdout.is_empty(), "{args:?}");
            assert!(
                stderr.contains("rotor `rotor`") && stderr.contains("rotation parameter"),
                "{args:?}: {stderr}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
