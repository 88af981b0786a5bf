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

/// Per pixel, whether any pixel of `mask` within `reach` pixels in both axes is set (two
/// sliding counts: along every row, then down strips of columns, each a task of its own).
fn box_any(mask: &[bool], width: usize, height: usize, reach: usize) -> Vec<bool> {
    let mut across = vec![0u32; width * height];
    across.par_chunks_mut(width).zip(mask.par_chunks(width)).for_each(|(out, row)| {
        let mut count = row[..reach.min(width)].iter().filter(|&&set| set).count() as u32;
        for x in 0..width {
            if x + reach < width && row[x + reach] {
                count += 1;
            }
            out[x] = count;
            if x >= reach && row[x - reach] {
                count -= 1;
            }
        }
    });
    // Down the columns, in strips of columns (one task each): the count of the rows within
    // `reach`, slid one row at a time.
    const STRIP: usize = 256;
    let strips: Vec<Vec<bool>> = (0..width.div_ceil(STRIP))
        .into_par_iter()
        .map(|strip| {
            let columns = strip * STRIP..((strip + 1) * STRIP).min(width);
            let strip_width = columns.len();
            let row = |y: usize| &across[y * width + columns.start..y * width + columns.end];
            let mut counts = vec![0u32; strip_width];
            for y in 0..reach.min(height) {
                for (count, &c) in counts.iter_mut().zip(row(y)) {
                    *count += c;
                }
            }
            let mut any = vec![false; strip_width * height];
            for y in 0..height {
                if y + reach < height {
                    for (count, &c) in counts.iter_mut().zip(row(y + reach)) {
                        *count += c;
                    }
                }
                for (out, &count) in any[y * strip_width..(y + 1) * strip_width].iter_mut().zip(&counts) {
                    *out = count > 0;
                }
                if y >= reach {
                    for (count, &c) in counts.iter_mut().zip(row(y - reach)) {
                        *count -= c;
                    }
                }
            }
            any
        })
        .collect();
    let mut any = vec![false; width * height];
    any.par_chunks_mut(width).enumerate().for_each(|(y, out)| {
        for (strip, values) in strips.iter().enumerate() {
            let columns = strip * STRIP..((strip + 1) * STRIP).min(width);
            out[columns.clone()].copy_from_slice(&values[y * columns.len()..(y + 1) * columns.len()]);
        }
    });
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_any_matches_brute_force() {
        let (width, height) = (23, 17);
        let mask: Vec<bool> = (0..width * height).map(|i| (i * 7919) % 53 == 0).collect();
        for reach in [0, 1, 2, 5, 30] {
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
