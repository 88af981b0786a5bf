//! The shader fed as an engine feeds it (CONTRACT §5): its own model, view and projection
//! matrices. On lavapipe and on the CPU twin:
//! - an orthographic camera: GPU = CPU, and every hit lies on its pixel's ray (parallel rays
//!   through the pixel centres);
//! - a model transform (translation, rotation, non-uniform scale) gives the same picture as
//!   moving the camera the other way, in the same object-space hit points.
//!
//! Needs an adapter (lavapipe in CI): without one it fails, as `gpu_vs_cpu` does.

use glam::{Mat4, Quat, Vec3, Vec4, Vec4Swizzles};
use renderer::{
    Backend, DepthRange, FrameSettings, FrameUniforms, RenderImage, RenderMaps, Renderer, SolidUniforms,
    ViewUniforms,
};

const SIZE: [u32; 2] = [200, 160];

struct Scene {
    project: projects::Project,
    maps: RenderMaps,
}

fn scene() -> Scene {
    let project = projects::Project::example();
    let maps = RenderMaps::bake(
        &project.profile,
        project.height_map.as_ref(),
        &project.params,
        project.quality.precision,
    )
    .unwrap();
    Scene { project, maps }
}

fn frame(
    scene: &Scene,
    world_from_object: Mat4,
    view_from_world: Mat4,
    clip_from_view: Mat4,
) -> FrameUniforms {
    let shape_box = scene.maps.shape_box(&scene.project.params);
    let settings = FrameSettings {
        params: scene.project.params,
        camera: scene.project.camera,
        light: scene.project.light,
        material: scene.project.material,
        quality: scene.project.quality,
        size: SIZE,
        write_misses: true,
    };
    FrameUniforms {
        view: ViewUniforms::new(
            world_from_object,
            view_from_world,
            clip_from_view,
            SIZE,
            DepthRange::ZeroToOne,
        ),
        solid: SolidUniforms::new(&scene.maps, &shape_box, &settings),
    }
}

fn render(renderer: &mut Renderer, scene: &Scene, frame: &FrameUniforms, backend: Backend) -> RenderImage {
    let shape_box = scene.maps.shape_box(&scene.project.params);
    let outcome = renderer.render_frame(&scene.maps, frame, &shape_box, backend);
    if backend == Backend::Gpu && outcome.backend != Backend::Gpu {
        panic!("no GPU adapter ({:?}): install mesa-vulkan-drivers", outcome.fallback_reason);
    }
    outcome.image
}

/// Mask agreement and the mean distance between hit points (object units) where both hit.
fn agreement(a: &RenderImage, b: &RenderImage) -> (f64, f64, usize) {
    let (mut agree, mut both, mut distance) = (0usize, 0usize, 0.0f64);
    for (x, y) in a.aov.iter().zip(&b.aov) {
        let (hx, hy) = (x[0] != 0.0, y[0] != 0.0);
        agree += (hx == hy) as usize;
        if hx && hy {
            both += 1;
            distance += (1..4).map(|k| (x[k] as f64 - y[k] as f64).powi(2)).sum::<f64>().sqrt();
        }
    }
    (agree as f64 / a.aov.len() as f64, distance / both.max(1) as f64, both)
}

fn look_at(eye: Vec3, target: Vec3) -> Mat4 {
    renderer::frame::view_from_camera(&renderer::Camera {
        eye: eye.to_array(),
        target: target.to_array(),
        fovy_degrees: 40.0,
    })
}

/// An orthographic projection, reversed depth (near → 1, far → 0), NDC z ∈ [0, 1].
fn orthographic_reversed(half_width: f32, half_height: f32, near: f32, far: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(1.0 / half_width, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0 / half_height, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0 / (far - near), 0.0),
        Vec4::new(0.0, 0.0, far / (far - near), 1.0),
    )
}

/// A perspective projection with an infinite far plane, reversed depth (depth = near / distance).
fn perspective_reversed(fovy_radians: f32, aspect: f32, near: f32) -> Mat4 {
    let f = 1.0 / (0.5 * fovy_radians).tan();
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.0, -1.0),
        Vec4::new(0.0, 0.0, near, 0.0),
    )
}

#[test]
fn orthographic_cameras_cast_parallel_rays_through_the_pixel_centres() {
    let scene = scene();
    let texel = scene.project.profile.texel_size() as f64;
    let view_from_world = look_at(Vec3::new(3.0, 2.0, 4.0), Vec3::new(0.0, 0.7, 0.0));
    let (half_height, aspect) = (0.9f32, SIZE[0] as f32 / SIZE[1] as f32);
    // Reversed depth (near → 1), as the offscreen renderer's depth test expects.
    let clip_from_view = orthographic_reversed(half_height * aspect, half_height, 0.1, 20.0);
    let frame = frame(&scene, Mat4::IDENTITY, view_from_world, clip_from_view);
    let mut renderer = Renderer::new();
    let cpu = render(&mut renderer, &scene, &frame, Backend::Cpu);
    let gpu = render(&mut renderer, &scene, &frame, Backend::Gpu);
    let (mask, mean, both) = agreement(&gpu, &cpu);
    println!(
        "orthographic: GPU vs CPU mask {:.3} %, mean |Δp| {:.5} texel, {both} hits",
        100.0 * mask,
        mean / texel
    );
    assert!(both > 5000 && mask >= 0.995 && mean / texel < 0.1);
    // Each hit, seen from the camera, sits at its pixel centre.
    let mut worst = 0.0f32;
    for (index, aov) in cpu.aov.iter().enumerate().filter(|(_, aov)| aov[0] != 0.0) {
        let (col, row) = ((index as u32 % SIZE[0]) as f32 + 0.5, (index as u32 / SIZE[0]) as f32 + 0.5);
        let clip = clip_from_view * view_from_world * Vec4::new(aov[1], aov[2], aov[3], 1.0);
        let pixel = (clip.xy() / clip.w) * glam::Vec2::new(0.5, -0.5) + 0.5;
        let offset = pixel * glam::Vec2::new(SIZE[0] as f32, SIZE[1] as f32) - glam::Vec2::new(col, row);
        worst = worst.max(offset.length());
    }
    println!("orthographic: largest distance of a hit from its pixel centre {worst:.2e} px");
    assert!(worst < 1e-2, "an orthographic ray missed its pixel centre by {worst} px");
}

#[test]
fn a_model_transform_equals_moving_the_camera_the_other_way() {
    let scene = scene();
    let texel = scene.project.profile.texel_size() as f64;
    let world_from_object = Mat4::from_scale_rotation_translation(
        Vec3::new(1.3, 0.8, 1.1),
        Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.5, 0.2),
        Vec3::new(0.4, -0.1, -0.3),
    );
    let view_from_world = look_at(Vec3::new(2.5, 2.2, 3.4), Vec3::new(0.3, 0.4, -0.2));
    let aspect = SIZE[0] as f32 / SIZE[1] as f32;
    // An engine's usual reversed-Z perspective with an infinite far plane.
    let clip_from_view = perspective_reversed(40.0f32.to_radians(), aspect, 0.05);
    let moved = frame(&scene, world_from_object, view_from_world, clip_from_view);
    let counter = frame(&scene, Mat4::IDENTITY, view_from_world * world_from_object, clip_from_view);
    let mut renderer = Renderer::new();
    for backend in [Backend::Cpu, Backend::Gpu] {
        let a = render(&mut renderer, &scene, &moved, backend);
        let b = render(&mut renderer, &scene, &counter, backend);
        let (mask, mean, both) = agreement(&a, &b);
        println!(
            "{backend:?}: moved object vs counter-moved camera: mask {:.3} %, mean |Δp| {:.2e} texel, {both} hits",
            100.0 * mask,
            mean / texel
        );
        assert!(both > 2000 && mask >= 0.999 && mean / texel < 0.01, "{backend:?}");
    }
}

/// Renders the viewport pipeline's colour at [`SIZE`]: `instances` = `None` draws `vs_main`,
/// `Some(models)` draws `vs_instanced` with those model matrices (and a depth buffer).
fn render_colour(scene: &Scene, frame: &FrameUniforms, instances: Option<&[Mat4]>) -> Vec<u8> {
    use renderer::gpu::{COLOUR_FORMAT, FrameResources, GpuContext, ViewportPipeline, texture_2d};
    use wgpu::util::DeviceExt as _;
    let context = GpuContext::new().expect("a GPU adapter (lavapipe): install mesa-vulkan-drivers");
    let device = &context.device;
    let pipeline = match instances {
        Some(_) => ViewportPipeline::instanced(device, COLOUR_FORMAT),
        None => ViewportPipeline::new(device, COLOUR_FORMAT),
    };
    let shape_box = scene.maps.shape_box(&scene.project.params);
    let resources = FrameResources::new(&context, &pipeline.layout, &scene.maps, frame, &shape_box).unwrap();
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    let colour = device.create_texture(&texture_2d("colour", SIZE, COLOUR_FORMAT, usage));
    let depth = device.create_texture(&texture_2d("depth", SIZE, renderer::gpu::DEPTH_FORMAT, usage));
    let (colour_view, depth_view) =
        (colour.create_view(&Default::default()), depth.create_view(&Default::default()));
    let columns: Vec<[[f32; 4]; 4]> = instances.unwrap_or(&[]).iter().map(Mat4::to_cols_array_2d).collect();
    let instance_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("instances"),
        contents: bytemuck::cast_slice(if columns.is_empty() { &[[[0.0f32; 4]; 4]] } else { &columns[..] }),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("colour"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &colour_view,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
                depth_slice: None,
            })],
            depth_stencil_attachment: instances.map(|_| renderer::gpu::reversed_z_depth(&depth_view)),
            ..Default::default()
        });
        match instances {
            Some(models) => resources.draw_instanced(
                &mut pass,
                &pipeline.pipelines,
                &instance_buffer,
                models.len() as u32,
            ),
            None => resources.draw(&mut pass, &pipeline.pipelines),
        }
    }
    context.queue.submit([encoder.finish()]);
    renderer::gpu::read_texture(&context, &colour, SIZE, 4).unwrap()
}

#[test]
fn an_instance_draws_as_the_object_under_the_same_model_matrix() {
    let scene = scene();
    let model = Mat4::from_scale_rotation_translation(
        Vec3::new(1.2, 0.9, 1.2),
        Quat::from_euler(glam::EulerRot::XYZ, -0.2, 0.7, 0.1),
        Vec3::new(-0.3, 0.2, 0.4),
    );
    let view_from_world = look_at(Vec3::new(2.6, 2.0, 3.6), Vec3::new(0.0, 0.6, 0.0));
    let clip_from_view = perspective_reversed(40.0f32.to_radians(), SIZE[0] as f32 / SIZE[1] as f32, 0.05);
    let single = render_colour(&scene, &frame(&scene, model, view_from_world, clip_from_view), None);
    let instanced = render_colour(
        &scene,
        &frame(&scene, Mat4::IDENTITY, view_from_world, clip_from_view),
        Some(&[model]),
    );
    let pixels = single.len() / 4;
    let (mut drawn, mut equal) = (0usize, 0usize);
    for (a, b) in single.chunks_exact(4).zip(instanced.chunks_exact(4)) {
        drawn += (a[3] > 0) as usize;
        equal += a.iter().zip(b).all(|(x, y)| x.abs_diff(*y) <= 1) as usize;
    }
    println!("instanced: {equal} of {pixels} pixels equal to the single object's ({drawn} drawn)");
    assert!(drawn > 2000 && equal as f64 >= 0.999 * pixels as f64);
}

/// Overlapping instances hide each other where their solids do, not where their proxies do:
/// a cluster of instances drawn together shows, at every
/// pixel, the single render of the instance whose hit the CPU twin finds nearest. The scene
/// holds pixels where the nearer proxy face belongs to the farther hit, which a depth test on
/// the proxies would get wrong.
#[test]
fn overlapping_instances_hide_each_other_by_their_hits() {
    use renderer::cpu::{CpuShader, render_cpu};
    let scene = scene();
    let view_from_world = look_at(Vec3::new(0.6, 1.8, 4.2), Vec3::new(0.0, 0.6, 0.0));
    let clip_from_view = perspective_reversed(40.0f32.to_radians(), SIZE[0] as f32 / SIZE[1] as f32, 0.05);
    let models: Vec<Mat4> = (0..6)
        .map(|k| {
            let angle = k as f32 * 1.1;
            let position = Vec3::new(0.45 * angle.cos(), 0.15 * (k % 3) as f32, 0.45 * angle.sin());
            let rotation = Quat::from_euler(glam::EulerRot::XYZ, 0.4 * (k as f32 - 2.5), 0.9 * k as f32, 0.2);
            Mat4::from_scale_rotation_translation(Vec3::splat(0.55 + 0.08 * k as f32), rotation, position)
        })
        .collect();
    let instanced =
        render_colour(&scene, &frame(&scene, Mat4::IDENTITY, view_from_world, clip_from_view), Some(&models));
    let shape_box = scene.maps.shape_box(&scene.project.params);
    // Per instance: its single GPU render, and per pixel its CPU hit's and proxy face's
    // distances along the view axis (None where it has none).
    struct Alone {
        colour: Vec<u8>,
        hit: Vec<Option<f32>>,
        face: Vec<Option<f32>>,
    }
    let alone: Vec<Alone> = models
        .iter()
        .map(|&model| {
            let frame = frame(&scene, model, view_from_world, clip_from_view);
            let colour = render_colour(&scene, &frame, None);
            let view_distance = |p: Vec3| -(view_from_world * model * p.extend(1.0)).z;
            let cpu = render_cpu(&scene.maps, &frame, &shape_box);
            let hit = cpu
                .aov
                .iter()
                .map(|a| (a[0] != 0.0).then(|| view_distance(Vec3::new(a[1], a[2], a[3]))))
                .collect();
            let shader = CpuShader::with_proxy(&frame, &scene.maps, &shape_box);
            let face = (0..(SIZE[0] * SIZE[1]) as usize)
                .map(|i| {
                    let pixel = glam::Vec2::new(
                        (i % SIZE[0] as usize) as f32 + 0.5,
                        (i / SIZE[0] as usize) as f32 + 0.5,
                    );
                    shader.proxy_point(pixel).map(view_distance)
                })
                .collect();
            Alone { colour, hit, face }
        })
        .collect();
    let (mut compared, mut equal, mut contested, mut contested_equal) = (0usize, 0usize, 0usize, 0usize);
    fn texel(a: &Alone, i: usize) -> &[u8] {
        &a.colour[4 * i..4 * i + 4]
    }
    for i in 0..(SIZE[0] * SIZE[1]) as usize {
        // Pixels where a GPU single render and the CPU twin disagree on the hit are left out.
        if alone.iter().any(|a| (texel(a, i)[3] > 0) != a.hit[i].is_some()) {
            continue;
        }
        let mut hits: Vec<(f32, usize)> =
            alone.iter().enumerate().filter_map(|(k, a)| a.hit[i].map(|d| (d, k))).collect();
        hits.sort_by(|a, b| a.0.total_cmp(&b.0));
        if hits.len() >= 2 && hits[1].0 - hits[0].0 < 1e-3 {
            continue; // a tie between two surfaces
        }
        let expected: &[u8] = match hits.first() {
            Some(&(_, k)) => texel(&alone[k], i),
            None => &[0, 0, 0, 0],
        };
        let same = instanced[4 * i..4 * i + 4].iter().zip(expected).all(|(x, y)| x.abs_diff(*y) <= 1);
        compared += 1;
        equal += same as usize;
        // Contested: of the instances hit here, the nearest proxy face is not the nearest hit's.
        let nearest_face = hits
            .iter()
            .map(|&(_, k)| (alone[k].face[i].unwrap_or(f32::INFINITY), k))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let (Some(&(_, nearest_hit)), Some((_, face_owner))) = (hits.first(), nearest_face)
            && face_owner != nearest_hit
        {
            contested += 1;
            contested_equal += same as usize;
        }
    }
    println!(
        "instances: {equal} of {compared} pixels as the nearest hit's single render; contested (the nearer proxy face is the farther hit's): {contested_equal} of {contested}"
    );
    assert!(contested > 100, "the scene must hold pixels a proxy depth test gets wrong");
    assert!(equal as f64 >= 0.998 * compared as f64 && contested_equal as f64 >= 0.99 * contested as f64);
}
