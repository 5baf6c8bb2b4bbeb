//! Critical-speed benchmarks (BENCHMARKS.md, section "Critical speeds").
//!
//! Run with `cargo bench --bench critical_speeds`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrive::analysis::critical_speeds::{critical_speeds, Method, Selection};
use rotordrive::model::drive_shaft::DriveShaft;

fn example() -> Vec<DriveShaft> {
    let path = format!(
        "{}/models/tail_rotor_drive_shaft.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    rotordrive::input::load_drive_shafts(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A 40-span shaft on flexible hanger bearings with couplings at every bearing.
fn long_shaft() -> DriveShaft {
    let mut text = String::from("[[drive_shaft]]\nname = \"long\"\nsegments = [\n");
    for _ in 0..40 {
        text.push_str("{ length = 1.0, ei = 1.0e5, mass_per_length = 3.0 },\n");
    }
    text.push_str("]\nbearings = [\n");
    for i in 0..=40 {
        text.push_str(&format!("{{ at = {i}.0, stiffness = 4.0e6 }},\n"));
    }
    text.push_str("]\ncouplings = [\n");
    for i in 1..40 {
        text.push_str(&format!("{{ at = {i}.0, angular_stiffness = 2.0e3 }},\n"));
    }
    text.push_str("]\n");
    rotordrive::input::load_drive_shafts_str("long.toml", &text)
        .unwrap_or_else(|e| panic!("{e}"))
        .remove(0)
}

fn bench(c: &mut Criterion) {
    let shafts = example();
    let tail = &shafts[0];
    c.bench_function("tail shaft: 10 critical speeds, TMM", |b| {
        b.iter(|| critical_speeds(tail, Method::Tmm, Selection::Count(10)).unwrap())
    });
    c.bench_function("tail shaft: 10 critical speeds, FEM 16/span", |b| {
        b.iter(|| {
            critical_speeds(
                tail,
                Method::Fem {
                    elements_per_span: 16,
                },
                Selection::Count(10),
            )
            .unwrap()
        })
    });
    let long = long_shaft();
    c.bench_function("40-span shaft: 40 critical speeds, TMM", |b| {
        b.iter(|| critical_speeds(&long, Method::Tmm, Selection::Count(40)).unwrap())
    });
    c.bench_function("40-span shaft: 40 critical speeds, FEM 8/span", |b| {
        b.iter(|| {
            critical_speeds(
                &long,
                Method::Fem {
                    elements_per_span: 8,
                },
                Selection::Count(40),
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
