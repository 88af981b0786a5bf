//! The parameter panel: variant presets and the e, b, c, a sliders, repetition, quality, light.
//! Every slider's range is what the renderer accepts (`renderer::scene`'s limits), so no value
//! the panel produces is refused.

use projects::Project;
use renderer::scene::{MAX_ITERATIONS, MAX_REFINEMENT};
use renderer::{MapPrecision, Params, Stepping};

/// What a change in the panel needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ParameterChange {
    /// A value the frame depends on changed (redraw).
    pub render: bool,
    /// A value the maps depend on changed (re-bake: padding or precision).
    pub rebake: bool,
    /// The relief generators changed (recompose the height map, re-bake).
    pub relief: bool,
}

/// Sides offered for resampling the profile (the map size), texels.
pub const MAP_SIDES: [u32; 6] = [128, 256, 512, 1024, 2048, 4096];

/// The variant and its sliders.
pub fn variant_ui(ui: &mut egui::Ui, params: &mut Params) {
    ui.horizontal_wrapped(|ui| {
        for preset in renderer::presets::VARIANT_PRESETS {
            let mut name = preset.name.to_owned();
            name[..1].make_ascii_uppercase();
            if ui.selectable_label(preset.matches(params), name).clicked() {
                *params = preset.params(*params);
            }
        }
    });
    ui.add(
        egui::Slider::new(&mut params.extension, 0.0..=renderer::scene::MAX_EXTENSION.min(0.5))
            .text("extension e")
            .clamping(egui::SliderClamping::Always),
    )
    .on_hover_text("Distance the solid is grown by, object units (profile width = 1)");
    ui.add(egui::Slider::new(&mut params.bevel, 0.0..=4.0).text("bevel slope b"))
        .on_hover_text("Slope of the bevel: radius lost per unit of height below the top");
    let mut limited = params.chamfer.is_some();
    ui.checkbox(&mut limited, "chamfer limit");
    params.chamfer = if limited {
        let mut c = params.chamfer.unwrap_or(0.1);
        ui.add(egui::Slider::new(&mut c, 0.0..=1.0).text("chamfer depth c"))
            .on_hover_text("Depth below which the bevel stops, object units");
        Some(c)
    } else {
        None
    };
    ui.add(egui::Slider::new(&mut params.bump, -0.05..=0.05).text("bump scale a"))
        .on_hover_text("Height of the micro-relief, object units per unit of height map");
    ui.add(egui::Slider::new(&mut params.repeat[0], 1..=16).text("copies along X"));
    ui.add(egui::Slider::new(&mut params.repeat[1], 1..=16).text("copies along Z"));
}

/// The whole panel; returns what the change needs.
pub fn parameters_ui(ui: &mut egui::Ui, project: &mut Project) -> ParameterChange {
    let before = (project.params, project.light, project.quality, project.material);
    ui.heading("Variant");
    variant_ui(ui, &mut project.params);
    ui.separator();
    ui.heading("Quality");
    presets_ui(ui, &mut project.quality);
    let quality = &mut project.quality;
    ui.add(
        egui::Slider::new(&mut quality.iterations, 4..=MAX_ITERATIONS.min(1024))
            .logarithmic(true)
            .text("iterations"),
    )
    .on_hover_text("Ray-march steps per pixel, at most");
    ui.add(egui::Slider::new(&mut quality.refinement, 0..=MAX_REFINEMENT.min(32)).text("refinement steps"));
    egui::ComboBox::from_label("stepping").selected_text(format!("{:?}", quality.stepping)).show_ui(
        ui,
        |ui| {
            ui.selectable_value(&mut quality.stepping, Stepping::Safe, "Safe (never tunnels)");
            ui.selectable_value(&mut quality.stepping, Stepping::Paper, "Paper (max(d - e, slab))");
        },
    );
    egui::ComboBox::from_label("map precision")
        .selected_text(match quality.precision {
            MapPrecision::Float => "float 32",
            MapPrecision::Rgba8 => "RGBA8 (paper)",
            MapPrecision::Half => "float 16",
        })
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut quality.precision, MapPrecision::Float, "float 32");
            ui.selectable_value(&mut quality.precision, MapPrecision::Half, "float 16");
            ui.selectable_value(&mut quality.precision, MapPrecision::Rgba8, "RGBA8 (paper)");
        });
    ui.separator();
    ui.heading("Relief");
    let relief = super::relief_panel::relief_ui(ui, &mut project.relief);
    ui.separator();
    ui.heading("Material");
    material_ui(ui, &mut project.material);
    ui.separator();
    ui.heading("Light");
    light_ui(ui, &mut project.light);
    ui.separator();
    ui.heading("Size");
    let real_height_before = project.real_height_m;
    size_ui(ui, &mut project.real_height_m);

    let after = (project.params, project.light, project.quality, project.material);
    let params_ok = project.params.validate().is_ok();
    let padding_changed = project.params.extension != before.0.extension
        || project.params.bevel != before.0.bevel
        || project.params.chamfer != before.0.chamfer
        || project.params.repeat != before.0.repeat;
    ParameterChange {
        render: after != before || project.real_height_m != real_height_before,
        rebake: params_ok && (padding_changed || project.quality.precision != before.2.precision),
        relief,
    }
}

/// Base colour (sRGB picker), roughness, metalness.
fn material_ui(ui: &mut egui::Ui, material: &mut renderer::Material) {
    ui.horizontal(|ui| {
        // Through a copy: the picker's colour conversions must not touch an unchanged value.
        let mut colour = material.base_colour;
        if ui.color_edit_button_rgb(&mut colour).changed() {
            material.base_colour = colour.map(|c| c.clamp(0.0, 1.0));
        }
        ui.label("base colour");
    });
    ui.add(egui::Slider::new(&mut material.roughness, 0.0..=1.0).text("roughness"))
        .on_hover_text("0: mirror-like, 1: matte");
    ui.add(egui::Slider::new(&mut material.metalness, 0.0..=1.0).text("metalness"))
        .on_hover_text("0: paint, plastic, stone; 1: metal (the base colour tints reflections)");
}

/// The object's real height (rulers on the canvas, the exports' scale), or unitless.
fn size_ui(ui: &mut egui::Ui, real_height_m: &mut Option<f32>) {
    let mut real = real_height_m.is_some();
    ui.checkbox(&mut real, "real size").on_hover_text(
        "The object's height from its lowest to its highest point: rulers on the canvas, scale in the exports",
    );
    *real_height_m = if real {
        let mut centimetres = real_height_m.unwrap_or(0.3) * 100.0;
        ui.add(
            egui::DragValue::new(&mut centimetres)
                .range(0.01..=projects::MAX_REAL_HEIGHT_M * 100.0)
                .speed(0.5)
                .suffix(" cm")
                .prefix("height "),
        );
        Some(centimetres / 100.0)
    } else {
        None
    };
}

/// Light direction as azimuth and elevation, ambient, shadows, the studio ground.
fn light_ui(ui: &mut egui::Ui, light: &mut renderer::Light) {
    let [x, y, z] = light.direction;
    let length = (x * x + y * y + z * z).sqrt().max(1e-6);
    let mut azimuth = x.atan2(z).to_degrees();
    let mut elevation = (y / length).clamp(-1.0, 1.0).asin().to_degrees();
    let changed = ui.add(egui::Slider::new(&mut azimuth, -180.0..=180.0).text("light azimuth °")).changed()
        | ui.add(egui::Slider::new(&mut elevation, -89.0..=89.0).text("light elevation °")).changed();
    if changed {
        let (sa, ca) = azimuth.to_radians().sin_cos();
        let (se, ce) = elevation.to_radians().sin_cos();
        light.direction = [ce * sa, se, ce * ca];
    }
    ui.add(egui::Slider::new(&mut light.ambient, 0.0..=1.0).text("ambient"));
    ui.checkbox(&mut light.shadows, "soft shadows");
    ui.checkbox(&mut light.ground, "studio ground").on_hover_text(
        "The ground the solid stands on, with its soft shadow (also View → Ground and shadow)",
    );
}

/// The measured presets (`renderer::presets`): a button each with its measured error and cost,
/// and a small chart of the trade.
fn presets_ui(ui: &mut egui::Ui, quality: &mut renderer::Quality) {
    let presets = renderer::presets::quality_presets();
    if presets.is_empty() {
        ui.label("(no measured presets: run `revbump bench accuracy`)");
        return;
    }
    ui.horizontal(|ui| {
        for preset in &presets {
            let selected = *quality == preset.quality;
            let response = ui.selectable_label(selected, &preset.name).on_hover_text(format!(
                "{} iterations, {} refinement steps, {:?} stepping\nmeasured on analytic shapes at {}²: mismatch {:.2} %, position median {:.3} texel (p99 {:.2}), normal median {:.2}°\n{:.1} steps/px, {:.0} ms per 800 × 600 frame on the measuring machine",
                preset.quality.iterations,
                preset.quality.refinement,
                preset.quality.stepping,
                preset.map_side,
                preset.mismatch_percent,
                preset.position_median_texels,
                preset.position_p99_texels,
                preset.normal_median_degrees,
                preset.steps_per_pixel,
                preset.frame_ms
            ));
            if response.clicked() {
                *quality = renderer::Quality { precision: quality.precision, ..preset.quality };
            }
        }
    });
    if let Some(preset) = presets.iter().find(|p| {
        p.quality.iterations == quality.iterations
            && p.quality.refinement == quality.refinement
            && p.quality.stepping == quality.stepping
    }) {
        ui.label(format!(
            "{}: {:.2} % mismatch, {:.3} texel, {:.1} steps/px, {:.0} ms",
            preset.name,
            preset.mismatch_percent,
            preset.position_median_texels,
            preset.steps_per_pixel,
            preset.frame_ms
        ));
    }
    egui_plot::Plot::new("quality presets")
        .height(90.0)
        .x_axis_label("ms / frame")
        .y_axis_label("mismatch %")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            for preset in &presets {
                let at = [preset.frame_ms, preset.mismatch_percent];
                plot.points(egui_plot::Points::new(preset.name.clone(), vec![at]).radius(4.0));
                plot.text(egui_plot::Text::new(preset.name.clone(), at.into(), preset.name.clone()));
            }
        });
}
