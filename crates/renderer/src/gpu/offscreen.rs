//! Headless rendering: offscreen targets, the frame-timing loop of the benchmarks, and
//! readback of the colour and AOV images.

use super::pipeline::build_pipelines;
use super::*;

/// The ray-march pipeline for offscreen frames (colour + two AOV targets + depth).
pub struct OffscreenRenderer {
    pipelines: ProxyPipelines,
    ground: GroundPipeline,
    layout: wgpu::BindGroupLayout,
}

/// A [`COLOUR_FORMAT`] target with a reversed-Z depth buffer of the same size, for timed and
/// test draws (the lathe-mesh baseline, instanced shape boxes).
pub struct ColourDepthTarget {
    /// The colour texture (`RENDER_ATTACHMENT` and the extra usages asked for).
    pub colour: wgpu::Texture,
    colour_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl ColourDepthTarget {
    /// Both textures at `size`, the colour one with `extra_usage` too (e.g. `COPY_SRC`).
    pub fn new(device: &wgpu::Device, label: &str, size: [u32; 2], extra_usage: wgpu::TextureUsages) -> Self {
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let colour = device.create_texture(&texture_2d(label, size, COLOUR_FORMAT, attachment | extra_usage));
        let depth = device.create_texture(&texture_2d(label, size, DEPTH_FORMAT, attachment));
        let colour_view = colour.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        Self { colour, colour_view, depth_view }
    }

    /// A pass into both, colour cleared to black and depth to the far plane of reversed Z.
    pub fn begin_pass<'encoder>(
        &self,
        encoder: &'encoder mut wgpu::CommandEncoder,
    ) -> wgpu::RenderPass<'encoder> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("colour and depth"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.colour_view,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
                depth_slice: None,
            })],
            depth_stencil_attachment: Some(reversed_z_depth(&self.depth_view)),
            ..Default::default()
        })
    }
}

/// Render targets of one offscreen size.
struct Targets {
    colour: wgpu::Texture,
    hit_position: wgpu::Texture,
    normal_steps: wgpu::Texture,
    depth: wgpu::Texture,
}

impl Targets {
    fn new(device: &wgpu::Device, size: [u32; 2]) -> Self {
        let texture = |label, format| {
            device.create_texture(&texture_2d(
                label,
                size,
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            ))
        };
        Self {
            colour: texture("colour", COLOUR_FORMAT),
            hit_position: texture("hit position", AOV_FORMAT),
            normal_steps: texture("normal steps", AOV_FORMAT),
            depth: texture("depth", DEPTH_FORMAT),
        }
    }
}

/// Runs `frames` frames after one warm-up: `encode` records each into a fresh encoder, which is
/// submitted and waited for. Returns every timed frame's wall-clock milliseconds (GPU work
/// included): the one timing loop of the benchmarks.
pub fn time_submissions(
    context: &GpuContext,
    frames: u32,
    mut encode: impl FnMut(&mut wgpu::CommandEncoder),
) -> Result<Vec<f64>, GpuError> {
    let mut times = Vec::with_capacity(frames as usize);
    for index in 0..=frames {
        let started = std::time::Instant::now();
        let mut encoder = context.device.create_command_encoder(&Default::default());
        encode(&mut encoder);
        context.queue.submit([encoder.finish()]);
        context
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|error| GpuError::Readback(error.to_string()))?;
        if index > 0 {
            times.push(started.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(times)
}

/// Reads `texture` (`size` texels of `texel_bytes` each, with `COPY_SRC`) back to the CPU after
/// the work already submitted, rows packed tightly (the copy's rows are padded to 256 bytes).
pub fn read_texture(
    context: &GpuContext,
    texture: &wgpu::Texture,
    size: [u32; 2],
    texel_bytes: u32,
) -> Result<Vec<u8>, GpuError> {
    let readback = |error: &dyn std::fmt::Display| GpuError::Readback(error.to_string());
    let row_bytes = padded_row_bytes(size[0], texel_bytes);
    let buffer = context.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: row_bytes as u64 * size[1] as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = context.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row_bytes),
                rows_per_image: Some(size[1]),
            },
        },
        wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
    );
    context.queue.submit([encoder.finish()]);
    let (sender, receiver) = mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |result| {
        let _ = sender.send(result);
    });
    context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| readback(&e))?;
    receiver.recv().map_err(|e| readback(&e))?.map_err(|e| readback(&e))?;
    let mapped = buffer.get_mapped_range(..).map_err(|e| readback(&e))?;
    let tight = (size[0] * texel_bytes) as usize;
    let mut packed = Vec::with_capacity(tight * size[1] as usize);
    for row in mapped.chunks_exact(row_bytes as usize) {
        packed.extend_from_slice(&row[..tight]);
    }
    drop(mapped);
    buffer.unmap();
    Ok(packed)
}

/// Bytes per row of a readback buffer: padded to wgpu's 256-byte copy alignment.
fn padded_row_bytes(width: u32, texel_bytes: u32) -> u32 {
    (width * texel_bytes).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

impl OffscreenRenderer {
    /// Compiles the ray-march pipeline.
    pub fn new(context: &GpuContext) -> Result<Self, GpuError> {
        scoped(&context.device, || Ok(Self::with_fragment(context, "fs_main")))
    }

    /// The fill-rate floor: the same box, targets and depth writes with the trivial fragment
    /// shader `fs_floor` (no march), the baseline the ray march's cost is measured against.
    pub fn fill_rate_floor(context: &GpuContext) -> Result<Self, GpuError> {
        scoped(&context.device, || Ok(Self::with_fragment(context, "fs_floor")))
    }

    /// The ray-march pipeline with the shader as engines get it: every run-time choice read
    /// from the uniforms, none fixed when the pipeline is made ([`ProxyPipelines::generic`]).
    pub fn generic(context: &GpuContext) -> Result<Self, GpuError> {
        scoped(&context.device, || {
            let Self { pipelines, ground, layout } = Self::with_fragment(context, "fs_main");
            Ok(Self { pipelines: pipelines.generic(), ground, layout })
        })
    }

    fn with_fragment(context: &GpuContext, fragment_entry: &str) -> Self {
        let targets = [COLOUR_FORMAT, AOV_FORMAT, AOV_FORMAT];
        let (pipelines, layout) = build_pipelines(
            &context.device,
            "revbump offscreen",
            fragment_entry,
            &targets,
            Some(depth_state()),
            false,
        );
        let ground = GroundPipeline::with_targets(&context.device, &targets, &layout);
        Self { pipelines, ground, layout }
    }

    fn check_size(context: &GpuContext, size: [u32; 2]) -> Result<(), GpuError> {
        let limits = context.device.limits();
        let largest = limits.max_texture_dimension_2d;
        if size[0] > largest || size[1] > largest {
            return Err(GpuError::Unsupported {
                adapter: context.adapter_info.name.clone(),
                reason: format!(
                    "the image is {} × {} pixels, the adapter allows {largest}",
                    size[0], size[1]
                ),
            });
        }
        let readback_bytes = padded_row_bytes(size[0], 16) as u64 * size[1] as u64;
        if readback_bytes > limits.max_buffer_size {
            return Err(GpuError::Unsupported {
                adapter: context.adapter_info.name.clone(),
                reason: format!(
                    "reading back {} × {} AOVs needs a {readback_bytes}-byte buffer, the adapter allows {}",
                    size[0], size[1], limits.max_buffer_size
                ),
            });
        }
        Ok(())
    }

    fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, resources: &FrameResources, targets: &Targets) {
        let background = BACKGROUND_SRGB8.map(|c| c as f64 / 255.0);
        let views = [&targets.colour, &targets.hit_position, &targets.normal_steps]
            .map(|t| t.create_view(&Default::default()));
        let clear = [
            wgpu::Color { r: background[0], g: background[1], b: background[2], a: background[3] },
            wgpu::Color::TRANSPARENT,
            wgpu::Color::TRANSPARENT,
        ];
        let attachments: Vec<_> = views
            .iter()
            .zip(clear)
            .map(|(view, clear)| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                })
            })
            .collect();
        let depth_view = targets.depth.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("revbump offscreen"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(reversed_z_depth(&depth_view)),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if resources.ground_drawn() {
            // First, with its depth: the solid's own depth write then decides what is in front.
            resources.draw_ground(&mut pass, &self.ground);
        }
        resources.draw(&mut pass, &self.pipelines);
    }

    /// Renders `frames` frames (after one warm-up) without reading back, each submitted and
    /// waited for, and returns every frame's wall-clock milliseconds (GPU work included).
    pub fn time_frames(
        &self,
        context: &GpuContext,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &ShapeBox,
        frames: u32,
    ) -> Result<Vec<f64>, GpuError> {
        let size = frame.size();
        Self::check_size(context, size)?;
        let resources = FrameResources::new(context, &self.layout, maps, frame, shape_box)?;
        let targets = Targets::new(&context.device, size);
        time_submissions(context, frames, |encoder| self.encode_pass(encoder, &resources, &targets))
    }

    /// Renders one frame offscreen and reads back the colour and AOV images. Pixels outside the
    /// box keep the background and zero AOVs. wgpu errors come back as [`GpuError::Refused`].
    pub fn render(
        &self,
        context: &GpuContext,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &ShapeBox,
    ) -> Result<RenderImage, GpuError> {
        scoped(&context.device, || self.render_unscoped(context, maps, frame, shape_box))
    }

    fn render_unscoped(
        &self,
        context: &GpuContext,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &ShapeBox,
    ) -> Result<RenderImage, GpuError> {
        let size = frame.size();
        Self::check_size(context, size)?;
        let resources = FrameResources::new(context, &self.layout, maps, frame, shape_box)?;
        let targets = Targets::new(&context.device, size);
        let mut encoder = context.device.create_command_encoder(&Default::default());
        self.encode_pass(&mut encoder, &resources, &targets);
        context.queue.submit([encoder.finish()]);
        let mut rows: Vec<Vec<u8>> = Vec::with_capacity(3);
        for (texture, texel_bytes) in
            [(&targets.colour, 4), (&targets.hit_position, 16), (&targets.normal_steps, 16)]
        {
            rows.push(read_texture(context, texture, size, texel_bytes)?);
        }
        let mut image = RenderImage::new(size[0], size[1]);
        for (pixel, rgba) in image.colour.iter_mut().zip(rows[0].chunks_exact(4)) {
            pixel.copy_from_slice(rgba);
        }
        // Copied into f32 vectors: the byte vectors need not be aligned for f32.
        let hit_position: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&rows[1]);
        let normal_steps: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&rows[2]);
        for ((aov, a), b) in image.aov.iter_mut().zip(&hit_position).zip(&normal_steps) {
            *aov = [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]];
        }
        Ok(image)
    }
}
