//! The wgpu side (feature `gpu`): device setup, the ray-march pipeline, map textures and
//! headless offscreen rendering with AOV readback.

use std::sync::mpsc;

use profile_painter::DirtyRect;
use wgpu::util::{BufferInitDescriptor, DeviceExt as _, TextureDataOrder};

use crate::frame::{BACKGROUND_SRGB8, FrameUniforms, SolidUniforms, ViewUniforms};
use crate::hull::{HULL_TRIANGLES, HULL_VERTICES, ShapeHull};
use crate::image::RenderImage;
use crate::maps::{ReliefTexels, RenderMaps, ShapeTexels};
use crate::shader::REVOLUTION_WGSL;
use crate::solid::ShapeBox;

/// Colour target format of offscreen renders (the shader writes sRGB-encoded values itself).
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// AOV target format (two targets: hit + position, normal + steps).
pub const AOV_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Depth format (reversed Z: 1 at the near plane, 0 at infinity).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Why the GPU path could not run.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter (no GPU and no software Vulkan).
    #[error("no GPU adapter is available ({0})")]
    NoAdapter(String),
    /// The adapter refused the device.
    #[error("the GPU adapter {adapter} refused a device: {reason}")]
    NoDevice {
        /// Adapter name.
        adapter: String,
        /// wgpu's reason.
        reason: String,
    },
    /// The adapter cannot hold what the frame needs.
    #[error("the GPU adapter {adapter} cannot render this: {reason}")]
    Unsupported {
        /// Adapter name.
        adapter: String,
        /// What is missing.
        reason: String,
    },
    /// Reading the image back failed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    Readback(String),
    /// wgpu reported a validation or out-of-memory error.
    #[error("the GPU refused the work: {0}")]
    Refused(String),
}

/// Runs `work` inside validation and out-of-memory error scopes, so wgpu errors become
/// [`GpuError::Refused`] (and the caller can fall back to the CPU) instead of a panic.
fn scoped<T>(device: &wgpu::Device, work: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
    let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = work();
    let validation = pollster::block_on(validation.pop());
    let out_of_memory = pollster::block_on(out_of_memory.pop());
    if let Some(error) = validation.or(out_of_memory) {
        return Err(GpuError::Refused(error.to_string()));
    }
    result
}

/// A wgpu device and queue with the limits the renderer needs.
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What adapter it runs on.
    pub adapter_info: wgpu::AdapterInfo,
}

impl GpuContext {
    /// Opens the default adapter (honouring `WGPU_BACKEND` and friends) with its own limits.
    pub fn new() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
            .map_err(|error| GpuError::NoAdapter(error.to_string()))?;
        let adapter_info = adapter.get_info();
        let limits = adapter.limits();
        // wgpu counts an Rgba8Unorm target as 8 bytes per sample.
        let needed_bytes = 8 + 2 * 16;
        if limits.max_color_attachment_bytes_per_sample < needed_bytes {
            return Err(GpuError::Unsupported {
                adapter: adapter_info.name.clone(),
                reason: format!(
                    "it allows {} bytes of colour targets per sample, the AOV pass needs {needed_bytes}",
                    limits.max_color_attachment_bytes_per_sample
                ),
            });
        }
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("revbump"),
            required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
            required_limits: limits,
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&descriptor)).map_err(|error| {
            GpuError::NoDevice { adapter: adapter_info.name.clone(), reason: error.to_string() }
        })?;
        Ok(Self { device, queue, adapter_info })
    }

    /// A one-line description of the adapter, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter_info.name, self.adapter_info.backend, self.adapter_info.device_type
        )
    }
}

/// The ray-march pipeline for offscreen frames (colour + two AOV targets + depth).
pub struct OffscreenRenderer {
    pipelines: ProxyPipelines,
    layout: wgpu::BindGroupLayout,
}

/// One pipeline's two ways of drawing the proxy: its front faces (the eye outside the box; each
/// ray starts where it enters the proxy) and its back faces (the eye inside the box).
pub struct ProxyPipelines {
    /// Back faces culled.
    pub front_faces: wgpu::RenderPipeline,
    /// Front faces culled.
    pub back_faces: wgpu::RenderPipeline,
}

impl ProxyPipelines {
    /// The pipeline for `front_faces` ([`FrameUniforms::front_faces_drawn`]).
    pub fn pick(&self, front_faces: bool) -> &wgpu::RenderPipeline {
        if front_faces { &self.front_faces } else { &self.back_faces }
    }
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages, size: usize) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(size as u64),
        },
        count: None,
    }
}

/// The bind group layout of the ray-march shader: the view and solid uniforms, the shape map,
/// the depth map.
pub fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("revbump frame"),
        entries: &[
            uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT, size_of::<ViewUniforms>()),
            uniform_entry(1, wgpu::ShaderStages::FRAGMENT, size_of::<SolidUniforms>()),
            texture_entry(2),
            texture_entry(3),
        ],
    })
}

/// The vertex layout of the shape box: positions only (object space).
pub fn box_vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
    wgpu::VertexBufferLayout {
        array_stride: 12,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// The per-instance vertex layout of `vs_instanced`: one column-major model matrix per
/// instance (locations 1–4), applied after `view.world_from_object`.
pub fn instance_vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![1 => Float32x4, 2 => Float32x4, 3 => Float32x4, 4 => Float32x4];
    wgpu::VertexBufferLayout {
        array_stride: 64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    }
}

/// Triangles of the proxy, counter-clockwise outward, `culled` faces dropped: the front faces
/// for drawing back faces (the proxy is seen from inside as well as from outside), or the back.
pub fn proxy_primitive(culled: wgpu::Face) -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: wgpu::FrontFace::Ccw,
        cull_mode: Some(culled),
        ..Default::default()
    }
}

/// A depth attachment cleared to 0, the far plane of reversed Z, and kept.
pub fn reversed_z_depth(view: &wgpu::TextureView) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Store }),
        stencil_ops: None,
    }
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

/// Depth state: reversed Z, the shader's `frag_depth` tested and written.
pub fn depth_state() -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// GPU copies of a frame's maps, uniforms and proxy mesh, bound together.
pub struct FrameResources {
    shape: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    view_uniforms: wgpu::Buffer,
    solid_uniforms: wgpu::Buffer,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    /// Whether the last frame's eye sees the proxy from outside the box.
    front_faces: std::sync::atomic::AtomicBool,
}

/// The proxy mesh's vertices for `shape_box`.
fn proxy_vertices(shape_box: &ShapeBox) -> [[f32; 3]; HULL_VERTICES] {
    shape_box.hull.vertices().map(|v| v.to_array())
}

/// A single-level, single-sample 2-D texture of `size` texels.
pub fn texture_2d<'a>(
    label: &'a str,
    size: [u32; 2],
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::TextureDescriptor<'a> {
    wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    }
}

fn upload_texture(
    context: &GpuContext,
    label: &str,
    size: [u32; 2],
    format: wgpu::TextureFormat,
    bytes: &[u8],
) -> Result<wgpu::Texture, GpuError> {
    let largest = context.device.limits().max_texture_dimension_2d;
    if size[0] > largest || size[1] > largest {
        return Err(GpuError::Unsupported {
            adapter: context.adapter_info.name.clone(),
            reason: format!("the {label} is {} × {} texels, the adapter allows {largest}", size[0], size[1]),
        });
    }
    Ok(context.device.create_texture_with_data(
        &context.queue,
        &texture_2d(label, size, format, wgpu::TextureUsages::TEXTURE_BINDING),
        TextureDataOrder::LayerMajor,
        bytes,
    ))
}

impl FrameResources {
    /// Uploads the maps, the uniforms and the shape box.
    pub fn new(
        context: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        maps: &RenderMaps,
        frame: &FrameUniforms,
        shape_box: &ShapeBox,
    ) -> Result<Self, GpuError> {
        let shape_size = [maps.shape_domain.width, maps.shape_domain.height];
        let (shape_format, shape_bytes): (_, &[u8]) = match &maps.shape {
            ShapeTexels::Float(texels) => (wgpu::TextureFormat::Rgba32Float, bytemuck::cast_slice(texels)),
            ShapeTexels::Rgba8(texels) => (wgpu::TextureFormat::Rgba8Unorm, texels.as_flattened()),
            ShapeTexels::Half(texels) => (wgpu::TextureFormat::Rgba16Float, bytemuck::cast_slice(texels)),
        };
        let shape = upload_texture(context, "shape map", shape_size, shape_format, shape_bytes)?;
        let (relief_format, relief_bytes): (_, &[u8]) = match &maps.relief {
            ReliefTexels::Float(texels) => (wgpu::TextureFormat::Rg32Float, bytemuck::cast_slice(texels)),
            ReliefTexels::Rgba8(texels) => (wgpu::TextureFormat::Rgba8Unorm, texels.as_flattened()),
            ReliefTexels::Half(texels) => (wgpu::TextureFormat::Rg16Float, bytemuck::cast_slice(texels)),
        };
        let relief = upload_texture(context, "depth map", maps.relief_size, relief_format, relief_bytes)?;
        let device = &context.device;
        let uniform_buffer = |label, contents| {
            device.create_buffer_init(&BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            })
        };
        let frame = frame.drawing_proxy(shape_box);
        let view_uniforms = uniform_buffer("view uniforms", bytemuck::bytes_of(&frame.view));
        let solid_uniforms = uniform_buffer("solid uniforms", bytemuck::bytes_of(&frame.solid));
        let vertices = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("proxy vertices"),
            contents: bytemuck::cast_slice(&proxy_vertices(shape_box)),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        });
        let indices = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("proxy indices"),
            contents: bytemuck::cast_slice(&ShapeHull::triangles()),
            usage: wgpu::BufferUsages::INDEX,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("revbump frame"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: view_uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: solid_uniforms.as_entire_binding() },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&shape.create_view(&Default::default())),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&relief.create_view(&Default::default())),
                },
            ],
        });
        let front_faces = std::sync::atomic::AtomicBool::new(frame.front_faces_drawn());
        Ok(Self { shape, bind_group, view_uniforms, solid_uniforms, vertices, indices, front_faces })
    }

    /// Updates the uniforms and the proxy for a new frame of the same maps (the viewport does
    /// this every frame; the maps are uploaded only when they change).
    pub fn update(&self, queue: &wgpu::Queue, frame: &FrameUniforms, shape_box: &ShapeBox) {
        let frame = frame.drawing_proxy(shape_box);
        queue.write_buffer(&self.view_uniforms, 0, bytemuck::bytes_of(&frame.view));
        queue.write_buffer(&self.solid_uniforms, 0, bytemuck::bytes_of(&frame.solid));
        queue.write_buffer(&self.vertices, 0, bytemuck::cast_slice(&proxy_vertices(shape_box)));
        self.front_faces.store(frame.front_faces_drawn(), std::sync::atomic::Ordering::Relaxed);
    }

    /// Uploads the shape-map texels of `rect` (domain coordinates) from `maps` again: after
    /// [`RenderMaps::apply_patch`], only the patched texels travel to the GPU. `maps` must have
    /// the size and layout these resources were made with.
    pub fn write_shape_region(&self, queue: &wgpu::Queue, maps: &RenderMaps, rect: DirtyRect) {
        if rect.is_empty() {
            return;
        }
        let width = maps.shape_domain.width as usize;
        let start = rect.y0 as usize * width + rect.x0 as usize;
        let end = (rect.y1 as usize - 1) * width + rect.x1 as usize;
        let (bytes, texel_bytes): (&[u8], u32) = match &maps.shape {
            ShapeTexels::Float(texels) => (bytemuck::cast_slice(&texels[start..end]), 16),
            ShapeTexels::Rgba8(texels) => (texels[start..end].as_flattened(), 4),
            ShapeTexels::Half(texels) => (bytemuck::cast_slice(&texels[start..end]), 8),
        };
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.shape,
                mip_level: 0,
                origin: wgpu::Origin3d { x: rect.x0, y: rect.y0, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(width as u32 * texel_bytes),
                rows_per_image: Some(rect.height()),
            },
            wgpu::Extent3d { width: rect.width(), height: rect.height(), depth_or_array_layers: 1 },
        );
    }

    /// Records the proxy's draw into a render pass with the one of `pipelines` for how the
    /// last frame's eye sees it.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, pipelines: &ProxyPipelines) {
        pass.set_pipeline(pipelines.pick(self.front_faces.load(std::sync::atomic::Ordering::Relaxed)));
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..(HULL_TRIANGLES as u32 * 3), 0, 0..1);
    }

    /// Draws `count` instances of the proxy with `vs_instanced` pipelines, their model
    /// matrices in `instances` ([`instance_vertex_layout`]), all by the faces the frame's eye
    /// would draw of the untransformed proxy (front faces from outside: then an instance around
    /// the eye draws nothing).
    pub fn draw_instanced(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipelines: &ProxyPipelines,
        instances: &wgpu::Buffer,
        count: u32,
    ) {
        pass.set_pipeline(pipelines.pick(self.front_faces.load(std::sync::atomic::Ordering::Relaxed)));
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, instances.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..(HULL_TRIANGLES as u32 * 3), 0, 0..count);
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

/// Bytes per row of a readback buffer: padded to wgpu's 256-byte copy alignment.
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
        Self { pipelines, layout }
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

/// The editor viewport's pipeline: `fs_viewport` (colour only, misses discarded) into one
/// target of `format`, no depth, for drawing inside another render pass (egui's).
pub struct ViewportPipeline {
    /// The pipeline, both ways of drawing the proxy.
    pub pipelines: ProxyPipelines,
    /// Its bind group layout, for [`FrameResources::new`].
    pub layout: wgpu::BindGroupLayout,
}

impl ViewportPipeline {
    /// Compiles the pipeline for colour targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let (pipelines, layout) =
            build_pipelines(device, "revbump viewport", "fs_viewport", &[format], None, false);
        Self { pipelines, layout }
    }

    /// The same for instances anywhere (`vs_instanced`, [`FrameResources::draw_instanced`]),
    /// with the reversed-Z depth test so that instances hide each other.
    pub fn instanced(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let (pipelines, layout) =
            build_pipelines(device, "revbump instances", "fs_viewport", &[format], Some(depth_state()), true);
        Self { pipelines, layout }
    }
}

/// The proxy pipelines of `revolution.wgsl` with fragment entry `fragment_entry`, one colour
/// target per format (no blending), an optional depth state, and `vs_instanced` with its
/// instance buffer where `instanced`; with their bind group layout.
fn build_pipelines(
    device: &wgpu::Device,
    label: &str,
    fragment_entry: &str,
    formats: &[wgpu::TextureFormat],
    depth_stencil: Option<wgpu::DepthStencilState>,
    instanced: bool,
) -> (ProxyPipelines, wgpu::BindGroupLayout) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("revolution.wgsl"),
        source: wgpu::ShaderSource::Wgsl(REVOLUTION_WGSL.into()),
    });
    let layout = bind_group_layout(device);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let vertex_buffers = [Some(box_vertex_layout()), Some(instance_vertex_layout())];
    let targets: Vec<_> = formats
        .iter()
        .map(|&format| {
            Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })
        })
        .collect();
    let pipeline = |culled| {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(if instanced { "vs_instanced" } else { "vs_main" }),
                compilation_options: Default::default(),
                buffers: &vertex_buffers[..if instanced { 2 } else { 1 }],
            },
            primitive: proxy_primitive(culled),
            depth_stencil: depth_stencil.clone(),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment_entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    let pipelines =
        ProxyPipelines { front_faces: pipeline(wgpu::Face::Back), back_faces: pipeline(wgpu::Face::Front) };
    (pipelines, layout)
}
