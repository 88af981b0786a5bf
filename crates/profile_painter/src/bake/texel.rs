//! Step 4 of the shape bake: each texel's signed distance (sub-texel, from the edge segments
//! near the edge and the nearest foot point beyond) and unit gradient, a row at a time, into
//! the float layout ([`TexelSolver::solve_row`]) or straight into RGBA8 words
//! ([`TexelSolver::pack_row`]). Both compute the same distances and gradients.

use super::build::Build;
use super::near_field::{EdgeSearch, TILE};
use super::pack::{byte_in_range, rg_a_word};
use super::voronoi::{NearestRow, ROW_CHUNK};
use crate::bake::build::in_build;
use crate::profile::{Profile, SOLID_THRESHOLD};

/// Step 4: the sub-texel distance and gradient of any texel, from the site with its nearest
/// foot point.
pub(super) struct TexelSolver<'a> {
    pub profile: &'a Profile,
    pub pad: usize,
    /// Object units per texel.
    pub unit: f32,
    /// The distance (texels) reported where there is no edge at all.
    pub far_texels: f32,
    pub search: EdgeSearch<'a>,
}

impl TexelSolver<'_> {
    /// The profile's coverage along domain row `y` (`None` in the padding).
    fn coverage_row(&self, y: usize) -> Option<&[u16]> {
        let (width, height) = (self.profile.width() as usize, self.profile.height() as usize);
        y.checked_sub(self.pad)
            .filter(|&j| j < height)
            .map(|j| &self.profile.coverage()[j * width..(j + 1) * width])
    }

    /// Row `y`'s signs (−1 solid, +1 empty; the padding past the profile, and past the row, is
    /// empty), [`NearestRow::padded`]`(width)` long: a float per texel, as the texel pass
    /// multiplies by it, and the compare-and-select vectorizes.
    #[inline(always)]
    fn row_signs<'s>(&self, y: usize, width: usize, scratch: &'s mut RowScratch) -> &'s [f32] {
        let coverage = self.coverage_row(y).unwrap_or(&[]);
        let padded = NearestRow::padded(width);
        let sign_row = &mut scratch.sign;
        sign_row.resize(padded, 1.0);
        let inside = coverage.len().min(padded);
        // Solid is the coverage's top bit: it becomes the float's sign bit (a compare of
        // unsigned 16-bit lanes does not vectorize on baseline x86-64).
        const _: () = assert!(SOLID_THRESHOLD == 0x8000);
        for (sign, &c) in sign_row[..inside].iter_mut().zip(coverage) {
            *sign = f32::from_bits(1.0f32.to_bits() | (u32::from(c & 0x8000) << 16));
        }
        sign_row[inside..].fill(1.0);
        sign_row
    }

    /// For each of the `texels` texels of row `y` from column `x` on (a chunk) with a segment
    /// within the band, `near(k, signed, gradient)`: texel x + k's signed distance (texels) to
    /// the nearest segment and its unit gradient (object space); `sign` holds the chunk's signs.
    #[inline(always)]
    fn for_each_near_texel(
        &self,
        x: usize,
        y: usize,
        texels: usize,
        sign: &[f32],
        mut near: impl FnMut(usize, f32, [f32; 2]),
    ) {
        let mask = self.search.near.near_mask(x, y, texels);
        // A tile's row of texels at a time (`EdgeSearch::nearest_in_tile_row`).
        for group in 0..texels.div_ceil(TILE) {
            let bits = (mask >> (group * TILE)) & ((1 << TILE) - 1);
            if bits == 0 {
                continue;
            }
            let first = group * TILE;
            let solid = std::array::from_fn(|k| sign.get(first + k).is_some_and(|&s| s < 0.0));
            let found = self.search.nearest_in_tile_row(x + first, y, bits, solid);
            for (k, texel) in found.into_iter().enumerate() {
                if let Some((length, gradient)) = texel {
                    // Object space has +y up: flip the texel-space y component.
                    near(first + k, sign[first + k] * length, [gradient[0], -gradient[1]]);
                }
            }
        }
    }

    /// Solves row `y`, given each texel's nearest foot point (`nearest`, perhaps with no feet:
    /// no edge anywhere), handing each chunk of [`ROW_CHUNK`] texels from texel `x` on to
    /// `emit(x, chunk)` (the chunk's texels past the row's end are not part of the map):
    /// each texel's signed distance (object units, negative inside), unit gradient (object
    /// space, +y up) and sign (−1 solid, +1 empty). `scratch` holds the row's signs.
    #[inline(always)]
    pub fn solve_row(
        &self,
        y: usize,
        nearest: &NearestRow,
        scratch: &mut RowScratch,
        mut emit: impl FnMut(usize, &SolvedChunk),
    ) {
        let centre_y = y as f32 + 0.5;
        let width = nearest.width;
        let signs = self.row_signs(y, width, scratch);
        let mut chunk = SolvedChunk::default();
        let no_feet = nearest.no_feet;
        for x in (0..width).step_by(ROW_CHUNK) {
            let range = x..x + ROW_CHUNK;
            chunk.sign.copy_from_slice(&signs[range.clone()]);
            if no_feet {
                for k in 0..ROW_CHUNK {
                    let sign = chunk.sign[k];
                    (chunk.distance[k], chunk.gradient_r[k], chunk.gradient_y[k]) =
                        (sign * self.far_texels * self.unit, 1.0, 0.0);
                }
            } else {
                let (foot_x, foot_y) = (&nearest.foot_x[range.clone()], &nearest.foot_y[range]);
                // The chunk's first texel centre; `k as f32` of the unrolled lanes are constants
                // (a usize-to-float conversion per texel would run lane by lane).
                let first_x = x as f32 + 0.5;
                for k in 0..ROW_CHUNK {
                    let (dx, dy) = (first_x + k as f32 - foot_x[k], centre_y - foot_y[k]);
                    let (signed, gradient) = far_texel(dx, dy, dx * dx + dy * dy, chunk.sign[k]);
                    chunk.distance[k] = signed * self.unit;
                    (chunk.gradient_r[k], chunk.gradient_y[k]) = (gradient[0], gradient[1]);
                }
            }
            self.for_each_near_texel(x, y, ROW_CHUNK.min(width - x), &chunk.sign, |k, signed, gradient| {
                chunk.distance[k] = signed * self.unit;
                (chunk.gradient_r[k], chunk.gradient_y[k]) = (gradient[0], gradient[1]);
            });
            emit(x, &chunk);
        }
    }

    /// Solves row `y` as [`Self::solve_row`] does (the same distances and gradients) and packs
    /// it straight into the RGBA8 words of `out` (the row's texels): R, G and A as
    /// [`super::ShapeMap::to_rgba8`] packs them, B by `blue`. Keeps per lane the lowest and
    /// highest signed distance (texels) of the row's texels in `low` and `high`.
    ///
    /// On x86-64 CPUs with AVX2 the same code runs compiled for it (8 lanes a vector instead
    /// of 4): the same operations in the same order, so the words are bit-identical.
    #[allow(unsafe_code)]
    pub fn pack_row(
        &self,
        y: usize,
        nearest: &NearestRow,
        scratch: &mut RowScratch,
        blue: BlueMapping,
        out: &mut [[u8; 4]],
        range: [&mut [f32; RANGE_LANES]; 2],
    ) {
        in_build!(
            Build::for_this_cpu(),
            self.pack_row_portable(y, nearest, scratch, blue, out, range),
            self.pack_row_avx2(y, nearest, scratch, blue, out, range)
        )
    }

    /// [`Self::pack_row`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn pack_row_avx2(
        &self,
        y: usize,
        nearest: &NearestRow,
        scratch: &mut RowScratch,
        blue: BlueMapping,
        out: &mut [[u8; 4]],
        range: [&mut [f32; RANGE_LANES]; 2],
    ) {
        self.pack_row_portable(y, nearest, scratch, blue, out, range)
    }

    /// [`Self::pack_row`] for any CPU.
    #[inline(always)]
    pub(super) fn pack_row_portable(
        &self,
        y: usize,
        nearest: &NearestRow,
        scratch: &mut RowScratch,
        blue: BlueMapping,
        out: &mut [[u8; 4]],
        [low, high]: [&mut [f32; RANGE_LANES]; 2],
    ) {
        let centre_y = y as f32 + 0.5;
        let width = nearest.width;
        let signs = self.row_signs(y, width, scratch);
        let no_feet = nearest.no_feet;
        let (mut words, mut signed) = ([0u32; ROW_CHUNK], [0f32; ROW_CHUNK]);
        for x in (0..width).step_by(ROW_CHUNK) {
            let range = x..x + ROW_CHUNK;
            let (foot_x, foot_y, sign) =
                (&nearest.foot_x[range.clone()], &nearest.foot_y[range.clone()], &signs[range]);
            let first_x = x as f32 + 0.5;
            if no_feet {
                for k in 0..ROW_CHUNK {
                    signed[k] = sign[k] * self.far_texels;
                    words[k] = texel_word(signed[k], [1.0, 0.0], sign[k], blue);
                }
            } else {
                for k in 0..ROW_CHUNK {
                    let (dx, dy) = (first_x + k as f32 - foot_x[k], centre_y - foot_y[k]);
                    let gradient;
                    (signed[k], gradient) = far_texel(dx, dy, dx * dx + dy * dy, sign[k]);
                    words[k] = texel_word(signed[k], gradient, sign[k], blue);
                }
            }
            let texels = ROW_CHUNK.min(width - x);
            self.for_each_near_texel(x, y, texels, sign, |k, near_signed, gradient| {
                signed[k] = near_signed;
                words[k] = texel_word(signed[k], gradient, sign[k], blue);
            });
            if let Some(out) = out.get_mut(x..x + ROW_CHUNK) {
                // A whole chunk: fixed-length loops vectorize.
                for k in 0..ROW_CHUNK {
                    out[k] = words[k].to_le_bytes();
                    // Plain comparisons: `f32::min` / `max` carry NaN handling that does not
                    // vectorize.
                    low[k] = if signed[k] < low[k] { signed[k] } else { low[k] };
                    high[k] = if signed[k] > high[k] { signed[k] } else { high[k] };
                }
            } else {
                for (k, texel) in out[x..].iter_mut().enumerate().take(texels) {
                    *texel = words[k].to_le_bytes();
                    (low[k], high[k]) = (low[k].min(signed[k]), high[k].max(signed[k]));
                }
            }
        }
    }
}

/// A texel beyond the band, `(dx, dy)` (texels, y down) from its foot point at `distance_sq`:
/// its signed distance (texels) and unit gradient (object space, +y up).
#[inline(always)]
fn far_texel(dx: f32, dy: f32, distance_sq: f32, sign: f32) -> (f32, [f32; 2]) {
    let length = distance_sq.sqrt();
    let inverse = sign / length;
    (sign * length, [dx * inverse, -dy * inverse])
}

/// How B quantizes a signed distance given in texels: `255 × (distance − offset) / scale` with
/// the distance in object units, as one multiply and one subtraction per texel (to within
/// 10⁻⁵ of a step of quantizing the distance in object units).
#[derive(Clone, Copy)]
pub(super) struct BlueMapping {
    /// B steps per texel of distance.
    per_texel: f32,
    /// B of distance 0, negated.
    offset_steps: f32,
}

impl BlueMapping {
    /// B for the range `offset … offset + scale` (object units, `scale` > 0) with `unit` object
    /// units per texel.
    pub fn new(offset: f32, scale: f32, unit: f32) -> Self {
        let steps_per_unit = 255.0 / scale;
        Self { per_texel: unit * steps_per_unit, offset_steps: offset * steps_per_unit }
    }

    /// B of signed distance `signed` (texels), as a word; a distance outside the range gives
    /// some byte, which the caller must not keep.
    #[inline(always)]
    fn byte(self, signed: f32) -> u32 {
        byte_in_range(signed * self.per_texel - self.offset_steps)
    }
}

/// A texel's RGBA8 word (little-endian R, G, B, A).
#[inline(always)]
fn texel_word(signed: f32, gradient: [f32; 2], sign: f32, blue: BlueMapping) -> u32 {
    rg_a_word(gradient, sign) | (blue.byte(signed) << 16)
}

/// [`ROW_CHUNK`] solved texels: signed distance (object units), unit gradient (object space,
/// +y up) and sign (−1 solid, +1 empty).
#[derive(Default)]
pub(super) struct SolvedChunk {
    pub distance: [f32; ROW_CHUNK],
    pub gradient_r: [f32; ROW_CHUNK],
    pub gradient_y: [f32; ROW_CHUNK],
    pub sign: [f32; ROW_CHUNK],
}

/// Lanes of the distance range kept per band of rows (the range loop vectorizes).
pub(super) const RANGE_LANES: usize = ROW_CHUNK;

/// A band's scratch for its current row: the row's signs (−1 solid, +1 empty),
/// [`NearestRow::padded`] long.
#[derive(Default)]
pub(super) struct RowScratch {
    sign: Vec<f32>,
}
