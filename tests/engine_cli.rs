//! `rotordrive engine` end to end, in the contract of issue 7.

use serde_json::Value;

mod common;
use common::rotordrive;

const T700: &str = "models/engines/t700.toml";

#[test]
fn design_point_json_matches_seed_003_within_one_percent() {
    let (code, out, err) = rotordrive(&["engine", T700, "--design-point", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // Seed 003: 1343 kW, pressure ratio 17.5, N_g 44 700 rpm, N_p 20 900 rpm.
    for (key, expected) in [
        ("power_kw", 1343.0),
        ("pressure_ratio", 17.5),
        ("gas_generator_rpm", 44_700.0),
        ("power_turbine_rpm", 20_900.0),
    ] {
        let got = v[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} missing in {out}"));
        assert!((got - expected).abs() < 0.01 * expected, "{key} = {got}");
    }
    assert!(v["mass_balance"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["energy_balance"].as_f64().unwrap().abs() < 1e-9);
}

#[test]
fn steady_fuel_flows_give_an_operating_line() {
    let (code, out, err) = rotordrive(&[
        "engine",
        T700,
        "--steady",
        "--fuel-flow",
        "0.05,0.07,0.09",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let p: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["power_kw"].as_f64().unwrap())
        .collect();
    assert_eq!(p.len(), 3);
    assert!(p[0] < p[1] && p[1] < p[2]);
    let (code, out, _) = rotordrive(&["engine", T700, "--steady"]);
    assert_eq!(code, 0);
    assert!(out.contains("SFC"));
}

#[test]
fn governed_load_step_writes_a_csv_file() {
    let path =
        std::env::temp_dir().join(format!("rotordrive-engine-step-{}.csv", std::process::id()));
    let p = path.to_string_lossy().into_owned();
    let (code, _, err) = rotordrive(&[
        "engine",
        T700,
        "--transient",
        "--duration",
        "3",
        "--load-step",
        "0.5,0.8",
        "-o",
        &p,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("response: peak speed deviation"), "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("time_s,power_turbine_rpm,gas_generator_rpm,fuel_flow_kg_s"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 301);
    assert!(!text.contains("NaN") && !text.contains("inf"));
    let _ = std::fs::remove_file(&path);
}

#[test]
fn bad_engine_input_exits_2_with_a_message() {
    let (code, _, err) = rotordrive(&["engine", "models/engines/missing.toml", "--design-point"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read engine file"), "{err}");
    let (code, out, err) = rotordrive(&["engine", T700, "--steady", "--fuel-flow", "0.5"]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("error:"), "{err}");
    let (code, _, err) = rotordrive(&["engine", T700, "--transient", "--dt", "0.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("step"), "{err}");
}

#[test]
fn linear_model_json_has_stable_eigenvalues() {
    let (code, out, err) = rotordrive(&["engine", T700, "--linearize", "--load", "0.8"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["a"].as_array().unwrap().len(), 5);
    for ev in v["eigenvalues"].as_array().unwrap() {
        assert!(ev["re"].as_f64().unwrap() < 0.0);
    }
}

#[test]
fn a_model_with_engines_still_loads_and_names_them() {
    let m = rotordrive::input::load_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/uh60a.toml"))
        .unwrap();
    assert_eq!(m.engines.len(), 2);
    let mounted = rotordrive::engine::mounted(&m).unwrap();
    assert_eq!(m.nodes[mounted[0].0.node].name, "engine_1");
    let bad = rotordrive::input::load_str("m.toml", "[reference]\nnode = \"a\"\nspeed = 1.0\n[[node]]\nname = \"a\"\ninertia = 1.0\n[[engine]]\nnode = \"b\"\nfile = \"x.toml\"\n");
    assert!(bad.unwrap_err().to_string().contains("unknown node `b`"));
}

/// A load step at or after the end of the run once gave a flat history and
/// "recovery not reached" with exit code 0: the step never happened.
#[test]
fn a_load_step_outside_the_run_is_refused() {
    let out =
        std::env::temp_dir().join(format!("rotordrive-engine-late-{}.csv", std::process::id()));
    let out = out.to_str().unwrap();
    for at in ["8", "100", "-1"] {
        let (code, stdout, err) = rotordrive(&[
            "engine",
            T700,
            "--transient",
            &format!("--step-time={at}"),
            "--duration",
            "8",
            "-o",
            out,
        ]);
        assert_eq!(code, 2, "{at}: {stdout}");
        assert!(
            err.contains(&format!(
                "the step time {at} s is not inside the run [0, 8) s"
            )) && err.contains("give --step-time below --duration"),
            "{at}: {err}"
        );
        assert!(!std::path::Path::new(out).exists());
    }
}

/// The number after `before` in `text`, up to the next space.
fn number_after(text: &str, before: &str) -> f64 {
    let rest = &text[text
        .find(before)
        .unwrap_or_else(|| panic!("`{before}` in {text}"))
        + before.len()..];
    let word = rest.split([' ', ')']).next().unwrap();
    word.parse()
        .unwrap_or_else(|_| panic!("`{word}` after `{before}` in {text}"))
}

/// Fuel flows of 1e300 kg/s once printed 300-digit numbers (and ran an open-loop
/// transient to the edge of the map with exit code 0). Fuel flows above ten times
/// the design flow are refused, naming that limit; every value in exponent form.
#[test]
fn extreme_fuel_flows_and_loads_are_refused_in_exponent_form() {
    let (code, out, err) = rotordrive(&["engine", T700, "--design-point", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let design: Value = serde_json::from_str(&out).unwrap();
    let wf_d = design["fuel_flow_kg_s"].as_f64().unwrap();
    let no_long_digits = |e: &str| !e.contains("0000000000");
    // Four significant digits in the message: relative rounding below 5e-4.
    let close = |got: f64, want: f64| (got - want).abs() <= 5e-4 * want;

    let (code, _, err) = rotordrive(&["engine", T700, "--steady", "--fuel-flow", "1e300"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("fuel flow 1e300 kg/s is more than 10 times the design flow"),
        "{err}"
    );
    assert!(close(number_after(&err, "the design flow "), wf_d), "{err}");
    assert!(no_long_digits(&err), "{err}");

    let (code, _, err) = rotordrive(&["engine", T700, "--transient", "--fuel-step", "1e300"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("to 1.000e300 kg/s") && err.contains("give a --fuel-step"),
        "{err}"
    );
    assert!(
        close(number_after(&err, "within 0.."), 10.0 * wf_d),
        "{err}"
    );
    assert!(no_long_digits(&err), "{err}");

    for args in [
        ["--linearize", "--load", "1e300"],
        ["--transient", "--load-step", "0.5,1e300"],
    ] {
        let mut all = vec!["engine", T700];
        all.extend(args);
        let (code, _, err) = rotordrive(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("1e300 must lie in (0, 1.2] of design power"),
            "{args:?}: {err}"
        );
    }
    // Below the limit the open-loop step still runs (to the edge of the map).
    let (code, _, err) = rotordrive(&["engine", T700, "--transient", "--fuel-step", "0.5"]);
    assert_eq!(code, 0, "{err}");
    assert!(no_long_digits(&err), "{err}");
}
