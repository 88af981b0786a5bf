//! A frame's GPU copies: the maps as textures, the uniform buffers and the proxy mesh, bound
//! together; updated per frame, patched per stroke step.

use super::*;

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
    /// Whether the frame draws the studio ground (`Solid.material.z`).
    ground: std::sync::atomic::AtomicBool,
    /// The pipeline specialization of the last frame's uniforms ([`Specialization::code`]).
    specialization: std::sync::atomic::AtomicU16,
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
        let ground = std::sync::atomic::AtomicBool::new(frame.ground_drawn());
        let specialization = std::sync::atomic::AtomicU16::new(Specialization::of(&frame.solid).code());
        Ok(Self {
            shape,
            bind_group,
            view_uniforms,
            solid_uniforms,
            vertices,
            indices,
            front_faces,
            ground,
            specialization,
        })
    }

    /// Updates the uniforms and the proxy for a new frame of the same maps (the viewport does
    /// this every frame; the maps are uploaded only when they change).
    pub fn update(&self, queue: &wgpu::Queue, frame: &FrameUniforms, shape_box: &ShapeBox) {
        let frame = frame.drawing_proxy(shape_box);
        queue.write_buffer(&self.view_uniforms, 0, bytemuck::bytes_of(&frame.view));
        queue.write_buffer(&self.solid_uniforms, 0, bytemuck::bytes_of(&frame.solid));
        queue.write_buffer(&self.vertices, 0, bytemuck::cast_slice(&proxy_vertices(shape_box)));
        self.front_faces.store(frame.front_faces_drawn(), std::sync::atomic::Ordering::Relaxed);
        self.ground.store(frame.ground_drawn(), std::sync::atomic::Ordering::Relaxed);
        self.specialization
            .store(Specialization::of(&frame.solid).code(), std::sync::atomic::Ordering::Relaxed);
    }

    /// The pipeline of `pipelines` for the last frame written: the faces its eye draws, the
    /// choices its uniforms make.
    fn pipeline(&self, pipelines: &ProxyPipelines) -> wgpu::RenderPipeline {
        let specialization =
            Specialization::from_code(self.specialization.load(std::sync::atomic::Ordering::Relaxed));
        pipelines.pick(self.front_faces.load(std::sync::atomic::Ordering::Relaxed), specialization)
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
        pass.set_pipeline(&self.pipeline(pipelines));
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..(HULL_TRIANGLES as u32 * 3), 0, 0..1);
    }

    /// Whether the frame last written asks for the studio ground.
    pub fn ground_drawn(&self) -> bool {
        self.ground.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Draws the studio ground of this frame ([`GroundPipeline`]), before the solid.
    pub fn draw_ground(&self, pass: &mut wgpu::RenderPass<'_>, ground: &GroundPipeline) {
        pass.set_pipeline(&ground.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..6, 0..1);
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
        pass.set_pipeline(&self.pipeline(pipelines));
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, instances.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..(HULL_TRIANGLES as u32 * 3), 0, 0..count);
    }
}
