//! The ray-march pipelines: the bind group and vertex layouts, the proxy's two cull modes,
//! the depth state, and the offscreen and viewport pipelines built from `revolution.wgsl`.

use std::collections::HashMap;
use std::sync::{Mutex, PoisonError};

use super::*;

/// One pipeline's ways of drawing the proxy: by its front faces (the eye outside the box; each
/// ray starts where it enters the proxy) or its back faces (the eye inside the box), each for
/// any [`Specialization`]. The exact, single, float-map one is compiled with the set; the others
/// on their first draw, and kept. [`Self::generic`] makes every draw use the generic shader.
pub struct ProxyPipelines {
    device: wgpu::Device,
    label: String,
    stages: ProxyStages,
    formats: Vec<wgpu::TextureFormat>,
    depth_stencil: Option<wgpu::DepthStencilState>,
    compiled: Mutex<HashMap<(bool, Specialization), wgpu::RenderPipeline>>,
    /// The specialization every draw uses, whatever it asks for ([`Self::generic`]).
    fixed: Option<Specialization>,
}

impl ProxyPipelines {
    /// The default quality's specialization: an exact float map, one copy, no self-shadows, a
    /// relief, refined hits.
    const FIRST: Specialization = Specialization {
        shape_rgba8: Some(false),
        live_clamp: Some(false),
        repeated: Some(false),
        self_shadow: Some(false),
        bumped: Some(true),
        refined: Some(true),
    };

    /// The pipeline for `front_faces` ([`FrameUniforms::front_faces_drawn`]) and
    /// `specialization`, compiled now if this is its first use.
    pub fn pick(&self, front_faces: bool, specialization: Specialization) -> wgpu::RenderPipeline {
        let specialization = self.fixed.unwrap_or(specialization);
        let mut compiled = self.compiled.lock().unwrap_or_else(PoisonError::into_inner);
        compiled
            .entry((front_faces, specialization))
            .or_insert_with(|| self.compile(front_faces, specialization))
            .clone()
    }

    /// Compiles both faces' pipelines of `specialization` ahead of their first draw (as a
    /// painting stroke's first frame would need them).
    pub fn prepare(&self, specialization: Specialization) {
        for front_faces in [true, false] {
            self.pick(front_faces, specialization);
        }
    }

    /// The same pipelines drawing with the shader as engines get it, every choice read from
    /// the uniforms at run time ([`Specialization::GENERIC`]): the reference the specialized
    /// ones are tested against.
    pub fn generic(mut self) -> Self {
        self.fixed = Some(Specialization::GENERIC);
        self.prepare(Specialization::GENERIC);
        self
    }

    fn compile(&self, front_faces: bool, specialization: Specialization) -> wgpu::RenderPipeline {
        let vertex_buffers = [Some(box_vertex_layout()), Some(instance_vertex_layout())];
        let targets: Vec<_> = self
            .formats
            .iter()
            .map(|&format| {
                Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })
            })
            .collect();
        let constants = specialization.constants();
        let compilation_options =
            wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
        let culled = if front_faces { wgpu::Face::Back } else { wgpu::Face::Front };
        let stages = &self.stages;
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&self.label),
            layout: Some(&stages.layout),
            vertex: wgpu::VertexState {
                module: &stages.module,
                entry_point: Some(if stages.instanced { "vs_instanced" } else { "vs_main" }),
                compilation_options: compilation_options.clone(),
                buffers: &vertex_buffers[..if stages.instanced { 2 } else { 1 }],
            },
            primitive: proxy_primitive(culled),
            depth_stencil: self.depth_stencil.clone(),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &stages.module,
                entry_point: Some(&stages.fragment_entry),
                compilation_options,
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        })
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
            // The vertex stage reads it for the studio ground only (`vs_ground`).
            uniform_entry(1, wgpu::ShaderStages::VERTEX_FRAGMENT, size_of::<SolidUniforms>()),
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

/// A depth attachment cleared to 0, the far plane of reversed Z, and kept.
pub fn reversed_z_depth(view: &wgpu::TextureView) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Store }),
        stencil_ops: None,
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
    /// Compiles the pipeline for colour targets of `format`, and its painting specialization
    /// (so that a stroke's first frame does not compile it).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let (pipelines, layout) =
            build_pipelines(device, "revbump viewport", "fs_viewport", &[format], None, false);
        pipelines.prepare(Specialization { live_clamp: Some(true), ..ProxyPipelines::FIRST });
        Self { pipelines, layout }
    }

    /// The same for instances anywhere (`vs_instanced`, [`FrameResources::draw_instanced`]):
    /// `fs_instances` writes each hit's depth, tested in reversed Z, so that instances hide
    /// each other by their surfaces.
    pub fn instanced(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("revolution.wgsl + instances.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{REVOLUTION_WGSL}\n{INSTANCES_WGSL}").into()),
        });
        let layout = bind_group_layout(device);
        let pipeline_layout = frame_pipeline_layout(device, "revbump instances", &layout);
        let stages = ProxyStages {
            module,
            layout: pipeline_layout,
            fragment_entry: "fs_instances".to_owned(),
            instanced: true,
        };
        let pipelines =
            build_proxy_pipelines(device, "revbump instances", stages, &[format], Some(depth_state()));
        Self { pipelines, layout }
    }
}

/// `revolution.wgsl` compiled.
fn revolution_module(device: &wgpu::Device) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("revolution.wgsl"),
        source: wgpu::ShaderSource::Wgsl(REVOLUTION_WGSL.into()),
    })
}

/// A pipeline layout of the one frame bind group, `layout` ([`bind_group_layout`]).
fn frame_pipeline_layout(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
) -> wgpu::PipelineLayout {
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    })
}

/// The studio ground under the solid (`vs_ground` of `revolution.wgsl`): six vertices from the
/// vertex index, no buffers, premultiplied-alpha blending into the colour target; drawn with a
/// frame's bind group before the solid ([`FrameResources::draw_ground`]).
pub struct GroundPipeline {
    /// The pipeline.
    pub pipeline: wgpu::RenderPipeline,
}

impl GroundPipeline {
    /// The editor viewport's: `fs_ground` into one target of `format`, no depth (the solid
    /// stands on it and is drawn after it).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, layout: &wgpu::BindGroupLayout) -> Self {
        Self::build(device, "fs_ground", &[format], None, layout)
    }

    /// The offscreen renderer's: `fs_ground_targets` into the colour and AOV targets of
    /// `formats` (only the colour blended), with the reversed-Z depth test and write, so the
    /// solid's depth write decides what is in front.
    pub fn with_targets(
        device: &wgpu::Device,
        formats: &[wgpu::TextureFormat],
        layout: &wgpu::BindGroupLayout,
    ) -> Self {
        Self::build(device, "fs_ground_targets", formats, Some(depth_state()), layout)
    }

    fn build(
        device: &wgpu::Device,
        fragment_entry: &str,
        formats: &[wgpu::TextureFormat],
        depth_stencil: Option<wgpu::DepthStencilState>,
        layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let module = revolution_module(device);
        let pipeline_layout = frame_pipeline_layout(device, "revbump ground", layout);
        let targets: Vec<_> = formats
            .iter()
            .enumerate()
            .map(|(k, &format)| {
                let blend = (k == 0).then_some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING);
                Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })
            })
            .collect();
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("revbump ground"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_ground"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                ..Default::default()
            },
            depth_stencil,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fragment_entry),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        Self { pipeline }
    }
}

/// The proxy pipelines of `revolution.wgsl` with fragment entry `fragment_entry`, one colour
/// target per format (no blending), an optional depth state, and `vs_instanced` with its
/// instance buffer where `instanced`; with their bind group layout.
pub(super) fn build_pipelines(
    device: &wgpu::Device,
    label: &str,
    fragment_entry: &str,
    formats: &[wgpu::TextureFormat],
    depth_stencil: Option<wgpu::DepthStencilState>,
    instanced: bool,
) -> (ProxyPipelines, wgpu::BindGroupLayout) {
    let module = revolution_module(device);
    let layout = bind_group_layout(device);
    let pipeline_layout = frame_pipeline_layout(device, label, &layout);
    let stages =
        ProxyStages { module, layout: pipeline_layout, fragment_entry: fragment_entry.to_owned(), instanced };
    (build_proxy_pipelines(device, label, stages, formats, depth_stencil), layout)
}

/// What a proxy pipeline runs: the compiled module and pipeline layout, the fragment entry, and
/// whether the vertex stage is `vs_instanced` (with its instance buffer) or `vs_main`.
struct ProxyStages {
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    fragment_entry: String,
    instanced: bool,
}

/// The proxy pipelines `stages` describes, one colour target per format (no blending), an
/// optional depth state; the first specialization compiled.
fn build_proxy_pipelines(
    device: &wgpu::Device,
    label: &str,
    stages: ProxyStages,
    formats: &[wgpu::TextureFormat],
    depth_stencil: Option<wgpu::DepthStencilState>,
) -> ProxyPipelines {
    let pipelines = ProxyPipelines {
        device: device.clone(),
        label: label.to_owned(),
        stages,
        formats: formats.to_vec(),
        depth_stencil,
        compiled: Mutex::default(),
        fixed: None,
    };
    pipelines.prepare(ProxyPipelines::FIRST);
    pipelines
}
