//! Euclidean feature transform: for every pixel, the nearest of a set of point sites — linear
//! time, separable (Felzenszwalb & Huttenlocher's lower envelope of parabolas) and
//! multi-threaded.
//!
//! Each site belongs to one pixel and sits at a point of its own (texel coordinates, y down):
//! the pixel centre for the exact binary EDT (the anti-aliased bake follows the Voronoi diagram
//! of its sub-texel edge points instead, see `bake::voronoi`). Phase 1 runs down every column
//! in vertical strips (one strip per task, memory read row by row) and keeps, per pixel, the
//! column's site nearest in y; phase 2 takes the lower envelope of the parabolas
//! `(x − site.x)² + dy²` along every row, one row per task.
//!
//! With sites at pixel centres the result is exact (every quantity is an integer or half
//! integer held exactly in `f64`): [`distance_sq_to_mask`] is the exact EDT. With sub-texel
//! sites, phase 1's choice by y alone is an approximation.

use rayon::prelude::*;

/// Marks "no site here" in a site-id grid, and "no site anywhere" in the result.
pub const NO_SITE: u32 = u32::MAX;

/// Squared distance reported where the grid has no site at all.
pub const INFINITE_DISTANCE_SQ: u32 = u32::MAX;

/// Column strip width of phase 1, in pixels.
const STRIP: usize = 64;

/// Where each site lies, by id (texel coordinates, y down).
pub trait SitePoints: Sync {
    /// Whether there is no site at all.
    fn is_empty(&self) -> bool;
    /// The position of site `id`.
    fn point(&self, id: u32) -> [f32; 2];
}

impl SitePoints for [[f32; 2]] {
    fn is_empty(&self) -> bool {
        self.is_empty()
    }

    fn point(&self, id: u32) -> [f32; 2] {
        self[id as usize]
    }
}

/// Sites at pixel centres whose id is the pixel itself, packed as `row << 16 | column` (both
/// below 32768, so no id equals [`NO_SITE`]): the exact binary EDT needs no table of points.
pub struct PixelCentres;

impl PixelCentres {
    /// The id of pixel (column, row).
    pub fn id(column: usize, row: usize) -> u32 {
        ((row as u32) << 16) | column as u32
    }

    /// The pixel of an id.
    pub fn pixel(id: u32) -> (i64, i64) {
        ((id & 0xffff) as i64, (id >> 16) as i64)
    }
}

impl SitePoints for PixelCentres {
    fn is_empty(&self) -> bool {
        false
    }

    fn point(&self, id: u32) -> [f32; 2] {
        let (x, y) = Self::pixel(id);
        [x as f32 + 0.5, y as f32 + 0.5]
    }
}

/// Reusable memory of one feature transform. Keeping it between bakes avoids re-faulting tens
/// of megabytes of fresh pages per bake.
#[derive(Default)]
pub struct FeatureBuffers {
    /// Phase 1 result, strip-major: strip `k` holds `height` rows of `STRIP` site ids.
    columns: Vec<u32>,
    /// Row-major nearest site id of every pixel: the result.
    pub nearest: Vec<u32>,
}

/// Computes, for every pixel, the id of the nearest site into `buffers.nearest` (row-major,
/// [`NO_SITE`] when there is none). `site_ids` holds, per pixel, the id of the site in it or
/// [`NO_SITE`]; `points[id]` is that site's position in texel coordinates (pixel (i, j) spans
/// [i, i+1] × [j, j+1], y down), within a texel of the pixel's centre.
///
/// # Panics
/// If `site_ids.len() != width * height` or an id is out of `points`' range.
pub fn feature_transform_into(
    site_ids: &[u32],
    points: &(impl SitePoints + ?Sized),
    width: usize,
    height: usize,
    buffers: &mut FeatureBuffers,
) {
    assert_eq!(site_ids.len(), width * height, "site grid size");
    let FeatureBuffers { columns, nearest } = buffers;
    if width == 0 || height == 0 || points.is_empty() {
        reset(nearest, width * height);
        return;
    }
    // Every pixel is written below (rows without any site get NO_SITE): no need to clear.
    nearest.resize(width * height, NO_SITE);
    vertical_pass(site_ids, points, width, height, columns);
    let columns = &*columns;
    nearest.par_chunks_mut(width).enumerate().for_each_init(
        RowScratch::default,
        |scratch, (row, nearest_row)| {
            horizontal_pass(columns, width, height, points, row, scratch, nearest_row);
        },
    );
}

/// The nearest site of every pixel (see [`feature_transform_into`]), in fresh memory.
pub fn feature_transform(
    site_ids: &[u32],
    points: &(impl SitePoints + ?Sized),
    width: usize,
    height: usize,
) -> Vec<u32> {
    let mut buffers = FeatureBuffers::default();
    feature_transform_into(site_ids, points, width, height, &mut buffers);
    buffers.nearest
}

/// Clears `buffer` to `len` × [`NO_SITE`], keeping its memory.
fn reset(buffer: &mut Vec<u32>, len: usize) {
    buffer.clear();
    buffer.resize(len, NO_SITE);
}

fn vertical_pass(
    site_ids: &[u32],
    points: &(impl SitePoints + ?Sized),
    width: usize,
    height: usize,
    columns: &mut Vec<u32>,
) {
    let strips = width.div_ceil(STRIP);
    // Every entry is written below (lanes past the image's last column get NO_SITE).
    columns.resize(strips * height * STRIP, NO_SITE);
    columns.par_chunks_mut(height * STRIP).enumerate().for_each(|(strip, column_sites)| {
        let x0 = strip * STRIP;
        let strip_width = STRIP.min(width - x0);
        // Downward scan: the nearest site at or above (the lowest one seen).
        let mut above = [NO_SITE; STRIP];
        for y in 0..height {
            let ids = &site_ids[y * width + x0..][..strip_width];
            let out = &mut column_sites[y * STRIP..][..STRIP];
            for dx in 0..strip_width {
                if ids[dx] != NO_SITE {
                    above[dx] = ids[dx];
                }
                out[dx] = above[dx];
            }
            out[strip_width..].fill(NO_SITE);
        }
        // Upward scan: the nearest site at or below; keep whichever point is nearer in y.
        let mut below = [NO_SITE; STRIP];
        for y in (0..height).rev() {
            let ids = &site_ids[y * width + x0..][..strip_width];
            let out = &mut column_sites[y * STRIP..][..strip_width];
            let centre = y as f32 + 0.5;
            for dx in 0..strip_width {
                if ids[dx] != NO_SITE {
                    below[dx] = ids[dx];
                }
                let candidate = below[dx];
                if candidate == NO_SITE || candidate == out[dx] {
                    continue;
                }
                if out[dx] == NO_SITE
                    || (points.point(candidate)[1] - centre).abs() < (points.point(out[dx])[1] - centre).abs()
                {
                    out[dx] = candidate;
                }
            }
        }
    });
}

/// Reusable buffers of the lower-envelope pass: the parabolas `(x − apex)² + height` of the
/// columns with a site, sorted by apex, and their lower envelope.
#[derive(Default)]
struct RowScratch {
    apex: Vec<f64>,
    /// apex² + height: with it, parabola q at x is x² − 2·apex·x + offset, so comparing
    /// parabolas is comparing lines.
    offset: Vec<f64>,
    site: Vec<u32>,
    /// The envelope's parabolas, each with the x where it starts being the lowest as a fraction
    /// `numerator / denominator` (denominator > 0; the first starts at −∞). Keeping fractions
    /// makes building the envelope division-free.
    envelope: Vec<(u32, f64, f64)>,
}

fn horizontal_pass(
    columns: &[u32],
    width: usize,
    height: usize,
    points: &(impl SitePoints + ?Sized),
    row: usize,
    scratch: &mut RowScratch,
    nearest_row: &mut [u32],
) {
    let RowScratch { apex, offset, site, envelope } = scratch;
    if apex.len() < width {
        apex.resize(width, 0.0);
        offset.resize(width, 0.0);
        site.resize(width, 0);
    }
    let centre_y = row as f64 + 0.5;
    let mut count = 0;
    let mut sorted = true;
    let mut last_apex = f64::NEG_INFINITY;
    for strip in 0..width.div_ceil(STRIP) {
        for &id in &columns[(strip * height + row) * STRIP..][..STRIP] {
            if id != NO_SITE {
                let [x, y] = points.point(id);
                let (x, dy) = (x as f64, y as f64 - centre_y);
                sorted &= last_apex <= x;
                last_apex = x;
                apex[count] = x;
                offset[count] = x * x + dy * dy;
                site[count] = id;
                count += 1;
            }
        }
    }
    if count == 0 {
        nearest_row.fill(NO_SITE);
        return;
    }
    let (apex, offset, site) = (&mut apex[..count], &mut offset[..count], &mut site[..count]);
    if !sorted {
        // Sub-texel apexes of neighbouring columns may cross: an insertion sort restores the
        // order in linear time on such nearly sorted input.
        for i in 1..count {
            let mut j = i;
            while j > 0 && apex[j - 1] > apex[j] {
                apex.swap(j - 1, j);
                offset.swap(j - 1, j);
                site.swap(j - 1, j);
                j -= 1;
            }
        }
    }
    envelope.clear();
    envelope.push((0, f64::NEG_INFINITY, 1.0));
    for q in 1..count {
        let (a, c) = (apex[q], offset[q]);
        loop {
            let Some(&(top, start_numerator, start_denominator)) = envelope.last() else {
                envelope.push((q as u32, f64::NEG_INFINITY, 1.0));
                break;
            };
            let (top_apex, top_offset) = (apex[top as usize], offset[top as usize]);
            let denominator = 2.0 * (a - top_apex);
            if denominator == 0.0 {
                // Same apex: only the lower parabola matters.
                if c < top_offset {
                    envelope.pop();
                    continue;
                }
                break;
            }
            // The new parabola is lower from x = (c − top_offset) / denominator on; if that is
            // before the top one even starts, the top one is never lowest.
            let numerator = c - top_offset;
            if start_numerator == f64::NEG_INFINITY
                || numerator * start_denominator > start_numerator * denominator
            {
                envelope.push((q as u32, numerator, denominator));
                break;
            }
            envelope.pop();
        }
    }
    // Envelope parabola k is the lowest for pixel centres x + ½ in (start_k, start_k+1].
    let mut x = 0usize;
    for (k, &(parabola, _, _)) in envelope.iter().enumerate() {
        let id = site[parabola as usize];
        match envelope.get(k + 1) {
            Some(&(_, numerator, denominator)) => {
                // x + ½ ≤ numerator / denominator, without dividing (denominator > 0).
                while x < width && (x as f64 + 0.5) * denominator <= numerator {
                    nearest_row[x] = id;
                    x += 1;
                }
            }
            None => nearest_row[x..].fill(id),
        }
    }
}

/// Squared distance (texels², exact) from every pixel centre to the nearest `true` pixel centre,
/// [`INFINITE_DISTANCE_SQ`] where the mask has none.
///
/// # Panics
/// If `mask.len() != width * height`, or a side exceeds 32768 pixels (twice the largest
/// profile; beyond it packed ids could reach [`NO_SITE`] and squared distances overflow `u32`).
pub fn distance_sq_to_mask(mask: &[bool], width: usize, height: usize) -> Vec<u32> {
    assert_eq!(mask.len(), width * height, "mask size");
    assert!(width <= 1 << 15 && height <= 1 << 15, "the binary EDT takes at most 32768 pixels per side");
    let mut ids = vec![NO_SITE; mask.len()];
    if width == 0 {
        return Vec::new();
    }
    ids.par_chunks_mut(width).zip(mask.par_chunks(width)).enumerate().for_each(|(row, (ids, mask))| {
        for (column, (id, &solid)) in ids.iter_mut().zip(mask).enumerate() {
            if solid {
                *id = PixelCentres::id(column, row);
            }
        }
    });
    let mut nearest = feature_transform(&ids, &PixelCentres, width, height);
    nearest.par_chunks_mut(width).enumerate().for_each(|(row, nearest)| {
        for (column, value) in nearest.iter_mut().enumerate() {
            *value = if *value == NO_SITE {
                INFINITE_DISTANCE_SQ
            } else {
                let (sx, sy) = PixelCentres::pixel(*value);
                let (dx, dy) = (column as i64 - sx, row as i64 - sy);
                (dx * dx + dy * dy) as u32
            };
        }
    });
    nearest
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
    let magnitude =
        |d2: u32| if d2 == INFINITE_DISTANCE_SQ { f32::INFINITY } else { (d2 as f64).sqrt() as f32 - 0.5 };
    mask.iter()
        .zip(to_solid.iter().zip(&to_empty))
        .map(|(&solid, (&out, &inside))| if solid { -magnitude(inside) } else { magnitude(out) })
        .collect()
}
