//! The renderer at the extremes of its inputs: maps from 1 × 1 to 8192², empty and full
//! profiles, cameras very far away and inside the solid. Every case must finish (the march is
//! bounded), give finite AOVs, spend no more steps than iterations + bisection, and hit where a
//! solid is plainly in view.

use profile_painter::Profile;
use renderer::{Backend, Camera, FrameSettings, Light, Params, Quality, RenderMaps, Renderer};

const IMAGE: [u32; 2] = [64, 48];

fn render(profile: &Profile, params: Params, camera: Camera) -> Option<renderer::RenderImage> {
    let maps = RenderMaps::bake(profile, None, &params, Default::default())?;
    let settings = FrameSettings {
        params,
        camera,
        light: Light::default(),
        material: Default::default(),
        quality: Quality::default(),
        size: IMAGE,
        write_misses: true,
    };
    Some(Renderer::new().render(&maps, &settings, Backend::Cpu).image)
}

fn check(name: &str, image: &renderer::RenderImage) -> usize {
    let budget = (Quality::default().iterations + Quality::default().refinement) as f32;
    let mut hits = 0;
    for aov in &image.aov {
        assert!(aov.iter().all(|v| v.is_finite()), "{name}: a non-finite AOV {aov:?}");
        assert!(aov[7] <= budget, "{name}: {} steps, more than the budget {budget}", aov[7]);
        hits += (aov[0] != 0.0) as usize;
    }
    hits
}

/// A centred view of a solid of radius ≤ 1 and height ≤ `height`.
fn view(height: f32) -> Camera {
    Camera::framing(1.0, 0.0, height)
}

#[test]
fn maps_from_one_texel_to_8192_squared_render_sanely() {
    for (width, height) in [(1, 1), (1, 64), (64, 1), (3, 2), (8192, 8192)] {
        // A disc of half the width touching the axis, or the whole map when it is tiny.
        let profile = Profile::from_fn(width, height, |i, j| {
            let (x, y) = (i as f32 + 0.5, j as f32 + 0.5 - height as f32 / 2.0);
            let r = (width.min(height) as f32 / 2.0).max(1.0);
            (r - x.hypot(y) + 0.5).clamp(0.0, 1.0).max((width * height <= 64) as u8 as f32)
        })
        .unwrap();
        let image = render(&profile, Params::default(), view(profile.height_units())).expect("a solid");
        let hits = check(&format!("{width} × {height}"), &image);
        assert!(hits > 0, "{width} × {height}: the solid in view was missed");
    }
}

#[test]
fn empty_and_full_profiles() {
    let empty = Profile::new(32, 32).unwrap();
    assert!(
        RenderMaps::bake(&empty, None, &Params::default(), Default::default()).is_none(),
        "nothing to render"
    );
    let full = Profile::from_fn(32, 48, |_, _| 1.0).unwrap();
    for params in
        [Params::default(), Params { bevel: 2.0, chamfer: Some(0.3), extension: 0.5, ..Params::default() }]
    {
        let image = render(&full, params, view(1.5)).unwrap();
        assert!(check("full", &image) > 100, "the full cylinder was missed");
    }
}

#[test]
fn cameras_far_away_and_inside_the_solid() {
    let profile = profile_painter::demo::vase(128, 192).unwrap();
    let far = Camera { eye: [0.0, 0.7, 1.0e5], target: [0.0, 0.7, 0.0], fovy_degrees: 0.002 };
    let image = render(&profile, Params::default(), far).unwrap();
    assert!(check("far", &image) > 0, "the vase seen from 1e5 units was missed");
    let inside = Camera { eye: [0.05, 0.3, 0.0], target: [1.0, 0.3, 0.0], fovy_degrees: 90.0 };
    let image = render(&profile, Params::default(), inside).unwrap();
    check("inside", &image);
    let grazing = Camera { eye: [3.0, 1.4, 0.0], target: [0.0, 1.4, 0.0], fovy_degrees: 30.0 };
    let image = render(&profile, Params { repeat: [4, 4], ..Params::default() }, grazing).unwrap();
    check("grazing", &image);
}
