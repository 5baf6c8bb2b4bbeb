//! `rotordrive simulate` in exactly the issue's contract, and bad scenarios refused
//! before anything runs.

use std::path::Path;

mod common;
use common::rotordrive;

/// A folder with `two_inertia.toml` (shaft named `mast`) and the scenario `text`.
fn setup(tag: &str, text: &str) -> (String, String) {
    let dir = std::env::temp_dir().join(format!("rotordrive-sim-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("two_inertia.toml"),
        r#"
[reference]
node = "rotor"
speed = 27.0
[[node]]
name = "engine"
inertia = 1.0
[[node]]
name = "rotor"
inertia = 4.0
[[shaft]]
name = "mast"
between = ["engine", "rotor"]
stiffness = 2.0e4
"#,
    )
    .unwrap();
    let s = dir.join("scenario.toml");
    std::fs::write(&s, text).unwrap();
    (
        s.to_string_lossy().into_owned(),
        dir.join("out.csv").to_string_lossy().into_owned(),
    )
}

/// The issue's minimal form, as written there.
const CONTRACT: &str = r#"
model = "two_inertia.toml"          # relative to this file
[simulation]
duration = 2.0                      # s
step = 1.0e-3                       # s (fixed step, as in the seeds)
[[torque]]                          # external torque on a node, N m (positive drives the node forward)
node = "engine"
value = 100.0                       # constant from t = 0; also: a table of (t, value), harmonic terms with
                                    # order n per revolution of a named node, steps and pulses
[[speed]]                           # prescribed speed of a node (a motion constraint)
node = "rotor"
profile = "half-cosine"             # seed 003: hold, then (1 - cos) transition, then hold
from = 27.0                         # rad/s (unit strings accepted as in the model file)
to = 21.6
start = 1.0                         # s
duration = 3.0                      # s
[initial]
speed = 27.0                        # optional: every node spinning steadily, this speed at the reference
                                    # node and the others through the gear ratios; default: at rest
[output]
nodes = ["engine", "rotor"]         # writes <node>.angle [rad] and <node>.speed [rad/s]
shafts = ["mast"]                   # writes <shaft>.torque [N m], positive when the first node of the
                                    # shaft's `between` leads the second (twist = angle_first - angle_second)
"#;

#[test]
fn the_contract_scenario_writes_the_named_columns() {
    let (scenario, out) = setup("contract", CONTRACT);
    let (code, stdout, err) = rotordrive(&["simulate", &scenario, "--output", &out]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.is_empty());
    // Stderr is a pipe here: the run's summary, and no progress bar.
    assert!(err.contains(" steps ("), "{err}");
    assert!(!err.contains('\r') && !err.contains("elapsed"), "{err:?}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time,engine.angle,engine.speed,rotor.angle,rotor.speed,mast.torque")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    // The rotor follows the law exactly: 27 before 1 s, at 2 s a third into the
    // transition: 27 - 5.4 (1 - cos(pi/3)) / 2 = 25.65.
    assert_eq!(rows[500][4], 27.0);
    assert!((rows[2000][4] - 25.65).abs() < 1e-12);
    // The engine pushes 100 N m against the held rotor: the shaft torque is the step
    // response of the engine on the shaft, 100 (1 - cos(sqrt(k/J1) t)) at first
    // (22.5 Hz; compared for 0.1 s, where the period error is < 1e-5 x 14 rad).
    let w = (2.0e4_f64 / 1.0).sqrt();
    for r in &rows[..100] {
        assert!(
            (r[5] - 100.0 * (1.0 - (w * r[0]).cos())).abs() < 0.05,
            "{r:?}"
        );
    }
    // Stdout, same CSV.
    let (code, stdout, _) = rotordrive(&["simulate", &scenario]);
    assert_eq!(code, 0);
    assert_eq!(stdout, text);
    // A plot as well.
    let svg = out.replace(".csv", ".svg");
    let (code, _, err) = rotordrive(&["simulate", &scenario, "-o", &out, "--plot", &svg]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

fn refused(tag: &str, text: &str, expect: &[&str]) {
    let (scenario, out) = setup(tag, text);
    let (code, _, err) = rotordrive(&["simulate", &scenario, "--output", &out]);
    assert_eq!(code, 2, "{tag}: {err}");
    for e in expect {
        assert!(err.contains(e), "{tag}: expected `{e}` in\n{err}");
    }
    assert!(!Path::new(&out).exists(), "{tag}: a CSV was written");
}

#[test]
fn bad_scenarios_are_refused_before_anything_runs() {
    let base = |extra: &str, step: &str| {
        format!(
            "model = \"two_inertia.toml\"\n[simulation]\nduration = 1.0\nstep = {step}\n{extra}"
        )
    };
    refused(
        "unknown_node",
        &base("[[torque]]\nnode = \"engin\"\nvalue = 1.0\n", "1e-3"),
        &[
            "unknown node `engin`",
            "did you mean `engine`",
            "scenario.toml:6",
        ],
    );
    refused(
        "conflict",
        &base(
            "[[speed]]\nnode = \"rotor\"\nprofile = \"constant\"\nvalue = 1.0\n\
             [[speed]]\nnode = \"rotor\"\nprofile = \"constant\"\nvalue = 2.0\n",
            "1e-3",
        ),
        &["node `rotor` is prescribed twice", "conflict"],
    );
    refused(
        "zero_step",
        &base("", "0.0"),
        &["`step` must be positive", "scenario.toml:4"],
    );
    refused(
        "negative_step",
        &base("", "-1e-3"),
        &["`step` must be positive"],
    );
    // 25.2 Hz mode, period 0.0397 s: an output step of 0.05 s cannot resolve it.
    refused(
        "coarse_step",
        &base("", "0.05"),
        &[
            "cannot resolve the fastest retained mode",
            "25.16",
            "retain_below",
        ],
    );
    refused(
        "typo_key",
        &base("[[torque]]\nnode = \"engine\"\nvalu = 1.0\n", "1e-3"),
        &["unknown key `valu`", "did you mean `value`"],
    );
    refused(
        "no_model",
        "model = \"missing.toml\"\n[simulation]\nduration = 1.0\nstep = 1e-3\n",
        &["cannot read model file", "missing.toml"],
    );
    refused(
        "bad_profile",
        &base(
            "[[speed]]\nnode = \"rotor\"\nprofile = \"half-cosin\"\n",
            "1e-3",
        ),
        &["unknown profile", "did you mean `half-cosine`"],
    );
}

/// TOML reads `nan` and `inf` as floats; a torque or a profile value of either
/// once ran and stopped at the first step with "the state is no longer finite",
/// naming neither the line nor the value. They are refused at their line.
#[test]
fn non_finite_torques_and_profile_values_are_refused_at_their_line() {
    let base = |extra: &str| {
        format!("model = \"two_inertia.toml\"\n[simulation]\nduration = 1.0\nstep = 1e-3\n{extra}")
    };
    refused(
        "nan_torque",
        &base("[[torque]]\nnode = \"engine\"\nvalue = nan\n"),
        &[
            "[[torque]] on node `engine`: `value` must be a finite number, got NaN",
            "scenario.toml:7",
            "give a finite torque in N m",
        ],
    );
    refused(
        "inf_amplitude",
        &base("[[torque]]\nnode = \"engine\"\namplitude = -inf\nfrequency = 10.0\n"),
        &[
            "`amplitude` must be a finite number, got -inf",
            "scenario.toml:7",
        ],
    );
    refused(
        "inf_speed_profile",
        &base("[[speed]]\nnode = \"rotor\"\nprofile = \"constant\"\nvalue = inf\n"),
        &[
            "`value` must be a finite number, got inf",
            "scenario.toml:8",
        ],
    );
}
