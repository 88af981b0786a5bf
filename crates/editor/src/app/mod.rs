//! The editor window: a menu bar, the profile canvas with its tools, the live 3-D viewport, the
//! parameter panel and a status bar. Bakes run on a background thread (latest edit wins); the
//! viewport shows the newest finished bake while a stroke is still being drawn.

mod bake_pipeline;
pub(crate) mod bake_worker;
mod canvas_panel;
mod document;
mod files;
mod height_canvas;
pub mod measure;
mod menus;
mod overlay;
mod parameters;
mod pen_tool;
pub mod preview;
mod recovery;
mod recovery_modal;
mod reference;
mod relief_panel;
mod rulers;
mod status_bar;
mod viewport;
mod viewport_panel;

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context as _;
use profile_painter::contour::LatheEstimate;
use profile_painter::{Canvas, DirtyRect, HeightMap, PaintOp, Profile};
use projects::Project;
use renderer::{FrameSettings, Light, Params, Quality, RenderMaps};
use serde::{Deserialize, Serialize};

use bake_pipeline::BakePipeline;
use bake_worker::{BakeJob, BakeWorker, Baked, ProfileUpdate};
use canvas_panel::CanvasPanel;
pub use canvas_panel::{Overlay, Tool};
use document::Document;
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

/// The editor's state: the document, the bake pipeline that turns it into maps for the
/// viewport, the panels' view state, and the file and dialog state.
pub struct EditorApp {
    doc: Document,
    bake: BakePipeline,
    /// The panels' state: canvas view, 3-D camera, textures, measurements.
    view: ViewState,
    /// Dialogs, background file jobs, autosave and the unsaved-changes guard.
    files: FileState,
    /// The last action's message for the status bar.
    status: String,
    prefs: Prefs,
}

/// What the panels show and remember between frames, apart from the document.
struct ViewState {
    /// The canvas: tool, brush, zoom and pan.
    panel: CanvasPanel,
    orbit: OrbitCamera,
    meter: FrameMeter,
    /// When the viewport previews at a lower resolution.
    preview: preview::PreviewPolicy,
    lathe: Option<LatheEstimate>,
    profile_texture: Option<egui::TextureHandle>,
    /// The height canvas's texture, with the relief map it shows.
    height_texture: Option<(Option<Arc<HeightMap>>, egui::TextureHandle)>,
    /// Whether the canvas panel paints the height map instead of the profile.
    editing_height: bool,
    /// The reference image's texture, with the picture it was made from.
    reference_texture: Option<(Arc<image::RgbaImage>, egui::TextureHandle)>,
    overlay_texture: Option<egui::TextureHandle>,
    /// Pixels of the profile texture that are out of date.
    profile_dirty: DirtyRect,
    srgb_target: bool,
    /// The Profile menu's resample side, texels.
    resample_side: u32,
    /// View → Turntable: the 3-D view turns about the axis.
    turntable: bool,
    /// The window title last set.
    title: String,
    viewport_rect: Option<egui::Rect>,
}

/// The file layer's state between frames: open dialogs and modals, the background export or
/// render, the autosave and its recovery offer, the unsaved-changes guard.
struct FileState {
    autosave: recovery::Autosave,
    recovery_offer: Option<recovery::RecoveryOffer>,
    /// An action waiting for the unsaved-changes question.
    guarded: Option<FileAction>,
    /// A PNG dropped on the window, waiting for "profile or height map?".
    dropped_png: Option<PathBuf>,
    /// The New dialog's size while it is open.
    new_size: Option<[u32; 2]>,
    dialog: Option<PendingDialog>,
    /// The running export or render image job.
    export_job: Option<std::sync::mpsc::Receiver<files::ExportMessage>>,
    quit_confirmed: bool,
    /// File → Render image…'s size, pixels.
    render_size: [u32; 2],
}

impl Default for FileState {
    fn default() -> Self {
        Self {
            autosave: recovery::Autosave::new(None),
            recovery_offer: None,
            guarded: None,
            dropped_png: None,
            new_size: None,
            dialog: None,
            export_job: None,
            quit_confirmed: false,
            render_size: [1920, 1080],
        }
    }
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
        self.files.autosave = recovery::Autosave::new(dir);
        self.files.recovery_offer = self.files.autosave.offer(self.doc.path.as_deref());
        self
    }

    /// Writes the autosave now if there is unsaved work (instead of waiting for the interval),
    /// and waits for it.
    pub fn autosave_now(&mut self) {
        self.autosave_tick(true);
        self.files.autosave.finish();
    }

    fn autosave_tick(&mut self, force: bool) {
        let revision = if self.is_modified() { self.doc.revision.max(1) } else { 0 };
        if self.files.autosave.due(revision, force) {
            let project = self.current_project();
            self.files.autosave.write(project, self.doc.path.as_deref(), revision);
        }
    }

    /// The profile being painted.
    pub fn profile(&self) -> &Profile {
        self.doc.canvas.profile()
    }

    /// Shows or hides the studio ground (View → Ground and shadow; the project's light).
    pub fn show_ground(&mut self, shown: bool) {
        self.doc.project.light.ground = shown;
    }

    /// The base height map (painted or imported) under the relief generators.
    pub fn height_map(&self) -> Option<&HeightMap> {
        self.doc.height_map.as_deref()
    }

    /// The profile's vector paths.
    pub fn paths(&self) -> &[profile_painter::ProfilePath] {
        self.doc.canvas.paths()
    }

    /// The painted pixel layer under the paths.
    pub fn pixels(&self) -> &Profile {
        self.doc.canvas.pixels()
    }

    /// The project as it would be saved now.
    pub fn current_project(&self) -> Project {
        Project {
            profile: self.doc.canvas.pixels().clone(),
            paths: self.doc.canvas.paths().to_vec(),
            height_map: self.doc.height_map.as_deref().cloned(),
            camera: self.view.orbit.camera(),
            ..self.doc.project.clone()
        }
    }

    /// The generation of the newest finished bake (0 before the first).
    pub fn baked_generation(&self) -> u64 {
        self.bake.maps.as_ref().map_or(0, |(generation, _)| *generation)
    }

    /// The generation of the newest requested bake.
    pub fn requested_generation(&self) -> u64 {
        self.bake.generation
    }

    /// Where the whole profile was last drawn (points), for driving it with pointer events.
    pub fn canvas_rect(&self) -> Option<egui::Rect> {
        self.view.panel.profile_rect()
    }

    /// The file the project is saved to.
    pub fn path(&self) -> Option<&std::path::Path> {
        self.doc.path.as_deref()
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
        self.files.export_job.is_some()
    }

    /// Whether a modal question (unsaved changes, dropped PNG, new size, recovery) is open.
    pub fn asks(&self) -> bool {
        self.files.guarded.is_some()
            || self.files.dropped_png.is_some()
            || self.files.new_size.is_some()
            || self.files.recovery_offer.is_some()
    }

    /// The newest frame-cost measurement (an error says why the frame could not be measured).
    pub fn frame_cost(&self) -> Option<Result<measure::FrameCost, String>> {
        self.view.meter.latest.clone()
    }

    /// Sets File → Render image…'s size, pixels.
    pub fn set_render_size(&mut self, size: [u32; 2]) {
        self.files.render_size = size;
    }

    /// The 3-D view's camera.
    pub fn view_camera(&self) -> renderer::Camera {
        self.view.orbit.camera()
    }

    /// The variant parameters now.
    pub fn params(&self) -> Params {
        self.doc.project.params
    }

    /// Where the 3-D viewport was last drawn (points).
    pub fn viewport_rect(&self) -> Option<egui::Rect> {
        self.view.viewport_rect
    }

    /// The canvas zoom, screen points per texel (`None` while the profile is fitted).
    pub fn canvas_zoom(&self) -> Option<f32> {
        self.view.panel.zoom()
    }

    /// Whether an overlay image of the newest bake is ready to draw.
    pub fn has_overlay(&self) -> bool {
        self.view.overlay_texture.is_some()
    }

    /// Selects a tool (as its shortcut does).
    pub fn select_tool(&mut self, tool: Tool) {
        self.view.panel.tool = tool;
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
        let view = ViewState {
            orbit: OrbitCamera::from_camera(&project.camera),
            resample_side: project.profile.width(),
            panel,
            meter,
            preview: Default::default(),
            lathe: None,
            profile_texture: None,
            reference_texture: None,
            height_texture: None,
            editing_height: false,
            overlay_texture: None,
            profile_dirty: DirtyRect::EMPTY,
            srgb_target,
            turntable: false,
            title: String::new(),
            viewport_rect: None,
        };
        let mut app = Self {
            doc: Document::open(project, path, 0),
            bake: BakePipeline::new(worker),
            view,
            files: FileState::default(),
            status: String::new(),
            prefs,
        };
        app.request_bake();
        app
    }

    /// Starts over on `project` (New, Open).
    fn replace_project(&mut self, project: Project, path: Option<PathBuf>) {
        if let Some(path) = &path {
            files::remember(&mut self.prefs.recent, path);
        }
        self.view.orbit = OrbitCamera::from_camera(&project.camera);
        self.view.resample_side = project.profile.width();
        self.doc = Document::open(project, path, self.doc.revision);
        self.view.profile_texture = None;
        self.view.overlay_texture = None;
        self.bake.restart();
        self.request_bake();
    }

    /// After any change of the profile: the texture, the bake, the modified flag.
    fn profile_changed(&mut self, rect: DirtyRect) {
        if rect.is_empty() {
            return;
        }
        self.view.profile_dirty = self.view.profile_dirty.union(rect);
        self.bake.unbaked = self.bake.unbaked.union(rect);
        self.doc.edits_since_save += 1;
        self.doc.revision += 1;
        self.request_bake();
    }

    fn undo(&mut self) {
        if self.view.editing_height {
            if self.height_canvas().undo().is_some() {
                self.height_changed();
            }
        } else if let Some(rect) = self.doc.canvas.undo() {
            self.profile_changed(rect);
        }
    }

    fn redo(&mut self) {
        if self.view.editing_height {
            if self.height_canvas().redo().is_some() {
                self.height_changed();
            }
        } else if let Some(rect) = self.doc.canvas.redo() {
            self.profile_changed(rect);
        }
    }

    fn apply(&mut self, op: &PaintOp) {
        let rect = self.doc.canvas.apply(op);
        self.profile_changed(rect);
    }

    fn resample(&mut self, width: u32) {
        // The pixel layer: the paths are rasterized afresh at the new size.
        let profile = self.doc.canvas.pixels();
        let height =
            ((profile.height() as u64 * width as u64) as f64 / profile.width() as f64).round().max(1.0);
        match profile_painter::resample::resample(profile, width, height as u32) {
            Ok(resampled) => {
                let (w, h) = (resampled.width(), resampled.height());
                let same = w == profile.width() && h == profile.height();
                let rect = self.doc.canvas.replace(resampled);
                self.view.profile_texture = None;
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

    /// The profile as black ink whose alpha is the coverage (the canvas draws it over white and
    /// the reference image), the `rect` part of it.
    fn profile_image(&self, rect: DirtyRect) -> egui::ColorImage {
        let profile = self.doc.canvas.profile();
        let mut ink = Vec::with_capacity((rect.width() * rect.height()) as usize);
        for row in rect.y0..rect.y1 {
            let start = profile.index(rect.x0, row);
            let line = &profile.coverage()[start..start + rect.width() as usize];
            ink.extend(line.iter().map(|&c| egui::Color32::from_black_alpha((c >> 8) as u8)));
        }
        egui::ColorImage::new([rect.width() as usize, rect.height() as usize], ink)
    }

    /// Brings the profile texture up to date, uploading only the changed pixels.
    fn update_profile_texture(&mut self, ctx: &egui::Context) -> egui::TextureHandle {
        let profile = self.doc.canvas.profile();
        let full = DirtyRect::full(profile.width(), profile.height());
        let size_matches = self
            .view
            .profile_texture
            .as_ref()
            .is_some_and(|t| t.size() == [full.width() as usize, full.height() as usize]);
        if !size_matches {
            let image = self.profile_image(full);
            self.view.profile_texture =
                Some(ctx.load_texture("profile", image, egui::TextureOptions::NEAREST));
        } else if !self.view.profile_dirty.is_empty() {
            let rect = self.view.profile_dirty;
            let image = self.profile_image(rect);
            if let Some(texture) = &mut self.view.profile_texture {
                texture.set_partial(
                    [rect.x0 as usize, rect.y0 as usize],
                    image,
                    egui::TextureOptions::NEAREST,
                );
            }
        }
        self.view.profile_dirty = DirtyRect::EMPTY;
        self.view.profile_texture.clone().expect("made above")
    }

    fn title(&self) -> String {
        let name = self
            .doc
            .path
            .as_deref()
            .and_then(|p| p.file_name())
            .map_or("untitled".into(), |n| n.to_string_lossy().into_owned());
        format!("{}{name} — revbump", if self.is_modified() { "* " } else { "" })
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        for result in self.bake.worker.finished() {
            self.receive(ui.ctx(), result);
        }
        self.poll_dialog();
        if self.poll_export() {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.handle_dropped_files(ui);
        if ui.ctx().input(|i| i.viewport().close_requested()) && !self.files.quit_confirmed {
            if self.is_modified() {
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.files.guarded = Some(FileAction::Quit);
            } else {
                self.files.quit_confirmed = true;
            }
        }
        if self.files.quit_confirmed {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        let title = self.title();
        if title != self.view.title {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.view.title = title;
        }
        if !self.asks() {
            self.shortcuts(ui);
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::Panel::left("parameters").show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                let change = parameters::parameters_ui(ui, &mut self.doc.project);
                if change.render {
                    self.doc.revision += 1;
                }
                if change.relief {
                    if self.doc.project.params.bump == 0.0 && !self.doc.project.relief.is_empty() {
                        // A relief with no bump scale would not show.
                        self.doc.project.params.bump = 0.01;
                    }
                    self.doc.refresh_relief();
                    self.doc.edits_since_save += 1;
                }
                if change.rebake || change.relief {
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
        self.prefs.tool = self.view.panel.tool;
        self.prefs.overlay = self.view.panel.overlay;
        self.prefs.brush_radius = self.view.panel.brush.radius;
        self.prefs.brush_hardness = self.view.panel.brush.hardness;
        eframe::set_value(storage, eframe::APP_KEY, &self.prefs);
    }
}
