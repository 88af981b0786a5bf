//! A shape map followed by patches while painting equals, texel for texel, a full bake of the
//! final profile read as the live map is read: clamped to the band near the stroke's changed
//! sites and to the distance from them beyond (the invariant `renderer::live` rests on).

use profile_painter::{Brush, Canvas, DirtyRect, PaintMode};
use renderer::live::{LiveMaps, band_texels, clamped_shape};
use renderer::maps::ShapeTexels;
use renderer::{MapPrecision, Params, RenderMaps};

fn compare(live: &LiveMaps, profile: &profile_painter::Profile, params: &Params) -> (f32, usize) {
    let full = RenderMaps::bake(profile, None, params, MapPrecision::Float).unwrap();
    assert_eq!(full.shape_domain, live.maps().shape_domain);
    assert_eq!(full.extent, live.maps().extent);
    let band = band_texels(params, &full.extent);
    let changed = live.changed();
    let expected = clamped_shape(&full, band, changed);
    assert_eq!(live.maps().live_band_texels, Some(band), "the live maps are read clamped to the band");
    assert_eq!(live.maps().live_changed, changed, "the maps know where sites changed");
    let ShapeTexels::Float(_) = &live.maps().shape else { panic!("float maps") };
    let actual = clamped_shape(live.maps(), band, changed);
    // Away from the stroke the clamp loosens: some texels read farther than the band.
    let beyond =
        actual.iter().filter(|t| t[2].abs() * full.shape_domain.texels_per_unit > band + 1.0).count();
    assert!(beyond > 0, "no texel reads beyond the band");
    let tpu = full.shape_domain.texels_per_unit;
    let mut worst = 0.0f32;
    let mut gradient_mismatches = 0;
    for (a, e) in actual.iter().zip(&expected) {
        assert_eq!(a[3], e[3], "the solid flag differs");
        worst = worst.max((a[2] - e[2]).abs() * tpu);
        if (a[0] - e[0]).abs() > 1e-3 || (a[1] - e[1]).abs() > 1e-3 {
            gradient_mismatches += 1;
        }
    }
    (worst, gradient_mismatches)
}

fn stroke_and_compare(params: Params) {
    let profile = profile_painter::demo::vase(256, 320).unwrap();
    let mut live = LiveMaps::bake(&profile, None, &params, MapPrecision::Float).unwrap();
    let mut canvas = Canvas::new(profile);
    let mut patches = 0;
    // Paint across the silhouette and back, then erase into it: sites appear, move and vanish.
    for (mode, from, to) in
        [(PaintMode::Paint, [150.0, 60.0], [60.0, 200.0]), (PaintMode::Erase, [20.0, 250.0], [140.0, 120.0])]
    {
        let brush = Brush { radius: 6.0, hardness: 0.7, opacity: 1.0 };
        let mut changed = canvas.begin_stroke(brush, mode, from);
        for k in 1..=12 {
            let t = k as f32 / 12.0;
            let at = [from[0] + (to[0] - from[0]) * t, from[1] + (to[1] - from[1]) * t];
            changed = changed.union(canvas.stroke_to(at));
            if k % 3 == 0 {
                let patch = live.patch(canvas.profile(), changed, &params).expect("a patch, not a full bake");
                assert!(patch.rect.width() < 256, "the patch is not local: {:?}", patch.rect);
                changed = DirtyRect::EMPTY;
                patches += 1;
            }
        }
        canvas.end_stroke();
    }
    assert_eq!(patches, 8);
    let (worst, gradient_mismatches) = compare(&live, canvas.profile(), &params);
    let texels = live.maps().shape_domain.width as usize * live.maps().shape_domain.height as usize;
    assert!(worst < 1e-3, "distance differs from the clamped full bake by {worst} texel");
    // Ties between equidistant sites (on the medial axis) may pick the other site's gradient.
    assert!(gradient_mismatches * 1000 < texels, "{gradient_mismatches} gradients differ of {texels}");
}

#[test]
fn patched_revolution_maps_equal_the_clamped_full_bake() {
    stroke_and_compare(Params::default());
}

#[test]
fn patched_beveled_maps_equal_the_clamped_full_bake() {
    stroke_and_compare(Params { bevel: 0.3, chamfer: Some(0.05), extension: 0.02, ..Params::default() });
}

#[test]
fn rgba8_maps_and_padding_changes_ask_for_a_full_bake() {
    let profile = profile_painter::demo::vase(128, 128).unwrap();
    let params = Params::default();
    let mut rgba8 = LiveMaps::bake(&profile, None, &params, MapPrecision::Rgba8).unwrap();
    assert!(rgba8.patch(&profile, DirtyRect { x0: 10, y0: 10, x1: 12, y1: 12 }, &params).is_none());
    let mut float = LiveMaps::bake(&profile, None, &params, MapPrecision::Float).unwrap();
    let extended = Params { extension: 0.2, ..params };
    assert!(float.patch(&profile, DirtyRect { x0: 10, y0: 10, x1: 12, y1: 12 }, &extended).is_none());
}
