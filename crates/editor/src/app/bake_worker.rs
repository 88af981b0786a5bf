//! Baking off the UI thread: the latest edit wins. The UI sends a job per edit; the worker
//! skips to the newest queued job (merging the changed rectangles of the jobs it skips) and
//! answers with either whole maps or, while a stroke is open, a patch of the band-clamped shape
//! map (`renderer::live`): the preview then costs what the brush touched, not the map size.
//! When the stroke ends the UI asks for an exact full bake again.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Instant;

use profile_painter::contour::{LatheEstimate, lathe_estimate};
use profile_painter::{DirtyRect, HeightMap, Profile};
use renderer::gpu::{FrameResources, GpuContext};
use renderer::live::{LiveMaps, ShapePatch};
use renderer::{FrameUniforms, MapPrecision, Params, RenderMaps};

use super::canvas_panel::Overlay;
use super::overlay::overlay_image;

/// Silhouette tolerance of the lathe mesh the status bar compares with, texels.
pub const LATHE_TOLERANCE_TEXELS: f32 = 0.5;

/// How the bake thread's copy of the profile is brought up to date: only the changed pixels
/// travel per stroke step, so a step costs the same at any profile size.
pub enum ProfileUpdate {
    /// A whole new profile (the first job, a new size).
    Whole(Profile),
    /// The coverage of `rect`, row-major, to copy into the thread's profile.
    Region {
        /// The pixels.
        rect: DirtyRect,
        /// Their coverage values.
        coverage: Vec<u16>,
    },
}

impl ProfileUpdate {
    /// The `rect` part of `profile`.
    pub fn region(profile: &Profile, rect: DirtyRect) -> Self {
        let mut coverage = Vec::with_capacity((rect.width() * rect.height()) as usize);
        for row in rect.y0..rect.y1 {
            let start = profile.index(rect.x0, row);
            coverage.extend_from_slice(&profile.coverage()[start..start + rect.width() as usize]);
        }
        Self::Region { rect, coverage }
    }

    /// Brings `profile` (the bake thread's copy) up to date.
    pub fn apply(self, profile: &mut Option<Profile>) {
        match self {
            Self::Whole(whole) => *profile = Some(whole),
            Self::Region { rect, coverage } => {
                let Some(profile) = profile else { return };
                let row_len = rect.width() as usize;
                for (k, row) in (rect.y0..rect.y1).enumerate() {
                    let start = profile.index(rect.x0, row);
                    profile.coverage_mut()[start..start + row_len]
                        .copy_from_slice(&coverage[k * row_len..(k + 1) * row_len]);
                }
            }
        }
    }
}

/// One bake request: what changed since the previous one, and what the maps depend on.
pub struct BakeJob {
    /// Increases with every edit; results carry it back.
    pub generation: u64,
    /// What changed in the profile since the previous job.
    pub profile: ProfileUpdate,
    /// The profile pixels changed since the previous job.
    pub changed: DirtyRect,
    /// Whether a stroke is open: a patch of the band-clamped map will do.
    pub live: bool,
    /// The micro-relief.
    pub height_map: Option<Arc<HeightMap>>,
    /// The variant (the map padding depends on e, b, c).
    pub params: Params,
    /// Map layout.
    pub precision: MapPrecision,
    /// The canvas overlay to make from the maps (full bakes only).
    pub overlay: Overlay,
}

/// What a bake produced.
pub enum Baked {
    /// Whole maps (`None` for an empty profile), with their GPU copy made on the bake thread
    /// when it has the device (so the window never waits for a large upload).
    Full {
        /// The maps.
        maps: Option<Arc<RenderMaps>>,
        /// Their GPU resources, ready to bind.
        gpu: Option<FrameResources>,
    },
    /// A patch to apply to the maps of the previous result.
    Patch(ShapePatch),
    /// What is derived from a full bake, made afterwards on a helper thread so the next bake
    /// need not wait: the canvas overlay and the lathe-mesh comparison.
    Extras {
        /// The overlay image, when one was asked for.
        overlay: Option<egui::ColorImage>,
        /// The lathe mesh equivalent (`None` for an empty profile).
        lathe: Option<LatheEstimate>,
    },
}

/// A finished bake.
pub struct BakeResult {
    /// The job's generation.
    pub generation: u64,
    /// The maps, the patch or the extras.
    pub baked: Baked,
    /// Wall-clock bake time, milliseconds (the maps only).
    pub bake_ms: f64,
}

/// The device and bind-group layout the bake thread uploads full maps with.
pub struct Uploader {
    /// The window's device and queue.
    pub context: GpuContext,
    /// The viewport pipeline's bind-group layout.
    pub layout: wgpu::BindGroupLayout,
}

impl Uploader {
    fn upload(&self, maps: &RenderMaps) -> Option<FrameResources> {
        // Uniforms and box are placeholders: the viewport writes both every frame.
        let frame = FrameUniforms { view: bytemuck::Zeroable::zeroed(), solid: bytemuck::Zeroable::zeroed() };
        let shape_box = maps.extent.shape_box(&Params::default());
        FrameResources::new(&self.context, &self.layout, maps, &frame, &shape_box).ok()
    }
}

/// The background bake thread and its channels.
pub struct BakeWorker {
    jobs: Sender<BakeJob>,
    results: Receiver<BakeResult>,
}

/// What the live maps were baked for: a patch applies only to the same inputs.
#[derive(PartialEq)]
struct LiveKey {
    size: (u32, u32),
    height_map: Option<usize>,
    params: Params,
    precision: MapPrecision,
}

fn key_of(job: &BakeJob, profile: &Profile) -> LiveKey {
    LiveKey {
        size: (profile.width(), profile.height()),
        height_map: job.height_map.as_ref().map(|h| Arc::as_ptr(h) as usize),
        params: job.params,
        precision: job.precision,
    }
}

fn bake(
    job: &BakeJob,
    profile: &Profile,
    live: &mut Option<(LiveKey, LiveMaps)>,
    uploader: Option<&Uploader>,
) -> Baked {
    let full = |maps: &RenderMaps| Baked::Full {
        maps: Some(Arc::new(maps.clone())),
        gpu: uploader.and_then(|uploader| uploader.upload(maps)),
    };
    if job.live
        && let Some((key, maps)) = live.as_mut()
        && *key == key_of(job, profile)
        && let Some(patch) = maps.patch(profile, job.changed, &job.params)
    {
        return Baked::Patch(patch);
    }
    *live = LiveMaps::bake(profile, job.height_map.as_deref(), &job.params, job.precision)
        .map(|maps| (key_of(job, profile), maps));
    match live {
        Some((_, maps)) => full(maps.maps()),
        None => Baked::Full { maps: None, gpu: None },
    }
}

impl BakeWorker {
    /// Starts the thread; `on_done` runs after every bake (the UI asks for a repaint there).
    /// With an `uploader`, full maps arrive with their GPU copy already made.
    pub fn start(on_done: impl Fn() + Send + Sync + 'static, uploader: Option<Uploader>) -> Self {
        let on_done = Arc::new(on_done);
        let (jobs, job_queue) = channel::<BakeJob>();
        let (result_sender, results) = channel();
        std::thread::Builder::new()
            .name("revbump bake".into())
            .spawn(move || {
                let mut live: Option<(LiveKey, LiveMaps)> = None;
                let mut profile: Option<Profile> = None;
                while let Ok(job) = job_queue.recv() {
                    // Latest edit wins: older queued jobs are not baked, but their changes are
                    // applied and kept.
                    let mut job = job;
                    let mut update = std::mem::replace(
                        &mut job.profile,
                        ProfileUpdate::Region { rect: DirtyRect::EMPTY, coverage: Vec::new() },
                    );
                    update.apply(&mut profile);
                    while let Ok(mut newer) = job_queue.try_recv() {
                        update = std::mem::replace(
                            &mut newer.profile,
                            ProfileUpdate::Region { rect: DirtyRect::EMPTY, coverage: Vec::new() },
                        );
                        update.apply(&mut profile);
                        let changed = job.changed.union(newer.changed);
                        job = BakeJob { changed, ..newer };
                    }
                    let Some(profile) = profile.as_ref() else { continue };
                    let started = Instant::now();
                    let baked = bake(&job, profile, &mut live, uploader.as_ref());
                    let bake_ms = started.elapsed().as_secs_f64() * 1e3;
                    let extras = match &baked {
                        Baked::Full { maps, .. } if !job.live => Some(maps.clone()),
                        _ => None,
                    };
                    if result_sender.send(BakeResult { generation: job.generation, baked, bake_ms }).is_err()
                    {
                        break;
                    }
                    on_done();
                    if let Some(maps) = extras {
                        let (send, on_done) = (result_sender.clone(), on_done.clone());
                        let (profile, overlay, generation) = (profile.clone(), job.overlay, job.generation);
                        std::thread::spawn(move || {
                            let (width, height) = (profile.width(), profile.height());
                            let overlay =
                                maps.as_ref().and_then(|m| overlay_image(m, overlay, width, height));
                            let lathe = lathe_estimate(&profile, LATHE_TOLERANCE_TEXELS);
                            let baked = Baked::Extras { overlay, lathe };
                            if send.send(BakeResult { generation, baked, bake_ms: 0.0 }).is_ok() {
                                on_done();
                            }
                        });
                    }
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

    /// Every finished bake since the last call, oldest first (patches must all be applied).
    pub fn finished(&self) -> Vec<BakeResult> {
        self.results.try_iter().collect()
    }

    /// Waits for the maps or patch of job `generation`, dropping the extras of earlier full
    /// bakes (`bench edit`, which drives this thread as the editor does, one step at a time).
    /// `None` if the thread has stopped.
    pub fn wait_for(&self, generation: u64) -> Option<BakeResult> {
        loop {
            let result = self.results.recv().ok()?;
            if result.generation >= generation && !matches!(result.baked, Baked::Extras { .. }) {
                return Some(result);
            }
        }
    }
}
