//! LQR design benchmark (issue 6): 60-state designs, the same system files
//! that `bench/lqr_peers.py` times with python-control (SLICOT) and scipy.
//!
//! Run with `bench/run_lqr.sh` (peers and this bench in one run) or
//! `cargo bench --bench control`.

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrive::input::state_space::load_system_file;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lqr");
    g.sample_size(20);
    for (label, path) in [
        (
            "stiff drive-train chain n60 m2",
            "tests/reference/lqr/stiff_chain_3_n60.toml",
        ),
        ("random n60 m4", "bench/models/lqr_random_n60.toml"),
        ("random n30 m4", "tests/reference/lqr/random_5_n30_m4.toml"),
    ] {
        let full = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
        let s = load_system_file(&full).unwrap_or_else(|e| panic!("{e}"));
        g.bench_function(label, |bn| {
            bn.iter(|| {
                rotordrive::control::lqr(&s.a.rows, &s.b.rows, &s.q.rows, &s.r.rows).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
