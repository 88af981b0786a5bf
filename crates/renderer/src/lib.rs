//! What a revbump pixel shows. For now the scene description every other crate shares: the
//! variant parameters ([`Params`]), the [`Camera`], the [`Light`] and the [`Quality`] settings,
//! each validated against what the renderer handles. The wgpu pipeline, the WGSL shader and its
//! CPU twin build on these.
//!
//! Units follow the contract: object space, +Y up, the profile's width is 1.

pub mod scene;

pub use scene::{Camera, Light, MapPrecision, Params, Quality, SceneError, Stepping};
