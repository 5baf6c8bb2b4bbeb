//! Rotor benchmarks of BENCHMARKS.md: the UH-60A coupled rotor-drivetrain
//! model (elastic articulated blades) below 10/rev, its 141-speed fan
//! plot (speeds solved in parallel), and the Bo105 blades at 2.5 deg
//! precone on the condensed drive train (peer: `bench/precone_peer.py`).
//!
//! Run with `cargo bench --bench rotor`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrive::analysis::campbell::campbell;
use rotordrive::analysis::condense::fit_condensed;
use rotordrive::analysis::{self, Method, ModalParams, Selection};
use rotordrive::elements::rotating_beam::coupled::{
    precone_collective_frequencies, precone_held_frequencies, HubSupport,
};

fn bench(c: &mut Criterion) {
    let path = format!("{}/models/uh60a_elastic.toml", env!("CARGO_MANIFEST_DIR"));
    let model = rotordrive::input::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let ten_per_rev = Selection::MaxFrequency(10.0 * model.reference_frequency_hz());
    for method in [Method::Tmm, Method::Fem] {
        let params = ModalParams {
            selection: ten_per_rev,
            ..ModalParams::default()
        };
        c.bench_function(
            &format!("uh60a_elastic modes below 10/rev ({})", method.name()),
            |b| b.iter(|| analysis::modes(&model, method, &params).unwrap()),
        );
    }
    // 141 speeds: 75 % to 110 % in steps of 0.25 % (the range of seed 002 Fig. 5).
    let speeds: Vec<f64> = (0..141).map(|i| 0.75 + 0.0025 * i as f64).collect();
    let harmonics: Vec<u32> = (1..=8).collect();
    let limit = Selection::MaxFrequency(8.2 * model.reference_frequency_hz());
    let mut group = c.benchmark_group("fan plot");
    group.sample_size(10);
    group.bench_function("uh60a_elastic 141 speeds below 8/rev (tmm, rayon)", |b| {
        b.iter(|| campbell(&model, Method::Tmm, &speeds, limit, &harmonics).unwrap())
    });
    group.finish();
    precone(c);
}

/// The case of `bench/precone_peer.py`: collective and held-hub
/// frequencies, 80 elements per blade.
fn precone(c: &mut Criterion) {
    let path = format!("{}/models/bo105_elastic.toml", env!("CARGO_MANIFEST_DIR"));
    let model = rotordrive::input::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let rotor = &model.rotors[0];
    let (inertia, stiffness) = fit_condensed(&model, 0).unwrap().fitted;
    let blade = rotor.beams.coned(2.5_f64.to_radians()).unwrap();
    let hub = model.nodes[rotor.hub].inertia + rotor.blades as f64 * rotor.beams.inboard_inertia;
    let support = HubSupport::Condensed { stiffness, inertia };
    let speed = model.reference.speed;
    let mut group = c.benchmark_group("precone");
    group.sample_size(10);
    group.bench_function("bo105 2.5 deg collective + held, 80 elements", |b| {
        b.iter(|| {
            let collective =
                precone_collective_frequencies(&blade, 4, hub, support, speed, 80, 6).unwrap();
            let held = precone_held_frequencies(&blade, speed, 80, 6).unwrap();
            (collective, held)
        })
    });
    // The model-file path: `rotordrive modes` on the same rotor as a model
    // (condensed drive train), and on the shipped model's full drive train.
    let load = |name: &str| {
        let path = format!("{}/models/{name}", env!("CARGO_MANIFEST_DIR"));
        rotordrive::input::load_file(&path).unwrap_or_else(|e| panic!("{e}"))
    };
    let condensed = load("bo105_precone_condensed.toml");
    let full = load("bo105_precone.toml");
    let params = ModalParams {
        selection: Selection::MaxFrequency(22.5),
        ..ModalParams::default()
    };
    for (name, model) in [("condensed", &condensed), ("bo105_precone.toml", &full)] {
        group.bench_function(format!("modes below 22.5 Hz (fem), {name}"), |b| {
            b.iter(|| analysis::modes(model, Method::Fem, &params).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
