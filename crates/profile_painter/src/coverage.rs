//! Exact area coverage of closed polylines: each texel gets the area of the outline's interior
//! inside its square, computed analytically (signed-area accumulation), not by supersampling;
//! and the compositing of a profile's paths over its painted pixels.
//!
//! How: every edge adds, to each texel it crosses, the signed area between the edge and the
//! texel's right side, and to the texel after it the rest of its height; a running sum along the
//! row then gives each texel the interior's area in it (the winding number integrated over the
//! texel). Coverage is that area's magnitude, clamped to 1: exact for outlines that do not
//! overlap themselves. Edges left of the window count as if on its left side, so an outline
//! reaching past the revolution axis (x < 0) still fills column 0 exactly.
//!
//! All arithmetic is in `f64`: texel areas are exact to about 10⁻¹², far below the 16-bit
//! coverage step the profile stores.

use crate::path::{PathMode, ProfilePath};
use crate::profile::{COVERAGE_ONE, Profile};
use crate::rect::DirtyRect;

/// Rows rasterized at once when compositing (bounds the scratch memory to a band).
const BAND_ROWS: u32 = 64;

/// Coverage of the closed polylines (texel coordinates, x right, y down; each implicitly closed
/// from its last point to its first) over the texels of `window`, row by row into `out`
/// (`window.width() × window.height()` values in [0, 1]). The polylines' winding adds up: an
/// inner loop running the other way cuts a hole.
pub fn coverage(polylines: &[&[[f64; 2]]], window: DirtyRect, out: &mut [f64]) {
    let edges = polylines.iter().flat_map(|polyline| {
        (0..polyline.len()).map(move |k| (polyline[k], polyline[(k + 1) % polyline.len()]))
    });
    coverage_of_edges(edges, window, &mut Vec::new(), out);
}

/// [`coverage`] of a set of directed edges, with `scratch` for the accumulators.
fn coverage_of_edges(
    edges: impl Iterator<Item = Edge>,
    window: DirtyRect,
    scratch: &mut Vec<f64>,
    out: &mut [f64],
) {
    let (width, height) = (window.width() as usize, window.height() as usize);
    assert_eq!(out.len(), width * height, "coverage: output size");
    // One accumulator more than the row's texels: the spill of edges inside the last texel.
    let stride = width + 1;
    scratch.clear();
    scratch.resize(stride * height, 0.0);
    let origin = [window.x0 as f64, window.y0 as f64];
    for (a, b) in edges {
        let a = [a[0] - origin[0], a[1] - origin[1]];
        let b = [b[0] - origin[0], b[1] - origin[1]];
        add_edge(scratch, stride, width as f64, height as f64, a, b);
    }
    for (row, out_row) in scratch.chunks_exact(stride).zip(out.chunks_exact_mut(width.max(1))) {
        let mut winding_area = 0.0;
        for (value, spill) in out_row.iter_mut().zip(row) {
            winding_area += spill;
            *value = winding_area.abs().min(1.0);
        }
    }
}

/// A directed edge, texels.
type Edge = ([f64; 2], [f64; 2]);

/// A polyline's edges sorted into the bands of [`BAND_ROWS`] rows of `rect` they cross.
fn edges_by_band(polyline: &[[f64; 2]], rect: DirtyRect) -> Vec<Vec<Edge>> {
    let bands = rect.height().div_ceil(BAND_ROWS) as usize;
    let mut by_band = vec![Vec::new(); bands];
    for k in 0..polyline.len() {
        let (a, b) = (polyline[k], polyline[(k + 1) % polyline.len()]);
        if a[1] == b[1] {
            continue;
        }
        let band_of = |y: f64| ((y - rect.y0 as f64) / BAND_ROWS as f64).floor();
        let first = band_of(a[1].min(b[1])).max(0.0);
        let last = band_of(a[1].max(b[1])).min(bands as f64 - 1.0);
        if first > last {
            continue;
        }
        for band in first as usize..=last as usize {
            by_band[band].push((a, b));
        }
    }
    by_band
}

/// Adds edge `a → b` (window texels) to the accumulators of the rows it crosses.
fn add_edge(accumulated: &mut [f64], stride: usize, width: f64, height: f64, a: [f64; 2], b: [f64; 2]) {
    if a[1] == b[1] {
        return; // Horizontal edges enclose no area.
    }
    let (y_lo, y_hi) = (a[1].min(b[1]).max(0.0), a[1].max(b[1]).min(height));
    if y_lo >= y_hi {
        return;
    }
    let x_at = |y: f64| a[0] + (b[0] - a[0]) * ((y - a[1]) / (b[1] - a[1]));
    let direction = if b[1] > a[1] { 1.0 } else { -1.0 };
    let mut row = y_lo.floor() as usize;
    let mut y = y_lo;
    while y < y_hi {
        let y_next = ((row + 1) as f64).min(y_hi);
        let line = &mut accumulated[row * stride..(row + 1) * stride];
        add_piece(line, width, x_at(y), x_at(y_next), direction * (y_next - y));
        y = y_next;
        row += 1;
    }
}

/// Adds the part of an edge inside one row: from x `x_from` to `x_to`, signed height `dy`.
fn add_piece(line: &mut [f64], width: f64, x_from: f64, x_to: f64, dy: f64) {
    let (lo, hi) = (x_from.min(x_to), x_from.max(x_to));
    if hi <= lo {
        add_within_texel(line, width, lo, dy);
        return;
    }
    // Split at the texel boundaries; each part gets its share of the height.
    let per_x = dy / (hi - lo);
    let mut left = lo;
    while left < hi {
        let right = if left < 0.0 {
            hi.min(0.0)
        } else if left >= width {
            hi
        } else {
            (left.floor() + 1.0).min(hi)
        };
        add_within_texel(line, width, 0.5 * (left + right), per_x * (right - left));
        left = right;
    }
}

/// Adds a straight piece of height `dy` whose mean x is `x_mid`, lying within one texel column
/// (or wholly left of the window, or right of it).
fn add_within_texel(line: &mut [f64], width: f64, x_mid: f64, dy: f64) {
    if x_mid <= 0.0 {
        line[0] += dy;
    } else if x_mid < width {
        let column = x_mid.floor();
        let right_of_piece = column + 1.0 - x_mid;
        let column = column as usize;
        line[column] += dy * right_of_piece;
        line[column + 1] += dy * (1.0 - right_of_piece);
    }
}

/// Each path flattened at the profile's resolution (texels per width unit = its width).
pub fn flatten_paths(paths: &[ProfilePath], profile_width: u32) -> Vec<Vec<[f64; 2]>> {
    paths.iter().map(|path| path.flatten(f64::from(profile_width))).collect()
}

/// The texels a path may touch at `width × height`.
pub fn path_rect(path: &ProfilePath, width: u32, height: u32) -> DirtyRect {
    let Some((lo, hi)) = path.bounds() else { return DirtyRect::EMPTY };
    let scale = f64::from(width);
    // One texel of margin against rounding; parts left of the axis land in column 0.
    DirtyRect::covering(
        [(lo[0] * scale) as f32 - 1.0, (lo[1] * scale) as f32 - 1.0],
        [(hi[0] * scale) as f32 + 1.0, (hi[1] * scale) as f32 + 1.0],
        width,
        height,
    )
}

/// Writes into `composed`, over `rect`, the painted `pixels` with every path applied in order
/// (add: `max(c, p)`, cut: `min(c, 1 − p)`, `p` the path's exact coverage). `flattened` is
/// [`flatten_paths`] of `paths` at the profile's width. Texels no path touches keep the pixels'
/// value exactly.
pub fn composite(
    pixels: &Profile,
    paths: &[ProfilePath],
    flattened: &[Vec<[f64; 2]>],
    rect: DirtyRect,
    composed: &mut Profile,
) {
    let (width, height) = (pixels.width(), pixels.height());
    assert_eq!((composed.width(), composed.height()), (width, height), "composite: sizes differ");
    let rect = rect.intersect(DirtyRect::full(width, height));
    if rect.is_empty() {
        return;
    }
    let touched: Vec<(usize, DirtyRect, Vec<Vec<Edge>>)> = paths
        .iter()
        .enumerate()
        .map(|(k, path)| (k, path_rect(path, width, height).intersect(rect)))
        .filter(|(_, r)| !r.is_empty())
        .map(|(k, r)| (k, r, edges_by_band(&flattened[k], rect)))
        .collect();
    // Untouched texels keep the pixels' value; each path then combines into the stored values
    // directly (rounding is monotone, so max and min commute with the 16-bit quantization).
    for row in rect.y0..rect.y1 {
        let start = pixels.index(rect.x0, row);
        let end = start + rect.width() as usize;
        composed.coverage_mut()[start..end].copy_from_slice(&pixels.coverage()[start..end]);
    }
    let quantize = |value: f64| (value * f64::from(COVERAGE_ONE)).round() as u16;
    let mut path_coverage = Vec::new();
    let mut scratch = Vec::new();
    let mut band_y = rect.y0;
    while band_y < rect.y1 {
        let band = DirtyRect { x0: rect.x0, y0: band_y, x1: rect.x1, y1: (band_y + BAND_ROWS).min(rect.y1) };
        let band_index = ((band_y - rect.y0) / BAND_ROWS) as usize;
        for (k, path_window, by_band) in &touched {
            let window = path_window.intersect(band);
            if window.is_empty() {
                continue;
            }
            path_coverage.clear();
            path_coverage.resize((window.width() * window.height()) as usize, 0.0);
            coverage_of_edges(by_band[band_index].iter().copied(), window, &mut scratch, &mut path_coverage);
            let mode = paths[*k].mode;
            for (row, coverage_row) in
                (window.y0..window.y1).zip(path_coverage.chunks_exact(window.width() as usize))
            {
                let start = composed.index(window.x0, row);
                let stored = &mut composed.coverage_mut()[start..start + coverage_row.len()];
                match mode {
                    PathMode::Add => {
                        for (c, &p) in stored.iter_mut().zip(coverage_row) {
                            *c = (*c).max(quantize(p));
                        }
                    }
                    PathMode::Cut => {
                        for (c, &p) in stored.iter_mut().zip(coverage_row) {
                            *c = (*c).min(quantize(1.0 - p));
                        }
                    }
                }
            }
        }
        band_y = band.y1;
    }
}

/// A new profile: `pixels` with `paths` applied everywhere.
pub fn composed_profile(pixels: &Profile, paths: &[ProfilePath]) -> Profile {
    let mut composed = pixels.clone();
    if !paths.is_empty() {
        let flattened = flatten_paths(paths, pixels.width());
        composite(pixels, paths, &flattened, DirtyRect::full(pixels.width(), pixels.height()), &mut composed);
    }
    composed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_square_on_the_grid_covers_exactly_its_texel() {
        let square = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]];
        let mut out = vec![0.0; 9];
        coverage(&[&square], DirtyRect::full(3, 3), &mut out);
        assert_eq!(out, [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn an_outline_past_the_axis_fills_column_zero() {
        let square = [[-5.0, 0.0], [0.5, 0.0], [0.5, 1.0], [-5.0, 1.0]];
        let mut out = vec![0.0; 2];
        coverage(&[&square], DirtyRect::full(2, 1), &mut out);
        assert!((out[0] - 0.5).abs() < 1e-12 && out[1] == 0.0, "{out:?}");
    }

    #[test]
    fn a_window_sees_the_same_values_as_the_whole_grid() {
        let triangle = [[0.3, 0.2], [7.7, 2.9], [2.1, 6.6]];
        let mut whole = vec![0.0; 64];
        coverage(&[&triangle], DirtyRect::full(8, 8), &mut whole);
        let window = DirtyRect { x0: 2, y0: 3, x1: 6, y1: 7 };
        let mut part = vec![0.0; 16];
        coverage(&[&triangle], window, &mut part);
        for (k, value) in part.iter().enumerate() {
            let (x, y) = (2 + k % 4, 3 + k / 4);
            assert!((value - whole[y * 8 + x]).abs() < 1e-12);
        }
    }
}
