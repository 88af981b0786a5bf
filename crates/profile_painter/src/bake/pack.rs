//! 8-bit packing of the shape map in the paper's RGBA layout.

use rayon::prelude::*;

use super::shape::{MapDomain, ShapeMap};

/// The shape map packed in the paper's RGBA8 layout:
/// R, G = the unit gradient's r and y components mapped from [−1, 1] to [0, 255];
/// B = the signed distance, `d = distance_offset + distance_scale × B / 255` (object units);
/// A = the binary shape (255 solid, 0 empty).
#[derive(Clone, Debug, Default)]
pub struct ShapeMapRgba8 {
    /// Where the texels lie.
    pub domain: MapDomain,
    /// Row-major RGBA texels, rows from the top.
    pub texels: Vec<[u8; 4]>,
    /// Signed distance at B = 0, object units.
    pub distance_offset: f32,
    /// Signed-distance span of B = 0…255, object units.
    pub distance_scale: f32,
}

impl ShapeMapRgba8 {
    /// Decodes the signed distance (object units) of a blue value.
    pub fn distance_of(&self, blue: u8) -> f32 {
        self.distance_offset + self.distance_scale * blue as f32 / 255.0
    }

    /// The texels as a flat byte slice (R, G, B, A per texel).
    pub fn as_bytes(&self) -> &[u8] {
        self.texels.as_flattened()
    }
}

/// Maps [−1, 1] to [0, 255] as `127.5 × value + 127.5`, rounding to nearest (ties to even);
/// values outside saturate.
fn unorm8_signed(value: f32) -> u8 {
    unorm8_of_scaled(value * 127.5 + 127.5) as u8
}

/// Maps [0, 1] to [0, 255], rounding to nearest (ties to even); values outside saturate and NaN
/// maps to 0.
#[inline(always)]
pub(super) fn unorm8(value: f32) -> u8 {
    unorm8_of_scaled(value * 255.0) as u8
}

/// A value already scaled to [0, 255], saturated and rounded to a byte, as a word: the
/// rounding of [`unorm8`], written so that loops over many values vectorize on baseline x86-64,
/// where saturating float-to-integer casts, `f32::clamp` and libm `round` go lane by lane (they
/// were most of the packing time): plain comparisons, then 2²³ added so that the float's low
/// mantissa bits are the rounded integer.
#[inline(always)]
fn unorm8_of_scaled(scaled: f32) -> u32 {
    // NaN fails both comparisons and becomes 0.
    let clamped = if scaled > 255.0 {
        255.0
    } else if scaled >= 0.0 {
        scaled
    } else {
        0.0
    };
    (clamped + 8_388_608.0).to_bits() & 0xff
}

/// [`unorm8_of_scaled`] of a value already scaled and known to lie in [0, 255] up to rounding:
/// without the clamping, in fewer instructions per lane, and the same byte for any value from
/// −0.25 to 255.5 (just below 2²³ the float's step is ½, so a value under −0.25 would round
/// into the lower binade). A value further out gives some byte, which the caller must not keep.
#[inline(always)]
pub(super) fn byte_in_range(scaled: f32) -> u32 {
    (scaled + 8_388_608.0).to_bits() & 0xff
}

/// [`rgba8_texel`] of a unit gradient with B = 0, as a little-endian word (the components of a
/// unit vector need no clamping: [`byte_in_range`]); A is 255 where `sign` is negative (a solid
/// texel), from its sign bit.
#[inline(always)]
pub(super) fn rg_a_word(gradient: [f32; 2], sign: f32) -> u32 {
    byte_in_range(gradient[0] * 127.5 + 127.5)
        | (byte_in_range(gradient[1] * 127.5 + 127.5) << 8)
        | (((sign.to_bits() as i32) >> 31) as u32 & 0xff00_0000)
}

/// One texel of the paper's layout: gradient in R, G, the quantized distance `blue` in B, the
/// shape in A.
pub(super) fn rgba8_texel(gradient: [f32; 2], blue: u8, solid: bool) -> [u8; 4] {
    [unorm8_signed(gradient[0]), unorm8_signed(gradient[1]), blue, if solid { 255 } else { 0 }]
}

/// The `(distance_offset, distance_scale)` that map `[min, max]` onto B = 0…255.
pub(super) fn distance_range(min: f32, max: f32) -> (f32, f32) {
    match (min.is_finite(), max > min) {
        (true, true) => (min, max - min),
        // A constant field (e.g. an empty profile): B = 0 decodes to that constant.
        (true, false) => (min, 1.0),
        (false, _) => (0.0, 1.0),
    }
}

impl ShapeMap {
    /// Packs into the paper's RGBA8 layout; the distance range is the map's own.
    pub fn to_rgba8(&self) -> ShapeMapRgba8 {
        let (min, max) = self
            .texels
            .par_iter()
            .fold(|| (f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), t| (lo.min(t[2]), hi.max(t[2])))
            .reduce(|| (f32::INFINITY, f32::NEG_INFINITY), |a, b| (a.0.min(b.0), a.1.max(b.1)));
        let (offset, scale) = distance_range(min, max);
        let inverse_scale = 1.0 / scale;
        let texels = self
            .texels
            .par_iter()
            .map(|&[gr, gy, d, shape]| {
                rgba8_texel([gr, gy], unorm8((d - offset) * inverse_scale), shape >= 0.5)
            })
            .collect();
        ShapeMapRgba8 { domain: self.domain, texels, distance_offset: offset, distance_scale: scale }
    }

    /// The texels as flat `f32` values, the float layout (R = ∂d/∂r, G = ∂d/∂y, B = d, A = shape).
    pub fn as_floats(&self) -> &[f32] {
        self.texels.as_flattened()
    }
}
