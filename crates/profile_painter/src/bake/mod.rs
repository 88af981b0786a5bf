//! Baking: from the painted profile and height map to the maps the renderer samples.
//!
//! # Glossary
//!
//! Texel coordinates throughout: pixel (i, j) of the padded domain spans [i, i + 1] × [j, j + 1],
//! y down, its centre at (i + ½, j + ½).
//!
//! - **site**: a pixel the profile's edge crosses, with the straight piece of edge it holds
//!   (`sites`). One per pixel at most.
//! - **foot**: a site's point on the edge: the pixel centre moved along the site's normal to
//!   the edge (or a corner site's corner). Every texel's **nearest foot** is what the Voronoi
//!   row walk finds.
//! - **segment**: a site's piece of edge, one texel long through its foot across its normal; a
//!   corner site has two **arms** instead, from its corner to its neighbours' feet.
//! - **band** ([`near_field::BAND`], 3 texels): within it a texel takes its distance to the
//!   nearest segment; beyond it (the **far field**), to its nearest foot.
//! - **stamp**: a segment writing its distance into every texel within the band of it (an 8 × 8
//!   **tile** row at a time); each texel keeps the nearest (`near_field`).
//! - **row walk**: one row of texels followed through the Voronoi cells of the feet it crosses,
//!   from the cells of the row above (`voronoi`); rows go in **row bands** of
//!   `voronoi::ROW_BAND` (32) rows, one task each.
//! - **far-field sites**: where sites are dense, those whose foot can be the nearest of a
//!   texel beyond the band; only they are triangulated (`far_sites`).
//!
//! # Modules, in the bake's order
//!
//! `sites` (detect, refine, corners) → `far_sites` (with `sampled_transform`) → `delaunay` →
//! `voronoi` (tables, rows, bounds) ‖ `near_field` (stamps) → `texel` (distance, gradient,
//! RGBA8 words), driven by `shape` ([`ShapeBaker`]). `edt` is the exact binary EDT, `depth` the depth map, `pack` the
//! RGBA8 layout, `build` the choice of the AVX2 builds of hot loops.

mod build;
mod delaunay;
pub mod depth;
pub mod edt;
mod far_sites;
mod near_field;
pub mod pack;
#[cfg(test)]
mod reference;
mod sampled_transform;
pub mod shape;
mod sites;
mod texel;
mod voronoi;

pub use depth::{DepthMap, DepthMapRgba8, bake_depth_map};
pub use pack::ShapeMapRgba8;
pub use shape::{BakeTimings, MapDomain, ShapeBakeOptions, ShapeBaker, ShapeMap, bake_shape_map};
pub use sites::edge_offset;
