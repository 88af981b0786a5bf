//! Exact-area rasterization of vector paths (`profile_painter::coverage`): the goblet's outline
//! (8 nodes) and a circle (8 smooth nodes) composited over an empty profile at 1024² and 4096²,
//! flattening included (what the editor does for every path edit), and the same outline's
//! flattening alone.
//!
//! `cargo bench -p profile_painter --bench coverage`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use profile_painter::coverage::composed_profile;
use profile_painter::demo::goblet_path;
use profile_painter::{PathMode, Profile, ProfilePath};

fn coverage(c: &mut Criterion) {
    let mut group = c.benchmark_group("coverage");
    group.sample_size(10);
    for side in [1024u32, 4096] {
        let pixels = Profile::new(side, side * 3 / 2).unwrap();
        for (name, path) in
            [("goblet", goblet_path()), ("circle", ProfilePath::circle([0.0, 0.75], 0.45, PathMode::Add))]
        {
            let paths = [path];
            group.bench_with_input(
                BenchmarkId::new(format!("composite_{name}"), side),
                &paths,
                |b, paths| b.iter(|| composed_profile(black_box(&pixels), paths)),
            );
            group.bench_with_input(
                BenchmarkId::new(format!("flatten_{name}"), side),
                &paths[0],
                |b, path| b.iter(|| black_box(path).flatten(f64::from(side))),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, coverage);
criterion_main!(benches);
