//! Which edge sites the Voronoi walk needs: those whose foot can be the nearest foot of a texel
//! beyond the band (a texel nearer to a segment takes the segment's distance from the stamps,
//! `bake::near_field`, whatever its foot). Where sites are dense (noise, text, a stippled
//! scan) most lie where every texel is near the edge, and the triangulation then costs only
//! the sites that border open space.
//!
//! Two tests, each exact by construction (it keeps every site a texel beyond the band needs),
//! with δ the largest distance from a site's foot to its pixel's centre and R(q) the distance
//! from texel centre q to the nearest site pixel's centre. Every texel t beyond the band (its
//! nearest segment, and so every foot, more than [`BAND`] away) has R(t) > [`BAND`] − δ.
//!
//! **The box test** (cheap: two box filters over the pixel grid):
//! 1. If |t − f| ≤ L = [`BAND`] + δ + √½ (+ a rounding margin), t itself lies within L + δ of
//!    f's pixel centre. Otherwise the point p at L from f towards t lies in f's Voronoi cell
//!    (convex, holding f and t), so it is L from its nearest foot; the texel centre q nearest
//!    to p lies within δ + √½ of it, is beyond the band, and within 2 L − [`BAND`] + δ of f's
//!    pixel centre.
//! 2. So a site is kept when a texel q with R(q) > [`BAND`] − δ lies within 2 L − [`BAND`] + δ
//!    of its pixel (tested on the square around it). R(q) > [`BAND`] − δ holds only where the
//!    square of half-size ⌊([`BAND`] − δ)/√2⌋ around q holds no site pixel, so those texels are
//!    marked (a superset, which keeps more sites, never fewer).
//!
//! **The reach test** (tighter, about 20 ns a texel: two distance transforms,
//! [`sampled_transform`]), run where the box test keeps more than
//! [`TIGHTEN_SITES_PER_TEXEL`]: text, whose strokes and gaps are a few texels wide.
//! 1. If f, the foot of site s, is t's nearest foot, then s's pixel centre c lies within
//!    R(t) + 2δ of t: |t − c| ≤ |t − f| + δ, and |t − f| is at most the distance to the foot of
//!    the site with the nearest pixel centre, at most R(t) + δ.
//! 2. So a site is kept when some texel t with R(t) > [`BAND`] − δ has c within R(t) + 2δ
//!    (+ a rounding margin): when min over such t of |c − t|² − (R(t) + 2δ)² ≤ 0, the
//!    distance transform of a sampled function. R is the exact binary EDT of the site pixels.
//!
//! A site is kept when both tests keep it.

use rayon::prelude::*;

use super::near_field::BAND;
use super::sampled_transform;
use super::sites::EdgeSite;

/// Sites per texel below which every site is triangulated: the test costs two passes over the
/// grid, more than it saves where the edge is sparse.
const MIN_SITES_PER_TEXEL: f64 = 1.0 / 16.0;

/// Sites below which every site is triangulated (a millisecond or less).
const MIN_SITES: usize = 4096;

/// Sites per texel kept by the box test above which the reach test runs too. The far field
/// holds a few hundred bytes per site it triangulates (`docs/performance.md`), so beyond about
/// a fifth of a site per texel it outweighs the rest of the bake's memory; below it the reach
/// test's two passes over the texels cost more time than they save (on 16-texel blocks, 0.12
/// a texel, it drops none).
pub(super) const TIGHTEN_SITES_PER_TEXEL: f64 = 0.2;

/// Whether the far-field test is worth running for `sites` in a `width × height` domain.
pub(super) fn worth_filtering(sites: usize, width: usize, height: usize) -> bool {
    sites >= MIN_SITES && sites as f64 >= MIN_SITES_PER_TEXEL * (width * height) as f64
}

/// Per site, whether its foot can be the nearest foot of a texel beyond the band (see the
/// module's doc).
pub(super) fn far_field_sites(sites: &[EdgeSite], width: usize, height: usize) -> Vec<bool> {
    let grid = SiteGrid::of(sites, width, height);
    if grid.open_distance <= 0.0 || width == 0 || height == 0 {
        return vec![true; sites.len()];
    }
    let mut keep = grid.box_test(sites);
    let kept = keep.par_iter().filter(|&&keep| keep).count();
    // (The binary EDT takes sides up to 32 768: only a pad of thousands of texels exceeds it.)
    if (kept as f64) <= TIGHTEN_SITES_PER_TEXEL * (width * height) as f64 || width.max(height) > 1 << 15 {
        return keep;
    }
    let within_reach = grid.reach_test();
    keep.par_iter_mut().zip(sites).with_min_len(4096).for_each(|(keep, site)| {
        *keep &= within_reach[site.pixel.0 as usize * height + site.pixel.1 as usize];
    });
    keep
}

/// What both tests start from: the site pixels of the `width × height` grid (row-major), δ of
/// the module's doc (with a rounding margin) and [`BAND`] − δ.
struct SiteGrid {
    occupied: Vec<bool>,
    width: usize,
    height: usize,
    largest_offset: f64,
    open_distance: f64,
}

impl SiteGrid {
    fn of(sites: &[EdgeSite], width: usize, height: usize) -> Self {
        let largest_offset = sites
            .par_iter()
            .with_min_len(4096)
            .map(|site| {
                let (dx, dy) = (
                    f64::from(site.foot[0]) - (f64::from(site.pixel.0) + 0.5),
                    f64::from(site.foot[1]) - (f64::from(site.pixel.1) + 0.5),
                );
                dx * dx + dy * dy
            })
            .reduce(|| 0.0, f64::max)
            .sqrt()
            + 1e-4;
        let mut occupied = vec![false; width * height];
        for site in sites {
            occupied[site.pixel.1 as usize * width + site.pixel.0 as usize] = true;
        }
        Self { occupied, width, height, largest_offset, open_distance: f64::from(BAND) - largest_offset }
    }

    /// The box test (see the module's doc) of every site.
    fn box_test(&self, sites: &[EdgeSite]) -> Vec<bool> {
        let Self { width, height, largest_offset, open_distance, .. } = *self;
        // Texels that may lie beyond the band: no site pixel in the square around.
        let clear_reach = (open_distance / std::f64::consts::SQRT_2).floor() as usize;
        let near_a_site = box_any(&self.occupied, width, height, clear_reach);
        let open: Vec<bool> = near_a_site.par_iter().map(|&near| !near).collect();
        drop(near_a_site);
        let slack = largest_offset + std::f64::consts::FRAC_1_SQRT_2 + 1e-3;
        let step = f64::from(BAND) + slack;
        let reach = (2.0 * step - f64::from(BAND) + largest_offset).ceil() as usize;
        let near_open = box_any(&open, width, height, reach);
        drop(open);
        sites
            .par_iter()
            .with_min_len(4096)
            .map(|site| near_open[site.pixel.1 as usize * width + site.pixel.0 as usize])
            .collect()
    }

    /// The reach test (see the module's doc) of every pixel, column-major (pixel (x, y) at
    /// `x * height + y`): whether a site there would be kept.
    fn reach_test(&self) -> Vec<bool> {
        let (width, height) = (self.width, self.height);
        let mut weight = sampled_transform::squared_distance_to_mask(&self.occupied, width, height);
        let slack = (2.0 * self.largest_offset + ROUNDING_MARGIN) as f32;
        let open_distance = self.open_distance as f32;
        weight.par_iter_mut().for_each(|value| {
            let reach = value.sqrt();
            *value = if reach > open_distance { -(reach + slack) * (reach + slack) } else { f32::INFINITY };
        });
        sampled_transform::within_reach(&mut weight, width, height)
    }
}

/// Texels added to the reach test's reach: the row walk's bisector crossings are single
/// precision (a texel may take a foot up to 10⁻³ texel farther than its nearest), and the
/// transform's samples round (by at most about 0.016 R texels² at a reach of R texels, within
/// the margin's 2 R × 0.01 for sides up to the EDT's largest, 32 768).
const ROUNDING_MARGIN: f64 = 1e-2;

/// Per pixel, whether any pixel of `mask` within `reach` pixels in both axes is set: along
/// every row whether any is set within `reach` (a sliding count), then down every column the
/// count of such rows within `reach`, slid one row at a time in bands of rows (one task each,
/// each band's count started from the rows around its first); `width` at least 1.
fn box_any(mask: &[bool], width: usize, height: usize, reach: usize) -> Vec<bool> {
    let mut across = vec![false; width * height];
    across.par_chunks_mut(width).zip(mask.par_chunks(width)).for_each(|(out, row)| {
        let mut count = row[..reach.min(width)].iter().filter(|&&set| set).count();
        for x in 0..width {
            if x + reach < width && row[x + reach] {
                count += 1;
            }
            out[x] = count > 0;
            if x >= reach && row[x - reach] {
                count -= 1;
            }
        }
    });
    const BAND_ROWS: usize = 64;
    let mut any = vec![false; width * height];
    let row = |y: usize| &across[y * width..(y + 1) * width];
    any.par_chunks_mut(width * BAND_ROWS).enumerate().for_each(|(band, out)| {
        let first = band * BAND_ROWS;
        let mut counts = vec![0u32; width];
        for y in first.saturating_sub(reach)..(first + reach + 1).min(height) {
            for (count, &set) in counts.iter_mut().zip(row(y)) {
                *count += u32::from(set);
            }
        }
        for (k, out) in out.chunks_exact_mut(width).enumerate() {
            let y = first + k;
            for (out, &count) in out.iter_mut().zip(&counts) {
                *out = count > 0;
            }
            if y + 1 + reach < height {
                for (count, &set) in counts.iter_mut().zip(row(y + 1 + reach)) {
                    *count += u32::from(set);
                }
            }
            if y >= reach {
                for (count, &set) in counts.iter_mut().zip(row(y - reach)) {
                    *count -= u32::from(set);
                }
            }
        }
    });
    any
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::sites::DomainCoverage;

    /// Text is where the reach test runs (the box test keeps more than
    /// [`TIGHTEN_SITES_PER_TEXEL`]), and it drops sites the box test keeps (that the bake stays
    /// exact with them dropped is `bake::reference`'s test).
    #[test]
    fn the_reach_test_drops_sites_of_text_that_the_box_test_keeps() {
        let profile = crate::stress::StressProfile::Text.profile(128).unwrap();
        let (width, height) = (profile.width() as usize, profile.height() as usize);
        let coverage = DomainCoverage { profile: &profile, pad: 0 };
        let sites = coverage.find_sites(width, height);
        let count = |keep: Vec<bool>| keep.into_iter().filter(|&keep| keep).count();
        let by_box = count(SiteGrid::of(&sites, width, height).box_test(&sites));
        let kept = count(far_field_sites(&sites, width, height));
        println!("text 128²: {} sites, {by_box} kept by the box test, {kept} by both", sites.len());
        assert!(by_box as f64 > TIGHTEN_SITES_PER_TEXEL * (width * height) as f64);
        assert!((kept as f64) < 0.8 * by_box as f64, "{kept} of {by_box} kept");
    }

    #[test]
    fn box_any_matches_brute_force() {
        // One band of rows, and several (bands of 64 rows, counts started from each band's
        // first row).
        for (width, height) in [(23, 17), (37, 150)] {
            box_any_matches_brute_force_at(width, height);
        }
    }

    fn box_any_matches_brute_force_at(width: usize, height: usize) {
        let mask: Vec<bool> = (0..width * height).map(|i| (i * 7919) % 53 == 0).collect();
        for reach in [0, 1, 2, 5, 30, 70] {
            let any = box_any(&mask, width, height, reach);
            for y in 0..height {
                for x in 0..width {
                    let expected = (y.saturating_sub(reach)..(y + reach + 1).min(height)).any(|v| {
                        (x.saturating_sub(reach)..(x + reach + 1).min(width)).any(|u| mask[v * width + u])
                    });
                    assert_eq!(any[y * width + x], expected, "({x}, {y}) reach {reach}");
                }
            }
        }
    }
}
