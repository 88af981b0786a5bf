//! The full shape-map bake (edge sites, feature transforms, sub-texel distance, gradient, RGBA8
//! packing) at 512² … 4096² on the example vase, reusing a `ShapeBaker` as the editor does and
//! from cold; the exact binary EDT alone; and the full bake of every stress profile (noise,
//! blocks, text, a thresholded photo-like field: `profile_painter::stress`) at 1024² and 2048²
//! (`cargo bench -p profile_painter --bench bake -- bake_stress`).
//!
//! `benches/compare_opencv.sh` at the repository root runs this beside OpenCV's
//! `cv2.distanceTransform(DIST_L2, DIST_MASK_PRECISE)` on the same images.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use profile_painter::bake::{ShapeBakeOptions, ShapeBaker, ShapeMapRgba8, bake_shape_map, edt};
use profile_painter::demo;
use profile_painter::stress::StressProfile;

fn bake(c: &mut Criterion) {
    let mut group = c.benchmark_group("bake");
    group.sample_size(10);
    for size in [512u32, 1024, 2048, 4096] {
        let profile = demo::vase(size, size).unwrap();
        let mut baker = ShapeBaker::default();
        let mut map = bake_shape_map(&profile, ShapeBakeOptions::default()).to_rgba8();
        group.bench_with_input(BenchmarkId::new("full_bake_rgba8", size), &profile, |b, profile| {
            b.iter(|| baker.bake_rgba8_into(black_box(profile), ShapeBakeOptions::default(), &mut map))
        });
        group.bench_with_input(BenchmarkId::new("full_bake_rgba8_cold", size), &profile, |b, profile| {
            b.iter(|| {
                let mut map = ShapeMapRgba8::default();
                ShapeBaker::default().bake_rgba8_into(
                    black_box(profile),
                    ShapeBakeOptions::default(),
                    &mut map,
                );
                map
            })
        });
        let mask = profile.solid_mask();
        group.bench_with_input(BenchmarkId::new("exact_binary_edt", size), &mask, |b, mask| {
            b.iter(|| edt::distance_sq_to_mask(black_box(mask), size as usize, size as usize))
        });
    }
    group.finish();
}

fn bake_stress(c: &mut Criterion) {
    let mut group = c.benchmark_group("bake_stress");
    group.sample_size(10);
    for size in [1024u32, 2048] {
        for kind in StressProfile::ALL {
            let profile = kind.profile(size).unwrap();
            let mut baker = ShapeBaker::default();
            let mut map = ShapeMapRgba8::default();
            let id = BenchmarkId::new("full_bake_rgba8", format!("{}_{size}", kind.name()));
            group.bench_with_input(id, &profile, |b, profile| {
                b.iter(|| baker.bake_rgba8_into(black_box(profile), ShapeBakeOptions::default(), &mut map))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bake, bake_stress);
criterion_main!(benches);
