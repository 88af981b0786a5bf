//! Exact Euclidean distance and feature transform (Meijster et al. 2000), linear time,
//! separable and multi-threaded.
//!
//! Phase 1 runs down every column (two 1-D scans) in vertical strips, one strip per task, so that
//! memory is read row by row; phase 2 takes the lower envelope of parabolas along every row, one
//! row per task. Distances are between pixel centres, in texels.

use rayon::prelude::*;

/// Marks "no site here" in a site-id grid, and "no site anywhere" in the result.
pub const NO_SITE: u32 = u32::MAX;

/// Squared distance reported where the grid has no site at all.
pub const INFINITE_DISTANCE_SQ: u32 = u32::MAX;

/// Column strip width of phase 1, in pixels.
const STRIP: usize = 64;

/// Vertical distance "infinity" of phase 1 (larger than any real distance in rows).
const FAR: u32 = u32::MAX / 4;

/// For every pixel: the id of the nearest site (by centre-to-centre distance, ties broken
/// arbitrarily but deterministically) and the squared distance to it.
#[derive(Clone, Debug)]
pub struct FeatureTransform {
    /// Grid width in pixels.
    pub width: usize,
    /// Grid height in pixels.
    pub height: usize,
    /// Row-major nearest site id, [`NO_SITE`] when the grid has no site.
    pub nearest: Vec<u32>,
    /// Row-major squared distance in texels², [`INFINITE_DISTANCE_SQ`] when the grid has no site.
    pub distance_sq: Vec<u32>,
}

/// Computes the feature transform of a grid whose pixels hold a site id or [`NO_SITE`].
///
/// # Panics
/// If `site_ids.len() != width * height`.
pub fn feature_transform(site_ids: &[u32], width: usize, height: usize) -> FeatureTransform {
    assert_eq!(site_ids.len(), width * height, "site grid size");
    let mut nearest = vec![NO_SITE; width * height];
    let mut distance_sq = vec![INFINITE_DISTANCE_SQ; width * height];
    if width == 0 || height == 0 {
        return FeatureTransform { width, height, nearest, distance_sq };
    }
    let columns = vertical_pass(site_ids, width, height);
    nearest.par_chunks_mut(width).zip(distance_sq.par_chunks_mut(width)).enumerate().for_each_init(
        RowScratch::default,
        |scratch, (row, (nearest_row, distance_row))| {
            horizontal_pass(&columns, row, scratch, nearest_row, distance_row);
        },
    );
    FeatureTransform { width, height, nearest, distance_sq }
}

/// Phase 1 result, stored strip-major: strip `k` holds `height` rows of `STRIP` entries.
struct Columns {
    width: usize,
    height: usize,
    /// Vertical distance in rows to the nearest site in the same column (`FAR` if none).
    rows_to_site: Vec<u32>,
    /// That site's id.
    site: Vec<u32>,
}

impl Columns {
    fn at(&self, x: usize, y: usize) -> (u32, u32) {
        let index = (x / STRIP) * self.height * STRIP + y * STRIP + x % STRIP;
        (self.rows_to_site[index], self.site[index])
    }
}

fn vertical_pass(site_ids: &[u32], width: usize, height: usize) -> Columns {
    let strips = width.div_ceil(STRIP);
    let mut rows_to_site = vec![FAR; strips * height * STRIP];
    let mut site = vec![NO_SITE; strips * height * STRIP];
    rows_to_site
        .par_chunks_mut(height * STRIP)
        .zip(site.par_chunks_mut(height * STRIP))
        .enumerate()
        .for_each(|(strip, (distance, site))| {
            let x0 = strip * STRIP;
            let strip_width = STRIP.min(width - x0);
            // Downward scan: distance to the nearest site at or above.
            for y in 0..height {
                let ids = &site_ids[y * width + x0..][..strip_width];
                let (above, here) = distance.split_at_mut(y * STRIP);
                let (site_above, site_here) = site.split_at_mut(y * STRIP);
                for dx in 0..strip_width {
                    if ids[dx] != NO_SITE {
                        here[dx] = 0;
                        site_here[dx] = ids[dx];
                    } else if y > 0 && above[(y - 1) * STRIP + dx] < FAR {
                        here[dx] = above[(y - 1) * STRIP + dx] + 1;
                        site_here[dx] = site_above[(y - 1) * STRIP + dx];
                    }
                }
            }
            // Upward scan: keep the nearer of that and the nearest site below.
            for y in (0..height.saturating_sub(1)).rev() {
                let (here, below) = distance.split_at_mut((y + 1) * STRIP);
                let (site_here, site_below) = site.split_at_mut((y + 1) * STRIP);
                let here = &mut here[y * STRIP..];
                let site_here = &mut site_here[y * STRIP..];
                for dx in 0..strip_width {
                    let candidate = below[dx].saturating_add(1);
                    if candidate < here[dx] {
                        here[dx] = candidate;
                        site_here[dx] = site_below[dx];
                    }
                }
            }
        });
    Columns { width, height, rows_to_site, site }
}

/// Reusable buffers of the lower-envelope pass.
#[derive(Default)]
struct RowScratch {
    /// Columns of the parabolas on the envelope.
    apex: Vec<i64>,
    /// Their vertical offsets squared (g²).
    apex_height: Vec<i64>,
    /// First column each parabola is lowest at.
    start: Vec<i64>,
}

fn horizontal_pass(
    columns: &Columns,
    row: usize,
    scratch: &mut RowScratch,
    nearest_row: &mut [u32],
    distance_row: &mut [u32],
) {
    let width = columns.width as i64;
    let RowScratch { apex, apex_height, start } = scratch;
    apex.clear();
    apex_height.clear();
    start.clear();
    // f(x, i) = (x − i)² + g(i)²: the squared distance from (x, row) to column i's nearest site.
    let f = |x: i64, i: i64, gi: i64| (x - i) * (x - i) + gi;
    for u in 0..columns.width {
        let (g, _) = columns.at(u, row);
        if g >= FAR {
            continue;
        }
        let u = u as i64;
        let gu = g as i64 * g as i64;
        while let (Some(&s), Some(&gs), Some(&t)) = (apex.last(), apex_height.last(), start.last()) {
            if f(t, s, gs) > f(t, u, gu) {
                apex.pop();
                apex_height.pop();
                start.pop();
            } else {
                break;
            }
        }
        match (apex.last(), apex_height.last()) {
            (None, _) | (_, None) => {
                apex.push(u);
                apex_height.push(gu);
                start.push(0);
            }
            (Some(&s), Some(&gs)) => {
                // First column where parabola u is strictly lower than parabola s.
                let separation = (u * u - s * s + gu - gs).div_euclid(2 * (u - s));
                let first = separation + 1;
                if first < width {
                    apex.push(u);
                    apex_height.push(gu);
                    start.push(first);
                }
            }
        }
    }
    if apex.is_empty() {
        return;
    }
    let mut k = 0;
    for x in 0..columns.width {
        while k + 1 < apex.len() && start[k + 1] <= x as i64 {
            k += 1;
        }
        let s = apex[k];
        distance_row[x] = f(x as i64, s, apex_height[k]) as u32;
        nearest_row[x] = columns.at(s as usize, row).1;
    }
}

/// Squared distance (texels²) from every pixel centre to the nearest `true` pixel centre,
/// [`INFINITE_DISTANCE_SQ`] where the mask has none.
pub fn distance_sq_to_mask(mask: &[bool], width: usize, height: usize) -> Vec<u32> {
    let ids: Vec<u32> = mask.iter().enumerate().map(|(i, &m)| if m { i as u32 } else { NO_SITE }).collect();
    feature_transform(&ids, width, height).distance_sq
}

/// Signed distance of a binary shape in texels, with the boundary on pixel edges: outside,
/// (distance to the nearest solid pixel centre) − ½; inside, −((distance to the nearest empty
/// pixel centre) − ½). ±∞ where the mask has no solid / no empty pixel.
pub fn signed_distance(mask: &[bool], width: usize, height: usize) -> Vec<f32> {
    let inverse: Vec<bool> = mask.iter().map(|&m| !m).collect();
    let (to_solid, to_empty) = rayon::join(
        || distance_sq_to_mask(mask, width, height),
        || distance_sq_to_mask(&inverse, width, height),
    );
    let magnitude = |d2: u32| {
        if d2 == INFINITE_DISTANCE_SQ { f32::INFINITY } else { (d2 as f32).sqrt() - 0.5 }
    };
    mask.iter()
        .zip(to_solid.iter().zip(&to_empty))
        .map(|(&solid, (&out, &inside))| if solid { -magnitude(inside) } else { magnitude(out) })
        .collect()
}
