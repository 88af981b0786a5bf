//! Overlays of the baked shape map over the profile canvas, made on the bake thread: the
//! signed distance (banded, so its level sets show) and the unit gradient (hue = direction).

use renderer::RenderMaps;

use super::canvas_panel::Overlay;

/// Bands of the distance overlay per profile width (at least 4 texels apart).
pub const BANDS_PER_WIDTH: f32 = 32.0;

/// The overlay image of the profile's area (profile width × height pixels; the map's padding
/// is left out), or `None` for [`Overlay::None`].
pub fn overlay_image(
    maps: &RenderMaps,
    overlay: Overlay,
    width: u32,
    height: u32,
) -> Option<egui::ColorImage> {
    if overlay == Overlay::None {
        return None;
    }
    let pad = maps.pad_texels as i32;
    let texels_per_unit = maps.shape_domain.texels_per_unit;
    let band_texels = (width as f32 / BANDS_PER_WIDTH).max(4.0);
    let mut pixels = Vec::with_capacity(width as usize * height as usize);
    for row in 0..height as i32 {
        for column in 0..width as i32 {
            let texel = maps.shape_texel(column, row + pad);
            pixels.push(match overlay {
                Overlay::Distance => distance_colour(texel.z * texels_per_unit, band_texels),
                _ => gradient_colour(texel.x, texel.y),
            });
        }
    }
    Some(egui::ColorImage::new([width as usize, height as usize], pixels))
}

/// Blue inside, orange outside, darker every `band_texels`, a white line on the edge.
fn distance_colour(distance_texels: f32, band_texels: f32) -> egui::Color32 {
    if distance_texels.abs() < 0.5 {
        return egui::Color32::WHITE;
    }
    let band = (distance_texels.abs() / band_texels).fract();
    let shade = 0.55 + 0.45 * band;
    let (r, g, b) = if distance_texels < 0.0 { (60.0, 120.0, 255.0) } else { (255.0, 150.0, 40.0) };
    egui::Color32::from_rgb((r * shade) as u8, (g * shade) as u8, (b * shade) as u8)
}

/// Hue from the gradient's direction (∂d/∂r, ∂d/∂y); grey where it is not a unit vector.
fn gradient_colour(gr: f32, gy: f32) -> egui::Color32 {
    let length = gr.hypot(gy);
    if length < 0.5 {
        return egui::Color32::from_gray(128);
    }
    let hue = (gy.atan2(gr) / std::f32::consts::TAU).rem_euclid(1.0);
    egui::Color32::from(egui::ecolor::Hsva::new(hue, 0.8, 1.0, 1.0))
}
