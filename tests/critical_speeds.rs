//! Bending critical speeds of drive shafts against closed forms (Blevins,
//! *Formulas for Natural Frequency and Mode Shape*, 1979, Table 8-1 and
//! Table 8-8), the rigid-body limits of soft bearings, and a second method
//! (cubic-Hermite FEM converging to the TMM roots); bad input gives
//! file:line errors and exit code 2.

use std::f64::consts::PI;

use rotordrive::analysis::critical_speeds::{critical_speeds, CriticalSpeeds, Method, Selection};
use rotordrive::input::load_drive_shafts_str;
use rotordrive::model::drive_shaft::DriveShaft;

mod common;
use common::rotordrive;

/// A uniform shaft: EI = 2.0e5 N m^2, m = 4.0 kg/m, L = 3.0 m, with extra TOML lines.
const EI: f64 = 2.0e5;
const M: f64 = 4.0;
const L: f64 = 3.0;

fn shaft(extra: &str) -> DriveShaft {
    let text = format!(
        "[[drive_shaft]]\nname = \"test\"\nsegments = [{{ length = {L}, ei = {EI}, mass_per_length = {M} }}]\n{extra}\n"
    );
    load_drive_shafts_str("test.toml", &text)
        .unwrap_or_else(|e| panic!("{e}"))
        .remove(0)
}

fn load(text: &str) -> DriveShaft {
    load_drive_shafts_str("test.toml", text)
        .unwrap_or_else(|e| panic!("{e}"))
        .remove(0)
}

fn tmm(s: &DriveShaft, n: usize) -> CriticalSpeeds {
    critical_speeds(s, Method::Tmm, Selection::Count(n)).unwrap()
}

fn omegas(r: &CriticalSpeeds) -> Vec<f64> {
    r.speeds.iter().map(|c| c.omega).collect()
}

/// omega for a tabulated beta L over a span of length l.
fn omega_of(beta_l: f64, l: f64) -> f64 {
    (beta_l / l).powi(2) * (EI / M).sqrt()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            ((g - w) / w).abs() < tol,
            "{what}: got {g}, want {w} (rel {:e})",
            (g - w) / w
        );
    }
}

#[test]
fn pinned_pinned_is_n_pi_over_l_squared() {
    // omega_n = (n pi / L)^2 sqrt(EI / m): exact, so 1e-11 leaves only rounding.
    let s = shaft("bearings = [{ at = 0.0 }, { at = 3.0 }]");
    let r = tmm(&s, 6);
    assert_eq!(r.rigid_body_modes, 0);
    let want: Vec<f64> = (1..=6).map(|n| omega_of(n as f64 * PI, L)).collect();
    assert_close(&omegas(&r), &want, 1e-11, "pinned-pinned");
}

#[test]
fn free_free_matches_the_tabulated_roots() {
    // Blevins Table 8-1, free-free: beta L = 4.73004074, 7.85320462, 10.9956078,
    // 14.1371655, 17.2787597 (9 digits given, hence 1e-8).
    let s = shaft("");
    let r = tmm(&s, 5);
    assert_eq!(r.rigid_body_modes, 2, "translation and tilt");
    let table = [
        4.730_040_74,
        7.853_204_62,
        10.995_607_8,
        14.137_165_5,
        17.278_759_7,
    ];
    let want: Vec<f64> = table.iter().map(|&b| omega_of(b, L)).collect();
    assert_close(&omegas(&r), &want, 1e-8, "free-free");
}

#[test]
fn clamped_free_matches_the_tabulated_roots() {
    // Blevins Table 8-1, clamped-free: 1.87510407, 4.69409113, 7.85475744, 10.9955407, 14.1371684.
    let s = shaft("bearings = [{ at = 0.0, clamped = true }]");
    let r = tmm(&s, 5);
    let table = [
        1.875_104_07,
        4.694_091_13,
        7.854_757_44,
        10.995_540_7,
        14.137_168_4,
    ];
    let want: Vec<f64> = table.iter().map(|&b| omega_of(b, L)).collect();
    assert_close(&omegas(&r), &want, 1e-8, "clamped-free");
}

#[test]
fn clamped_free_with_tip_mass_matches_its_frequency_equation() {
    // Cantilever with end mass M_t = mu m L (Blevins Table 8-8, case 1):
    // 1 + cos(l) cosh(l) + mu l (cos(l) sinh(l) - sin(l) cosh(l)) = 0, l = beta L,
    // solved here by bisection (independent of the TMM); 1e-9 for the bisection width.
    let mu = 0.7;
    let s = shaft(&format!(
        "bearings = [{{ at = 0.0, clamped = true }}]\nmasses = [{{ at = {L}, mass = {} }}]",
        mu * M * L
    ));
    let f = |l: f64| 1.0 + l.cos() * l.cosh() + mu * l * (l.cos() * l.sinh() - l.sin() * l.cosh());
    let mut roots = Vec::new();
    let mut a = 0.1;
    while roots.len() < 4 {
        let b = a + 0.01;
        if f(a).signum() != f(b).signum() {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(lo).signum() == f(mid).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        a = b;
    }
    let want: Vec<f64> = roots.iter().map(|&b| omega_of(b, L)).collect();
    assert_close(
        &omegas(&tmm(&s, 4)),
        &want,
        1e-9,
        "cantilever with tip mass",
    );
}

#[test]
fn two_equal_spans_on_rigid_bearings_are_pinned_pinned_and_clamped_pinned_spans() {
    // Continuous beam over two equal spans l (pinned ends, rigid middle bearing):
    // antisymmetric modes are pinned-pinned spans (beta l = n pi), symmetric ones
    // have zero slope at the middle, i.e. clamped-pinned spans (tan x = tanh x:
    // 3.92660231, 7.06858275, 10.2101761; Blevins Table 8-1).
    let s = shaft("bearings = [{ at = 0.0 }, { at = 1.5 }, { at = 3.0 }]");
    let l = L / 2.0;
    let mut want: Vec<f64> = [
        PI,
        2.0 * PI,
        3.0 * PI,
        3.926_602_31,
        7.068_582_75,
        10.210_176_1,
    ]
    .iter()
    .map(|&b| omega_of(b, l))
    .collect();
    want.sort_by(f64::total_cmp);
    assert_close(&omegas(&tmm(&s, 6)), &want, 1e-8, "two spans");
}

#[test]
fn three_equal_spans_fill_the_first_pass_band() {
    // Beams on equally spaced rigid supports (Mead, J. Sound Vib. 11 (1970)
    // 181-197): the k-th pass band runs from the span's pinned-pinned
    // (beta l = k pi) to its clamped-clamped frequency (4.73004074 for k = 1).
    // With pinned ends and N = 3 spans, the band holds N modes; its lower
    // edge is a mode (every span pinned-pinned, alternating sign), exactly pi,
    // and so is the lower edge of the second band, exactly 2 pi.
    let s = shaft("bearings = [{ at = 0.0 }, { at = 1.0 }, { at = 2.0 }, { at = 3.0 }]");
    let r = omegas(&tmm(&s, 4));
    let l = 1.0;
    assert!(((r[0] - omega_of(PI, l)) / r[0]).abs() < 1e-11);
    assert!(r[1] > omega_of(PI, l) * (1.0 + 1e-6) && r[2] < omega_of(4.730_040_74, l));
    assert!(((r[3] - omega_of(2.0 * PI, l)) / r[3]).abs() < 1e-11);
}

#[test]
fn flexible_bearings_tend_to_the_rigid_limit_and_to_rigid_body_modes() {
    // Stiff end springs -> pinned-pinned; the gap shrinks like 1/k.
    let exact = omega_of(PI, L);
    let unit = EI / L.powi(3);
    let mut last_gap = f64::INFINITY;
    for k in [1e2, 1e4, 1e6, 1e8] {
        let s = shaft(&format!(
            "bearings = [{{ at = 0.0, stiffness = {} }}, {{ at = {L}, stiffness = {} }}]",
            k * unit,
            k * unit
        ));
        // For stiff springs the bounce and rocking modes lie far above: mode 1 is the bending one.
        let w = tmm(&s, 1).speeds[0].omega;
        let gap = (exact - w) / exact;
        assert!(gap > 0.0, "a spring is softer than a rigid support");
        assert!(gap < last_gap / 50.0, "k = {k}: gap {gap} vs {last_gap}");
        last_gap = gap;
    }
    assert!(last_gap < 1e-6);
    // Soft springs: the shaft bounces and rocks as a rigid body,
    // omega^2 = 2k / (m L) and 6k / (m L); the bending correction is O(k L^3 / EI) = 1e-4.
    let k = 1e-4 * unit;
    let s = shaft(&format!(
        "bearings = [{{ at = 0.0, stiffness = {k} }}, {{ at = {L}, stiffness = {k} }}]"
    ));
    let r = omegas(&tmm(&s, 2));
    let want = [(2.0 * k / (M * L)).sqrt(), (6.0 * k / (M * L)).sqrt()];
    assert_close(&r, &want, 1e-3, "rigid body on soft bearings");
}

#[test]
fn identical_decoupled_spans_give_each_root_twice() {
    // A clamped middle bearing separates two identical pinned-clamped spans:
    // every root is double (3.92660231, 7.06858275 per span). The count finds both.
    let s = shaft("bearings = [{ at = 0.0 }, { at = 1.5, clamped = true }, { at = 3.0 }]");
    let r = omegas(&tmm(&s, 4));
    let a = omega_of(3.926_602_31, 1.5);
    let b = omega_of(7.068_582_75, 1.5);
    assert_close(&r, &[a, a, b, b], 1e-8, "double roots");
}

/// The first root of tan x = tanh x (pinned-clamped span), by bisection to
/// full precision: the table's 9 digits would limit the tests to 1e-9.
fn pinned_clamped_root() -> f64 {
    let f = |x: f64| x.tan() - x.tanh();
    let (mut lo, mut hi) = (3.8, 4.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo).signum() == f(mid).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!((lo - 3.926_602_31).abs() < 1e-8, "Blevins Table 8-1");
    lo
}

#[test]
fn nearly_equal_spans_give_two_close_roots() {
    // Spans 1.5 and 1.5 (1 + 1e-7) behind a clamped bearing: two pinned-clamped
    // roots 2e-7 apart, each found to 1e-11 (the check width of the count is 1e-10).
    let l2 = 1.5 * (1.0 + 1e-7);
    let text = format!(
        "[[drive_shaft]]\nname = \"t\"\nsegments = [{{ length = 1.5, ei = {EI}, mass_per_length = {M} }}, {{ length = {l2}, ei = {EI}, mass_per_length = {M} }}]\nbearings = [{{ at = 0.0 }}, {{ at = 1.5, clamped = true }}, {{ at = {} }}]\n",
        1.5 + l2
    );
    let r = omegas(&tmm(&load(&text), 2));
    let x = pinned_clamped_root();
    let want = [omega_of(x, l2), omega_of(x, 1.5)];
    assert_close(&r, &want, 1e-10, "close roots");
}

/// A shaft with everything: three sections, flexible and rigid bearings,
/// masses with diametral inertia, a flexible coupling and a hinge.
const MIXED: &str = r#"
[[drive_shaft]]
name = "mixed"
youngs_modulus = "71 GPa"
density = "2800 kg/m^3"
segments = [
  { length = 1.2, outer_diameter = 0.09, inner_diameter = 0.084 },
  { length = 0.8, ei = 3.0e5, mass_per_length = 5.0 },
  { length = 1.5, outer_diameter = "100 mm", inner_diameter = "94 mm" },
]
bearings = [
  { at = 0.0, stiffness = "2e7 N/m" },
  { at = 1.2 },
  { at = 2.0, stiffness = 5.0e6, tilt_stiffness = 2.0e3 },
  { at = 3.5, clamped = true },
]
masses = [ { at = 0.0, mass = 2.0, diametral_inertia = 0.01 }, { at = 2.6, mass = 1.0 } ]
couplings = [ { at = 0.6, angular_stiffness = 4.0e4 }, { at = 2.9, angular_stiffness = 0.0 } ]
"#;

#[test]
fn finite_elements_converge_to_the_tmm_roots_from_above() {
    // Hermite cubics: frequency error O(h^4) and, being conforming with
    // consistent mass, an upper bound. Halving h cuts the error ~16x; asserted
    // > 8x while the error is above 1e-6 (beyond, the dense eigen solver's
    // rounding, ~1e-16 x lambda_max / lambda_1, starts to show). Lower-bound
    // slack 1e-8 is that rounding for <= 200 elements.
    let s = load(MIXED);
    let exact = omegas(&tmm(&s, 6));
    let mut last: Option<Vec<f64>> = None;
    for n in [4, 8, 16, 32] {
        let fem = critical_speeds(
            &s,
            Method::Fem {
                elements_per_span: n,
            },
            Selection::Count(6),
        )
        .unwrap();
        let errors: Vec<f64> = fem
            .speeds
            .iter()
            .zip(&exact)
            .map(|(f, e)| (f.omega - e) / e)
            .collect();
        for (i, e) in errors.iter().enumerate() {
            assert!(
                *e > -1e-8,
                "n = {n}, mode {i}: FEM below the exact root ({e:e})"
            );
        }
        if let Some(prev) = &last {
            for (p, e) in prev.iter().zip(&errors) {
                if *p > 1e-6 {
                    assert!(e * 8.0 < *p, "n = {n}: {e:e} after {p:e}");
                }
            }
        }
        last = Some(errors);
    }
    // (beta h)^4 / 720 with beta h <= 0.15 at 32 elements per span: < 1e-6.
    assert!(last.unwrap().iter().all(|e| *e < 1e-6));
}

#[test]
fn seed_000_interconnect_layout_agrees_with_fem() {
    // Seed 000 Fig. 5: free ends, hanger bearings at 1/3 and 2/3 of the length.
    // 32 elements per span: beta h <= 0.16 for mode 5, error (beta h)^4/720 < 1e-6.
    let s = shaft("bearings = [{ at = 1.0 }, { at = 2.0 }]");
    let exact = omegas(&tmm(&s, 5));
    let fem = critical_speeds(
        &s,
        Method::Fem {
            elements_per_span: 32,
        },
        Selection::Count(5),
    )
    .unwrap();
    assert_eq!(fem.rigid_body_modes, 0);
    assert_close(&omegas(&fem), &exact, 2e-6, "seed 000 layout");
    // The count agrees on its own: exactly five below 1.0001 x the 5th.
    let upto = critical_speeds(&s, Method::Tmm, Selection::MaxSpeed(exact[4] * 1.0001)).unwrap();
    assert_eq!(upto.speeds.len(), 5);
}

#[test]
fn max_speed_lists_every_root_below_the_limit() {
    let s = shaft("bearings = [{ at = 0.0 }, { at = 3.0 }]");
    // Pinned-pinned roots grow as n^2: below 10.5 x the first there are exactly 3.
    let w1 = omega_of(PI, L);
    let r = critical_speeds(&s, Method::Tmm, Selection::MaxSpeed(10.5 * w1)).unwrap();
    assert_eq!(r.speeds.len(), 3);
    assert!(critical_speeds(&s, Method::Tmm, Selection::MaxSpeed(f64::NAN)).is_err());
}

fn write(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-crit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn cli_json_gives_rpm_of_the_closed_form() {
    let path = write(
        "pp.toml",
        &format!(
            "[[drive_shaft]]\nname = \"pp\"\nsegments = [{{ length = {L}, ei = {EI}, mass_per_length = {M} }}]\nbearings = [{{ at = 0.0 }}, {{ at = {L} }}]\n"
        ),
    );
    let (code, out, err) =
        rotordrive(&["critical-speeds", &path, "--count", "3", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let speeds = v["shafts"][0]["critical_speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 3);
    for (n, c) in speeds.iter().enumerate() {
        let want = omega_of((n + 1) as f64 * PI, L) * 30.0 / PI;
        assert!((c["rpm"].as_f64().unwrap() - want).abs() < 1e-9 * want);
    }
    let (code, out, _) = rotordrive(&[
        "critical-speeds",
        &path,
        "--max-speed",
        "1e9",
        "--format",
        "csv",
        "--method",
        "fem",
    ]);
    assert_eq!(code, 0);
    assert!(out.lines().count() > 3);
}

#[test]
fn shipped_example_runs_and_matches_fem() {
    let path = "models/tail_rotor_drive_shaft.toml";
    let shafts = rotordrive::input::load_drive_shafts(path).unwrap();
    for s in &shafts {
        let exact = omegas(&tmm(s, 4));
        let fem = critical_speeds(
            s,
            Method::Fem {
                elements_per_span: 32,
            },
            Selection::Count(4),
        )
        .unwrap();
        // 32 elements per span: beta h <= 0.14, h^4 error (beta h)^4/720 < 1e-6.
        assert_close(&omegas(&fem), &exact, 2e-6, &s.name);
    }
    let (code, out, err) = rotordrive(&["critical-speeds", path]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("operating/critical"));
}

/// Each bad file: the expected message, file:line, exit code 2, no output file.
#[test]
fn bad_input_is_refused_with_file_line_and_the_fix() {
    let cases = [
        (
            "negative_stiffness.toml",
            "[[drive_shaft]]\nname = \"s\"\nsegments = [{ length = 2.0, ei = 1e5, mass_per_length = 3.0 }]\nbearings = [\n  { at = 0.0, stiffness = -1e6 },\n]\n",
            "bearing 1: `stiffness` must be positive, got -1000000 N/m",
            ":5:",
        ),
        (
            "outside.toml",
            "[[drive_shaft]]\nname = \"s\"\nsegments = [{ length = 2.0, ei = 1e5, mass_per_length = 3.0 }]\nbearings = [{ at = 0.0 },\n  { at = 2.5 }]\n",
            "`at` = 2.5 m is not on the shaft, whose segments add up to 2 m",
            ":5:",
        ),
        (
            "zero_length.toml",
            "[[drive_shaft]]\nname = \"s\"\nsegments = [\n  { length = 0.0, ei = 1e5, mass_per_length = 3.0 },\n]\n",
            "segment 1: `length` must be positive, got 0 m",
            ":4:",
        ),
        (
            "coupling_at_end.toml",
            "[[drive_shaft]]\nname = \"s\"\nsegments = [{ length = 2.0, ei = 1e5, mass_per_length = 3.0 }]\ncouplings = [{ at = 2.0, angular_stiffness = 0.0 }]\n",
            "strictly inside the shaft",
            ":4:",
        ),
        (
            "bore.toml",
            "[[drive_shaft]]\nname = \"s\"\nyoungs_modulus = 7e10\ndensity = 2700\nsegments = [{ length = 2.0, outer_diameter = 0.05, inner_diameter = 0.06 }]\n",
            "inner_diameter 0.06 m is not smaller than outer_diameter 0.05 m",
            ":5:",
        ),
        (
            "typo.toml",
            "[[drive_shaft]]\nname = \"s\"\nsegments = [{ length = 2.0, ei = 1e5, mass_per_length = 3.0 }]\nbearing = [{ at = 0.0 }]\n",
            "did you mean `bearings`?",
            ":4:",
        ),
        ("empty.toml", "name = \"nothing\"\n", "the file has no [[drive_shaft]] block", ":1:"),
    ];
    let out = std::env::temp_dir().join(format!("rotordrive-crit-out-{}.json", std::process::id()));
    for (name, text, message, line) in cases {
        let path = write(name, text);
        let err = rotordrive::input::load_drive_shafts(&path)
            .unwrap_err()
            .to_string();
        assert!(err.contains(message), "{name}: {err}");
        assert!(err.contains(&format!("{path}{line}")), "{name}: {err}");
        let (code, stdout, stderr) = rotordrive(&[
            "critical-speeds",
            &path,
            "--format",
            "json",
            "--output",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{name}");
        assert!(
            stdout.is_empty() && stderr.contains(message),
            "{name}: {stderr}"
        );
        assert!(!stderr.contains("panicked"));
        assert!(!out.exists(), "{name}: output written");
    }
}

#[test]
fn drive_shafts_inside_a_drive_train_model_are_validated_by_the_model_loader() {
    // The same block in a torsional model file: accepted when valid, reported when not.
    let base = "[reference]\nnode = \"a\"\nspeed = 100.0\n[[node]]\nname = \"a\"\ninertia = 1.0\n";
    let good = format!("{base}[[drive_shaft]]\nname = \"s\"\nsegments = [{{ length = 2.0, ei = 1e5, mass_per_length = 3.0 }}]\n");
    assert!(rotordrive::input::load_str("m.toml", &good).is_ok());
    assert_eq!(load_drive_shafts_str("m.toml", &good).unwrap().len(), 1);
    let bad = good.replace("ei = 1e5", "ei = -1e5");
    let err = rotordrive::input::load_str("m.toml", &bad)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`ei` must be positive") && err.contains("m.toml:9:"),
        "{err}"
    );
}

/// The number in `text` right after `before` (up to the next space).
fn number_after(text: &str, before: &str) -> f64 {
    let rest = &text[text.find(before).unwrap_or_else(|| panic!("{text}")) + before.len()..];
    rest.split_whitespace().next().unwrap().parse().unwrap()
}

/// A pinned-pinned span has its n-th root at beta L = n pi, so the speed with
/// 2,000 roots below it is the closed form at n = 2000. A limit far above it
/// (once a capacity-overflow panic, then minutes of work and memory) and a
/// count above 2,000 are refused at once with exit code 2, naming the fix.
#[test]
fn too_many_critical_speeds_are_refused_with_the_limit_to_give() {
    let path = write(
        "pp_many.toml",
        &format!(
            "[[drive_shaft]]\nname = \"pp\"\nsegments = [{{ length = {L}, ei = {EI}, mass_per_length = {M} }}]\nbearings = [{{ at = 0.0 }}, {{ at = {L} }}]\n"
        ),
    );
    let out = std::env::temp_dir().join(format!("rotordrive-crit-many-{}.csv", std::process::id()));
    let out = out.to_str().unwrap();
    let want_rpm = omega_of(2000.0 * PI, L) * 30.0 / PI;
    for limit in ["1e20", "1e300"] {
        let (code, stdout, err) =
            rotordrive(&["critical-speeds", &path, "--max-speed", limit, "-o", out]);
        assert_eq!(code, 2, "{limit}: {err}");
        assert!(stdout.is_empty() && !err.contains("panicked"), "{err}");
        assert!(
            err.contains("drive shaft `pp`") && err.contains("at most 2000"),
            "{err}"
        );
        // Printed to 5 significant digits: 1e-4 covers the rounding.
        let got = number_after(&err, "give --max-speed below ");
        assert!(
            ((got - want_rpm) / want_rpm).abs() < 1e-4,
            "{got} vs {want_rpm}"
        );
    }
    let (code, _, err) = rotordrive(&["critical-speeds", &path, "--count", "2001", "-o", out]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--count 2001") && err.contains("smaller --count"),
        "{err}"
    );
    assert!(!std::path::Path::new(out).exists());
}

/// Pinned-pinned, the FEM mesh has the two end slopes plus a deflection and a
/// slope at each of the `elements - 1` interior nodes: 2 * elements DOFs, so
/// 1,500 elements fill the 3,000 of the dense check and 1,501 are refused
/// (100,000 once aborted on an 8 TB allocation).
#[test]
fn a_fem_mesh_beyond_the_dense_solver_is_refused_with_the_element_count_to_give() {
    let path = write(
        "pp_mesh.toml",
        &format!(
            "[[drive_shaft]]\nname = \"pp\"\nsegments = [{{ length = {L}, ei = {EI}, mass_per_length = {M} }}]\nbearings = [{{ at = 0.0 }}, {{ at = {L} }}]\n"
        ),
    );
    for (elements, dofs) in [("1501", "3002"), ("100000", "200000")] {
        let (code, stdout, err) = rotordrive(&[
            "critical-speeds",
            &path,
            "--method",
            "fem",
            "--elements",
            elements,
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(stdout.is_empty(), "{stdout}");
        assert!(
            err.contains(&format!(
                "--elements {elements} gives {dofs} degrees of freedom"
            )) && err.contains("give --elements 1500 or fewer"),
            "{err}"
        );
    }
}

/// Bearings of 1e100 N/m (the largest magnitude the file takes) are rigid
/// supports: the TMM gives the pinned-pinned closed form, while the dense
/// FEM check loses every digit to the 1e100 diagonal (at 1e300 it once
/// printed 0 rpm, operating/critical = inf). It must refuse.
#[test]
fn a_fem_check_without_positive_eigenvalues_is_refused_not_printed_as_zero() {
    let path = write(
        "pp_stiff.toml",
        &format!(
            "[[drive_shaft]]\nname = \"pp\"\noperating_speed = \"3000 rpm\"\nsegments = [{{ length = {L}, ei = {EI}, mass_per_length = {M} }}]\nbearings = [{{ at = 0.0, stiffness = 1e100 }}, {{ at = {L}, stiffness = 1e100 }}]\n"
        ),
    );
    let s = rotordrive::input::load_drive_shafts(&path)
        .unwrap()
        .remove(0);
    // Rigid bearings: Blevins Table 8-1, beta L = n pi; 1e-9 as for the closed-form tests.
    let want: Vec<f64> = (1..=3).map(|n| omega_of(n as f64 * PI, L)).collect();
    assert_close(&omegas(&tmm(&s, 3)), &want, 1e-9, "tmm, 1e100 N/m bearings");
    let (code, stdout, err) = rotordrive(&["critical-speeds", &path, "--method", "fem"]);
    assert_eq!(code, 2, "{stdout}");
    assert!(
        err.contains("drive shaft `pp`")
            && err.contains("not a positive finite number")
            && err.contains("use --method tmm"),
        "{err}"
    );
}

/// The shipped xv15 interconnect shaft (models/tail_rotor_drive_shaft.toml) at
/// --max-speed 1e6 rpm was refused with "the dynamic stiffness is not finite near
/// 1.02e5 rad/s; check for extreme ratios", although the shaft is ordinary: the
/// root refinement bisected to within rounding of the 44th critical speed, where
/// a pivot of the count came out exactly zero at every trial. The 44 critical
/// speeds below 1e6 rpm must agree with the FEM, the second method.
#[test]
fn the_interconnect_shaft_is_solved_up_to_a_million_rpm() {
    let text = std::fs::read_to_string("models/tail_rotor_drive_shaft.toml").unwrap();
    let s = load_drive_shafts_str("models/tail_rotor_drive_shaft.toml", &text)
        .unwrap()
        .into_iter()
        .find(|s| s.name == "xv15 interconnect (seed 000 layout)")
        .unwrap();
    let limit = 1e6 * PI / 30.0;
    let exact = omegas(&critical_speeds(&s, Method::Tmm, Selection::MaxSpeed(limit)).unwrap());
    assert_eq!(exact.len(), 44, "{exact:?}");
    // Three spans of 1.5 m, beta L <= 46 per span at 1.02e5 rad/s. Modes 10-44
    // (omega >= 5.4e3 rad/s) against 300 elements per span: beta h <= 0.155, error
    // (beta h)^4 / 720 < 1e-6 (as above). The fine mesh spoils the lowest modes by
    // its conditioning (eps (omega_max / omega)^2: 5e-5 at mode 1, measured), so
    // modes 1-9 (beta L <= 10 per span) are checked against 64 elements per span.
    let fem = |elements_per_span| {
        omegas(
            &critical_speeds(&s, Method::Fem { elements_per_span }, Selection::Count(44)).unwrap(),
        )
    };
    assert_close(&fem(64)[..9], &exact[..9], 2e-6, "interconnect, modes 1-9");
    assert_close(
        &fem(300)[9..],
        &exact[9..],
        2e-6,
        "interconnect, modes 10-44",
    );
}
