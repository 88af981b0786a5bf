//! The normal refinement: every site's normal re-estimated from the distance to the segments
//! around it (the coverage gradient is a poor normal where a pixel is barely touched, while that
//! first distance estimate is smooth).

use crate::bake::build::in_build;
use rayon::prelude::*;

use super::super::build::Build;
use super::detect::edge_offset;
use super::{DomainCoverage, EdgeSite, SEGMENT_HALF_LENGTH, SiteRows};
use crate::profile::SOLID_THRESHOLD;

/// Most sites gathered around a site to refine its normal (a 7 × 7 window holds about 20 on
/// an edge; a window full of sites, 49).
const NORMAL_CANDIDATES: usize = 64;

/// Lanes of the normal refinement's segment search.
const AROUND_LANES: usize = 8;

/// Up to [`NORMAL_CANDIDATES`] plain sites' segments (feet, tangents, pixel centres) in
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
    pixel_x: [f32; AROUND_LANES],
    pixel_y: [f32; AROUND_LANES],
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
            (group.pixel_x[lane], group.pixel_y[lane]) = (site.pixel.0 as f32, site.pixel.1 as f32);
            self.count += 1;
        }
    }

    /// Fills the lanes past the last site up to a whole number of lanes with far sites.
    #[inline(always)]
    fn pad(&mut self) {
        for k in self.count..self.count.next_multiple_of(AROUND_LANES) {
            let (group, lane) = (&mut self.groups[k / AROUND_LANES], k % AROUND_LANES);
            (group.foot_x[lane], group.foot_y[lane]) = (1e15, 1e15);
            (group.pixel_x[lane], group.pixel_y[lane]) = (-1e9, -1e9);
        }
    }

    /// The squared distance (texels²) from `p`, the centre of a pixel, to the nearest segment of
    /// the sites within 2 pixels of that pixel in both axes (each segment through its site's
    /// foot along the tangent, ± [`SEGMENT_HALF_LENGTH`]); +∞ if none.
    #[inline(always)]
    fn nearest_sq(&self, p: [f32; 2]) -> f32 {
        let (pixel_x, pixel_y) = (p[0] - 0.5, p[1] - 0.5);
        let mut best = [f32::INFINITY; AROUND_LANES];
        for g in &self.groups[..self.count.div_ceil(AROUND_LANES)] {
            for k in 0..AROUND_LANES {
                // `&`, not `&&`: no branch per lane.
                let within =
                    ((g.pixel_x[k] - pixel_x).abs() <= 2.0) & ((g.pixel_y[k] - pixel_y).abs() <= 2.0);
                let v = [p[0] - g.foot_x[k], p[1] - g.foot_y[k]];
                let (tx, ty) = (g.tangent_x[k], g.tangent_y[k]);
                let along = v[0] * tx + v[1] * ty;
                // `clamp` as comparisons (it carries NaN handling that does not vectorize).
                let along = if along > SEGMENT_HALF_LENGTH { SEGMENT_HALF_LENGTH } else { along };
                let along = if along < -SEGMENT_HALF_LENGTH { -SEGMENT_HALF_LENGTH } else { along };
                let foot = [g.foot_x[k] + along * tx, g.foot_y[k] + along * ty];
                let d = [p[0] - foot[0], p[1] - foot[1]];
                let distance_sq = d[0] * d[0] + d[1] * d[1];
                best[k] = if within & (distance_sq < best[k]) { distance_sq } else { best[k] };
            }
        }
        // Halving in a tree with plain comparisons: folded lane after lane through `f32::min`
        // (which carries NaN handling; the distances are never NaN) it was a chain of dependent
        // steps, four times per site.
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

impl DomainCoverage<'_> {
    /// Re-estimates every site's normal from the distance to the segments around it: the
    /// coverage gradient is a poor normal where a pixel is barely touched, while that first
    /// distance estimate is smooth. On x86-64 CPUs with AVX2 each site's search runs compiled
    /// for it (8 lanes a vector instead of 4), the same operations in the same order.
    #[allow(unsafe_code)]
    pub fn refine_normals(&self, sites: &mut [EdgeSite], rows: &SiteRows, width: usize, height: usize) {
        let build = Build::for_this_cpu();
        let all = &*sites;
        // Only the new feet and normals are held beside the sites (every site reads its
        // neighbours' first estimates), then written over them.
        let refined: Vec<([f32; 2], [f32; 2])> = all
            .par_iter()
            .map_init(AroundSegments::default, |around, site| {
                let refined = in_build!(
                    build,
                    self.refined_site(around, site, all, rows, [width, height]),
                    self.refined_site_avx2(around, site, all, rows, [width, height])
                );
                (refined.foot, refined.normal)
            })
            .collect();
        sites
            .par_iter_mut()
            .zip(refined)
            .for_each(|(site, (foot, normal))| (site.foot, site.normal) = (foot, normal));
    }

    /// [`Self::refined_site`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn refined_site_avx2(
        &self,
        around: &mut AroundSegments,
        site: &EdgeSite,
        sites: &[EdgeSite],
        rows: &SiteRows,
        size: [usize; 2],
    ) -> EdgeSite {
        self.refined_site(around, site, sites, rows, size)
    }

    /// The first distance estimate at pixel (px, py): to the nearest of the segments
    /// `around`, negative inside (a method, not a closure, so that it inlines into the AVX2
    /// build).
    #[inline(always)]
    fn local_signed(&self, around: &AroundSegments, px: usize, py: usize) -> f32 {
        let best = around.nearest_sq([px as f32 + 0.5, py as f32 + 0.5]);
        let solid = self.raw(px as i64, py as i64) >= SOLID_THRESHOLD;
        if solid { -best.sqrt() } else { best.sqrt() }
    }

    /// `site` with its normal re-estimated ([`Self::refine_normals`]), `around` being scratch
    /// memory and `[width, height]` the domain's size.
    #[inline(always)]
    fn refined_site(
        &self,
        around: &mut AroundSegments,
        site: &EdgeSite,
        sites: &[EdgeSite],
        rows: &SiteRows,
        [width, height]: [usize; 2],
    ) -> EdgeSite {
        let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
        let (x0, x1) = (x.saturating_sub(1), (x + 1).min(width - 1));
        let (y0, y1) = (y.saturating_sub(1), (y + 1).min(height - 1));
        // The sites within 2 pixels (in both axes) of each of the four pixels around,
        // gathered once (all lie within 3 pixels of this one), their segments in
        // separate arrays so each pixel's search runs over whole lanes (it vectorizes).
        around.count = 0;
        rows.for_each_around(x, y, 3, |id| around.push(&sites[id as usize]));
        around.pad();
        let around = &*around;
        let local_signed = |px: usize, py: usize| self.local_signed(around, px, py);
        let gx = (local_signed(x1, y) - local_signed(x0, y)) / (x1 - x0).max(1) as f32;
        let gy = (local_signed(x, y1) - local_signed(x, y0)) / (y1 - y0).max(1) as f32;
        let length = gx.hypot(gy);
        if length.is_nan() || length <= 1e-3 {
            return *site;
        }
        let normal = [gx / length, gy / length];
        let offset = edge_offset(normal, self.at(x as i64, y as i64));
        let centre = [x as f32 + 0.5, y as f32 + 0.5];
        EdgeSite {
            foot: [centre[0] - offset * normal[0], centre[1] - offset * normal[1]],
            normal,
            pixel: site.pixel,
            arms: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The normal refinement compiled for AVX2 gives every site of a vase the same foot and
    /// normal, bit for bit, as the build for any CPU.
    #[test]
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn refinement_for_avx2_matches_refinement_for_any_cpu() {
        if !crate::bake::build::avx2_here("the AVX2 normal refinement against the refinement for any CPU") {
            return;
        }
        let profile = crate::demo::vase(256, 256).unwrap();
        let coverage = DomainCoverage { profile: &profile, pad: 3 };
        let (width, height) = (259, 262);
        let sites = coverage.find_sites(width, height);
        let mut rows = SiteRows::default();
        rows.rebuild(&sites, width, height);
        let mut around = AroundSegments::default();
        let bits = |site: EdgeSite| [site.foot, site.normal].map(|v| v.map(f32::to_bits));
        assert!(sites.len() > 500);
        for site in &sites {
            let portable = coverage.refined_site(&mut around, site, &sites, &rows, [width, height]);
            // SAFETY: the CPU has AVX2, checked above.
            let avx2 =
                unsafe { coverage.refined_site_avx2(&mut around, site, &sites, &rows, [width, height]) };
            assert_eq!(bits(portable), bits(avx2), "site at {:?}", site.pixel);
        }
    }
}
