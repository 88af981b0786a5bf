//! Files: New, Open, Save, Save As, recent files, importing a profile or height map from PNG,
//! drag and drop, and the unsaved-changes guard in front of everything that would drop work.
//!
//! Native file dialogs (rfd) run on their own thread so the window keeps drawing while one is
//! open; their answer arrives as a [`FileAction`] on a later frame.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};

use profile_painter::{HeightMap, Profile};
use projects::Project;

use super::EditorApp;

/// Most recent files remembered.
pub const MAX_RECENT: usize = 10;

/// Something the user asked of the file layer.
#[derive(Clone, Debug, PartialEq)]
pub enum FileAction {
    /// A new empty profile of this size (texels).
    New([u32; 2]),
    /// Open this project file.
    Open(PathBuf),
    /// Save to the current file (Save As when there is none).
    Save,
    /// Save to this file and make it the current one.
    SaveAs(PathBuf),
    /// Replace the profile with this PNG (undoable when the size is the same).
    ImportProfile(PathBuf),
    /// Use this PNG as the micro-relief height map.
    LoadHeightMap(PathBuf),
    /// Show this PNG or JPEG under the canvas, to trace.
    ImportReference(PathBuf),
    /// Export maps, shape box, shaders and manifest into this folder (`revbump export`).
    Export(PathBuf),
    /// Render the 3-D view's camera at the Render image size into this PNG (the pixels
    /// `revbump render` makes of the same project and camera).
    RenderImage(PathBuf),
    /// Close the window.
    Quit,
}

impl FileAction {
    /// Whether the action would drop the current project (and so asks about unsaved changes).
    fn drops_project(&self) -> bool {
        matches!(self, FileAction::New(_) | FileAction::Open(_) | FileAction::Quit)
    }
}

/// A native dialog that is open, and what its answer will be used for.
pub struct PendingDialog {
    answer: Receiver<Option<PathBuf>>,
    make: fn(PathBuf) -> FileAction,
}

/// The kinds of native dialog.
#[derive(Clone, Copy, Debug)]
pub enum DialogKind {
    /// Pick a project to open.
    Open,
    /// Pick where to save the project.
    SaveAs,
    /// Pick a PNG for the profile.
    ImportProfile,
    /// Pick a PNG for the height map.
    LoadHeightMap,
    /// Pick a picture to trace.
    ImportReference,
    /// Pick the export folder.
    Export,
    /// Pick where to write a rendered image.
    RenderImage,
}

/// Opens a native dialog on its own thread.
pub fn open_dialog(kind: DialogKind, directory: Option<&Path>) -> PendingDialog {
    let (send, answer) = channel();
    let directory = directory.map(Path::to_path_buf);
    let make: fn(PathBuf) -> FileAction = match kind {
        DialogKind::Open => FileAction::Open,
        DialogKind::SaveAs => FileAction::SaveAs,
        DialogKind::ImportProfile => FileAction::ImportProfile,
        DialogKind::LoadHeightMap => FileAction::LoadHeightMap,
        DialogKind::ImportReference => FileAction::ImportReference,
        DialogKind::Export => FileAction::Export,
        DialogKind::RenderImage => FileAction::RenderImage,
    };
    std::thread::spawn(move || {
        let mut dialog = rfd::FileDialog::new();
        if let Some(directory) = directory {
            dialog = dialog.set_directory(directory);
        }
        let path = match kind {
            DialogKind::Open => dialog.add_filter("revbump project", &["revbump"]).pick_file(),
            DialogKind::SaveAs => dialog
                .add_filter("revbump project", &["revbump"])
                .set_file_name("untitled.revbump")
                .save_file()
                .map(|path| if path.extension().is_none() { path.with_extension("revbump") } else { path }),
            DialogKind::ImportProfile | DialogKind::LoadHeightMap => {
                dialog.add_filter("PNG image", &["png"]).pick_file()
            }
            DialogKind::ImportReference => {
                dialog.add_filter("PNG or JPEG image", &["png", "jpg", "jpeg"]).pick_file()
            }
            DialogKind::Export => dialog.set_title("Export for engines into…").pick_folder(),
            DialogKind::RenderImage => dialog
                .add_filter("PNG image", &["png"])
                .set_file_name("render.png")
                .save_file()
                .map(|path| if path.extension().is_none() { path.with_extension("png") } else { path }),
        };
        let _ = send.send(path);
    });
    PendingDialog { answer, make }
}

impl PendingDialog {
    /// The dialog's answer once it is closed: `Some(None)` when it was cancelled.
    pub fn poll(&self) -> Option<Option<FileAction>> {
        match self.answer.try_recv() {
            Ok(path) => Some(path.map(self.make)),
            Err(std::sync::mpsc::TryRecvError::Empty) => None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => Some(None),
        }
    }
}

/// Puts `path` first in `recent`, without duplicates, at most [`MAX_RECENT`].
pub fn remember(recent: &mut Vec<PathBuf>, path: &Path) {
    recent.retain(|p| p != path);
    recent.insert(0, path.to_path_buf());
    recent.truncate(MAX_RECENT);
}

impl EditorApp {
    /// Runs `action`, first asking about unsaved changes when it would drop them.
    pub fn request(&mut self, action: FileAction) {
        if action.drops_project() && self.is_modified() {
            self.files.guarded = Some(action);
            return;
        }
        self.perform(action);
    }

    /// Whether the project differs from the file it was opened from or last saved to.
    pub fn is_modified(&self) -> bool {
        self.doc.edits_since_save > 0
            || (
                self.doc.project.params,
                self.doc.project.light,
                self.doc.project.quality,
                self.doc.project.material,
            ) != self.doc.saved_settings
            || self.doc.project.real_height_m != self.doc.saved_real_height_m
    }

    fn perform(&mut self, action: FileAction) {
        let result = match action {
            FileAction::New(size) => {
                Profile::new(size[0], size[1]).map_err(anyhow::Error::from).map(|profile| {
                    self.replace_project(Project::new(profile, None), None);
                    format!("new {} × {} profile", size[0], size[1])
                })
            }
            FileAction::Open(path) => projects::load(&path).map_err(anyhow::Error::from).map(|project| {
                self.replace_project(project, Some(path.clone()));
                format!("opened {}", path.display())
            }),
            FileAction::Save => match self.doc.path.clone() {
                Some(path) => self.save_to(&path),
                None => {
                    self.files.dialog = Some(open_dialog(DialogKind::SaveAs, None));
                    return;
                }
            },
            FileAction::SaveAs(path) => self.save_to(&path),
            FileAction::ImportProfile(path) => {
                read(&path).and_then(|bytes| Ok(Profile::from_image_bytes(&bytes)?)).map(|profile| {
                    let size = (profile.width(), profile.height());
                    self.doc.canvas.replace(profile);
                    self.profile_changed(profile_painter::DirtyRect::full(size.0, size.1));
                    format!("imported the profile {} ({} × {})", path.display(), size.0, size.1)
                })
            }
            FileAction::LoadHeightMap(path) => {
                read(&path).and_then(|bytes| Ok(HeightMap::from_image_bytes(&bytes)?)).map(|height_map| {
                    let size = (height_map.width(), height_map.height());
                    self.doc.height_map = Some(Arc::new(height_map));
                    self.doc.height_canvas = None;
                    self.doc.refresh_relief();
                    self.doc.edits_since_save += 1;
                    self.request_bake();
                    format!("height map {} ({} × {})", path.display(), size.0, size.1)
                })
            }
            FileAction::ImportReference(path) => read(&path)
                .and_then(|bytes| self.import_reference(&bytes))
                .map(|(w, h)| format!("reference image {} ({w} × {h}) under the canvas", path.display())),
            FileAction::Export(directory) => {
                self.start_export(directory);
                return;
            }
            FileAction::RenderImage(path) => {
                self.start_render_image(path);
                return;
            }
            FileAction::Quit => {
                self.files.quit_confirmed = true;
                return;
            }
        };
        self.status = match result {
            Ok(message) => message,
            Err(error) => format!("{error:#}"),
        };
    }

    fn save_to(&mut self, path: &Path) -> anyhow::Result<String> {
        let project = self.current_project();
        projects::save(&project, path)?;
        // The work is safe in the file now: its recovery slot (and the untitled one) go.
        self.files.autosave.clear(self.doc.path.as_deref());
        self.files.autosave.clear(Some(path));
        self.doc.path = Some(path.to_path_buf());
        self.doc.edits_since_save = 0;
        self.doc.saved_settings = (project.params, project.light, project.quality, project.material);
        self.doc.saved_real_height_m = project.real_height_m;
        remember(&mut self.prefs.recent, path);
        Ok(format!("saved {}", path.display()))
    }

    /// Drops dropped files on the right action: projects open, PNGs ask what they are for.
    pub(super) fn handle_dropped_files(&mut self, ui: &egui::Ui) {
        let dropped: Vec<PathBuf> =
            ui.input(|i| i.raw.dropped_files.iter().map(|file| file.path().to_path_buf()).collect());
        for path in dropped {
            let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
            match extension.as_deref() {
                Some("revbump") => self.request(FileAction::Open(path)),
                Some("png") => self.files.dropped_png = Some(path),
                _ => self.status = format!("cannot open {}: not a .revbump project or a PNG", path.display()),
            }
        }
    }

    /// The modal windows: unsaved changes, what a dropped PNG is for, the size of a new profile.
    pub(super) fn file_modals(&mut self, ui: &egui::Ui) {
        if let Some(action) = self.files.guarded.clone() {
            let modal = egui::Modal::new(egui::Id::unique("unsaved changes")).show(ui.ctx(), |ui| {
                ui.heading("Unsaved changes");
                ui.label("The project has changes that are not saved.");
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        return Some(true);
                    }
                    if ui.button("Discard changes").clicked() {
                        return Some(false);
                    }
                    if ui.button("Cancel").clicked() {
                        self.files.guarded = None;
                    }
                    None
                })
                .inner
            });
            if modal.should_close() {
                self.files.guarded = None;
            }
            match modal.inner {
                Some(true) => {
                    self.files.guarded = None;
                    self.perform(FileAction::Save);
                    if !self.is_modified() {
                        self.perform(action);
                    }
                }
                Some(false) => {
                    self.files.guarded = None;
                    self.files.autosave.clear(self.doc.path.as_deref());
                    self.perform(action);
                }
                None => {}
            }
        }
        if let Some(path) = self.files.dropped_png.clone() {
            let modal = egui::Modal::new(egui::Id::unique("dropped png")).show(ui.ctx(), |ui| {
                ui.label(format!("Use {} as", path.display()));
                ui.horizontal(|ui| {
                    if ui.button("Profile").clicked() {
                        return Some(FileAction::ImportProfile(path.clone()));
                    }
                    if ui.button("Height map").clicked() {
                        return Some(FileAction::LoadHeightMap(path.clone()));
                    }
                    if ui.button("Cancel").clicked() {
                        self.files.dropped_png = None;
                    }
                    None
                })
                .inner
            });
            if modal.should_close() {
                self.files.dropped_png = None;
            }
            if let Some(action) = modal.inner {
                self.files.dropped_png = None;
                self.request(action);
            }
        }
        if let Some(mut size) = self.files.new_size {
            let modal = egui::Modal::new(egui::Id::unique("new profile")).show(ui.ctx(), |ui| {
                ui.heading("New profile");
                ui.horizontal(|ui| {
                    ui.label("width");
                    ui.add(egui::DragValue::new(&mut size[0]).range(1..=profile_painter::MAX_SIDE));
                    ui.label("height");
                    ui.add(egui::DragValue::new(&mut size[1]).range(1..=profile_painter::MAX_SIDE));
                    ui.label("texels");
                });
                ui.horizontal(|ui| {
                    let create = ui.button("Create").clicked();
                    if ui.button("Cancel").clicked() {
                        self.files.new_size = None;
                    }
                    create
                })
                .inner
            });
            if self.files.new_size.is_some() {
                self.files.new_size = Some(size);
            }
            if modal.should_close() {
                self.files.new_size = None;
            }
            if modal.inner {
                self.files.new_size = None;
                self.request(FileAction::New(size));
            }
        }
    }

    /// The File menu.
    pub(super) fn file_menu(&mut self, ui: &mut egui::Ui) {
        let directory = self.doc.path.as_deref().and_then(Path::parent).map(Path::to_path_buf);
        if ui.button("New…").clicked() {
            let profile = self.doc.canvas.profile();
            self.files.new_size = Some([profile.width(), profile.height()]);
        }
        if ui.button("Open…").clicked() {
            self.files.dialog = Some(open_dialog(DialogKind::Open, directory.as_deref()));
        }
        ui.menu_button("Open recent", |ui| {
            if self.prefs.recent.is_empty() {
                ui.label("(none)");
            }
            for path in self.prefs.recent.clone() {
                if ui.button(path.display().to_string()).clicked() {
                    self.request(FileAction::Open(path));
                }
            }
        });
        ui.separator();
        if ui.button("Save (Ctrl+S)").clicked() {
            self.request(FileAction::Save);
        }
        if ui.button("Save As… (Ctrl+Shift+S)").clicked() {
            self.files.dialog = Some(open_dialog(DialogKind::SaveAs, directory.as_deref()));
        }
        ui.separator();
        if ui.button("Import profile PNG…").clicked() {
            self.files.dialog = Some(open_dialog(DialogKind::ImportProfile, directory.as_deref()));
        }
        if ui.button("Load height map PNG…").clicked() {
            self.files.dialog = Some(open_dialog(DialogKind::LoadHeightMap, directory.as_deref()));
        }
        if ui
            .button("Import reference image…")
            .on_hover_text("A PNG or JPEG under the canvas, to trace")
            .clicked()
        {
            self.files.dialog = Some(open_dialog(DialogKind::ImportReference, directory.as_deref()));
        }
        if ui.add_enabled(self.doc.height_map.is_some(), egui::Button::new("Remove height map")).clicked() {
            self.doc.height_map = None;
            self.doc.height_canvas = None;
            self.doc.refresh_relief();
            self.doc.edits_since_save += 1;
            self.request_bake();
        }
        ui.separator();
        let exporting = self.files.export_job.is_some();
        if ui.add_enabled(!exporting, egui::Button::new("Export for engines…")).clicked() {
            self.files.dialog = Some(open_dialog(DialogKind::Export, directory.as_deref()));
        }
        ui.horizontal(|ui| {
            if ui.add_enabled(!exporting, egui::Button::new("Render image…")).clicked() {
                self.files.dialog = Some(open_dialog(DialogKind::RenderImage, directory.as_deref()));
            }
            let largest = crate::render_cmd::MAX_IMAGE_SIDE;
            ui.add(egui::DragValue::new(&mut self.files.render_size[0]).range(1..=largest).suffix(" px"));
            ui.label("×");
            ui.add(egui::DragValue::new(&mut self.files.render_size[1]).range(1..=largest).suffix(" px"));
        });
        ui.separator();
        if ui.button("Quit (Ctrl+Q)").clicked() {
            self.request(FileAction::Quit);
        }
    }

    /// Picks up the answer of an open native dialog.
    pub(super) fn poll_dialog(&mut self) {
        if let Some(answer) = self.files.dialog.as_ref().and_then(PendingDialog::poll) {
            self.files.dialog = None;
            if let Some(action) = answer {
                self.request(action);
            }
        }
    }
}

/// An export running on its own thread: its stage messages, then its result.
pub enum ExportMessage {
    /// The stage it is in.
    Stage(String),
    /// Done: the summary, or the error.
    Done(Result<String, String>),
}

impl EditorApp {
    /// Exports the project as it is now into `directory`, on a thread; progress and the result
    /// show in the status bar.
    pub fn start_export(&mut self, directory: PathBuf) {
        let project = self.current_project();
        let name = self
            .doc
            .path
            .as_deref()
            .and_then(Path::file_name)
            .map_or("untitled".into(), |n| n.to_string_lossy().into_owned());
        let (send, receive) = channel();
        self.files.export_job = Some(receive);
        std::thread::spawn(move || {
            let result = projects::export::export_project(&project, &name, &directory, &mut |stage| {
                let _ = send.send(ExportMessage::Stage(stage.to_owned()));
            })
            .map(|files| {
                let bytes: usize = files.iter().map(|f| f.bytes).sum();
                format!("exported {} files ({bytes} bytes) into {}", files.len(), directory.display())
            })
            .map_err(|error| format!("export failed: {error}"));
            let _ = send.send(ExportMessage::Done(result));
        });
    }

    /// Renders the project as it is now through the 3-D view's camera at `render_size` into
    /// the PNG `path`, on a thread, as `revbump render` does (the same bake, renderer and
    /// encoder); progress and the result show in the status bar.
    pub fn start_render_image(&mut self, path: PathBuf) {
        let project = self.current_project();
        let camera = self.view.orbit.camera();
        let size = self.files.render_size;
        let (send, receive) = channel();
        self.files.export_job = Some(receive);
        std::thread::spawn(move || {
            let _ = send.send(ExportMessage::Stage(format!("rendering {} × {}", size[0], size[1])));
            let result = crate::render_cmd::render_to_png(&project, camera, size, &path)
                .map(|summary| format!("rendered {} ({summary})", path.display()))
                .map_err(|error| format!("render failed: {error:#}"));
            let _ = send.send(ExportMessage::Done(result));
        });
    }

    /// Picks up an export's progress; returns whether it is still running.
    pub(super) fn poll_export(&mut self) -> bool {
        let Some(job) = &self.files.export_job else { return false };
        let mut finished = false;
        for message in job.try_iter() {
            match message {
                ExportMessage::Stage(stage) => self.status = format!("exporting: {stage}…"),
                ExportMessage::Done(result) => {
                    self.status = result.unwrap_or_else(|error| error);
                    finished = true;
                }
            }
        }
        if finished {
            self.files.export_job = None;
        }
        !finished
    }
}

fn read(path: &Path) -> anyhow::Result<Vec<u8>> {
    std::fs::read(path).map_err(|error| anyhow::anyhow!("cannot read {}: {error}", path.display()))
}
