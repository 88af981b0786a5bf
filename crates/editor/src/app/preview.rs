//! When the viewport draws at a lower resolution: while the view or the profile is changing
//! (orbit, pan, zoom, a stroke, a slider) and for a moment after, the frame is marched smaller
//! and scaled up; once everything holds still for [`HOLD`], the next frame refines to the
//! panel's full resolution. The scale starts from the frame meter's last full-frame measurement
//! (its time scaled by the pixel count, [`START_MARGIN`] dearer: the frames of a change cost more
//! than the still one measured) and then follows the frames actually drawn (dynamic
//! resolution), since on a software GPU a frame's cost does not follow the pixel count alone
//! (large maps cost more per pixel). It shrinks at once after a slower frame and grows slowly
//! after faster ones ([`DynamicScale`]): frame times scatter by a fifth or more on a shared
//! CPU, and a scale that jumps to each frame's estimate turns that scatter into frames over
//! [`TARGET_FRAME_MS`]'s budget.

use std::time::Duration;

use renderer::{Camera, Light, Params, Quality};

/// How long the view must be unchanged before the viewport draws at full resolution.
pub const HOLD: Duration = Duration::from_millis(250);

/// The frame time previews aim at, milliseconds: 30 frames per second with a margin.
pub const TARGET_FRAME_MS: f64 = 25.0;

/// The smallest preview scale (of each side).
pub const MIN_SCALE: f64 = 0.1;

/// The first preview frame is planned as this much dearer per pixel than the still frame the
/// frame meter measured: a stroke's frames read the map clamped near the stroke, where rays
/// take short steps (`revbump bench edit` at 1024²: 45.9 ms a full frame during the stroke,
/// 28.8 ms before it).
pub const START_MARGIN: f64 = 1.6;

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
    scale: Option<DynamicScale>,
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
            Some(scale) => scale.after_frame(last_frame_ms),
            None => DynamicScale::start(key.size, measured),
        };
        self.scale = Some(scale);
        (scaled(key.size, scale.scale), Some(remaining))
    }
}

/// The preview scale and what it is planned from: an estimate of the full-size frame's time,
/// which rises at once to a slower frame's and falls a fifth of the way toward a faster one's
/// a frame, so the frames after a fast one do not overrun the budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicScale {
    /// Each side's scale, [`MIN_SCALE`]..=1.
    pub scale: f64,
    /// The estimated time of a full-size frame, milliseconds; `None` until measured.
    full_frame_ms: Option<f64>,
}

impl DynamicScale {
    /// How far a faster frame moves the estimate toward its own, per frame.
    const FALL: f64 = 0.2;

    /// The most one frame raises the estimate: ×2.25, so a side shrinks by at most 1.5 a frame
    /// (the editor's frame time is egui's time between frames, where one idle gap or hitch is no
    /// measure of the next frame's cost).
    const MAX_RISE: f64 = 2.25;

    /// The first preview scale of a panel of `size` pixels: each side scaled so that the frame
    /// meter's measurement `(ms, at size)`, scaled by the pixel count and by [`START_MARGIN`],
    /// takes [`TARGET_FRAME_MS`]; half size without a measurement.
    pub fn start(size: [u32; 2], measured: Option<(f64, [u32; 2])>) -> Self {
        match measured {
            Some((ms, at)) if ms > 0.0 && ms.is_finite() => {
                let per_pixel = ms / (at[0] as f64 * at[1] as f64).max(1.0);
                Self::planned(START_MARGIN * per_pixel * size[0] as f64 * size[1] as f64)
            }
            _ => Self { scale: 0.5, full_frame_ms: None },
        }
    }

    /// The scale a frame is drawn at: 1 where [`scaled`] draws full size.
    pub fn drawn(&self) -> f64 {
        if self.scale > FULL_SIZE_ABOVE { 1.0 } else { self.scale }
    }

    fn planned(full_frame_ms: f64) -> Self {
        let scale = (TARGET_FRAME_MS / full_frame_ms).sqrt().clamp(MIN_SCALE, 1.0);
        Self { scale, full_frame_ms: Some(full_frame_ms) }
    }

    /// The scale after a frame of `frame_ms` drawn at the current scale (a frame that is not a
    /// positive finite time leaves it).
    pub fn after_frame(self, frame_ms: f64) -> Self {
        if !(frame_ms > 0.0 && frame_ms.is_finite()) {
            return self;
        }
        let drawn = self.drawn();
        let observed = frame_ms / (drawn * drawn);
        let estimate = match self.full_frame_ms {
            Some(estimate) if observed < estimate => estimate + Self::FALL * (observed - estimate),
            Some(estimate) => observed.min(Self::MAX_RISE * estimate),
            None => observed,
        };
        Self::planned(estimate)
    }
}

/// Scales above this draw the panel's full resolution: a preview so near full size saves too
/// little to be worth the blur.
pub const FULL_SIZE_ABOVE: f64 = 0.9;

/// The preview size at `scale`; `None` (full resolution) where the scale is nearly 1.
pub fn scaled(size: [u32; 2], scale: f64) -> Option<[u32; 2]> {
    (scale <= FULL_SIZE_ABOVE).then(|| size.map(|side| ((side as f64 * scale).round() as u32).max(1)))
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
        // 200 ms measured at full size: the first preview plans for START_MARGIN × that.
        let measured = Some((200.0, [600, 800]));
        let (size, repaint) = policy.size(key(1), 1.0, measured, 16.0);
        let size = size.expect("a change previews");
        let predicted = START_MARGIN * 200.0 * (size[0] * size[1]) as f64 / (600.0 * 800.0);
        assert!((predicted - TARGET_FRAME_MS).abs() < 1.0, "{size:?} → {predicted} ms");
        assert!(repaint.is_some());
        // Frames slower than the target shrink the preview, faster ones grow it.
        let slower = policy.size(key(1), 1.05, measured, 60.0).0.unwrap();
        assert!(slower[0] < size[0], "{slower:?} after a 60 ms frame, from {size:?}");
        let faster = policy.size(key(1), 1.1, measured, 5.0).0.unwrap();
        assert!(faster[0] > slower[0], "{faster:?} after a 5 ms frame");
        assert_eq!(policy.size(key(1), 1.1 + HOLD.as_secs_f64(), measured, 5.0).0, None, "held still: full");
    }

    /// A frame's cost at `scale`: `full_ms` at full size times the pixel fraction, scattered
    /// by ±`scatter` (a fixed pseudo-random sequence).
    struct Plant {
        full_ms: f64,
        scatter: f64,
        state: u64,
    }

    impl Plant {
        fn frame_ms(&mut self, scale: f64) -> f64 {
            self.state = self.state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let unit = (self.state >> 11) as f64 / (1u64 << 53) as f64;
            self.full_ms * scale * scale * (1.0 + self.scatter * (2.0 * unit - 1.0))
        }
    }

    /// Runs the controller from a frame meter's measurement of `measured_ms` over `frames` of
    /// `plant`, whose cost changes to `later_full_ms` halfway; the frame times of the second
    /// half, sorted, after its first 20 (settling).
    fn settled_times(measured_ms: f64, plant: &mut Plant, later_full_ms: f64) -> Vec<f64> {
        let mut scale = DynamicScale::start([600, 800], Some((measured_ms, [600, 800])));
        let mut times = Vec::new();
        for frame in 0..400 {
            if frame == 200 {
                plant.full_ms = later_full_ms;
            }
            let ms = plant.frame_ms(scale.drawn());
            if frame >= 220 {
                times.push(ms);
            }
            scale = scale.after_frame(ms);
        }
        times.sort_by(f64::total_cmp);
        times
    }

    #[test]
    fn scattered_frame_times_keep_the_preview_within_budget() {
        // A misleading measurement (a tenth or ten times the frames' real cost), then the cost
        // doubles or halves halfway; each frame scatters by ±25 %.
        for seed in 0..20 {
            for (measured, first, later) in [(9.0, 90.0, 180.0), (900.0, 90.0, 45.0)] {
                let mut plant = Plant { full_ms: first, scatter: 0.25, state: seed };
                let times = settled_times(measured, &mut plant, later);
                let p95 = times[times.len() * 95 / 100];
                let median = times[times.len() / 2];
                let case = format!("seed {seed}, measured {measured} ms, cost {first} → {later} ms");
                assert!(p95 <= 33.0, "{case}: p95 {p95:.1} ms");
                assert!(
                    median >= 0.7 * TARGET_FRAME_MS,
                    "{case}: median {median:.1} ms: the preview starves"
                );
            }
        }
    }

    #[test]
    fn one_idle_gap_shrinks_the_preview_by_at_most_a_step() {
        let scale = DynamicScale::start([600, 800], Some((100.0, [600, 800])));
        let after_gap = scale.after_frame(2000.0);
        assert!(after_gap.scale >= scale.scale / 1.5 - 1e-9, "{scale:?} → {after_gap:?}");
        for bad in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
            assert_eq!(scale.after_frame(bad), scale, "a frame of {bad} ms");
        }
        assert_eq!(DynamicScale::start([600, 800], Some((f64::INFINITY, [600, 800]))).scale, 0.5);
    }

    #[test]
    fn the_scale_stays_within_its_bounds() {
        let smallest = DynamicScale::start([600, 800], Some((1.0e6, [600, 800])));
        assert_eq!(smallest.scale, MIN_SCALE);
        assert_eq!(smallest.after_frame(1000.0).scale, MIN_SCALE);
        let full = DynamicScale::start([600, 800], Some((1.0, [600, 800])));
        assert_eq!(full.scale, 1.0);
        assert_eq!(full.after_frame(1.0).scale, 1.0);
        assert_eq!(scaled([600, 800], 0.95), None);
        assert_eq!(DynamicScale::start([600, 800], None).scale, 0.5);
    }
}
