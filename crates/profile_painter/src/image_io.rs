//! PNG decoding with size limits checked before allocation, and 16-bit grey encoding.

use std::io::Cursor;

use image::{DynamicImage, ImageBuffer, ImageReader, Limits, Pixel, Primitive};

use crate::profile::MAX_SIDE;

/// Why an image file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The bytes are not a decodable image of a supported format (PNG).
    #[error("the file is not a readable PNG image ({0})")]
    Decode(image::ImageError),
    /// The header announces an image larger than revbump accepts.
    #[error("the image is {width} × {height} pixels; the largest supported side is {MAX_SIDE}")]
    TooLarge {
        /// Width from the header.
        width: u32,
        /// Height from the header.
        height: u32,
    },
    /// The file is too short to hold the pixels its header announces (damaged or hostile).
    #[error(
        "the file is {bytes} bytes, too short to hold the {width} × {height} pixels its header announces (a damaged file)"
    )]
    TooShort {
        /// The file's length.
        bytes: usize,
        /// Width from the header.
        width: u32,
        /// Height from the header.
        height: u32,
    },
    /// The image could not be encoded.
    #[error("the image could not be encoded ({0})")]
    Encode(image::ImageError),
    /// The pixel layout is one revbump does not read (e.g. an unknown future variant).
    #[error("the image's pixel layout is not supported")]
    UnsupportedLayout,
}

/// The width and height an image file's header announces, read without decoding pixels.
pub fn dimensions(bytes: &[u8]) -> Result<(u32, u32), ImageError> {
    ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| ImageError::Decode(e.into()))?
        .into_dimensions()
        .map_err(ImageError::Decode)
}

/// Deflate's largest compression ratio (258-byte matches in 2-bit codes, rounded up): a PNG's
/// compressed image data is never shorter than its raw rows divided by this.
const MAX_DEFLATE_RATIO: u64 = 1032;

/// The raw (filtered, uncompressed) bytes of a PNG's rows, from its IHDR bit depth and colour
/// type; `None` for files that are not PNG or whose header is not one.
fn png_raw_bytes(bytes: &[u8], width: u32, height: u32) -> Option<u64> {
    const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    if bytes.len() < 29 || bytes[..8] != SIGNATURE || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let (bit_depth, colour_type) = (bytes[24] as u64, bytes[25]);
    let channels = match colour_type {
        0 | 3 => 1,
        4 => 2,
        2 => 3,
        6 => 4,
        _ => return None,
    };
    let row_bits = width as u64 * channels * bit_depth;
    Some((row_bits.div_ceil(8) + 1) * height as u64)
}

/// Decodes an image, refusing headers over [`MAX_SIDE`] per side, and PNG files too short for the
/// pixels they announce, before any pixel is allocated.
pub fn decode_limited(bytes: &[u8]) -> Result<DynamicImage, ImageError> {
    let reader = || {
        ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| ImageError::Decode(e.into()))
    };
    let (width, height) = reader()?.into_dimensions().map_err(ImageError::Decode)?;
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(ImageError::TooLarge { width, height });
    }
    if let Some(raw) = png_raw_bytes(bytes, width, height)
        && (bytes.len() as u64).saturating_mul(MAX_DEFLATE_RATIO) < raw
    {
        return Err(ImageError::TooShort { bytes: bytes.len(), width, height });
    }
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_SIDE);
    limits.max_image_height = Some(MAX_SIDE);
    // RGBA16 at the largest side is 2 GiB; nothing larger is ever needed.
    limits.max_alloc = Some(MAX_SIDE as u64 * MAX_SIDE as u64 * 8);
    let mut reader = reader()?;
    reader.limits(limits);
    reader.decode().map_err(ImageError::Decode)
}

/// Encodes 16-bit grey texels (row-major from the top) as PNG bytes.
pub fn encode_grey16(width: u32, height: u32, luma: &[u16]) -> Result<Vec<u8>, ImageError> {
    let buffer: ImageBuffer<image::Luma<u16>, &[u16]> =
        ImageBuffer::from_raw(width, height, luma).ok_or(ImageError::UnsupportedLayout)?;
    let mut bytes = Vec::new();
    buffer.write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png).map_err(ImageError::Encode)?;
    Ok(bytes)
}

/// Maps every pixel of any layout to a value, given RGBA normalized to [0, 1] at full precision.
pub fn map_rgba_unit<T>(
    image: &DynamicImage,
    mut f: impl FnMut(f32, f32, f32, f32) -> T,
) -> Result<Vec<T>, ImageError> {
    fn each<P, T>(
        buffer: &ImageBuffer<P, Vec<P::Subpixel>>,
        f: &mut impl FnMut(f32, f32, f32, f32) -> T,
    ) -> Vec<T>
    where
        P: Pixel,
        P::Subpixel: Into<f32>,
    {
        let max: f32 = <P::Subpixel as Primitive>::DEFAULT_MAX_VALUE.into();
        buffer
            .pixels()
            .map(|p| {
                let [r, g, b, a] = p.to_rgba().0.map(|v| v.into() / max);
                f(r, g, b, a)
            })
            .collect()
    }
    Ok(match image {
        DynamicImage::ImageLuma8(b) => each(b, &mut f),
        DynamicImage::ImageLumaA8(b) => each(b, &mut f),
        DynamicImage::ImageRgb8(b) => each(b, &mut f),
        DynamicImage::ImageRgba8(b) => each(b, &mut f),
        DynamicImage::ImageLuma16(b) => each(b, &mut f),
        DynamicImage::ImageLumaA16(b) => each(b, &mut f),
        DynamicImage::ImageRgb16(b) => each(b, &mut f),
        DynamicImage::ImageRgba16(b) => each(b, &mut f),
        DynamicImage::ImageRgb32F(b) => each(b, &mut f),
        DynamicImage::ImageRgba32F(b) => each(b, &mut f),
        _ => return Err(ImageError::UnsupportedLayout),
    })
}
