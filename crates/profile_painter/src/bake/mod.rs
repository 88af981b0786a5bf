//! Baking: from the painted profile and height map to the maps the renderer samples.

mod build;
mod delaunay;
pub mod depth;
mod edge_search;
pub mod edt;
mod far_sites;
pub mod pack;
#[cfg(test)]
mod reference;
pub mod shape;
mod sites;
mod texel;
mod transform;

pub use depth::{DepthMap, DepthMapRgba8, bake_depth_map};
pub use pack::ShapeMapRgba8;
pub use shape::{BakeTimings, MapDomain, ShapeBakeOptions, ShapeBaker, ShapeMap, bake_shape_map};
pub use sites::edge_offset;
