//! The canvas rulers: the project's real size as heights up the left edge (from the solid's
//! lowest point) and radii along the bottom edge (from the axis).

use egui::{Color32, Rect, Stroke, pos2};

use super::canvas_panel::View;

/// The real size on the canvas: metres per texel, and the texel row (from the top) of the
/// solid's lowest point, where heights count from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ruler {
    /// Metres per texel.
    pub metres_per_texel: f32,
    /// Texel row of height 0 (the solid's bottom, y_bot − e).
    pub zero_row: f32,
}

/// The tick spacing, metres: 1, 2 or 5 × 10ⁿ, the smallest at least `min_points` apart.
fn tick_step(metres_per_point: f32, min_points: f32) -> f32 {
    let least = metres_per_point * min_points;
    let decade = 10f32.powf(least.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * decade).find(|&step| step >= least).unwrap_or(10.0 * decade)
}

/// A length for a tick label: mm below a centimetre step, cm below a metre, m above.
fn length_label(metres: f32, step: f32) -> String {
    if step < 0.01 {
        format!("{:.0} mm", metres * 1000.0)
    } else if step < 1.0 {
        format!("{:.0} cm", metres * 100.0)
    } else {
        format!("{metres:.0} m")
    }
}

/// The multiples of `step` from `low` to `high`, at most 400 of them.
fn ticks(low: f32, high: f32, step: f32) -> impl Iterator<Item = f32> {
    let first = (low / step).ceil() as i64;
    (first..first + 400).map(move |k| k as f32 * step).take_while(move |&value| value <= high)
}

/// Heights up the left edge from the solid's bottom, radii along the bottom edge from the axis.
pub(super) fn draw_rulers(painter: &egui::Painter, panel: Rect, view: View, ruler: Ruler) {
    const WIDTH: f32 = 18.0;
    let metres_per_point = ruler.metres_per_texel / view.zoom;
    if !(metres_per_point.is_finite() && metres_per_point > 0.0) {
        return;
    }
    let step = tick_step(metres_per_point, 48.0);
    let band = Color32::from_black_alpha(150);
    let ink = Color32::from_gray(220);
    let font = egui::FontId::proportional(10.0);
    painter.rect_filled(
        Rect::from_min_max(panel.left_top(), pos2(panel.left() + WIDTH, panel.bottom())),
        0.0,
        band,
    );
    painter.rect_filled(
        Rect::from_min_max(pos2(panel.left(), panel.bottom() - WIDTH), panel.right_bottom()),
        0.0,
        band,
    );
    // Heights: row = zero_row − h / metres_per_texel.
    let height_at = |y: f32| (ruler.zero_row - view.to_texel(pos2(0.0, y))[1]) * ruler.metres_per_texel;
    let (low, high) = (height_at(panel.bottom()), height_at(panel.top()));
    for h in ticks(low, high, step) {
        let y = view.to_screen([0.0, ruler.zero_row - h / ruler.metres_per_texel]).y;
        painter.line_segment(
            [pos2(panel.left() + WIDTH - 6.0, y), pos2(panel.left() + WIDTH, y)],
            Stroke::new(1.0, ink),
        );
        painter.text(
            pos2(panel.left() + 2.0, y - 1.0),
            egui::Align2::LEFT_BOTTOM,
            length_label(h, step),
            font.clone(),
            ink,
        );
    }
    // Radii: column = r / metres_per_texel from the axis.
    let radius_at = |x: f32| view.to_texel(pos2(x, 0.0))[0] * ruler.metres_per_texel;
    let (left, right) = (radius_at(panel.left() + WIDTH), radius_at(panel.right()));
    for r in ticks(left.max(0.0), right, step) {
        let x = view.to_screen([r / ruler.metres_per_texel, 0.0]).x;
        painter.line_segment(
            [pos2(x, panel.bottom() - WIDTH), pos2(x, panel.bottom() - WIDTH + 6.0)],
            Stroke::new(1.0, ink),
        );
        painter.text(
            pos2(x + 2.0, panel.bottom() - 2.0),
            egui::Align2::LEFT_BOTTOM,
            length_label(r, step),
            font.clone(),
            ink,
        );
    }
}

#[cfg(test)]
mod ruler_tests {
    use super::*;

    #[test]
    fn ticks_are_one_two_or_five_times_a_power_of_ten_and_far_enough_apart() {
        for metres_per_point in [1e-6f32, 3.7e-5, 1e-4, 0.0021, 0.5, 12.0] {
            let step = tick_step(metres_per_point, 48.0);
            assert!(step >= metres_per_point * 48.0, "{metres_per_point}: step {step} too close");
            assert!(step < metres_per_point * 48.0 * 2.5 + 1e-12, "{metres_per_point}: step {step} too far");
            let mantissa = step / 10f32.powf(step.log10().floor());
            assert!([1.0, 2.0, 5.0, 10.0].iter().any(|m| (mantissa - m).abs() < 1e-3), "{step}");
        }
        assert_eq!(length_label(0.3, 0.05), "30 cm");
        assert_eq!(length_label(0.004, 0.002), "4 mm");
        assert_eq!(length_label(2.0, 1.0), "2 m");
    }
}
