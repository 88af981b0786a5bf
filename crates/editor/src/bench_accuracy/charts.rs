//! The charts of the report (drawn on the GPU adapter).

use super::*;

/// The charts: (file name, PNG bytes).
pub(super) fn charts(
    context: &GpuContext,
    results: &[(&str, Config, Measured)],
) -> anyhow::Result<Vec<(&'static str, Vec<u8>)>> {
    use egui_plot::{Legend, Line, Plot, Points, Text};
    let size = [760, 420];
    let palette = [
        egui::Color32::from_rgb(31, 119, 180),
        egui::Color32::from_rgb(255, 127, 14),
        egui::Color32::from_rgb(44, 160, 44),
        egui::Color32::from_rgb(214, 39, 40),
        egui::Color32::from_rgb(148, 103, 189),
    ];
    let in_sweep = |prefix: &str| -> Vec<(Config, Measured)> {
        results.iter().filter(|(s, _, _)| s.starts_with(prefix)).map(|(_, c, m)| (*c, *m)).collect()
    };
    let grid = in_sweep("preset grid");
    let presets = pick_presets(results);
    let front = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label("Preset grid (revolution, float, 512²): mismatch against steps per pixel, one line per refinement count, points = 8 … 128 iterations");
        Plot::new("front")
            .legend(Legend::default())
            .x_axis_label("mean steps per pixel")
            .y_axis_label("hit-mask mismatch, % (log10)")
            .show(ui, |plot| {
                let mut refinements: Vec<u32> = grid.iter().map(|(c, _)| c.quality.refinement).collect();
                refinements.sort();
                refinements.dedup();
                for (k, m) in refinements.into_iter().enumerate() {
                    let colour = palette[k % palette.len()];
                    let points: Vec<[f64; 2]> = grid
                        .iter()
                        .filter(|(c, _)| c.quality.refinement == m)
                        .map(|(_, r)| [r.steps_per_pixel, r.mismatch_percent.max(1e-3).log10()])
                        .collect();
                    plot.line(Line::new(format!("{m} refinement steps"), points.clone()).color(colour));
                    plot.points(
                        Points::new(format!("{m} refinement steps"), points).radius(3.0).color(colour),
                    );
                }
                for (name, _, r) in &presets {
                    let at = [r.steps_per_pixel, r.mismatch_percent.max(1e-3).log10()];
                    plot.text(
                        Text::new("", at.into(), format!("  {name}")).anchor(egui::Align2::LEFT_BOTTOM),
                    );
                }
            });
    })?;
    let stepping = in_sweep("iterations × stepping");
    let steps = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label(format!(
            "{}, 8 refinement steps: mismatch against march iterations, safe and paper stepping",
            renderer::presets::VARIANT_PRESETS[3].label()
        ));
        Plot::new("stepping")
            .legend(Legend::default())
            .x_axis_label("log2 iterations")
            .y_axis_label("hit-mask mismatch, %")
            .show(ui, |plot| {
                for (k, stepping_kind) in [Stepping::Safe, Stepping::Paper].into_iter().enumerate() {
                    let colour = palette[k];
                    let points: Vec<[f64; 2]> = stepping
                        .iter()
                        .filter(|(c, _)| c.quality.stepping == stepping_kind && c.quality.refinement == 8)
                        .map(|(c, r)| [(c.quality.iterations as f64).log2(), r.mismatch_percent])
                        .collect();
                    let name = format!("{} stepping", stepping_name(stepping_kind));
                    plot.line(Line::new(name.clone(), points.clone()).color(colour));
                    plot.points(Points::new(name, points).radius(3.0).color(colour));
                }
            });
    })?;
    let sizes = in_sweep("map size");
    let map = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label(
            "Map size (revolution, float, 128 + 8 steps): hit-position error in 1/1000 of the profile width",
        );
        Plot::new("map size")
            .legend(Legend::default())
            .x_axis_label("log2 map side")
            .y_axis_label("position error, 1/1000 width")
            .show(ui, |plot| {
                let to_units = |texels: f64, side: u32| 1000.0 * texels / side as f64;
                let median: Vec<[f64; 2]> = sizes
                    .iter()
                    .map(|(c, r)| {
                        [(c.map_side as f64).log2(), to_units(r.position_median_texels, c.map_side)]
                    })
                    .collect();
                let p99: Vec<[f64; 2]> = sizes
                    .iter()
                    .map(|(c, r)| [(c.map_side as f64).log2(), to_units(r.position_p99_texels, c.map_side)])
                    .collect();
                plot.line(Line::new("median", median.clone()).color(palette[0]));
                plot.points(Points::new("median", median).radius(3.0).color(palette[0]));
                plot.line(Line::new("99th percentile", p99.clone()).color(palette[1]));
                plot.points(Points::new("99th percentile", p99).radius(3.0).color(palette[1]));
            });
    })?;
    Ok(vec![("accuracy_front.png", front), ("accuracy_stepping.png", steps), ("accuracy_map_size.png", map)])
}
