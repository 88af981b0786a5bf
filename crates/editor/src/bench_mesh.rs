//! `revbump bench mesh`: the ray-marched shape box against the equivalent lathe mesh, on the
//! same adapter, at 800 × 600, for 1, 100 and 10 000 copies of the example profile on a grid.
//!
//! The mesh is the profile's outline simplified to ½ texel and revolved with enough segments
//! that the chord sag stays within ½ texel (`profile_painter::contour::lathe_mesh`): its
//! silhouette error is at most about ½ texel, while the ray march at [`QUALITY`] measured
//! 0.008 texel median (`docs/accuracy.md`), so the comparison favours the mesh. Copies are the
//! renderer's repetition (one box, nx × nz cells) against hardware instancing of the mesh; both
//! write one colour target (the mesh also a depth buffer), neither has micro-relief. A second
//! table places the copies anywhere ([`crate::bench_instances`]).

use anyhow::Context as _;
use renderer::gpu::{COLOUR_FORMAT, FrameResources, GpuContext, ViewportPipeline, texture_2d};
use renderer::gpu_mesh::MeshBaseline;
use renderer::{FrameSettings, FrameUniforms, MapPrecision, Params, Quality, RenderMaps, Stepping};

const SIZE: [u32; 2] = [800, 600];

/// The march's quality here: 64 iterations, no refinement, safe stepping, float maps. Not the
/// measured *Balanced* preset (16 iterations), which is chosen on one object: across the
/// 100 × 100 grid a ray crosses many cells, each crossing costing a step, and 32 iterations
/// left 15 % of the mesh's pixels uncovered (38 985 of 46 154).
const QUALITY: Quality =
    Quality { iterations: 64, refinement: 0, stepping: Stepping::Safe, precision: MapPrecision::Float };

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Times the ray march through the viewport pipeline (colour only) offscreen; also returns the
/// pixels the last frame covered.
fn time_ray_march(
    context: &GpuContext,
    pipeline: &ViewportPipeline,
    resources: &FrameResources,
    frames: u32,
) -> anyhow::Result<(Vec<f64>, usize)> {
    let device = &context.device;
    let colour = device.create_texture(&texture_2d(
        "march colour",
        SIZE,
        COLOUR_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    ));
    let view = colour.create_view(&Default::default());
    let times = renderer::gpu::time_submissions(context, frames, |encoder| {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("march"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
                depth_slice: None,
            })],
            ..Default::default()
        });
        resources.draw(&mut pass, &pipeline.pipelines);
    })?;
    let covered = renderer::gpu_mesh::count_lit(context, &colour, SIZE);
    Ok((times, covered))
}

/// Runs `revbump bench mesh`.
pub fn bench_mesh(frames: u32) -> anyhow::Result<()> {
    let context = GpuContext::new().context("the mesh comparison needs a GPU adapter")?;
    let project = projects::Project::example();
    let profile = &project.profile;
    let mesh = profile_painter::contour::lathe_mesh(profile, 0.5).context("the example profile is empty")?;
    let estimate = profile_painter::contour::lathe_estimate(profile, 0.5).context("empty")?;
    let base = Params { bump: 0.0, ..Params::default() };
    let maps = RenderMaps::bake(profile, None, &base, MapPrecision::Float).context("empty")?;
    let quality = QUALITY;
    let pipeline = ViewportPipeline::new(&context.device, COLOUR_FORMAT);
    println!("adapter: {}", context.describe());
    println!(
        "example profile {} × {}; lathe mesh at ½-texel silhouette error: {} segments around × {} profile segments = {} triangles per copy; ray march: {} iterations + {} bisection steps; {} × {}, median of {frames} frames\n",
        profile.width(),
        profile.height(),
        estimate.segments_around,
        estimate.profile_segments,
        mesh.indices.len() / 3,
        quality.iterations,
        quality.refinement,
        SIZE[0],
        SIZE[1]
    );
    println!(
        "| copies | ray march: triangles | ray march ms | lathe mesh: triangles | lathe mesh ms | mesh / march | pixels covered (march / mesh) |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for copies_per_side in [1u32, 10, 100] {
        let params = Params { repeat: [copies_per_side, copies_per_side], ..base };
        let shape_box = maps.shape_box(&params);
        let camera =
            renderer::Camera::framing(shape_box.max.x.max(shape_box.max.z), shape_box.min.y, shape_box.max.y);
        let settings = FrameSettings {
            params,
            camera,
            light: project.light,
            material: project.material,
            quality,
            size: SIZE,
            write_misses: false,
        };
        let frame = FrameUniforms::new(&maps, &shape_box, &settings);
        let resources = FrameResources::new(&context, &pipeline.layout, &maps, &frame, &shape_box)?;
        let (march_times, march_pixels) = time_ray_march(&context, &pipeline, &resources, frames)?;
        let march_ms = median(march_times);

        // The copies' centres: the repetition grid of pitch 2 R_max, centred on the axis.
        let radius = shape_box.cell_radius;
        let k = copies_per_side as i64;
        let models: Vec<[[f32; 4]; 4]> = (0..k)
            .flat_map(|i| (0..k).map(move |j| (i, j)))
            .map(|(i, j)| {
                let offset =
                    glam::Vec3::new(radius * (2 * i + 1 - k) as f32, 0.0, radius * (2 * j + 1 - k) as f32);
                glam::Mat4::from_translation(offset).to_cols_array_2d()
            })
            .collect();
        let baseline = MeshBaseline::new(
            &context,
            &mesh.positions,
            &mesh.normals,
            &mesh.indices,
            &models,
            frame.view.clip_from_object().to_cols_array_2d(),
            frame.solid.light,
        )?;
        let mesh_ms = median(baseline.time_frames(&context, SIZE, frames)?);
        let mesh_pixels = baseline.covered_pixels(&context, SIZE)?;
        let copies = (copies_per_side * copies_per_side) as u64;
        println!(
            "| {copies} | {} | {march_ms:.2} | {} | {mesh_ms:.2} | {:.2} | {march_pixels} / {mesh_pixels} |",
            renderer::hull::HULL_TRIANGLES,
            copies * (mesh.indices.len() / 3) as u64,
            mesh_ms / march_ms
        );
    }
    crate::bench_instances::bench_instances(&context, &maps, &mesh, quality, frames)
}
