//! The status bar's frame cost, measured rather than guessed: once the view has held still for a
//! moment, a background thread renders the same frame offscreen on the default adapter (the one
//! the window uses) at the viewport's size, times it (median of 3 frames after a warm-up) and
//! counts the ray-march steps per pixel from the steps AOV. It has a device of its own: the
//! offscreen targets with AOVs need more colour-attachment bytes per sample than the window's
//! default device limits allow.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use renderer::gpu::{GpuContext, OffscreenRenderer};
use renderer::{FrameSettings, FrameUniforms, RenderMaps, ShapeBox};

/// How long the view must stay unchanged before it is measured.
pub const SETTLE: Duration = Duration::from_millis(400);

/// What was measured of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameCost {
    /// GPU frame time of the ray march at the viewport's size, milliseconds (median of 3).
    pub frame_ms: f64,
    /// Mean ray-march steps (march iterations + refinement) per pixel the proxy covers.
    pub steps_per_pixel: f64,
    /// The measured image size, pixels.
    pub size: [u32; 2],
}

struct Job {
    maps: Arc<RenderMaps>,
    shape_box: ShapeBox,
    settings: FrameSettings,
}

/// The measuring thread, and which frame it last measured.
pub struct FrameMeter {
    jobs: Sender<Job>,
    results: Receiver<Result<FrameCost, String>>,
    /// The frame seen last, and since when it has not changed.
    watching: Option<(FrameUniforms, u64, Instant)>,
    measured: Option<(FrameUniforms, u64)>,
    /// The newest measurement.
    pub latest: Option<Result<FrameCost, String>>,
}

impl FrameMeter {
    /// Starts the thread (it opens its device when first asked to measure).
    pub fn start(on_done: impl Fn() + Send + 'static) -> Self {
        let (jobs, queue) = channel::<Job>();
        let (send, results) = channel();
        std::thread::Builder::new()
            .name("revbump frame meter".into())
            .spawn(move || {
                let mut gpu: Option<Result<(GpuContext, OffscreenRenderer), String>> = None;
                while let Ok(mut job) = queue.recv() {
                    while let Ok(newer) = queue.try_recv() {
                        job = newer;
                    }
                    let opened = gpu.get_or_insert_with(|| {
                        let context = GpuContext::new().map_err(|e| e.to_string())?;
                        let renderer = OffscreenRenderer::new(&context).map_err(|e| e.to_string())?;
                        Ok((context, renderer))
                    });
                    let cost = match opened {
                        Ok((context, renderer)) => {
                            measure(context, renderer, &job).map_err(|e| e.to_string())
                        }
                        Err(error) => Err(error.clone()),
                    };
                    if send.send(cost).is_err() {
                        break;
                    }
                    on_done();
                }
            })
            .expect("the frame meter thread starts");
        Self { jobs, results, watching: None, measured: None, latest: None }
    }

    /// Called every frame with what the viewport draws; measures it once it has settled.
    /// Returns whether the caller should ask for a repaint later (a measurement is due).
    pub fn watch(
        &mut self,
        generation: u64,
        maps: &Arc<RenderMaps>,
        shape_box: ShapeBox,
        settings: &FrameSettings,
    ) -> bool {
        if let Some(result) = self.results.try_iter().last() {
            self.latest = Some(result);
        }
        let frame = FrameUniforms::new(maps, &shape_box, settings);
        let now = Instant::now();
        match self.watching {
            Some((seen, seen_generation, _)) if seen == frame && seen_generation == generation => {}
            _ => self.watching = Some((frame, generation, now)),
        }
        let Some((_, _, since)) = self.watching else { return false };
        if self.measured == Some((frame, generation)) {
            return false;
        }
        if now - since >= SETTLE {
            self.measured = Some((frame, generation));
            let _ = self.jobs.send(Job { maps: maps.clone(), shape_box, settings: *settings });
            return false;
        }
        true
    }
}

fn measure(context: &GpuContext, renderer: &OffscreenRenderer, job: &Job) -> anyhow::Result<FrameCost> {
    let shape_box = job.shape_box;
    let timed = FrameUniforms::new(&job.maps, &shape_box, &job.settings);
    let mut times = renderer.time_frames(context, &job.maps, &timed, &shape_box, 3)?;
    times.sort_by(f64::total_cmp);
    let counted =
        FrameUniforms::new(&job.maps, &shape_box, &FrameSettings { write_misses: true, ..job.settings });
    let image = renderer.render(context, &job.maps, &counted, &shape_box)?;
    let sum: f64 = image.aov.iter().map(|a| a[7] as f64).sum();
    // Counted on the proxy, not on the rays that stepped: those the cylinder clip drops take none.
    let covered = renderer::cpu::proxy_pixel_count(&counted, &job.maps, &shape_box);
    Ok(FrameCost {
        frame_ms: times[times.len() / 2],
        steps_per_pixel: sum / covered.max(1) as f64,
        size: job.settings.size,
    })
}
