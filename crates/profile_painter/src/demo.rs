//! Built-in demonstration profiles: the example vase, the goblet's traced outline, and an
//! anti-aliased rasterizer for shapes given by an inside test (used by the example projects,
//! tests and benchmarks).

use rayon::prelude::*;

use crate::height_map::HeightMap;
use crate::path::{PathMode, PathNode, ProfilePath};
use crate::profile::{Profile, ProfileError, quantize_unit};

/// Sub-samples per axis for pixels the shape's boundary crosses.
const SUPERSAMPLE: u32 = 8;

/// Rasterizes `inside(x, y)` (texel coordinates, y down) with area anti-aliasing: a pixel whose
/// four corners and centre agree is 0 or 1, any other is supersampled 8 × 8.
pub fn rasterize(
    width: u32,
    height: u32,
    inside: impl Fn(f32, f32) -> bool + Sync,
) -> Result<Profile, ProfileError> {
    let mut profile = Profile::new(width, height)?;
    profile.coverage_mut().par_chunks_mut(width as usize).enumerate().for_each(|(j, row)| {
        let y = j as f32;
        for (i, texel) in row.iter_mut().enumerate() {
            let x = i as f32;
            let probes = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5)];
            let hits = probes.iter().filter(|(dx, dy)| inside(x + dx, y + dy)).count();
            let coverage = match hits {
                0 => 0.0,
                5 => 1.0,
                _ => {
                    let n = SUPERSAMPLE as f32;
                    let samples = (0..SUPERSAMPLE * SUPERSAMPLE)
                        .filter(|s| {
                            let (sx, sy) = ((s % SUPERSAMPLE) as f32, (s / SUPERSAMPLE) as f32);
                            inside(x + (sx + 0.5) / n, y + (sy + 0.5) / n)
                        })
                        .count();
                    samples as f32 / (n * n)
                }
            };
            *texel = quantize_unit(coverage);
        }
    });
    Ok(profile)
}

/// Radius of the example vase (object units, the profile's width is 1) at height fraction
/// `t` ∈ [0, 1] from its foot to its lip.
pub fn vase_radius(t: f32) -> f32 {
    let belly = 0.62 * (-((t - 0.36) / 0.24).powi(2)).exp();
    let lip = 0.16 * (-((t - 0.97) / 0.045).powi(2)).exp();
    let foot = if t < 0.05 { 0.48 } else { 0.0 };
    (0.2 + belly + lip).max(foot).min(0.95)
}

/// The example vase profile at `width × height` texels: the vase stands from 4 % to 96 % of
/// the image height, its radius given by [`vase_radius`].
pub fn vase(width: u32, height: u32) -> Result<Profile, ProfileError> {
    let (w, h) = (width as f32, height as f32);
    rasterize(width, height, |x, y| {
        let t = (0.96 - y / h) / 0.92;
        (0.0..=1.0).contains(&t) && x / w <= vase_radius(t)
    })
}

/// The example micro-relief: vertical flutes around the axis with a band of fine rings.
pub fn fluted_height_map(width: u32, height: u32) -> Result<HeightMap, ProfileError> {
    HeightMap::from_fn(width, height, |i, j| {
        let u = (i as f32 + 0.5) / width as f32;
        let v = (j as f32 + 0.5) / height as f32;
        let flutes = 0.5 + 0.5 * (u * std::f32::consts::TAU * 24.0).cos();
        let rings = 0.5 + 0.5 * (v * std::f32::consts::TAU * 40.0).sin();
        let band = if (0.2..0.3).contains(&v) { rings } else { flutes };
        band.clamp(0.0, 1.0)
    })
}

/// The goblet's outline as a vector path, width units (x from the axis, y down from the top;
/// 1.5 tall): 8 nodes, 4 of its segments straight (the goblet example, the coverage benchmark).
pub fn goblet_path() -> ProfilePath {
    let nodes = vec![
        PathNode::corner([0.0, 0.12]),
        PathNode::corner([0.7, 0.12]),
        PathNode::smooth([0.78, 0.4], [0.0, 0.14]),
        PathNode::smooth([0.13, 0.8], [-0.1, 0.07]),
        PathNode::corner([0.07, 1.22]),
        PathNode { point: [0.55, 1.37], handle_in: [-0.12, -0.03], handle_out: [0.04, 0.02] },
        PathNode::corner([0.57, 1.45]),
        PathNode::corner([0.0, 1.45]),
    ];
    ProfilePath { nodes, mode: PathMode::Add }
}
