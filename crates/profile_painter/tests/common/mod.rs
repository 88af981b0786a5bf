//! Analytic test shapes rasterized with (near-exact) anti-aliasing, shared by the bake tests.

#![allow(dead_code, missing_docs)]

use profile_painter::Profile;

/// Supersampling factor per axis for edge pixels.
const SUPERSAMPLE: u32 = 32;

/// Rasterizes a shape given by its signed distance (texels, negative inside, texel coordinates
/// with y down) with area coverage: pixels far from the edge are 0 or 1, edge pixels are
/// supersampled 32 × 32.
pub fn rasterize(width: u32, height: u32, sd: impl Fn(f32, f32) -> f32) -> Profile {
    Profile::from_fn(width, height, |i, j| {
        let (cx, cy) = (i as f32 + 0.5, j as f32 + 0.5);
        let d = sd(cx, cy);
        if d > 0.75 {
            return 0.0;
        }
        if d < -0.75 {
            return 1.0;
        }
        let mut inside = 0u32;
        for sy in 0..SUPERSAMPLE {
            for sx in 0..SUPERSAMPLE {
                let x = i as f32 + (sx as f32 + 0.5) / SUPERSAMPLE as f32;
                let y = j as f32 + (sy as f32 + 0.5) / SUPERSAMPLE as f32;
                if sd(x, y) < 0.0 {
                    inside += 1;
                }
            }
        }
        inside as f32 / (SUPERSAMPLE * SUPERSAMPLE) as f32
    })
    .unwrap()
}

/// Signed distance to a disc.
pub fn disc(cx: f32, cy: f32, radius: f32) -> impl Fn(f32, f32) -> f32 + Copy {
    move |x, y| (x - cx).hypot(y - cy) - radius
}

/// Signed distance to the half-plane behind a line through (px, py) with outward normal at
/// `angle` radians.
pub fn half_plane(px: f32, py: f32, angle: f32) -> impl Fn(f32, f32) -> f32 + Copy {
    let (ny, nx) = angle.sin_cos();
    move |x, y| (x - px) * nx + (y - py) * ny
}

/// Median and maximum of a list of errors.
pub fn median_max(mut errors: Vec<f32>) -> (f32, f32) {
    assert!(!errors.is_empty(), "no samples");
    errors.sort_by(f32::total_cmp);
    (errors[errors.len() / 2], *errors.last().unwrap())
}
