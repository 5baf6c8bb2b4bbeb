//! The command line end to end, in exactly the contracts of the issues.

use serde_json::Value;

mod common;
use common::rotordrive;

/// `frequency_hz` of every mode in a `modes --format json` answer.
fn frequencies(json: &str) -> Vec<f64> {
    let v: Value = serde_json::from_str(json).unwrap();
    v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect()
}

fn write_model(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// The minimal model form of the modal-analysis issue, exactly as written there.
const CONTRACT_MODEL: &str = r#"
name = "two-engine example"          # optional
[reference]
node = "rotor"                       # node whose speed is the reference speed
speed = 27.0                         # rad/s; also accept strings "257.8 rpm", "27 rad/s", "4.3 Hz"

[[node]]                             # a rigid disk / lumped inertia
name = "rotor"
inertia = 500.0                      # kg m^2, about its own axis, at its own speed

[[node]]
name = "gearbox"
inertia = 2.0

[[node]]
name = "pinion"
inertia = 0.05

[[shaft]]                            # torsional spring between two nodes turning at the same speed
name = "mast"                        # optional
between = ["rotor", "gearbox"]
stiffness = 2.0e5                    # N m/rad   -- or, for a continuous shaft with distributed inertia:

[[gear]]                             # ideal gear mesh: speed(first) / speed(second) = ratio
name = "main stage"
between = ["pinion", "gearbox"]
ratio = 10.0
"#;

#[test]
fn modes_json_follows_the_contract() {
    let path = write_model("contract.toml", CONTRACT_MODEL);
    for method in ["tmm", "fem"] {
        let (code, out, err) = rotordrive(&[
            "modes", &path, "--method", method, "--count", "1", "--format", "json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["method"], method);
        let modes = v["modes"].as_array().unwrap();
        // One rigid mode with frequency 0, then N = 1 elastic mode.
        assert_eq!(modes.len(), 2);
        assert_eq!(modes[0]["frequency_hz"].as_f64().unwrap(), 0.0);
        // Reduced to the rotor: J_gearbox + 10^2 J_pinion = 2 + 5 = 7 kg m^2 on the mast.
        let (j1, j2, k) = (500.0_f64, 7.0_f64, 2.0e5_f64);
        let exact = (k * (j1 + j2) / (j1 * j2)).sqrt() / (2.0 * std::f64::consts::PI);
        let f = modes[1]["frequency_hz"].as_f64().unwrap();
        assert!(
            (f - exact).abs() < 1e-10 * exact,
            "{method}: {f} vs {exact}"
        );
        let shape = modes[1]["shape"].as_object().unwrap();
        assert_eq!(shape.len(), 3);
        // Ideal gear: pinion and gearbox share the reduced angle.
        assert!(
            (shape["pinion"].as_f64().unwrap() - shape["gearbox"].as_f64().unwrap()).abs() < 1e-12
        );
    }
}

#[test]
fn max_frequency_lists_repeated_modes_once_per_multiplicity() {
    // Hub with three identical blades-as-springs: the antisymmetric frequency
    // sqrt(k/J) appears twice, the collective one once (closed form:
    // w^2 = k (J_h + 3 J) / (J_h J)).
    let mut toml = String::from("[reference]\nnode = \"hub\"\nspeed = \"589 rpm\"\n[[node]]\nname = \"hub\"\ninertia = 10.0\n");
    for b in 0..3 {
        toml.push_str(&format!(
            "[[node]]\nname = \"blade{b}\"\ninertia = 2.0\n[[shaft]]\nbetween = [\"hub\", \"blade{b}\"]\nstiffness = 800.0\n"
        ));
    }
    let path = write_model("cyclic.toml", &toml);
    let (code, out, err) =
        rotordrive(&["modes", &path, "--max-frequency", "10", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let f = frequencies(&out);
    let tau = 2.0 * std::f64::consts::PI;
    let cyclic = (800.0_f64 / 2.0).sqrt() / tau;
    let collective = (800.0_f64 * (10.0 + 6.0) / 20.0).sqrt() / tau;
    assert_eq!(f.len(), 4, "{f:?}");
    assert_eq!(f[0], 0.0);
    assert!((f[1] - cyclic).abs() < 1e-12 * cyclic && (f[2] - cyclic).abs() < 1e-12 * cyclic);
    assert!((f[3] - collective).abs() < 1e-12 * collective);
}

#[test]
fn table_and_csv_outputs_and_check() {
    let path = write_model("contract2.toml", CONTRACT_MODEL);
    let (code, out, _) = rotordrive(&["modes", &path, "--count", "1"]);
    assert_eq!(code, 0);
    assert!(out.contains("frequency [Hz]") && out.contains("two-engine example"));
    let (code, out, _) = rotordrive(&["modes", &path, "--count", "1", "--format", "csv"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("mode,frequency_hz,"));
    assert_eq!(out.lines().count(), 3);
    let (code, out, _) = rotordrive(&["check", &path, "--format", "json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    let pinion = v["elements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == "pinion")
        .unwrap();
    // Own speed 10 x 27 rad/s; inertia reduced by 10^2 (seed 001, Table 2 footnote).
    assert!((pinion["speed_rad_s"].as_f64().unwrap() - 270.0).abs() < 1e-9);
    assert!((pinion["reduced"].as_f64().unwrap() - 5.0).abs() < 1e-12);
}

#[test]
fn shipped_examples_run_by_both_methods() {
    for model in [
        "models/xv15_config2_helicopter.toml",
        "models/ge38.toml",
        "models/bo105.toml",
        "models/uh60a.toml",
    ] {
        let mut freqs = Vec::new();
        for method in ["tmm", "fem"] {
            let (code, out, err) = rotordrive(&[
                "modes",
                model,
                "--method",
                method,
                "--max-frequency",
                "300",
                "--format",
                "json",
            ]);
            assert_eq!(code, 0, "{model}: {err}");
            freqs.push(frequencies(&out));
        }
        assert_eq!(freqs[0].len(), freqs[1].len(), "{model}");
        for (a, b) in freqs[0].iter().zip(&freqs[1]) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-300),
                "{model}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn ge38_reproduces_the_published_lumped_model_frequencies() {
    // benchmarks.md B9 (Gutz GE38 model, frequencies by two independent methods).
    let (code, out, err) = rotordrive(&[
        "modes",
        "models/ge38.toml",
        "--count",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let f = frequencies(&out);
    for (a, b) in f[1..]
        .iter()
        .zip([1.4928, 4.9638, 13.6366, 13.6409, 39.6032])
    {
        // Printed to 4 decimals, and the model file's SI conversion carries 5 digits.
        assert!((a - b).abs() < 2e-4 * b, "{a} vs {b}");
    }
}

#[test]
fn usage_errors_exit_with_2() {
    let (code, _, err) = rotordrive(&["modes"]);
    assert_eq!(code, 2);
    assert!(err.contains("FILE") || err.contains("<FILE>"), "{err}");
    let (code, _, err) = rotordrive(&["modes", "does/not/exist.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cannot read model file `does/not/exist.toml`"),
        "{err}"
    );
}

/// Engine J1 = 1 and rotor J2 = 4 on k = 2e4 N m/rad: one elastic mode at
/// sqrt(k (J1 + J2) / (J1 J2)) / 2 pi = 25.1646 Hz. Near 1e154 Hz the squared
/// limit times the inertias overflows and the TMM once listed only the rigid
/// mode with exit code 0; limits above 1e12 Hz are refused by both methods.
#[test]
fn a_frequency_limit_beyond_the_floating_point_range_is_refused() {
    let path = write_model(
        "two_inertia_limit.toml",
        "[reference]\nnode = \"rotor\"\nspeed = 100.0\n[[node]]\nname = \"engine\"\ninertia = 1.0\n\
         [[node]]\nname = \"rotor\"\ninertia = 4.0\n[[shaft]]\nbetween = [\"engine\", \"rotor\"]\nstiffness = 2.0e4\n",
    );
    let want = (2.0e4_f64 * 5.0 / 4.0).sqrt() / (2.0 * std::f64::consts::PI);
    for method in ["tmm", "fem"] {
        let (code, out, err) = rotordrive(&[
            "modes",
            &path,
            "--method",
            method,
            "--max-frequency",
            "1e12",
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{method}: {err}");
        let f = frequencies(&out);
        // Lumped two-inertia model: both solvers are exact to rounding; 1e-9 relative.
        assert_eq!(f.len(), 2, "{method}: {f:?}");
        assert!(
            (f[1] - want).abs() < 1e-9 * want,
            "{method}: {} vs {want}",
            f[1]
        );
        for limit in ["1e13", "1e300"] {
            let (code, out, err) =
                rotordrive(&["modes", &path, "--method", method, "--max-frequency", limit]);
            assert_eq!(code, 2, "{method} {limit}: {out}");
            assert!(
                err.contains(&format!("the frequency limit {limit} Hz"))
                    && err.contains("give --max-frequency at most 1e12"),
                "{method} {limit}: {err}"
            );
        }
    }
}

/// A massless node between two springs k1, k2 leaves one elastic mode of
/// J1 = 2 and J2 = 3 on the series spring k = k1 k2 / (k1 + k2):
/// omega^2 = k (J1 + J2) / (J1 J2). Asked for 10 modes, the TMM once counted the
/// massless node as a degree of freedom and failed ("no natural frequency below
/// inf Hz"); it must answer as the FEM does, with the one mode and a warning.
#[test]
fn a_massless_node_adds_no_mode_and_the_tmm_answers_a_count_as_the_fem() {
    let path = write_model(
        "massless_middle.toml",
        "[reference]\nnode = \"b\"\nspeed = 100.0\n[[node]]\nname = \"a\"\ninertia = 2.0\n\
         [[node]]\nname = \"m\"\ninertia = 0.0\n[[node]]\nname = \"b\"\ninertia = 3.0\n\
         [[shaft]]\nbetween = [\"a\", \"m\"]\nstiffness = 1.0e4\n\
         [[shaft]]\nbetween = [\"m\", \"b\"]\nstiffness = 3.0e4\n",
    );
    let k = 1.0e4 * 3.0e4 / 4.0e4;
    let want = (k * 5.0 / 6.0_f64).sqrt() / (2.0 * std::f64::consts::PI);
    for method in ["tmm", "fem"] {
        let (code, out, err) = rotordrive(&[
            "modes", &path, "--method", method, "--count", "10", "--format", "json",
        ]);
        assert_eq!(code, 0, "{method}: {err}");
        let f = frequencies(&out);
        // Exact lumped model on both solvers: 1e-9 relative.
        assert_eq!(f.len(), 2, "{method}: {f:?}");
        assert!(
            (f[1] - want).abs() < 1e-9 * want,
            "{method}: {} vs {want}",
            f[1]
        );
        assert!(err.contains("model has only 1"), "{method}: {err}");
    }
}

/// A shaft of 1e300 N m/rad on inertias of 1 and 4 kg m^2 puts its mode near
/// 1.8e149 Hz, where the TMM count overflows. The refusal once read "no
/// natural frequency below inf Hz" and, from `sweep`, printed the value as a
/// 301-digit integer; it must name the value in exponent form and the cause.
/// The model file refuses the value itself (magnitudes up to 1e100); `sweep`
/// sets it past the file and reaches the solver.
#[test]
fn an_overflowing_count_names_the_value_and_the_extreme_ratios() {
    let model = |k: &str| {
        format!(
            "[reference]\nnode = \"rotor\"\nspeed = 100.0\n[[node]]\nname = \"engine\"\ninertia = 1.0\n\
             [[node]]\nname = \"rotor\"\ninertia = 4.0\n[[shaft]]\nname = \"mast\"\n\
             between = [\"engine\", \"rotor\"]\nstiffness = {k}\n"
        )
    };
    let stiff = write_model("overflow_stiff.toml", &model("1e300"));
    let plain = write_model("overflow_plain.toml", &model("2.0e4"));
    let (code, _, err) = rotordrive(&["modes", stiff.as_str()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("`stiffness` = 1e300 N m/rad is beyond the magnitude 1e100"),
        "{err}"
    );
    let runs = [vec![
        "sweep",
        plain.as_str(),
        "--set",
        "shaft.mast.stiffness=1e300",
    ]];
    for args in runs {
        let (code, out, err) = rotordrive(&args);
        assert_eq!(code, 2, "{args:?}: {out}");
        assert!(
            err.contains("at every trial frequency up to")
                && err.contains("check the model for extreme values")
                && !err.contains("inf Hz")
                && !err.contains("0000000000"),
            "{args:?}: {err}"
        );
    }
    let (_, _, err) = rotordrive(&["sweep", &plain, "--set", "shaft.mast.stiffness=1e300"]);
    assert!(err.contains("at shaft.mast.stiffness = 1e300: "), "{err}");
}

/// Engine J1 and rotor J2 = 4 on k: one elastic mode at
/// sqrt(k (J1 + J2) / (J1 J2)) / 2 pi. With J1 = 1e100 or 1e90 (11.254 Hz)
/// the FEM's reduction to standard form loses the small terms (J1 = 1e300
/// and k = 1e300 once printed the mode at 0 Hz with exit code 0; the file
/// now refuses magnitudes beyond 1e100); the eigenpair check must refuse
/// them and name the fix. J1 = 1e6 (a ratio
/// double precision resolves) still answers the closed form.
#[test]
fn fem_pairs_that_fail_the_residual_check_are_refused() {
    let model = |j1: &str, k: &str| {
        format!(
            "[reference]\nnode = \"rotor\"\nspeed = 100.0\n[[node]]\nname = \"engine\"\ninertia = {j1}\n\
             [[node]]\nname = \"rotor\"\ninertia = 4.0\n[[shaft]]\nbetween = [\"engine\", \"rotor\"]\nstiffness = {k}\n"
        )
    };
    // 1e300 no longer reaches the solver: the file takes magnitudes up to 1e100.
    let beyond = write_model("residual_beyond.toml", &model("1.0", "1e300"));
    let (code, _, err) = rotordrive(&["modes", &beyond, "--method", "fem"]);
    assert_eq!(code, 2);
    assert!(err.contains("beyond the magnitude 1e100"), "{err}");
    for (name, j1, k) in [("heavy", "1e100", "2.0e4"), ("heavier", "1e90", "2.0e4")] {
        let path = write_model(&format!("residual_{name}.toml"), &model(j1, k));
        let (code, out, err) = rotordrive(&["modes", &path, "--method", "fem"]);
        assert_eq!(code, 2, "{name}: {out}");
        assert!(
            err.contains("FEM mode 2")
                && err.contains("fails the eigen-residual check")
                && err.contains("use --method tmm or rescale")
                && !err.contains("NaN")
                && !err.contains("inf"),
            "{name}: {err}"
        );
    }
    let path = write_model("residual_wide.toml", &model("1e6", "2.0e4"));
    let (code, out, err) = rotordrive(&["modes", &path, "--method", "fem", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let f = frequencies(&out);
    let want = (2.0e4_f64 * (1e6 + 4.0) / (4e6)).sqrt() / (2.0 * std::f64::consts::PI);
    // Lumped model, ratio 2.5e5 between the inertias: the solver is exact to
    // rounding times that ratio (~1e-10); 1e-8 relative.
    assert!((f[1] - want).abs() < 1e-8 * want, "{} vs {want}", f[1]);
}

/// A clamped chain (no rigid motion, so no rigid-orthogonality test): ground -
/// k - J_a - k - J_b with k = 1e4 N m/rad. With J_a = 1e100, J_b = 1 the FEM
/// returned mode 1 twice, the second time at 4.0e-19 Hz instead of 15.9 Hz
/// (at 1e80 at 4.0e-9 Hz),
/// with exit code 0: both pairs have residuals at rounding (|lambda| ||M||
/// swamps them). Distinct eigenvalues have M-orthogonal modes, so the second
/// is refused; J_a = 1e50 (frequencies right to 1e-11) and the mirrored
/// chains still answer, against the closed form of the 2x2 pencil:
/// lambda^2 - lambda (2k/J_a + k/J_b) + k^2/(J_a J_b) = 0.
#[test]
fn a_clamped_chain_that_returns_a_mode_twice_is_refused() {
    let model = |ja: &str, jb: &str| {
        format!(
            "[reference]\nnode = \"a\"\nspeed = 100.0\n[[node]]\nname = \"base\"\ninertia = 1.0\nfixed = true\n\
             [[node]]\nname = \"a\"\ninertia = {ja}\n[[node]]\nname = \"b\"\ninertia = {jb}\n\
             [[shaft]]\nbetween = [\"base\", \"a\"]\nstiffness = 1.0e4\n\
             [[shaft]]\nbetween = [\"a\", \"b\"]\nstiffness = 1.0e4\n"
        )
    };
    for ja in ["1e80", "1e100"] {
        let path = write_model(&format!("clamped_heavy_{ja}.toml"), &model(ja, "1.0"));
        let (code, out, err) = rotordrive(&["modes", &path, "--method", "fem", "--count", "2"]);
        assert_eq!(code, 2, "{ja}: {out}");
        assert!(
            err.contains("FEM mode 2")
                && err.contains("its M-cosine to mode 1 is 1.0e0")
                && err.contains("use --method tmm or rescale"),
            "{ja}: {err}"
        );
    }
    for (ja, jb) in [("1e50", "1.0"), ("1.0", "1e50"), ("1.0", "1.0")] {
        let path = write_model(&format!("clamped_{ja}_{jb}.toml"), &model(ja, jb));
        let (code, out, err) = rotordrive(&[
            "modes", &path, "--method", "fem", "--count", "2", "--format", "json",
        ]);
        assert_eq!(code, 0, "{ja} {jb}: {err}");
        let f = frequencies(&out);
        let (k, a, b): (f64, f64, f64) = (1.0e4, ja.parse().unwrap(), jb.parse().unwrap());
        let sum = 2.0 * k / a + k / b;
        let product = k * k / (a * b);
        let high = 0.5 * (sum + (sum * sum - 4.0 * product).sqrt());
        let hz = |l: f64| l.sqrt() / (2.0 * std::f64::consts::PI);
        // The small root as product / high (no cancellation). 1e-8: measured
        // 8e-12 at the ratio 1e50, exact to rounding at 1.
        for (got, want) in f.iter().zip([hz(product / high), hz(high)]) {
            assert!(
                (got - want).abs() < 1e-8 * want,
                "{ja} {jb}: {f:?} vs {want}"
            );
        }
    }
}

#[test]
fn help_into_a_closed_pipe_is_not_a_panic() {
    // `rotordrive control-design --help | true`: the reader is gone before the help is
    // written. The write fails with a broken pipe, which must end the command with
    // exit 0 (as `emit` does for results), not a panic (exit 101).
    for args in [["control-design", "--help"], ["simulate", "--help"]] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rotordrive"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
