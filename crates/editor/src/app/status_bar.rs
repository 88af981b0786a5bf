//! The status bar: bake time, the measured frame cost and steps, the triangles drawn against
//! the equivalent lathe mesh, undo depth, the modified flag and the last file action.

use super::*;

impl EditorApp {
    pub(super) fn status_ui(&self, ui: &mut egui::Ui) {
        // One line that never wraps, so the panels above do not jump as numbers arrive.
        ui.horizontal(|ui| {
            ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Truncate);
            let profile = self.doc.canvas.profile();
            ui.label(format!("profile {} × {}", profile.width(), profile.height()));
            ui.separator();
            ui.label(format!("bake {:.0} ms", self.bake.bake_ms));
            ui.separator();
            match &self.view.meter.latest {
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
            let copies = self.doc.project.params.repeat[0] as u64 * self.doc.project.params.repeat[1] as u64;
            // One hull holds every copy of the grid.
            let boxes = format!("{} triangles", renderer::hull::HULL_TRIANGLES);
            match self.view.lathe {
                Some(lathe) => ui.label(format!(
                    "{boxes} (lathe mesh at ½-texel error: {}, {} × {})",
                    lathe.triangles * copies,
                    lathe.segments_around,
                    lathe.profile_segments
                )),
                None => ui.label(boxes),
            };
            ui.separator();
            ui.label(format!("undo {}", self.doc.canvas.undo_len()));
            if self.is_modified() {
                ui.label("modified (unsaved)");
            }
            if !self.status.is_empty() {
                ui.separator();
                ui.label(&self.status);
            }
        });
    }
}
