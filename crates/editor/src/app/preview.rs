//! When the viewport draws at a lower resolution: while the view or the profile is changing
//! (orbit, pan, zoom, a stroke, a slider) and for a moment after, the frame is marched smaller
//! and scaled up; once everything holds still for [`HOLD`], the next frame refines to the
//! panel's full resolution. The scale starts from the frame meter's last full-frame measurement
//! (its time scaled by the pixel count) and then follows the frames actually drawn: each
//! preview frame's time moves it toward [`TARGET_FRAME_MS`] (dynamic resolution), since on a
//! software GPU a frame's cost does not follow the pixel count alone (large maps cost more per
//! pixel).

use std::time::Duration;

use renderer::{Camera, Light, Params, Quality};

/// How long the view must be unchanged before the viewport draws at full resolution.
pub const HOLD: Duration = Duration::from_millis(250);

/// The frame time previews aim at, milliseconds: 30 frames per second with a margin.
pub const TARGET_FRAME_MS: f64 = 25.0;

/// The smallest preview scale (of each side).
pub const MIN_SCALE: f64 = 0.1;

/// What the viewport shows: any change starts a preview.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewKey {
    /// Generation of the maps drawn (every bake and patch).
    pub generation: u64,
    /// The camera.
    pub camera: Camera,
    /// The variant.
    pub params: Params,
    /// The light.
    pub light: Light,
    /// The material.
    pub material: renderer::Material,
    /// Quality settings.
    pub quality: Quality,
    /// The panel's size, pixels.
    pub size: [u32; 2],
}

/// The preview decision, frame to frame.
#[derive(Debug, Default)]
pub struct PreviewPolicy {
    last: Option<ViewKey>,
    /// `ctx.input().time` of the last change, seconds.
    changed_at: f64,
    /// The current preview scale; `None` while the view holds still.
    scale: Option<f64>,
}

impl PreviewPolicy {
    /// The size to march this frame at, `None` for the panel's full resolution, and how long
    /// until the full-resolution frame is due (for a repaint). `now` is egui's input time
    /// (seconds); `measured` the frame meter's last measurement (milliseconds, at pixels), if
    /// any; `last_frame_ms` how long the previous frame took (egui's `unstable_dt`).
    pub fn size(
        &mut self,
        key: ViewKey,
        now: f64,
        measured: Option<(f64, [u32; 2])>,
        last_frame_ms: f64,
    ) -> (Option<[u32; 2]>, Option<Duration>) {
        if self.last.is_some_and(|last| last != key) {
            self.changed_at = now;
        }
        let first = self.last.is_none();
        self.last = Some(key);
        let held = now - self.changed_at;
        if first || held >= HOLD.as_secs_f64() {
            self.scale = None;
            return (None, None);
        }
        let remaining = Duration::from_secs_f64(HOLD.as_secs_f64() - held);
        let scale = match self.scale {
            Some(scale) => adapt(scale, last_frame_ms),
            None => initial_scale(key.size, measured),
        };
        self.scale = Some(scale);
        (scaled(key.size, scale), Some(remaining))
    }
}

/// The first preview scale of a panel of `size` pixels: each side scaled so that the frame
/// meter's measurement `(ms, at size)`, scaled by the pixel count, takes [`TARGET_FRAME_MS`];
/// half size without a measurement.
pub fn initial_scale(size: [u32; 2], measured: Option<(f64, [u32; 2])>) -> f64 {
    match measured {
        Some((ms, at)) if ms > 0.0 => {
            let per_pixel = ms / (at[0] as f64 * at[1] as f64).max(1.0);
            let full_ms = per_pixel * size[0] as f64 * size[1] as f64;
            (TARGET_FRAME_MS / full_ms).sqrt().clamp(MIN_SCALE, 1.0)
        }
        _ => 0.5,
    }
}

/// The next scale after a frame of `frame_ms` at `scale`: toward [`TARGET_FRAME_MS`], by at
/// most a factor 1.5 either way per frame.
pub fn adapt(scale: f64, frame_ms: f64) -> f64 {
    if frame_ms <= 0.0 {
        return scale;
    }
    let factor = (TARGET_FRAME_MS / frame_ms).sqrt().clamp(1.0 / 1.5, 1.5);
    (scale * factor).clamp(MIN_SCALE, 1.0)
}

/// The preview size at `scale`; `None` (full resolution) where the scale is nearly 1.
pub fn scaled(size: [u32; 2], scale: f64) -> Option<[u32; 2]> {
    (scale <= 0.9).then(|| size.map(|side| ((side as f64 * scale).round() as u32).max(1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(generation: u64) -> ViewKey {
        ViewKey {
            generation,
            camera: Camera::default(),
            params: Params::default(),
            light: Light::default(),
            material: Default::default(),
            quality: Quality::default(),
            size: [600, 800],
        }
    }

    #[test]
    fn changes_preview_and_stillness_refines() {
        let mut policy = PreviewPolicy::default();
        assert_eq!(policy.size(key(0), 0.0, None, 16.0).0, None, "the first frame is full");
        // 200 ms measured at full size: an eighth of the pixels is predicted at 25 ms.
        let measured = Some((200.0, [600, 800]));
        let (size, repaint) = policy.size(key(1), 1.0, measured, 16.0);
        let size = size.expect("a change previews");
        let predicted = 200.0 * (size[0] * size[1]) as f64 / (600.0 * 800.0);
        assert!((predicted - TARGET_FRAME_MS).abs() < 1.0, "{size:?} → {predicted} ms");
        assert!(repaint.is_some());
        // Frames slower than the target shrink the preview, faster ones grow it.
        let slower = policy.size(key(1), 1.05, measured, 60.0).0.unwrap();
        assert!(slower[0] < size[0], "{slower:?} after a 60 ms frame, from {size:?}");
        let faster = policy.size(key(1), 1.1, measured, 5.0).0.unwrap();
        assert!(faster[0] > slower[0], "{faster:?} after a 5 ms frame");
        assert_eq!(policy.size(key(1), 1.1 + HOLD.as_secs_f64(), measured, 5.0).0, None, "held still: full");
    }

    #[test]
    fn the_scale_stays_within_its_bounds() {
        assert_eq!(adapt(MIN_SCALE, 1000.0), MIN_SCALE);
        assert_eq!(adapt(1.0, 1.0), 1.0);
        assert_eq!(scaled([600, 800], 0.95), None);
        assert_eq!(initial_scale([600, 800], None), 0.5);
    }
}
