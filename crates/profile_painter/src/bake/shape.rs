//! The shape map: signed distance to the profile's edge with sub-texel accuracy from the
//! anti-aliased coverage, its unit gradient, and the binary shape.
//!
//! Method (an anti-aliased EDT in the spirit of Gustavson & Strand 2011, made exact):
//! 1. Edge sites: every fractional pixel with a 4-neighbour across the coverage-½ threshold,
//!    and every full pixel touching an empty one (and vice versa). For each, the coverage
//!    gradient (3 × 3, √2-weighted) gives the edge normal, and the coverage gives the edge's
//!    offset from the pixel centre exactly for a straight edge (Gustavson's `edgedf`): the site
//!    is a short edge segment.
//! 2. Each site's normal is re-estimated from the distance to the segments around it, which is
//!    smooth where the coverage gradient is poor (barely touched pixels).
//! 3. Every texel's nearest site foot point, exactly: each row of texels follows the cells of
//!    the Voronoi diagram of the feet it crosses (`bake::voronoi`, from their Delaunay
//!    triangulation in `bake::delaunay`).
//! 4. Within 3 texels of its foot point, a texel takes the nearest of all edge segments (exact,
//!    from the segments' stamps of the texels near them: `bake::near_field`); beyond, the foot
//!    point is accurate to ≈ 1/(8 × distance) texel (`bake::texel`). The gradient is the unit vector from
//!    the nearest point, so it is unit length by construction; the sign comes from the texel's
//!    own solidity (negative inside).
//! 5. The RGBA8 layout is packed in the same pass, its distance range bounded beforehand from
//!    the Voronoi vertices ([`ShapeBaker::bake_rgba8_into`]).
//!
//! The axis (column 0's left edge) is not an edge: coverage is mirrored across it, so a solid
//! touching the axis continues through it, as the solid of revolution does.

use rayon::prelude::*;

use super::far_sites;
use super::near_field::{BAND, EdgeSearch, NearField};
use super::pack::{ShapeMapRgba8, distance_range};
use super::sites::{DomainCoverage, SiteRows, Sites};
use super::texel::{BlueMapping, RANGE_LANES, RowScratch, TexelSolver};
use super::voronoi::{FootVoronoi, ROW_BAND, ROW_CHUNK};
use crate::profile::{Profile, SOLID_THRESHOLD};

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
    /// Finding the edge sites and indexing them by row.
    pub sites_ms: f64,
    /// Refining the site normals.
    pub refine_ms: f64,
    /// Making corner sites.
    pub corners_ms: f64,
    /// Choosing the sites whose feet the far field needs (`bake::far_sites`; 0 where sites
    /// are sparse and all are triangulated).
    pub far_field_ms: f64,
    /// The Delaunay triangulation of the sites' feet, then the Voronoi walk's tables and the
    /// sites' neighbour lists (and for RGBA8 the distance bounds) beside the near-edge stamps.
    pub triangulation_ms: f64,
    /// Every row through the feet's Voronoi diagram, fused with every texel's sub-texel
    /// distance, gradient and packing (for RGBA8 both passes where it packs twice).
    pub distance_ms: f64,
    /// How many times the RGBA8 bake packed the texels: 1, or 2 where a distance fell outside
    /// the range bounded beforehand.
    pub rgba8_passes: u32,
    /// How many edge sites the bake found.
    pub sites: usize,
    /// How many of them it triangulated for the far field (`bake::far_sites`).
    pub far_field_sites: usize,
    /// How many of them are corner sites.
    pub corner_sites: usize,
}

/// Reusable memory of the shape bake: a baker kept between bakes (as the editor does) does not
/// re-fault tens of megabytes of fresh pages each time.
#[derive(Default)]
pub struct ShapeBaker {
    timings: BakeTimings,
    site_rows: SiteRows,
    feet: Vec<[f32; 2]>,
    voronoi: FootVoronoi,
    /// The texels near the edge with their nearest edge segment.
    near: NearField,
    /// Per band of rows, the scratch of its current row.
    row_scratch: Vec<RowScratch>,
    /// Per band of rows, the lowest and highest distance seen in each of [`RANGE_LANES`] lanes.
    band_ranges: Vec<([f32; RANGE_LANES], [f32; RANGE_LANES])>,
    /// The last bake triangulated only the sites of the far field (dense sites).
    far_field_only: bool,
    /// Tests force the far-field filter on or off.
    #[cfg(test)]
    pub(super) filter_override: Option<bool>,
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
        let (domain, sites, ()) = self.prepare(profile, options, &mut lap, |_, _| ());
        let width = domain.width as usize;
        map.domain = domain;
        // Every texel is written below: resizing without clearing saves a pass over memory.
        map.texels.resize(width * domain.height as usize, [0.0; 4]);
        let mut row_scratch = std::mem::take(&mut self.row_scratch);
        row_scratch.resize_with(map.texels.len().div_ceil(width * ROW_BAND), RowScratch::default);
        let solver = self.solver(profile, domain, &sites);
        self.voronoi.rows_in_bands(
            map.texels.par_chunks_mut(width * ROW_BAND).zip(row_scratch.par_iter_mut()),
            |(band, scratch), y, dy, nearest| {
                let row = &mut band[dy * width..(dy + 1) * width];
                solver.solve_row(y, nearest, scratch, |x, chunk| {
                    for (k, texel) in row[x..].iter_mut().take(ROW_CHUNK).enumerate() {
                        // −1 (solid) → 1, +1 (empty) → 0, exactly.
                        let solid = (1.0 - chunk.sign[k]) * 0.5;
                        *texel = [chunk.gradient_r[k], chunk.gradient_y[k], chunk.distance[k], solid];
                    }
                });
            },
        );
        self.row_scratch = row_scratch;
        self.timings.distance_ms = lap();
    }

    /// Bakes straight into the paper's RGBA8 layout, reusing `map`'s memory. R, G and A are
    /// those of [`ShapeMap::to_rgba8`] of the float map; B is quantized in one pass with the
    /// distance range bounded beforehand from the Voronoi diagram (the circumradii of its
    /// vertices and the border texels' distances): it contains the field's own range and is at
    /// most a texel or two wider at either end (and reaches at least 2 texels to either side).
    /// Where a texel falls outside it, the texels are packed again with the field's own range
    /// ([`BakeTimings::rgba8_passes`] is then 2).
    pub fn bake_rgba8_into(&mut self, profile: &Profile, options: ShapeBakeOptions, map: &mut ShapeMapRgba8) {
        let mut lap = stopwatch();
        let (domain, sites, bounds) = self.prepare(profile, options, &mut lap, |voronoi, coverage| {
            voronoi.distance_bounds(|x, y| coverage.solid(x, y))
        });
        // With the far field's sites only, texels within the band (their distance at most
        // `BAND`) may lie in cells of sites farther away.
        let bounds = if self.far_field_only && !sites.list.is_empty() {
            let padded = domain.width > profile.width() || domain.height > profile.height();
            let solid = profile.coverage().iter().any(|&c| c >= SOLID_THRESHOLD);
            let empty = padded || profile.coverage().iter().any(|&c| c < SOLID_THRESHOLD);
            let near = [solid, empty].map(|side| if side { f64::from(BAND) } else { 0.0 });
            let far = bounds.unwrap_or([0.0; 2]);
            Some([far[0].max(near[0]), far[1].max(near[1])])
        } else {
            bounds
        };
        map.domain = domain;
        map.texels.resize(domain.width as usize * domain.height as usize, [0; 4]);
        let mut band_ranges = std::mem::take(&mut self.band_ranges);
        let mut row_scratch = std::mem::take(&mut self.row_scratch);
        let solver = self.solver(profile, domain, &sites);
        let unit = solver.unit as f64;
        let predicted = bounds.map(|[inside, outside]| ((-inside * unit) as f32, (outside * unit) as f32));
        let (offset, scale) = predicted.map_or((0.0, 1.0), |(low, high)| distance_range(low, high));
        let (min, max) =
            pack_rows(&self.voronoi, &solver, map, &mut band_ranges, &mut row_scratch, offset, scale);
        let (offset, scale, passes) = match predicted {
            Some((low, high)) if low <= min && max <= high => (offset, scale, 1),
            _ => {
                let (offset, scale) = distance_range(min, max);
                pack_rows(&self.voronoi, &solver, map, &mut band_ranges, &mut row_scratch, offset, scale);
                (offset, scale, 2)
            }
        };
        self.timings.rgba8_passes = passes;
        map.distance_offset = offset;
        map.distance_scale = scale;
        self.band_ranges = band_ranges;
        self.row_scratch = row_scratch;
        self.timings.distance_ms = lap();
    }

    /// Steps 1–3: edge sites, refined normals, and the Voronoi diagram of their feet (into
    /// `self`; the rows are walked through it in step 4), with `with_diagram(diagram,
    /// coverage)`'s result: it runs once the diagram is done, beside the near-edge stamps.
    pub(super) fn prepare<R: Send>(
        &mut self,
        profile: &Profile,
        options: ShapeBakeOptions,
        lap: &mut impl FnMut() -> f64,
        with_diagram: impl FnOnce(&FootVoronoi, &DomainCoverage) -> R + Send,
    ) -> (MapDomain, Sites, R) {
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
        let mut sites = Sites { list: coverage.find_sites(width, height), arms: Vec::new() };
        self.site_rows.rebuild(&sites.list, width, height);
        self.timings.sites_ms = lap();

        // 2. Better normals, then sharp corners.
        coverage.refine_normals(&mut sites.list, &self.site_rows, width, height);
        self.timings.refine_ms = lap();
        coverage.sharpen_corners(&mut sites, &self.site_rows);
        self.timings.corner_sites = sites.arms.len();
        self.site_rows.release_grid();
        self.timings.corners_ms = lap();

        // 3. The Voronoi diagram of the feet, through which step 4 finds every texel's nearest:
        // the triangulation's mesh (both threads: its halves), then its edges and triangles and
        // the walk's tables beside the near-edge stamps (step 4's segments for the texels near
        // the edge), which wait until then so that the halves do not wait for them.
        // Where sites are dense, only those bordering open space (`bake::far_sites`).
        self.feet.clear();
        self.far_field_only = far_sites::worth_filtering(sites.list.len(), width, height);
        #[cfg(test)]
        if let Some(filter) = self.filter_override {
            self.far_field_only = filter;
        }
        if self.far_field_only {
            let keep = far_sites::far_field_sites(&sites.list, width, height);
            self.feet
                .extend(sites.list.iter().zip(keep).filter(|(_, keep)| *keep).map(|(site, _)| site.foot));
        } else {
            self.feet.extend(sites.list.iter().map(|site| site.foot));
        }
        self.timings.far_field_ms = lap();
        (self.timings.sites, self.timings.far_field_sites) = (sites.list.len(), self.feet.len());
        self.voronoi.triangulate(&self.feet, width, height);
        let (voronoi, near, site_list, coverage) = (&mut self.voronoi, &mut self.near, &sites, &coverage);
        let (diagram_result, ()) = rayon::join(
            || {
                voronoi.build_tables();
                with_diagram(voronoi, coverage)
            },
            || near.rebuild(site_list, width, height),
        );
        self.voronoi.release_vertices();
        self.timings.triangulation_ms = lap();
        (domain, sites, diagram_result)
    }

    pub(super) fn solver<'a>(
        &'a self,
        profile: &'a Profile,
        domain: MapDomain,
        sites: &'a Sites,
    ) -> TexelSolver<'a> {
        let (width, height) = (domain.width as usize, domain.height as usize);
        TexelSolver {
            profile,
            pad: width - profile.width() as usize,
            unit: 1.0 / profile.width() as f32,
            far_texels: (width as f32).hypot(height as f32) * 2.0,
            search: EdgeSearch { near: &self.near, sites },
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

/// Solves and packs every texel of `map` (its domain and size set) with B quantized as
/// `(d − offset) / scale`; returns the lowest and highest distance solved (object units).
fn pack_rows(
    voronoi: &FootVoronoi,
    solver: &TexelSolver,
    map: &mut ShapeMapRgba8,
    band_ranges: &mut Vec<([f32; RANGE_LANES], [f32; RANGE_LANES])>,
    row_scratch: &mut Vec<RowScratch>,
    offset: f32,
    scale: f32,
) -> (f32, f32) {
    let width = map.domain.width as usize;
    let bands = map.texels.len().div_ceil(width * ROW_BAND);
    band_ranges.clear();
    band_ranges.resize(bands, ([f32::INFINITY; RANGE_LANES], [f32::NEG_INFINITY; RANGE_LANES]));
    row_scratch.resize_with(bands, RowScratch::default);
    let blue = BlueMapping::new(offset, scale, solver.unit);
    voronoi.rows_in_bands(
        map.texels
            .par_chunks_mut(width * ROW_BAND)
            .zip(band_ranges.par_iter_mut())
            .zip(row_scratch.par_iter_mut()),
        |((texels, (low, high)), scratch), y, dy, nearest| {
            let texels = &mut texels[dy * width..(dy + 1) * width];
            solver.pack_row(y, nearest, scratch, blue, texels, [low, high]);
        },
    );
    // Signed texels to object units: multiplying by a positive factor keeps the order, so this
    // is the extreme of the texels' distances in object units.
    let (low, high) = band_ranges.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |range, (low, high)| {
        (low.iter().fold(range.0, |a, &b| a.min(b)), high.iter().fold(range.1, |a, &b| a.max(b)))
    });
    (low * solver.unit, high * solver.unit)
}

#[cfg(test)]
mod nearest_foot {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// On the sites of real profiles (anti-aliased blobs, hard rectangles, thin lines, with
        /// padding: collinear and cocircular feet, corners, duplicates), the row walk finds
        /// every texel's nearest foot, against a brute-force search over all feet.
        #[test]
        fn the_row_walk_finds_every_texels_nearest_foot(
            width in 1u32..40,
            height in 1u32..40,
            pad in 0u32..4,
            shapes in prop::collection::vec((0.0f32..40.0, 0.0f32..40.0, 0.5f32..12.0, 0u8..3), 0..4),
        ) {
            let profile = profile_of_shapes(width, height, &shapes);
            let options = ShapeBakeOptions { pad_texels: pad };
            let mut baker = ShapeBaker::default();
            let mut lap = stopwatch();
            let (domain, _, ()) = baker.prepare(&profile, options, &mut lap, |_, _| ());
            let wrong = baker.voronoi.first_wrong_texel(&baker.feet, 1e-3);
            prop_assert!(wrong.is_none(), "{}×{}: {:?}", domain.width, domain.height, wrong);
        }

        /// On the same kinds of profiles, every texel within the band of the edge finds the
        /// nearest edge segment of all sites (from the stamps), against a brute-force search
        /// over all segments.
        #[test]
        fn texels_near_the_edge_find_the_nearest_segment(
            width in 1u32..40,
            height in 1u32..40,
            shapes in prop::collection::vec((0.0f32..40.0, 0.0f32..40.0, 0.5f32..12.0, 0u8..3), 1..4),
        ) {
            let profile = profile_of_shapes(width, height, &shapes);
            let wrong = first_texel_missing_its_nearest_segment(&profile);
            prop_assert!(wrong.is_none(), "{:?}", wrong);
        }
    }

    /// Discs, rectangles and thin lines (kinds 0–2 of the whole-bake reference's shapes).
    fn profile_of_shapes(width: u32, height: u32, shapes: &[(f32, f32, f32, u8)]) -> Profile {
        crate::bake::reference::profile_of_shapes(width, height, shapes, 0)
    }

    /// Bakes `profile` up to the stamps and searches every texel within the band of its
    /// nearest foot; the first whose segment distance is off the brute-force one by more than
    /// 10⁻⁴ texel, if any.
    fn first_texel_missing_its_nearest_segment(profile: &Profile) -> Option<String> {
        let mut baker = ShapeBaker::default();
        let mut lap = stopwatch();
        let (domain, sites, ()) = baker.prepare(profile, ShapeBakeOptions::default(), &mut lap, |_, _| ());
        let search = EdgeSearch { near: &baker.near, sites: &sites };
        for y in 0..domain.height {
            for x in 0..domain.width {
                let p = [x as f32 + 0.5, y as f32 + 0.5];
                let distance_sq = |f: &[f32; 2]| (p[0] - f[0]).powi(2) + (p[1] - f[1]).powi(2);
                let Some(foot) = baker.feet.iter().min_by(|a, b| distance_sq(a).total_cmp(&distance_sq(b)))
                else {
                    continue;
                };
                if distance_sq(foot) > 9.0 {
                    continue;
                }
                let Some((found, _)) = search.nearest(p, false) else {
                    return Some(format!(
                        "texel ({x}, {y}) of {}×{}: not stamped",
                        domain.width, domain.height
                    ));
                };
                let best = NearField::brute_force_distance(&sites, p);
                if found - best > 1e-4 {
                    return Some(format!(
                        "texel ({x}, {y}) of {}×{}: {found} against {best}",
                        domain.width, domain.height
                    ));
                }
            }
        }
        None
    }

    /// Two feet a hair apart on one vertical line (3·10⁻⁷ texel: a one-pixel line's sites
    /// beside the axis), whose bisectors with a cell's site cross the row at one point: the row
    /// enters the cell that holds it, and so reaches the cells beyond (the texel at (25, 4) once
    /// kept a foot 1.118 texel away where the nearest lies 0.556 away).
    #[test]
    fn a_row_enters_the_right_one_of_two_nearly_equal_cells() {
        let profile = profile_of_shapes(27, 1, &[(26.04314, 0.0, 0.5, 2), (0.0, 0.0, 0.5, 2)]);
        let mut baker = ShapeBaker::default();
        let options = ShapeBakeOptions { pad_texels: 3 };
        let (domain, _, ()) = baker.prepare(&profile, options, &mut stopwatch(), |_, _| ());
        let wrong = baker.voronoi.first_wrong_texel(&baker.feet, 1e-3);
        assert!(wrong.is_none(), "{}×{}: {wrong:?}", domain.width, domain.height);
    }

    /// Noise: edges everywhere, every texel stamped by many segments, still the nearest.
    #[test]
    fn texels_in_noise_find_the_nearest_segment() {
        let profile = noise_profile(40, 40, 0x9e37_79b9_7f4a_7c15);
        assert_eq!(first_texel_missing_its_nearest_segment(&profile), None);
    }
}

/// A `width × height` profile of random coverage (xorshift from `seed`): an edge through every
/// pixel.
#[cfg(test)]
fn noise_profile(width: u32, height: u32, seed: u64) -> Profile {
    let mut random = crate::stress::Xorshift::new(seed);
    Profile::from_fn(width, height, |_, _| (random.next_u64() % 1000) as f32 / 999.0).unwrap()
}

#[cfg(test)]
mod packing {
    use super::*;
    use crate::bake::build::Build;

    /// The packing pass compiled for this CPU (AVX2 on most x86-64 machines) and for any CPU
    /// give the same words and the same distance ranges, bit for bit, on every row of a vase
    /// and of noise (edges everywhere: every texel near the edge).
    #[test]
    fn packing_for_this_cpu_matches_packing_for_any_cpu() {
        // Without AVX2 both sides are the build for any CPU; say so.
        #[cfg(target_arch = "x86_64")]
        crate::bake::build::avx2_here("the AVX2 packing against the packing for any CPU");
        let noise = noise_profile(96, 64, 0x2545_f491_4f6c_dd1d);
        for (profile, pad_texels) in [(crate::demo::vase(256, 256).unwrap(), 5), (noise, 0)] {
            let mut baker = ShapeBaker::default();
            let options = ShapeBakeOptions { pad_texels };
            let (domain, sites, ()) = baker.prepare(&profile, options, &mut stopwatch(), |_, _| ());
            let solver = baker.solver(&profile, domain, &sites);
            let blue = BlueMapping::new(-0.1, 0.4, solver.unit);
            let width = domain.width as usize;
            let rows: Vec<[u8; 4]> = vec![[0; 4]; width * domain.height as usize];
            let (mut dispatched, mut portable) = (rows.clone(), rows);
            let bands = dispatched.len().div_ceil(width * ROW_BAND);
            let lanes = || vec![([f32::INFINITY; RANGE_LANES], [f32::NEG_INFINITY; RANGE_LANES]); bands];
            let (mut ranges, mut portable_ranges) = (lanes(), lanes());
            baker.voronoi.rows_in_bands(
                dispatched
                    .par_chunks_mut(width * ROW_BAND)
                    .zip(portable.par_chunks_mut(width * ROW_BAND))
                    .zip(ranges.par_iter_mut().zip(portable_ranges.par_iter_mut())),
                |((texels, portable), ((low, high), (portable_low, portable_high))), y, dy, nearest| {
                    let row = dy * width..(dy + 1) * width;
                    let mut scratch = RowScratch::default();
                    solver.pack_row(y, nearest, &mut scratch, blue, &mut texels[row.clone()], [low, high]);
                    let out = &mut portable[row];
                    solver.pack_row_portable(
                        y,
                        nearest,
                        &mut scratch,
                        blue,
                        out,
                        [portable_low, portable_high],
                    );
                },
            );
            assert!(dispatched == portable, "{}×{}: the words differ", domain.width, domain.height);
            let bits = |r: &[([f32; RANGE_LANES], [f32; RANGE_LANES])]| -> Vec<u32> {
                r.iter().flat_map(|(low, high)| low.iter().chain(high)).map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(&ranges), bits(&portable_ranges));
        }
    }

    /// The near-edge stamps compiled for this CPU and for any CPU stamp every tile alike, bit for
    /// bit, on a vase and on noise (corners, edges a texel apart).
    #[test]
    fn stamps_for_this_cpu_match_stamps_for_any_cpu() {
        #[cfg(target_arch = "x86_64")]
        crate::bake::build::avx2_here("the AVX2 stamps against the stamps for any CPU");
        let noise = noise_profile(96, 64, 0x9e37_79b9_7f4a_7c15);
        for (profile, pad_texels) in [(crate::demo::vase(256, 256).unwrap(), 5), (noise, 0)] {
            let mut baker = ShapeBaker::default();
            let (domain, sites, ()) =
                baker.prepare(&profile, ShapeBakeOptions { pad_texels }, &mut stopwatch(), |_, _| ());
            let (width, height) = (domain.width as usize, domain.height as usize);
            let mut portable = NearField::default();
            portable.rebuild_with(&sites, width, height, Build::Portable);
            let stamped = baker.near.stamp_bits();
            assert!(stamped.iter().any(Option::is_some));
            assert!(stamped == portable.stamp_bits(), "{width}×{height}: the stamps differ");
        }
    }
}
