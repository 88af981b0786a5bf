//! The base profile: a W × H grid of coverage values that, revolved around the Y axis, makes the
//! solid (CONTRACT §1).

use crate::image_io::{ImageError, decode_limited, encode_grey16, map_rgba_unit};

/// Largest accepted width or height of a profile or height map, in texels.
pub const MAX_SIDE: u32 = 16_384;

/// Full coverage as stored: coverage `c` in [0, 1] is kept as `round(c × 65535)`.
///
/// Storing the 16-bit value the project file holds makes save → load bit-exact by construction.
pub const COVERAGE_ONE: u16 = u16::MAX;

/// Smallest stored coverage that counts as solid (coverage ≥ 0.5, i.e. ≥ 32767.5 / 65535).
pub const SOLID_THRESHOLD: u16 = 32_768;

/// A painted base profile.
///
/// Conventions (CONTRACT §1): the profile's width is one object unit; pixel (i, j), column `i`,
/// row `j` counted from the top, covers radius r ∈ [i/W, (i+1)/W] and height
/// y ∈ [(H−j−1)/W, (H−j)/W]. Column 0 touches the revolution axis.
#[derive(Clone, PartialEq, Eq)]
pub struct Profile {
    width: u32,
    height: u32,
    coverage: Vec<u16>,
}

impl std::fmt::Debug for Profile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Profile")
            .field("width", &self.width)
            .field("height", &self.height)
            .finish_non_exhaustive()
    }
}

/// Why a profile or height map could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    /// The size is zero in one dimension.
    #[error("the image is empty ({width} × {height} pixels)")]
    ZeroSize {
        /// Requested width in texels.
        width: u32,
        /// Requested height in texels.
        height: u32,
    },
    /// The size exceeds [`MAX_SIDE`].
    #[error("the image is {width} × {height} pixels; the largest supported side is {MAX_SIDE}")]
    TooLarge {
        /// Requested width in texels.
        width: u32,
        /// Requested height in texels.
        height: u32,
    },
    /// The texel buffer does not hold width × height values.
    #[error("expected {expected} texels, got {actual}")]
    WrongLength {
        /// width × height.
        expected: usize,
        /// Length of the given buffer.
        actual: usize,
    },
    /// The file could not be read or decoded as an image.
    #[error(transparent)]
    Image(#[from] ImageError),
}

/// Checks a grid size against the limits shared by profiles and height maps.
pub fn check_size(width: u32, height: u32) -> Result<(), ProfileError> {
    if width == 0 || height == 0 {
        return Err(ProfileError::ZeroSize { width, height });
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(ProfileError::TooLarge { width, height });
    }
    Ok(())
}

impl Profile {
    /// An empty (all-zero coverage) profile.
    pub fn new(width: u32, height: u32) -> Result<Self, ProfileError> {
        check_size(width, height)?;
        Ok(Self { width, height, coverage: vec![0; width as usize * height as usize] })
    }

    /// A profile from stored coverage values, row-major from the top row (`COVERAGE_ONE` = 1).
    pub fn from_coverage(width: u32, height: u32, coverage: Vec<u16>) -> Result<Self, ProfileError> {
        check_size(width, height)?;
        let expected = width as usize * height as usize;
        if coverage.len() != expected {
            return Err(ProfileError::WrongLength { expected, actual: coverage.len() });
        }
        Ok(Self { width, height, coverage })
    }

    /// A profile from a closure giving the coverage in [0, 1] of pixel (column, row).
    pub fn from_fn(
        width: u32,
        height: u32,
        mut coverage_of: impl FnMut(u32, u32) -> f32,
    ) -> Result<Self, ProfileError> {
        let mut profile = Self::new(width, height)?;
        for j in 0..height {
            for i in 0..width {
                profile.coverage[j as usize * width as usize + i as usize] = quantize_unit(coverage_of(i, j));
            }
        }
        Ok(profile)
    }

    /// Decodes an image file (PNG) by the contract's rule: coverage = alpha × (1 − luma), so black
    /// ink on white or on transparent is solid. Luma uses Rec. 709 weights on the stored values.
    pub fn from_image_bytes(bytes: &[u8]) -> Result<Self, ProfileError> {
        let image = decode_limited(bytes)?;
        let (width, height) = (image.width(), image.height());
        check_size(width, height)?;
        let coverage = match image {
            // Exact integer paths for the layouts revbump itself writes and common grey files.
            image::DynamicImage::ImageLuma16(grey) => grey.into_raw().iter().map(|&l| u16::MAX - l).collect(),
            image::DynamicImage::ImageLuma8(grey) => {
                grey.into_raw().iter().map(|&l| (255 - l) as u16 * 257).collect()
            }
            other => map_rgba_unit(&other, |r, g, b, a| quantize_unit(a * (1.0 - luma_709(r, g, b))))?,
        };
        Self::from_coverage(width, height, coverage)
    }

    /// Encodes the profile as a 16-bit grey PNG with luma = 1 − coverage: it looks like the
    /// painted profile and re-imports unchanged (CONTRACT §4).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, ProfileError> {
        let luma: Vec<u16> = self.coverage.iter().map(|&c| u16::MAX - c).collect();
        Ok(encode_grey16(self.width, self.height, &luma)?)
    }

    /// Width W in texels (covers r ∈ [0, 1]).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height H in texels (covers y ∈ [0, H/W]).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Side of one texel in object units: 1 / W.
    pub fn texel_size(&self) -> f32 {
        1.0 / self.width as f32
    }

    /// Height of the profile in object units: H / W.
    pub fn height_units(&self) -> f32 {
        self.height as f32 / self.width as f32
    }

    /// Stored coverage values, row-major from the top row.
    pub fn coverage(&self) -> &[u16] {
        &self.coverage
    }

    /// Mutable stored coverage values, row-major from the top row.
    pub fn coverage_mut(&mut self) -> &mut [u16] {
        &mut self.coverage
    }

    /// Coverage of pixel (column, row) in [0, 1].
    pub fn coverage_at(&self, column: u32, row: u32) -> f32 {
        self.coverage[self.index(column, row)] as f32 / COVERAGE_ONE as f32
    }

    /// Whether pixel (column, row) is solid (coverage ≥ 0.5).
    pub fn is_solid(&self, column: u32, row: u32) -> bool {
        self.coverage[self.index(column, row)] >= SOLID_THRESHOLD
    }

    /// Row-major index of pixel (column, row).
    pub fn index(&self, column: u32, row: u32) -> usize {
        row as usize * self.width as usize + column as usize
    }

    /// The solid mask, row-major from the top row.
    pub fn solid_mask(&self) -> Vec<bool> {
        self.coverage.iter().map(|&c| c >= SOLID_THRESHOLD).collect()
    }

    /// Rows (from the top) of the topmost and lowest solid pixels, or `None` if nothing is solid.
    pub fn solid_rows(&self) -> Option<(u32, u32)> {
        let w = self.width as usize;
        let solid_row = |j: &usize| self.coverage[j * w..(j + 1) * w].iter().any(|&c| c >= SOLID_THRESHOLD);
        let rows = 0..self.height as usize;
        let top = rows.clone().find(solid_row)?;
        let bottom = rows.rev().find(solid_row)?;
        Some((top as u32, bottom as u32))
    }

    /// y_top and y_bot in object units (CONTRACT §1): the upper edge of the topmost and the lower
    /// edge of the lowest solid row; `None` for an empty profile.
    pub fn y_extent(&self) -> Option<(f32, f32)> {
        let (top, bottom) = self.solid_rows()?;
        let texel = self.texel_size();
        let h = self.height as f32;
        Some(((h - top as f32) * texel, (h - bottom as f32 - 1.0) * texel))
    }

    /// The outer edge r of the outermost solid column in object units, `None` for an empty profile.
    pub fn solid_radius(&self) -> Option<f32> {
        let w = self.width as usize;
        let outermost = self
            .coverage
            .chunks_exact(w)
            .filter_map(|row| row.iter().rposition(|&c| c >= SOLID_THRESHOLD))
            .max()?;
        Some((outermost + 1) as f32 * self.texel_size())
    }
}

/// Rec. 709 luma of non-linear RGB in [0, 1].
pub fn luma_709(r: f32, g: f32, b: f32) -> f32 {
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

/// Maps a value in [0, 1] (clamped; NaN → 0) to the stored 16-bit scale.
pub fn quantize_unit(value: f32) -> u16 {
    if value.is_nan() {
        return 0;
    }
    (value.clamp(0.0, 1.0) * u16::MAX as f32).round() as u16
}
