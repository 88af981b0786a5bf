//! Baking off the UI thread: the latest edit wins. The UI sends a job per edit; the worker
//! skips to the newest queued job, bakes it, and hands back the maps with their generation.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Instant;

use profile_painter::contour::{LatheEstimate, lathe_estimate};
use profile_painter::{HeightMap, Profile};
use renderer::{MapPrecision, Params, RenderMaps};

use super::canvas_panel::Overlay;
use super::overlay::overlay_image;

/// Silhouette tolerance of the lathe mesh the status bar compares with, texels.
pub const LATHE_TOLERANCE_TEXELS: f32 = 0.5;

/// One bake request: a snapshot of what the maps depend on.
pub struct BakeJob {
    /// Increases with every edit; results carry it back.
    pub generation: u64,
    /// The profile as it is now.
    pub profile: Profile,
    /// The micro-relief.
    pub height_map: Option<Arc<HeightMap>>,
    /// The variant (the map padding depends on e, b, c).
    pub params: Params,
    /// Map layout.
    pub precision: MapPrecision,
    /// The canvas overlay to make from the maps.
    pub overlay: Overlay,
    /// Whether to estimate the equivalent lathe mesh (skipped while a stroke is open: it
    /// traces the whole outline).
    pub lathe: bool,
}

/// A finished bake.
pub struct BakeResult {
    /// The job's generation.
    pub generation: u64,
    /// The maps (`None` for an empty profile).
    pub maps: Option<Arc<RenderMaps>>,
    /// Wall-clock bake time, milliseconds (maps only, not the overlay or the lathe estimate).
    pub bake_ms: f64,
    /// The overlay image, when one was asked for.
    pub overlay: Option<egui::ColorImage>,
    /// The lathe mesh equivalent, when asked for (`None` inside also for an empty profile).
    pub lathe: Option<Option<LatheEstimate>>,
}

/// The background bake thread and its channels.
pub struct BakeWorker {
    jobs: Sender<BakeJob>,
    results: Receiver<BakeResult>,
}

impl BakeWorker {
    /// Starts the thread; `on_done` runs after every bake (the UI asks for a repaint there).
    pub fn start(on_done: impl Fn() + Send + 'static) -> Self {
        let (jobs, job_queue) = channel::<BakeJob>();
        let (result_sender, results) = channel();
        std::thread::Builder::new()
            .name("revbump bake".into())
            .spawn(move || {
                while let Ok(mut job) = job_queue.recv() {
                    // Latest edit wins: older queued jobs are dropped unbaked.
                    while let Ok(newer) = job_queue.try_recv() {
                        job = newer;
                    }
                    let started = Instant::now();
                    let maps =
                        RenderMaps::bake(&job.profile, job.height_map.as_deref(), &job.params, job.precision)
                            .map(Arc::new);
                    let bake_ms = started.elapsed().as_secs_f64() * 1e3;
                    let (width, height) = (job.profile.width(), job.profile.height());
                    let overlay = maps.as_ref().and_then(|maps| overlay_image(maps, job.overlay, width, height));
                    let lathe = job.lathe.then(|| lathe_estimate(&job.profile, LATHE_TOLERANCE_TEXELS));
                    let result = BakeResult { generation: job.generation, maps, bake_ms, overlay, lathe };
                    if result_sender.send(result).is_err() {
                        break;
                    }
                    on_done();
                }
            })
            .expect("the bake thread starts");
        Self { jobs, results }
    }

    /// Queues a bake.
    pub fn request(&self, job: BakeJob) {
        // The thread only stops when this worker is dropped.
        let _ = self.jobs.send(job);
    }

    /// The newest finished bake, if any arrived since the last call.
    pub fn latest(&self) -> Option<BakeResult> {
        self.results.try_iter().last()
    }
}
