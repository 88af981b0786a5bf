//! The modal that offers autosaved work back after a crash.

use super::*;

impl EditorApp {
    /// The offer to recover unsaved work from a previous session, answered by the user.
    pub(super) fn recovery_modal(&mut self, ui: &egui::Ui) {
        let Some(offer) = self.files.recovery_offer.clone() else { return };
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
                self.files.recovery_offer = None;
                match projects::load(&offer.file) {
                    Ok(project) => {
                        let path = self.doc.path.clone();
                        self.replace_project(project, path);
                        // The recovered work is not in the project file yet.
                        self.doc.edits_since_save = 1;
                        self.doc.revision += 1;
                        self.status = "recovered the autosaved work; save it to keep it".into();
                    }
                    Err(error) => self.status = format!("could not recover the autosaved work: {error}"),
                }
            }
            Some(false) => {
                self.files.recovery_offer = None;
                self.files.autosave.clear(self.doc.path.as_deref());
            }
            None => {}
        }
    }
}
