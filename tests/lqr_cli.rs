//! `rotordrive lqr SYSTEM.toml --format json` in the contract of issue 6,
//! against independent solvers (tests/reference/lqr/, made by
//! tests/reference/lqr_refs.py: scipy `solve_continuous_are`, python-control
//! with SLICOT SB02MD, and the better of the two after two Newton-Kleinman
//! steps; the test uses the one with the smallest extended-precision
//! residual), and its error messages.

use serde_json::Value;

mod common;
use common::rotordrive;

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn poles(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap()))
        .collect()
}

fn fro(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

/// Norm-wise relative difference `||x - y||_F / ||y||_F`.
fn rel(x: &[Vec<f64>], y: &[Vec<f64>]) -> f64 {
    assert_eq!(x.len(), y.len());
    let d: Vec<Vec<f64>> = x
        .iter()
        .zip(y)
        .map(|(a, b)| {
            assert_eq!(a.len(), b.len());
            a.iter().zip(b).map(|(u, v)| u - v).collect()
        })
        .collect();
    fro(&d) / fro(y)
}

/// Largest distance from a reference pole to the nearest of ours, relative
/// to the reference pole's modulus.
fn pole_distance(ours: &[(f64, f64)], theirs: &[(f64, f64)]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    theirs
        .iter()
        .map(|z| {
            let d = ours
                .iter()
                .map(|p| (p.0 - z.0).hypot(p.1 - z.1))
                .fold(f64::INFINITY, f64::min);
            d / z.0.hypot(z.1)
        })
        .fold(0.0, f64::max)
}

#[test]
fn lqr_json_matches_independent_solvers_on_every_reference_case() {
    let dir = format!("{}/tests/reference/lqr", env!("CARGO_MANIFEST_DIR"));
    let mut cases: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml")
                .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    cases.sort();
    assert!(cases.len() >= 18, "reference cases missing: {cases:?}");
    for case in &cases {
        let (code, out, err) =
            rotordrive(&["lqr", &format!("{dir}/{case}.toml"), "--format", "json"]);
        assert_eq!(code, 0, "{case}: {err}");
        let ours: Value = serde_json::from_str(&out).unwrap();
        let obj = ours.as_object().unwrap();
        let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
        keys.sort();
        assert_eq!(
            keys,
            ["k", "poles", "residual", "s"],
            "{case}: contract keys"
        );
        let refs: Value =
            serde_json::from_str(&std::fs::read_to_string(format!("{dir}/{case}.json")).unwrap())
                .unwrap();
        let best = &refs[refs["best"].as_str().unwrap()];
        let ds = rel(&matrix(&ours["s"]), &matrix(&best["s"]));
        let dk = rel(&matrix(&ours["k"]), &matrix(&best["k"]));
        let dp = pole_distance(&poles(&ours["poles"]), &poles(&best["poles"]));
        let residual = ours["residual"].as_f64().unwrap();
        eprintln!(
            "{case:28}: S {ds:.1e}  K {dk:.1e}  poles {dp:.1e}  residual ours {residual:.1e} vs {} {:.1e}",
            refs["best"], best["residual"].as_f64().unwrap()
        );
        // 1e-8 relative: the accuracy the issue asks for; every reference
        // here has a residual below 1e-12 and our solutions below 1e-13.
        assert!(ds <= 1e-8, "{case}: S differs by {ds:e}");
        assert!(dk <= 1e-8, "{case}: K differs by {dk:e}");
        if let Some(twin) = refs["twin"].as_str() {
            // Exactly equivalent well-scaled problem (x = D x', D powers of
            // two): S' = D S D, K' = K D, the same poles. Its poles are well
            // conditioned, so they are the reference here; the badly scaled
            // reference's own eig(A - B K) loses digits (up to 1.5e-8).
            let t: Value = serde_json::from_str(
                &std::fs::read_to_string(format!("{dir}/{twin}.json")).unwrap(),
            )
            .unwrap();
            let tb = &t[t["best"].as_str().unwrap()];
            let d: Vec<f64> = refs["d"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let s_twin: Vec<Vec<f64>> = matrix(&tb["s"])
                .iter()
                .enumerate()
                .map(|(i, r)| r.iter().enumerate().map(|(j, x)| d[i] * x * d[j]).collect())
                .collect();
            let k_twin: Vec<Vec<f64>> = matrix(&tb["k"])
                .iter()
                .map(|r| r.iter().zip(&d).map(|(x, dj)| x * dj).collect())
                .collect();
            let (dst, dkt) = (
                rel(&matrix(&ours["s"]), &s_twin),
                rel(&matrix(&ours["k"]), &k_twin),
            );
            let dpt = pole_distance(&poles(&ours["poles"]), &poles(&tb["poles"]));
            eprintln!(
                "{:28}  vs twin {twin}: S {dst:.1e}  K {dkt:.1e}  poles {dpt:.1e}",
                ""
            );
            assert!(
                dst <= 1e-8 && dkt <= 1e-8 && dpt <= 1e-8,
                "{case} vs {twin}"
            );
        } else {
            assert!(dp <= 1e-8, "{case}: poles differ by {dp:e}");
        }
        assert!(residual < 1e-12, "{case}: residual {residual:e}");
        assert!(poles(&ours["poles"]).iter().all(|p| p.0 < 0.0));
    }
}

fn write(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-lqr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

const EXAMPLE: &str = "a = [[0.0, 1.0], [-2.0, -0.1]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nr = [[0.01]]\n";

#[test]
fn issue_example_matches_the_closed_form() {
    // x'' + 0.1 x' + 2 x = u, Q = I, R = r: with S = [[s1, s2], [s2, s3]] the
    // CARE gives s2 = r(-2 + sqrt(4 + 1/r)) (entry 1,1), then
    // s3 = r(-0.1 + sqrt(0.01 + (1 + 2 s2)/r)) (entry 2,2), and K = [s2, s3] / r.
    let path = write("example.toml", EXAMPLE);
    let (code, out, err) = rotordrive(&["lqr", &path, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let r = 0.01_f64;
    let s2 = r * (-2.0 + (4.0 + 1.0 / r).sqrt());
    let s3 = r * (-0.1 + (0.01 + (1.0 + 2.0 * s2) / r).sqrt());
    let k = matrix(&v["k"]);
    // 1e-13: a handful of rounding units on O(10) numbers.
    assert!((k[0][0] - s2 / r).abs() < 1e-13 * (s2 / r), "{k:?}");
    assert!((k[0][1] - s3 / r).abs() < 1e-13 * (s3 / r), "{k:?}");
    // Closed loop s^2 + (0.1 + k2) s + (2 + k1): its roots.
    let (b, c) = (0.1 + s3 / r, 2.0 + s2 / r);
    let disc = (b * b - 4.0 * c).sqrt();
    let exact = [(-b - disc) / 2.0, (-b + disc) / 2.0];
    let p = poles(&v["poles"]);
    for (ours, e) in p.iter().zip(exact) {
        assert!(
            (ours.0 - e).abs() < 1e-12 * e.abs() && ours.1 == 0.0,
            "{p:?} vs {exact:?}"
        );
    }
    // Table format prints the same gain.
    let (code, out, _) = rotordrive(&["lqr", &path]);
    assert_eq!(code, 0);
    assert!(
        out.contains("gain K") && out.contains("damping ratio"),
        "{out}"
    );
}

/// Exit code 2, and the message names the file, the line, the matrix and contains `needle`.
fn assert_refused(name: &str, text: &str, line: usize, matrix: &str, needle: &str) {
    let path = write(name, text);
    let (code, out, err) = rotordrive(&["lqr", &path, "--format", "json"]);
    assert_eq!(code, 2, "{name}: accepted:\n{out}");
    assert!(out.is_empty(), "{name}: partial output {out}");
    assert!(
        err.contains(&format!("{name}:{line}:")),
        "{name}: no file:line {line}:\n{err}"
    );
    assert!(
        err.contains(&format!("matrix `{matrix}`")),
        "{name}: matrix not named:\n{err}"
    );
    assert!(err.contains(needle), "{name}: {needle:?} missing:\n{err}");
    assert!(err.contains("help:"), "{name}: no fix proposed:\n{err}");
}

#[test]
fn bad_systems_are_refused_with_file_line_and_fix() {
    assert_refused(
        "r_not_pd.toml",
        &EXAMPLE.replace("[[0.01]]", "[[-0.01]]"),
        4,
        "r",
        "not positive definite",
    );
    assert_refused(
        "q_indefinite.toml",
        &EXAMPLE.replace(
            "q = [[1.0, 0.0], [0.0, 1.0]]",
            "q = [[1.0, 2.0], [2.0, 1.0]]",
        ),
        3,
        "q",
        "not positive semidefinite",
    );
    // x1' = x1 (unstable), x2' = -x2 + u: the unstable mode is not reachable.
    assert_refused(
        "uncontrollable.toml",
        "a = [[1.0, 0.0], [0.0, -1.0]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nr = [[1.0]]\n",
        2,
        "b",
        "not stabilizable",
    );
    assert_refused(
        "b_rows.toml",
        &EXAMPLE.replace("b = [[0.0], [1.0]]", "b = [[0.0], [1.0], [2.0]]"),
        2,
        "b",
        "B is 3x1 but must be 2x1",
    );
    assert_refused(
        "r_shape.toml",
        &EXAMPLE.replace("[[0.01]]", "[[0.01, 0.0], [0.0, 1.0]]"),
        4,
        "r",
        "R is 2x2 but must be 1x1",
    );
    assert_refused(
        "ragged.toml",
        &EXAMPLE.replace("[-2.0, -0.1]", "[-2.0]"),
        1,
        "a",
        "row 2 has 1 entries but row 1 has 2",
    );
    assert_refused(
        "text_entry.toml",
        &EXAMPLE.replace("-0.1", "\"x\""),
        1,
        "a",
        "must be a number",
    );
    assert_refused(
        "infinite.toml",
        &EXAMPLE.replace("-0.1", "inf"),
        1,
        "a",
        "finite",
    );
    // missing r: reported at the top of the file.
    let path = write("missing.toml", &EXAMPLE.replace("r = [[0.01]]\n", ""));
    let (code, _, err) = rotordrive(&["lqr", &path]);
    assert_eq!(code, 2);
    assert!(
        err.contains("`r` is missing") && err.contains("missing.toml:1:"),
        "{err}"
    );
    // TOML syntax error with its line.
    let path = write(
        "syntax.toml",
        &EXAMPLE.replace("r = [[0.01]]", "r = [[0.01]"),
    );
    let (code, _, err) = rotordrive(&["lqr", &path]);
    assert_eq!(code, 2);
    assert!(err.contains("syntax.toml:4:"), "{err}");
}

/// x'' + 0.1 x' - 2 x = u (unstable), Q = I: with r = 2.5e99 (or its mirror
/// 2.5e-101) the solve fails and was reported as "not stabilizable"; the
/// issue example with r = 1e-300 printed "NaN NaNi". The weights' scaling is named
/// instead, with the factor that balances them: q b^2 / (r a^2) by largest
/// entries is 1 / (4 r) (a = 2, b = 1, q = 1), i.e. exactly 1e-100 and 1e100.
#[test]
fn weights_far_out_of_scale_are_named_with_the_factor_that_balances_them() {
    let plant = |r: &str| {
        format!("a = [[0.0, 1.0], [2.0, -0.1]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nr = [[{r}]]\n")
    };
    for (r, exponent) in [("2.5e99", "-100"), ("2.5e-101", "100")] {
        assert_refused(
            &format!("weights_{r}.toml"),
            &plant(r),
            4,
            "r",
            &format!("the weights are out of scale with the system: q b^2 / (r a^2) (largest entries, r through its Cholesky factor) is about 1e{exponent}"),
        );
        let path = write(&format!("weights_{r}.toml"), &plant(r));
        let (_, _, err) = rotordrive(&["lqr", &path]);
        assert!(
            err.contains(&format!("multiply R by 1e{exponent}"))
                && !err.contains("stabilizable")
                && !err.contains("NaN"),
            "{err}"
        );
    }
    // The balanced system (r = 2.5e99 * 1e-100 = 0.25) is solved, as the message
    // says. Return difference (Kalman): c(s) c(-s) = p(s) p(-s) + (1 - s^2) / r
    // with p(s) = s^2 + 0.1 s - 2, so the closed loop s^2 + c1 s + c0 has
    // c0 = sqrt(8), c1 = sqrt(8.01 + 2 c0), and K = [c0 + 2, c1 - 0.1].
    let path = write("weights_balanced.toml", &plant("0.25"));
    let (code, out, err) = rotordrive(&["lqr", &path, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let k = matrix(&serde_json::from_str::<Value>(&out).unwrap()["k"]);
    let c0 = 8f64.sqrt();
    let c1 = (8.01 + 2.0 * c0).sqrt();
    // 1e-13: a handful of rounding units on O(1) numbers, as in the example above.
    assert!((k[0][0] - (c0 + 2.0)).abs() < 1e-13 * (c0 + 2.0), "{k:?}");
    assert!((k[0][1] - (c1 - 0.1)).abs() < 1e-13 * (c1 - 0.1), "{k:?}");
    // The issue example (stable) with r = 1e-300: 1 / (4e-300) = 2.5e299.
    let path = write(
        "example_tiny_r.toml",
        &EXAMPLE.replace("[[0.01]]", "[[1e-300]]"),
    );
    let (code, _, err) = rotordrive(&["lqr", &path]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("multiply R by 1e299") && !err.contains("NaN"),
        "{err}"
    );
    // control-design: R = --input-weight times I. The suggested factor is read from
    // the message, and the rescaled weight must then be solved.
    for weight in ["1e-300", "1e300"] {
        let args = [
            "control-design",
            "models/uh60a.toml",
            "--input",
            "main_gearbox",
        ];
        let (code, _, err) = rotordrive(&[&args[..], &["--input-weight", weight]].concat());
        assert_eq!(code, 2, "{weight}: {err}");
        assert!(
            err.contains("the weights are out of scale with the system")
                && !err.contains("stabilizable")
                && !err.contains("NaN"),
            "{weight}: {err}"
        );
        let key = "multiply R by 1e";
        let at = &err[err.find(key).unwrap() + key.len()..];
        let exponent: i32 = at.split(' ').next().unwrap().parse().unwrap();
        let rescaled = format!(
            "{:e}",
            weight.parse::<f64>().unwrap() * 10f64.powi(exponent)
        );
        let (code, _, err) = rotordrive(&[&args[..], &["--input-weight", &rescaled]].concat());
        assert_eq!(code, 0, "{weight} -> {rescaled}: {err}");
    }
    // A system whose own entries span 1e600 is not blamed on the weights, and its
    // message has no NaN in it.
    let path = write(
        "wide_a.toml",
        "a = [[1e-300, 1.0], [0.0, 1e300]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nr = [[1.0]]\n",
    );
    let (code, _, err) = rotordrive(&["lqr", &path]);
    assert_eq!(code, 2, "{err}");
    assert!(
        !err.contains("NaN") && err.contains("no stabilizing Riccati solution"),
        "{err}"
    );
}
