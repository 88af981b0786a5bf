//! No NaN or Inf in any output over a sweep of parameters (e, b, c at 0 and at their limits, a
//! large, repetition) and cameras (far, near, inside the box, inside the solid, on the axis,
//! straight down or up the axis, grazing), on the CPU twin.

use proptest::prelude::*;
use renderer::scene::{MAX_BEVEL, MAX_BUMP, MAX_CHAMFER, MAX_EXTENSION};
use renderer::{Backend, Camera, FrameSettings, Light, Params, Quality, RenderMaps, Renderer, Stepping};

fn extreme(max: f32) -> impl Strategy<Value = f32> {
    prop_oneof![Just(0.0f32), Just(max), Just(1e-6f32), 0.0f32..max.min(2.0)]
}

fn params() -> impl Strategy<Value = Params> {
    (
        extreme(MAX_EXTENSION),
        extreme(MAX_BEVEL),
        prop_oneof![Just(None), Just(Some(0.0f32)), Just(Some(MAX_CHAMFER)), (0.0f32..1.0).prop_map(Some)],
        prop_oneof![Just(0.0f32), Just(MAX_BUMP), Just(-MAX_BUMP), -1.0f32..1.0],
        (1u32..4, 1u32..4),
    )
        .prop_map(|(extension, bevel, chamfer, bump, (nx, nz))| Params {
            extension,
            bevel,
            chamfer,
            bump,
            repeat: [nx, nz],
            relief_tiles: [3.0, 2.0],
        })
}

fn camera() -> impl Strategy<Value = Camera> {
    let point = || (-6.0f32..6.0, -3.0f32..6.0, -6.0f32..6.0).prop_map(|(x, y, z)| [x, y, z]);
    prop_oneof![
        (point(), point(), 1.0f32..170.0).prop_map(|(eye, target, fovy_degrees)| Camera {
            eye,
            target,
            fovy_degrees
        }),
        // Straight down and up the axis, and an eye on the axis.
        Just(Camera { eye: [0.0, 5.0, 0.0], target: [0.0, 0.0, 0.0], fovy_degrees: 40.0 }),
        Just(Camera { eye: [0.0, -5.0, 0.0], target: [0.0, 0.5, 0.0], fovy_degrees: 40.0 }),
        Just(Camera { eye: [0.0, 0.7, 0.0], target: [1.0, 0.7, 0.0], fovy_degrees: 90.0 }),
        // Inside the solid, and grazing the top exactly.
        Just(Camera { eye: [0.2, 0.5, 0.1], target: [0.0, 0.5, 1.0], fovy_degrees: 60.0 }),
        Just(Camera { eye: [0.0, 1.41, 6.0], target: [0.0, 1.41, 0.0], fovy_degrees: 30.0 }),
    ]
    .prop_filter("eye and target differ", |c| c.validate().is_ok())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn every_output_is_finite(
        params in params(),
        camera in camera(),
        iterations in prop_oneof![Just(1u32), Just(16), Just(128)],
        refinement in prop_oneof![Just(0u32), Just(8), Just(64)],
        paper in any::<bool>(),
        shadows in any::<bool>(),
    ) {
        let profile = profile_painter::demo::vase(32, 48).unwrap();
        let height_map = profile_painter::demo::fluted_height_map(16, 8).unwrap();
        let quality = Quality {
            iterations,
            refinement,
            stepping: if paper { Stepping::Paper } else { Stepping::Safe },
            ..Quality::default()
        };
        let maps = RenderMaps::bake(&profile, Some(&height_map), &params, quality.precision).unwrap();
        let settings = FrameSettings {
            params,
            camera,
            light: Light { shadows, ..Light::default() }, material: Default::default(),
            quality,
            size: [24, 18],
            write_misses: true,
        };
        let image = Renderer::new().render(&maps, &settings, Backend::Cpu).image;
        for (index, aov) in image.aov.iter().enumerate() {
            prop_assert!(aov.iter().all(|v| v.is_finite()), "pixel {index}: {aov:?}");
            if aov[0] != 0.0 {
                let length = (aov[4] * aov[4] + aov[5] * aov[5] + aov[6] * aov[6]).sqrt();
                prop_assert!((length - 1.0).abs() < 1e-3, "pixel {index}: normal length {length}");
            }
            prop_assert!(aov[7] <= (iterations + refinement) as f32);
        }
    }
}
