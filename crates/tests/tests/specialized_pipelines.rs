//! The renderer's specialized pipelines (`renderer::gpu::Specialization`: the RGBA8 decode,
//! the painting clamp, the repetition, the self-shadows, the relief and the refinement fixed
//! when the pipeline is made) against the shader as engines get it (every choice read from the
//! uniforms at run time), on a real adapter (lavapipe in CI): the same hits, points, normals
//! and colours, for each choice taken and not taken. Dropping a path that a frame takes, or taking one it does not, fails here.
//!
//! This test needs an adapter: without one it fails (it is never skipped silently).

use renderer::gpu::{GpuContext, OffscreenRenderer};
use renderer::{FrameSettings, FrameUniforms, Light, MapPrecision, Params, Quality, RenderMaps};

const SIZE: [u32; 2] = [160, 120];

#[test]
fn specialized_pipelines_render_what_the_generic_shader_renders() {
    let project = projects::Project::example();
    let context = GpuContext::new().expect("a GPU adapter (lavapipe): install mesa-vulkan-drivers");
    let specialized = OffscreenRenderer::new(&context).unwrap();
    let generic = OffscreenRenderer::generic(&context).unwrap();
    let base = Params { bump: 0.01, ..Params::default() };
    let quality = Quality::default();
    let rgba8 = Quality { precision: MapPrecision::Rgba8, ..quality };
    // Name, parameters, quality, painting band (texels), self-shadows.
    let cases = [
        ("float maps, one copy", base, quality, None, false),
        ("rgba8 maps", base, rgba8, None, false),
        ("half-float maps", base, Quality { precision: MapPrecision::Half, ..quality }, None, false),
        ("repeated 3×2", Params { repeat: [3, 2], ..base }, quality, None, false),
        ("read clamped (painting)", base, quality, Some(16.0), false),
        ("self-shadows", base, quality, None, true),
        ("no relief", Params { bump: 0.0, ..base }, quality, None, false),
        ("no refinement", base, Quality { refinement: 0, ..quality }, None, false),
        ("rgba8, repeated, painting", Params { repeat: [2, 2], ..base }, rgba8, Some(8.0), true),
    ];
    let texel = project.profile.texel_size();
    let mut failures = Vec::new();
    for (name, params, quality, band, shadows) in cases {
        let mut maps =
            RenderMaps::bake(&project.profile, project.height_map.as_ref(), &params, quality.precision)
                .unwrap();
        maps.live_band_texels = band;
        if band.is_some() {
            let (width, height) = (maps.shape_domain.width, maps.shape_domain.height);
            maps.live_changed =
                profile_painter::DirtyRect { x0: width / 4, y0: height / 3, x1: width / 2, y1: height / 2 };
        }
        let settings = FrameSettings {
            params,
            camera: project.camera,
            light: Light { shadows, ..project.light },
            material: project.material,
            quality,
            size: SIZE,
            write_misses: true,
        };
        let shape_box = maps.shape_box(&params);
        let frame = FrameUniforms::new(&maps, &shape_box, &settings);
        let ours = specialized.render(&context, &maps, &frame, &shape_box).unwrap();
        let engines = generic.render(&context, &maps, &frame, &shape_box).unwrap();
        let (mut hits, mut mask_differs, mut identical) = (0usize, 0usize, 0usize);
        let (mut position_max, mut colour_max) = (0.0f32, 0u8);
        for ((a, b), (ca, cb)) in
            ours.aov.iter().zip(&engines.aov).zip(ours.colour.iter().zip(&engines.colour))
        {
            hits += usize::from(a[0] != 0.0);
            mask_differs += usize::from((a[0] != 0.0) != (b[0] != 0.0));
            identical += usize::from(a == b && ca == cb);
            if a[0] != 0.0 && b[0] != 0.0 {
                let d = (1..4).map(|k| (a[k] - b[k]).powi(2)).sum::<f32>().sqrt();
                position_max = position_max.max(d / texel);
            }
            for k in 0..4 {
                colour_max = colour_max.max(ca[k].abs_diff(cb[k]));
            }
        }
        println!(
            "{name:<28} hits {hits:>6}  hit masks differ at {mask_differs} px  max |Δp| {position_max:.2e} texel  max |Δcolour| {colour_max}  bit-identical {identical} of {} px",
            ours.aov.len()
        );
        // The same arithmetic either way: only the compiler's handling of the dropped branches
        // may differ, by rounding.
        if hits < 1000 || mask_differs > 0 || position_max > 1.0e-4 || colour_max > 1 {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "the specialized pipelines differ from the generic shader on {failures:?}");
}
