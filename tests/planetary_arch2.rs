//! The shipped UH-60A Architecture-2 dynamic model (one compound split per
//! engine before the bevel gear, models/uh60a_arch2_compound_split.toml):
//! speeds against the transmission module's operating point of
//! models/uh60a_arch2.toml (an independent code path), the mode count, and
//! the symmetry of the two engine branches.

mod common;

use common::{elastic_hz, rel, solve};
use rotordrive::analysis::{Method, Selection};
use rotordrive::input::planetary::load_transmission_file;
use rotordrive::model::Model;

fn load(file: &str) -> Model {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    rotordrive::input::load_file(root.join(file)).unwrap_or_else(|e| panic!("{e}"))
}

/// The model node of a transmission-file shaft in one branch.
fn node_name(shaft: &str, branch: usize) -> String {
    match shaft {
        "rotor" => "mast_foot".to_string(),
        "main_sun" | "housing" => shaft.to_string(),
        s => format!("branch_{branch}.{s}"),
    }
}

#[test]
fn every_split_shaft_turns_as_the_arch2_transmission_file_says() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let tf = load_transmission_file(root.join("models/uh60a_arch2.toml")).unwrap();
    let t = &tf.transmission;
    let m = load("models/uh60a_arch2_compound_split.toml");
    let rotor = m.node_speed(m.node_id("mast_foot").unwrap());
    // 1e-14: 27 rad/s through the exact tooth ratio 290/62 and back.
    assert!(rel(rotor, 27.0) < 1e-14);
    let op = t.operating_point(rotor / t.nominal_output_speed).unwrap();
    let mut checked = 0;
    for branch in [1, 2] {
        for s in &op.shafts {
            let id = m.node_id(&node_name(&s.name, branch));
            let own = m.node_speed(id.unwrap_or_else(|| panic!("{}", s.name)));
            // 1e-9: both solve the same tooth ratios; the bevel ratio 1.4440 and the
            // 5750 rpm input are the same decimals in both files.
            assert!(
                (own - s.speed).abs() < 1e-9 * s.speed.abs().max(1.0),
                "branch {branch} {}: {own} vs {}",
                s.name,
                s.speed
            );
            checked += 1;
        }
    }
    assert!(checked >= 12, "{checked}");
}

/// Branch pairs (node names without the prefix) and the shared nodes.
const BRANCH_NODES: [&str; 6] = [
    "engine",
    "cs_input",
    "cs_output",
    "variator_a",
    "em1",
    "em2",
];
const SHARED_NODES: [&str; 4] = ["main_sun", "hub", "blades", "tail_rotor"];

#[test]
fn arch2_modes_come_in_the_symmetric_and_antisymmetric_pattern() {
    let m = load("models/uh60a_arch2_compound_split.toml");
    let fem = solve(&m, Method::Fem, Selection::MaxFrequency(100.0));
    // Coordinates by hand: per branch the engine and the split input (the split's
    // output is tied to the shared main sun by the ideal bevel, the rings follow by
    // Willis, the machines are geared to the rings), shared: main sun, hub, blades,
    // tail rotor. The machines' speed loops ground the rings: no rigid mode, and
    // 2 x 2 + 4 = 8 elastic modes, all below 100 Hz.
    assert!(fem.modes.iter().all(|x| !x.rigid));
    assert_eq!(elastic_hz(&fem).len(), 8, "{:?}", elastic_hz(&fem));
    let id = |name: &str| m.node_id(name).unwrap();
    let (mut symmetric, mut antisymmetric) = (0, 0);
    for mode in &fem.modes {
        let x = &mode.shape;
        let pair = |n: &str| {
            (
                x[id(&format!("branch_1.{n}"))],
                x[id(&format!("branch_2.{n}"))],
            )
        };
        // 1e-8 of the normalised shape: rounding of the eigenvectors; the two
        // branches are the same include file, so the model is exactly symmetric.
        let same = BRANCH_NODES.iter().all(|n| {
            let (a, b) = pair(n);
            (a - b).abs() < 1e-8
        });
        let opposite = BRANCH_NODES.iter().all(|n| {
            let (a, b) = pair(n);
            (a + b).abs() < 1e-8
        }) && SHARED_NODES.iter().all(|n| x[id(n)].abs() < 1e-8);
        assert!(same != opposite, "{} Hz: {x:?}", mode.frequency_hz);
        if same {
            symmetric += 1;
        } else {
            antisymmetric += 1;
        }
    }
    // Antisymmetric: the branches' own two coordinates with the shared part at rest.
    assert_eq!((symmetric, antisymmetric), (6, 2));
}
