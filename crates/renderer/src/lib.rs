//! What a revbump pixel shows: the scene description every other crate shares (variant
//! parameters, camera, light, quality), the tight shape box, the one WGSL ray-march shader and
//! its CPU twin, and behind the default `gpu` feature the wgpu pipeline with headless offscreen
//! rendering.
//!
//! Units follow the contract: object space, +Y up, the profile's width is 1.

pub mod analytic;
pub mod cpu;
pub mod environment;
pub mod fit;
pub mod frame;
#[cfg(feature = "gpu")]
pub mod gpu;
#[cfg(feature = "gpu")]
pub mod gpu_mesh;
#[cfg(feature = "gpu")]
pub mod gpu_preview;
pub mod hull;
pub mod image;
pub mod live;
pub mod maps;
pub mod presets;
pub mod render;
pub mod scene;
pub mod shader;
pub mod solid;

pub use frame::{CameraBasis, DepthRange, FrameSettings, FrameUniforms, SolidUniforms, ViewUniforms};
pub use hull::ShapeHull;
pub use image::RenderImage;
pub use maps::RenderMaps;
pub use render::{Backend, RenderOutcome, Renderer};
pub use scene::{Camera, Light, MapPrecision, Material, Params, Quality, SceneError, Stepping};
pub use solid::{ShapeBox, SolidExtent};
