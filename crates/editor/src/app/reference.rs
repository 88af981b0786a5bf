//! The reference image under the canvas: its texture, File → Import reference image…, and the
//! toolbar row that places it (position, width, opacity) or removes it.

use projects::ReferenceImage;

use super::*;

/// Where and how the canvas draws the reference image.
#[derive(Clone)]
pub(super) struct ReferenceLayer {
    pub(super) texture: egui::TextureHandle,
    /// Top-left and bottom-right corners, texels of the profile.
    pub(super) texels: [[f32; 2]; 2],
    pub(super) opacity: f32,
}

impl EditorApp {
    /// The reference image as the canvas draws it (its texture made when the picture changes).
    pub(super) fn reference_layer(&mut self, ctx: &egui::Context) -> Option<ReferenceLayer> {
        let Some(reference) = &self.doc.project.reference else {
            self.view.reference_texture = None;
            return None;
        };
        let stale =
            !matches!(&self.view.reference_texture, Some((image, _)) if Arc::ptr_eq(image, &reference.image));
        if stale {
            let image = &reference.image;
            let size = [image.width() as usize, image.height() as usize];
            let colour = egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw());
            let texture = ctx.load_texture("reference image", colour, egui::TextureOptions::LINEAR);
            self.view.reference_texture = Some((reference.image.clone(), texture));
        }
        let texture = self.view.reference_texture.as_ref()?.1.clone();
        let texels_per_unit = self.doc.canvas.profile().width() as f32;
        let [x, y] = reference.origin.map(|v| v * texels_per_unit);
        let (w, h) = (reference.width * texels_per_unit, reference.height() * texels_per_unit);
        Some(ReferenceLayer { texture, texels: [[x, y], [x + w, y + h]], opacity: reference.opacity })
    }

    /// Uses the picture at `bytes` as the reference image, keeping the placement of the one it
    /// replaces.
    pub(super) fn import_reference(&mut self, bytes: &[u8]) -> anyhow::Result<(u32, u32)> {
        let mut reference = ReferenceImage::from_image_bytes(bytes)?;
        if let Some(old) = &self.doc.project.reference {
            (reference.origin, reference.width, reference.opacity) = (old.origin, old.width, old.opacity);
        }
        let size = reference.image.dimensions();
        self.doc.project.reference = Some(reference);
        self.doc.edits_since_save += 1;
        self.doc.revision += 1;
        Ok(size)
    }

    /// The canvas toolbar's reference row: position and width (widths of the profile),
    /// opacity, Remove.
    pub(super) fn reference_toolbar(&mut self, ui: &mut egui::Ui) {
        let Some(reference) = &mut self.doc.project.reference else {
            self.view.panel.moving_reference = false;
            return;
        };
        let before = (reference.origin, reference.width, reference.opacity);
        let mut remove = false;
        ui.horizontal_wrapped(|ui| {
            ui.label("reference");
            ui.toggle_value(&mut self.view.panel.moving_reference, "move")
                .on_hover_text("Drag on the canvas to move the picture (the tools rest meanwhile)");
            ui.add(egui::Slider::new(&mut reference.opacity, 0.0..=1.0).text("opacity"));
            ui.add(egui::DragValue::new(&mut reference.origin[0]).speed(0.002).prefix("x "));
            ui.add(egui::DragValue::new(&mut reference.origin[1]).speed(0.002).prefix("y "));
            ui.add(
                egui::DragValue::new(&mut reference.width).speed(0.002).range(0.001..=100.0).prefix("width "),
            )
            .on_hover_text("In widths of the profile; the height follows the picture's aspect");
            remove = ui.button("Remove").clicked();
        });
        if remove {
            self.doc.project.reference = None;
        }
        let after = self.doc.project.reference.as_ref().map(|r| (r.origin, r.width, r.opacity));
        if after != Some(before) {
            self.doc.edits_since_save += 1;
            self.doc.revision += 1;
        }
    }
}
