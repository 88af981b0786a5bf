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

use super::edt::NO_SITE;
use super::pack::{ShapeMapRgba8, distance_range, rgba8_texel, unorm8};
use super::sites::{DomainCoverage, EdgeSite, SiteNeighbours, distance_sq_to_site};
use super::transform::{FootVoronoi, NearestRow, ROW_BAND};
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
    /// The Delaunay triangulation of the sites' feet.
    pub transform_ms: f64,
    /// The walk of every row through the feet's Voronoi diagram fused with every texel's
    /// sub-texel distance, gradient and packing.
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
    voronoi: FootVoronoi,
    distances: Vec<f32>,
    /// Per band of rows, the lowest and highest distance seen in each lane of the row chunks.
    band_ranges: Vec<([f32; RUN_CHUNK], [f32; RUN_CHUNK])>,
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
        // Every texel is written below: resizing without clearing saves a pass over memory.
        map.texels.resize(width * domain.height as usize, [0.0; 4]);
        self.voronoi.rows_in_bands(map.texels.par_chunks_mut(width * ROW_BAND), |band, y, dy, sites| {
            let row = &mut band[dy * width..(dy + 1) * width];
            solver.solve_row(y, sites, |x, chunk| {
                for (k, texel) in row[x..x + chunk.len].iter_mut().enumerate() {
                    let solid = if chunk.solid[k] { 1.0 } else { 0.0 };
                    *texel = [chunk.gradient_r[k], chunk.gradient_y[k], chunk.distance[k], solid];
                }
            });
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
        // Every texel is written below: resizing without clearing saves a pass over memory.
        distances.resize(texel_count, 0.0);
        map.domain = domain;
        map.texels.resize(texel_count, [0; 4]);
        let mut band_ranges = std::mem::take(&mut self.band_ranges);
        band_ranges.clear();
        band_ranges.resize(
            texel_count.div_ceil(width * ROW_BAND),
            ([f32::INFINITY; RUN_CHUNK], [f32::NEG_INFINITY; RUN_CHUNK]),
        );
        let solver = self.solver(profile, domain, &sites);
        self.voronoi.rows_in_bands(
            map.texels
                .par_chunks_mut(width * ROW_BAND)
                .zip(distances.par_chunks_mut(width * ROW_BAND))
                .zip(band_ranges.par_iter_mut()),
            |((texels, distances), range), y, dy, nearest| {
                let row = dy * width..(dy + 1) * width;
                let (texels, distances) = (&mut texels[row.clone()], &mut distances[row]);
                solver.solve_row(y, nearest, |x, chunk| {
                    let n = chunk.len;
                    // Fixed-size loops over the whole chunk vectorize; lanes past `n` are
                    // finite copies of real texels' values and are not written out.
                    let (low, high) = range;
                    let mut packed = [[0u8; 4]; RUN_CHUNK];
                    for k in 0..RUN_CHUNK {
                        let d = chunk.distance[k];
                        low[k] = if d < low[k] { d } else { low[k] };
                        high[k] = if d > high[k] { d } else { high[k] };
                        // B is filled in once the distance range is known.
                        packed[k] =
                            rgba8_texel([chunk.gradient_r[k], chunk.gradient_y[k]], 0, chunk.solid[k]);
                    }
                    texels[x..x + n].copy_from_slice(&packed[..n]);
                    distances[x..x + n].copy_from_slice(&chunk.distance[..n]);
                });
            },
        );
        let (min, max) = band_ranges.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |range, (low, high)| {
            (low.iter().fold(range.0, |a, &b| a.min(b)), high.iter().fold(range.1, |a, &b| a.max(b)))
        });
        let (offset, scale) = distance_range(min, max);
        let inverse_scale = 1.0 / scale;
        map.texels.par_iter_mut().zip(distances.par_iter()).for_each(|(texel, &distance)| {
            texel[2] = unorm8((distance - offset) * inverse_scale);
        });
        map.distance_offset = offset;
        map.distance_scale = scale;
        self.distances = distances;
        self.band_ranges = band_ranges;
        self.timings.distance_ms = lap();
    }

    /// Steps 1–3: edge sites, refined normals, and the Voronoi diagram of their feet (into
    /// `self`; the rows are walked through it in step 4).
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

        // 3. The Voronoi diagram of the feet, through which step 4 finds every texel's nearest.
        self.feet.clear();
        self.feet.extend(sites.iter().map(|site| site.foot));
        self.voronoi.prepare(&self.feet, width, height);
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
        TexelSolver {
            profile,
            pad: width - profile.width() as usize,
            unit: 1.0 / profile.width() as f32,
            far: (width as f32).hypot(height as f32) * 2.0 / profile.width() as f32,
            search: EdgeSearch { voronoi: &self.voronoi, sites, neighbours: &self.neighbours },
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

/// Step 4: the sub-texel distance and gradient of any texel, from the site with its nearest
/// foot point.
struct TexelSolver<'a> {
    profile: &'a Profile,
    pad: usize,
    /// Object units per texel.
    unit: f32,
    /// The distance (object units) reported where there is no edge at all.
    far: f32,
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

    /// Calls `emit(x, chunk)` for consecutive chunks of row `y`, given each texel's nearest
    /// site and foot point (`nearest`; [`NO_SITE`]: no edge anywhere), with each texel's signed
    /// distance (object units, negative inside), unit gradient (object space, +y up) and
    /// solidity; `x` is the chunk's first texel.
    #[inline(always)]
    fn solve_row(&self, y: usize, nearest: &NearestRow, mut emit: impl FnMut(usize, &RunChunk)) {
        let coverage = self.coverage_row(y).unwrap_or(&[]);
        let mut chunk = RunChunk::default();
        let centre_y = y as f32 + 0.5;
        let width = nearest.width;
        if nearest.site.first() == Some(&NO_SITE) {
            for x in (0..width).step_by(RUN_CHUNK) {
                let n = RUN_CHUNK.min(width - x);
                // Lanes past `n` repeat the last texel, as below.
                for k in 0..RUN_CHUNK {
                    let solid = coverage.get(x + k.min(n - 1)).is_some_and(|&c| c >= SOLID_THRESHOLD);
                    let sign = if solid { -1.0 } else { 1.0 };
                    chunk.solid[k] = solid;
                    (chunk.distance[k], chunk.gradient_r[k], chunk.gradient_y[k]) =
                        (sign * self.far, 1.0, 0.0);
                }
                chunk.len = n;
                emit(x, &chunk);
            }
            return;
        }
        let (mut foot_x, mut foot_y) = ([0.0f32; RUN_CHUNK], [0.0f32; RUN_CHUNK]);
        for x in (0..width).step_by(RUN_CHUNK) {
            let n = RUN_CHUNK.min(width - x);
            if n == RUN_CHUNK {
                foot_x.copy_from_slice(&nearest.foot_x[x..x + RUN_CHUNK]);
                foot_y.copy_from_slice(&nearest.foot_y[x..x + RUN_CHUNK]);
            } else {
                // Lanes past `n` repeat the last texel so every lane stays finite.
                for k in 0..RUN_CHUNK {
                    (foot_x[k], foot_y[k]) =
                        (nearest.foot_x[x + k.min(n - 1)], nearest.foot_y[x + k.min(n - 1)]);
                }
            }
            if x + RUN_CHUNK <= coverage.len() {
                for (solid, &c) in chunk.solid.iter_mut().zip(&coverage[x..x + RUN_CHUNK]) {
                    *solid = c >= SOLID_THRESHOLD;
                }
            } else {
                for k in 0..RUN_CHUNK {
                    chunk.solid[k] = coverage.get(x + k.min(n - 1)).is_some_and(|&c| c >= SOLID_THRESHOLD);
                }
            }
            let mut near = false;
            for k in 0..RUN_CHUNK {
                let sign = if chunk.solid[k] { -1.0 } else { 1.0 };
                let dx = (x + k.min(n - 1)) as f32 + 0.5 - foot_x[k];
                let dy = centre_y - foot_y[k];
                let distance_sq = dx * dx + dy * dy;
                near |= distance_sq <= BAND_SQ;
                let distance = distance_sq.sqrt();
                let inverse = sign / distance;
                chunk.distance[k] = sign * distance * self.unit;
                // Object space has +y up: flip the texel-space y component.
                chunk.gradient_r[k] = dx * inverse;
                chunk.gradient_y[k] = -dy * inverse;
            }
            if near {
                // Within 3 texels of the foot point: search the edge segments themselves.
                for k in 0..n {
                    let p = [(x + k) as f32 + 0.5, centre_y];
                    let (dx, dy) = (p[0] - foot_x[k], p[1] - foot_y[k]);
                    if dx * dx + dy * dy <= BAND_SQ {
                        let solid = chunk.solid[k];
                        let (distance, gradient) = self.search.nearest(p, solid, nearest.site[x + k]);
                        let sign = if solid { -1.0 } else { 1.0 };
                        chunk.distance[k] = sign * distance * self.unit;
                        (chunk.gradient_r[k], chunk.gradient_y[k]) = (gradient[0], -gradient[1]);
                    }
                }
                // Lanes past `n` repeat the last texel, whose values may have changed.
                for k in n..RUN_CHUNK {
                    chunk.distance[k] = chunk.distance[n - 1];
                }
            }
            chunk.len = n;
            emit(x, &chunk);
        }
    }
}

/// Texels solved at once along a row, a multiple of the vector width.
const RUN_CHUNK: usize = 16;

/// One chunk of a row of texels: signed distance (object units), unit gradient (object space,
/// +y up) and solidity, for the first `len` lanes.
#[derive(Default)]
struct RunChunk {
    distance: [f32; RUN_CHUNK],
    gradient_r: [f32; RUN_CHUNK],
    gradient_y: [f32; RUN_CHUNK],
    solid: [bool; RUN_CHUNK],
    len: usize,
}

/// Finds a texel's nearest edge segment from the site with its nearest foot point.
struct EdgeSearch<'a> {
    voronoi: &'a FootVoronoi,
    sites: &'a [EdgeSite],
    neighbours: &'a SiteNeighbours,
}

impl EdgeSearch<'_> {
    /// Unsigned distance (texels) from the texel centre `p` to the nearest edge segment, and
    /// the unit gradient of the signed distance there (texel space, y down): away from the foot
    /// point outside, towards it inside, the site's outward normal on the edge itself. `own` is
    /// the site with the nearest foot point.
    fn nearest(&self, p: [f32; 2], solid: bool, own: u32) -> (f32, [f32; 2]) {
        let evaluate = |id: u32| {
            let (d2, foot) = distance_sq_to_site(p, &self.sites[id as usize]);
            (d2, foot, id)
        };
        let mut best = evaluate(own);
        // The sites of the neighbouring Voronoi cells (another part of the edge may hold the
        // nearest segment point though not the nearest foot), ...
        for &id in self.voronoi.neighbours(own) {
            let candidate = evaluate(id);
            if candidate.0 < best.0 {
                best = candidate;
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

#[cfg(test)]
mod timing {
    use super::*;

    /// Development aid: `cargo test --release -p profile_painter --lib timing -- --ignored
    /// --nocapture` prints single-thread costs of the row walk and the texel pass.
    #[test]
    #[ignore]
    fn row_walk_and_texel_pass_costs() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        pool.install(|| {
            let profile = crate::demo::vase(1024, 1024).unwrap();
            let mut baker = ShapeBaker::default();
            let mut map = ShapeMapRgba8::default();
            baker.bake_rgba8_into(&profile, ShapeBakeOptions::default(), &mut map);
            let mut lap = stopwatch();
            let (domain, sites) = baker.prepare(&profile, ShapeBakeOptions::default(), &mut lap);
            let width = domain.width as usize;
            let mut sink = vec![0u32; width * domain.height as usize];
            let mut best = [f64::INFINITY; 2];
            for _ in 0..15 {
                let start = std::time::Instant::now();
                baker.voronoi.rows_in_bands(sink.par_chunks_mut(width * ROW_BAND), |band, _, dy, nearest| {
                    band[dy * width] = nearest.site[width / 2];
                });
                best[0] = best[0].min(start.elapsed().as_secs_f64() * 1e3);
                let solver = baker.solver(&profile, domain, &sites);
                let start = std::time::Instant::now();
                baker.voronoi.rows_in_bands(sink.par_chunks_mut(width * ROW_BAND), |band, y, dy, nearest| {
                    solver.solve_row(y, nearest, |x, chunk| {
                        band[dy * width + x] = chunk.distance[0].to_bits() ^ chunk.gradient_r[3].to_bits();
                    });
                });
                best[1] = best[1].min(start.elapsed().as_secs_f64() * 1e3);
            }
            println!("1 thread, 1024²: walk {:.2} ms, walk + texel pass {:.2} ms", best[0], best[1]);
        });
    }
}
