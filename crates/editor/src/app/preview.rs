//! When the viewport draws at a lower resolution: while the view or the profile is changing
//! (orbit, pan, zoom, a stroke, a slider) and for a moment after, the frame is marched at a size
//! whose predicted cost is [`PREVIEW_FRAME_MS`] and scaled up; once everything holds still for
//! [`HOLD`], the next frame refines to the panel's full resolution. The prediction scales the
//! frame meter's last measurement (milliseconds at a size) by the pixel count, as the march's
//! cost follows it.

use std::time::Duration;

use renderer::{Camera, Light, Params, Quality};

/// How long the view must be unchanged before the viewport draws at full resolution.
pub const HOLD: Duration = Duration::from_millis(250);

/// The frame time a preview frame aims at, milliseconds (30 frames per second with room for the
/// bake, the upload and egui).
pub const PREVIEW_FRAME_MS: f64 = 20.0;

/// The smallest preview scale (of each side).
pub const MIN_SCALE: f64 = 0.2;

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
}

impl PreviewPolicy {
    /// The size to march this frame at, `None` for the panel's full resolution. `now` is egui's
    /// input time (seconds); `measured` the last frame measurement (milliseconds, pixels), if
    /// any. Returns also how long until the full-resolution frame is due, for a repaint.
    pub fn size(
        &mut self,
        key: ViewKey,
        now: f64,
        measured: Option<(f64, [u32; 2])>,
    ) -> (Option<[u32; 2]>, Option<Duration>) {
        if self.last.is_some_and(|last| last != key) {
            self.changed_at = now;
        }
        let first = self.last.is_none();
        self.last = Some(key);
        let held = now - self.changed_at;
        if first || held >= HOLD.as_secs_f64() {
            return (None, None);
        }
        let remaining = Duration::from_secs_f64(HOLD.as_secs_f64() - held);
        (preview_size(key.size, measured), Some(remaining))
    }
}

/// The preview size of a panel of `size` pixels: each side scaled so that the predicted frame
/// time (the measurement `(ms, at size)` scaled by the pixel count) is [`PREVIEW_FRAME_MS`], at
/// least [`MIN_SCALE`]; half size without a measurement; `None` when the full frame is nearly
/// that fast already.
pub fn preview_size(size: [u32; 2], measured: Option<(f64, [u32; 2])>) -> Option<[u32; 2]> {
    let scale = match measured {
        Some((ms, at)) if ms > 0.0 => {
            let per_pixel = ms / (at[0] as f64 * at[1] as f64).max(1.0);
            let full_ms = per_pixel * size[0] as f64 * size[1] as f64;
            (PREVIEW_FRAME_MS / full_ms).sqrt().clamp(MIN_SCALE, 1.0)
        }
        _ => 0.5,
    };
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
            quality: Quality::default(),
            size: [600, 800],
        }
    }

    #[test]
    fn changes_preview_at_the_predicted_size_and_stillness_refines() {
        let mut policy = PreviewPolicy::default();
        assert_eq!(policy.size(key(0), 0.0, None).0, None, "the first frame is full");
        // 180 ms measured at full size: a quarter of the time needs a third of the pixels.
        let measured = Some((180.0, [600, 800]));
        let (size, repaint) = policy.size(key(1), 1.0, measured);
        let size = size.expect("a change previews");
        let predicted = 180.0 * (size[0] * size[1]) as f64 / (600.0 * 800.0);
        assert!((predicted - PREVIEW_FRAME_MS).abs() < 1.0, "{size:?} → {predicted} ms");
        assert!(repaint.is_some());
        assert!(policy.size(key(1), 1.1, measured).0.is_some(), "still within the hold");
        assert_eq!(policy.size(key(1), 1.0 + HOLD.as_secs_f64(), measured).0, None, "held still: full");
        // A cheap frame needs no preview.
        assert_eq!(policy.size(key(2), 5.0, Some((10.0, [600, 800]))).0, None);
    }
}
