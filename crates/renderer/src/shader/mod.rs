//! The one WGSL source of the renderer (its CPU twin is [`crate::cpu`]).

/// The ray-march shader: `vs_main` draws the shape box, `fs_main` marches, shades and writes
/// colour, AOVs and depth. Bindings: 0 the `Frame` uniforms ([`crate::FrameUniforms`]), 1 the
/// shape map, 2 the depth map (both read with `textureLoad` and filtered in the shader, exactly
/// as the CPU twin does).
pub const REVOLUTION_WGSL: &str = include_str!("revolution.wgsl");
