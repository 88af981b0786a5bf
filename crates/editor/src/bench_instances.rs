//! `revbump bench mesh`, second table: instances anywhere. N copies of the example at random
//! transforms (position, rotation about a random axis, uniform scale), drawn by hardware
//! instancing as N shape boxes and as N hulls (`vs_instanced`, one model matrix per instance,
//! the ray march with its depth writes) and as N lathe meshes of ½-texel silhouette error (one model matrix
//! per instance), both with a reversed-Z depth test, at 800 × 600 on the same adapter.

use anyhow::Context as _;
use glam::{Mat4, Quat, Vec3};
use renderer::gpu::{COLOUR_FORMAT, ColourDepthTarget, FrameResources, GpuContext, ViewportPipeline};
use renderer::gpu_mesh::MeshBaseline;
use renderer::{Camera, FrameSettings, FrameUniforms, Params, Quality, RenderMaps};
use wgpu::util::DeviceExt as _;

const SIZE: [u32; 2] = [800, 600];

/// A small deterministic generator (xorshift64*), so every run draws the same scene.
struct Random(u64);

impl Random {
    fn unit(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `count` model matrices spread through a cube whose side grows as ∛count (about one object
/// per 2.5³ units), and the camera that frames the cube.
pub fn random_instances(count: u32) -> (Vec<Mat4>, Camera) {
    let mut random = Random(0x9e37_79b9_7f4a_7c15);
    let side = 2.5 * (count as f32).cbrt();
    let models = (0..count)
        .map(|_| {
            let position = Vec3::new(random.unit(), random.unit(), random.unit()) * side - 0.5 * side;
            let axis = Vec3::new(random.unit() - 0.5, random.unit() - 0.5, random.unit() - 0.5)
                .try_normalize()
                .unwrap_or(Vec3::Y);
            let rotation = Quat::from_axis_angle(axis, random.unit() * std::f32::consts::TAU);
            let scale = 0.6 + 0.8 * random.unit();
            Mat4::from_scale_rotation_translation(Vec3::splat(scale), rotation, position)
        })
        .collect();
    let radius = 0.9 * side + 1.0;
    (models, Camera::framing(radius, -radius, radius))
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Times `count` instanced shape boxes, colour and depth, at [`SIZE`].
fn time_instanced_march(
    context: &GpuContext,
    pipeline: &ViewportPipeline,
    resources: &FrameResources,
    instances: &wgpu::Buffer,
    count: u32,
    frames: u32,
) -> anyhow::Result<Vec<f64>> {
    let target = ColourDepthTarget::new(&context.device, "instances", SIZE, wgpu::TextureUsages::empty());
    Ok(renderer::gpu::time_submissions(context, frames, |encoder| {
        let mut pass = target.begin_pass(encoder);
        resources.draw_instanced(&mut pass, &pipeline.pipelines, instances, count);
    })?)
}

/// Prints the instances table.
pub fn bench_instances(
    context: &GpuContext,
    maps: &RenderMaps,
    mesh: &profile_painter::contour::LatheMesh,
    quality: Quality,
    frames: u32,
) -> anyhow::Result<()> {
    let pipeline = ViewportPipeline::instanced(&context.device, COLOUR_FORMAT);
    let params = Params { bump: 0.0, ..Params::default() };
    let shape_box = maps.shape_box(&params);
    println!(
        "\nInstances anywhere: N copies at random positions, rotations and scales, hardware instancing of the shape box (12 triangles each) and of the hull ({} triangles each), per-instance matrix, against the lathe mesh ({} triangles each, per-instance matrix), reversed-Z depth test, {} × {}; {frames} rounds of one frame of each after its warm-up: times are medians over the rounds, ratios the medians of the rounds' own ratios\n",
        renderer::hull::HULL_TRIANGLES,
        mesh.indices.len() / 3,
        SIZE[0],
        SIZE[1]
    );
    println!(
        "| instances | shape boxes ms | hulls ms | lathe meshes ms | mesh / boxes | mesh / hulls | goal: mesh / boxes ≥ 2 from 100 |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---|");
    for count in [1u32, 100, 10_000] {
        let (models, camera) = random_instances(count);
        let settings = FrameSettings {
            params,
            camera,
            light: Default::default(),
            material: Default::default(),
            quality,
            size: SIZE,
            write_misses: false,
        };
        let frame = FrameUniforms::new(maps, &shape_box, &settings);
        let columns: Vec<[[f32; 4]; 4]> = models.iter().map(Mat4::to_cols_array_2d).collect();
        let instances = context.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("instances"),
            contents: bytemuck::cast_slice(&columns),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let boxes =
            FrameResources::new(context, &pipeline.layout, maps, &frame, &shape_box.with_box_proxy())?;
        let hulls = FrameResources::new(context, &pipeline.layout, maps, &frame, &shape_box)?;
        let baseline = MeshBaseline::new(
            context,
            &mesh.positions,
            &mesh.normals,
            &mesh.indices,
            &columns,
            frame.view.clip_from_object().to_cols_array_2d(),
            frame.solid.light,
        )
        .context("the lathe mesh baseline")?;
        // Rounds of one frame of each (after its own warm-up), so that each round's ratios see
        // the three at one speed of this machine, whose speed drifts between seconds.
        let (mut box_ms, mut hull_ms, mut mesh_ms) = (vec![], vec![], vec![]);
        for _ in 0..frames {
            box_ms.extend(time_instanced_march(context, &pipeline, &boxes, &instances, count, 1)?);
            hull_ms.extend(time_instanced_march(context, &pipeline, &hulls, &instances, count, 1)?);
            mesh_ms.extend(baseline.time_frames(context, SIZE, 1)?);
        }
        let ratios =
            |march: &[f64]| median(mesh_ms.iter().zip(march).map(|(mesh, march)| mesh / march).collect());
        // The goal is the issue's: N instanced shape boxes against N lathe meshes.
        let (ratio, hull_ratio) = (ratios(&box_ms), ratios(&hull_ms));
        println!(
            "| {count} | {:.2} | {:.2} | {:.2} | {ratio:.2} | {hull_ratio:.2} | {} |",
            median(box_ms),
            median(hull_ms),
            median(mesh_ms),
            if count < 100 {
                "—"
            } else if ratio >= 2.0 {
                "met"
            } else {
                "not met"
            }
        );
    }
    Ok(())
}
