//! The renderer (CPU twin) against exact intersections of analytic shapes: sphere, cylinder,
//! cone and torus profiles rasterized with anti-aliasing, all four variants, cameras oblique,
//! from the side, grazing the top, straight down the axis, and inside the shape box.
//!
//! Run with `-- --nocapture` for the table.

use renderer::{Backend, Camera, FrameSettings, Light, Params, Quality, RenderMaps, Renderer, ShapeBox};
use tests::analytic::{Agreement, ExactCamera, ExactSolid, Shape, compare};

/// Profile resolution: 512 × 512 texels (width 1, height 1); the objects span ≈ 100–250 pixels,
/// so a pixel covers ≈ 2–4 texels.
const SIDE: u32 = 512;
const IMAGE: [u32; 2] = [320, 240];

/// The four variants of the contract, at the presets' parameters.
pub fn variants() -> [(&'static str, Params); 4] {
    renderer::presets::VARIANT_PRESETS.map(|preset| (preset.name, preset.params(Params::default())))
}

/// Names of the test cameras.
const CAMERAS: [&str; 5] = ["oblique", "side", "grazing top", "down the axis", "inside the box"];

/// The test cameras for a solid in `shape_box` (one copy, R_max = cell radius).
pub fn cameras(shape_box: &ShapeBox) -> Vec<(&'static str, Camera)> {
    let radius = shape_box.cell_radius;
    let (y_min, y_max) = (shape_box.min.y, shape_box.max.y);
    let y_mid = 0.5 * (y_min + y_max);
    let distance = 3.5 * radius.max(y_max - y_min);
    vec![
        ("oblique", Camera::framing(shape_box.max.x.max(shape_box.max.z), y_min, y_max)),
        ("side", Camera { eye: [0.0, y_mid, distance], target: [0.0, y_mid, 0.0], fovy_degrees: 35.0 }),
        (
            "grazing top",
            Camera { eye: [0.3 * radius, y_max, distance], target: [0.0, y_max, 0.0], fovy_degrees: 35.0 },
        ),
        (
            "down the axis",
            Camera { eye: [0.0, y_max + distance, 0.0], target: [0.0, y_mid, 0.0], fovy_degrees: 35.0 },
        ),
        (
            "inside the box",
            Camera {
                eye: [0.95 * radius, y_mid + 0.2 * (y_max - y_mid), 0.9 * radius],
                target: [0.0, y_mid, 0.0],
                fovy_degrees: 75.0,
            },
        ),
    ]
}

fn exact_camera(camera: &Camera) -> ExactCamera {
    ExactCamera::new(
        camera.eye.map(f64::from),
        camera.target.map(f64::from),
        camera.fovy_degrees as f64,
        IMAGE,
    )
}

/// Renders one case on `backend` and measures it against the exact solid.
pub fn measure(
    renderer: &mut Renderer,
    shape: Shape,
    params: Params,
    camera_name: &str,
    backend: Backend,
) -> (Agreement, renderer::RenderImage) {
    let profile = shape.rasterize(SIDE, SIDE, 16);
    let maps = RenderMaps::bake(&profile, None, &params, Quality::default().precision).unwrap();
    let shape_box = maps.shape_box(&params);
    let camera = cameras(&shape_box).into_iter().find(|(name, _)| *name == camera_name).unwrap().1;
    let settings = FrameSettings {
        params,
        camera,
        light: Light::default(),
        material: Default::default(),
        quality: Quality::default(),
        size: IMAGE,
        write_misses: true,
    };
    let outcome = renderer.render(&maps, &settings, backend);
    let solid = ExactSolid::new(shape, &params, &profile).unwrap();
    let agreement = compare(&outcome.image.aov, &exact_camera(&camera), &solid, 1.0 / SIDE as f64, 100.0);
    (agreement, outcome.image)
}

// Bounds about twice the worst measured case (docs/rendering.md: mismatch 0.129 % for the cone
// and 0.128 % for the 3 × 2 sphere, position median 0.032 texel, normal median 0.85°).
const MISMATCH_BOUND: f64 = 0.0025;
const POSITION_MEDIAN_BOUND_TEXELS: f64 = 0.06;
const NORMAL_MEDIAN_BOUND_DEGREES: f64 = 1.5;

#[test]
fn renders_match_exact_intersections_for_all_shapes_variants_and_cameras() {
    let mut renderer = Renderer::new();
    let mut failures = Vec::new();
    println!(
        "{:<9} {:<10} {:<15} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "shape", "variant", "camera", "object", "mismatch", "pos med", "pos max", "n med °", "n p99 °"
    );
    for (shape_name, shape) in Shape::all(1.0) {
        for (variant_name, params) in variants() {
            for camera_name in CAMERAS {
                let (a, _) = measure(&mut renderer, shape, params, camera_name, Backend::Cpu);
                println!(
                    "{shape_name:<9} {variant_name:<10} {camera_name:<15} {:>7} {:>8.3}% {:>9.4} {:>9.3} {:>9.3} {:>9.2}",
                    a.object_pixels,
                    100.0 * a.mismatch_fraction(),
                    a.position_median_texels,
                    a.position_max_texels,
                    a.normal_median_degrees,
                    a.normal_p99_degrees
                );
                let ok = a.object_pixels > 100
                    && a.non_finite == 0
                    && a.mismatch_fraction() < MISMATCH_BOUND
                    && a.position_median_texels < POSITION_MEDIAN_BOUND_TEXELS
                    && a.normal_median_degrees < NORMAL_MEDIAN_BOUND_DEGREES;
                if !ok {
                    failures.push(format!("{shape_name} {variant_name} {camera_name}: {a:?}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "cases outside the bounds:\n{}", failures.join("\n"));
}

#[test]
fn repetition_matches_exact_intersections() {
    let mut renderer = Renderer::new();
    for (shape_name, shape) in [Shape::all(1.0)[0], Shape::all(1.0)[3]] {
        let params = Params { repeat: [3, 2], extension: 0.03, ..Params::default() };
        let (a, _) = measure(&mut renderer, shape, params, "oblique", Backend::Cpu);
        println!("{shape_name} 3×2: {a:?}");
        assert!(a.object_pixels > 100 && a.non_finite == 0);
        assert!(a.mismatch_fraction() < MISMATCH_BOUND, "{shape_name}: {a:?}");
        assert!(a.position_median_texels < POSITION_MEDIAN_BOUND_TEXELS, "{shape_name}: {a:?}");
        assert!(a.normal_median_degrees < NORMAL_MEDIAN_BOUND_DEGREES, "{shape_name}: {a:?}");
    }
}
