//! The two central panels: the profile canvas and the live 3-D viewport (its GPU side is
//! `viewport.rs`).

use super::*;

/// View → Turntable's period, seconds.
const TURNTABLE_PERIOD_S: f32 = 12.0;

impl EditorApp {
    /// Frame (Shift+F): the 3-D view turned the same way, aimed and moved to show the whole
    /// solid of the current parameters ([`renderer::Camera::fitted`]).
    pub(super) fn frame_solid(&mut self) {
        let Some((generation, maps)) = self.bake.maps.clone() else { return };
        let params = self.doc.project.params;
        if params.validate().is_err() {
            return;
        }
        let shape_box = self.bake.shape_box_of(generation, &maps, params);
        let aspect = self.view.viewport_rect.map_or(1.0, |rect| rect.width() / rect.height().max(1.0));
        let fitted = self.view.orbit.camera().fitted(&shape_box, aspect);
        if fitted.validate().is_ok() {
            self.view.orbit = OrbitCamera::from_camera(&fitted);
        }
    }

    /// The canvas rulers for the project's real height (`None` while unitless or empty).
    fn ruler(&self) -> Option<canvas_panel::Ruler> {
        let height_m = self.doc.project.real_height_m?;
        // The canvas' profile: the project's is the one last opened or saved.
        let profile = self.doc.canvas.profile();
        let params = &self.doc.project.params;
        let (_, y_bot) = profile.y_extent()?;
        let e = params.extension;
        let texels_per_unit = profile.width() as f32;
        let metres_per_texel = projects::metres_per_unit(profile, params, height_m)? / texels_per_unit;
        // Object y of row r's top edge: (height − r) / W, so y_bot − e sits at this row.
        let zero_row = profile.height() as f32 - (y_bot - e) * texels_per_unit;
        (metres_per_texel.is_finite() && metres_per_texel > 0.0)
            .then_some(canvas_panel::Ruler { metres_per_texel, zero_row })
    }

    pub(super) fn canvas_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.view.editing_height, false, "Paint profile")
                .on_hover_text("Paint the base profile (r to the right, y up)");
            ui.selectable_value(&mut self.view.editing_height, true, "Paint height map").on_hover_text(
                "Paint the micro-relief: u around the axis to the right, v down the profile, white = high",
            );
        });
        self.canvas_toolbar(ui);
        if self.view.editing_height {
            self.height_canvas_ui(ui);
            return;
        }
        let texture = self.update_profile_texture(ui.ctx());
        let was_stroking = self.doc.canvas.stroke_in_progress();
        let overlay = self.view.overlay_texture.clone();
        let layers = canvas_panel::CanvasLayers {
            profile: texture,
            overlay,
            reference: self.reference_layer(ui.ctx()),
            ruler: self.ruler(),
        };
        let edit = self.view.panel.ui(ui, &mut self.doc.canvas, &layers);
        if let (Some(moved), Some(reference)) = (edit.reference_moved, &mut self.doc.project.reference) {
            let texels_per_unit = self.doc.canvas.profile().width() as f32;
            reference.origin[0] += moved.x / texels_per_unit;
            reference.origin[1] += moved.y / texels_per_unit;
            self.doc.edits_since_save += 1;
            self.doc.revision += 1;
        }
        if !edit.changed.is_empty() {
            self.profile_changed(edit.changed);
        } else if was_stroking && !edit.stroking {
            // The stroke ended: one more bake with the lathe estimate.
            self.request_bake();
        }
    }

    pub(super) fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::drag());
        self.view.viewport_rect = Some(rect);
        self.view.orbit.handle(ui, &response);
        if self.view.turntable {
            // A turn every 12 seconds, whatever the frame rate.
            let dt = ui.input(|i| i.stable_dt).min(0.1);
            self.view.orbit.yaw += dt * std::f32::consts::TAU / TURNTABLE_PERIOD_S;
            ui.ctx().request_repaint();
        }
        ui.painter().rect_filled(rect, 0.0, egui::Color32::from_rgb(38, 40, 46));
        let Some((generation, maps)) = self.bake.maps.clone() else { return };
        let ppp = ui.ctx().pixels_per_point();
        let size =
            [(rect.width() * ppp).round().max(1.0) as u32, (rect.height() * ppp).round().max(1.0) as u32];
        let camera = self.view.orbit.camera();
        if camera.validate().is_err() || self.doc.project.params.validate().is_err() {
            return;
        }
        let settings = FrameSettings {
            params: self.doc.project.params,
            camera,
            light: self.doc.project.light,
            material: self.doc.project.material,
            quality: self.doc.project.quality,
            size,
            write_misses: false,
        };
        let shape_box = self.bake.shape_box_of(generation, &maps, self.doc.project.params);
        // Not while painting: a measurement holds the maps, and a patch would then copy them.
        if !self.doc.canvas.stroke_in_progress()
            && self.view.meter.watch(generation, &maps, shape_box, &settings)
        {
            ui.ctx().request_repaint_after(measure::SETTLE);
        }
        let key = preview::ViewKey {
            generation,
            camera,
            params: self.doc.project.params,
            light: self.doc.project.light,
            material: self.doc.project.material,
            quality: self.doc.project.quality,
            size,
        };
        let measured = match &self.view.meter.latest {
            Some(Ok(cost)) => Some((cost.frame_ms, cost.size)),
            _ => None,
        };
        let (now, last_frame_ms) = ui.input(|i| (i.time, i.unstable_dt as f64 * 1e3));
        let (preview_size, refine_in) = self.view.preview.size(key, now, measured, last_frame_ms);
        if let Some(delay) = refine_in {
            ui.ctx().request_repaint_after(delay);
        }
        let gpu_state = (self.bake.ready.clone(), self.bake.upload.clone());
        let callback = ViewportCallback::new(
            gpu_state,
            maps,
            shape_box,
            &settings,
            self.view.srgb_target,
            preview_size,
            self.doc.project.light.ground,
        );
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    }
}
