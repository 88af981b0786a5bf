//! The shape map: signed distance to the profile's edge with sub-texel accuracy from the
//! anti-aliased coverage, its unit gradient, and the binary shape.
//!
//! Method (an anti-aliased EDT in the spirit of Gustavson & Strand 2011, made separable):
//! 1. Edge sites: every fractional pixel with a 4-neighbour across the coverage-½ threshold,
//!    and every full pixel touching an empty one (and vice versa). For each, the coverage
//!    gradient (3 × 3, √2-weighted) gives the edge normal, and the coverage gives the edge's
//!    offset from the pixel centre exactly for a straight edge (Gustavson's `edgedf`): the site
//!    is a short edge segment.
//! 2. Each site's normal is re-estimated from the distance to the segments around it, which is
//!    smooth where the coverage gradient is poor (barely touched pixels).
//! 3. The separable feature transform ([`super::edt`]) finds every texel's nearest edge point,
//!    columns first and rows first (each is accurate where the edge crosses its first axis
//!    steeply); the nearer of the two is kept.
//! 4. Within 3 texels of the edge, the texel searches the edge segments themselves (its
//!    neighbours' sites, then a walk along the edge); beyond, the edge point is accurate to
//!    ≈ 1/(8 × distance) texel. The gradient is the unit vector from the foot point, so it is
//!    unit length by construction; the sign comes from the texel's own solidity (negative
//!    inside).
//!
//! The axis (column 0's left edge) is not an edge: coverage is mirrored across it, so a solid
//! touching the axis continues through it, as the solid of revolution does.

use rayon::prelude::*;

use super::edt::{BothWaysBuffers, NO_SITE, nearest_sites_both_ways_into};
use super::pack::{ShapeMapRgba8, distance_range, rgba8_texel, unorm8};
use super::sites::{DomainCoverage, EdgeSite, SiteNeighbours, distance_sq_to_site};
use crate::profile::{Profile, SOLID_THRESHOLD};

/// Most steps taken along the edge from the transform's nearest edge point towards the nearest
/// segment.
const MAX_EDGE_WALK: usize = 8;

/// Squared distance (texels²) to the nearest edge point within which texels search the edge
/// segments themselves.
const BAND_SQ: f32 = 3.0 * 3.0;

/// Largest padding a bake adds, texels (larger requests are clamped).
pub const MAX_PAD_TEXELS: u32 = 16_384;

/// Options of the shape-map bake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ShapeBakeOptions {
    /// Empty texels added beyond the profile on the outer (right), top and bottom sides (at most
    /// [`MAX_PAD_TEXELS`]), so the distance field covers the space an extended or beveled solid
    /// reaches.
    pub pad_texels: u32,
}

/// Where a map's texels lie in object space (CONTRACT §1 units: the profile's width is 1).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MapDomain {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Texels per object unit (the profile's width W).
    pub texels_per_unit: f32,
    /// Object y of the top edge of texel row 0.
    pub y_max: f32,
}

impl MapDomain {
    /// Object r of the centre of texel column `column`.
    pub fn r_at(&self, column: u32) -> f32 {
        (column as f32 + 0.5) / self.texels_per_unit
    }

    /// Object y of the centre of texel row `row` (rows from the top).
    pub fn y_at(&self, row: u32) -> f32 {
        self.y_max - (row as f32 + 0.5) / self.texels_per_unit
    }

    /// Largest radius covered, object units.
    pub fn r_max(&self) -> f32 {
        self.width as f32 / self.texels_per_unit
    }

    /// Lowest y covered, object units.
    pub fn y_min(&self) -> f32 {
        self.y_max - self.height as f32 / self.texels_per_unit
    }
}

/// The float shape map: per texel `[∂d/∂r, ∂d/∂y, d, shape]` with d the signed distance in
/// object units (negative inside), its unit gradient in object space (+y up), and shape 1 for a
/// solid texel, 0 otherwise. Rows from the top.
#[derive(Clone, Debug)]
pub struct ShapeMap {
    /// Where the texels lie.
    pub domain: MapDomain,
    /// Row-major texels.
    pub texels: Vec<[f32; 4]>,
}

impl ShapeMap {
    /// The texel at (column, row).
    pub fn texel(&self, column: u32, row: u32) -> [f32; 4] {
        self.texels[row as usize * self.domain.width as usize + column as usize]
    }
}

/// Wall-clock time of each stage of the last bake, milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BakeTimings {
    /// Finding the edge sites and their neighbours.
    pub sites_ms: f64,
    /// Refining the site normals.
    pub refine_ms: f64,
    /// The two feature transforms.
    pub transform_ms: f64,
    /// Sub-texel distance and gradient of every texel.
    pub distance_ms: f64,
}

/// Reusable memory of the shape bake: a baker kept between bakes (as the editor does) does not
/// re-fault tens of megabytes of fresh pages each time.
#[derive(Default)]
pub struct ShapeBaker {
    timings: BakeTimings,
    site_ids: Vec<u32>,
    feet: Vec<[f32; 2]>,
    neighbours: SiteNeighbours,
    transforms: BothWaysBuffers,
    distances: Vec<f32>,
}

/// Bakes the float shape map of a profile (in fresh memory; see [`ShapeBaker`] to reuse it).
pub fn bake_shape_map(profile: &Profile, options: ShapeBakeOptions) -> ShapeMap {
    let mut map = ShapeMap { domain: MapDomain::default(), texels: Vec::new() };
    ShapeBaker::default().bake_into(profile, options, &mut map);
    map
}

impl ShapeBaker {
    /// Bakes the float shape map of `profile` into `map`, reusing both its memory and the
    /// baker's.
    pub fn bake_into(&mut self, profile: &Profile, options: ShapeBakeOptions, map: &mut ShapeMap) {
        let mut lap = stopwatch();
        let (domain, sites) = self.prepare(profile, options, &mut lap);
        let solver = self.solver(profile, domain, &sites);
        let width = domain.width as usize;
        map.domain = domain;
        map.texels.clear();
        map.texels.resize(width * domain.height as usize, [0.0; 4]);
        map.texels.par_chunks_mut(width).enumerate().for_each(|(y, row)| {
            let coverage = solver.coverage_row(y);
            for (x, texel) in row.iter_mut().enumerate() {
                let solid = TexelSolver::is_solid(coverage, x);
                let (distance, gradient) = solver.texel(x, y, solid);
                *texel = [gradient[0], gradient[1], distance, if solid { 1.0 } else { 0.0 }];
            }
        });
        self.timings.distance_ms = lap();
    }

    /// Bakes straight into the paper's RGBA8 layout (as [`ShapeMap::to_rgba8`] of the float
    /// map gives, without writing and re-reading the float map), reusing `map`'s memory.
    pub fn bake_rgba8_into(&mut self, profile: &Profile, options: ShapeBakeOptions, map: &mut ShapeMapRgba8) {
        let mut lap = stopwatch();
        let (domain, sites) = self.prepare(profile, options, &mut lap);
        let width = domain.width as usize;
        let texel_count = width * domain.height as usize;
        let mut distances = std::mem::take(&mut self.distances);
        distances.clear();
        distances.resize(texel_count, 0.0);
        map.domain = domain;
        map.texels.clear();
        map.texels.resize(texel_count, [0; 4]);
        let solver = self.solver(profile, domain, &sites);
        let (min, max) = map
            .texels
            .par_chunks_mut(width)
            .zip(distances.par_chunks_mut(width))
            .enumerate()
            .map(|(y, (row, row_distances))| {
                let mut range = (f32::INFINITY, f32::NEG_INFINITY);
                let coverage = solver.coverage_row(y);
                for (x, (texel, distance_out)) in row.iter_mut().zip(row_distances).enumerate() {
                    let solid = TexelSolver::is_solid(coverage, x);
                    let (distance, gradient) = solver.texel(x, y, solid);
                    // B is filled in once the distance range is known.
                    *texel = rgba8_texel(gradient, 0, solid);
                    *distance_out = distance;
                    // Plain comparisons: `f32::min` / `max` carry NaN handling this loop does not need.
                    if distance < range.0 {
                        range.0 = distance;
                    }
                    if distance > range.1 {
                        range.1 = distance;
                    }
                }
                range
            })
            .reduce(|| (f32::INFINITY, f32::NEG_INFINITY), |a, b| (a.0.min(b.0), a.1.max(b.1)));
        let (offset, scale) = distance_range(min, max);
        let inverse_scale = 1.0 / scale;
        map.texels.par_iter_mut().zip(distances.par_iter()).for_each(|(texel, &distance)| {
            texel[2] = unorm8((distance - offset) * inverse_scale);
        });
        map.distance_offset = offset;
        map.distance_scale = scale;
        self.distances = distances;
        self.timings.distance_ms = lap();
    }

    /// Steps 1–3: edge sites, refined normals, and both feature transforms (into `self`).
    fn prepare(
        &mut self,
        profile: &Profile,
        options: ShapeBakeOptions,
        lap: &mut impl FnMut() -> f64,
    ) -> (MapDomain, Vec<EdgeSite>) {
        let pad = options.pad_texels.min(MAX_PAD_TEXELS) as usize;
        let width = profile.width() as usize + pad;
        let height = profile.height() as usize + 2 * pad;
        let coverage = DomainCoverage { profile, pad: pad as i64 };
        let domain = MapDomain {
            width: width as u32,
            height: height as u32,
            texels_per_unit: profile.width() as f32,
            y_max: (profile.height() as usize + pad) as f32 / profile.width() as f32,
        };

        // 1. Edge sites, numbered in row order.
        let sites = coverage.find_sites(width, height);
        let site_ids = &mut self.site_ids;
        site_ids.clear();
        site_ids.resize(width * height, NO_SITE);
        for (id, site) in sites.iter().enumerate() {
            site_ids[site.pixel.1 as usize * width + site.pixel.0 as usize] = id as u32;
        }
        self.neighbours.rebuild(&sites, site_ids, width, height);
        self.timings.sites_ms = lap();

        // 2. Better normals, then sharp corners.
        let sites = coverage.refine_normals(&sites, site_ids, width, height);
        let sites = coverage.sharpen_corners(&sites, site_ids, width, height);
        self.timings.refine_ms = lap();

        // 3. The nearest edge point of every texel, columns first and rows first.
        self.feet.clear();
        self.feet.extend(sites.iter().map(|site| site.foot));
        nearest_sites_both_ways_into(site_ids, &self.feet, width, height, &mut self.transforms);
        self.timings.transform_ms = lap();
        (domain, sites)
    }

    fn solver<'a>(
        &'a self,
        profile: &'a Profile,
        domain: MapDomain,
        sites: &'a [EdgeSite],
    ) -> TexelSolver<'a> {
        let (width, height) = (domain.width as usize, domain.height as usize);
        let by_columns = &self.transforms.columns_first.nearest;
        TexelSolver {
            profile,
            pad: width - profile.width() as usize,
            width,
            unit: 1.0 / profile.width() as f32,
            far: (width as f32).hypot(height as f32) * 2.0 / profile.width() as f32,
            sites,
            by_columns,
            by_rows: &self.transforms.rows_first,
            search: EdgeSearch { nearest: by_columns, width, height, sites, neighbours: &self.neighbours },
        }
    }

    /// How long each stage of the last bake took.
    pub fn last_timings(&self) -> BakeTimings {
        self.timings
    }
}

/// A stopwatch returning the milliseconds since its previous call.
fn stopwatch() -> impl FnMut() -> f64 {
    let mut last = std::time::Instant::now();
    move || {
        let now = std::time::Instant::now();
        let ms = (now - last).as_secs_f64() * 1e3;
        last = now;
        ms
    }
}

/// Step 4: the sub-texel distance and gradient of any texel, from the prepared transforms.
struct TexelSolver<'a> {
    profile: &'a Profile,
    pad: usize,
    width: usize,
    /// Object units per texel.
    unit: f32,
    /// The distance (object units) reported where there is no edge at all.
    far: f32,
    sites: &'a [EdgeSite],
    by_columns: &'a [u32],
    by_rows: &'a [u32],
    search: EdgeSearch<'a>,
}

impl TexelSolver<'_> {
    /// The profile's coverage along domain row `y` (`None` in the padding).
    fn coverage_row(&self, y: usize) -> Option<&[u16]> {
        let (width, height) = (self.profile.width() as usize, self.profile.height() as usize);
        y.checked_sub(self.pad)
            .filter(|&j| j < height)
            .map(|j| &self.profile.coverage()[j * width..(j + 1) * width])
    }

    /// Whether texel `x` of a row with coverage `row` is solid.
    #[inline]
    fn is_solid(row: Option<&[u16]>, x: usize) -> bool {
        row.and_then(|r| r.get(x)).is_some_and(|&c| c >= SOLID_THRESHOLD)
    }

    /// The signed distance (object units, negative inside) of texel (x, y), solid or not, and
    /// the unit gradient of that distance in object space (+y up).
    #[inline(always)]
    fn texel(&self, x: usize, y: usize, solid: bool) -> (f32, [f32; 2]) {
        let sign = if solid { -1.0 } else { 1.0 };
        let index = y * self.width + x;
        let (column_site, row_site) = (self.by_columns[index], self.by_rows[index]);
        if column_site == NO_SITE {
            return (sign * self.far, [1.0, 0.0]);
        }
        let p = [x as f32 + 0.5, y as f32 + 0.5];
        let to_foot = |id: u32| {
            let foot = self.sites[id as usize].foot;
            let d = [p[0] - foot[0], p[1] - foot[1]];
            (d[0] * d[0] + d[1] * d[1], d)
        };
        let (mut distance_sq, mut offset) = to_foot(column_site);
        if row_site != column_site {
            let other = to_foot(row_site);
            if other.0 < distance_sq {
                (distance_sq, offset) = other;
            }
        }
        let (distance, gradient) = if distance_sq > BAND_SQ {
            // One division: packed divisions with idle lanes are very slow on some CPUs.
            let distance = distance_sq.sqrt();
            let inverse = sign / distance;
            (distance, [offset[0] * inverse, offset[1] * inverse])
        } else {
            self.search.nearest(x, y, solid)
        };
        // Object space has +y up: flip the texel-space y component.
        (sign * distance * self.unit, [gradient[0], -gradient[1]])
    }
}

/// Finds a texel's nearest edge segment from the feature transform.
struct EdgeSearch<'a> {
    nearest: &'a [u32],
    width: usize,
    height: usize,
    sites: &'a [EdgeSite],
    neighbours: &'a SiteNeighbours,
}

impl EdgeSearch<'_> {
    /// Unsigned distance (texels) from texel (x, y)'s centre to the nearest edge segment, and
    /// the unit gradient of the signed distance there (texel space, y down): away from the foot
    /// point outside, towards it inside, the site's outward normal on the edge itself.
    fn nearest(&self, x: usize, y: usize, solid: bool) -> (f32, [f32; 2]) {
        let p = [x as f32 + 0.5, y as f32 + 0.5];
        let (width, height, nearest) = (self.width, self.height, self.nearest);
        let own = nearest[y * width + x];
        let evaluate = |id: u32| {
            let (d2, foot) = distance_sq_to_site(p, &self.sites[id as usize]);
            (d2, foot, id)
        };
        let mut best = evaluate(own);
        // The transform's nearest sites of the 4 neighbours (another part of the edge may be
        // nearer across a Voronoi border), ...
        let mut last = own;
        let around = [
            (x > 0).then(|| y * width + x - 1),
            (x + 1 < width).then(|| y * width + x + 1),
            (y > 0).then(|| (y - 1) * width + x),
            (y + 1 < height).then(|| (y + 1) * width + x),
        ];
        for index in around.into_iter().flatten() {
            let id = nearest[index];
            if id != last && id != own {
                last = id;
                let candidate = evaluate(id);
                if candidate.0 < best.0 {
                    best = candidate;
                }
            }
        }
        // ... then walk along the edge while a neighbouring site's segment is nearer: the
        // nearest edge point need not lie on the segment holding the true foot point.
        for _ in 0..MAX_EDGE_WALK {
            let from = best.2;
            for &id in self.neighbours.of(from) {
                let candidate = evaluate(id);
                if candidate.0 < best.0 {
                    best = candidate;
                }
            }
            if best.2 == from {
                break;
            }
        }
        let (distance_sq, foot, id) = best;
        let distance = distance_sq.sqrt();
        let gradient = if distance > 1e-4 {
            // One division: packed divisions with idle lanes are very slow on some CPUs.
            let inverse = (if solid { -1.0 } else { 1.0 }) / distance;
            [(p[0] - foot[0]) * inverse, (p[1] - foot[1]) * inverse]
        } else {
            self.sites[id as usize].normal
        };
        (distance, gradient)
    }
}
