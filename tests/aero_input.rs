//! Bad aerodynamic input: C81 files, airfoil names, untrimmable targets,
//! non-converging trims; and the `performance` command end to end.

use std::path::PathBuf;

use rotordrive::aero::{parse_c81, trim, AeroError, FlightCondition, Settings};
use rotordrive::input::aero::load_aero_file;
use serde_json::Value;

mod common;
use common::rotordrive;

/// A folder with the UH-60A rotor model and a copy of the NACA 0012 table, one line replaced.
fn model_with_table(tag: &str, edit: impl Fn(&mut Vec<String>)) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotordrive-aero-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(dir.join("airfoils")).unwrap();
    let model = std::fs::read_to_string("models/uh60a_rotor.toml").unwrap();
    std::fs::write(dir.join("m.toml"), model).unwrap();
    let mut lines: Vec<String> = std::fs::read_to_string("models/airfoils/naca0012.c81")
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    edit(&mut lines);
    std::fs::write(dir.join("airfoils/naca0012.c81"), lines.join("\n") + "\n").unwrap();
    std::fs::copy(
        "models/airfoils/naca23012.c81",
        dir.join("airfoils/naca23012.c81"),
    )
    .unwrap();
    dir.join("m.toml")
}

#[test]
fn the_shipped_tables_read_and_interpolate_their_rows() {
    let text = std::fs::read_to_string("models/airfoils/naca0012.c81").unwrap();
    let t = parse_c81("naca0012.c81", &text).unwrap();
    assert_eq!(t.lift.mach.len(), 12);
    assert_eq!(t.lift.alpha.len(), 75);
    // Row "  4.00" at M = 0.3 is c_l = 0.105/deg x 4 / sqrt(1 - 0.09) = 0.4403 (written to 4 decimals).
    let cl = t.lift.at(4f64.to_radians(), 0.3);
    assert!(
        (cl - 0.105 * 4.0 / (1.0f64 - 0.09).sqrt()).abs() < 6e-5,
        "{cl}"
    );
    // Symmetric section: c_l(-alpha) = -c_l(alpha), c_d even.
    assert!((t.lift.at(-0.1, 0.4) + t.lift.at(0.1, 0.4)).abs() < 1e-12);
    assert!((t.drag.at(-0.1, 0.4) - t.drag.at(0.1, 0.4)).abs() < 1e-12);
}

#[test]
fn a_malformed_c81_block_names_file_line_and_value() {
    // Line 10 is a lift row; its third field becomes "abc".
    let m = model_with_table("malformed", |l| l[9].replace_range(14..21, "    abc"));
    let e = load_aero_file(&m).unwrap_err().to_string();
    assert!(e.contains("naca0012.c81:10"), "{e}");
    assert!(e.contains("`abc`"), "{e}");
    assert!(e.contains("m.toml"), "{e}");
}

#[test]
fn non_monotonic_angles_name_the_line_and_the_angles() {
    // Swap the angle of the row on line 50 for one below its predecessor.
    let m = model_with_table("monotonic", |l| l[49].replace_range(0..7, " -99.00"));
    let e = load_aero_file(&m).unwrap_err().to_string();
    assert!(e.contains("naca0012.c81:50"), "{e}");
    assert!(e.contains("not ascending: -99 deg"), "{e}");
}

#[test]
fn a_truncated_table_says_what_was_expected() {
    let m = model_with_table("truncated", |l| l.truncate(200));
    let e = load_aero_file(&m).unwrap_err().to_string();
    assert!(e.contains("the file ends where"), "{e}");
}

#[test]
fn an_airfoil_name_no_table_defines_is_reported_with_the_known_names() {
    let dir = std::env::temp_dir().join(format!("rotordrive-aero-{}-name", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("models/uh60a_rotor.toml")
        .unwrap()
        .replace(
            "table = \"airfoils/",
            &format!("table = \"{}/models/airfoils/", env!("CARGO_MANIFEST_DIR")),
        )
        .replacen(
            "airfoil = \"sc1094r8_substitute\"",
            "airfoil = \"sc1094r8\"",
            1,
        );
    let m = dir.join("m.toml");
    std::fs::write(&m, &text).unwrap();
    let e = load_aero_file(&m).unwrap_err().to_string();
    let line = text
        .lines()
        .position(|l| l.contains("airfoil = \"sc1094r8\""))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("m.toml:{line}")), "{e}");
    assert!(e.contains("no airfoil is named `sc1094r8`"), "{e}");
    assert!(e.contains("did you mean `sc1094r8_substitute`"), "{e}");
}

#[test]
fn an_untrimmable_target_and_a_non_converging_trim_are_errors_with_numbers() {
    let m = load_aero_file("models/uh60a_rotor.toml").unwrap();
    let rotor = &m.rotors[0].aero;
    let cond = FlightCondition {
        advance_ratio: 0.1,
        ..FlightCondition::sea_level(27.0)
    };
    let scale = cond.density * rotor.disk_area() * (27.0 * rotor.radius).powi(2) * rotor.solidity();
    // C_T/sigma = 0.3 is far beyond stall (c_l,max ~ 1.5 gives C_T/sigma ~ 0.2 at best).
    match trim(rotor, &cond, 0.3 * scale, &Settings::default(), None) {
        Err(AeroError::Untrimmable {
            target, reachable, ..
        }) => {
            assert!((target - 0.3).abs() < 1e-9);
            assert!(reachable < 0.3 && reachable > 0.05, "{reachable}");
        }
        other => panic!("{other:?}"),
    }
    // One iteration is not enough: the residuals are reported, no numbers.
    let s = Settings {
        max_iterations: 1,
        ..Settings::default()
    };
    match trim(rotor, &cond, 0.08 * scale, &s, None) {
        Err(AeroError::TrimFailed {
            residuals,
            iterations,
            ..
        }) => {
            assert_eq!(iterations, 1);
            assert_eq!(residuals.len(), 5);
            assert!(residuals.iter().any(|(_, r)| r.abs() > 1e-8));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn performance_json_has_the_contract_keys() {
    let (code, out, err) = rotordrive(&[
        "performance",
        "models/uh60a_rotor.toml",
        "--mu",
        "0.1",
        "--blade-loading",
        "0.05",
        "--speed",
        "0.7:1.15:0.01",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let s = v["speed_ratio"].as_array().unwrap();
    let p = v["power_w"].as_array().unwrap();
    assert_eq!(s.len() + v["untrimmed"].as_array().unwrap().len(), 46);
    assert_eq!(s.len(), p.len());
    assert!((s[0].as_f64().unwrap() - 0.7).abs() < 1e-12);
    let opt = v["optimum_speed_ratio"].as_f64().unwrap();
    let saving = v["power_saving_percent"].as_f64().unwrap();
    assert!((0.7..=1.15).contains(&opt));
    // The saving is against the 100 % power of the same output.
    let pref = v["reference_power_w"].as_f64().unwrap();
    let popt = v["optimum_power_w"].as_f64().unwrap();
    assert!((saving - 100.0 * (pref - popt) / pref).abs() < 1e-9);
    let i100 = s
        .iter()
        .position(|x| (x.as_f64().unwrap() - 1.0).abs() < 1e-9)
        .unwrap();
    assert!((p[i100].as_f64().unwrap() - pref).abs() < 1e-6 * pref);
}

#[test]
fn performance_map_and_bad_input_exit_codes() {
    let dir = std::env::temp_dir().join(format!("rotordrive-aero-{}-map", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("map.svg");
    let (code, out, err) = rotordrive(&[
        "performance",
        "models/uh60a_rotor.toml",
        "--map",
        "--mu",
        "0.05:0.15:0.05",
        "--blade-loading",
        "0.05:0.1:0.05",
        "--speed",
        "0.8:1.1:0.05",
        "--format",
        "json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["optimum_speed_ratio"].as_array().unwrap().len(), 2);
    assert_eq!(v["optimum_speed_ratio"][0].as_array().unwrap().len(), 3);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // A malformed table: exit 2, message names the C81 file.
    let m = model_with_table("cli", |l| l[9].replace_range(14..21, "    abc"));
    let (code, _, err) = rotordrive(&[
        "performance",
        m.to_str().unwrap(),
        "--mu",
        "0.1",
        "--blade-loading",
        "0.05",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("naca0012.c81:10"), "{err}");
    // Untrimmable at 100 %: exit 2 with the reason.
    let (code, _, err) = rotordrive(&[
        "performance",
        "models/uh60a_rotor.toml",
        "--mu",
        "0.1",
        "--blade-loading",
        "0.29",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("untrimmable") || err.contains("did not converge"),
        "{err}"
    );
    // A bad range.
    let (code, _, err) = rotordrive(&[
        "performance",
        "models/uh60a_rotor.toml",
        "--mu",
        "0.1",
        "--blade-loading",
        "0.05",
        "--speed",
        "1.2:0.7:0.01",
    ]);
    assert_eq!(code, 2, "{err}");
}

/// `--mu 1e300` and `--blade-loading 1e-300` once printed 300-digit values;
/// `--density` and `--speed-of-sound` far outside the atmosphere reached the trim
/// (a stall report, a non-finite power, or an answer at Mach numbers beyond the
/// tables). All are refused naming the value in exponent form and the range.
#[test]
fn extreme_performance_arguments_are_refused_in_exponent_form() {
    let base = ["performance", "models/uh60a_rotor.toml"];
    for (extra, expected) in [
        (
            ["--mu", "1e300", "--blade-loading", "0.08"],
            "--mu value 1e300 is outside 0..0.5",
        ),
        (
            ["--mu", "0.1", "--blade-loading", "1e-300"],
            "--blade-loading value 1e-300 is outside 0.001..0.3",
        ),
        (
            ["--mu", "0.1", "--density", "1e300"],
            "--density value 1e300 is outside 0.01..2",
        ),
        (
            ["--mu", "0.1", "--density", "1e-300"],
            "--density value 1e-300 is outside 0.01..2",
        ),
        (
            ["--mu", "0.1", "--speed-of-sound", "1e-300"],
            "--speed-of-sound value 1e-300 is outside 250..400",
        ),
        (
            ["--mu", "0.1", "--speed", "1e300:1e300:1"],
            "--speed value 1e300 is outside 0.3..2",
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(extra);
        let (code, out, err) = rotordrive(&args);
        assert_eq!(code, 2, "{extra:?}: {out}");
        assert!(
            err.contains(expected) && !err.contains("0000000000"),
            "{extra:?}: {err}"
        );
    }
}
