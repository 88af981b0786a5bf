//! How far the rendered solid reaches (CONTRACT §2), and the tight shape box around it.
//!
//! The solid is `{ p : y_bot − e ≤ p.y ≤ y_top + e  and  d(p) ≤ ρ(p.y) }` with
//! ρ(y) = e + b · clamp(y_top − y, 0, c). Its largest radius R_max comes from the profile's
//! inked rows: a row reaching radius r_j and covering y ∈ [y_lo, y_hi] contributes, at a height
//! a gap g below it, r_j + √(ρ² − g²). That is maximised per row in closed form (it is a
//! quadratic in g piece by piece), so fitting the box costs one pass over the rows.

use glam::Vec3;
use profile_painter::Profile;
use rayon::prelude::*;

use crate::hull::ShapeHull;
use crate::scene::Params;

/// The extent of a profile's ink, row by row, in object units (CONTRACT §1): everything the
/// shape box and the map padding need, independent of the variant parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidExtent {
    /// y_top: the upper edge of the topmost solid row.
    pub y_top: f32,
    /// y_bot: the lower edge of the lowest solid row.
    pub y_bot: f32,
    /// One texel, object units (1 / W).
    pub texel_size: f32,
    /// Per row with any ink (coverage > 0), its `(y_lo, y_hi, r_outer)`: the row's vertical
    /// interval and the outer edge of its outermost inked pixel. Faint ink counts, because the
    /// anti-aliased edge can lie inside a pixel below ½ coverage.
    pub inked_rows: Vec<(f32, f32, f32)>,
}

/// The 12-triangle box a variant's solid is marched in, object space, and the convex hull
/// inside it that the renderer rasterizes (engines may draw either).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeBox {
    /// Lowest corner.
    pub min: Vec3,
    /// Highest corner.
    pub max: Vec3,
    /// The largest radius of one copy of the solid, R_max (half the repetition pitch).
    pub cell_radius: f32,
    /// The proxy drawn for the solid: [`ShapeHull::of_solid`], or the box itself
    /// ([`ShapeBox::with_box_proxy`]).
    pub hull: ShapeHull,
}

/// The index of the last non-zero coverage of a row.
fn last_inked(row: &[u16]) -> Option<usize> {
    const CHUNK: usize = 32;
    let whole = row.len() / CHUNK * CHUNK;
    if let Some(k) = row[whole..].iter().rposition(|&c| c > 0) {
        return Some(whole + k);
    }
    // An OR over each chunk vectorizes; only the chunk holding ink is searched texel by texel.
    let chunk =
        row[..whole].chunks_exact(CHUNK).rposition(|chunk| chunk.iter().fold(0, |a, &c| a | c) != 0)?;
    let start = chunk * CHUNK;
    row[start..start + CHUNK].iter().rposition(|&c| c > 0).map(|k| start + k)
}

impl SolidExtent {
    /// Measures a profile; `None` when nothing is solid (there is nothing to render).
    pub fn of(profile: &Profile) -> Option<Self> {
        let (y_top, y_bot) = profile.y_extent()?;
        let texel_size = profile.texel_size();
        let (width, height) = (profile.width() as usize, profile.height());
        // Rows in parallel, each scanned from the right a vectorizable chunk at a time: this runs
        // at every stroke step of the live preview, over the whole profile (16 M texels at 4096²).
        let inked_rows = profile
            .coverage()
            .par_chunks_exact(width)
            .enumerate()
            .filter_map(|(row, coverage)| {
                let outermost = last_inked(coverage)?;
                let y_hi = (height - row as u32) as f32 * texel_size;
                Some((y_hi - texel_size, y_hi, (outermost + 1) as f32 * texel_size))
            })
            .collect();
        Some(Self { y_top, y_bot, texel_size, inked_rows })
    }

    /// The largest radius R_max of the variant's solid, object units, with a margin of one texel
    /// for the bilinear reconstruction of the distance field.
    pub fn cell_radius(&self, params: &Params) -> f32 {
        let e = params.extension;
        let b = params.bevel;
        let c = params.chamfer_depth();
        let slab_bottom = self.y_bot - e;
        let reach = |depth: f32| e + b * depth.clamp(0.0, c);
        let mut largest = 0.0f32;
        for &(y_lo, _, r_outer) in &self.inked_rows {
            if y_lo + self.texel_size < slab_bottom {
                continue; // faint ink entirely below the slab
            }
            let y_row = y_lo.max(slab_bottom);
            let depth0 = self.y_top - y_row;
            let rho0 = reach(depth0);
            // Below the row by a gap g ∈ [0, g_max]: ρ(g) = ρ0 + b·g while the chamfer allows,
            // then constant; r(g) = r_outer + √(ρ(g)² − g²).
            let g_max = (y_row - slab_bottom).max(0.0);
            let g_clamp = if depth0 >= c { 0.0 } else { (c - depth0.max(0.0)).min(g_max) };
            let extent = |g: f32| {
                let rho = rho0 + b * g.min(g_clamp);
                r_outer + (rho * rho - g * g).max(0.0).sqrt()
            };
            let mut best = extent(0.0).max(extent(g_clamp));
            if b < 1.0 {
                // Stationary point of (ρ0 + b g)² − g²: g* = b ρ0 / (1 − b²).
                let stationary = b * rho0 / (1.0 - b * b);
                if stationary > 0.0 && stationary < g_clamp {
                    best = best.max(extent(stationary));
                }
            }
            largest = largest.max(best);
        }
        largest + self.texel_size
    }

    /// The tight shape box of the variant, repetition included: `repeat = [nx, nz]` copies on a
    /// grid of pitch 2 R_max centred on the origin, between the slab faces y_bot − e and
    /// y_top + e.
    pub fn shape_box(&self, params: &Params) -> ShapeBox {
        let (half, y_bot, cell_radius) = self.box_bounds(params);
        ShapeBox::new(self, params, half, y_bot, cell_radius)
    }

    /// The conservative box's `(half, y_bot, R_max)` for [`ShapeBox::new`], without its hull.
    pub fn box_bounds(&self, params: &Params) -> (Vec3, f32, f32) {
        let cell_radius = self.cell_radius(params);
        let half_x = cell_radius * params.repeat[0] as f32;
        let half_z = cell_radius * params.repeat[1] as f32;
        let e = params.extension;
        (Vec3::new(half_x, self.y_top + e, half_z), self.y_bot - e, cell_radius)
    }

    /// Texels of padding the shape map needs so that its domain covers the whole solid of one
    /// copy (r up to R_max, y from y_bot − e to y_top + e), plus two texels for the bilinear
    /// footprint. The caller may cap it: beyond the map the renderer uses a lower bound of the
    /// distance, which keeps marching safe but is not exact.
    pub fn pad_texels(&self, params: &Params, profile_height_units: f32) -> u32 {
        let cell_radius = self.cell_radius(params);
        let e = params.extension;
        let beyond_side = cell_radius - 1.0;
        let beyond_top = self.y_top + e - profile_height_units;
        let beyond_bottom = e - self.y_bot;
        let beyond = beyond_side.max(beyond_top).max(beyond_bottom).max(0.0);
        (beyond / self.texel_size).ceil() as u32 + 2
    }
}

impl ShapeBox {
    /// The box `[−half.x, half.x] × [y_bot, half.y] × [−half.z, half.z]` holding copies of radius
    /// `cell_radius`, with the hull of `extent`'s solid inside it.
    pub fn new(extent: &SolidExtent, params: &Params, half: Vec3, y_bot: f32, cell_radius: f32) -> Self {
        let hull = ShapeHull::of_solid(
            extent,
            params,
            cell_radius,
            glam::Vec2::new(half.x, half.z),
            (y_bot, half.y),
        );
        Self { min: Vec3::new(-half.x, y_bot, -half.z), max: half, cell_radius, hull }
    }

    /// The same box drawn as itself: the 12-triangle proxy engines use, the baseline the hull is
    /// measured against.
    pub fn with_box_proxy(self) -> Self {
        let hull = ShapeHull::of_box(glam::Vec2::new(self.max.x, self.max.z), self.min.y, self.max.y);
        Self { hull, ..self }
    }

    /// Whether the eye `eye` (object space, homogeneous as the shader's `eye_in_object_space`)
    /// sees the proxy from outside the box: then its front faces are drawn and each ray starts
    /// where it enters the proxy; from inside, its back faces, and the ray starts at the eye.
    /// An orthographic eye (w = 0) is always outside.
    pub fn draws_front_faces(&self, eye: glam::Vec4) -> bool {
        if eye.w == 0.0 {
            return true;
        }
        let eye = eye.truncate() / eye.w;
        eye.cmplt(self.min).any() || eye.cmpgt(self.max).any()
    }

    /// The 8 corners, index `i` has x from bit 0, y from bit 1, z from bit 2 (0 = min, 1 = max).
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }

    /// The 12 triangles as corner indices, counter-clockwise seen from outside (outward faces
    /// are front faces).
    pub const TRIANGLES: [[u16; 3]; 12] = [
        [0, 4, 6],
        [0, 6, 2], // −x
        [1, 3, 7],
        [1, 7, 5], // +x
        [0, 1, 5],
        [0, 5, 4], // −y
        [2, 6, 7],
        [2, 7, 3], // +y
        [0, 2, 3],
        [0, 3, 1], // −z
        [4, 5, 7],
        [4, 7, 6], // +z
    ];

    /// 3-D texture coordinates of a point: object space scaled so the profile width is 1 — the
    /// space the shader marches in, so an engine may place and scale the box freely. (With the
    /// renderer's object space they coincide.)
    pub fn texture_coordinates(&self, point: Vec3) -> Vec3 {
        point
    }

    /// Whether the box is empty or degenerate.
    pub fn is_empty(&self) -> bool {
        !(self.min.cmplt(self.max).all())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc_profile() -> Profile {
        // A half-disc of radius 0.5 centred on the axis at height 0.5: a sphere.
        Profile::from_fn(64, 64, |i, j| {
            let (r, y) = ((i as f32 + 0.5) / 64.0, (63.5 - j as f32) / 64.0);
            if r * r + (y - 0.5) * (y - 0.5) <= 0.25 { 1.0 } else { 0.0 }
        })
        .unwrap()
    }

    #[test]
    fn box_contains_brute_force_solid_and_is_tight() {
        let profile = disc_profile();
        let extent = SolidExtent::of(&profile).unwrap();
        for params in [
            Params::default(),
            Params { extension: 0.2, ..Params::default() },
            Params { bevel: 0.5, ..Params::default() },
            Params { bevel: 2.0, chamfer: Some(0.1), ..Params::default() },
            Params { extension: 0.1, bevel: 3.0, ..Params::default() },
        ] {
            let cell = extent.cell_radius(&params);
            // Brute force over a fine sampling of heights: the farthest r within ρ(y) of a solid
            // pixel (the pixel's square, not its centre).
            let texel = extent.texel_size;
            let solid: Vec<(f32, f32, f32)> = (0..64u32)
                .flat_map(|j| (0..64u32).map(move |i| (i, j)))
                .filter(|&(i, j)| profile.is_solid(i, j))
                .map(|(i, j)| ((i + 1) as f32 * texel, (63 - j) as f32 * texel, (64 - j) as f32 * texel))
                .collect();
            let e = params.extension;
            let mut brute = 0.0f32;
            let steps = 2000;
            for ky in 0..=steps {
                let y = extent.y_bot - e + (extent.y_top - extent.y_bot + 2.0 * e) * ky as f32 / steps as f32;
                let rho = e + params.bevel * (extent.y_top - y).clamp(0.0, params.chamfer_depth());
                for &(r_outer, y_lo, y_hi) in &solid {
                    let gap = (y_lo - y).max(y - y_hi).max(0.0);
                    if gap <= rho {
                        brute = brute.max(r_outer + (rho * rho - gap * gap).sqrt());
                    }
                }
            }
            assert!(cell >= brute, "{params:?}: box radius {cell} < solid reach {brute}");
            assert!(cell <= brute + 1.5 * texel, "{params:?}: box radius {cell} not tight (solid {brute})");
        }
    }

    #[test]
    fn repetition_scales_the_box() {
        let extent = SolidExtent::of(&disc_profile()).unwrap();
        let params = Params { repeat: [3, 2], ..Params::default() };
        let shape_box = extent.shape_box(&params);
        assert!((shape_box.max.x - 3.0 * shape_box.cell_radius).abs() < 1e-6);
        assert!((shape_box.min.z + 2.0 * shape_box.cell_radius).abs() < 1e-6);
        assert!(!shape_box.is_empty());
    }
}

#[cfg(test)]
mod last_inked_tests {
    use super::last_inked;

    #[test]
    fn finds_the_last_nonzero_coverage_of_any_row() {
        for len in [0usize, 1, 31, 32, 33, 64, 100] {
            for ink in [None, Some(0usize), Some(len / 2), Some(len.saturating_sub(1)), Some(31), Some(32)] {
                let mut row = vec![0u16; len];
                if let Some(at) = ink.filter(|&at| at < len) {
                    row[at] = 7;
                    if at > 0 {
                        row[0] = 1;
                    }
                }
                assert_eq!(last_inked(&row), row.iter().rposition(|&c| c > 0), "length {len}, ink {ink:?}");
            }
        }
    }
}
