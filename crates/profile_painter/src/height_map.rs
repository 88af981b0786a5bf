//! The micro-relief height map H(u, v) ∈ [0, 1] (CONTRACT §1): u runs around the axis
//! (wrapping), v runs down the profile's rows, white = high.

use crate::image_io::{decode_limited, encode_grey16, map_rgba_unit};
use crate::profile::{ProfileError, check_size, luma_709, quantize_unit};

/// A height map stored at 16 bits per texel (65535 = height 1), row-major from the top row.
///
/// Column `i` of W covers u ∈ [i/W, (i+1)/W] (the angle around the axis / 2π), row `j` of H
/// covers v ∈ [j/H, (j+1)/H] (0 at the top of the profile).
#[derive(Clone, PartialEq, Eq)]
pub struct HeightMap {
    width: u32,
    height: u32,
    values: Vec<u16>,
}

impl std::fmt::Debug for HeightMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeightMap")
            .field("width", &self.width)
            .field("height", &self.height)
            .finish_non_exhaustive()
    }
}

impl HeightMap {
    /// A height map from stored 16-bit values (65535 = 1), row-major from the top row.
    pub fn from_values(width: u32, height: u32, values: Vec<u16>) -> Result<Self, ProfileError> {
        check_size(width, height)?;
        let expected = width as usize * height as usize;
        if values.len() != expected {
            return Err(ProfileError::WrongLength { expected, actual: values.len() });
        }
        Ok(Self { width, height, values })
    }

    /// A height map from a closure giving H in [0, 1] for texel (column, row).
    pub fn from_fn(
        width: u32,
        height: u32,
        mut height_of: impl FnMut(u32, u32) -> f32,
    ) -> Result<Self, ProfileError> {
        check_size(width, height)?;
        let values = (0..height)
            .flat_map(|j| (0..width).map(move |i| (i, j)))
            .map(|(i, j)| quantize_unit(height_of(i, j)))
            .collect();
        Self::from_values(width, height, values)
    }

    /// Decodes a PNG: H = luma × alpha (white = high, transparent = low), full 16-bit precision.
    pub fn from_image_bytes(bytes: &[u8]) -> Result<Self, ProfileError> {
        let image = decode_limited(bytes)?;
        let (width, height) = (image.width(), image.height());
        check_size(width, height)?;
        let values = match image {
            image::DynamicImage::ImageLuma16(grey) => grey.into_raw(),
            other => map_rgba_unit(&other, |r, g, b, a| quantize_unit(a * luma_709(r, g, b)))?,
        };
        Self::from_values(width, height, values)
    }

    /// Encodes as a 16-bit grey PNG, white = high (CONTRACT §4).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, ProfileError> {
        Ok(encode_grey16(self.width, self.height, &self.values)?)
    }

    /// Width in texels (around the axis).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels (down the profile).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Stored values, row-major from the top row (65535 = 1).
    pub fn values(&self) -> &[u16] {
        &self.values
    }

    /// H of texel (column, row) in [0, 1].
    pub fn value_at(&self, column: u32, row: u32) -> f32 {
        self.values[row as usize * self.width as usize + column as usize] as f32 / u16::MAX as f32
    }
}
