//! `rotordrive kinematics` on the shipped UH-60A compound-split examples:
//! limits over 70-110 %, the power balance, the benchmarks.md B11 variator
//! power for spread 1.5, and refused inputs.

use serde_json::Value;

mod common;
use common::rotordrive;

#[test]
fn uh60a_examples_cover_70_to_110_percent_within_limits() {
    for model in ["models/uh60a_arch1.toml", "models/uh60a_arch2.toml"] {
        let (code, out, err) = rotordrive(&[
            "kinematics",
            model,
            "--output-speed",
            "0.8",
            "--points",
            "401",
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{model}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let rotor = v["shafts"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["name"] == "rotor")
            .unwrap();
        // 0.8 x 258 rpm, to rounding
        assert!(
            (rotor["speed_rpm"].as_f64().unwrap() - 0.8 * 258.0).abs() < 1e-9,
            "{model}"
        );
        for s in v["shafts"].as_array().unwrap() {
            assert_eq!(s["within_limit_over_range"], true, "{model}: {s}");
        }
        let range = v["range"].as_array().unwrap();
        assert_eq!(
            range.first().unwrap()["output_speed"].as_f64().unwrap(),
            0.7
        );
        assert!((range.last().unwrap()["output_speed"].as_f64().unwrap() - 1.1).abs() < 1e-12);
        assert!(range.iter().all(|p| p["within_limits"] == true), "{model}");
        // mechanical points at 73.3 % and 110 % (spread 1.5, from the tooth counts)
        let mp: Vec<f64> = v["mechanical_points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let (lo, hi) = (mp[0].min(mp[1]), mp[0].max(mp[1]));
        assert!((hi / lo - 1.5).abs() < 1e-12, "{model}: spread {}", hi / lo);
        assert!(
            (lo - 0.7333).abs() < 1e-3 && (hi - 1.1).abs() < 1e-3,
            "{model}: {mp:?}"
        );
        // benchmarks.md B11: lossless, spread 1.5 needs 0.10102 of the input
        // power through the variators at the peak; with 94.5 % machines the
        // generator also supplies the motor's losses, so the peak lies between
        // 0.10102 and 0.10102 / 0.945 (bound, not a closed form).
        let max = v["max_variator_fraction_over_range"].as_f64().unwrap();
        assert!(max > 0.10102 && max < 0.10102 / 0.945, "{model}: {max}");
        // power balance: input = output + machine losses; checks at rounding level
        let p = &v["power"];
        let losses: f64 = v["machines"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| {
                m["electric_power_w"].as_f64().unwrap() - m["mechanical_power_w"].as_f64().unwrap()
            })
            .sum();
        let (pin, pout) = (
            p["input_w"].as_f64().unwrap(),
            p["output_w"].as_f64().unwrap(),
        );
        assert!((pin - pout - losses).abs() < 1e-9 * pout, "{model}");
        assert!(v["checks"]["willis_residual"].as_f64().unwrap() < 1e-12);
        assert!(v["checks"]["element_power_residual"].as_f64().unwrap() < 1e-12);
    }
}

#[test]
fn unreachable_speed_and_bad_teeth_are_refused() {
    let (code, out, err) = rotordrive(&[
        "kinematics",
        "models/uh60a_arch2.toml",
        "--output-speed",
        "1.6",
    ]);
    assert_eq!(code, 2, "{out}");
    assert!(out.is_empty());
    assert!(
        err.contains("outside what the transmission reaches") && err.contains("above its"),
        "{err}"
    );
    assert!(err.contains("uh60a_arch2.toml:"), "{err}");
    let text = std::fs::read_to_string("models/uh60a_arch2.toml")
        .unwrap()
        .replace(
            "{ sun = 30, ring = 60, planet = 15 }",
            "{ sun = 30, ring = 61, planet = 15 }",
        );
    let dir = std::env::temp_dir().join(format!("rotordrive-tr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad_teeth.toml");
    std::fs::write(&path, text).unwrap();
    let (code, _, err) = rotordrive(&["kinematics", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("planetary `stage 2`") && err.contains("z_ring = z_sun + 2 z_planet"),
        "{err}"
    );
    assert!(err.contains("bad_teeth.toml:"), "{err}");
}

/// An output speed of 1e300 of nominal once printed every shaft speed with 300
/// digits. The speeds are named in exponent form, and the output shaft's equals
/// 1e300 times its speed at nominal (it is geared to the rotor alone).
#[test]
fn an_extreme_output_speed_names_the_speeds_in_exponent_form() {
    let (code, out, err) =
        rotordrive(&["kinematics", "models/uh60a_arch2.toml", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let nominal = v["shafts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "cs_output")
        .unwrap()["speed_rpm"]
        .as_f64()
        .unwrap();
    let (code, _, err) = rotordrive(&[
        "kinematics",
        "models/uh60a_arch2.toml",
        "--output-speed",
        "1e300",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("output speed 1e300 of nominal"), "{err}");
    assert!(!err.contains("0000000000"), "{err}");
    let key = "`cs_output` turns at ";
    let at = &err[err.find(key).unwrap() + key.len()..];
    let rpm: f64 = at.split(' ').next().unwrap().parse().unwrap();
    // Five significant digits: relative rounding below 5e-5.
    assert!(
        (rpm - 1e300 * nominal).abs() <= 5e-5 * 1e300 * nominal,
        "{err}"
    );
}
