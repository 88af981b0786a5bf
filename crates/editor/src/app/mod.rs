//! The editor window (first slice): the profile canvas with brush and eraser and undo, the live
//! 3-D viewport, the parameter panel and a status bar. Bakes run on a background thread; the
//! viewport shows the newest finished bake while a stroke is still being drawn.

mod bake_worker;
mod viewport;

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context as _;
use profile_painter::{Brush, Canvas, HeightMap, PaintMode};
use projects::Project;
use renderer::{FrameSettings, Params, RenderMaps};

use bake_worker::{BakeJob, BakeWorker};
use viewport::{OrbitCamera, ViewportCallback, ViewportResources};

/// Opens the editor window on `project` (saved to `path` with Ctrl+S, if given).
pub fn run(project: Project, path: Option<PathBuf>) -> anyhow::Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        anyhow::bail!(
            "the editor needs a display and neither DISPLAY nor WAYLAND_DISPLAY is set (render without one with `revbump render`)"
        );
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("revbump"),
        ..Default::default()
    };
    eframe::run_native(
        "revbump",
        options,
        Box::new(move |creation| Ok(Box::new(EditorApp::from_creation(creation, project, path)?))),
    )
    .map_err(|error| anyhow::anyhow!("the editor window could not open: {error}"))
}

/// The editor's state.
pub struct EditorApp {
    project: Project,
    path: Option<PathBuf>,
    canvas: Canvas,
    height_map: Option<Arc<HeightMap>>,
    brush: Brush,
    mode: PaintMode,
    orbit: OrbitCamera,
    worker: BakeWorker,
    generation: u64,
    maps: Option<(u64, Arc<RenderMaps>)>,
    bake_ms: f64,
    profile_texture: Option<egui::TextureHandle>,
    profile_dirty: bool,
    srgb_target: bool,
    status: String,
    canvas_rect: Option<egui::Rect>,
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
        ViewportResources::install(render_state);
        let srgb = render_state.target_format.is_srgb();
        Ok(Self::new(project, path, &creation.egui_ctx, srgb))
    }

    /// The profile being painted.
    pub fn profile(&self) -> &profile_painter::Profile {
        self.canvas.profile()
    }

    /// The generation of the newest finished bake (0 before the first).
    pub fn baked_generation(&self) -> u64 {
        self.maps.as_ref().map_or(0, |(generation, _)| *generation)
    }

    /// The generation of the newest requested bake.
    pub fn requested_generation(&self) -> u64 {
        self.generation
    }

    /// Where the profile canvas was last drawn (points), for driving it with pointer events.
    pub fn canvas_rect(&self) -> Option<egui::Rect> {
        self.canvas_rect
    }

    fn new(project: Project, path: Option<PathBuf>, ctx: &egui::Context, srgb_target: bool) -> Self {
        let repaint = ctx.clone();
        let worker = BakeWorker::start(move || repaint.request_repaint());
        let orbit = OrbitCamera::from_camera(&project.camera);
        let mut app = Self {
            canvas: Canvas::new(project.profile.clone()),
            height_map: project.height_map.clone().map(Arc::new),
            project,
            path,
            brush: Brush::default(),
            mode: PaintMode::Paint,
            orbit,
            worker,
            generation: 0,
            maps: None,
            bake_ms: 0.0,
            profile_texture: None,
            profile_dirty: true,
            srgb_target,
            status: String::new(),
            canvas_rect: None,
        };
        app.request_bake();
        app
    }

    fn request_bake(&mut self) {
        self.generation += 1;
        self.worker.request(BakeJob {
            generation: self.generation,
            profile: self.canvas.profile().clone(),
            height_map: self.height_map.clone(),
            params: self.project.params,
            precision: self.project.quality.precision,
        });
    }

    fn profile_image(&self) -> egui::ColorImage {
        let profile = self.canvas.profile();
        let grey: Vec<u8> = profile.coverage().iter().map(|&c| 255 - (c >> 8) as u8).collect();
        egui::ColorImage::from_gray([profile.width() as usize, profile.height() as usize], &grey)
    }

    fn save(&mut self) {
        let Some(path) = self.path.clone() else {
            self.status = "no file to save to: open the editor with `revbump edit FILE`".into();
            return;
        };
        self.project.profile = self.canvas.profile().clone();
        self.project.camera = self.orbit.camera();
        self.status = match projects::save(&self.project, &path) {
            Ok(()) => format!("saved {}", path.display()),
            Err(error) => format!("could not save: {error}"),
        };
    }

    fn shortcuts(&mut self, ui: &egui::Ui) {
        let (undo, redo, save, brush, eraser) = ui.input(|i| {
            let command = i.modifiers.command;
            (
                command && !i.modifiers.shift && i.key_pressed(egui::Key::Z),
                command
                    && (i.key_pressed(egui::Key::Y) || (i.modifiers.shift && i.key_pressed(egui::Key::Z))),
                command && i.key_pressed(egui::Key::S),
                !command && i.key_pressed(egui::Key::B),
                !command && i.key_pressed(egui::Key::E),
            )
        });
        if undo && self.canvas.undo().is_some() || redo && self.canvas.redo().is_some() {
            self.profile_dirty = true;
            self.request_bake();
        }
        if save {
            self.save();
        }
        if brush {
            self.mode = PaintMode::Paint;
        }
        if eraser {
            self.mode = PaintMode::Erase;
        }
    }

    fn parameters_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Variant");
        let before = self.project.params;
        ui.horizontal_wrapped(|ui| {
            let keep = |p: &Params| Params {
                bump: p.bump,
                repeat: p.repeat,
                relief_tiles: p.relief_tiles,
                ..Params::default()
            };
            let params = &mut self.project.params;
            if ui.button("Revolution").clicked() {
                *params = keep(params);
            }
            if ui.button("Extended").clicked() {
                *params = Params { extension: 0.05, ..keep(params) };
            }
            if ui.button("Beveled").clicked() {
                *params = Params { bevel: 0.3, ..keep(params) };
            }
            if ui.button("Chamfered").clicked() {
                *params = Params { bevel: 0.6, chamfer: Some(0.1), ..keep(params) };
            }
        });
        let params = &mut self.project.params;
        ui.add(
            egui::Slider::new(&mut params.extension, 0.0..=renderer::scene::MAX_EXTENSION)
                .text("extension e"),
        );
        ui.add(egui::Slider::new(&mut params.bevel, 0.0..=4.0).text("bevel slope b"));
        let mut limited = params.chamfer.is_some();
        ui.checkbox(&mut limited, "chamfer limit");
        if limited {
            let mut c = params.chamfer.unwrap_or(0.1);
            ui.add(egui::Slider::new(&mut c, 0.0..=2.0).text("chamfer depth c"));
            params.chamfer = Some(c);
        } else {
            params.chamfer = None;
        }
        ui.add(egui::Slider::new(&mut params.bump, -0.05..=0.05).text("bump scale a"));
        ui.add(egui::Slider::new(&mut params.repeat[0], 1..=8).text("copies along X"));
        ui.add(egui::Slider::new(&mut params.repeat[1], 1..=8).text("copies along Z"));
        let padding_changed = params.extension != before.extension
            || params.bevel != before.bevel
            || params.chamfer != before.chamfer
            || params.repeat != before.repeat;
        if padding_changed && params.validate().is_ok() {
            self.request_bake();
        }
        ui.separator();
        ui.heading("Quality");
        let quality = &mut self.project.quality;
        ui.add(egui::Slider::new(&mut quality.iterations, 8..=512).text("iterations"));
        ui.add(egui::Slider::new(&mut quality.refinement, 0..=32).text("bisection steps"));
        ui.checkbox(&mut self.project.light.shadows, "soft shadows");
        ui.separator();
        ui.heading("Brush");
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.mode, PaintMode::Paint, "Brush (B)");
            ui.selectable_value(&mut self.mode, PaintMode::Erase, "Eraser (E)");
        });
        ui.add(
            egui::Slider::new(&mut self.brush.radius, 0.5..=128.0).logarithmic(true).text("size (texels)"),
        );
        ui.add(egui::Slider::new(&mut self.brush.hardness, 0.0..=1.0).text("hardness"));
        ui.horizontal(|ui| {
            if ui.button("Undo").clicked() && self.canvas.undo().is_some() {
                self.profile_dirty = true;
                self.request_bake();
            }
            if ui.button("Redo").clicked() && self.canvas.redo().is_some() {
                self.profile_dirty = true;
                self.request_bake();
            }
            if ui.button("Reset view").clicked() {
                self.orbit = OrbitCamera::from_camera(&self.project.camera);
            }
        });
    }

    fn canvas_ui(&mut self, ui: &mut egui::Ui) {
        if self.profile_dirty || self.profile_texture.is_none() {
            let image = self.profile_image();
            match &mut self.profile_texture {
                Some(texture) => texture.set(image, egui::TextureOptions::NEAREST),
                None => {
                    self.profile_texture =
                        Some(ui.ctx().load_texture("profile", image, egui::TextureOptions::NEAREST))
                }
            }
            self.profile_dirty = false;
        }
        let profile = self.canvas.profile();
        let (w, h) = (profile.width() as f32, profile.height() as f32);
        let available = ui.available_size();
        let scale = (available.x / w).min(available.y / h);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(w * scale, h * scale), egui::Sense::drag());
        self.canvas_rect = Some(rect);
        if let Some(texture) = &self.profile_texture {
            ui.painter().image(
                texture.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        let to_texel = |pos: egui::Pos2| [(pos.x - rect.min.x) / scale, (pos.y - rect.min.y) / scale];
        if let Some(pos) = response.interact_pointer_pos() {
            let at = to_texel(pos);
            if response.drag_started() {
                self.canvas.begin_stroke(self.brush, self.mode, at);
                self.profile_dirty = true;
                self.request_bake();
            } else if response.dragged() && self.canvas.stroke_in_progress() {
                self.canvas.stroke_to(at);
                self.profile_dirty = true;
                self.request_bake();
            }
        }
        if response.drag_stopped() && self.canvas.stroke_in_progress() {
            self.canvas.end_stroke();
        }
        if let Some(pos) = response.hover_pos() {
            ui.painter().circle_stroke(
                pos,
                self.brush.radius * scale,
                egui::Stroke::new(1.0, egui::Color32::from_rgb(255, 140, 0)),
            );
        }
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::drag());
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
        let callback = ViewportCallback::new(generation, maps, &settings, rect, ppp, self.srgb_target);
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        if let Some(result) = self.worker.latest() {
            self.bake_ms = result.bake_ms;
            self.maps = result.maps.map(|maps| (result.generation, maps));
        }
        self.shortcuts(ui);
        egui::Panel::bottom("status").show(ui, |ui| {
            ui.horizontal(|ui| {
                let profile = self.canvas.profile();
                ui.label(format!(
                    "profile {} × {}   bake {:.0} ms   12 triangles   undo {}",
                    profile.width(),
                    profile.height(),
                    self.bake_ms,
                    self.canvas.undo_len()
                ));
                ui.label(&self.status);
            });
        });
        egui::Panel::left("parameters").show(ui, |ui| self.parameters_ui(ui));
        egui::Panel::left("canvas").default_size(420.0).show(ui, |ui| self.canvas_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| self.viewport_ui(ui));
    }
}
