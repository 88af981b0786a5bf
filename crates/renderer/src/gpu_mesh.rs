//! The conventional baseline the ray march is compared with: an instanced triangle mesh
//! (the profile's lathe mesh, `profile_painter::contour::lathe_mesh`) drawn with a plain
//! vertex/fragment pipeline, Lambert shading, depth test, into the same colour format at the
//! same size, on the same adapter. Only timing lives here (`revbump bench mesh`).

use wgpu::util::{BufferInitDescriptor, DeviceExt as _};

use crate::gpu::{COLOUR_FORMAT, ColourDepthTarget, DEPTH_FORMAT, GpuContext, GpuError};

const MESH_WGSL: &str = r#"
struct View { clip_from_object: mat4x4<f32>, light: vec4<f32> }
@group(0) @binding(0) var<uniform> view: View;

struct Varyings { @builtin(position) clip: vec4<f32>, @location(0) normal: vec3<f32> }

@vertex
fn vs_main(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) model_x: vec4<f32>,
    @location(3) model_y: vec4<f32>,
    @location(4) model_z: vec4<f32>,
    @location(5) model_w: vec4<f32>,
) -> Varyings {
    let model = mat4x4<f32>(model_x, model_y, model_z, model_w);
    var out: Varyings;
    out.clip = view.clip_from_object * model * vec4<f32>(position, 1.0);
    out.normal = (model * vec4<f32>(normal, 0.0)).xyz;
    return out;
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let lit = max(dot(normalize(in.normal), view.light.xyz), 0.0);
    let shade = view.light.w + (1.0 - view.light.w) * lit;
    return vec4<f32>(vec3<f32>(0.8 * shade), 1.0);
}
"#;

/// A lathe mesh on the GPU with its instances' model matrices.
pub struct MeshBaseline {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    instances: wgpu::Buffer,
    index_count: u32,
    instance_count: u32,
}

impl MeshBaseline {
    /// Uploads the mesh (positions, normals, triangle indices, object space) and one model
    /// matrix per instance (column-major; rotation and uniform scale, as normals are carried
    /// by it), with the view's `clip_from_object` (reversed Z) and the light (xyz direction,
    /// w ambient).
    pub fn new(
        context: &GpuContext,
        positions: &[[f32; 3]],
        normals: &[[f32; 3]],
        indices: &[u32],
        models: &[[[f32; 4]; 4]],
        clip_from_object: [[f32; 4]; 4],
        light: [f32; 4],
    ) -> Result<Self, GpuError> {
        let device = &context.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lathe mesh"),
            source: wgpu::ShaderSource::Wgsl(MESH_WGSL.into()),
        });
        let interleaved: Vec<[f32; 6]> =
            positions.iter().zip(normals).map(|(p, n)| [p[0], p[1], p[2], n[0], n[1], n[2]]).collect();
        let vertices = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("lathe vertices"),
            contents: bytemuck::cast_slice(&interleaved),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let index_buffer = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("lathe indices"),
            contents: bytemuck::cast_slice(indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let instances = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("lathe instances"),
            contents: bytemuck::cast_slice(models),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let mut view = [0.0f32; 20];
        for (column, values) in clip_from_object.iter().enumerate() {
            view[column * 4..column * 4 + 4].copy_from_slice(values);
        }
        view[16..20].copy_from_slice(&light);
        let uniforms = device.create_buffer_init(&BufferInitDescriptor {
            label: Some("lathe view"),
            contents: bytemuck::cast_slice(&view),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lathe"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lathe"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lathe"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        const VERTEX: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        const INSTANCE: [wgpu::VertexAttribute; 4] =
            wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("lathe mesh"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 24,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &VERTEX,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &INSTANCE,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(COLOUR_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self {
            pipeline,
            bind_group,
            vertices,
            indices: index_buffer,
            instances,
            index_count: indices.len() as u32,
            instance_count: models.len() as u32,
        })
    }

    /// Draws one frame at `size` and counts the pixels the mesh covers (not the black clear):
    /// the check that the comparison times a drawn mesh.
    pub fn covered_pixels(&self, context: &GpuContext, size: [u32; 2]) -> Result<usize, GpuError> {
        let colour = self.draw(context, size, 1, wgpu::TextureUsages::COPY_SRC)?.1;
        Ok(count_lit(context, &colour, size))
    }

    /// Draws `frames` frames at `size` (after one warm-up), each submitted and waited for, and
    /// returns their wall-clock milliseconds.
    pub fn time_frames(
        &self,
        context: &GpuContext,
        size: [u32; 2],
        frames: u32,
    ) -> Result<Vec<f64>, GpuError> {
        Ok(self.draw(context, size, frames, wgpu::TextureUsages::empty())?.0)
    }

    fn draw(
        &self,
        context: &GpuContext,
        size: [u32; 2],
        frames: u32,
        extra_usage: wgpu::TextureUsages,
    ) -> Result<(Vec<f64>, wgpu::Texture), GpuError> {
        let target = ColourDepthTarget::new(&context.device, "lathe", size, extra_usage);
        let times = crate::gpu::time_submissions(context, frames, |encoder| {
            let mut pass = target.begin_pass(encoder);
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_vertex_buffer(1, self.instances.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.index_count, 0, 0..self.instance_count);
        })?;
        Ok((times, target.colour))
    }
}

/// Pixels of an RGBA8 texture (with COPY_SRC) that are not black (0 if it cannot be read).
pub fn count_lit(context: &GpuContext, texture: &wgpu::Texture, size: [u32; 2]) -> usize {
    let Ok(pixels) = crate::gpu::read_texture(context, texture, size, 4) else { return 0 };
    pixels.chunks_exact(4).filter(|p| p[0] > 0 || p[1] > 0 || p[2] > 0).count()
}
