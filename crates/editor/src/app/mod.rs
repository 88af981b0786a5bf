//! The editor window: a menu bar, the profile canvas with its tools, the live 3-D viewport, the
//! parameter panel and a status bar. Bakes run on a background thread (latest edit wins); the
//! viewport shows the newest finished bake while a stroke is still being drawn.

pub(crate) mod bake_worker;
mod canvas_panel;
mod files;
pub mod measure;
mod overlay;
mod parameters;
pub mod preview;
mod recovery;
mod viewport;

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context as _;
use profile_painter::contour::LatheEstimate;
use profile_painter::{Canvas, DirtyRect, HeightMap, PaintOp};
use projects::Project;
use renderer::{FrameSettings, Light, Params, Quality, RenderMaps};
use serde::{Deserialize, Serialize};

use bake_worker::{BakeJob, BakeWorker, Baked, ProfileUpdate};
use canvas_panel::CanvasPanel;
pub use canvas_panel::{Overlay, Tool};
pub use files::FileAction;
use files::PendingDialog;
use measure::FrameMeter;
use viewport::{OrbitCamera, ViewportCallback, ViewportResources};

/// Opens the editor window on `project` (saved to `path`, if given).
pub fn run(project: Project, path: Option<PathBuf>) -> anyhow::Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        anyhow::bail!(
            "the editor needs a display and neither DISPLAY nor WAYLAND_DISPLAY is set (render without one with `revbump render`)"
        );
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("revbump")
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "revbump",
        options,
        Box::new(move |creation| Ok(Box::new(EditorApp::from_creation(creation, project, path)?))),
    )
    .map_err(|error| anyhow::anyhow!("the editor window could not open: {error}"))
}

/// What the editor remembers between sessions (eframe's storage; the window size and position
/// are kept by eframe itself).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Prefs {
    /// Recently opened or saved projects, newest first.
    pub recent: Vec<PathBuf>,
    /// The last tool.
    pub tool: Tool,
    /// The last overlay.
    pub overlay: Overlay,
    /// Brush radius, texels.
    pub brush_radius: f32,
    /// Brush hardness in [0, 1].
    pub brush_hardness: f32,
}

impl Default for Prefs {
    fn default() -> Self {
        let brush = profile_painter::Brush::default();
        Self {
            recent: Vec::new(),
            tool: Tool::Brush,
            overlay: Overlay::None,
            brush_radius: brush.radius,
            brush_hardness: brush.hardness,
        }
    }
}

/// The editor's state.
pub struct EditorApp {
    project: Project,
    path: Option<PathBuf>,
    canvas: Canvas,
    height_map: Option<Arc<HeightMap>>,
    panel: CanvasPanel,
    orbit: OrbitCamera,
    worker: BakeWorker,
    meter: FrameMeter,
    /// When the viewport previews at a lower resolution.
    preview: preview::PreviewPolicy,
    generation: u64,
    maps: Option<(u64, Arc<RenderMaps>)>,
    /// The whole maps' generation and the patches applied since (for the GPU copy).
    upload: viewport::Upload,
    /// GPU resources the bake thread made for the newest whole maps.
    ready: viewport::ReadyResources,
    /// The shape box of a bake generation and parameters.
    shape_box: Option<((u64, Params), renderer::ShapeBox)>,
    /// Profile pixels changed since the last bake request.
    unbaked: DirtyRect,
    /// The size of the bake thread's copy of the profile (`None`: it has none in step).
    worker_profile_size: Option<(u32, u32)>,
    bake_ms: f64,
    lathe: Option<LatheEstimate>,
    profile_texture: Option<egui::TextureHandle>,
    overlay_texture: Option<egui::TextureHandle>,
    /// Pixels of the profile texture that are out of date.
    profile_dirty: DirtyRect,
    srgb_target: bool,
    status: String,
    prefs: Prefs,
    /// Profile or height-map edits since the last save (undo counts as an edit).
    edits_since_save: u64,
    /// Increases with every edit and parameter change (what an autosave has written).
    revision: u64,
    autosave: recovery::Autosave,
    recovery_offer: Option<recovery::RecoveryOffer>,
    saved_settings: (Params, Light, Quality),
    guarded: Option<FileAction>,
    dropped_png: Option<PathBuf>,
    new_size: Option<[u32; 2]>,
    dialog: Option<PendingDialog>,
    export_job: Option<std::sync::mpsc::Receiver<files::ExportMessage>>,
    quit_confirmed: bool,
    resample_side: u32,
    title: String,
    viewport_rect: Option<egui::Rect>,
}

impl EditorApp {
    /// The app inside an eframe (or egui_kittest) creation context with the wgpu renderer.
    pub fn from_creation(
        creation: &eframe::CreationContext<'_>,
        project: Project,
        path: Option<PathBuf>,
    ) -> anyhow::Result<Self> {
        let render_state =
            creation.wgpu_render_state.as_ref().context("the editor needs the wgpu renderer")?;
        let (context, layout) = ViewportResources::install(render_state);
        let uploader = bake_worker::Uploader { context, layout };
        let srgb = render_state.target_format.is_srgb();
        let prefs: Prefs = creation
            .storage
            .and_then(|storage| eframe::get_value(storage, eframe::APP_KEY))
            .unwrap_or_default();
        // Autosave lives beside eframe's own storage; without storage (tests) it is off unless
        // asked for with `with_recovery_dir`.
        let recovery_dir =
            creation.storage.and_then(|_| eframe::storage_dir("revbump")).map(|dir| dir.join("recovery"));
        Ok(Self::new(project, path, &creation.egui_ctx, srgb, prefs, uploader)
            .with_recovery_dir(recovery_dir))
    }

    /// Autosaves into `dir` (`None`: no autosave) and looks there for work a previous session
    /// left unsaved, to offer it back.
    pub fn with_recovery_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.autosave = recovery::Autosave::new(dir);
        self.recovery_offer = self.autosave.offer(self.path.as_deref());
        self
    }

    /// Writes the autosave now if there is unsaved work (instead of waiting for the interval),
    /// and waits for it.
    pub fn autosave_now(&mut self) {
        self.autosave_tick(true);
        self.autosave.finish();
    }

    fn autosave_tick(&mut self, force: bool) {
        let revision = if self.is_modified() { self.revision.max(1) } else { 0 };
        if self.autosave.due(revision, force) {
            let project = self.current_project();
            self.autosave.write(project, self.path.as_deref(), revision);
        }
    }

    /// The profile being painted.
    pub fn profile(&self) -> &profile_painter::Profile {
        self.canvas.profile()
    }

    /// The project as it would be saved now.
    pub fn current_project(&self) -> Project {
        Project {
            profile: self.canvas.profile().clone(),
            height_map: self.height_map.as_deref().cloned(),
            camera: self.orbit.camera(),
            ..self.project.clone()
        }
    }

    /// The generation of the newest finished bake (0 before the first).
    pub fn baked_generation(&self) -> u64 {
        self.maps.as_ref().map_or(0, |(generation, _)| *generation)
    }

    /// The generation of the newest requested bake.
    pub fn requested_generation(&self) -> u64 {
        self.generation
    }

    /// Where the whole profile was last drawn (points), for driving it with pointer events.
    pub fn canvas_rect(&self) -> Option<egui::Rect> {
        self.panel.profile_rect()
    }

    /// The file the project is saved to.
    pub fn path(&self) -> Option<&std::path::Path> {
        self.path.as_deref()
    }

    /// The remembered preferences.
    pub fn prefs(&self) -> &Prefs {
        &self.prefs
    }

    /// The status line's message (the result of the last file action).
    pub fn status(&self) -> &str {
        &self.status
    }

    /// Whether an export started from the editor is still running.
    pub fn exporting(&self) -> bool {
        self.export_job.is_some()
    }

    /// Whether a modal question (unsaved changes, dropped PNG, new size, recovery) is open.
    pub fn asks(&self) -> bool {
        self.guarded.is_some()
            || self.dropped_png.is_some()
            || self.new_size.is_some()
            || self.recovery_offer.is_some()
    }

    /// The offer to recover unsaved work from a previous session, answered by the user.
    fn recovery_modal(&mut self, ui: &egui::Ui) {
        let Some(offer) = self.recovery_offer.clone() else { return };
        let modal = egui::Modal::new(egui::Id::unique("recover")).show(ui.ctx(), |ui| {
            ui.heading("Recover unsaved work?");
            let name = offer.note.project.as_deref().map_or("an untitled project".into(), |p| p.display().to_string());
            let age_s = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |now| now.as_secs().saturating_sub(offer.note.saved_at_unix_s));
            ui.label(format!(
                "The last session ended without saving {name}. Work autosaved {} minute(s) ago can be recovered.",
                age_s / 60
            ));
            ui.horizontal(|ui| {
                if ui.button("Recover").clicked() {
                    return Some(true);
                }
                if ui.button("Discard it").clicked() {
                    return Some(false);
                }
                None
            })
            .inner
        });
        match modal.inner {
            Some(true) => {
                self.recovery_offer = None;
                match projects::load(&offer.file) {
                    Ok(project) => {
                        let path = self.path.clone();
                        self.replace_project(project, path);
                        // The recovered work is not in the project file yet.
                        self.edits_since_save = 1;
                        self.revision += 1;
                        self.status = "recovered the autosaved work; save it to keep it".into();
                    }
                    Err(error) => self.status = format!("could not recover the autosaved work: {error}"),
                }
            }
            Some(false) => {
                self.recovery_offer = None;
                self.autosave.clear(self.path.as_deref());
            }
            None => {}
        }
    }

    /// The newest frame-cost measurement (an error says why the frame could not be measured).
    pub fn frame_cost(&self) -> Option<Result<measure::FrameCost, String>> {
        self.meter.latest.clone()
    }

    /// The variant parameters now.
    pub fn params(&self) -> Params {
        self.project.params
    }

    /// Where the 3-D viewport was last drawn (points).
    pub fn viewport_rect(&self) -> Option<egui::Rect> {
        self.viewport_rect
    }

    /// The canvas zoom, screen points per texel (`None` while the profile is fitted).
    pub fn canvas_zoom(&self) -> Option<f32> {
        self.panel.zoom()
    }

    /// Whether an overlay image of the newest bake is ready to draw.
    pub fn has_overlay(&self) -> bool {
        self.overlay_texture.is_some()
    }

    /// Selects a tool (as its shortcut does).
    pub fn select_tool(&mut self, tool: Tool) {
        self.panel.tool = tool;
    }

    fn new(
        project: Project,
        path: Option<PathBuf>,
        ctx: &egui::Context,
        srgb_target: bool,
        prefs: Prefs,
        uploader: bake_worker::Uploader,
    ) -> Self {
        let repaint = ctx.clone();
        let worker = BakeWorker::start(move || repaint.request_repaint(), Some(uploader));
        let repaint = ctx.clone();
        let meter = FrameMeter::start(move || repaint.request_repaint());
        let mut panel = CanvasPanel::default();
        panel.tool = prefs.tool;
        panel.overlay = prefs.overlay;
        panel.brush.radius = prefs.brush_radius;
        panel.brush.hardness = prefs.brush_hardness;
        let mut app = Self {
            orbit: OrbitCamera::from_camera(&project.camera),
            canvas: Canvas::new(project.profile.clone()),
            height_map: project.height_map.clone().map(Arc::new),
            saved_settings: (project.params, project.light, project.quality),
            resample_side: project.profile.width(),
            project,
            path,
            panel,
            worker,
            meter,
            preview: Default::default(),
            generation: 0,
            maps: None,
            upload: viewport::Upload::default(),
            ready: Default::default(),
            shape_box: None,
            unbaked: DirtyRect::EMPTY,
            worker_profile_size: None,
            bake_ms: 0.0,
            lathe: None,
            profile_texture: None,
            overlay_texture: None,
            profile_dirty: DirtyRect::EMPTY,
            srgb_target,
            status: String::new(),
            prefs,
            edits_since_save: 0,
            revision: 0,
            autosave: recovery::Autosave::new(None),
            recovery_offer: None,
            guarded: None,
            dropped_png: None,
            new_size: None,
            dialog: None,
            export_job: None,
            quit_confirmed: false,
            title: String::new(),
            viewport_rect: None,
        };
        app.request_bake();
        app
    }

    /// Starts over on `project` (New, Open).
    fn replace_project(&mut self, project: Project, path: Option<PathBuf>) {
        self.orbit = OrbitCamera::from_camera(&project.camera);
        self.canvas = Canvas::new(project.profile.clone());
        self.height_map = project.height_map.clone().map(Arc::new);
        self.saved_settings = (project.params, project.light, project.quality);
        self.resample_side = project.profile.width();
        if let Some(path) = &path {
            files::remember(&mut self.prefs.recent, path);
        }
        self.project = project;
        self.path = path;
        self.edits_since_save = 0;
        self.profile_texture = None;
        self.overlay_texture = None;
        self.maps = None;
        self.worker_profile_size = None;
        self.request_bake();
    }

    fn request_bake(&mut self) {
        self.generation += 1;
        let profile = self.canvas.profile();
        let size = (profile.width(), profile.height());
        let changed = std::mem::take(&mut self.unbaked);
        let update = if self.worker_profile_size == Some(size) {
            ProfileUpdate::region(profile, changed)
        } else {
            self.worker_profile_size = Some(size);
            ProfileUpdate::Whole(profile.clone())
        };
        self.worker.request(BakeJob {
            generation: self.generation,
            profile: update,
            changed,
            live: self.canvas.stroke_in_progress(),
            height_map: self.height_map.clone(),
            params: self.project.params,
            precision: self.project.quality.precision,
            overlay: self.panel.overlay,
        });
    }

    /// After any change of the profile: the texture, the bake, the modified flag.
    fn profile_changed(&mut self, rect: DirtyRect) {
        if rect.is_empty() {
            return;
        }
        self.profile_dirty = self.profile_dirty.union(rect);
        self.unbaked = self.unbaked.union(rect);
        self.edits_since_save += 1;
        self.revision += 1;
        self.request_bake();
    }

    fn undo(&mut self) {
        if let Some(rect) = self.canvas.undo() {
            self.profile_changed(rect);
        }
    }

    fn redo(&mut self) {
        if let Some(rect) = self.canvas.redo() {
            self.profile_changed(rect);
        }
    }

    fn apply(&mut self, op: &PaintOp) {
        let rect = self.canvas.apply(op);
        self.profile_changed(rect);
    }

    fn resample(&mut self, width: u32) {
        let profile = self.canvas.profile();
        let height =
            ((profile.height() as u64 * width as u64) as f64 / profile.width() as f64).round().max(1.0);
        match profile_painter::resample::resample(profile, width, height as u32) {
            Ok(resampled) => {
                let (w, h) = (resampled.width(), resampled.height());
                let same = w == profile.width() && h == profile.height();
                let rect = self.canvas.replace(resampled);
                self.profile_texture = None;
                self.profile_changed(rect);
                self.status = if same {
                    format!("profile kept at {w} × {h}")
                } else {
                    format!("profile resampled to {w} × {h} (the undo history starts anew at a new size)")
                };
            }
            Err(error) => self.status = format!("cannot resample: {error}"),
        }
    }

    /// The profile as a grey image (ink dark on white), the `rect` part of it.
    fn profile_image(&self, rect: DirtyRect) -> egui::ColorImage {
        let profile = self.canvas.profile();
        let mut grey = Vec::with_capacity((rect.width() * rect.height()) as usize);
        for row in rect.y0..rect.y1 {
            let start = profile.index(rect.x0, row);
            let line = &profile.coverage()[start..start + rect.width() as usize];
            grey.extend(line.iter().map(|&c| 255 - (c >> 8) as u8));
        }
        egui::ColorImage::from_gray([rect.width() as usize, rect.height() as usize], &grey)
    }

    /// Brings the profile texture up to date, uploading only the changed pixels.
    fn update_profile_texture(&mut self, ctx: &egui::Context) -> egui::TextureHandle {
        let profile = self.canvas.profile();
        let full = DirtyRect::full(profile.width(), profile.height());
        let size_matches = self
            .profile_texture
            .as_ref()
            .is_some_and(|t| t.size() == [full.width() as usize, full.height() as usize]);
        if !size_matches {
            let image = self.profile_image(full);
            self.profile_texture = Some(ctx.load_texture("profile", image, egui::TextureOptions::NEAREST));
        } else if !self.profile_dirty.is_empty() {
            let rect = self.profile_dirty;
            let image = self.profile_image(rect);
            if let Some(texture) = &mut self.profile_texture {
                texture.set_partial(
                    [rect.x0 as usize, rect.y0 as usize],
                    image,
                    egui::TextureOptions::NEAREST,
                );
            }
        }
        self.profile_dirty = DirtyRect::EMPTY;
        self.profile_texture.clone().expect("made above")
    }

    fn shortcuts(&mut self, ui: &egui::Ui) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let pressed = |modifiers: Modifiers, key: Key| {
            ui.ctx().input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(modifiers, key)))
        };
        let shift_command = Modifiers::COMMAND | Modifiers::SHIFT;
        if pressed(shift_command, Key::Z) || pressed(Modifiers::COMMAND, Key::Y) {
            self.redo();
        }
        if pressed(Modifiers::COMMAND, Key::Z) {
            self.undo();
        }
        if pressed(shift_command, Key::S) {
            let directory = self.path.as_deref().and_then(std::path::Path::parent);
            self.dialog = Some(files::open_dialog(files::DialogKind::SaveAs, directory));
        }
        if pressed(Modifiers::COMMAND, Key::S) {
            self.request(FileAction::Save);
        }
        if pressed(Modifiers::COMMAND, Key::O) {
            let directory = self.path.as_deref().and_then(std::path::Path::parent);
            self.dialog = Some(files::open_dialog(files::DialogKind::Open, directory));
        }
        if pressed(Modifiers::COMMAND, Key::N) {
            let profile = self.canvas.profile();
            self.new_size = Some([profile.width(), profile.height()]);
        }
        if pressed(Modifiers::COMMAND, Key::Q) {
            self.request(FileAction::Quit);
        }
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let keys = ui.input(|i| {
            if i.modifiers.command {
                return Vec::new();
            }
            i.keys_down.iter().copied().filter(|key| i.key_pressed(*key)).collect::<Vec<_>>()
        });
        for key in keys {
            if let Some((tool, _, _)) = Tool::ALL.iter().find(|(_, _, k)| *k == key) {
                self.panel.tool = *tool;
            }
            match key {
                Key::OpenBracket => self.panel.brush.radius = (self.panel.brush.radius / 1.25).max(0.5),
                Key::CloseBracket => self.panel.brush.radius = (self.panel.brush.radius * 1.25).min(512.0),
                Key::Home => self.panel.fit(),
                _ => {}
            }
        }
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu(ui));
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(self.canvas.undo_len() > 0, egui::Button::new("Undo (Ctrl+Z)")).clicked() {
                    self.undo();
                }
                if ui
                    .add_enabled(self.canvas.redo_len() > 0, egui::Button::new("Redo (Ctrl+Shift+Z)"))
                    .clicked()
                {
                    self.redo();
                }
                ui.separator();
                if ui.button("Invert profile").clicked() {
                    self.apply(&PaintOp::Invert);
                }
                if ui.button("Clear profile").clicked() {
                    self.apply(&PaintOp::Clear);
                }
            });
            ui.menu_button("Profile", |ui| {
                ui.label("Map size (profile width, texels)");
                ui.horizontal(|ui| {
                    for side in parameters::MAP_SIDES {
                        ui.selectable_value(&mut self.resample_side, side, side.to_string());
                    }
                });
                if ui.button("Resample").clicked() {
                    self.resample(self.resample_side);
                }
            });
            ui.menu_button("View", |ui| {
                if ui.button("Fit canvas (Home)").clicked() {
                    self.panel.fit();
                }
                if ui.button("Reset 3-D view").clicked() {
                    self.orbit = OrbitCamera::from_camera(&self.project.camera);
                }
            });
        });
    }

    fn canvas_toolbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for (tool, label, _) in Tool::ALL {
                ui.selectable_value(&mut self.panel.tool, tool, label);
            }
        });
        ui.horizontal_wrapped(|ui| {
            let brush = &mut self.panel.brush;
            ui.add(egui::Slider::new(&mut brush.radius, 0.5..=256.0).logarithmic(true).text("size"))
                .on_hover_text("Brush radius in texels ([ and ] change it)");
            ui.add(egui::Slider::new(&mut brush.hardness, 0.0..=1.0).text("hardness"));
            ui.checkbox(&mut self.panel.shapes_erase, "shapes erase")
                .on_hover_text("Line, rectangle, ellipse and fill remove instead of add (Alt inverts)");
        });
        ui.horizontal(|ui| {
            let before = self.panel.overlay;
            egui::ComboBox::from_label("overlay").selected_text(format!("{:?}", self.panel.overlay)).show_ui(
                ui,
                |ui| {
                    ui.selectable_value(&mut self.panel.overlay, Overlay::None, "None");
                    ui.selectable_value(&mut self.panel.overlay, Overlay::Distance, "Distance");
                    ui.selectable_value(&mut self.panel.overlay, Overlay::Gradient, "Gradient");
                },
            );
            if self.panel.overlay != before && self.panel.overlay != Overlay::None {
                self.overlay_texture = None;
                self.request_bake();
            }
            if ui.button("Undo").clicked() {
                self.undo();
            }
            if ui.button("Redo").clicked() {
                self.redo();
            }
            if ui.button("Fit").clicked() {
                self.panel.fit();
            }
            if let Some(zoom) = self.panel.zoom() {
                ui.label(format!("{:.0} %", zoom * 100.0));
            }
        });
    }

    fn canvas_ui(&mut self, ui: &mut egui::Ui) {
        self.canvas_toolbar(ui);
        let texture = self.update_profile_texture(ui.ctx());
        let was_stroking = self.canvas.stroke_in_progress();
        let overlay = self.overlay_texture.clone();
        let edit = self.panel.ui(ui, &mut self.canvas, &texture, overlay.as_ref());
        if !edit.changed.is_empty() {
            self.profile_changed(edit.changed);
        } else if was_stroking && !edit.stroking {
            // The stroke ended: one more bake with the lathe estimate.
            self.request_bake();
        }
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::drag());
        self.viewport_rect = Some(rect);
        self.orbit.handle(ui, &response);
        ui.painter().rect_filled(rect, 0.0, egui::Color32::from_rgb(38, 40, 46));
        let Some((generation, maps)) = self.maps.clone() else { return };
        let ppp = ui.ctx().pixels_per_point();
        let size =
            [(rect.width() * ppp).round().max(1.0) as u32, (rect.height() * ppp).round().max(1.0) as u32];
        let camera = self.orbit.camera();
        if camera.validate().is_err() || self.project.params.validate().is_err() {
            return;
        }
        let settings = FrameSettings {
            params: self.project.params,
            camera,
            light: self.project.light,
            quality: self.project.quality,
            size,
            write_misses: false,
        };
        // The box needs R_max measured on the field: once per bake and parameter change.
        let shape_box = match self.shape_box {
            Some((key, shape_box)) if key == (generation, self.project.params) => shape_box,
            _ => {
                let shape_box = maps.shape_box(&self.project.params);
                self.shape_box = Some(((generation, self.project.params), shape_box));
                shape_box
            }
        };
        // Not while painting: a measurement holds the maps, and a patch would then copy them.
        if !self.canvas.stroke_in_progress() && self.meter.watch(generation, &maps, shape_box, &settings) {
            ui.ctx().request_repaint_after(measure::SETTLE);
        }
        let key = preview::ViewKey {
            generation,
            camera,
            params: self.project.params,
            light: self.project.light,
            quality: self.project.quality,
            size,
        };
        let measured = match &self.meter.latest {
            Some(Ok(cost)) => Some((cost.frame_ms, cost.size)),
            _ => None,
        };
        let (now, last_frame_ms) = ui.input(|i| (i.time, i.unstable_dt as f64 * 1e3));
        let (preview_size, refine_in) = self.preview.size(key, now, measured, last_frame_ms);
        if let Some(delay) = refine_in {
            ui.ctx().request_repaint_after(delay);
        }
        let gpu_state = (self.ready.clone(), self.upload.clone());
        let callback =
            ViewportCallback::new(gpu_state, maps, shape_box, &settings, self.srgb_target, preview_size);
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    }

    fn status_ui(&self, ui: &mut egui::Ui) {
        // One line that never wraps, so the panels above do not jump as numbers arrive.
        ui.horizontal(|ui| {
            ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Truncate);
            let profile = self.canvas.profile();
            ui.label(format!("profile {} × {}", profile.width(), profile.height()));
            ui.separator();
            ui.label(format!("bake {:.0} ms", self.bake_ms));
            ui.separator();
            match &self.meter.latest {
                Some(Ok(cost)) => {
                    ui.label(format!(
                        "frame {:.1} ms · {:.1} steps/px (at {} × {})",
                        cost.frame_ms, cost.steps_per_pixel, cost.size[0], cost.size[1]
                    ));
                }
                Some(Err(error)) => {
                    ui.label(format!("frame not measured: {error}"));
                }
                None => {
                    ui.label("frame: measuring…");
                }
            }
            ui.separator();
            let copies = self.project.params.repeat[0] as u64 * self.project.params.repeat[1] as u64;
            // One hull holds every copy of the grid.
            let boxes = format!("{} triangles", renderer::hull::HULL_TRIANGLES);
            match self.lathe {
                Some(lathe) => ui.label(format!(
                    "{boxes} (lathe mesh at ½-texel error: {}, {} × {})",
                    lathe.triangles * copies,
                    lathe.segments_around,
                    lathe.profile_segments
                )),
                None => ui.label(boxes),
            };
            ui.separator();
            ui.label(format!("undo {}", self.canvas.undo_len()));
            if self.is_modified() {
                ui.label("modified (unsaved)");
            }
            if !self.status.is_empty() {
                ui.separator();
                ui.label(&self.status);
            }
        });
    }

    /// Takes in a finished bake: whole maps replace the old ones, a patch is applied to them.
    fn receive(&mut self, ctx: &egui::Context, result: bake_worker::BakeResult) {
        match result.baked {
            Baked::Full { maps, gpu } => {
                self.bake_ms = result.bake_ms;
                self.maps = maps.map(|maps| (result.generation, maps));
                self.upload = viewport::Upload { epoch: result.generation, patches: Vec::new() };
                if let (Some(gpu), Ok(mut slot)) = (gpu, self.ready.lock()) {
                    *slot = Some((result.generation, gpu));
                }
            }
            Baked::Patch(patch) => {
                self.bake_ms = result.bake_ms;
                if let Some((generation, maps)) = &mut self.maps {
                    Arc::make_mut(maps).apply_patch(&patch);
                    *generation = result.generation;
                    self.upload.patches.push((result.generation, patch.rect));
                }
            }
            Baked::Extras { overlay, lathe } => {
                self.lathe = lathe;
                if let Some(image) = overlay {
                    match &mut self.overlay_texture {
                        Some(texture) if texture.size() == image.size => {
                            texture.set(image, egui::TextureOptions::NEAREST)
                        }
                        _ => {
                            self.overlay_texture =
                                Some(ctx.load_texture("overlay", image, egui::TextureOptions::NEAREST))
                        }
                    }
                }
            }
        }
    }

    fn title(&self) -> String {
        let name = self
            .path
            .as_deref()
            .and_then(|p| p.file_name())
            .map_or("untitled".into(), |n| n.to_string_lossy().into_owned());
        format!("{}{name} — revbump", if self.is_modified() { "* " } else { "" })
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        for result in self.worker.finished() {
            self.receive(ui.ctx(), result);
        }
        self.poll_dialog();
        if self.poll_export() {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.handle_dropped_files(ui);
        if ui.ctx().input(|i| i.viewport().close_requested()) && !self.quit_confirmed {
            if self.is_modified() {
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.guarded = Some(FileAction::Quit);
            } else {
                self.quit_confirmed = true;
            }
        }
        if self.quit_confirmed {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        let title = self.title();
        if title != self.title {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        if !self.asks() {
            self.shortcuts(ui);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::Panel::left("parameters").show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                let change = parameters::parameters_ui(ui, &mut self.project);
                if change.render {
                    self.revision += 1;
                }
                if change.rebake {
                    self.request_bake();
                }
            });
        });
        egui::Panel::left("canvas").default_size(440.0).show(ui, |ui| self.canvas_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| self.viewport_ui(ui));
        self.file_modals(ui);
        self.recovery_modal(ui);
        self.autosave_tick(false);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.prefs.tool = self.panel.tool;
        self.prefs.overlay = self.panel.overlay;
        self.prefs.brush_radius = self.panel.brush.radius;
        self.prefs.brush_hardness = self.panel.brush.hardness;
        eframe::set_value(storage, eframe::APP_KEY, &self.prefs);
    }
}
