//! The full shape-map bake (feature transform, sub-texel distance, gradient, RGBA8 packing) at
//! 512² … 4096² on the example vase, and the binary exact EDT alone for reference.
//!
//! `benches/compare_opencv.sh` at the repository root runs this beside OpenCV's
//! `cv2.distanceTransform(DIST_L2, DIST_MASK_PRECISE)` on the same images.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use profile_painter::bake::{ShapeBakeOptions, bake_shape_map, edt};
use profile_painter::demo;

fn bake(c: &mut Criterion) {
    let mut group = c.benchmark_group("bake");
    group.sample_size(10);
    for size in [512u32, 1024, 2048, 4096] {
        let profile = demo::vase(size, size).unwrap();
        group.bench_with_input(BenchmarkId::new("full_bake_rgba8", size), &profile, |b, profile| {
            b.iter(|| bake_shape_map(black_box(profile), ShapeBakeOptions::default()).to_rgba8())
        });
        let mask = profile.solid_mask();
        group.bench_with_input(BenchmarkId::new("binary_edt_unsigned", size), &mask, |b, mask| {
            b.iter(|| edt::distance_sq_to_mask(black_box(mask), size as usize, size as usize))
        });
    }
    group.finish();
}

criterion_group!(benches, bake);
criterion_main!(benches);
