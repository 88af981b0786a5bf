//! Which edge sites the Voronoi walk needs: those whose foot can be the nearest foot of a texel
//! beyond the band (a texel nearer to a segment takes the segment's distance from the stamps,
//! `bake::near_field`, whatever its foot). Where sites are dense (noise, text, a stippled
//! scan) most lie where every texel is near the edge, and the triangulation then costs only
//! the sites that border open space.
//!
//! The test, exact by construction, with δ the largest distance from a site's foot to its
//! pixel's centre and D(q) the distance from texel centre q to the nearest site pixel's centre:
//! 1. Every texel t beyond the band (its nearest foot f more than [`BAND`] away) has D(t) >
//!    [`BAND`] − δ.
//! 2. If |t − f| ≤ L = [`BAND`] + δ + √½ (+ a rounding margin), t itself lies within L + δ of
//!    f's pixel centre. Otherwise the point p at L from f towards t lies in f's Voronoi cell
//!    (convex, holding f and t), so it is L from its nearest foot; the texel centre q nearest
//!    to p lies within δ + √½ of it, is beyond the band, and within 2 L − [`BAND`] + δ of f's
//!    pixel centre.
//! 3. So a site is kept when a texel q with D(q) > [`BAND`] − δ lies within R = 2 L −
//!    [`BAND`] + δ of its pixel (tested on the square around it). D(q) > [`BAND`] − δ holds
//!    only where the square of half-size ⌊([`BAND`] − δ)/√2⌋ around q holds no site pixel,
//!    so those texels are marked (a superset, which keeps more sites, never fewer).
//!
//! Both steps are box filters over the pixel grid, linear in the texels.

use rayon::prelude::*;

use super::near_field::BAND;
use super::sites::EdgeSite;

/// Sites per texel below which every site is triangulated: the test costs two passes over the
/// grid, more than it saves where the edge is sparse.
const MIN_SITES_PER_TEXEL: f64 = 1.0 / 16.0;

/// Sites below which every site is triangulated (a millisecond or less).
const MIN_SITES: usize = 4096;

/// Whether the far-field test is worth running for `sites` in a `width × height` domain.
pub(super) fn worth_filtering(sites: usize, width: usize, height: usize) -> bool {
    sites >= MIN_SITES && sites as f64 >= MIN_SITES_PER_TEXEL * (width * height) as f64
}

/// Per site, whether its foot can be the nearest foot of a texel beyond the band (see the
/// module's doc).
pub(super) fn far_field_sites(sites: &[EdgeSite], width: usize, height: usize) -> Vec<bool> {
    let largest_offset = sites
        .par_iter()
        .with_min_len(4096)
        .map(|site| {
            let (dx, dy) = (
                f64::from(site.foot[0]) - (f64::from(site.pixel.0) + 0.5),
                f64::from(site.foot[1]) - (f64::from(site.pixel.1) + 0.5),
            );
            dx.hypot(dy)
        })
        .reduce(|| 0.0, f64::max)
        + 1e-4;
    let open_distance = f64::from(BAND) - largest_offset;
    if open_distance <= 0.0 || width == 0 || height == 0 {
        return vec![true; sites.len()];
    }
    let mut occupied = vec![false; width * height];
    for site in sites {
        occupied[site.pixel.1 as usize * width + site.pixel.0 as usize] = true;
    }
    // Texels that may lie beyond the band: no site pixel in the square around.
    let clear_reach = (open_distance / std::f64::consts::SQRT_2).floor() as usize;
    let near_a_site = box_any(&occupied, width, height, clear_reach);
    let open: Vec<bool> = near_a_site.par_iter().map(|&near| !near).collect();
    drop(near_a_site);
    let slack = largest_offset + std::f64::consts::FRAC_1_SQRT_2 + 1e-3;
    let step = f64::from(BAND) + slack;
    let reach = (2.0 * step - f64::from(BAND) + largest_offset).ceil() as usize;
    let near_open = box_any(&open, width, height, reach);
    sites
        .par_iter()
        .with_min_len(4096)
        .map(|site| near_open[site.pixel.1 as usize * width + site.pixel.0 as usize])
        .collect()
}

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
