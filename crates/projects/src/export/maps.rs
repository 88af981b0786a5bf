//! The baked maps as image files: the paper's RGBA8 PNG, 16-bit PNG, and 32-bit float OpenEXR.
//!
//! Layout (all three): row 0 is the top of the map (y = `y_max`), column 0 touches the axis
//! (r = 0); texel (i, j) has its centre at r = (i + ½) / texels_per_unit and
//! y = y_max − (j + ½) / texels_per_unit.
//!
//! - Shape map, channels (∂d/∂r, ∂d/∂y, d, shape) with d in object units (negative inside):
//!   EXR holds them as they are; the PNGs hold R, G = (g + 1) / 2, B = (d − offset) / scale,
//!   A = shape, each as an unsigned normalized integer (8 or 16 bits) — the paper's layout, with
//!   `offset` and `scale` the map's distance range, recorded in the manifest.
//! - Depth map, channels (∂H/∂u, ∂H/∂v) per unit of u (one turn) and v (the profile's height):
//!   see [`depth_files`].

use image::{ImageBuffer, Rgba};
use profile_painter::HeightMap;
use profile_painter::bake::{DepthMap, ShapeMap};

use super::ExportError;

/// Distance range of a float shape map as stored in the PNG layouts: d = offset + scale × B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceRange {
    /// d at B = 0, object units.
    pub offset: f32,
    /// d(B = 1) − d(B = 0), object units.
    pub scale: f32,
}

impl DistanceRange {
    /// The smallest range holding every distance of `map`.
    pub fn of(map: &ShapeMap) -> Self {
        let (lo, hi) = map
            .texels
            .iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), t| (lo.min(t[2]), hi.max(t[2])));
        let scale = if hi > lo { hi - lo } else { 1.0 };
        Self { offset: lo, scale }
    }
}

fn unit_to<const MAX: u32>(value: f32) -> f32 {
    (value.clamp(0.0, 1.0) * MAX as f32).round()
}

/// Encodes row-major RGBA texels of any channel type in `format`.
fn encode<T>(
    width: u32,
    height: u32,
    texels: Vec<T>,
    format: image::ImageFormat,
) -> Result<Vec<u8>, ExportError>
where
    T: image::Primitive,
    Rgba<T>: image::Pixel<Subpixel = T> + image::PixelWithColorType,
    [T]: image::EncodableLayout,
{
    let image: ImageBuffer<Rgba<T>, Vec<T>> = ImageBuffer::from_raw(width, height, texels)
        .ok_or_else(|| ExportError::Encode("image size".into()))?;
    let mut bytes = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut bytes), format)
        .map_err(|e| ExportError::Encode(e.to_string()))?;
    Ok(bytes)
}

fn encode_png8(width: u32, height: u32, texels: Vec<u8>) -> Result<Vec<u8>, ExportError> {
    encode(width, height, texels, image::ImageFormat::Png)
}

fn encode_png16(width: u32, height: u32, texels: Vec<u16>) -> Result<Vec<u8>, ExportError> {
    encode(width, height, texels, image::ImageFormat::Png)
}

fn encode_exr(width: u32, height: u32, texels: Vec<f32>) -> Result<Vec<u8>, ExportError> {
    encode(width, height, texels, image::ImageFormat::OpenExr)
}

/// The shape map as (RGBA8 PNG, RGBA16 PNG, float EXR) bytes, all with `range`.
pub fn shape_files(map: &ShapeMap, range: DistanceRange) -> Result<[Vec<u8>; 3], ExportError> {
    let (w, h) = (map.domain.width, map.domain.height);
    let unit =
        |t: &[f32; 4]| [(t[0] + 1.0) * 0.5, (t[1] + 1.0) * 0.5, (t[2] - range.offset) / range.scale, t[3]];
    let png8 = map.texels.iter().flat_map(|t| unit(t).map(|v| unit_to::<255>(v) as u8)).collect();
    let png16 = map.texels.iter().flat_map(|t| unit(t).map(|v| unit_to::<65535>(v) as u16)).collect();
    let exr = map.texels.iter().flat_map(|t| *t).collect();
    Ok([encode_png8(w, h, png8)?, encode_png16(w, h, png16)?, encode_exr(w, h, exr)?])
}

/// The depth map as (RGBA8 PNG, RGBA16 PNG, float EXR) bytes, and the derivative that R or G
/// at full scale stands for. The 8-bit file is the renderer's own RGBA8 layout (R, G =
/// 128 + 127 × derivative / scale, B = H, A = 255); the 16-bit one the same at 16 bits
/// (32768 + 32767 × derivative / scale); the EXR holds (∂H/∂u, ∂H/∂v, H, 1).
pub fn depth_files(depth: &DepthMap, height_map: &HeightMap) -> Result<([Vec<u8>; 3], f32), ExportError> {
    let (w, h) = (depth.width, depth.height);
    let packed = depth.to_rgba8(height_map);
    let scale = packed.derivative_scale;
    let png8 = packed.texels.iter().flatten().copied().collect();
    let signed16 = |v: f32| (32768.0 + 32767.0 * (v / scale).clamp(-1.0, 1.0)).round() as u16;
    let png16 = depth
        .texels
        .iter()
        .zip(height_map.values())
        .flat_map(|(t, &height)| [signed16(t[0]), signed16(t[1]), height, u16::MAX])
        .collect();
    let exr = depth
        .texels
        .iter()
        .zip(height_map.values())
        .flat_map(|(t, &height)| [t[0], t[1], height as f32 / u16::MAX as f32, 1.0])
        .collect();
    Ok(([encode_png8(w, h, png8)?, encode_png16(w, h, png16)?, encode_exr(w, h, exr)?], scale))
}

/// Bakes the depth map of `height_map` (for callers without the renderer's maps at hand).
pub fn bake_depth(height_map: &HeightMap) -> DepthMap {
    profile_painter::bake::bake_depth_map(height_map)
}
