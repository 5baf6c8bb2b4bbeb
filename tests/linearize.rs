//! `rotordrive linearize`: the state-space model against the modal analysis
//! of the same model (TMM and FEM), closed forms, and the CLI contract.

mod common;

use std::process::Command;

use common::{model, rel};
use rotordrive::analysis::{self, BladeMotion, Method, ModalParams, RotorSymmetry, Selection};
use rotordrive::assembly::linear::{linearize, LinearParams};
use rotordrive::control::drive_train::poles;
use rotordrive::control::Eigenvalue;
use rotordrive::model::Model;

fn load(path: &str) -> Model {
    rotordrive::input::load_file(format!("{}/{path}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn params(inputs: &[&str], speed: f64) -> LinearParams {
    LinearParams {
        speed,
        inputs: inputs.iter().map(|s| s.to_string()).collect(),
        ..LinearParams::default()
    }
}

/// Imaginary parts of the upper-half-plane poles, ascending.
fn upper_omegas(p: &[Eigenvalue], floor: f64) -> Vec<f64> {
    let mut w: Vec<f64> = p.iter().filter(|x| x.im > floor).map(|x| x.im).collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Coupled (drive-train and collective) elastic modes in rad/s, ascending.
fn coupled_omegas(m: &Model, method: Method, count: usize) -> Vec<f64> {
    let r = analysis::modes(
        m,
        method,
        &ModalParams {
            selection: Selection::Count(count),
            ..ModalParams::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    r.modes
        .iter()
        .filter(|x| !x.rigid)
        .filter(|x| x.kind.symmetry != Some(RotorSymmetry::Cyclic))
        .filter(|x| {
            !matches!(
                x.kind.blade_motion,
                Some(BladeMotion::Flap | BladeMotion::Torsion)
            )
        })
        .map(|x| 2.0 * std::f64::consts::PI * x.frequency_hz)
        .collect()
}

#[test]
fn undamped_geared_model_has_the_tmm_frequencies_and_a_rigid_pair() {
    // uh60a.toml: lumped, four ideal gears, two engines, rigid-blade rotor.
    let m = load("models/uh60a.toml");
    let lin = linearize(&m, &params(&["main_gearbox"], 1.0)).unwrap();
    let n = lin.dofs();
    let p = poles(&lin.a).unwrap();
    let tmm = coupled_omegas(&m, Method::Tmm, n - 1);
    let w = upper_omegas(&p, 1e-3);
    assert_eq!(w.len(), tmm.len(), "{w:?} vs {tmm:?}");
    for (a, b) in w.iter().zip(&tmm) {
        // 1e-8: the TMM roots are refined to ~1e-12; the general eigen
        // solver's error on these well-separated simple poles is ~1e-13 |A|/w.
        assert!(rel(*a, *b) < 1e-8, "{a} vs TMM {b}");
    }
    // Undamped: every pole on the imaginary axis.
    let scale = w.last().unwrap();
    assert!(p.iter().all(|x| x.re.abs() < 1e-9 * scale), "{p:?}");
    // The rigid pair exactly: A [r; 0] = 0 and A [0; r] = [r; 0], with the
    // rigid motion q = s / c (every node turning at its own speed ratio).
    let mut r = vec![0.0; n];
    for (i, map) in lin.node_map.iter().enumerate() {
        if let [(q, c)] = map[..] {
            r[q] = m.speed_ratio[i] / c;
        }
    }
    let apply = |x: &[f64]| -> Vec<f64> {
        lin.a
            .iter()
            .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
            .collect()
    };
    let zeros = vec![0.0; n];
    let x_angle: Vec<f64> = r.iter().chain(&zeros).copied().collect();
    let x_speed: Vec<f64> = zeros.iter().chain(&r).copied().collect();
    let a_scale = lin.a.iter().flatten().fold(0.0_f64, |s, x| s.max(x.abs()));
    // 1e-12 |A|: sums of a few products of order |A| cancelling exactly.
    assert!(apply(&x_angle).iter().all(|v| v.abs() < 1e-12 * a_scale));
    let y = apply(&x_speed);
    for (yi, xi) in y.iter().zip(&x_angle) {
        assert!((yi - xi).abs() < 1e-12 * a_scale.max(1.0));
    }
    // Exactly two poles near the origin (the Jordan pair: an eigen solver
    // resolves it only to sqrt(eps |A|), hence 1e-3 of the lowest mode).
    let near_zero = p.iter().filter(|x| x.re.hypot(x.im) < 1e-3 * w[0]).count();
    assert_eq!(near_zero, 2);
}

#[test]
fn elastic_blades_follow_the_tmm_with_speed() {
    // uh60a_elastic.toml with 10 cubic elements per blade (the default)
    // against the exact TMM of the model spun at the same speed: the speed
    // scales the blades' centrifugal stiffening. Tolerances are the blade
    // mesh's h^4 error, not solver rounding: RD_L1 within 1e-4 (measured
    // 1.2e-5 at 70 %), the next coupled modes within 2e-3. (The 1e-8 check
    // on A is the lumped test above; with the FEM's own 80-element blade A
    // has ~1500 states and |A| ~ 1e12, and faer's general eigen solver loses
    // up to 4e-4 on RD_L1 where numpy's LAPACK agrees with the FEM.)
    let m = load("models/uh60a_elastic.toml");
    let mut last = 0.0;
    for speed in [0.7, 1.0, 1.1] {
        let lin = linearize(&m, &params(&["main_gearbox"], speed)).unwrap();
        let mut spun = m.clone();
        spun.reference.speed *= speed;
        // Floor 1 rad/s: below the lowest elastic mode (11 rad/s), above the
        // rigid Jordan pair's rounding (sqrt(eps |A|)).
        let w = upper_omegas(&poles(&lin.a).unwrap(), 1.0);
        let tmm = coupled_omegas(&spun, Method::Tmm, 40);
        assert!(
            rel(w[0], tmm[0]) < 1e-4,
            "speed {speed}: {} vs TMM {}",
            w[0],
            tmm[0]
        );
        for (i, (a, b)) in w.iter().zip(&tmm).enumerate().take(3).skip(1) {
            assert!(
                rel(*a, *b) < 2e-3,
                "speed {speed}, mode {i}: {a} vs TMM {b}"
            );
        }
        assert!(w[0] > last, "RD_L1 must stiffen with speed");
        last = w[0];
    }
}

#[test]
fn damped_two_inertia_poles_match_the_closed_form() {
    // J1 s^2 + c s + k and J2 coupled: det = s^2 [J1 J2 s^2 + c (J1 + J2) s + k (J1 + J2)].
    let (j1, j2, k, c): (f64, f64, f64, f64) = (1.0, 4.0, 2.0e4, 15.0);
    let m = model(&format!(
        r#"
        [reference]
        node = "rotor"
        speed = 100.0
        [[node]]
        name = "engine"
        inertia = {j1}
        [[node]]
        name = "rotor"
        inertia = {j2}
        [[shaft]]
        name = "drive"
        between = ["engine", "rotor"]
        stiffness = {k}
        damping = {c}
        "#
    ));
    let lin = linearize(
        &m,
        &LinearParams {
            outputs: vec!["drive".into()],
            disturbances: vec!["rotor".into()],
            ..params(&["engine"], 1.0)
        },
    )
    .unwrap();
    let p = poles(&lin.a).unwrap();
    let (aa, bb, cc) = (j1 * j2, c * (j1 + j2), k * (j1 + j2));
    let re = -bb / (2.0 * aa);
    let im = (4.0 * aa * cc - bb * bb).sqrt() / (2.0 * aa);
    let upper = p.iter().find(|x| x.im > 1.0).unwrap();
    // 1e-10: a 4x4 eigenproblem with well-separated simple poles.
    assert!(
        rel(upper.re, re) < 1e-10 && rel(upper.im, im) < 1e-10,
        "{upper:?} vs {re} {im}"
    );
    // Output: T = k (th_e - th_r) + c (w_e - w_r).
    assert_eq!(lin.c, vec![vec![k, -k, c, -c]]);
    // A unit torque on the engine accelerates only the engine at first: 1/J1.
    assert_eq!(lin.b, vec![vec![0.0], vec![0.0], vec![1.0 / j1], vec![0.0]]);
    assert_eq!(lin.e, vec![vec![0.0], vec![0.0], vec![0.0], vec![1.0 / j2]]);
    assert_eq!(
        lin.states,
        ["engine.angle", "rotor.angle", "engine.speed", "rotor.speed"]
    );
}

#[test]
fn torque_on_a_geared_node_does_the_power_of_its_own_speed() {
    // Sum_i J_i s_i theta_i'' = s_e T for any torque T on node e (rigid
    // motion r = s: r^T K = r^T D = 0), a power balance independent of the
    // null-space map the model was built with.
    let m = load("models/uh60a.toml");
    for node in ["engine_1", "main_gearbox", "tail_rotor", "hub"] {
        let lin = linearize(&m, &params(&[node], 1.0)).unwrap();
        let n = lin.dofs();
        let mut sum = 0.0;
        for (i, map) in lin.node_map.iter().enumerate() {
            for &(q, c) in map {
                sum += m.nodes[i].inertia * m.speed_ratio[i] * c * lin.b[n + q][0];
            }
        }
        let e = m.node_id(node).unwrap();
        // 1e-12: sums of a few terms of order one.
        assert!(
            rel(sum, m.speed_ratio[e]) < 1e-12,
            "{node}: {sum} vs {}",
            m.speed_ratio[e]
        );
    }
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rotordrive"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn cli_writes_json_and_csv_with_named_states() {
    let out = cli(&[
        "linearize",
        "models/two_inertia.toml",
        "--input",
        "engine",
        "--disturbance",
        "rotor",
        "--output-shaft",
        "drive shaft",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["states"][3], "rotor.speed");
    assert_eq!(v["inputs"][0], "engine.torque");
    assert_eq!(v["outputs"][0], "drive shaft.torque");
    // k/J2 = 2e4/4 in row rotor.speed, column engine.angle.
    assert_eq!(v["a"][3][0].as_f64().unwrap(), 5000.0);
    assert_eq!(v["e"][3][0].as_f64().unwrap(), 0.25);
    let out = cli(&[
        "linearize",
        "models/two_inertia.toml",
        "--input",
        "engine",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("a,engine.angle,rotor.angle,engine.speed,rotor.speed\n"),
        "{text}"
    );
    assert!(text.contains("\nb,engine.torque\n"));
}

#[test]
fn cli_refuses_bad_requests_with_exit_2_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("rd_linearize_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("out.json");
    let t = target.to_str().unwrap();
    for (args, expect) in [
        (
            vec!["--input", "engin"],
            "input node `engin` is not in the model; did you mean `engine`?",
        ),
        (
            vec!["--input", "engine", "--speed=-1"],
            "speed ratio -1 is not a positive finite number",
        ),
        (
            vec!["--input", "engine", "--speed", "nan"],
            "speed ratio NaN",
        ),
        (
            vec!["--input", "engine", "--output-shaft", "shaft"],
            "output shaft `shaft` is not in the model; did you mean `drive shaft`?",
        ),
        (
            vec!["--input", "engine", "--disturbance", "x"],
            "disturbance node `x` is not in the model",
        ),
    ] {
        let mut all = vec!["linearize", "models/two_inertia.toml", "-o", t];
        all.extend(args);
        let out = cli(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains(expect) && err.contains("two_inertia.toml"),
            "{err}"
        );
        assert!(!target.exists());
    }
    // A massless node that no gear ties to a mass: M is singular.
    let bad = dir.join("massless.toml");
    std::fs::write(
        &bad,
        "[reference]\nnode = \"a\"\nspeed = 1.0\n[[node]]\nname = \"a\"\ninertia = 1.0\n[[node]]\nname = \"b\"\ninertia = 0.0\n[[shaft]]\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n",
    )
    .unwrap();
    let out = cli(&["linearize", bad.to_str().unwrap(), "--input", "a", "-o", t]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("node `b` (defined at") && err.contains("give one of them an inertia > 0"),
        "{err}"
    );
    assert!(!target.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--input engine,engine` was accepted: two equal columns of B that no design
/// can tell apart. A node named twice among the inputs or the disturbances is
/// refused with its positions in the list; distinct nodes still give one column
/// of B each.
#[test]
fn a_node_named_twice_is_refused_with_its_positions() {
    for (command, args, expect) in [
        (
            "linearize",
            vec!["--input", "engine,rotor,engine"],
            "input node `engine` is given twice (positions 1 and 3 of the list)",
        ),
        (
            "linearize",
            vec!["--input", "engine", "--disturbance", "rotor,rotor"],
            "disturbance node `rotor` is given twice (positions 1 and 2 of the list)",
        ),
        (
            "control-design",
            vec!["--input", "engine,engine"],
            "input node `engine` is given twice (positions 1 and 2 of the list)",
        ),
    ] {
        let mut all = vec![command, "models/two_inertia.toml"];
        all.extend(args);
        let out = cli(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert!(out.stdout.is_empty(), "{all:?}");
        assert!(
            err.contains(expect) && err.contains("name each node once"),
            "{all:?}: {err}"
        );
    }
    let out = cli(&[
        "linearize",
        "models/two_inertia.toml",
        "--input",
        "engine,rotor",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["inputs"].as_array().unwrap().len(), 2, "{v}");
    // x = [q; q'], B = [0; M^-1 F]: 1 / J with J = 1 (engine) and 4 kg m^2 (rotor).
    let b: Vec<Vec<f64>> = serde_json::from_value(v["b"].clone()).unwrap();
    assert_eq!(
        b,
        vec![
            vec![0.0, 0.0],
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![0.0, 0.25]
        ]
    );
}
