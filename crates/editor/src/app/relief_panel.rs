//! The Relief section of the parameter panel: the generators (flutes, rings, knurling, noise)
//! added to the height map, each with its parameters and depth, reorderable and removable.

use profile_painter::relief::{MAX_COUNT, ReliefKind, ReliefLayer};

/// The generators a new layer can be, with their starting parameters.
const NEW_LAYERS: [(&str, ReliefLayer); 4] = [
    ("Flutes", ReliefLayer { kind: ReliefKind::Flutes { count: 24, sharpness: 0.2 }, depth: 0.6 }),
    ("Rings", ReliefLayer { kind: ReliefKind::Rings { count: 12, sharpness: 0.0 }, depth: 0.4 }),
    ("Knurling", ReliefLayer { kind: ReliefKind::Knurl { count: 48, sharpness: 0.8 }, depth: 0.5 }),
    ("Noise", ReliefLayer { kind: ReliefKind::Noise { scale: 8, seed: 1 }, depth: 0.3 }),
];

fn kind_name(kind: &ReliefKind) -> &'static str {
    match kind {
        ReliefKind::Flutes { .. } => "Flutes",
        ReliefKind::Rings { .. } => "Rings",
        ReliefKind::Knurl { .. } => "Knurling",
        ReliefKind::Noise { .. } => "Noise",
    }
}

/// Draws the generator list; returns whether anything changed.
pub fn relief_ui(ui: &mut egui::Ui, layers: &mut Vec<ReliefLayer>) -> bool {
    let before = layers.clone();
    let mut remove = None;
    for (index, layer) in layers.iter_mut().enumerate() {
        ui.push_id(index, |ui| {
            ui.horizontal(|ui| {
                ui.strong(kind_name(&layer.kind));
                if ui.small_button("remove").on_hover_text("Remove this generator").clicked() {
                    remove = Some(index);
                }
            });
            match &mut layer.kind {
                ReliefKind::Flutes { count, sharpness }
                | ReliefKind::Rings { count, sharpness }
                | ReliefKind::Knurl { count, sharpness } => {
                    ui.add(egui::Slider::new(count, 1..=MAX_COUNT.min(512)).logarithmic(true).text("count"));
                    ui.add(egui::Slider::new(sharpness, 0.0..=1.0).text("sharpness"))
                        .on_hover_text("0: a smooth wave, 1: a sharp V");
                }
                ReliefKind::Noise { scale, seed } => {
                    ui.add(egui::Slider::new(scale, 1..=MAX_COUNT.min(256)).logarithmic(true).text("scale"));
                    ui.add(egui::DragValue::new(seed).prefix("seed "));
                }
            }
            ui.add(egui::Slider::new(&mut layer.depth, -1.0..=1.0).text("depth")).on_hover_text(
                "Height added at the pattern's peaks (negative cuts in); the bump scale a sets the size",
            );
        });
    }
    if let Some(index) = remove {
        layers.remove(index);
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("add");
        for (name, layer) in NEW_LAYERS {
            if ui.button(name).clicked() {
                layers.push(layer);
            }
        }
    });
    *layers != before
}
