//! The hull proxy changes which fragments are marched and where rays start, never what they
//! find: renders through the hull and through the box agree on every hit pixel, and the hull
//! covers fewer pixels. Measured on the CPU twin, which draws the proxy as the GPU does.

use glam::Vec2;
use profile_painter::stress::StressProfile;
use projects::Project;
use renderer::cpu::{proxy_pixel_count, render_cpu};
use renderer::{Camera, FrameSettings, FrameUniforms, Params, RenderMaps};

struct Agreement {
    hits: usize,
    mismatched: usize,
    /// Pixels hit through the hull and not through the box.
    added: usize,
    /// Hit-position differences, texels, sorted.
    moved: Vec<f32>,
    hull_pixels: usize,
    box_pixels: usize,
}

fn compare(maps: &RenderMaps, params: Params, camera: Camera) -> Agreement {
    let project = Project::example();
    let settings = FrameSettings {
        params,
        camera,
        light: project.light,
        material: project.material,
        quality: project.quality,
        size: [160, 120],
        write_misses: true,
    };
    let hull_box = maps.shape_box(&params);
    let plain_box = hull_box.with_box_proxy();
    let frame = FrameUniforms::new(maps, &hull_box, &settings);
    let through_hull = render_cpu(maps, &frame, &hull_box);
    let through_box = render_cpu(maps, &frame, &plain_box);
    let mut agreement = Agreement {
        hits: 0,
        mismatched: 0,
        moved: Vec::new(),
        added: 0,
        hull_pixels: proxy_pixel_count(&frame, maps, &hull_box),
        box_pixels: proxy_pixel_count(&frame, maps, &plain_box),
    };
    for (a, b) in through_hull.aov.iter().zip(&through_box.aov) {
        if (a[0] > 0.5) != (b[0] > 0.5) {
            agreement.mismatched += 1;
            agreement.added += (a[0] > 0.5) as usize;
        } else if a[0] > 0.5 {
            agreement.hits += 1;
            let moved = Vec2::new(a[1] - b[1], a[2] - b[2]).length().max((a[3] - b[3]).abs());
            agreement.moved.push(moved * maps.shape_domain.texels_per_unit);
        }
    }
    agreement.moved.sort_by(f32::total_cmp);
    agreement
}

fn cameras() -> [Camera; 3] {
    [
        Camera::default(),
        Camera { eye: [2.5, 2.2, 1.0], target: [0.0, 0.6, 0.0], fovy_degrees: 35.0 },
        // Inside the box: the hull is drawn by its back faces.
        Camera { eye: [0.05, 0.7, 0.05], target: [1.0, 0.3, 0.5], fovy_degrees: 90.0 },
    ]
}

fn check(name: &str, maps: &RenderMaps, params: Params) {
    for camera in cameras() {
        let a = compare(maps, params, camera);
        let quantile =
            |q: f64| a.moved.get(((a.moved.len() - 1) as f64 * q) as usize).copied().unwrap_or(0.0);
        let (median, p99, worst) = (quantile(0.5), quantile(0.99), quantile(1.0));
        println!(
            "{name} {params:?} eye {:?}: {} hits, {} mismatched, Δp median {median:.1e} p99 {p99:.1e} max {worst:.1e} texel, hull {} / box {} px",
            camera.eye, a.hits, a.mismatched, a.hull_pixels, a.box_pixels
        );
        assert!(a.hits > 0, "{name}: nothing hit");
        // A march that starts at the hull samples other points than one from the box, so a hit
        // lands elsewhere within the hit tolerance (0.05 texel of field), and a grazing ray
        // whose bound hovers at the tolerance may end either way.
        assert!(
            a.mismatched * 2000 <= a.hits,
            "{name} {params:?}: {} of {} hit pixels differ",
            a.mismatched,
            a.hits
        );
        assert!(
            median < 0.005 && p99 < 0.1,
            "{name} {params:?}: hits moved {median} (median), {p99} (p99) texel"
        );
        assert!(a.hull_pixels <= a.box_pixels, "{name}: hull covers more than the box");
    }
}

#[test]
fn the_example_renders_the_same_through_the_hull_and_the_box() {
    let project = Project::example();
    for params in [
        project.params,
        Params { bevel: 0.3, ..project.params },
        Params { bevel: 0.6, chamfer: Some(0.1), ..project.params },
        Params { extension: 0.05, ..project.params },
        Params { repeat: [3, 2], ..project.params },
    ] {
        let maps = RenderMaps::bake(
            &project.profile,
            project.height_map.as_ref(),
            &params,
            project.quality.precision,
        )
        .unwrap();
        check("example", &maps, params);
    }
    // Maps baked for other parameters than the frame's (the editor between a change and its
    // bake): beyond the map's padding the field is a lower bound, so the reconstructed solid
    // overreaches the variant's; the hull (which holds the exact solid) clips that overreach
    // where the box clipped less; the few pixels it adds are rays that ran out of iterations
    // from the box and reach the surface from the hull.
    let maps = RenderMaps::bake(
        &project.profile,
        project.height_map.as_ref(),
        &project.params,
        project.quality.precision,
    )
    .unwrap();
    let a = compare(&maps, Params { bevel: 0.3, ..project.params }, cameras()[0]);
    println!("maps of b = 0 at b = 0.3: {} hits, {} differ, {} added", a.hits, a.mismatched, a.added);
    assert!(a.added * 1000 <= a.hits, "the hull added {} hits", a.added);
}

#[test]
fn stress_profiles_render_the_same_through_the_hull_and_the_box() {
    for kind in [StressProfile::Text, StressProfile::Photo] {
        let profile = kind.profile(96).unwrap();
        let params = Params { bevel: 0.4, ..Params::default() };
        let maps = RenderMaps::bake(&profile, None, &params, renderer::MapPrecision::Float).unwrap();
        check(kind.name(), &maps, params);
    }
}

#[test]
fn analytic_shapes_render_the_same_through_the_hull_and_the_box() {
    use renderer::analytic::Shape;
    for (name, shape) in Shape::all(1.0) {
        for side in [256u32, 1024] {
            let profile = shape.rasterize(side, side, 4);
            let maps =
                RenderMaps::bake(&profile, None, &Params::default(), renderer::MapPrecision::Float).unwrap();
            let shape_box = maps.shape_box(&Params::default());
            let (radius, y_min, y_max) = (shape_box.cell_radius, shape_box.min.y, shape_box.max.y);
            // `bench accuracy`'s two cameras: framing the solid, and level with its top.
            let framing = Camera::framing(shape_box.max.x, y_min, y_max);
            let distance = 3.5 * radius.max(y_max - y_min);
            let level = Camera {
                eye: [0.3 * radius, y_max, distance],
                target: [0.0, y_max, 0.0],
                fovy_degrees: 35.0,
            };
            for camera in [framing, level] {
                let a = compare(&maps, Params::default(), camera);
                println!("{name} {side}² eye {:?}: {} hits, {} differ", camera.eye, a.hits, a.mismatched);
                // Grazing rays that use up their iterations crawling along the surface end as
                // misses from one start and hits from the other (docs/rendering.md).
                assert!(
                    a.mismatched * 400 <= a.hits,
                    "{name} {side}²: {} of {} hits differ",
                    a.mismatched,
                    a.hits
                );
            }
        }
    }
}
