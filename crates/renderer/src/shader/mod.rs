//! The one WGSL source of the renderer (its CPU twin is [`crate::cpu`]).

/// The ray-march shader: `vs_main` draws the shape box, `fs_main` marches, shades and writes
/// colour, AOVs and depth. Bindings: 0 the `View` and 1 the `Solid` uniforms
/// ([`crate::FrameUniforms`]), 2 the shape map, 3 the depth map (both read with `textureLoad`
/// and filtered in the shader, exactly as the CPU twin does). What engines get.
pub const REVOLUTION_WGSL: &str = include_str!("revolution.wgsl");

/// Instances anywhere (`fs_instances`: colour and each hit's depth), compiled after
/// [`REVOLUTION_WGSL`] whose functions it calls: the renderer's own instanced drawing
/// (`gpu::ViewportPipeline::instanced`), not part of what engines get.
pub const INSTANCES_WGSL: &str = include_str!("instances.wgsl");
