//! The reference image: a picture shown under the profile canvas to trace a photo or a drawing.
//! It is saved with the project (`reference.png`) but takes no part in the solid.

use std::sync::Arc;

use crate::ProjectError;

/// Largest reference image side, pixels.
pub const MAX_REFERENCE_SIDE: u32 = 8192;

/// A picture placed under the profile canvas.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceImage {
    /// The picture, 8-bit sRGB with straight alpha.
    pub image: Arc<image::RgbaImage>,
    /// Its top-left corner in width units (x = column / W from the axis, y = row / W down from
    /// the profile's top edge), as paths are placed.
    pub origin: [f32; 2],
    /// Its width in width units; its height follows its aspect ratio.
    pub width: f32,
    /// How opaque it is over the canvas background, 0 to 1.
    pub opacity: f32,
}

impl ReferenceImage {
    /// The picture decoded from PNG or JPEG bytes, placed to fill the profile's width (a profile
    /// W wide is one width unit) at half opacity.
    pub fn from_image_bytes(bytes: &[u8]) -> Result<Self, ProjectError> {
        let bad = |reason: String| ProjectError::BadLayer { layer: "reference image", reason };
        let (w, h) = profile_painter::image_io::dimensions(bytes).map_err(|e| bad(e.to_string()))?;
        if w > MAX_REFERENCE_SIDE || h > MAX_REFERENCE_SIDE || w == 0 || h == 0 {
            return Err(bad(format!(
                "it is {w} × {h} pixels; the largest side allowed is {MAX_REFERENCE_SIDE}"
            )));
        }
        let decoded = profile_painter::image_io::decode_limited(bytes).map_err(|e| bad(e.to_string()))?;
        Ok(Self { image: Arc::new(decoded.to_rgba8()), origin: [0.0, 0.0], width: 1.0, opacity: 0.5 })
    }

    /// Its height in width units.
    pub fn height(&self) -> f32 {
        self.width * self.image.height() as f32 / self.image.width().max(1) as f32
    }

    /// The picture as PNG bytes (what the project file stores).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, ProjectError> {
        let mut bytes = Vec::new();
        image::DynamicImage::ImageRgba8((*self.image).clone())
            .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
            .map_err(|e| ProjectError::Encode { layer: "reference image", reason: e.to_string() })?;
        Ok(bytes)
    }

    /// Checks the placement and the picture's size.
    pub fn validate(&self) -> Result<(), ProjectError> {
        let bad = |reason: String| ProjectError::BadLayer { layer: "reference image", reason };
        let (w, h) = self.image.dimensions();
        if w == 0 || h == 0 || w > MAX_REFERENCE_SIDE || h > MAX_REFERENCE_SIDE {
            return Err(bad(format!(
                "it is {w} × {h} pixels; the largest side allowed is {MAX_REFERENCE_SIDE}"
            )));
        }
        if !self.origin.iter().all(|v| v.is_finite() && v.abs() <= 1e4) {
            return Err(bad("its position is not a number within ±10000 widths".into()));
        }
        if !(self.width.is_finite() && self.width > 1e-4 && self.width <= 1e4) {
            return Err(bad(format!("its width {} is not between 0.0001 and 10000 widths", self.width)));
        }
        if !(0.0..=1.0).contains(&self.opacity) {
            return Err(bad(format!("its opacity {} is not between 0 and 1", self.opacity)));
        }
        Ok(())
    }
}
