//! revbump's profile model and everything computed from it on the CPU: the coverage grid with
//! the contract's conventions, painting with undo, and baking (exact and anti-aliased Euclidean
//! distance transforms, gradients, shape and depth maps).
//!
//! No egui, eframe or wgpu here: the editor and renderer build on this crate.

pub mod bake;
pub mod contour;
pub mod coverage;
pub mod demo;
pub mod height_map;
pub mod history;
pub mod image_io;
pub mod paint;
pub mod path;
pub mod profile;
pub mod rect;
pub mod relief;
pub mod resample;
pub mod stress;

pub use height_map::HeightMap;
pub use history::Canvas;
pub use paint::{Brush, PaintMode, PaintOp};
pub use path::{PathMode, PathNode, ProfilePath};
pub use profile::{MAX_SIDE, Profile, ProfileError};
pub use rect::DirtyRect;
