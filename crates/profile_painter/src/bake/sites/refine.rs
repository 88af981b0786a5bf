//! The normal refinement: every site's normal re-estimated from the distance to the segments
//! around it (the coverage gradient is a poor normal where a pixel is barely touched, while that
//! first distance estimate is smooth).

use crate::bake::build::in_build;
use rayon::prelude::*;

use super::super::build::Build;
use super::dense_estimates::DenseEstimates;
use super::detect::edge_offset;
use super::{DomainCoverage, EdgeSite, SEGMENT_HALF_LENGTH, SiteRows};
use crate::profile::SOLID_THRESHOLD;

/// Most sites gathered around a texel for its first estimate (a 5 × 5 window holds at most 25).
const NORMAL_CANDIDATES: usize = 32;

/// Below this squared distance (texels²) to a segment of the 3 × 3 sites around a texel, no
/// site two pixels out can hold a nearer one, so the first estimate need not read them. A first
/// foot lies along its normal within √2/2 of its pixel's centre (`edge_offset`: at most
/// (|n_x| + |n_y|)/2) and its segment reaches ½ across that normal, so a segment point lies
/// within √(½ + ¼) ≈ 0.866 of the centre, and a segment of a site two pixels out at least
/// 2 − 0.866 texel from the texel's centre; the bound is a thousandth below that. The largest
/// offset arises only at 45°, so the nearest such a segment can come is 1.1398 texels (a
/// normal at 38°, coverage 0): the bound leaves 7·10⁻³ texel for the rounding of the feet and
/// distances, more than f32 loses at the largest domain's coordinates (≈ 5·10⁻³ at 49 152).
/// Along dense edges (noise) nearly every texel settles within its 3 × 3 sites.
const SETTLED_WITHIN_NEIGHBOURS: f32 = 2.0 - 0.8662 - 1e-3;
pub(super) const SETTLED_WITHIN_NEIGHBOURS_SQ: f32 = SETTLED_WITHIN_NEIGHBOURS * SETTLED_WITHIN_NEIGHBOURS;

/// The squared distance (texels²) from `p` to the segment through `foot` along the unit
/// `tangent`, ± [`SEGMENT_HALF_LENGTH`]: the arithmetic of every first estimate, in one place.
#[inline(always)]
pub(super) fn segment_distance_sq(p: [f32; 2], foot: [f32; 2], [tx, ty]: [f32; 2]) -> f32 {
    let v = [p[0] - foot[0], p[1] - foot[1]];
    let along = v[0] * tx + v[1] * ty;
    // `clamp` as comparisons (it carries NaN handling that does not vectorize).
    let along = if along > SEGMENT_HALF_LENGTH { SEGMENT_HALF_LENGTH } else { along };
    let along = if along < -SEGMENT_HALF_LENGTH { -SEGMENT_HALF_LENGTH } else { along };
    let nearest = [foot[0] + along * tx, foot[1] + along * ty];
    let d = [p[0] - nearest[0], p[1] - nearest[1]];
    d[0] * d[0] + d[1] * d[1]
}

/// Lanes of the normal refinement's segment search.
const AROUND_LANES: usize = 8;

/// Up to [`NORMAL_CANDIDATES`] plain sites' segments (feet and tangents) in
/// separate arrays of [`AROUND_LANES`] lanes; entries past `count` up to a whole number of lanes
/// lie far away (`pad`).
#[derive(Default)]
struct AroundSegments {
    groups: [AroundGroup; NORMAL_CANDIDATES / AROUND_LANES],
    count: usize,
}

#[derive(Clone, Copy, Default)]
struct AroundGroup {
    foot_x: [f32; AROUND_LANES],
    foot_y: [f32; AROUND_LANES],
    tangent_x: [f32; AROUND_LANES],
    tangent_y: [f32; AROUND_LANES],
}

impl AroundSegments {
    /// Adds a site without corner arms (the refinement runs before corners are made); past
    /// [`NORMAL_CANDIDATES`] sites are left out.
    #[inline(always)]
    fn push(&mut self, site: &EdgeSite) {
        let k = self.count;
        if k < NORMAL_CANDIDATES {
            let (group, lane) = (&mut self.groups[k / AROUND_LANES], k % AROUND_LANES);
            (group.foot_x[lane], group.foot_y[lane]) = (site.foot[0], site.foot[1]);
            (group.tangent_x[lane], group.tangent_y[lane]) = (-site.normal[1], site.normal[0]);
            self.count += 1;
        }
    }

    /// Fills the lanes past the last site up to a whole number of lanes with sites so far away
    /// that no texel's nearest is among them.
    #[inline(always)]
    fn pad(&mut self) {
        for k in self.count..self.count.next_multiple_of(AROUND_LANES) {
            let (group, lane) = (&mut self.groups[k / AROUND_LANES], k % AROUND_LANES);
            (group.foot_x[lane], group.foot_y[lane]) = (1e15, 1e15);
        }
    }

    /// The squared distance (texels²) from `p` to the nearest of the segments (each through its
    /// site's foot along the tangent, ± [`SEGMENT_HALF_LENGTH`]); +∞ if none.
    #[inline(always)]
    fn nearest_sq(&self, p: [f32; 2]) -> f32 {
        let mut best = [f32::INFINITY; AROUND_LANES];
        for g in &self.groups[..self.count.div_ceil(AROUND_LANES)] {
            for k in 0..AROUND_LANES {
                let distance_sq =
                    segment_distance_sq(p, [g.foot_x[k], g.foot_y[k]], [g.tangent_x[k], g.tangent_y[k]]);
                best[k] = if distance_sq < best[k] { distance_sq } else { best[k] };
            }
        }
        // Halving in a tree with plain comparisons: folded lane after lane through `f32::min`
        // (which carries NaN handling; the distances are never NaN) it was a chain of dependent
        // steps.
        let mut width = AROUND_LANES;
        while width > 1 {
            width /= 2;
            for k in 0..width {
                best[k] = if best[k + width] < best[k] { best[k + width] } else { best[k] };
            }
        }
        best[0]
    }
}

/// Rows of sites per task of the refinement.
const BAND_ROWS: usize = 32;

/// Band `band` of a domain `height` rows tall: its sites' ids, and the texel rows whose first
/// estimates they read (its own and one row either side).
fn band_of(rows: &SiteRows, band: usize, height: usize) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
    let (y0, y1) = (band * BAND_ROWS, ((band + 1) * BAND_ROWS).min(height));
    (rows.start[y0] as usize..rows.start[y1] as usize, y0.saturating_sub(1)..(y1 + 1).min(height))
}

/// The first distance estimates of one band's texels (its rows and one row either side), each
/// computed once, when a site first needs it: a texel is the 4-neighbour of up to four sites,
/// and along dense edges (noise) nearly every texel is one. The buffers are kept from band to
/// band; `stamp` says which entries belong to the current band, so nothing is cleared.
#[derive(Default)]
struct FirstEstimates {
    around: AroundSegments,
    signed: Vec<f32>,
    stamp: Vec<u32>,
    band: u32,
    first_row: usize,
    width: usize,
}

thread_local! {
    /// Each bake thread's first estimates, kept from bake to bake (a band's rows of the widest
    /// domain baked, 8 bytes a texel).
    static ESTIMATES: std::cell::RefCell<FirstEstimates> = std::cell::RefCell::default();
    /// Each bake thread's dense first estimates (where sites are dense), kept from bake to
    /// bake (a band's rows and four more of the widest domain baked, about 25 bytes a texel).
    static DENSE: std::cell::RefCell<DenseEstimates> = std::cell::RefCell::default();
}

impl FirstEstimates {
    /// Starts a band over texel rows `rows` of a domain `width` wide.
    fn begin(&mut self, rows: std::ops::Range<usize>, width: usize) {
        let texels = rows.len() * width;
        if self.signed.len() < texels {
            self.signed.resize(texels, 0.0);
            self.stamp.resize(texels, 0);
        }
        self.band = self.band.wrapping_add(1);
        if self.band == 0 {
            self.stamp.fill(0);
            self.band = 1;
        }
        (self.first_row, self.width) = (rows.start, width);
    }
}

/// Where a band's first estimates come from: every texel's at once where sites are dense (the
/// site-id grid exists, [`DenseEstimates`]), else each when a site first needs it.
enum Estimates<'a> {
    Dense(&'a mut DenseEstimates),
    Lazy(&'a mut FirstEstimates),
}

impl<'a> Estimates<'a> {
    /// The estimates for sites indexed by `rows`: all at once where it keeps the grid of site
    /// ids (sites are dense).
    fn for_rows(rows: &SiteRows, dense: &'a mut DenseEstimates, lazy: &'a mut FirstEstimates) -> Self {
        if rows.has_grid() { Self::Dense(dense) } else { Self::Lazy(lazy) }
    }
}

impl DomainCoverage<'_> {
    /// Re-estimates every site's normal from the distance to the segments around it: the
    /// coverage gradient is a poor normal where a pixel is barely touched, while that first
    /// distance estimate is smooth. Bands of [`BAND_ROWS`] rows run in parallel; on x86-64 CPUs
    /// with AVX2 each band runs compiled for it (8 lanes a vector instead of 4), the same
    /// operations in the same order.
    #[allow(unsafe_code)]
    pub fn refine_normals(&self, sites: &mut [EdgeSite], rows: &SiteRows, width: usize, height: usize) {
        let build = Build::for_this_cpu();
        let all = &*sites;
        // Only the new feet and normals are held beside the sites (every site reads its
        // neighbours' first estimates), then written over them.
        let refined: Vec<Vec<([f32; 2], [f32; 2])>> = (0..height.div_ceil(BAND_ROWS))
            .into_par_iter()
            .map(|band| {
                let (ids, estimate_rows) = band_of(rows, band, height);
                DENSE.with_borrow_mut(|dense| {
                    ESTIMATES.with_borrow_mut(|lazy| {
                        let estimates = Estimates::for_rows(rows, dense, lazy);
                        in_build!(
                            build,
                            self.refine_band(estimates, ids, estimate_rows, all, rows, [width, height]),
                            self.refine_band_avx2(estimates, ids, estimate_rows, all, rows, [width, height])
                        )
                    })
                })
            })
            .collect();
        let mut parts = Vec::with_capacity(refined.len());
        let mut rest = sites;
        for band in &refined {
            let (part, after) = rest.split_at_mut(band.len());
            parts.push(part);
            rest = after;
        }
        parts.into_par_iter().zip(refined).for_each(|(part, band)| {
            for (site, (foot, normal)) in part.iter_mut().zip(band) {
                (site.foot, site.normal) = (foot, normal);
            }
        });
    }

    /// [`Self::refine_band`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn refine_band_avx2(
        &self,
        estimates: Estimates,
        ids: std::ops::Range<usize>,
        estimate_rows: std::ops::Range<usize>,
        sites: &[EdgeSite],
        rows: &SiteRows,
        size: [usize; 2],
    ) -> Vec<([f32; 2], [f32; 2])> {
        self.refine_band(estimates, ids, estimate_rows, sites, rows, size)
    }

    /// The refined feet and normals of sites `ids` (one band's, whose first estimates are those
    /// of texel rows `estimate_rows`), in order.
    #[inline(always)]
    fn refine_band(
        &self,
        estimates: Estimates,
        ids: std::ops::Range<usize>,
        estimate_rows: std::ops::Range<usize>,
        sites: &[EdgeSite],
        rows: &SiteRows,
        size: [usize; 2],
    ) -> Vec<([f32; 2], [f32; 2])> {
        let refined = |site: EdgeSite| (site.foot, site.normal);
        match estimates {
            Estimates::Dense(dense) => {
                dense.fill(self, sites, rows, estimate_rows, size[0]);
                ids.map(|id| refined(self.refined_site(&sites[id], size, |px, py| dense.estimate(px, py))))
                    .collect()
            }
            Estimates::Lazy(lazy) => {
                lazy.begin(estimate_rows, size[0]);
                ids.map(|id| {
                    refined(self.refined_site(&sites[id], size, |px, py| {
                        self.first_estimate(lazy, sites, rows, px, py)
                    }))
                })
                .collect()
            }
        }
    }

    /// The first distance estimate at pixel (px, py): to the nearest segment of the sites
    /// within 2 pixels of it (in both axes), negative inside; computed once per band, from the
    /// sites 2 pixels out only where those within 1 leave it unsettled
    /// ([`SETTLED_WITHIN_NEIGHBOURS_SQ`]).
    #[inline(always)]
    fn first_estimate(
        &self,
        estimates: &mut FirstEstimates,
        sites: &[EdgeSite],
        rows: &SiteRows,
        px: usize,
        py: usize,
    ) -> f32 {
        let index = (py - estimates.first_row) * estimates.width + px;
        if estimates.stamp[index] == estimates.band {
            return estimates.signed[index];
        }
        let around = &mut estimates.around;
        let p = [px as f32 + 0.5, py as f32 + 0.5];
        around.count = 0;
        rows.for_each_around(px, py, 1, |id| around.push(&sites[id as usize]));
        around.pad();
        let mut best = around.nearest_sq(p);
        if best >= SETTLED_WITHIN_NEIGHBOURS_SQ {
            around.count = 0;
            rows.for_each_on_ring(px, py, 2, |id| around.push(&sites[id as usize]));
            around.pad();
            best = best.min(around.nearest_sq(p));
        }
        let solid = self.raw(px as i64, py as i64) >= SOLID_THRESHOLD;
        let signed = if solid { -best.sqrt() } else { best.sqrt() };
        (estimates.signed[index], estimates.stamp[index]) = (signed, estimates.band);
        signed
    }

    /// `site` with its normal re-estimated ([`Self::refine_normals`]) from the first estimates
    /// at its four neighbours (`local_signed(px, py)`), `[width, height]` being the domain's
    /// size.
    #[inline(always)]
    fn refined_site(
        &self,
        site: &EdgeSite,
        [width, height]: [usize; 2],
        mut local_signed: impl FnMut(usize, usize) -> f32,
    ) -> EdgeSite {
        let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
        let (x0, x1) = (x.saturating_sub(1), (x + 1).min(width - 1));
        let (y0, y1) = (y.saturating_sub(1), (y + 1).min(height - 1));
        let gx = (local_signed(x1, y) - local_signed(x0, y)) / (x1 - x0).max(1) as f32;
        let gy = (local_signed(x, y1) - local_signed(x, y0)) / (y1 - y0).max(1) as f32;
        // In f64, as glibc's `hypotf` computes it (so the same bits there; another libm may
        // round the last bit otherwise), without its call (a few per cent of noise's bake).
        let length = (f64::from(gx) * f64::from(gx) + f64::from(gy) * f64::from(gy)).sqrt() as f32;
        if length.is_nan() || length <= 1e-3 {
            return *site;
        }
        let normal = [gx / length, gy / length];
        EdgeSite::at_offset(site.pixel, normal, edge_offset(normal, self.at(x as i64, y as i64)))
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::stress::StressProfile;

    /// First sites from `(x, y, normal's angle, coverage)` cells: one in each cell's pixel
    /// (the first of a pixel's), its foot as far along the normal as `edge_offset` puts it, in
    /// row order.
    pub(in super::super) fn sites_of_cells(cells: &[(u16, u16, f32, f32)]) -> Vec<EdgeSite> {
        let mut sites: Vec<EdgeSite> = cells
            .iter()
            .map(|&(x, y, angle, c)| {
                let normal = [angle.cos(), angle.sin()];
                EdgeSite::at_offset((x, y), normal, edge_offset(normal, c))
            })
            .collect();
        sites.sort_by_key(|s| (s.pixel.1, s.pixel.0));
        sites.dedup_by_key(|s| s.pixel);
        sites
    }

    /// The first estimate at pixel (px, py) by trying every site within 2 pixels.
    fn brute_force_first_estimate(
        coverage: &DomainCoverage,
        sites: &[EdgeSite],
        px: usize,
        py: usize,
    ) -> f32 {
        let p = [px as f32 + 0.5, py as f32 + 0.5];
        let nearest_sq = sites
            .iter()
            .filter(|s| {
                (s.pixel.0 as i64 - px as i64).abs() <= 2 && (s.pixel.1 as i64 - py as i64).abs() <= 2
            })
            .map(|s| {
                let (tx, ty) = (-s.normal[1], s.normal[0]);
                let v = [p[0] - s.foot[0], p[1] - s.foot[1]];
                let along = (v[0] * tx + v[1] * ty).clamp(-SEGMENT_HALF_LENGTH, SEGMENT_HALF_LENGTH);
                let d = [p[0] - (s.foot[0] + along * tx), p[1] - (s.foot[1] + along * ty)];
                d[0] * d[0] + d[1] * d[1]
            })
            .fold(f32::INFINITY, f32::min);
        let solid = coverage.raw(px as i64, py as i64) >= SOLID_THRESHOLD;
        if solid { -nearest_sq.sqrt() } else { nearest_sq.sqrt() }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// Every texel's first estimate matches brute force, bit for bit, for any first sites:
        /// one in any pixel of a 12 × 12 grid, any normal, its foot as far along the normal as
        /// `edge_offset` puts it for any coverage. Unlike profiles' sites, these may leave a
        /// texel's nearest segment two pixels out while those around it are farther.
        #[test]
        fn first_estimates_match_brute_force_for_any_sites(
            cells in proptest::collection::vec((0u16..12, 0u16..12, 0.0f32..std::f32::consts::TAU, 0.0f32..=1.0), 1..30),
            grid in proptest::bool::ANY,
        ) {
            let (width, height) = (12usize, 12usize);
            let profile = crate::profile::Profile::from_fn(12, 8, |_, _| 0.0).unwrap();
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let sites = sites_of_cells(&cells);
            let mut rows = SiteRows::default();
            rows.rebuild_with(&sites, width, height, grid);
            let mut estimates = FirstEstimates::default();
            estimates.begin(0..height, width);
            for py in 0..height {
                for px in 0..width {
                    let found = coverage.first_estimate(&mut estimates, &sites, &rows, px, py);
                    let expected = brute_force_first_estimate(&coverage, &sites, px, py);
                    proptest::prop_assert_eq!(found.to_bits(), expected.to_bits(), "texel ({}, {})", px, py);
                }
            }
        }
    }

    /// The bound is tight enough to matter: texel (5, 5) whose only neighbour site holds a
    /// segment 1.2 texels away, while a site two pixels out, its foot offset and its segment
    /// both leaning towards the texel, holds one 1.14 away.
    #[test]
    fn a_segment_two_pixels_out_can_be_the_nearest() {
        let profile = crate::profile::Profile::from_fn(12, 8, |_, _| 0.0).unwrap();
        let coverage = DomainCoverage { profile: &profile, pad: 2 };
        let site = |pixel, normal, covered| EdgeSite::at_offset(pixel, normal, edge_offset(normal, covered));
        let lean = 35.26f32.to_radians();
        let sites = [site((4, 5), [-1.0, 0.0], 0.7), site((7, 5), [-lean.cos(), lean.sin()], 1.0)];
        let mut rows = SiteRows::default();
        rows.rebuild_with(&sites, 12, 12, false);
        let mut estimates = FirstEstimates::default();
        estimates.begin(0..12, 12);
        let found = coverage.first_estimate(&mut estimates, &sites, &rows, 5, 5);
        let neighbour_only = brute_force_first_estimate(&coverage, &sites[..1], 5, 5);
        assert!((neighbour_only - 1.2).abs() < 1e-5 && found < 1.15, "{found} against {neighbour_only}");
        assert_eq!(found.to_bits(), brute_force_first_estimate(&coverage, &sites, 5, 5).to_bits());
    }

    /// Every texel's first estimate, as the bands compute it once and keep it, is the distance
    /// to the nearest segment of the sites within 2 pixels of it found by trying every site, bit
    /// for bit, on a vase, soft-edged noise and the binary stress profiles (noise, text, blocks).
    #[test]
    fn first_estimates_match_brute_force() {
        let vase = crate::demo::vase(96, 96).unwrap();
        let noise = crate::bake::reference::profile_of_shapes(64, 64, &[(32.0, 32.0, 30.0, 3)], 7);
        let stress = [StressProfile::Noise, StressProfile::Text, StressProfile::Blocks]
            .map(|kind| kind.profile(48).unwrap());
        for profile in [vase, noise].into_iter().chain(stress) {
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let (width, height) = (profile.width() as usize + 2, profile.height() as usize + 4);
            let sites = coverage.find_sites(width, height);
            let mut rows = SiteRows::default();
            rows.rebuild(&sites, width, height);
            assert!(sites.len() > 200);
            let brute_force = |px: usize, py: usize| brute_force_first_estimate(&coverage, &sites, px, py);
            let mut estimates = FirstEstimates::default();
            for band in 0..height.div_ceil(BAND_ROWS) {
                let (ids, estimate_rows) = band_of(&rows, band, height);
                estimates.begin(estimate_rows.clone(), width);
                // Every texel of the band's rows, then (read back) the sites' neighbours.
                for py in estimate_rows {
                    for px in 0..width {
                        let found = coverage.first_estimate(&mut estimates, &sites, &rows, px, py);
                        assert_eq!(found.to_bits(), brute_force(px, py).to_bits(), "texel ({px}, {py})");
                    }
                }
                for site in &sites[ids] {
                    let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
                    let around = [
                        (x.saturating_sub(1), y),
                        ((x + 1).min(width - 1), y),
                        (x, y.saturating_sub(1)),
                        (x, (y + 1).min(height - 1)),
                    ];
                    for (px, py) in around {
                        let found = coverage.first_estimate(&mut estimates, &sites, &rows, px, py);
                        assert_eq!(found.to_bits(), brute_force(px, py).to_bits(), "texel ({px}, {py})");
                    }
                }
            }
        }
    }

    /// The settled bound is what its doc derives: 0.8662 is √(0.7072² + ½²) rounded up, 0.7072
    /// the largest first foot's offset from its pixel's centre, found on the test profiles.
    #[test]
    fn the_settled_bound_holds_the_farthest_segment_point() {
        assert!((0.7072f32 * 0.7072 + 0.25).sqrt() <= 0.8662);
        for profile in [StressProfile::Noise, StressProfile::Vase].map(|kind| kind.profile(64).unwrap()) {
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let sites = coverage.find_sites(profile.width() as usize + 2, profile.height() as usize + 4);
            for site in &sites {
                let centre = [site.pixel.0 as f32 + 0.5, site.pixel.1 as f32 + 0.5];
                let offset = (site.foot[0] - centre[0]).hypot(site.foot[1] - centre[1]);
                assert!(offset <= 0.7072, "site {:?}: foot {offset} from its centre", site.pixel);
            }
        }
    }

    /// The normal refinement compiled for AVX2 gives every site of a vase (estimates when asked)
    /// and of noise (estimates all at once) the same foot and normal, bit for bit, as the build
    /// for any CPU.
    #[test]
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn refinement_for_avx2_matches_refinement_for_any_cpu() {
        if !crate::bake::build::avx2_here("the AVX2 normal refinement against the refinement for any CPU") {
            return;
        }
        let bits = |refined: &[([f32; 2], [f32; 2])]| {
            refined
                .iter()
                .flat_map(|(foot, normal)| [*foot, *normal])
                .flatten()
                .map(f32::to_bits)
                .collect::<Vec<_>>()
        };
        // A vase (sparse sites: estimates when asked) and noise (dense: all at once).
        for profile in [crate::demo::vase(256, 256).unwrap(), StressProfile::Noise.profile(128).unwrap()] {
            let coverage = DomainCoverage { profile: &profile, pad: 3 };
            let (width, height) = (profile.width() as usize + 3, profile.height() as usize + 6);
            let sites = coverage.find_sites(width, height);
            let mut rows = SiteRows::default();
            rows.rebuild(&sites, width, height);
            assert!(sites.len() > 500);
            let (mut portable, mut avx2) = (FirstEstimates::default(), FirstEstimates::default());
            let (mut portable_dense, mut avx2_dense) = (DenseEstimates::default(), DenseEstimates::default());
            for band in 0..height.div_ceil(BAND_ROWS) {
                let (ids, estimate_rows) = band_of(&rows, band, height);
                let expected = coverage.refine_band(
                    Estimates::for_rows(&rows, &mut portable_dense, &mut portable),
                    ids.clone(),
                    estimate_rows.clone(),
                    &sites,
                    &rows,
                    [width, height],
                );
                // SAFETY: the CPU has AVX2, checked above.
                let found = unsafe {
                    coverage.refine_band_avx2(
                        Estimates::for_rows(&rows, &mut avx2_dense, &mut avx2),
                        ids,
                        estimate_rows,
                        &sites,
                        &rows,
                        [width, height],
                    )
                };
                assert_eq!(bits(&expected), bits(&found), "band {band}");
            }
        }
    }
}
