//! Resampling a profile to another size (the editor's map-size setting), keeping its edges where
//! they are and keeping them one texel wide.
//!
//! Shrinking averages the coverage over each new pixel's footprint (exact area coverage of the
//! old pixels). Growing interpolates bilinearly and then steepens the ramp by the scale factor
//! about ½, so the ½-coverage contour stays where bilinear interpolation puts it while the edge
//! stays about one new texel wide, as the bake's sub-texel edge model expects.

use crate::profile::{COVERAGE_ONE, Profile, ProfileError, quantize_unit};

/// `profile` resampled to `width × height` texels.
pub fn resample(profile: &Profile, width: u32, height: u32) -> Result<Profile, ProfileError> {
    let mut out = Profile::new(width, height)?;
    let (src_w, src_h) = (profile.width() as usize, profile.height() as usize);
    let scale = [src_w as f32 / width as f32, src_h as f32 / height as f32];
    let at = |x: usize, y: usize| profile.coverage()[y * src_w + x] as f32 / COVERAGE_ONE as f32;
    let shrinking = scale[0] >= 1.0 && scale[1] >= 1.0;
    let steepen = 1.0 / scale[0].min(scale[1]);
    for row in 0..height as usize {
        for column in 0..width as usize {
            let value = if shrinking {
                area_average(&at, [column, row], scale, [src_w, src_h])
            } else {
                let x = ((column as f32 + 0.5) * scale[0] - 0.5).clamp(0.0, (src_w - 1) as f32);
                let y = ((row as f32 + 0.5) * scale[1] - 0.5).clamp(0.0, (src_h - 1) as f32);
                let (x0, y0) = (x as usize, y as usize);
                let (x1, y1) = ((x0 + 1).min(src_w - 1), (y0 + 1).min(src_h - 1));
                let (fx, fy) = (x - x0 as f32, y - y0 as f32);
                let top = at(x0, y0) * (1.0 - fx) + at(x1, y0) * fx;
                let bottom = at(x0, y1) * (1.0 - fx) + at(x1, y1) * fx;
                let bilinear = top * (1.0 - fy) + bottom * fy;
                ((bilinear - 0.5) * steepen + 0.5).clamp(0.0, 1.0)
            };
            out.coverage_mut()[row * width as usize + column] = quantize_unit(value);
        }
    }
    Ok(out)
}

/// Mean coverage of the old pixels under new pixel `pixel`, weighted by overlap area.
fn area_average(
    at: &impl Fn(usize, usize) -> f32,
    pixel: [usize; 2],
    scale: [f32; 2],
    size: [usize; 2],
) -> f32 {
    let span = |axis: usize| {
        let lo = pixel[axis] as f32 * scale[axis];
        let hi = ((pixel[axis] + 1) as f32 * scale[axis]).min(size[axis] as f32);
        (lo, hi)
    };
    let ((x_lo, x_hi), (y_lo, y_hi)) = (span(0), span(1));
    let overlap = |lo: f32, hi: f32, cell: usize| (hi.min(cell as f32 + 1.0) - lo.max(cell as f32)).max(0.0);
    let (mut sum, mut area) = (0.0, 0.0);
    for y in y_lo as usize..(y_hi.ceil() as usize).min(size[1]) {
        let wy = overlap(y_lo, y_hi, y);
        for x in x_lo as usize..(x_hi.ceil() as usize).min(size[0]) {
            let w = wy * overlap(x_lo, x_hi, x);
            sum += w * at(x, y);
            area += w;
        }
    }
    if area > 0.0 { sum / area } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(side: u32) -> Profile {
        let c = side as f32 * 0.5;
        let r = side as f32 * 0.3;
        Profile::from_fn(side, side, |i, j| {
            let d = (i as f32 + 0.5 - c).hypot(j as f32 + 0.5 - c);
            (r - d + 0.5).clamp(0.0, 1.0)
        })
        .unwrap()
    }

    fn area(profile: &Profile) -> f64 {
        let texel_area = (profile.texel_size() as f64).powi(2);
        profile.coverage().iter().map(|&c| c as f64 / COVERAGE_ONE as f64).sum::<f64>() * texel_area
    }

    #[test]
    fn shrinking_and_growing_keep_the_area_and_the_edge_width() {
        let original = disc(256);
        for side in [64, 128, 512, 1024] {
            let resampled = resample(&original, side, side).unwrap();
            let relative = (area(&resampled) - area(&original)).abs() / area(&original);
            assert!(relative < 0.01, "{side}: area off by {relative}");
            // Along the middle row the edge ramps over at most about two texels.
            let row = side as usize / 2;
            let partial = (0..side as usize)
                .filter(|&x| {
                    let c = resampled.coverage()[row * side as usize + x];
                    c > COVERAGE_ONE / 50 && c < COVERAGE_ONE - COVERAGE_ONE / 50
                })
                .count();
            assert!(partial <= 6, "{side}: {partial} partial texels across two edges");
        }
    }

    #[test]
    fn the_same_size_is_the_identity_and_bad_sizes_are_refused() {
        let original = disc(64);
        assert_eq!(resample(&original, 64, 64).unwrap().coverage(), original.coverage());
        assert!(resample(&original, 0, 64).is_err());
    }
}
