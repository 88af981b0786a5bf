//! The shape and depth bakes at the extremes: 1 × 1 and 1 × N maps, empty and full profiles,
//! solids touching the axis, padding; every output finite, every gradient unit length.

use profile_painter::bake::{
    ShapeBakeOptions, ShapeBaker, ShapeMap, ShapeMapRgba8, bake_depth_map, bake_shape_map,
};
use profile_painter::{HeightMap, Profile};

fn assert_sane(map: &ShapeMap) {
    assert_eq!(map.texels.len(), (map.domain.width * map.domain.height) as usize);
    for (i, texel) in map.texels.iter().enumerate() {
        assert!(texel.iter().all(|v| v.is_finite()), "texel {i}: {texel:?}");
        assert!((texel[0].hypot(texel[1]) - 1.0).abs() < 1e-4, "texel {i}: gradient {texel:?}");
        assert!(if texel[3] == 1.0 { texel[2] <= 0.0 } else { texel[2] >= 0.0 }, "texel {i}: sign {texel:?}");
    }
}

/// The RGBA8 bake (`rgba`, from a baker whose last bake it was) against packing the float map:
/// the same R, G and A; B within half a step of the float distance; a range that contains the
/// float map's and is at most 3 texels wider at either end (exactly the float map's where the
/// bake packed twice). Returns the number of packing passes.
fn assert_packs_like(rgba: &ShapeMapRgba8, baker: &ShapeBaker, map: &ShapeMap) -> u32 {
    let packed = map.to_rgba8();
    for (i, (direct, from_float)) in rgba.texels.iter().zip(&packed.texels).enumerate() {
        let rga = |t: &[u8; 4]| [t[0], t[1], t[3]];
        assert_eq!(rga(direct), rga(from_float), "texel {i}");
        let d = map.texels[i][2];
        let error = (rgba.distance_of(direct[2]) - d).abs();
        assert!(error <= rgba.distance_scale / 255.0 * 0.5 + 1e-6, "texel {i}: B off by {error}");
    }
    let passes = baker.last_timings().rgba8_passes;
    let range = |m: &ShapeMapRgba8| (m.distance_offset, m.distance_scale);
    if passes == 2 {
        assert_eq!(range(rgba), range(&packed));
    } else {
        assert_eq!(passes, 1);
        let texel = 1.0 / map.domain.texels_per_unit;
        let (min, max) = map
            .texels
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), t| (a.min(t[2]), b.max(t[2])));
        let (low, high) = (rgba.distance_offset, rgba.distance_offset + rgba.distance_scale);
        let slack = 1e-5 * (high - low);
        assert!(low <= min + slack && max <= high + slack, "[{low}, {high}] holds [{min}, {max}]");
        assert!(min - low <= 3.0 * texel && high - max <= 3.0 * texel, "[{low}, {high}] near [{min}, {max}]");
    }
    passes
}

#[test]
fn tiny_empty_and_full_profiles_bake_to_finite_maps() {
    for (width, height) in [(1, 1), (1, 7), (7, 1), (3, 3)] {
        for fill in [0.0f32, 1.0, 0.5, 0.3] {
            let profile = Profile::from_fn(width, height, |_, _| fill).unwrap();
            for pad_texels in [0, 2] {
                let map = bake_shape_map(&profile, ShapeBakeOptions { pad_texels });
                assert_sane(&map);
                let mut rgba = ShapeMapRgba8::default();
                let mut baker = ShapeBaker::default();
                baker.bake_rgba8_into(&profile, ShapeBakeOptions { pad_texels }, &mut rgba);
                assert_packs_like(&rgba, &baker, &map);
            }
        }
    }
}

#[test]
fn a_full_profile_is_bounded_by_its_outer_top_and_bottom_edges_not_the_axis() {
    let profile = Profile::from_fn(16, 8, |_, _| 1.0).unwrap();
    let map = bake_shape_map(&profile, ShapeBakeOptions::default());
    assert_sane(&map);
    let texel = 1.0 / 16.0;
    // Column 0, middle row: the nearest edge is the top or bottom (3.5 texels), not the axis.
    let d = map.texel(0, 3)[2];
    assert!((d + 3.5 * texel).abs() < 0.05 * texel, "{d}");
    // The outermost column is half a texel inside the outer edge.
    assert!((map.texel(15, 3)[2] + 0.5 * texel).abs() < 0.05 * texel);
    assert!(map.texel(15, 3)[0] > 0.99, "gradient points outwards (+r)");
}

#[test]
fn an_empty_profile_is_far_everywhere() {
    let map = bake_shape_map(&Profile::new(8, 8).unwrap(), ShapeBakeOptions { pad_texels: 3 });
    assert_sane(&map);
    assert!(map.texels.iter().all(|t| t[2] > 1.0 && t[3] == 0.0));
}

#[test]
fn a_cylinder_touching_the_axis_has_its_exact_radius() {
    // Solid for r < 0.403 (columns 0..40 of 100 and a 0.3-covered column 40), 2 units tall, so
    // that at mid-height the side is nearer than the top and bottom.
    let profile = Profile::from_fn(100, 200, |i, _| match i {
        0..40 => 1.0,
        40 => 0.3,
        _ => 0.0,
    })
    .unwrap();
    let map = bake_shape_map(&profile, ShapeBakeOptions { pad_texels: 10 });
    assert_sane(&map);
    // Edge at r = 40.3 texels; texel (60, mid) has centre r = 60.5 → 20.2 texels outside.
    let mid = map.domain.height / 2;
    let d = map.texel(60, mid)[2] * 100.0;
    assert!((d - 20.2).abs() < 0.05, "{d}");
    let d = map.texel(0, mid)[2] * 100.0;
    assert!((d + 39.8).abs() < 0.05, "axis column: {d}");
}

#[test]
fn depth_maps_of_one_texel_and_one_row_are_flat() {
    for (width, height) in [(1, 1), (5, 1), (1, 5)] {
        let map = HeightMap::from_fn(width, height, |i, j| (i + j) as f32 * 0.1).unwrap();
        let depth = bake_depth_map(&map);
        assert!(depth.texels.iter().flatten().all(|v| v.is_finite()));
        if width == 1 {
            assert!(depth.texels.iter().all(|t| t[0] == 0.0), "a single column wraps onto itself");
        }
        if height == 1 {
            assert!(depth.texels.iter().all(|t| t[1] == 0.0));
        }
        let packed = depth.to_rgba8(&map);
        assert_eq!(packed.texels.len(), depth.texels.len());
    }
}

#[test]
fn lines_one_pixel_thick_keep_their_half_texel_depth() {
    let (w, h) = (40u32, 40u32);
    let horizontal =
        Profile::from_fn(w, h, |i, j| if j == 20 && (5..35).contains(&i) { 1.0 } else { 0.0 }).unwrap();
    let vertical =
        Profile::from_fn(w, h, |i, j| if i == 20 && (5..35).contains(&j) { 1.0 } else { 0.0 }).unwrap();
    let lone = Profile::from_fn(w, h, |i, j| if (i, j) == (20, 20) { 1.0 } else { 0.0 }).unwrap();
    for (name, profile) in [("horizontal", horizontal), ("vertical", vertical), ("lone pixel", lone)] {
        let map = bake_shape_map(&profile, ShapeBakeOptions::default());
        assert_sane(&map);
        let d = map.texel(20, 20)[2] * w as f32;
        assert!((d + 0.5).abs() < 1e-3, "{name}: centre of a one-pixel solid is −½ texel, got {d}");
        let beside = map.texel(20, 22)[2] * w as f32;
        if name == "horizontal" {
            assert!((beside - 1.5).abs() < 1e-3, "{name}: two rows off the line, got {beside}");
        }
    }
    // A checkerboard: every pixel border is an edge, so every centre away from the image's
    // border is half a texel from one.
    let checker = Profile::from_fn(16, 16, |i, j| ((i + j) % 2) as f32).unwrap();
    let map = bake_shape_map(&checker, ShapeBakeOptions::default());
    assert_sane(&map);
    for row in 3..13 {
        for column in 3..13 {
            let texel = map.texel(column, row);
            assert!((texel[2].abs() * 16.0 - 0.5).abs() < 1e-3, "({column}, {row}): {texel:?}");
        }
    }
}

mod random_profiles {
    use super::*;
    use profile_painter::bake::edt;
    use proptest::prelude::*;

    /// Random painted-looking profiles: blobs of random coverage, hard and anti-aliased.
    fn profiles() -> impl Strategy<Value = Profile> {
        (
            1u32..40,
            1u32..40,
            proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0, 0.5f32..12.0, 0.0f32..=1.0), 0..6),
            any::<bool>(),
        )
            .prop_map(|(width, height, blobs, soft)| {
                Profile::from_fn(width, height, |i, j| {
                    blobs
                        .iter()
                        .map(|&(cx, cy, radius, level)| {
                            let d = ((i as f32 + 0.5) - cx * width as f32)
                                .hypot((j as f32 + 0.5) - cy * height as f32)
                                - radius;
                            let edge = if soft {
                                (0.5 - d).clamp(0.0, 1.0)
                            } else if d < 0.0 {
                                1.0
                            } else {
                                0.0
                            };
                            edge * level
                        })
                        .fold(0.0, f32::max)
                })
                .unwrap()
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Whatever is painted: finite texels, unit gradients, the sign of the solidity, and a
        /// distance within one texel of the exact binary EDT's (which places edges on pixel
        /// borders) wherever the binary one is finite.
        #[test]
        fn any_profile_bakes_sanely(profile in profiles(), pad_texels in 0u32..4) {
            let map = bake_shape_map(&profile, ShapeBakeOptions { pad_texels });
            assert_sane(&map);
            let mut rgba = ShapeMapRgba8::default();
            let mut baker = ShapeBaker::default();
            baker.bake_rgba8_into(&profile, ShapeBakeOptions { pad_texels }, &mut rgba);
            assert_packs_like(&rgba, &baker, &map);
            let (w, h) = (profile.width() as usize, profile.height() as usize);
            let binary = edt::signed_distance(&profile.solid_mask(), w, h);
            let pad = pad_texels;
            for j in 0..profile.height() {
                for i in 0..profile.width() {
                    let exact = binary[(j as usize) * w + i as usize];
                    // The binary field ignores the padding and the border: compare where its
                    // nearest edge is nearer than the image border.
                    let border = (j as f32 + 0.5).min(h as f32 - j as f32 - 0.5).min(w as f32 - i as f32 - 0.5);
                    if exact.is_finite() && exact.abs() + 1.0 < border {
                        let aa = map.texel(i, j + pad)[2] * w as f32;
                        prop_assert!((aa - exact).abs() <= 1.0, "({i}, {j}): AA {aa} vs binary {exact}");
                    }
                }
            }
        }
    }
}
