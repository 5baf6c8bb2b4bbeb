//! Rotor-aerodynamics benchmarks (BENCHMARKS.md, "Rotor aerodynamics"):
//! one trimmed forward-flight point and a small optimum-speed map. The full
//! 20 x 20 map with 46 speeds per point is timed through the CLI (see there).
//!
//! Run with `cargo bench --bench aero`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrive::aero::{optimum_map, trim, ReferenceState, Settings};
use rotordrive::input::aero::load_aero_file;

fn bench(c: &mut Criterion) {
    let path = format!("{}/models/uh60a_rotor.toml", env!("CARGO_MANIFEST_DIR"));
    let m = load_aero_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let rotor = m.rotors[0].aero.clone();
    let state = ReferenceState {
        omega_ref: m.reference_speed,
        mu_ref: 0.2,
        blade_loading_ref: 0.08,
        density: 1.225,
        speed_of_sound: 340.294,
    };
    let settings = Settings::default();
    let thrust = state.thrust(&rotor);
    let cond = state.condition(1.0);
    let mut g = c.benchmark_group("aero");
    g.sample_size(20);
    g.bench_function("trim mu 0.2 CT/s 0.08 (cold start)", |b| {
        b.iter(|| trim(&rotor, &cond, thrust, &settings, None).unwrap())
    });
    let warm = trim(&rotor, &cond, thrust, &settings, None).unwrap().state;
    let near = state.condition(0.99);
    g.bench_function("trim at 0.99 from the 1.00 solution (sweep step)", |b| {
        b.iter(|| trim(&rotor, &near, thrust, &settings, Some(&warm)).unwrap())
    });
    let speeds: Vec<f64> = (0..46).map(|k| 0.7 + 0.01 * k as f64).collect();
    g.sample_size(10);
    g.bench_function("map 4 x 4, 46 speeds", |b| {
        b.iter(|| {
            optimum_map(
                &rotor,
                &state,
                &[0.05, 0.15, 0.25, 0.35],
                &[0.05, 0.07, 0.09, 0.11],
                &speeds,
                &settings,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
