//! The menu bar, the canvas toolbar and the keyboard shortcuts: every command the editor has,
//! each reachable from a menu or a button and most from a key.

use profile_painter::PathMode;

use super::*;

impl EditorApp {
    pub(super) fn shortcuts(&mut self, ui: &egui::Ui) {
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
            let directory = self.doc.path.as_deref().and_then(std::path::Path::parent);
            self.files.dialog = Some(files::open_dialog(files::DialogKind::SaveAs, directory));
        }
        if pressed(Modifiers::COMMAND, Key::S) {
            self.request(FileAction::Save);
        }
        if pressed(Modifiers::COMMAND, Key::O) {
            let directory = self.doc.path.as_deref().and_then(std::path::Path::parent);
            self.files.dialog = Some(files::open_dialog(files::DialogKind::Open, directory));
        }
        if pressed(Modifiers::COMMAND, Key::N) {
            let profile = self.doc.canvas.profile();
            self.files.new_size = Some([profile.width(), profile.height()]);
        }
        if pressed(Modifiers::COMMAND, Key::Q) {
            self.request(FileAction::Quit);
        }
        if !ui.ctx().egui_wants_keyboard_input() && pressed(Modifiers::SHIFT, Key::F) {
            self.frame_solid();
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
                self.view.panel.tool = *tool;
            }
            match key {
                Key::OpenBracket => {
                    self.view.panel.brush.radius = (self.view.panel.brush.radius / 1.25).max(0.5)
                }
                Key::CloseBracket => {
                    self.view.panel.brush.radius = (self.view.panel.brush.radius * 1.25).min(512.0)
                }
                Key::Home => self.view.panel.fit(),
                _ => {}
            }
        }
    }

    pub(super) fn menu_bar(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu(ui));
            ui.menu_button("Edit", |ui| {
                if ui
                    .add_enabled(self.doc.canvas.undo_len() > 0, egui::Button::new("Undo (Ctrl+Z)"))
                    .clicked()
                {
                    self.undo();
                }
                if ui
                    .add_enabled(self.doc.canvas.redo_len() > 0, egui::Button::new("Redo (Ctrl+Shift+Z)"))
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
                if ui
                    .add_enabled(
                        !self.doc.canvas.paths().is_empty(),
                        egui::Button::new("Convert paths to pixels"),
                    )
                    .clicked()
                {
                    self.convert_paths_to_pixels();
                }
            });
            ui.menu_button("Profile", |ui| {
                ui.label("Map size (profile width, texels)");
                ui.horizontal(|ui| {
                    for side in parameters::MAP_SIDES {
                        ui.selectable_value(&mut self.view.resample_side, side, side.to_string());
                    }
                });
                if ui.button("Resample").clicked() {
                    self.resample(self.view.resample_side);
                }
            });
            ui.menu_button("View", |ui| {
                if ui.button("Fit canvas (Home)").clicked() {
                    self.view.panel.fit();
                }
                if ui.button("Frame solid (Shift+F)").clicked() {
                    self.frame_solid();
                }
                ui.checkbox(&mut self.view.turntable, "Turntable");
                if ui
                    .checkbox(&mut self.doc.project.light.ground, "Ground and shadow")
                    .on_hover_text("The studio ground the solid stands on, with the solid's soft shadow")
                    .changed()
                {
                    self.doc.revision += 1;
                }
                if ui.button("Reset 3-D view").clicked() {
                    self.view.orbit = OrbitCamera::from_camera(&self.doc.project.camera);
                }
            });
        });
    }

    /// The pen tool's row: the selected path's mode, deleting it, converting paths to pixels.
    fn path_toolbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let paths = self.doc.canvas.paths();
            let selected = self.view.panel.pen.selected.filter(|&k| k < paths.len());
            if let Some(index) = selected {
                let mut mode = paths[index].mode;
                ui.label(format!("path {} of {}:", index + 1, paths.len()));
                ui.selectable_value(&mut mode, PathMode::Add, "adds");
                ui.selectable_value(&mut mode, PathMode::Cut, "cuts");
                if mode != paths[index].mode {
                    let mut paths = paths.to_vec();
                    paths[index].mode = mode;
                    let rect = self.doc.canvas.set_paths(paths);
                    self.profile_changed(rect);
                }
                if ui.button("Delete path").on_hover_text("Delete (Del)").clicked() {
                    let mut paths = self.doc.canvas.paths().to_vec();
                    paths.remove(index);
                    self.view.panel.pen.selected = None;
                    let rect = self.doc.canvas.set_paths(paths);
                    self.profile_changed(rect);
                }
            } else {
                ui.label(format!(
                    "{} paths · click: corner · drag: smooth · first node or Enter: close",
                    paths.len()
                ));
            }
            let any = !self.doc.canvas.paths().is_empty();
            if ui
                .add_enabled(any, egui::Button::new("Convert paths to pixels"))
                .on_hover_text(
                    "Paint every path into the pixels (the profile stays as it is) to paint over it",
                )
                .clicked()
            {
                self.convert_paths_to_pixels();
            }
        });
    }

    pub(super) fn convert_paths_to_pixels(&mut self) {
        self.view.panel.pen.selected = None;
        let rect = self.doc.canvas.paths_to_pixels();
        self.profile_changed(rect);
    }

    pub(super) fn canvas_toolbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for (tool, label, _) in Tool::ALL {
                ui.selectable_value(&mut self.view.panel.tool, tool, label);
            }
        });
        ui.horizontal_wrapped(|ui| {
            let brush = &mut self.view.panel.brush;
            ui.add(egui::Slider::new(&mut brush.radius, 0.5..=256.0).logarithmic(true).text("size"))
                .on_hover_text("Brush radius in texels ([ and ] change it)");
            ui.add(egui::Slider::new(&mut brush.hardness, 0.0..=1.0).text("hardness"));
            ui.checkbox(&mut self.view.panel.shapes_erase, "shapes erase").on_hover_text(
                "Line, rectangle, ellipse, fill and new paths remove instead of add (Alt inverts)",
            );
        });
        if self.view.panel.tool == Tool::Pen {
            self.path_toolbar(ui);
        }
        self.reference_toolbar(ui);
        ui.horizontal(|ui| {
            let before = self.view.panel.overlay;
            egui::ComboBox::from_label("overlay")
                .selected_text(format!("{:?}", self.view.panel.overlay))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.view.panel.overlay, Overlay::None, "None");
                    ui.selectable_value(&mut self.view.panel.overlay, Overlay::Distance, "Distance");
                    ui.selectable_value(&mut self.view.panel.overlay, Overlay::Gradient, "Gradient");
                });
            if self.view.panel.overlay != before && self.view.panel.overlay != Overlay::None {
                self.view.overlay_texture = None;
                self.request_bake();
            }
            if ui.button("Undo").clicked() {
                self.undo();
            }
            if ui.button("Redo").clicked() {
                self.redo();
            }
            if ui.button("Fit").clicked() {
                self.view.panel.fit();
            }
            if let Some(zoom) = self.view.panel.zoom() {
                ui.label(format!("{:.0} %", zoom * 100.0));
            }
        });
    }
}
