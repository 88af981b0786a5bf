//! The wgpu side (feature `gpu`): device setup and errors here; the ray-march pipelines in
//! `pipeline.rs`, the run-time choices each fixes in `specialization.rs`; a frame's textures,
//! uniforms and proxy mesh in `resources.rs`; headless offscreen rendering, frame timing and
//! AOV readback in `offscreen.rs`.

use std::sync::mpsc;

use profile_painter::DirtyRect;
use wgpu::util::{BufferInitDescriptor, DeviceExt as _, TextureDataOrder};

use crate::frame::{BACKGROUND_SRGB8, FrameUniforms, SolidUniforms, ViewUniforms};
use crate::hull::{HULL_TRIANGLES, HULL_VERTICES, ShapeHull};
use crate::image::RenderImage;
use crate::maps::{ReliefTexels, RenderMaps, ShapeTexels};
use crate::shader::{INSTANCES_WGSL, REVOLUTION_WGSL};
use crate::solid::ShapeBox;

mod offscreen;
mod pipeline;
mod resources;
mod specialization;

pub use offscreen::{ColourDepthTarget, OffscreenRenderer, read_texture, time_submissions};
pub use pipeline::{
    GroundPipeline, ProxyPipelines, ViewportPipeline, bind_group_layout, box_vertex_layout, depth_state,
    instance_vertex_layout, proxy_primitive, reversed_z_depth,
};
pub use resources::{FrameResources, texture_2d};
pub use specialization::Specialization;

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
