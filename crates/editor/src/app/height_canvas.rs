//! The height-map canvas: the micro-relief painted with the profile's brush and tools, u around
//! the axis to the right, v down the profile (CONTRACT §1), white = high. It paints the base
//! height map under the relief generators and shows what is baked: the base with the
//! generators added.
//!
//! The base is painted on a [`Canvas`] whose 16-bit values are heights (65535 = 1), so brush,
//! eraser, shapes, fill and undo work as on the profile: painting raises towards the brush's
//! opacity, erasing lowers.

use profile_painter::relief::DEFAULT_RELIEF_SIZE;

use super::*;

impl EditorApp {
    /// The height canvas, made from the base height map (or a flat one at the relief size).
    pub(super) fn height_canvas(&mut self) -> &mut Canvas {
        let base = self.doc.height_map.clone();
        self.doc.height_canvas.get_or_insert_with(|| {
            let pixels = match base {
                Some(map) => Profile::from_coverage(map.width(), map.height(), map.values().to_vec()),
                None => Profile::new(DEFAULT_RELIEF_SIZE[0], DEFAULT_RELIEF_SIZE[1]),
            };
            Canvas::new(pixels.expect("a height map's size is a valid profile size"))
        })
    }

    /// After the height canvas changed: its values become the base height map.
    pub(super) fn height_changed(&mut self) {
        let Some(canvas) = &self.doc.height_canvas else { return };
        let painted = canvas.profile();
        let base = HeightMap::from_values(painted.width(), painted.height(), painted.coverage().to_vec())
            .expect("the canvas has a valid size");
        self.doc.height_map = Some(Arc::new(base));
        self.doc.refresh_relief();
        if self.doc.project.params.bump == 0.0 {
            // Painted relief with no bump scale would not show.
            self.doc.project.params.bump = 0.01;
        }
        self.doc.edits_since_save += 1;
        self.doc.revision += 1;
        self.request_bake();
    }

    /// The relief as the height canvas shows it: the baked height map in grey (white = high),
    /// flat black while there is none.
    pub(super) fn height_texture(&mut self, ctx: &egui::Context) -> egui::TextureHandle {
        let map = self.doc.relief_map.clone();
        let fresh = match (&self.view.height_texture, &map) {
            (Some((Some(shown), _)), Some(map)) => Arc::ptr_eq(shown, map),
            (Some((None, _)), None) => true,
            _ => false,
        };
        if !fresh {
            let image = match &map {
                Some(map) => {
                    let grey: Vec<u8> = map.values().iter().map(|&h| (h >> 8) as u8).collect();
                    egui::ColorImage::from_gray([map.width() as usize, map.height() as usize], &grey)
                }
                None => {
                    let size = self
                        .doc
                        .height_canvas
                        .as_ref()
                        .map_or(DEFAULT_RELIEF_SIZE, |c| [c.profile().width(), c.profile().height()]);
                    let size = [size[0] as usize, size[1] as usize];
                    egui::ColorImage::new(size, vec![egui::Color32::BLACK; size[0] * size[1]])
                }
            };
            let texture = ctx.load_texture("height map", image, egui::TextureOptions::NEAREST);
            self.view.height_texture = Some((map, texture));
        }
        self.view.height_texture.as_ref().expect("made above").1.clone()
    }

    /// The canvas panel on the height map.
    pub(super) fn height_canvas_ui(&mut self, ui: &mut egui::Ui) {
        self.height_canvas();
        let texture = self.height_texture(ui.ctx());
        let layers =
            canvas_panel::CanvasLayers { profile: texture, overlay: None, reference: None, ruler: None };
        let canvas = self.doc.height_canvas.as_mut().expect("made above");
        let edit = self.view.panel.ui(ui, canvas, &layers);
        if !edit.changed.is_empty() {
            self.height_changed();
        }
    }
}
