//! Engines in the drive-train simulation (issue 7): a trimmed start that does not move,
//! the UH-60A engine-failure scenario end to end through the CLI, a governed load step,
//! the coupling error against the step, and bad input.

use std::path::{Path, PathBuf};

use rotordrive::engine::steady::operating_point_at_power;
use rotordrive::simulate::{self, SimResult};

mod common;
use common::rotordrive;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scenario on models/uh60a.toml written to a temporary file: `body` after the model line.
fn scenario_file(tag: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotordrive-engsim-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = root().join("models/uh60a.toml");
    let path = dir.join("scenario.toml");
    std::fs::write(
        &path,
        format!("model = {:?}\n{body}", model.to_string_lossy()),
    )
    .unwrap();
    path
}

fn run_file(path: &Path) -> SimResult {
    let (model, scenario) = simulate::load_scenario(path).unwrap_or_else(|e| panic!("{e}"));
    simulate::prepare(&model, &scenario)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"))
}

fn col<'a>(r: &'a SimResult, name: &str) -> &'a [f64] {
    r.column(name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", r.names))
}

fn all_finite(r: &SimResult) {
    for (n, c) in r.names.iter().zip(&r.columns) {
        assert!(c.iter().all(|x| x.is_finite()), "column {n} is not finite");
    }
}

/// CSV text -> (names, columns).
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.push(v.trim().parse::<f64>().unwrap());
        }
    }
    (names, cols)
}

const ROTOR_SPEED: f64 = 27.0;
/// 1 100 kW at 27 rad/s, as in models/scenarios/uh60a_engine_failure.toml.
const FAILURE_LOAD_TORQUE: f64 = 1.1e6 / ROTOR_SPEED;

#[test]
fn trimmed_start_does_not_move() {
    // Closed form: a drive train whose engines are trimmed to the rotor load and whose
    // shafts carry that torque statically is in equilibrium; every speed stays constant.
    let path = scenario_file(
        "steady",
        r#"
[simulation]
duration = 1.0
step = 1.0e-3
[[torque]]
node = "blades"
value = -40740.74074074074
[[freewheel]]
shaft = "engine 1 output shaft"
[[freewheel]]
shaft = "engine 2 output shaft"
[initial]
speed = 27.0
"#,
    );
    let r = run_file(&path);
    all_finite(&r);
    assert!(r.events.is_empty(), "no freewheel event: {:?}", r.events);
    // Tolerance: the steady match closes the power to 1e-10 and the engine rates to
    // ~1e-8 of their scales (tests/engine.rs); over 1 s that moves a speed by far less
    // than 1e-6 of itself.
    for name in [
        "hub.speed",
        "blades.speed",
        "engine_1.speed",
        "tail_rotor.speed",
    ] {
        let c = col(&r, name);
        let drift = c.iter().map(|w| (w / c[0] - 1.0).abs()).fold(0.0, f64::max);
        assert!(drift < 1e-6, "{name} moves by {drift:e}");
    }
    assert!((col(&r, "hub.speed")[0] - ROTOR_SPEED).abs() < 1e-12);
    for q in ["ng", "fuel_flow", "torque", "t45"] {
        let c = col(&r, &format!("engine_2.{q}"));
        let drift = c.iter().map(|x| (x / c[0] - 1.0).abs()).fold(0.0, f64::max);
        assert!(drift < 1e-6, "engine_2.{q} moves by {drift:e}");
    }
    // Each engine carries half the load: 550 kW (shares by design power, equal engines).
    let p = col(&r, "engine_1.power")[0];
    assert!((p / 550e3 - 1.0).abs() < 1e-9, "engine power {p}");
    // The freewheel shaft carries the engine torque from the start (pre-twisted).
    let q_shaft = col(&r, "engine 1 output shaft.torque")[0];
    let q_engine = col(&r, "engine_1.torque")[0];
    assert!(
        (q_shaft / q_engine - 1.0).abs() < 1e-9,
        "{q_shaft} vs {q_engine}"
    );
}

#[test]
fn engine_failure_scenario_end_to_end() {
    let scenario = root().join("models/scenarios/uh60a_engine_failure.toml");
    let out =
        std::env::temp_dir().join(format!("rotordrive-engsim-{}-fail.csv", std::process::id()));
    let (code, _, err) = rotordrive(&[
        "simulate",
        scenario.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // The failure and the located release are reported.
    assert!(
        err.contains("engine `engine_1` failed (fuel cut, flame-out) at t = 2 s"),
        "{err}"
    );
    // Freewheel 1 events in order: (time, engaged).
    let events: Vec<(f64, bool)> = err
        .lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("freewheel on shaft `engine 1 output shaft` ")?;
            let (what, t) = rest.split_once(" at t = ")?;
            Some((
                t.trim_end_matches(" s").parse::<f64>().unwrap(),
                what == "engaged",
            ))
        })
        .collect();
    let first = events
        .first()
        .unwrap_or_else(|| panic!("no event of freewheel 1: {err}"));
    assert!(
        !first.1 && first.0 > 2.0 && first.0 < 3.0,
        "first event {first:?}"
    );
    // It may re-engage while the rotor droops faster than the failed engine runs down;
    // the last event is a release, after which it stays open.
    let &(release, engaged) = events.last().unwrap();
    assert!(
        !engaged && release < 10.0,
        "last event {release} s engaged = {engaged}"
    );
    assert!(
        !err.contains("`engine 2 output shaft` released"),
        "the surviving engine stays engaged: {err}"
    );
    let (names, cols) = parse_csv(&std::fs::read_to_string(&out).unwrap());
    let c = |n: &str| {
        &cols[names
            .iter()
            .position(|x| x == n)
            .unwrap_or_else(|| panic!("{n}"))]
    };
    assert!(
        cols.iter().flatten().all(|x| x.is_finite()),
        "NaN in the CSV"
    );
    let time = c("time");
    // After the release the failed engine's shaft carries nothing (the clutch row is out).
    let shaft = c("engine 1 output shaft.torque");
    for (t, q) in time.iter().zip(shaft) {
        if *t > release + 1e-3 {
            assert_eq!(*q, 0.0, "shaft torque {q} at {t} s after the release");
        }
    }
    // Before the failure it carried half the load, referred to PT speed (ratio 81.06).
    let ratio = 20900.0 / 5750.0 * (5750.0 * std::f64::consts::PI / 30.0 / ROTOR_SPEED);
    let half = FAILURE_LOAD_TORQUE / 2.0 / ratio;
    assert!(
        (shaft[1000] / half - 1.0).abs() < 1e-6,
        "{} vs {half}",
        shaft[1000]
    );
    // Rotor speed droops after the failure and recovers (isochronous governor).
    let hub = c("hub.speed");
    let (i_min, w_min) =
        hub.iter()
            .enumerate()
            .fold((0, f64::MAX), |b, (i, &w)| if w < b.1 { (i, w) } else { b });
    assert!(
        time[i_min] > 2.0 && w_min < 0.99 * ROTOR_SPEED,
        "droop {w_min} at {}",
        time[i_min]
    );
    let end = hub.len() - 1;
    // Tolerance 0.1 %: the governor is isochronous (integral action), 18 s after the failure.
    assert!(
        (hub[end] / ROTOR_SPEED - 1.0).abs() < 1e-3,
        "final {}",
        hub[end]
    );
    // Power balance over the last 5 s: engine 2 delivers the rotor load plus the rate of
    // kinetic energy of the train (no dampers in the model). Means over the window, so
    // that the undamped torsional oscillations average out; the train referred to the
    // rotor speed and taken as rigid: blades + hub 9955.18, gearbox 0.557 x 22.30^2,
    // engine 2 0.152 x 81.06^2, tail rotor 18.8 x (124.62/27)^2 (models/uh60a*.toml).
    let j_eq = 9428.39
        + 526.79
        + 0.557 * 22.3014293310387_f64.powi(2)
        + 0.152 * ratio * ratio
        + 18.8 * (124.62_f64 / 27.0).powi(2);
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let i0 = time.iter().position(|&t| t >= 15.0 - 1e-9).unwrap();
    let p_engine = mean(&c("engine_2.power")[i0..]);
    let p_load = FAILURE_LOAD_TORQUE * mean(&hub[i0..]);
    let (w_a, w_b) = (mean(&hub[i0..i0 + 500]), mean(&hub[end - 499..]));
    let span = time[end - 250] - time[i0 + 250];
    let kinetic_rate = 0.5 * j_eq * (w_b * w_b - w_a * w_a) / span;
    let residual = (p_engine - p_load - kinetic_rate) / p_load;
    // Tolerance 1e-3: the elastic energy of the springs and the non-rigid part of the
    // kinetic energy are left out; both are bounded oscillations, small over 5 s.
    assert!(
        residual.abs() < 1e-3,
        "power balance {p_engine} vs {p_load} + {kinetic_rate}: {residual:e}"
    );
    let p_engine = c("engine_2.power")[end];
    // Engine 2 carries the whole load: twice its initial power.
    let p0 = c("engine_2.power")[0];
    assert!(
        (p_engine / (2.0 * p0) - 1.0).abs() < 2e-3,
        "{p_engine} vs 2 x {p0}"
    );
    // The failed engine's gas generator runs down.
    let ng1 = c("engine_1.ng");
    assert!(
        ng1[end] < 0.8 * ng1[0],
        "N_g of engine 1 {} -> {}",
        ng1[0],
        ng1[end]
    );
}

#[test]
fn governed_load_step_on_the_drive_train() {
    let r = run_file(&root().join("models/scenarios/uh60a_load_step.toml"));
    all_finite(&r);
    let hub = col(&r, "hub.speed");
    let end = hub.len() - 1;
    let min = hub.iter().copied().fold(f64::MAX, f64::min);
    assert!(
        min < ROTOR_SPEED * (1.0 - 1e-3),
        "the load step droops the rotor: {min}"
    );
    // Isochronous: back within 0.1 % at the end (9 s after the step).
    assert!(
        (hub[end] / ROTOR_SPEED - 1.0).abs() < 1e-3,
        "final {}",
        hub[end]
    );
    // Second method: the final fuel flow equals the steady fuel flow of the engine alone
    // delivering its share (80 % of 1 343 kW) at the final power-turbine speed.
    let model = rotordrive::input::load_file(root().join("models/uh60a.toml")).unwrap();
    let engines = rotordrive::engine::mounted(&model).unwrap();
    let engine = &engines[0].1;
    let np = col(&r, "engine_1.np")[end] / 100.0 * engine.design.power_turbine_speed;
    let p = col(&r, "engine_1.power")[end];
    let steady = operating_point_at_power(engine, p, np).unwrap();
    let wf = col(&r, "engine_1.fuel_flow")[end];
    // Tolerance 0.2 %: the engine still settles (N_g time constant 0.64 s, docs/engine.md).
    assert!(
        (wf / steady.state.fuel_flow - 1.0).abs() < 2e-3,
        "{wf} vs {}",
        steady.state.fuel_flow
    );
    assert!((p / (0.8 * 1.343e6) - 1.0).abs() < 2e-3, "final power {p}");
}

#[test]
fn coupling_error_shrinks_with_the_step() {
    // The same load step at steps 2, 1, 0.5 ms against 0.125 ms: the hub-speed error
    // at t = 2 s must fall at least like the first order of the sampled coupling.
    let hub_at = |step: f64| {
        let path = scenario_file(
            &format!("conv{}", (step * 1e6) as u64),
            &format!(
                r#"
[simulation]
duration = 2.0
step = {step:e}
substeps = 1
[[torque]]
node = "blades"
value = -49740.74074074074
[[torque]]
node = "blades"
value = -29844.44444444444
start = 1.0
[initial]
speed = 27.0
[output]
nodes = ["hub"]
"#
            ),
        );
        let r = run_file(&path);
        let t = col(&r, "time");
        let i = t.iter().position(|&x| (x - 1.5).abs() < 1e-9).unwrap();
        (
            col(&r, "hub.speed")[i],
            *col(&r, "hub.speed").last().unwrap(),
        )
    };
    let reference = hub_at(1.25e-4);
    let errors: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&h| {
            let (a, b) = hub_at(h);
            (a - reference.0).abs().max((b - reference.1).abs())
        })
        .collect();
    // Ratio at least 1.6 per halving (first order gives 2, less the reference's own error).
    assert!(
        errors[0] / errors[1] > 1.6 && errors[1] / errors[2] > 1.6,
        "{errors:?}"
    );
    // And small at the default 1 ms: below 1e-4 of the speed.
    assert!(errors[1] < 1e-4 * ROTOR_SPEED, "{errors:?}");
}

#[test]
fn flame_out_is_reported_as_an_event() {
    // A copy of the UH-60A model whose engines have a lean limit of 0.011 (the shipped
    // 0.006 is not reached by the deceleration schedule): a load drop 80 % -> 5 % sends
    // the fuel to the deceleration limit, below the lean limit, and the flame goes out.
    let dir = std::env::temp_dir().join(format!("rotordrive-engsim-{}-lean", std::process::id()));
    std::fs::create_dir_all(dir.join("uh60a")).unwrap();
    std::fs::create_dir_all(dir.join("engines")).unwrap();
    let m = root().join("models");
    std::fs::copy(m.join("uh60a.toml"), dir.join("uh60a.toml")).unwrap();
    std::fs::copy(
        m.join("uh60a/drivetrain.toml"),
        dir.join("uh60a/drivetrain.toml"),
    )
    .unwrap();
    for f in ["t700_compressor.csv", "t700_power_turbine.csv"] {
        std::fs::copy(m.join("engines").join(f), dir.join("engines").join(f)).unwrap();
    }
    let engine = std::fs::read_to_string(m.join("engines/t700.toml")).unwrap();
    assert!(engine.contains("lean_limit = 0.006"));
    std::fs::write(
        dir.join("engines/t700.toml"),
        engine.replace("lean_limit = 0.006", "lean_limit = 0.011"),
    )
    .unwrap();
    let s = dir.join("lean.toml");
    std::fs::write(
        &s,
        r#"model = "uh60a.toml"
[simulation]
duration = 3.0
step = 1.0e-3
[[torque]]
node = "blades"
table = [[0.0, -79585.18518518518], [0.5, -79585.18518518518], [0.6, -4974.074074074074]]
[[freewheel]]
shaft = "engine 1 output shaft"
[[freewheel]]
shaft = "engine 2 output shaft"
[initial]
speed = 27.0
"#,
    )
    .unwrap();
    let (code, _, err) = rotordrive(&[
        "simulate",
        s.to_str().unwrap(),
        "-o",
        dir.join("o.csv").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("engine `engine_1` flame_out: fuel-air ratio"),
        "{err}"
    );
    let (_, cols) = parse_csv(&std::fs::read_to_string(dir.join("o.csv")).unwrap());
    assert!(
        cols.iter().flatten().all(|x| x.is_finite()),
        "NaN in the CSV"
    );
}

#[test]
fn bad_engine_input_is_refused_with_exit_code_2() {
    let base = r#"
[simulation]
duration = 3.0
step = 1.0e-3
[[torque]]
node = "blades"
value = -40000.0
[initial]
speed = 27.0
"#;
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "unknown",
            "[[engine_event]]\nengine = \"engine 1\"\ntime = 1.0\naction = \"fail\"\n",
            &[
                "unknown engine `engine 1`",
                "did you mean `engine_1`",
                "scenario.toml:",
            ],
        ),
        (
            "late",
            "[[engine_event]]\nengine = \"engine_2\"\ntime = 5.0\naction = \"fail\"\n",
            &[
                "event time 5 s is not inside the run (duration 3 s)",
                "scenario.toml:",
            ],
        ),
        (
            "action",
            "[[engine_event]]\nengine = \"engine_2\"\ntime = 1.0\naction = \"fial\"\n",
            &["unknown engine action `fial`", "did you mean `fail`"],
        ),
        (
            "output",
            "[output]\nengines = [\"engine_3\"]\n",
            &["unknown engine `engine_3`"],
        ),
        (
            "overload",
            "[[torque]]\nnode = \"blades\"\nvalue = -200000.0\n",
            &["cannot be trimmed", "engine_1"],
        ),
    ];
    for (tag, extra, expect) in cases {
        let path = scenario_file(tag, &format!("{base}{extra}"));
        let (code, out, err) = rotordrive(&["simulate", path.to_str().unwrap()]);
        assert_eq!(code, 2, "{tag}: {err}");
        assert!(out.is_empty(), "{tag}: nothing written");
        for e in expect {
            assert!(err.contains(e), "{tag}: `{e}` not in\n{err}");
        }
    }
    // No load: the engines cannot be trimmed.
    let path = scenario_file(
        "noload",
        "[simulation]\nduration = 1.0\nstep = 1.0e-3\n[initial]\nspeed = 27.0\n",
    );
    let (code, _, err) = rotordrive(&["simulate", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("absorb no power") && err.contains("[[torque]]"),
        "{err}"
    );
}

/// models/uh60a.toml with engine 2's governed speed offset by `offset`, written with
/// absolute include paths to a temporary file; returns its path.
fn offset_model(tag: &str, offset: f64) -> PathBuf {
    let models = root().join("models");
    let text = std::fs::read_to_string(models.join("uh60a.toml"))
        .unwrap()
        .replace(
            "file = \"uh60a/drivetrain.toml\"",
            &format!("file = {:?}", models.join("uh60a/drivetrain.toml")),
        )
        .replace(
            "file = \"engines/t700.toml\"",
            &format!("file = {:?}", models.join("engines/t700.toml")),
        )
        .replace(
            "name = \"engine_2\"\nnode = \"engine_2\"",
            &format!("name = \"engine_2\"\nnode = \"engine_2\"\nspeed_reference_offset = {offset}"),
        );
    assert!(
        text.contains("speed_reference_offset"),
        "models/uh60a.toml changed its engine block"
    );
    let dir = std::env::temp_dir().join(format!("rotordrive-share-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("model.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn load_sharing_matches_torques_to_the_offset_over_the_gain() {
    use rotordrive::engine::{load_engine_file, Engine};
    // Engine 2's ECU holds 0.5 % more speed (a rigging offset, assumption of the test).
    // Two isochronous governors on one shaft cannot both hold their references: without
    // load sharing, engine 2 takes the load until its limiters hold it. With torque
    // matching, engine 1's reference rises by k (q_2 - q_1) (torques as fractions of design
    // torque), and at steady state both hold the same speed, so
    // k (q_2 - q_1) = b: q_2 - q_1 = b / k exactly, and the rotor runs at (1 + b) 100 %.
    let b = 0.005;
    let data = load_engine_file(root().join("models/engines/t700.toml")).unwrap();
    let k = data.governor.load_sharing_gain;
    assert!(
        b / k < data.governor.load_sharing_authority,
        "trim inside the authority"
    );
    let engine = Engine::new(data).unwrap();
    let q_design = engine.design.power / engine.design.power_turbine_speed;
    let model = offset_model("on", b);
    let run = |sharing: bool| {
        let path = model.with_file_name(format!("scenario_{sharing}.toml"));
        std::fs::write(
            &path,
            format!(
                "model = {:?}\n[simulation]\nduration = 30.0\nstep = 1.0e-3\nsubsteps = 1\n\
                 [[torque]]\nnode = \"blades\"\nvalue = -79585.18518518518\n\
                 [[freewheel]]\nshaft = \"engine 1 output shaft\"\n\
                 [[freewheel]]\nshaft = \"engine 2 output shaft\"\n\
                 [engines]\nload_sharing = {sharing}\n[initial]\nspeed = 27.0\n\
                 [output]\nnodes = [\"hub\"]\nengines = [\"engine_1\", \"engine_2\"]\n",
                model.to_string_lossy()
            ),
        )
        .unwrap();
        run_file(&path)
    };
    let last = |r: &SimResult, c: &str| *col(r, c).last().unwrap();
    let shared = run(true);
    all_finite(&shared);
    let dq = (last(&shared, "engine_2.torque") - last(&shared, "engine_1.torque")) / q_design;
    // After 30 s the split has settled (time constant about 1 s; it moved by 3e-6 of
    // design torque over the last 10 s): measured 0.0499999, 1.1e-6 from b / k.
    assert!(
        (dq - b / k).abs() < 1e-4 * (b / k),
        "q2 - q1 = {dq} vs b/k = {}",
        b / k
    );
    let hub = last(&shared, "hub.speed");
    // Measured 2.8e-6 below (1 + b) 27 rad/s: the governors' slow integral mode.
    assert!((hub / 27.0 - (1.0 + b)).abs() < 1e-5, "hub at {hub} rad/s");
    let unshared = run(false);
    let dq_off =
        (last(&unshared, "engine_2.torque") - last(&unshared, "engine_1.torque")) / q_design;
    // Without it engine 2 ends on its limiters carrying most of the load (measured 0.67).
    assert!(dq_off > 5.0 * dq, "without load sharing q2 - q1 = {dq_off}");
}

#[test]
fn an_offset_that_is_not_a_small_fraction_is_refused() {
    // 0.5 meant as 0.5 %: refused at the model file, with the line and the fix.
    let model = offset_model("bad", 0.5);
    let (code, out, err) = rotordrive(&["modes", model.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    for e in [
        "speed_reference_offset = 0.5 is not a small fraction",
        "model.toml:",
        "[[engine]]",
        "e.g. 0.005",
    ] {
        assert!(err.contains(e), "`{e}` not in\n{err}");
    }
}
