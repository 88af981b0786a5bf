//! The refinement's first estimates where sites are dense (the site-id grid exists): every
//! texel of a band's rows at once, from its 3 × 3 sites laid out as rows of feet and tangents,
//! so that each of the nine neighbours is one pass over a row that vectorizes, with no lookup
//! and no branch per texel; the few texels left unsettled ([`SETTLED_WITHIN_NEIGHBOURS_SQ`])
//! read the ring two pixels out when asked. The same arithmetic as the lookups' estimates, so
//! the same bits.

use super::refine::{SETTLED_WITHIN_NEIGHBOURS_SQ, segment_distance_sq};
use super::{DomainCoverage, EdgeSite, SiteRows};
use crate::profile::SOLID_THRESHOLD;

/// Where a pixel without a site keeps its foot: so far that no texel's nearest is there (the
/// tangent is 0, so the distance stays finite).
const FAR: f32 = 1e15;

/// Columns of site rows beyond the domain on either side (the ring reaches two pixels out).
const SIDE: usize = 2;

/// One band's site rows (its estimate rows and two more either side) as feet and tangents, and
/// its texels' squared distances to their 3 × 3 sites' segments. Kept per thread from band to
/// band.
#[derive(Default)]
pub(super) struct DenseEstimates {
    /// Per pixel of the site rows (row-major, [`SIDE`] columns beyond the domain either side):
    /// its site's foot (texels, y down), [`FAR`] where it has none.
    foot_x: Vec<f32>,
    foot_y: Vec<f32>,
    /// Per pixel of the site rows: its site's unit tangent (the normal turned a quarter), 0
    /// where it has none.
    tangent_x: Vec<f32>,
    tangent_y: Vec<f32>,
    /// Per texel of the estimate rows: the squared distance (texels²) to the nearest segment of
    /// its 3 × 3 sites.
    near_sq: Vec<f32>,
    /// Per texel of the estimate rows: the first estimate where `near_sq` settles it (the
    /// distance, negative inside).
    signed: Vec<f32>,
    /// Per texel of the estimate rows: whether it is solid, for the estimates `near_sq` does
    /// not settle (their ring is read when asked: they are few).
    solid: Vec<bool>,
    /// The first estimate row.
    first_row: usize,
    /// The domain's width (texels).
    width: usize,
}

impl DenseEstimates {
    /// Lays out the sites of pixel rows `rows.start − 2 .. rows.end + 2` (`sites`, indexed by
    /// `site_rows`) for estimate rows `rows` of a domain `width` wide, and computes every
    /// texel's distance to its 3 × 3 sites' segments.
    #[inline(always)]
    pub fn fill(
        &mut self,
        coverage: &DomainCoverage,
        sites: &[EdgeSite],
        site_rows: &SiteRows,
        rows: std::ops::Range<usize>,
        width: usize,
    ) {
        let sites = &sites[site_rows.ids_of_rows(rows.start.saturating_sub(SIDE)..rows.end + SIDE)];
        let stride = width + 2 * SIDE;
        let laid_rows = rows.len() + 2 * SIDE;
        (self.first_row, self.width) = (rows.start, width);
        for (values, fill) in [
            (&mut self.foot_x, FAR),
            (&mut self.foot_y, FAR),
            (&mut self.tangent_x, 0.0),
            (&mut self.tangent_y, 0.0),
        ] {
            values.clear();
            values.resize(laid_rows * stride, fill);
        }
        let first_site_row = rows.start as isize - SIDE as isize;
        for site in sites {
            let row = site.pixel.1 as isize - first_site_row;
            if !(0..laid_rows as isize).contains(&row) {
                continue;
            }
            let index = row as usize * stride + site.pixel.0 as usize + SIDE;
            (self.foot_x[index], self.foot_y[index]) = (site.foot[0], site.foot[1]);
            (self.tangent_x[index], self.tangent_y[index]) = (-site.normal[1], site.normal[0]);
        }
        self.near_sq.clear();
        self.near_sq.resize(rows.len() * width, f32::INFINITY);
        let centres: Vec<f32> = (0..width).map(|x| x as f32 + 0.5).collect();
        self.signed.clear();
        self.signed.resize(rows.len() * width, 0.0);
        self.solid.clear();
        self.solid.resize(rows.len() * width, false);
        for (k, y) in rows.enumerate() {
            let best = &mut self.near_sq[k * width..(k + 1) * width];
            let py = y as f32 + 0.5;
            for dy in 0..3 {
                let row = (k + SIDE - 1 + dy) * stride;
                for dx in 0..3 {
                    let start = row + SIDE - 1 + dx;
                    let (fx, fy) = (&self.foot_x[start..start + width], &self.foot_y[start..start + width]);
                    let (tx, ty) =
                        (&self.tangent_x[start..start + width], &self.tangent_y[start..start + width]);
                    for x in 0..width {
                        let d = segment_distance_sq([centres[x], py], [fx[x], fy[x]], [tx[x], ty[x]]);
                        best[x] = if d < best[x] { d } else { best[x] };
                    }
                }
            }
            let (signed, solid) =
                (&mut self.signed[k * width..(k + 1) * width], &mut self.solid[k * width..(k + 1) * width]);
            for x in 0..width {
                solid[x] = coverage.raw(x as i64, y as i64) >= SOLID_THRESHOLD;
                let distance = best[x].sqrt();
                signed[x] = if solid[x] { -distance } else { distance };
            }
        }
    }

    /// The first estimate at texel (px, py) of the estimate rows: its distance to the nearest
    /// segment of the sites within 2 pixels, negative inside (see `first_estimate`).
    #[inline(always)]
    pub fn estimate(&self, px: usize, py: usize) -> f32 {
        let index = (py - self.first_row) * self.width + px;
        let best = self.near_sq[index];
        if best < SETTLED_WITHIN_NEIGHBOURS_SQ {
            return self.signed[index];
        }
        let distance = best.min(self.ring_sq(px, py)).sqrt();
        if self.solid[index] { -distance } else { distance }
    }

    /// The squared distance from texel (px, py) to the nearest segment of the sites exactly
    /// two pixels out in the farther axis.
    fn ring_sq(&self, px: usize, py: usize) -> f32 {
        let stride = self.width + 2 * SIDE;
        let p = [px as f32 + 0.5, py as f32 + 0.5];
        let mut best = f32::INFINITY;
        for dy in 0..5usize {
            for dx in 0..5usize {
                if dx.abs_diff(2) < 2 && dy.abs_diff(2) < 2 {
                    continue;
                }
                let index = (py - self.first_row + dy) * stride + px + dx;
                let d = segment_distance_sq(
                    p,
                    [self.foot_x[index], self.foot_y[index]],
                    [self.tangent_x[index], self.tangent_y[index]],
                );
                best = if d < best { d } else { best };
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::super::refine::tests::sites_of_cells;
    use super::*;
    use crate::stress::StressProfile;

    /// The first estimate at texel (px, py) by trying every site within 2 pixels.
    fn brute_force(coverage: &DomainCoverage, sites: &[EdgeSite], px: usize, py: usize) -> f32 {
        let p = [px as f32 + 0.5, py as f32 + 0.5];
        let nearest_sq = sites
            .iter()
            .filter(|s| s.pixel.0.abs_diff(px as u16) <= 2 && s.pixel.1.abs_diff(py as u16) <= 2)
            .map(|s| segment_distance_sq(p, s.foot, [-s.normal[1], s.normal[0]]))
            .fold(f32::INFINITY, f32::min);
        let solid = coverage.raw(px as i64, py as i64) >= SOLID_THRESHOLD;
        if solid { -nearest_sq.sqrt() } else { nearest_sq.sqrt() }
    }

    /// Fills the estimates of rows `rows` from `sites` (as the refinement does, through the
    /// site rows) and compares every texel there with a site within one pixel, the texels a
    /// site asks for, bit for bit.
    fn check(
        coverage: &DomainCoverage,
        sites: &[EdgeSite],
        [width, height]: [usize; 2],
        rows: std::ops::Range<usize>,
    ) {
        let mut site_rows = SiteRows::default();
        site_rows.rebuild_with(sites, width, height, true);
        let mut dense = DenseEstimates::default();
        dense.fill(coverage, sites, &site_rows, rows.clone(), width);
        for py in rows {
            for px in 0..width {
                let asked = sites
                    .iter()
                    .any(|s| s.pixel.0.abs_diff(px as u16) <= 1 && s.pixel.1.abs_diff(py as u16) <= 1);
                if asked {
                    let (found, expected) = (dense.estimate(px, py), brute_force(coverage, sites, px, py));
                    assert_eq!(
                        found.to_bits(),
                        expected.to_bits(),
                        "texel ({px}, {py}): {found} against {expected}"
                    );
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// For any first sites (one in any pixel of a 12 × 12 grid, any normal, its foot as far
        /// along it as `edge_offset` puts it for any coverage) and any band of rows, the dense
        /// estimates are the brute-force ones, bit for bit, ring included.
        #[test]
        fn dense_estimates_match_brute_force_for_any_sites(
            cells in proptest::collection::vec((0u16..12, 0u16..12, 0.0f32..std::f32::consts::TAU, 0.0f32..=1.0), 1..40),
            first_row in 0usize..12,
            rows in 1usize..12,
        ) {
            let profile = crate::profile::Profile::from_fn(12, 8, |i, j| f32::from(u8::from((i + j) % 3 == 0))).unwrap();
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let sites = sites_of_cells(&cells);
            check(&coverage, &sites, [12, 12], first_row..(first_row + rows).min(12));
        }
    }

    /// On the sites of the stress profiles and a vase, every band of 7 rows.
    #[test]
    fn dense_estimates_match_brute_force_on_real_sites() {
        let stress = [StressProfile::Noise, StressProfile::Text, StressProfile::Blocks]
            .map(|kind| kind.profile(40).unwrap());
        for profile in [crate::demo::vase(48, 48).unwrap()].into_iter().chain(stress) {
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let (width, height) = (profile.width() as usize + 2, profile.height() as usize + 4);
            let sites = coverage.find_sites(width, height);
            for first_row in (0..height).step_by(7) {
                check(&coverage, &sites, [width, height], first_row..(first_row + 7).min(height));
            }
        }
    }
}
