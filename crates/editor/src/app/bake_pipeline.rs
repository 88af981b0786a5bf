//! The bake pipeline's two ends on the UI thread: a request for the document as it is now,
//! and a finished bake (whole maps or a live patch) taken into the viewport.

use super::*;

/// The bake thread and what has come back from it: requests are numbered by generation, the
/// newest finished maps are kept with their GPU upload state.
pub(super) struct BakePipeline {
    pub(super) worker: BakeWorker,
    pub(super) generation: u64,
    pub(super) maps: Option<(u64, Arc<RenderMaps>)>,
    /// The whole maps' generation and the patches applied since (for the GPU copy).
    pub(super) upload: viewport::Upload,
    /// GPU resources the bake thread made for the newest whole maps.
    pub(super) ready: viewport::ReadyResources,
    /// The shape box of a bake generation and parameters.
    pub(super) shape_box: Option<((u64, Params), renderer::ShapeBox)>,
    /// Profile pixels changed since the last bake request.
    pub(super) unbaked: DirtyRect,
    /// The size of the bake thread's copy of the profile (`None`: it has none in step).
    pub(super) worker_profile_size: Option<(u32, u32)>,
    pub(super) bake_ms: f64,
}

impl BakePipeline {
    pub(super) fn new(worker: BakeWorker) -> Self {
        Self {
            worker,
            generation: 0,
            maps: None,
            upload: viewport::Upload::default(),
            ready: Default::default(),
            shape_box: None,
            unbaked: DirtyRect::EMPTY,
            worker_profile_size: None,
            bake_ms: 0.0,
        }
    }

    /// The shape box of bake `generation`'s `maps` for `params`: R_max is measured on the field
    /// and the hull fitted, once per bake and parameter change.
    pub(super) fn shape_box_of(
        &mut self,
        generation: u64,
        maps: &RenderMaps,
        params: Params,
    ) -> renderer::ShapeBox {
        match self.shape_box {
            Some((key, shape_box)) if key == (generation, params) => shape_box,
            _ => {
                let shape_box = maps.shape_box(&params);
                self.shape_box = Some(((generation, params), shape_box));
                shape_box
            }
        }
    }

    /// Forgets the maps of a replaced document (the next request sends the whole profile).
    pub(super) fn restart(&mut self) {
        self.maps = None;
        self.worker_profile_size = None;
    }
}

impl EditorApp {
    pub(super) fn request_bake(&mut self) {
        self.bake.generation += 1;
        let profile = self.doc.canvas.profile();
        let size = (profile.width(), profile.height());
        let changed = std::mem::take(&mut self.bake.unbaked);
        let update = if self.bake.worker_profile_size == Some(size) {
            ProfileUpdate::region(profile, changed)
        } else {
            self.bake.worker_profile_size = Some(size);
            ProfileUpdate::Whole(profile.clone())
        };
        self.bake.worker.request(BakeJob {
            generation: self.bake.generation,
            profile: update,
            changed,
            live: self.doc.canvas.stroke_in_progress() || self.doc.canvas.path_edit_in_progress(),
            height_map: self.doc.relief_map.clone(),
            params: self.doc.project.params,
            precision: self.doc.project.quality.precision,
            overlay: self.view.panel.overlay,
        });
    }

    /// Takes in a finished bake: whole maps replace the old ones, a patch is applied to them.
    pub(super) fn receive(&mut self, ctx: &egui::Context, result: bake_worker::BakeResult) {
        match result.baked {
            Baked::Full { maps, gpu } => {
                self.bake.bake_ms = result.bake_ms;
                self.bake.maps = maps.map(|maps| (result.generation, maps));
                self.bake.upload = viewport::Upload { epoch: result.generation, patches: Vec::new() };
                if let (Some(gpu), Ok(mut slot)) = (gpu, self.bake.ready.lock()) {
                    *slot = Some((result.generation, gpu));
                }
            }
            Baked::Patch(patch) => {
                self.bake.bake_ms = result.bake_ms;
                if let Some((generation, maps)) = &mut self.bake.maps {
                    Arc::make_mut(maps).apply_patch(&patch);
                    *generation = result.generation;
                    self.bake.upload.patches.push((result.generation, patch.rect));
                }
            }
            Baked::Extras { overlay, lathe } => {
                self.view.lathe = lathe;
                if let Some(image) = overlay {
                    match &mut self.view.overlay_texture {
                        Some(texture) if texture.size() == image.size => {
                            texture.set(image, egui::TextureOptions::NEAREST)
                        }
                        _ => {
                            self.view.overlay_texture =
                                Some(ctx.load_texture("overlay", image, egui::TextureOptions::NEAREST))
                        }
                    }
                }
            }
        }
    }
}
