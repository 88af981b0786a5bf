//! The depth map: partial derivatives of the height map, ∂H/∂u and ∂H/∂v (CONTRACT §1), with u
//! wrapping around the axis.

use rayon::prelude::*;

use crate::height_map::HeightMap;

/// Float depth map: per texel `[∂H/∂u, ∂H/∂v]`, in height units per unit of u (one full turn)
/// and per unit of v (the profile's full height). Same size and rows as the height map.
#[derive(Clone, Debug)]
pub struct DepthMap {
    /// Width in texels (around the axis).
    pub width: u32,
    /// Height in texels (down the profile).
    pub height: u32,
    /// Row-major texels, rows from the top.
    pub texels: Vec<[f32; 2]>,
}

/// The depth map packed in 8 bits: R, G = ∂H/∂u, ∂H/∂v as `128 + 127 × value / derivative_scale`
/// (rounded, clamped); B = H itself; A = 255.
#[derive(Clone, Debug)]
pub struct DepthMapRgba8 {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major RGBA texels, rows from the top.
    pub texels: Vec<[u8; 4]>,
    /// The derivative magnitude that R or G = 255 stands for.
    pub derivative_scale: f32,
}

impl DepthMapRgba8 {
    /// Decodes a red or green value to a derivative.
    pub fn derivative_of(&self, value: u8) -> f32 {
        (value as f32 - 128.0) / 127.0 * self.derivative_scale
    }
}

/// Bakes the depth map by central differences: periodic in u, one-sided at the top and bottom
/// rows in v.
pub fn bake_depth_map(height_map: &HeightMap) -> DepthMap {
    let (width, height) = (height_map.width() as usize, height_map.height() as usize);
    let h = |i: usize, j: usize| height_map.value_at(i as u32, j as u32);
    let mut texels = vec![[0.0f32; 2]; width * height];
    texels.par_chunks_mut(width).enumerate().for_each(|(j, row)| {
        for (i, texel) in row.iter_mut().enumerate() {
            let du = (h((i + 1) % width, j) - h((i + width - 1) % width, j)) * width as f32 / 2.0;
            let dv = if height == 1 {
                0.0
            } else if j == 0 {
                (h(i, 1) - h(i, 0)) * height as f32
            } else if j == height - 1 {
                (h(i, j) - h(i, j - 1)) * height as f32
            } else {
                (h(i, j + 1) - h(i, j - 1)) * height as f32 / 2.0
            };
            *texel = [du, dv];
        }
    });
    DepthMap { width: width as u32, height: height as u32, texels }
}

impl DepthMap {
    /// Packs into 8 bits with the map's own largest derivative as the scale; `height_map` is
    /// the map this was baked from (its H goes into B).
    ///
    /// # Panics
    /// If `height_map`'s size differs from the depth map's.
    pub fn to_rgba8(&self, height_map: &HeightMap) -> DepthMapRgba8 {
        assert_eq!((height_map.width(), height_map.height()), (self.width, self.height), "height map size");
        let largest = self.texels.iter().flatten().fold(0.0f32, |m, v| m.max(v.abs()));
        let scale = if largest > 0.0 { largest } else { 1.0 };
        // The saturating cast rounds (after + ½) and clamps to 0…255.
        let encode = |v: f32| (128.5 + 127.0 * v / scale) as u8;
        let texels = self
            .texels
            .iter()
            .zip(height_map.values())
            .map(|(&[du, dv], &h)| [encode(du), encode(dv), ((h as u32 * 255 + 32_767) / 65_535) as u8, 255])
            .collect();
        DepthMapRgba8 { width: self.width, height: self.height, texels, derivative_scale: scale }
    }
}
