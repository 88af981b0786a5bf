//! The near-edge search of the shape bake: a texel with an edge segment within [`BAND`] texels
//! takes its distance to the nearest edge segment (beyond, its nearest foot point's).
//!
//! Every segment stamps, once per bake, the texels within [`BAND`] of its bounding box with its
//! distance to them, and each texel keeps the nearest segment that stamped it: every texel
//! within [`BAND`] of a segment holds the nearest of *all* segments,
//! exactly, for about 18 rows of a tile (8 texels each, one vector with AVX2) per segment,
//! whatever the edge's shape (corners with long arms, edges a texel apart, noise). The stamped
//! texels are kept in tiles of [`TILE`] × [`TILE`] allocated where the edge passes, so the memory
//! follows the edge's length. The stamps run on one thread while the other extracts the
//! triangulation and builds the walk's tables; the texel pass only looks a texel up.

use crate::bake::build::in_build;
use rayon::prelude::*;

use super::build::Build;
use super::sites::{EdgeSite, SEGMENT_HALF_LENGTH, Sites};

/// Distance (texels) to the nearest edge segment within which a texel takes that segment's
/// distance rather than its nearest foot's.
pub(super) const BAND: f32 = 3.0;

/// How far (texels) beyond [`BAND`] a stamp reaches: float rounding never leaves a texel that
/// needs a segment without it.
const STAMP_SLACK: f32 = 1e-3;

/// Side of the square tiles of stamped texels; also the texels of a tile row that
/// [`EdgeSearch::nearest_in_tile_row`] computes side by side.
pub(super) const TILE: usize = 8;

/// No tile (the edge does not pass near) or no segment (not stamped).
const NONE: u32 = u32::MAX;

/// A tile's texels, by row: the nearest segment's squared distance (texels²) and number (site ×
/// 2 + arm, its bits in a float lane so that the stamps' selects are blends), [`NONE`] where
/// none stamped it. A stamp computes a whole row of a tile at once.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Tile {
    distance_sq: [[f32; TILE]; TILE],
    segment: [[f32; TILE]; TILE],
}

const EMPTY_TILE: Tile =
    Tile { distance_sq: [[f32::INFINITY; TILE]; TILE], segment: [[f32::from_bits(NONE); TILE]; TILE] };

/// A stamped tile as the texel pass reads it: per texel the nearest segment's number where it
/// lies within [`BAND`], else [`NONE`] (half a [`Tile`]: the distances are done with once the
/// stamps are).
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct NearTile {
    segment: [[u32; TILE]; TILE],
}

impl NearTile {
    fn of(tile: &Tile) -> Self {
        Self {
            segment: std::array::from_fn(|row| {
                std::array::from_fn(|k| {
                    let within = tile.distance_sq[row][k] <= BAND * BAND;
                    if within { tile.segment[row][k].to_bits() } else { NONE }
                })
            }),
        }
    }
}

/// One edge segment: its centre, unit direction and half length (texels, y down).
#[derive(Clone, Copy)]
struct Segment {
    centre: [f32; 2],
    direction: [f32; 2],
    half_length: f32,
}

impl Segment {
    /// The segment from `a` to `b` (a point for `a == b`).
    fn between(a: [f32; 2], b: [f32; 2]) -> Self {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy);
        let direction = if length > 0.0 { [dx / length, dy / length] } else { [0.0, 0.0] };
        Self { centre: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], direction, half_length: 0.5 * length }
    }

    /// Squared distance (texels²) from `p`, and `p` less the nearest point; the arithmetic of
    /// the grouped search.
    fn offset_from(&self, p: [f32; 2]) -> (f32, [f32; 2]) {
        let v = [p[0] - self.centre[0], p[1] - self.centre[1]];
        let along = v[0] * self.direction[0] + v[1] * self.direction[1];
        let h = self.half_length;
        let along = if along > h {
            h
        } else if along < -h {
            -h
        } else {
            along
        };
        let d = [v[0] - along * self.direction[0], v[1] - along * self.direction[1]];
        (d[0] * d[0] + d[1] * d[1], d)
    }
}

/// A site's edge: one segment of length 2 × [`SEGMENT_HALF_LENGTH`] through its foot along the
/// tangent, or a corner's two arms.
#[derive(Clone, Copy)]
struct SiteSegments {
    segments: [Segment; 2],
    count: usize,
}

impl SiteSegments {
    fn of(site: &EdgeSite, sites: &Sites) -> Self {
        match sites.arms_of(site) {
            None => {
                let direction = [-site.normal[1], site.normal[0]];
                let segment = Segment { centre: site.foot, direction, half_length: SEGMENT_HALF_LENGTH };
                Self { segments: [segment; 2], count: 1 }
            }
            Some([first, second]) => Self {
                segments: [Segment::between(site.foot, first), Segment::between(site.foot, second)],
                count: 2,
            },
        }
    }
}

/// Every texel near the edge with its nearest edge segment, rebuilt for each bake (the grid of
/// tile numbers keeps its memory; the tiles, 4 bytes a texel near the edge, are made afresh).
#[derive(Default)]
pub(super) struct NearField {
    /// Tiles per row of tiles.
    tiles_wide: usize,
    /// Per tile of the domain (row-major), its index in its band's tiles, or [`NONE`].
    tile_of: Vec<u32>,
    /// Per band of [`BAND_TILE_ROWS`] rows of tiles, its tiles (kept as the bands made them:
    /// put one after the other, they would be held twice while copied).
    bands: Vec<Vec<NearTile>>,
    /// The stamps as stamped, distances included, for the tests.
    #[cfg(test)]
    stamped: Vec<Vec<Tile>>,
}

impl NearField {
    /// Stamps the segments of `sites` into the texels of a `width × height` domain. On x86-64
    /// CPUs with AVX2 the stamps run compiled for it (a tile's row is one vector instead of two),
    /// the same operations in the same order.
    pub fn rebuild(&mut self, sites: &Sites, width: usize, height: usize) {
        self.rebuild_with(sites, width, height, Build::for_this_cpu());
    }

    /// [`Self::rebuild`] with the stamps built as `build` says. The domain's rows of tiles are
    /// stamped in bands of [`BAND_TILE_ROWS`], in parallel: each band stamps, in site order, the
    /// segments that reach it (sites are in row order: one range of them), clipped to its rows,
    /// into tiles of its own. So every texel sees the same segments in the same order as one
    /// pass over all would give it.
    #[allow(unsafe_code)]
    pub fn rebuild_with(&mut self, all: &Sites, width: usize, height: usize, build: Build) {
        let sites = &all.list[..];
        self.tiles_wide = width.div_ceil(TILE);
        let tiles_wide = self.tiles_wide;
        self.tile_of.clear();
        self.tile_of.resize(tiles_wide * height.div_ceil(TILE), NONE);
        self.bands.clear();
        if tiles_wide == 0 {
            return;
        }
        // How far (rows) a site's stamps reach from its pixel: its segments' ends, and the band.
        let reach = sites
            .iter()
            .map(|site| {
                let centre_y = site.pixel.1 as f32 + 0.5;
                let ends = match all.arms_of(site) {
                    None => {
                        [site.foot[1] + SEGMENT_HALF_LENGTH, site.foot[1] - SEGMENT_HALF_LENGTH, site.foot[1]]
                    }
                    Some([first, second]) => [site.foot[1], first[1], second[1]],
                };
                ends.iter().fold(0.0f32, |reach, &end| reach.max((end - centre_y).abs()))
            })
            .fold(0.0f32, f32::max);
        let reach = (reach + BAND + STAMP_SLACK) as usize + 2;
        let band_tiles = tiles_wide * BAND_TILE_ROWS;
        let bands: Vec<(Vec<NearTile>, Vec<Tile>)> = self
            .tile_of
            .par_chunks_mut(band_tiles)
            .enumerate()
            .map(|(band, tile_of)| {
                let rows = band * BAND_TILE_ROWS * TILE..((band + 1) * BAND_TILE_ROWS * TILE).min(height);
                let first = sites.partition_point(|site| (site.pixel.1 as usize) + reach < rows.start);
                let last = sites.partition_point(|site| (site.pixel.1 as usize) < rows.end + reach);
                let mut stamps = BandStamps { rows, tile_of, tiles: Vec::new(), tiles_wide };
                in_build!(
                    build,
                    stamps.stamp_sites(all, first..last, width),
                    stamps.stamp_sites_avx2(all, first..last, width)
                );
                let near = stamps.tiles.iter().map(NearTile::of).collect();
                #[cfg(not(test))]
                let stamped = Vec::new();
                #[cfg(test)]
                let stamped = stamps.tiles;
                (near, stamped)
            })
            .collect();
        #[cfg(test)]
        {
            self.stamped = bands.iter().map(|(_, stamped)| stamped.clone()).collect();
        }
        self.bands = bands.into_iter().map(|(near, _)| near).collect();
    }

    /// The tiles of the band of rows holding texel row `y`.
    #[inline(always)]
    fn band_of(&self, y: usize) -> &[NearTile] {
        &self.bands[y / (TILE * BAND_TILE_ROWS)]
    }

    /// The segments stamped nearest to the texels of the tile row holding texel (x, y) (per
    /// texel [`NONE`] where none lies within [`BAND`]); `None` where no tile was stamped there.
    #[inline(always)]
    fn stamped_row(&self, x: usize, y: usize) -> Option<&[u32; TILE]> {
        let tile = *self.tile_of.get((y / TILE) * self.tiles_wide + x / TILE)?;
        let tile = self.bands.get(y / (TILE * BAND_TILE_ROWS))?.get(tile as usize)?;
        Some(&tile.segment[y % TILE])
    }

    /// The segment stamped nearest to texel (x, y), if one lies within [`BAND`] of it.
    #[inline(always)]
    fn stamped(&self, x: usize, y: usize) -> Option<u32> {
        let number = self.stamped_row(x, y)?[x % TILE];
        (number != NONE).then_some(number)
    }

    /// Which of the `texels` (at most 32) texels of row `y` from column `x` on (a multiple of
    /// [`TILE`]) have a segment within [`BAND`]: bit k for texel x + k. A tile's row is read as
    /// one compare, so the texel pass looks up only those.
    #[inline(always)]
    pub fn near_mask(&self, x: usize, y: usize, texels: usize) -> u32 {
        debug_assert!(x.is_multiple_of(TILE) && texels <= 32);
        let row = &self.tile_of[(y / TILE) * self.tiles_wide..(y / TILE + 1) * self.tiles_wide];
        let mut mask = 0u32;
        for (t, &tile) in row.iter().skip(x / TILE).take(texels.div_ceil(TILE)).enumerate() {
            if tile == NONE {
                continue;
            }
            let segment = &self.band_of(y)[tile as usize].segment[y % TILE];
            let mut bits = 0u32;
            for (k, &number) in segment.iter().enumerate() {
                bits |= u32::from(number != NONE) << k;
            }
            mask |= bits << (t * TILE);
        }
        if texels < 32 { mask & ((1 << texels) - 1) } else { mask }
    }
}

/// Rows of tiles per band of the parallel stamps (64 texel rows).
const BAND_TILE_ROWS: usize = 8;

/// One band's share of the stamps: its rows of texels, its rows of the tile grid (numbers into
/// its own tiles) and those tiles.
struct BandStamps<'a> {
    rows: std::ops::Range<usize>,
    tile_of: &'a mut [u32],
    tiles: Vec<Tile>,
    tiles_wide: usize,
}

impl BandStamps<'_> {
    /// [`Self::stamp_sites`] compiled for AVX2 (a tile's row is one vector instead of two).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn stamp_sites_avx2(&mut self, sites: &Sites, ids: std::ops::Range<usize>, width: usize) {
        self.stamp_sites(sites, ids, width)
    }

    /// Stamps the segments of sites `ids`, in site order, into the band's rows.
    #[inline(always)]
    fn stamp_sites(&mut self, sites: &Sites, ids: std::ops::Range<usize>, width: usize) {
        for id in ids {
            let site = SiteSegments::of(&sites.list[id], sites);
            for (arm, segment) in site.segments[..site.count].iter().enumerate() {
                self.stamp(segment, (id * 2 + arm) as u32, width);
            }
        }
    }

    /// Stamps `segment` (number `number`) into the band's texels within [`BAND`] of its
    /// bounding box, and the rest of those texels' tile rows (which changes no texel's nearest
    /// segment: a texel takes a segment only where it is strictly nearer than all stamped
    /// before).
    #[inline(always)]
    fn stamp(&mut self, segment: &Segment, number: u32, width: usize) {
        let margin = BAND + STAMP_SLACK;
        // The texels whose centre (x + ½) lies within the box, clipped to `within` (`None`:
        // none).
        let texels = |axis: usize, within: std::ops::Range<usize>| {
            let reach = segment.direction[axis].abs() * segment.half_length + margin;
            let (low, high) = (segment.centre[axis] - reach - 0.5, segment.centre[axis] + reach - 0.5);
            // Rounded up and down by truncation (`ceil` and `floor` are library calls on
            // baseline x86-64).
            if within.is_empty() || high.is_nan() || high < within.start as f32 || low >= within.end as f32 {
                return None;
            }
            let first = if low > 0.0 { low as usize + usize::from((low as usize as f32) < low) } else { 0 };
            Some(first.max(within.start)..=(high as usize).min(within.end - 1))
        };
        let (Some(columns), Some(rows)) = (texels(0, 0..width), texels(1, self.rows.clone())) else {
            return;
        };
        let first_tile_row = self.rows.start / TILE;
        for tile_row in rows.start() / TILE..=rows.end() / TILE {
            for tile_column in columns.start() / TILE..=columns.end() / TILE {
                let cell = &mut self.tile_of[(tile_row - first_tile_row) * self.tiles_wide + tile_column];
                if *cell == NONE {
                    *cell = self.tiles.len() as u32;
                    self.tiles.push(EMPTY_TILE);
                }
            }
        }
        let ([centre_x, centre_y], [direction_x, direction_y]) = (segment.centre, segment.direction);
        let (half_length, number) = (segment.half_length, f32::from_bits(number));
        // Texel centres across a tile, from its left side.
        let lane_offset: [f32; TILE] = std::array::from_fn(|k| k as f32 + 0.5);
        for y in rows {
            let vy = (y as f32 + 0.5) - centre_y;
            let tile_row = &self.tile_of[(y / TILE - first_tile_row) * self.tiles_wide..];
            for tile_column in columns.start() / TILE..=columns.end() / TILE {
                let left = (tile_column * TILE) as f32;
                let tile = &mut self.tiles[tile_row[tile_column] as usize];
                let (best, owner) = (&mut tile.distance_sq[y % TILE], &mut tile.segment[y % TILE]);
                // The row is read through `black_box` and written whole: written as a blend of
                // itself, the compiler made it a masked store, and the next segment's read of
                // the same row (its neighbour along the edge) waited for it in full.
                let (old_best, old_owner) = (std::hint::black_box(*best), std::hint::black_box(*owner));
                let (mut new_best, mut new_owner) = (old_best, old_owner);
                for k in 0..TILE {
                    // The same arithmetic as `Segment::offset_from`, a tile's row at once.
                    let vx = left + lane_offset[k] - centre_x;
                    let along = vx * direction_x + vy * direction_y;
                    // Comparisons, not `clamp` (it carries NaN handling that does not vectorize).
                    let along = if along > half_length { half_length } else { along };
                    let along = if along < -half_length { -half_length } else { along };
                    let (dx, dy) = (vx - along * direction_x, vy - along * direction_y);
                    let distance_sq = dx * dx + dy * dy;
                    // Strictly nearer: of equally near segments the first stamped stays.
                    // As a mask and bit operations: selects the compiler keeps as branches.
                    let nearer = 0u32.wrapping_sub(u32::from(distance_sq < old_best[k]));
                    let select = |new: f32, old: f32| {
                        f32::from_bits((new.to_bits() & nearer) | (old.to_bits() & !nearer))
                    };
                    new_best[k] = select(distance_sq, old_best[k]);
                    new_owner[k] = select(number, old_owner[k]);
                }
                (*best, *owner) = (new_best, new_owner);
            }
        }
    }
}

#[cfg(test)]
impl NearField {
    /// Every tile's stamps as bits, in the domain's tile order (`None` for a tile without).
    pub fn stamp_bits(&self) -> Vec<Option<Vec<u32>>> {
        let tile_bits = |tile: &Tile| {
            tile.distance_sq.iter().chain(&tile.segment).flatten().map(|v| v.to_bits()).collect()
        };
        self.tile_of
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let band = &self.stamped[k / (self.tiles_wide * BAND_TILE_ROWS)];
                (t != NONE).then(|| tile_bits(&band[t as usize]))
            })
            .collect()
    }

    /// The distance (texels) from `p` to the nearest segment of any of `sites`, by brute force.
    pub fn brute_force_distance(sites: &Sites, p: [f32; 2]) -> f32 {
        let all = sites
            .list
            .iter()
            .map(|site| SiteSegments::of(site, sites))
            .flat_map(|site| (0..site.count).map(move |k| site.segments[k]));
        all.map(|segment| segment.offset_from(p).0).fold(f32::INFINITY, f32::min).sqrt()
    }
}

/// The distance (texels) from `p` to `segment` (by the stamps' arithmetic) and the unit
/// gradient of the signed distance there (texel space, y down): away from the nearest point
/// outside, towards it inside (`solid`), `normal` (the site's) on the edge itself. Both cases
/// computed and one selected, so that a tile row's lanes run side by side.
#[inline(always)]
fn distance_and_gradient(segment: &Segment, p: [f32; 2], solid: bool, normal: [f32; 2]) -> (f32, [f32; 2]) {
    let (distance_sq, offset) = segment.offset_from(p);
    let distance = distance_sq.sqrt();
    // One division: packed divisions with idle lanes are very slow on some CPUs.
    let inverse = (if solid { -1.0 } else { 1.0 }) / distance;
    let gradient = if distance > 1e-4 { [offset[0] * inverse, offset[1] * inverse] } else { normal };
    (distance, gradient)
}

/// Finds a texel's nearest edge segment from the stamps.
pub(super) struct EdgeSearch<'a> {
    pub near: &'a NearField,
    pub sites: &'a Sites,
}

impl EdgeSearch<'_> {
    /// Unsigned distance (texels) from the centre `p` of texel (x, y) to the nearest edge
    /// segment, and the unit gradient of the signed distance there (texel space, y down): away
    /// from the nearest edge point outside, towards it inside, the site's outward normal on the
    /// edge itself. `None` where no segment lies within [`BAND`]: every segment stamps the
    /// texels within [`BAND`] of it (with [`STAMP_SLACK`] to spare for rounding), so a texel
    /// without holds no segment that near, and takes its nearest foot's distance.
    pub fn nearest(&self, p: [f32; 2], solid: bool) -> Option<(f32, [f32; 2])> {
        let number = self.near.stamped(p[0] as usize, p[1] as usize)?;
        let site = &self.sites.list[number as usize / 2];
        let segment = &SiteSegments::of(site, self.sites).segments[number as usize % 2];
        Some(distance_and_gradient(segment, p, solid, site.normal))
    }

    /// [`Self::nearest`] of the texels `bits` (bit k: texel x + k) of the tile row at column
    /// `x` (a multiple of [`TILE`]) and row `y`, `solid[k]` their sides: per texel its distance
    /// and gradient, `None` where no segment lies within [`BAND`] (or the bit is clear). Where
    /// no lane's segment is a corner's arm, the lanes are computed side by side, each by
    /// [`Self::nearest`]'s `distance_and_gradient` (the same bits), so the square roots and
    /// divisions of a row overlap instead of each waiting for its texel's lookups.
    #[inline(always)]
    pub fn nearest_in_tile_row(
        &self,
        x: usize,
        y: usize,
        bits: u32,
        solid: [bool; TILE],
    ) -> [Option<(f32, [f32; 2])>; TILE] {
        debug_assert!(x.is_multiple_of(TILE));
        let scalar = || {
            std::array::from_fn(|k| {
                if bits >> k & 1 == 0 {
                    return None;
                }
                self.nearest([(x + k) as f32 + 0.5, y as f32 + 0.5], solid[k])
            })
        };
        let Some(numbers) = self.near.stamped_row(x, y) else {
            return scalar();
        };
        let present: [bool; TILE] = std::array::from_fn(|k| bits >> k & 1 == 1 && numbers[k] != NONE);
        // Per lane its site's foot and normal; lanes without a segment read site 0 and are
        // dropped at the end.
        let mut foot = [[0.0f32; 2]; TILE];
        let mut normal = [[0.0f32; 2]; TILE];
        let mut any_corner = false;
        for k in 0..TILE {
            let site = &self.sites.list[if present[k] { numbers[k] as usize / 2 } else { 0 }];
            any_corner |= self.sites.arms_of(site).is_some();
            (foot[k], normal[k]) = (site.foot, site.normal);
        }
        if any_corner {
            return scalar();
        }
        let mut found = [(0.0f32, [0.0f32; 2]); TILE];
        for k in 0..TILE {
            // `SiteSegments::of` of a plain site, lane by lane.
            let segment = Segment {
                centre: foot[k],
                direction: [-normal[k][1], normal[k][0]],
                half_length: SEGMENT_HALF_LENGTH,
            };
            found[k] =
                distance_and_gradient(&segment, [(x + k) as f32 + 0.5, y as f32 + 0.5], solid[k], normal[k]);
        }
        std::array::from_fn(|k| present[k].then_some(found[k]))
    }
}
