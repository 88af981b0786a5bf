//! Exact-area rasterization of vector paths (`profile_painter::coverage`): the goblet's outline
//! (8 nodes) and a circle (8 smooth nodes) composited over an empty profile at 1024² and 4096²,
//! flattening included (what the editor does for every path edit), and the same outline's
//! flattening alone.
//!
//! `cargo bench -p profile_painter --bench coverage`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use profile_painter::coverage::composed_profile;
use profile_painter::{PathMode, PathNode, Profile, ProfilePath};

fn goblet() -> ProfilePath {
    let nodes = vec![
        PathNode::corner([0.0, 0.12]),
        PathNode::corner([0.7, 0.12]),
        PathNode::smooth([0.78, 0.4], [0.0, 0.14]),
        PathNode::smooth([0.13, 0.8], [-0.1, 0.07]),
        PathNode::corner([0.07, 1.22]),
        PathNode { point: [0.55, 1.37], handle_in: [-0.12, -0.03], handle_out: [0.04, 0.02] },
        PathNode::corner([0.57, 1.45]),
        PathNode::corner([0.0, 1.45]),
    ];
    ProfilePath { nodes, mode: PathMode::Add }
}

fn coverage(c: &mut Criterion) {
    let mut group = c.benchmark_group("coverage");
    group.sample_size(10);
    for side in [1024u32, 4096] {
        let pixels = Profile::new(side, side * 3 / 2).unwrap();
        for (name, path) in
            [("goblet", goblet()), ("circle", ProfilePath::circle([0.0, 0.75], 0.45, PathMode::Add))]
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
