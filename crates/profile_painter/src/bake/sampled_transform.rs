//! Distance transforms of sampled functions (Felzenszwalb & Huttenlocher): for every pixel p
//! of a grid, min over pixels t of |p − t|² + f(t), exact up to the rounding of single-precision
//! samples and linear in the pixels, as the lower envelope of the parabolas (x − t)² + f(t)
//! along every row and then down every column.
//!
//! `far_sites` runs two of them: the squared distance from every texel to the nearest site
//! pixel ([`squared_distance_to_mask`], a column sweep then rows), and from that the reach
//! test of every site pixel ([`within_reach`]).
//!
//! [`squared_distance_to_mask`] is a twin of [`super::edt::distance_sq_to_mask`], the exact
//! binary EDT measured against OpenCV: that one goes through the feature transform (a site id
//! and a nearest id per pixel, `u32` distances exact to the largest sides), this one keeps a
//! `u16` offset and an `f32` square per pixel (exact below 2²⁴, 4 096 texels), which is all the
//! reach test needs: half the memory, and about half the time on 1024² text (≈ 10 against ≈ 20
//! ms). Moving `edt`'s onto the column sweep would leave one.

use rayon::prelude::*;

/// Columns per task of a column pass (read from the rows a strip-wide run at a time).
const STRIP: usize = 32;

/// Rows per task of a row pass.
const ROWS_PER_TASK: usize = 16;

/// Squared distance (texels²) from every pixel centre to the nearest `true` pixel centre of
/// `mask` (`width × height`, row-major; sides up to 32 768), +∞ where the mask has none:
/// down every column the distance in y to the nearest set pixel (two sweeps over whole rows),
/// then along every row the lower envelope of (x − t)² + dy(t)².
pub(super) fn squared_distance_to_mask(mask: &[bool], width: usize, height: usize) -> Vec<f32> {
    assert_eq!(mask.len(), width * height, "grid size");
    assert!(width <= 1 << 15 && height <= 1 << 15, "sides up to 32 768");
    if width == 0 || height == 0 {
        return Vec::new();
    }
    // u16::MAX: no set pixel in the column on that side (an offset is below 2¹⁵).
    const NONE: u16 = u16::MAX;
    let mut offset = vec![NONE; mask.len()];
    // The set pixels (rows on all threads), then down and up, whole rows at a time: every
    // column's sweep side by side, on one thread (two passes over 2 bytes a texel).
    offset.par_chunks_mut(width).zip(mask.par_chunks(width)).for_each(|(row, mask)| {
        for (value, &set) in row.iter_mut().zip(mask) {
            if set {
                *value = 0;
            }
        }
    });
    for y in 1..height {
        let (above, row) = offset.split_at_mut(y * width);
        let above = &above[(y - 1) * width..];
        for (value, &up) in row[..width].iter_mut().zip(above) {
            *value = (*value).min(up.saturating_add(1));
        }
    }
    for y in (0..height - 1).rev() {
        let (row, below) = offset.split_at_mut((y + 1) * width);
        let row = &mut row[y * width..];
        for (value, &down) in row.iter_mut().zip(&below[..width]) {
            *value = (*value).min(down.saturating_add(1));
        }
    }
    let mut squared = vec![0.0f32; mask.len()];
    squared
        .par_chunks_mut(width * ROWS_PER_TASK)
        .zip(offset.par_chunks(width * ROWS_PER_TASK))
        .for_each_init(
            || (Envelope::default(), vec![0.0f32; width]),
            |(envelope, samples), (out, offsets)| {
                for (out, offsets) in out.chunks_exact_mut(width).zip(offsets.chunks_exact(width)) {
                    for (sample, &dy) in samples.iter_mut().zip(offsets) {
                        *sample = if dy == NONE { f32::INFINITY } else { f32::from(dy) * f32::from(dy) };
                    }
                    envelope.transform(samples, out);
                }
            },
        );
    squared
}

/// Per pixel (column-major: pixel (x, y) at `x * height + y`), whether min over t of
/// |p − t|² + `weight[t]` ≤ 0 (`weight` row-major, +∞ samples take no part; it is left holding
/// the row pass's result where at most 0, +∞ elsewhere).
pub(super) fn within_reach(weight: &mut [f32], width: usize, height: usize) -> Vec<bool> {
    assert_eq!(weight.len(), width * height, "grid size");
    if width == 0 || height == 0 {
        return Vec::new();
    }
    weight.par_chunks_mut(width * ROWS_PER_TASK).for_each_init(
        || (Envelope::default(), vec![0.0f32; width]),
        |(envelope, samples), rows| {
            for row in rows.chunks_exact_mut(width) {
                samples.copy_from_slice(row);
                envelope.transform(samples, row);
                // Only a value at most 0 can reach a pixel (dy² ≥ 0 is added): the others take
                // no part in the column pass, which then costs only the pixels near a sample.
                for value in row.iter_mut() {
                    if *value > 0.0 {
                        *value = f32::INFINITY;
                    }
                }
            }
        },
    );
    let rows = &*weight;
    let mut reached = vec![false; weight.len()];
    reached.par_chunks_mut(height * STRIP).enumerate().for_each_init(
        || (Envelope::default(), Vec::new(), vec![0.0f32; height]),
        |(envelope, samples, out), (strip, reached)| {
            let (first, strip_width) = (strip * STRIP, reached.len() / height);
            samples.resize(reached.len(), 0.0);
            for (y, row) in rows.chunks_exact(width).enumerate() {
                for (k, &value) in row[first..first + strip_width].iter().enumerate() {
                    samples[k * height + y] = value;
                }
            }
            for (column, reached) in samples.chunks_exact(height).zip(reached.chunks_exact_mut(height)) {
                envelope.transform(column, out);
                for (reached, &value) in reached.iter_mut().zip(out.iter()) {
                    *reached = value <= 0.0;
                }
            }
        },
    );
    reached
}

/// Scratch of the 1-D transform: the parabolas of the lower envelope and where each begins.
/// Its arithmetic is double precision (the samples single): a crossing of two parabolas is
/// then placed to well under 10⁻⁶ texel, so that a pixel is given the lowest parabola's value
/// (or one within rounding of it) at any grid size.
#[derive(Default)]
struct Envelope {
    apex: Vec<u32>,
    start: Vec<f64>,
}

impl Envelope {
    /// `out[x]` = min over t of (x − t)² + `samples[t]` (+∞ where every sample is +∞).
    fn transform(&mut self, samples: &[f32], out: &mut [f32]) {
        let Self { apex, start } = self;
        apex.clear();
        start.clear();
        let value = |t: u32| f64::from(samples[t as usize]);
        for (t, &sample) in samples.iter().enumerate() {
            if sample == f32::INFINITY {
                continue;
            }
            let t = t as u32;
            // Drop the parabolas the new one lies below from where they begin on. Parabolas p
            // and q > p cross at x = (f(q) − f(p)) / 2(q − p) + (p + q) / 2.
            let mut begins = f64::NEG_INFINITY;
            while let (Some(&last), Some(&last_start)) = (apex.last(), start.last()) {
                let crossing =
                    (value(t) - value(last)) / f64::from(2 * (t - last)) + 0.5 * f64::from(t + last);
                if crossing <= last_start {
                    apex.pop();
                    start.pop();
                } else {
                    begins = crossing;
                    break;
                }
            }
            apex.push(t);
            start.push(begins);
        }
        if apex.is_empty() {
            out.fill(f32::INFINITY);
            return;
        }
        start.push(f64::INFINITY);
        let mut k = 0;
        for (x, out) in out.iter_mut().enumerate() {
            let x = x as f64;
            while start[k + 1] <= x {
                k += 1;
            }
            let dx = x - f64::from(apex[k]);
            *out = (dx * dx + value(apex[k])) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn brute_force(width: usize, height: usize, f: impl Fn(usize, usize) -> f32) -> Vec<f32> {
        let mut out = vec![f32::INFINITY; width * height];
        for y in 0..height {
            for x in 0..width {
                for v in 0..height {
                    for u in 0..width {
                        let (dx, dy) = (x as f32 - u as f32, y as f32 - v as f32);
                        out[y * width + x] = out[y * width + x].min(dx * dx + dy * dy + f(u, v));
                    }
                }
            }
        }
        out
    }

    proptest! {
        #[test]
        fn the_squared_distance_is_the_nearest_set_pixels(
            width in 1usize..40,
            height in 1usize..40,
            set in proptest::collection::vec(proptest::bool::weighted(0.05), 1600),
        ) {
            let mask = &set[..width * height];
            let got = squared_distance_to_mask(mask, width, height);
            let expected =
                brute_force(width, height, |u, v| if mask[v * width + u] { 0.0 } else { f32::INFINITY });
            prop_assert_eq!(got, expected);
        }

        #[test]
        fn a_pixel_is_within_reach_where_some_sample_reaches_it(
            width in 1usize..40,
            height in 1usize..40,
            values in proptest::collection::vec(prop_oneof![Just(f32::INFINITY), -60.0f32..60.0], 1600),
        ) {
            let weight = &values[..width * height];
            let got = within_reach(&mut weight.to_vec(), width, height);
            let expected = brute_force(width, height, |u, v| weight[v * width + u]);
            for y in 0..height {
                for x in 0..width {
                    let value = expected[y * width + x];
                    // Single precision: values within rounding of 0 may go either way.
                    if value.abs() > 1e-3 {
                        prop_assert_eq!(got[x * height + y], value <= 0.0, "({}, {}): {}", x, y, value);
                    }
                }
            }
        }
    }
}
