//! The shape hull: a convex, low-polygon proxy of the variant's solid inside the shape box.
//!
//! The shader marches whatever closed convex proxy is rasterized, as long as the proxy holds
//! the solid: a fragment only hands it the ray. The 12-triangle box wastes every fragment
//! between the box's corners and the solid (a vase covers about half its box on screen) and
//! starts each ray at the box. The hull is a stack of octagons, the solid's radius bound
//! revolved: it is drawn with its front faces when the eye is outside the box, so the ray
//! starts where it enters the hull (`@builtin(front_facing)` in the shader), and with its back
//! faces when the eye is inside, as the box is.
//!
//! Vocabulary:
//! - *radius bound* U(y): an upper bound of the solid's radius at height y, object units, from
//!   the profile's inked rows and the variant (ρ(y) = e + b·clamp(y_top − y, 0, c));
//! - *ring*: one octagon of the stack at height y, given by its *apothem* a (the distance from
//!   the axis to its four axis-aligned sides); its four diagonal sides lie at `diagonal_ratio`·a
//!   (1 for the regular octagon, √2 for a square: the box itself is a two-ring hull);
//! - *chain*: the rings' (a, y) points, a convex polygon in the meridian half-plane, its ends on
//!   the axis (the caps).
//!
//! With repetition the rings are stretched over the grid: each octagon's quadrants move out by
//! the outermost copies' centre offsets `grid_half`, which keeps the hull convex and holding
//! every copy.

use glam::{Vec2, Vec3};

use crate::scene::Params;
use crate::solid::SolidExtent;

/// The number of rings of every hull; a chain with fewer repeats its last ring, whose quads then
/// have no area (nothing is rasterized there).
pub const HULL_RINGS: usize = 6;
/// Vertices of the hull mesh: eight per ring.
pub const HULL_VERTICES: usize = 8 * HULL_RINGS;
/// Triangles of the hull mesh: eight quads between neighbouring rings and the two caps.
pub const HULL_TRIANGLES: usize = 16 * (HULL_RINGS - 1) + 12;
/// Slabs the radius bound is measured on, over the solid's height.
const SLABS: usize = 96;

/// A convex proxy of the solid: [`HULL_RINGS`] octagonal rings, top to bottom, object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHull {
    /// Per ring `(y, apothem)`, top to bottom (y non-increasing), object units.
    pub rings: [Vec2; HULL_RINGS],
    /// The diagonal sides' distance from the axis over the apothem: 1 for regular octagons.
    pub diagonal_ratio: f32,
    /// The outermost copies' centres, `(|x|, |z|)`: `(n − 1)·R_max` along each axis.
    pub grid_half: Vec2,
}

/// One ring's point of the chain, `(apothem, y)` in the meridian half-plane.
type ChainPoint = Vec2;

impl ShapeHull {
    /// The box `[−half.x, half.x] × [y_bot, y_top] × [−half.y, half.y]` as a two-ring hull.
    pub fn of_box(half: Vec2, y_bot: f32, y_top: f32) -> Self {
        let apothem = half.x.min(half.y);
        let mut rings = [Vec2::new(y_bot, apothem); HULL_RINGS];
        rings[0] = Vec2::new(y_top, apothem);
        Self {
            rings,
            diagonal_ratio: std::f32::consts::SQRT_2,
            grid_half: (half - Vec2::splat(apothem)).max(Vec2::ZERO),
        }
    }

    /// The hull of the variant's solid, inside the box `[−box_half.x, box_half.x] × [y_bot, y_top]
    /// × [−box_half.y, box_half.y]` whose copies have radius `cell_radius`: the radius bound on
    /// [`SLABS`] slabs, its convex chain, reduced to [`HULL_RINGS`] rings by extending
    /// neighbouring sides over the one that adds the least area.
    pub fn of_solid(
        extent: &SolidExtent,
        params: &Params,
        cell_radius: f32,
        box_half: Vec2,
        y_range: (f32, f32),
    ) -> Self {
        let grid_half = Vec2::new(
            (params.repeat[0].max(1) - 1) as f32 * cell_radius,
            (params.repeat[1].max(1) - 1) as f32 * cell_radius,
        );
        let apothem_limit = (box_half - grid_half).min_element().max(0.0);
        let (y_bot, y_top) = y_range;
        let fallback = Self::of_box(box_half, y_bot, y_top);
        let bounds = radius_bounds(extent, params, y_bot, y_top);
        let Some(chain) = chain_of(&bounds, apothem_limit) else { return fallback };
        let Some(rings) = reduce(chain, apothem_limit, y_bot, y_top).filter(|rings| !rings.is_empty()) else {
            return fallback;
        };
        let mut hull = Self { rings: [Vec2::ZERO; HULL_RINGS], diagonal_ratio: 1.0, grid_half };
        for (k, ring) in hull.rings.iter_mut().enumerate() {
            let point = rings[k.min(rings.len() - 1)];
            *ring = Vec2::new(point.y, point.x);
        }
        hull
    }

    /// The eight corners of ring `k` (counter-clockwise seen from +y, starting at +x).
    fn ring_corners(&self, k: usize) -> [Vec3; 8] {
        let Vec2 { x: y, y: apothem } = self.rings[k];
        // Where a diagonal side meets an axis side: x' + z' = √2·ratio·a with x' = a.
        let across = (std::f32::consts::SQRT_2 * self.diagonal_ratio - 1.0) * apothem;
        let (hx, hz) = (self.grid_half.x, self.grid_half.y);
        let quadrant = |sx: f32, sz: f32, first: Vec2, second: Vec2| {
            [
                Vec3::new(sx * (hx + first.x), y, sz * (hz + first.y)),
                Vec3::new(sx * (hx + second.x), y, sz * (hz + second.y)),
            ]
        };
        let (side, diagonal) = (Vec2::new(apothem, across), Vec2::new(across, apothem));
        let [a, b] = quadrant(1.0, 1.0, side, diagonal);
        let [c, d] = quadrant(-1.0, 1.0, diagonal, side);
        let [e, f] = quadrant(-1.0, -1.0, side, diagonal);
        let [g, h] = quadrant(1.0, -1.0, diagonal, side);
        // Counter-clockwise seen from +y runs from +x towards −z: reverse the z-positive order.
        [a, h, g, f, e, d, c, b]
    }

    /// The mesh's vertices, ring by ring.
    pub fn vertices(&self) -> [Vec3; HULL_VERTICES] {
        let mut out = [Vec3::ZERO; HULL_VERTICES];
        for k in 0..HULL_RINGS {
            out[8 * k..8 * k + 8].copy_from_slice(&self.ring_corners(k));
        }
        out
    }

    /// The mesh's triangles as vertex indices, counter-clockwise seen from outside (outward faces
    /// are front faces). The same for every hull.
    pub fn triangles() -> [[u16; 3]; HULL_TRIANGLES] {
        let mut out = [[0u16; 3]; HULL_TRIANGLES];
        let mut n = 0;
        for k in 0..HULL_RINGS - 1 {
            let (upper, lower) = (8 * k as u16, 8 * (k + 1) as u16);
            for j in 0..8u16 {
                let next = (j + 1) % 8;
                out[n] = [upper + j, lower + j, lower + next];
                out[n + 1] = [upper + j, lower + next, upper + next];
                n += 2;
            }
        }
        let bottom = 8 * (HULL_RINGS - 1) as u16;
        for j in 1..7u16 {
            out[n] = [0, j, j + 1];
            out[n + 1] = [bottom, bottom + j + 1, bottom + j];
            n += 2;
        }
        out
    }

    /// The hull as half-spaces `n·p ≤ h`: each non-flat piece's eight sides and the two caps.
    pub fn planes(&self) -> impl Iterator<Item = (Vec3, f32)> + '_ {
        let ratio = std::f32::consts::SQRT_2 * self.diagonal_ratio;
        let (hx, hz) = (self.grid_half.x, self.grid_half.y);
        let sides = (0..HULL_RINGS - 1).filter_map(move |k| {
            let (upper, lower) = (self.rings[k], self.rings[k + 1]);
            let height = upper.x - lower.x;
            (height > 0.0).then(|| {
                // a(y) = a_upper + slope·(y − y_upper); a side x ≤ h + a(y) is x − slope·y ≤ h + a_u − slope·y_u.
                let slope = (upper.y - lower.y) / height;
                let offset = upper.y - slope * upper.x;
                let axis = [(Vec2::X, hx), (-Vec2::X, hx), (Vec2::Y, hz), (-Vec2::Y, hz)]
                    .map(|(n, h)| (Vec3::new(n.x, -slope, n.y), h + offset));
                let diagonal = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
                    .map(|(sx, sz)| (Vec3::new(sx, -ratio * slope, sz), hx + hz + ratio * offset));
                axis.into_iter().chain(diagonal)
            })
        });
        let caps = [(Vec3::Y, self.rings[0].x), (-Vec3::Y, -self.rings[HULL_RINGS - 1].x)];
        sides.flatten().chain(caps)
    }

    /// The ray `origin + t·dir`'s parameter interval inside the hull, `(t_enter, t_exit)`
    /// (t_enter may be negative: the origin is inside); `None` where it misses.
    pub fn ray_interval(&self, origin: Vec3, dir: Vec3) -> Option<(f32, f32)> {
        let (mut enter, mut exit) = (f32::NEG_INFINITY, f32::INFINITY);
        for (normal, offset) in self.planes() {
            let along = normal.dot(dir);
            let room = offset - normal.dot(origin);
            if along == 0.0 {
                if room < 0.0 {
                    return None;
                }
            } else if along > 0.0 {
                exit = exit.min(room / along);
            } else {
                enter = enter.max(room / along);
            }
        }
        (enter <= exit).then_some((enter, exit))
    }

    /// Whether `p` lies inside the hull (on its boundary counts).
    pub fn contains(&self, p: Vec3) -> bool {
        self.planes().all(|(normal, offset)| normal.dot(p) <= offset)
    }
}

/// Per slab of `[y_bot, y_top]`, an upper bound of the solid's radius (object units, one texel
/// of margin for the bilinear reconstruction, as [`SolidExtent::cell_radius`]); 0 where no
/// inked row reaches the slab. A row `(y_lo, y_hi, r)` reaches a point at height y a gap g away
/// from its interval to radius r + √(ρ(y)² − g²); over a slab ρ is largest at its bottom (ρ
/// does not grow with y) and g smallest at the slab's nearest end, which bounds every point.
fn radius_bounds(extent: &SolidExtent, params: &Params, y_bot: f32, y_top: f32) -> Vec<(f32, f32, f32)> {
    let e = params.extension;
    let (b, c) = (params.bevel, params.chamfer_depth());
    let rho = |y: f32| e + b * (extent.y_top - y).clamp(0.0, c);
    let slab_height = (y_top - y_bot) / SLABS as f32;
    let slab_of = |y: f32| (((y - y_bot) / slab_height).floor().max(0.0) as usize).min(SLABS - 1);
    let mut bounds: Vec<(f32, f32, f32)> = (0..SLABS)
        .map(|s| (y_bot + s as f32 * slab_height, y_bot + (s + 1) as f32 * slab_height, 0.0))
        .collect();
    if let Some(last) = bounds.last_mut() {
        last.1 = y_top;
    }
    let reach = rho(y_bot);
    for &(y_lo, y_hi, r_outer) in &extent.inked_rows {
        if y_hi + reach < y_bot || y_lo - reach > y_top {
            continue;
        }
        for bound in &mut bounds[slab_of(y_lo - reach)..=slab_of(y_hi + reach)] {
            let (lo, hi, ref mut largest) = *bound;
            let gap = (y_lo - hi).max(lo - y_hi).max(0.0);
            let rho_max = rho(lo);
            if gap <= rho_max {
                *largest = largest.max(r_outer + (rho_max * rho_max - gap * gap).sqrt() + extent.texel_size);
            }
        }
    }
    bounds
}

/// The convex chain of the slabs' bounds, each slab a rectangle `[0, bound] × [lo, hi]`, from
/// the top cap's centre to the bottom cap's, apothems clamped to `apothem_limit`; `None` where
/// no slab holds the solid.
fn chain_of(bounds: &[(f32, f32, f32)], apothem_limit: f32) -> Option<Vec<ChainPoint>> {
    let solid: Vec<_> = bounds.iter().filter(|bound| bound.2 > 0.0).collect();
    let top = solid.iter().map(|bound| bound.1).fold(f32::NEG_INFINITY, f32::max);
    let bottom = solid.iter().map(|bound| bound.0).fold(f32::INFINITY, f32::min);
    if solid.is_empty() {
        return None;
    }
    // Top to bottom; for the right-hand chain keep only left turns seen walking down the right.
    let mut points = vec![Vec2::new(0.0, top)];
    for &&(lo, hi, bound) in solid.iter().rev() {
        let apothem = bound.min(apothem_limit);
        points.push(Vec2::new(apothem, hi));
        points.push(Vec2::new(apothem, lo));
    }
    points.push(Vec2::new(0.0, bottom));
    let mut chain: Vec<ChainPoint> = Vec::with_capacity(points.len());
    for p in points {
        while chain.len() >= 2 {
            let (a, b) = (chain[chain.len() - 2], chain[chain.len() - 1]);
            // Walking down the right side of a convex polygon turns clockwise (seen with r to
            // the right, y up): drop b while a → b → p does not.
            if (b - a).perp_dot(p - b) >= 0.0 {
                chain.pop();
            } else {
                break;
            }
        }
        chain.push(p);
    }
    Some(chain)
}

/// The chain reduced to at most [`HULL_RINGS`] rings (its points off the axis): repeatedly the
/// edge whose removal — extending its two neighbouring edges to where they meet — adds the
/// least area, as long as that point stays inside the box. Every step keeps the polygon convex
/// and holding the one before. `None` where no edge can go (the box then serves).
fn reduce(mut chain: Vec<ChainPoint>, apothem_limit: f32, y_bot: f32, y_top: f32) -> Option<Vec<ChainPoint>> {
    let tolerance = 1e-6 * (y_top - y_bot).max(apothem_limit);
    while chain.len() - 2 > HULL_RINGS {
        let mut best: Option<(f32, usize, ChainPoint)> = None;
        // Edge (i, i + 1) between two rings; its neighbours (i − 1, i) and (i + 1, i + 2).
        for i in 1..chain.len() - 2 {
            let (p0, p1, p2, p3) = (chain[i - 1], chain[i], chain[i + 1], chain[i + 2]);
            let (u, v) = (p1 - p0, p3 - p2);
            let denominator = u.perp_dot(v);
            if denominator.abs() <= f32::EPSILON * u.length() * v.length() {
                continue; // parallel neighbours never meet
            }
            let s = (p2 - p0).perp_dot(v) / denominator;
            let meet = p0 + s * u;
            let before_p2 = (meet - p2).dot(v) <= tolerance * v.length();
            let in_box = meet.x >= 0.0
                && meet.x <= apothem_limit + tolerance
                && meet.y >= y_bot - tolerance
                && meet.y <= y_top + tolerance;
            if s < 1.0 || !before_p2 || !in_box {
                continue;
            }
            let area = 0.5 * (meet - p1).perp_dot(p2 - p1).abs();
            if best.is_none_or(|(smallest, ..)| area < smallest) {
                best = Some((area, i, meet));
            }
        }
        let (_, i, mut meet) = best?;
        // A neighbour that is a cap keeps its height exactly.
        if i == 1 {
            meet.y = chain[0].y;
        } else if i + 2 == chain.len() - 1 {
            meet.y = chain[i + 2].y;
        }
        chain[i] = Vec2::new(meet.x.min(apothem_limit), meet.y.clamp(y_bot, y_top));
        chain.remove(i + 1);
    }
    Some(chain[1..chain.len() - 1].to_vec())
}

#[cfg(test)]
mod tests {
    use profile_painter::Profile;

    use super::*;

    fn vase(size: u32) -> Profile {
        Profile::from_fn(size, 2 * size, |i, j| {
            let (r, y) = ((i as f32 + 0.5) / size as f32, 2.0 - (j as f32 + 0.5) / size as f32);
            let radius = 0.25 + 0.15 * (3.0 * y).sin() + 0.1 * y;
            if y > 0.1 && y < 1.8 && r < radius { 1.0 } else { 0.0 }
        })
        .unwrap()
    }

    fn hull_of(profile: &Profile, params: &Params) -> (ShapeHull, SolidExtent) {
        let extent = SolidExtent::of(profile).unwrap();
        let shape_box = extent.shape_box(params);
        let half = Vec2::new(shape_box.max.x, shape_box.max.z);
        let hull = ShapeHull::of_solid(
            &extent,
            params,
            shape_box.cell_radius,
            half,
            (shape_box.min.y, shape_box.max.y),
        );
        (hull, extent)
    }

    #[test]
    fn the_mesh_and_the_planes_describe_one_convex_solid() {
        let (hull, _) = hull_of(&vase(64), &Params { bevel: 0.4, ..Params::default() });
        let vertices = hull.vertices();
        let centre = Vec3::new(0.0, 0.5 * (hull.rings[0].x + hull.rings[HULL_RINGS - 1].x), 0.0);
        for v in vertices {
            let planes_hold = hull.planes().all(|(n, h)| n.dot(v) <= h + 1e-5);
            assert!(planes_hold, "vertex {v} outside a plane");
        }
        for [a, b, c] in ShapeHull::triangles() {
            let [a, b, c] = [a, b, c].map(|i| vertices[i as usize]);
            let normal = (b - a).cross(c - a);
            if normal.length() < 1e-9 {
                continue;
            }
            // Counter-clockwise seen from outside: the normal points away from the axis' centre,
            // and every vertex lies on the inner side of the triangle's plane (convexity).
            assert!(normal.dot(a - centre) > 0.0, "triangle {a} {b} {c} faces inwards");
            for v in vertices {
                assert!(normal.normalize().dot(v - a) <= 1e-5, "hull not convex at {v}");
            }
        }
    }

    #[test]
    fn the_hull_holds_the_brute_force_solid_and_is_smaller_than_the_box() {
        let profile = vase(64);
        for params in [
            Params::default(),
            Params { extension: 0.1, ..Params::default() },
            Params { bevel: 0.6, chamfer: Some(0.1), ..Params::default() },
            Params { bevel: 2.0, ..Params::default() },
            Params { repeat: [3, 2], ..Params::default() },
        ] {
            let (hull, extent) = hull_of(&profile, &params);
            let shape_box = extent.shape_box(&params);
            let e = params.extension;
            // Every point of the solid's brute-force reach: for each height, the farthest r within
            // ρ(y) of a solid pixel's square, at eight angles about each copy's axis.
            for ky in 0..=400 {
                let y = shape_box.min.y + (shape_box.max.y - shape_box.min.y) * ky as f32 / 400.0;
                let rho = e + params.bevel * (extent.y_top - y).clamp(0.0, params.chamfer_depth());
                let mut reach = None::<f32>;
                for &(y_lo, y_hi, r_outer) in &extent.inked_rows {
                    let gap = (y_lo - y).max(y - y_hi).max(0.0);
                    if gap <= rho {
                        let r = r_outer + (rho * rho - gap * gap).sqrt();
                        reach = Some(reach.map_or(r, |best| best.max(r)));
                    }
                }
                let Some(reach) = reach else { continue };
                for angle in 0..16 {
                    let (s, c) = (angle as f32 * std::f32::consts::TAU / 16.0).sin_cos();
                    for (nx, nz) in [(0, 0), (params.repeat[0] - 1, params.repeat[1] - 1)] {
                        let pitch = 2.0 * shape_box.cell_radius;
                        let centre = Vec2::new(
                            (nx as f32 + 0.5 - 0.5 * params.repeat[0] as f32) * pitch,
                            (nz as f32 + 0.5 - 0.5 * params.repeat[1] as f32) * pitch,
                        );
                        let p = Vec3::new(centre.x + reach * c, y, centre.y + reach * s);
                        assert!(hull.contains(p), "{params:?}: solid point {p} outside the hull");
                    }
                }
            }
            let box_hull = ShapeHull::of_box(
                Vec2::new(shape_box.max.x, shape_box.max.z),
                shape_box.min.y,
                shape_box.max.y,
            );
            let volume = |hull: &ShapeHull| {
                // Monte Carlo over the box on a fixed lattice.
                let n = 40;
                let mut inside = 0;
                for i in 0..n {
                    for j in 0..n {
                        for k in 0..n {
                            let t = Vec3::new(i as f32 + 0.5, j as f32 + 0.5, k as f32 + 0.5) / n as f32;
                            if hull.contains(shape_box.min + t * (shape_box.max - shape_box.min)) {
                                inside += 1;
                            }
                        }
                    }
                }
                inside as f32 / (n * n * n) as f32
            };
            let (hull_volume, box_volume) = (volume(&hull), volume(&box_hull));
            assert!(box_volume > 0.99, "{params:?}: the box hull fills {box_volume} of the box");
            assert!(hull_volume < 0.9 * box_volume, "{params:?}: hull {hull_volume} of the box's volume");
        }
    }

    #[test]
    fn a_ray_interval_matches_point_containment() {
        let (hull, _) = hull_of(&vase(32), &Params { bevel: 0.3, ..Params::default() });
        let mut random = profile_painter::stress::Xorshift::new(7);
        let mut next = || (random.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        for _ in 0..200 {
            let origin = Vec3::new(4.0 * next() - 2.0, 4.0 * next() - 1.0, 4.0 * next() - 2.0);
            let dir = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
            let interval = hull.ray_interval(origin, dir);
            for k in 0..=200 {
                let t = 6.0 * k as f32 / 200.0;
                let p = origin + t * dir;
                let inside = interval.is_some_and(|(enter, exit)| t >= enter + 1e-4 && t <= exit - 1e-4);
                let outside = interval.is_none_or(|(enter, exit)| t <= enter - 1e-4 || t >= exit + 1e-4);
                if inside {
                    assert!(hull.contains(p), "t = {t} inside the interval, point outside");
                }
                if outside {
                    assert!(!hull.contains(p), "t = {t} outside the interval, point inside");
                }
            }
        }
    }
}
