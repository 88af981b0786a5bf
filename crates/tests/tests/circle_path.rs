//! A circle drawn as a vector path (8 cubic nodes, rasterized with exact area coverage) revolves
//! into the exact sphere: the rendered solid (CPU twin) against `renderer::analytic`'s sphere at
//! 256² and 2048² maps, all four variants, with the bounds the supersampled analytic profiles
//! meet (`analytic_render.rs`). The 16 × 16-supersampled raster of the same sphere is measured
//! beside it.
//!
//! `cargo test -p tests --test circle_path -- --nocapture` prints the table.

use profile_painter::coverage::composed_profile;
use profile_painter::{PathMode, Profile, ProfilePath};
use renderer::{Backend, Camera, FrameSettings, Light, Params, Quality, RenderMaps, Renderer};
use tests::analytic::{Agreement, ExactCamera, ExactSolid, Shape, compare};

const IMAGE: [u32; 2] = [320, 240];
const MISMATCH_BOUND: f64 = 0.0025;
const POSITION_MEDIAN_BOUND_TEXELS: f64 = 0.06;
const NORMAL_MEDIAN_BOUND_DEGREES: f64 = 1.5;

const SPHERE: Shape = Shape::Sphere { cy: 0.5, radius: 0.42 };

/// The sphere's half-disc as a path: centre on the axis, half the profile's height down.
fn circle_profile(side: u32) -> Profile {
    let path = ProfilePath::circle([0.0, 0.5], 0.42, PathMode::Add);
    composed_profile(&Profile::new(side, side).unwrap(), &[path])
}

fn measure(renderer: &mut Renderer, profile: &Profile, params: Params, side_view: bool) -> Agreement {
    let maps = RenderMaps::bake(profile, None, &params, Quality::default().precision).unwrap();
    let shape_box = maps.shape_box(&params);
    let (y_min, y_max) = (shape_box.min.y, shape_box.max.y);
    let camera = if side_view {
        let y_mid = 0.5 * (y_min + y_max);
        let distance = 3.5 * shape_box.cell_radius.max(y_max - y_min);
        Camera { eye: [0.0, y_mid, distance], target: [0.0, y_mid, 0.0], fovy_degrees: 35.0 }
    } else {
        Camera::framing(shape_box.max.x.max(shape_box.max.z), y_min, y_max)
    };
    let settings = FrameSettings {
        params,
        camera,
        light: Light::default(),
        material: Default::default(),
        quality: Quality::default(),
        size: IMAGE,
        write_misses: true,
    };
    let outcome = renderer.render(&maps, &settings, Backend::Cpu);
    let exact_camera = ExactCamera::new(
        camera.eye.map(f64::from),
        camera.target.map(f64::from),
        camera.fovy_degrees as f64,
        IMAGE,
    );
    let solid = ExactSolid::new(SPHERE, &params, profile).unwrap();
    compare(&outcome.image.aov, &exact_camera, &solid, 1.0 / profile.width() as f64, 100.0)
}

#[test]
fn a_circle_path_revolves_into_the_exact_sphere_at_256_and_2048() {
    let mut renderer = Renderer::new();
    let mut failures = Vec::new();
    println!("| map | variant | camera | profile | mismatch % | pos median (texel) | normal median (°) |");
    println!("|---:|---|---|---|---:|---:|---:|");
    for side in [256u32, 2048] {
        let path_profile = circle_profile(side);
        let raster_profile = SPHERE.rasterize(side, side, 16);
        for preset in renderer::presets::VARIANT_PRESETS {
            let params = preset.params(Params::default());
            for side_view in [false, true] {
                for (source, profile) in [("path", &path_profile), ("16² raster", &raster_profile)] {
                    let a = measure(&mut renderer, profile, params, side_view);
                    let camera = if side_view { "side" } else { "oblique" };
                    println!(
                        "| {side}² | {} | {camera} | {source} | {:.3} | {:.4} | {:.3} |",
                        preset.name,
                        100.0 * a.mismatch_fraction(),
                        a.position_median_texels,
                        a.normal_median_degrees
                    );
                    let ok = a.object_pixels > 100
                        && a.non_finite == 0
                        && a.mismatch_fraction() < MISMATCH_BOUND
                        && a.position_median_texels < POSITION_MEDIAN_BOUND_TEXELS
                        && a.normal_median_degrees < NORMAL_MEDIAN_BOUND_DEGREES;
                    if source == "path" && !ok {
                        failures.push(format!("{side}² {} {camera}: {a:?}", preset.name));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "circle path cases outside the bounds:\n{}", failures.join("\n"));
}
