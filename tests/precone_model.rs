//! Precone in the model file: `rotordrive modes` by the FEM on preconed
//! rotors against an independent FEM of the whole rotor, against the
//! library's preconed rotor on every hub support, and in the limit of no
//! precone against the TMM; the analyses that do not take precone refuse
//! it (docs/rotor.md, "Precone").

mod common;

use common::rotor::RotorOnDriveTrain;
use common::{model, rel, rotordrive, solve};
use rotordrive::analysis::{BladeMotion, Method, ModalResult, RotorSymmetry, Selection};
use rotordrive::elements::rotating_beam::coupled::{
    precone_collective_frequencies, precone_held_frequencies, HubSupport,
};
use rotordrive::model::Model;
use serde_json::Value;
use std::f64::consts::TAU;

/// Blade elements of the model-file FEM (`assembly::constrained::BLADE_ELEMENTS`).
const BLADE_ELEMENTS: usize = 80;

/// The Bo105 blades of `models/bo105_elastic.toml` on the condensed drive
/// train of `tests/reference/precone_refs.py` (its `BO105_DRIVE_TRAIN`).
fn bo105() -> RotorOnDriveTrain {
    RotorOnDriveTrain {
        speed: 44.4,
        hub: 8.7,
        k_dt: 4.57385022e5,
        j_dt: 201.345040,
        blades: 4,
        span: [0.2, 4.91],
        mass: [5.5634; 2],
        ei_lag: [96555.0; 2],
        ei_flap: [33205.0; 2],
    }
}

/// `models/bo105_precone_condensed.toml`: the [`bo105`] rotor at 2.5 deg.
fn shipped_condensed() -> Model {
    rotordrive::input::load_file("models/bo105_precone_condensed.toml").unwrap()
}

fn reference() -> Value {
    let text = std::fs::read_to_string("tests/reference/precone/precone_bo105.json").unwrap();
    serde_json::from_str(&text).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Elastic modes below `hz` by the FEM.
fn fem_modes(model: &Model, hz: f64) -> ModalResult {
    solve(model, Method::Fem, Selection::MaxFrequency(hz))
}

/// Angular frequencies (rad/s) of the elastic modes with the given symmetry.
fn omegas(result: &ModalResult, cyclic: bool) -> Vec<f64> {
    result
        .modes
        .iter()
        .filter(|m| !m.rigid && (m.kind.symmetry == Some(RotorSymmetry::Cyclic)) == cyclic)
        .map(|m| TAU * m.frequency_hz)
        .collect()
}

/// The preconed Bo105 (2.5 deg) from its shipped model file against
/// `tests/reference/precone_refs.py`: the reference's own FEM of the whole
/// rotor written from the energies (all four blades, the hub and J_DT, one
/// general eigen-solve of the first-order form, Richardson over 16, 32 and
/// 64 elements, its own error 2e-8). The first 12 elastic modes, collective
/// once and cyclic three times, within 1e-7 (80 elements are within 1e-9
/// of converged; the reference's error sets the bound; measured below
/// 2e-8); precone moves them by 1e-3 and more.
#[test]
fn preconed_bo105_model_meets_the_independent_reference() {
    let model = shipped_condensed();
    let result = fem_modes(&model, 22.5);
    let want = numbers(&reference()["omega"]);
    let got: Vec<f64> = result
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| TAU * m.frequency_hz)
        .collect();
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(&want) {
        assert!(rel(*g, *w) < 1e-7, "{g} rad/s against {w}");
    }
    // Each held-hub mode three times (N - 1 cyclic patterns), below 22.5
    // Hz: L1, F1, F2.
    assert_eq!(omegas(&result, true).len(), 9);
    assert_eq!(omegas(&result, false).len(), 3);
}

/// What each collective mode is, against the reference's lag share of the
/// blades' kinetic energy (its complex eigenvectors on 32 elements): lag
/// where the share is at least a half. The 3.106/rev mode is 55 % lag: the
/// precone mixes the collective F2 with RD_L2 (docs/rotor.md). Frequencies
/// within 1e-6 (the reference's 32 elements are within 1e-7 of converged).
#[test]
fn preconed_bo105_modes_are_named_by_their_kinetic_energy() {
    let model = shipped_condensed();
    let result = fem_modes(&model, 23.0);
    let collective: Vec<_> = result
        .modes
        .iter()
        .filter(|m| !m.rigid && m.kind.symmetry == Some(RotorSymmetry::Collective))
        .collect();
    let shares = reference()["collective_lag_share"].clone();
    let shares = shares.as_array().unwrap();
    assert_eq!(collective.len(), shares.len());
    let labels: Vec<&str> = collective.iter().map(|m| m.kind.label.as_str()).collect();
    assert_eq!(labels, ["RD_L1", "F1", "RD_L2", "RD_L3"]);
    for (mode, share) in collective.iter().zip(shares) {
        let [omega, lag] = [0, 1].map(|i| share[i].as_f64().unwrap());
        assert!(rel(TAU * mode.frequency_hz, omega) < 1e-6, "{mode:?}");
        let want = if lag >= 0.5 {
            BladeMotion::Lag
        } else {
            BladeMotion::Flap
        };
        assert_eq!(mode.kind.blade_motion, Some(want), "share {lag}");
    }
}

/// The Bo105 blades at 4 deg precone on the hub (8.7 kg m^2) with `support`
/// (model text of the nodes and shafts besides the hub).
fn bo105_on(support: &str) -> String {
    format!(
        r#"
        [reference]
        node = "hub"
        speed = 44.4
        [[node]]
        name = "hub"
        inertia = 8.7
        {support}
        [[rotor]]
        name = "rotor"
        hub = "hub"
        blades = 4
        root = 0.2
        tip = 4.91
        precone = "4 deg"
        sections = [
          {{ r = 0.2, mass = 5.5634, ei_lag = 96555.0, ei_flap = 33205.0 }},
          {{ r = 4.91, mass = 5.5634, ei_lag = 96555.0, ei_flap = 33205.0 }},
        ]
        "#
    )
}

/// The model file's preconed rotor is the library's on each hub support:
/// free (the hub alone), grounded (a spring to a fixed node) and the
/// condensed drive train. Same elements, two reductions (the model's
/// rigid-body motion eliminated on a pivot coordinate, against the
/// library's twist-and-spin coordinates) and the model's frequencies read
/// back from the mode shapes: rounding, 1e-9. The held-hub (cyclic)
/// frequencies come from two formulations of the same 80-element blade:
/// the model's Sturm count on K - w^2 M + w S and the library's Hermitian
/// first-order form. Both are limited by the rounding of the blade's
/// stiffness (its spread (w_max / w_1)^2 is 7e8): they differ by 1e-11 on
/// 20 elements, 1e-10 on 40 and 1.3e-9 on 80 (first mode; a Rayleigh
/// quotient of the mode shape lies between them), so 5e-9.
#[test]
fn preconed_model_is_the_library_rotor_on_every_support() {
    let (k, j) = (4.57385022e5, 201.345040);
    let spring_to = |node: &str, extra: &str| {
        format!(
            "[[node]]\nname = \"{node}\"\ninertia = {j}\n{extra}\n\
             [[shaft]]\nname = \"k\"\nbetween = [\"hub\", \"{node}\"]\nstiffness = {k}\n"
        )
    };
    let cases = [
        (
            spring_to("drive train", ""),
            HubSupport::Condensed {
                stiffness: k,
                inertia: j,
            },
        ),
        (
            spring_to("ground", "fixed = true"),
            HubSupport::Grounded { stiffness: k },
        ),
        (String::new(), HubSupport::Free),
    ];
    for (support_text, support) in cases {
        let model = model(&bo105_on(&support_text));
        let r = &model.rotors[0];
        let blade = r.beams.coupled.as_ref().expect("the coned blade");
        let result = fem_modes(&model, 30.0);
        let collective = omegas(&result, false);
        let library = precone_collective_frequencies(
            blade,
            r.blades,
            model.nodes[r.hub].inertia,
            support,
            model.reference.speed,
            BLADE_ELEMENTS,
            collective.len(),
        )
        .unwrap();
        assert!(collective.len() >= 3, "{support:?}: {collective:?}");
        assert_eq!(collective.len(), library.len(), "{support:?}");
        for (a, b) in collective.iter().zip(&library) {
            assert!(rel(*a, *b) < 1e-9, "{support:?}: {a} against {b}");
        }
        let cyclic = omegas(&result, true);
        let held = precone_held_frequencies(
            blade,
            model.reference.speed,
            BLADE_ELEMENTS,
            cyclic.len() / 3,
        )
        .unwrap();
        assert_eq!(cyclic.len(), 3 * held.len(), "{support:?}");
        for (k, a) in cyclic.iter().enumerate() {
            let b = held[k / 3];
            assert!(rel(*a, b) < 5e-9, "{support:?}: cyclic {a} against {b}");
        }
    }
}

/// A vanishing precone (1e-4 deg: its effect is of order beta^2, 1e-12) is
/// the rotor without precone, solved by the TMM: the same modes with the
/// same names, frequencies within 1e-6 (80 cubic elements against exact
/// transfer matrices: of order 1e-8 on these modes).
#[test]
fn vanishing_precone_is_the_unconed_rotor() {
    let rotor = bo105();
    let plain = solve(
        &model(&rotor.toml()),
        Method::Tmm,
        Selection::MaxFrequency(30.0),
    );
    let coned = fem_modes(&model(&rotor.toml_with_precone(1e-4)), 30.0);
    // Collective and cyclic flap coincide without precone: compare by name.
    let key = |r: &ModalResult| {
        let mut k: Vec<_> = r
            .modes
            .iter()
            .map(|m| {
                let named = format!(
                    "{} {:?} {:?}",
                    m.kind.label, m.kind.symmetry, m.kind.blade_motion
                );
                (named, m.frequency_hz)
            })
            .collect();
        k.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        k
    };
    let (plain, coned) = (key(&plain), key(&coned));
    assert_eq!(plain.len(), coned.len());
    for (a, b) in plain.iter().zip(&coned) {
        assert_eq!(a.0, b.0);
        assert!(rel(b.1, a.1) < 1e-6 || a.1 == 0.0, "{a:?} / {b:?}");
    }
}

/// The command line: a preconed model is solved by the FEM by default and
/// linearized with its Coriolis terms; the analyses without them refuse it
/// with the rotor's file and line (the control design: by its reason) and
/// exit code 2, as do precone angles out of range and precone together with
/// a pitch that couples lag and flap.
#[test]
fn the_command_line_takes_precone_where_it_is_solved() {
    let dir = std::env::temp_dir().join(format!("rotordrive-precone-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_string_lossy().into_owned()
    };
    let text = bo105().toml_with_precone(2.5);
    let file = write("bo105.toml", &text);
    let (code, out, err) = rotordrive(&["modes", &file, "--max-frequency", "10"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("by FEM") && out.contains("RD_L1"), "{out}");
    let (code, _, err) = rotordrive(&["modes", &file, "--max-frequency", "10", "--method", "tmm"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bo105.toml:") && err.contains("has precone") && err.contains("--method fem"),
        "{err}"
    );
    let (code, out, err) = rotordrive(&["linearize", &file, "--input", "drive train"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"a\""), "{out}");
    let (code, _, err) = rotordrive(&["control-design", &file, "--input", "drive train"]);
    assert_eq!(code, 2);
    assert!(err.contains("Coriolis terms"), "{err}");
    let scenario = write(
        "step.toml",
        "model = \"bo105.toml\"\n[simulation]\nduration = 0.1\nstep = 1.0e-3\n\
         [[torque]]\nnode = \"drive train\"\nvalue = 100.0\n[output]\nnodes = [\"hub\"]\n",
    );
    let (code, _, err) = rotordrive(&["simulate", &scenario]);
    assert_eq!(code, 2);
    assert!(
        err.contains("has precone") && err.contains("simulation"),
        "{err}"
    );
    let steep = write("steep.toml", &text.replace("2.5 deg", "95 deg"));
    let (code, _, err) = rotordrive(&["modes", &steep, "--max-frequency", "10"]);
    assert_eq!(code, 2);
    assert!(err.contains("precone 95"), "{err}");
    let pitched = write(
        "pitched.toml",
        &text.replace("precone =", "pitch = \"8 deg\"\nprecone ="),
    );
    let (code, _, err) = rotordrive(&["modes", &pitched, "--max-frequency", "10"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("pitched.toml:") && err.contains("precone together with pitch"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `hz` sorted, frequencies within 1e-9 of each other once (a cyclic
/// mode's copies, and without precone a collective flap mode and its
/// cyclic copies, are one; precone splits them by 1e-11 at 1e-4 deg, by
/// 3e-4 at 2.5 deg).
fn distinct(mut hz: Vec<f64>) -> Vec<f64> {
    hz.sort_by(f64::total_cmp);
    hz.dedup_by(|a, b| rel(*a, *b) < 1e-9);
    hz
}

/// The distinct elastic frequencies (Hz) of `result`, ascending.
fn distinct_hz(result: &ModalResult) -> Vec<f64> {
    distinct(
        result
            .modes
            .iter()
            .filter(|m| !m.rigid)
            .map(|m| m.frequency_hz)
            .collect(),
    )
}

/// Step `j` of tracked lines: their distinct frequencies there (Hz),
/// ascending (without precone, collective and cyclic flap are two lines at
/// one frequency).
fn at_step(lines: &[rotordrive::analysis::tracking::Line], j: usize) -> Vec<f64> {
    distinct(lines.iter().filter_map(|l| l.frequency_hz[j]).collect())
}

/// `sweep` over the precone of the shipped `bo105_precone.toml` (its full
/// drive train): at 0 it is `bo105_elastic.toml` by the TMM (1e-6, as in
/// [`vanishing_precone_is_the_unconed_rotor`]); at every value the tracked
/// lines carry exactly the modes `modes` gives for the model with that
/// precone (nothing lost or doubled by the tracking). Values beyond +-90
/// deg are refused.
#[test]
fn precone_sweeps_on_the_shipped_model() {
    use rotordrive::analysis::sweep::{apply, parse_target, sweep};
    let coned = rotordrive::input::load_file("models/bo105_precone.toml").unwrap();
    let plain = rotordrive::input::load_file("models/bo105_elastic.toml").unwrap();
    let path = "rotor.main rotor.precone";
    let values = [0.0, 2.5_f64.to_radians(), 5.0_f64.to_radians()];
    let limit = Selection::MaxFrequency(25.0);
    let swept = sweep(&coned, Method::Fem, path, &values, limit).unwrap();
    let tmm = distinct_hz(&solve(&plain, Method::Tmm, limit));
    let first = at_step(&swept.lines, 0);
    assert_eq!(first.len(), tmm.len());
    for (a, b) in first.iter().zip(&tmm) {
        assert!(rel(*a, *b) < 1e-6, "{a} against {b}");
    }
    let target = parse_target(&coned, path).unwrap();
    for (j, &beta) in values.iter().enumerate().skip(1) {
        let here = apply(&coned, &target, beta, path).unwrap();
        assert_eq!(here.rotors[0].precone, beta);
        let here = distinct_hz(&fem_modes(&here, 25.0));
        assert_eq!(at_step(&swept.lines, j), here, "precone {beta}");
    }
    let err = sweep(&coned, Method::Fem, path, &[1.6], limit).unwrap_err();
    assert!(err.to_string().contains("within +-pi/2"), "{err}");
}

/// `campbell` on the preconed model solves every speed in full (its reduced
/// fan-plot models have no Coriolis terms) and says so; at each speed the
/// lines carry exactly the modes of `modes` at that speed.
#[test]
fn preconed_fan_plot_is_solved_per_speed() {
    use rotordrive::analysis::campbell::{campbell, FanSolver};
    let mut model = shipped_condensed();
    let speeds = [0.9, 1.0];
    let limit = Selection::MaxFrequency(25.0);
    let fan = campbell(&model, Method::Fem, &speeds, limit, &[1, 2, 3]).unwrap();
    match &fan.solver {
        FanSolver::PerSpeed(why) => assert!(why.contains("precone"), "{why}"),
        other => panic!("{other:?}"),
    }
    let speed = model.reference.speed;
    for (j, x) in speeds.iter().enumerate() {
        model.reference.speed = speed * x;
        assert_eq!(
            at_step(&fan.lines, j),
            distinct_hz(&fem_modes(&model, 25.0))
        );
    }
}

/// The free planetary of tests/planetary.rs with the Bo105 blades on its
/// carrier side (node `b`), the rotor keys `extra` added.
fn on_free_planetary(extra: &str) -> String {
    format!(
        r#"{}
[[rotor]]
name = "rotor"
hub = "b"
blades = 4
root = 0.2
tip = 4.91
{extra}
sections = [
  {{ r = 0.2, mass = 5.5634, ei_lag = 96555.0, ei_flap = 33205.0 }},
  {{ r = 4.91, mass = 5.5634, ei_lag = 96555.0, ei_flap = 33205.0 }},
]
"#,
        common::planetary::FREE_PLANETARY
    )
}

/// Two rigid-body motions (the free planetary of tests/planetary.rs, its
/// carrier side carrying the Bo105 blades): the Routh elimination on two
/// pivot coordinates. At 1e-4 deg precone it is the symmetric FEM of the
/// unconed model (the standard path, both rigid motions deflated by the
/// dense solver), within 1e-6 (the precone's effect is of order 1e-12; the
/// rest is the two solvers' rounding on a spread of 1e9 in omega^2).
#[test]
fn precone_with_two_rigid_motions_is_the_symmetric_fem_in_the_limit() {
    let plain = on_free_planetary("");
    let coned = on_free_planetary("precone = \"1e-4 deg\"");
    let a = fem_modes(&model(&plain), 60.0);
    let b = fem_modes(&model(&coned), 60.0);
    assert_eq!(b.modes.iter().filter(|m| m.rigid).count(), 2);
    let (a, b) = (distinct_hz(&a), distinct_hz(&b));
    assert_eq!(a.len(), b.len(), "{a:?} / {b:?}");
    assert!(a.len() >= 8);
    for (x, y) in a.iter().zip(&b) {
        assert!(rel(*y, *x) < 1e-6, "{y} against {x}");
    }
}

/// The same two rigid motions at 3 deg precone against the model held by
/// two soft springs to ground (1e-3 N m/rad at `a` and `c`, so no rigid
/// motion is left and no Routh elimination runs): the elastic modes agree
/// to the springs' effect, of order 1e-3 / 3e3 in omega^2 (measured
/// 1.0e-7), hence 1e-6; the two soft modes (below 0.01 Hz) are left out.
#[test]
fn precone_with_two_rigid_motions_is_the_softly_held_model() {
    let free = on_free_planetary("precone = \"3 deg\"");
    // Held, the free planetary's second speed (node c's) follows from the
    // ground springs instead.
    let held = format!(
        "{}[[node]]\nname = \"ground\"\ninertia = 0.0\nfixed = true\n\
         [[shaft]]\nbetween = [\"a\", \"ground\"]\nstiffness = 1e-3\n\
         [[shaft]]\nbetween = [\"c\", \"ground\"]\nstiffness = 1e-3\n",
        free.replace("speed = 50.0\n", "")
    );
    let a = fem_modes(&model(&free), 60.0);
    let b = fem_modes(&model(&held), 60.0);
    assert_eq!(a.modes.iter().filter(|m| m.rigid).count(), 2);
    assert_eq!(b.modes.iter().filter(|m| m.rigid).count(), 0);
    let (a, b) = (
        distinct_hz(&a),
        distinct(distinct_hz(&b).into_iter().filter(|&f| f > 0.01).collect()),
    );
    assert_eq!(a.len(), b.len(), "{a:?} / {b:?}");
    assert!(a.len() >= 8);
    for (x, y) in a.iter().zip(&b) {
        assert!(rel(*y, *x) < 1e-6, "{y} against {x}");
    }
}
