//! The WGSL shader on a real wgpu adapter (lavapipe in CI) against its CPU twin: hit masks
//! agree on ≥ 99.5 % of pixels and hit points differ by < 0.1 texel on average, for every
//! variant, repetition, both map layouts, both stepping rules, the bump, and the camera inside
//! the box.
//!
//! This test needs an adapter: without one it fails (it is never skipped silently). Set
//! `REVBUMP_ALLOW_NO_GPU=1` to let it pass with a loud note on a machine without Vulkan.

use renderer::{
    Backend, Camera, FrameSettings, Light, MapPrecision, Params, Quality, RenderMaps, Renderer, Stepping,
};

const SIZE: [u32; 2] = [200, 150];

/// The largest angle between the GPU's and the CPU's normal at a pixel both hit (degrees).
const NORMAL_ANGLE_BOUND_DEGREES: f64 = 0.8;

struct Case {
    name: &'static str,
    params: Params,
    quality: Quality,
    camera: Option<Camera>,
    shadows: bool,
    /// The studio ground drawn under the solid.
    ground: bool,
    /// The maps read clamped to ±band texels, as while painting.
    band: Option<f32>,
}

fn cases() -> Vec<Case> {
    let base = Params { bump: 0.01, ..Params::default() };
    let quality = Quality::default();
    let case = |name, params, quality| Case {
        name,
        params,
        quality,
        camera: None,
        shadows: false,
        ground: false,
        band: None,
    };
    vec![
        case("basic + bump", base, quality),
        case("extended", Params { extension: 0.05, ..base }, quality),
        case("beveled", Params { bevel: 0.3, ..base }, quality),
        case("chamfered", Params { bevel: 0.6, chamfer: Some(0.1), ..base }, quality),
        case("repeated 3×2", Params { repeat: [3, 2], ..base }, quality),
        case(
            "rgba8 maps",
            Params { extension: 0.02, ..base },
            Quality { precision: MapPrecision::Rgba8, ..quality },
        ),
        case(
            "half-float maps",
            Params { bevel: 0.2, ..base },
            Quality { precision: MapPrecision::Half, ..quality },
        ),
        case(
            "paper stepping",
            Params { bevel: 0.5, ..base },
            Quality { stepping: Stepping::Paper, ..quality },
        ),
        Case { shadows: true, ..case("soft shadows", Params { bevel: 0.2, ..base }, quality) },
        Case {
            shadows: true,
            ground: true,
            ..case("studio ground", Params { extension: 0.02, ..base }, quality)
        },
        Case {
            camera: Some(Camera { eye: [0.6, 1.25, 0.5], target: [0.0, 0.6, 0.0], fovy_degrees: 80.0 }),
            ..case("camera inside the box", base, quality)
        },
        Case {
            camera: Some(Camera { eye: [0.0, 4.0, 0.0], target: [0.0, 0.5, 0.0], fovy_degrees: 40.0 }),
            ..case("down the axis", base, quality)
        },
        Case {
            band: Some(16.0),
            ..case("read clamped (painting)", Params { extension: 0.02, ..base }, quality)
        },
    ]
}

#[test]
fn gpu_matches_cpu_twin() {
    let project = projects::Project::example();
    let mut renderer = Renderer::new();
    let texel = project.profile.texel_size() as f64;
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for case in cases() {
        let mut maps = RenderMaps::bake(
            &project.profile,
            project.height_map.as_ref(),
            &case.params,
            case.quality.precision,
        )
        .unwrap();
        maps.live_band_texels = case.band;
        if case.band.is_some() {
            // Sites changed in a rectangle across the profile's edge: clamped to the band near
            // it, to the distance from it beyond.
            let (width, height) = (maps.shape_domain.width, maps.shape_domain.height);
            maps.live_changed =
                profile_painter::DirtyRect { x0: width / 4, y0: height / 3, x1: width / 2, y1: height / 2 };
        }
        let settings = FrameSettings {
            params: case.params,
            camera: case.camera.unwrap_or(project.camera),
            light: Light { shadows: case.shadows, ground: case.ground, ..project.light },
            material: project.material,
            quality: case.quality,
            size: SIZE,
            write_misses: true,
        };
        let gpu = renderer.render(&maps, &settings, Backend::Gpu);
        if gpu.backend != Backend::Gpu {
            let reason = gpu.fallback_reason.unwrap_or_default();
            if std::env::var_os("REVBUMP_ALLOW_NO_GPU").is_some() {
                eprintln!(
                    "!!! GPU vs CPU NOT TESTED: no GPU adapter ({reason}); REVBUMP_ALLOW_NO_GPU is set"
                );
                return;
            }
            panic!("no GPU adapter ({reason}): install mesa-vulkan-drivers, or set REVBUMP_ALLOW_NO_GPU=1");
        }
        let cpu = renderer.render(&maps, &settings, Backend::Cpu);
        let (gpu, cpu) = (&gpu.image, &cpu.image);
        let pixels = gpu.aov.len();
        let mut agree = 0usize;
        let mut both = 0usize;
        let mut position_sum = 0.0f64;
        let mut normal_angle_max = 0.0f64;
        let mut colour_diff_max = 0u8;
        // Pixels neither hits: the background, or the studio ground.
        let (mut ground_pixels, mut ground_off) = (0usize, 0usize);
        let background = renderer::frame::BACKGROUND_SRGB8;
        for ((g, c), (gc, cc)) in gpu.aov.iter().zip(&cpu.aov).zip(gpu.colour.iter().zip(&cpu.colour)) {
            let (gh, ch) = (g[0] != 0.0, c[0] != 0.0);
            if gh == ch {
                agree += 1;
            }
            if gh && ch {
                both += 1;
                let d: f64 = (1..4).map(|k| (g[k] as f64 - c[k] as f64).powi(2)).sum::<f64>().sqrt();
                position_sum += d / texel;
                let dot: f64 = (4..7).map(|k| g[k] as f64 * c[k] as f64).sum();
                normal_angle_max = normal_angle_max.max(dot.clamp(-1.0, 1.0).acos().to_degrees());
                for k in 0..4 {
                    colour_diff_max = colour_diff_max.max(gc[k].abs_diff(cc[k]));
                }
            }
            if !gh && !ch {
                ground_pixels += usize::from(*cc != background);
                ground_off += usize::from((0..4).any(|k| gc[k].abs_diff(cc[k]) > 6));
            }
        }
        let agreement = agree as f64 / pixels as f64;
        let mean_position = position_sum / both.max(1) as f64;
        report.push(format!(
            "{:<22} hits {:>6}  mask agreement {:>8.4}%  mean |Δp| {:.5} texel  max normal angle {:.3}°  max |Δcolour| {}  ground pixels {} (|Δcolour| > 6: {})",
            case.name,
            cpu.hit_count(),
            100.0 * agreement,
            mean_position,
            normal_angle_max,
            colour_diff_max,
            ground_pixels,
            ground_off
        ));
        // Bounds about 2 × the largest figures measured on lavapipe (mask 100 %, mean |Δp|
        // 0.00053 texel, normal 0.4°, colour 5 / 255): a regression of either side fails.
        if both < 1000
            || agreement < 0.9999
            || mean_position >= 0.001
            || normal_angle_max >= NORMAL_ANGLE_BOUND_DEGREES
            || colour_diff_max > 10
            || ground_off * 1000 > pixels
            || case.ground != (ground_pixels * 10 > pixels)
        {
            failures.push(case.name);
        }
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "GPU and CPU disagree on {failures:?}:\n{}", report.join("\n"));
}
