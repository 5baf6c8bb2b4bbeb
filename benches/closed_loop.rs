//! The `[controller]`'s per-step cost (BENCHMARKS.md, "Closed loop in time"): one
//! sample (sensors, interpolated gains, limits) and one hold step (machine lag) of the
//! shipped UH-60A elastic study, and one integration step for scale.
//!
//! Run with `cargo bench --bench closed_loop`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrive::simulate;

fn bench(c: &mut Criterion) {
    let path = format!(
        "{}/models/scenarios/uh60a_closed_loop_speed_change.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let (model, scenario) = simulate::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut prepared = simulate::prepare(&model, &scenario).unwrap_or_else(|e| panic!("{e}"));
    let (integ, initial, controller) = prepared.parts();
    let controller = controller.expect("the study has a controller");
    let mut st = initial.clone();
    for _ in 0..400 {
        st = integ.advance(st, 2.5e-4).unwrap();
    }
    let mut g = c.benchmark_group("closed_loop");
    g.bench_function("controller sample (UH-60A elastic, 5 speeds)", |b| {
        b.iter(|| controller.sample(integ, &st))
    });
    g.bench_function("controller hold step (lag, torques)", |b| {
        b.iter(|| controller.before_step(integ, &st, 2.5e-4))
    });
    g.bench_function("integration step 0.25 ms (for scale)", |b| {
        b.iter(|| integ.step(&st, 2.5e-4).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
