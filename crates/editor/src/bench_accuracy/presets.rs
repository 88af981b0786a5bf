//! The quality presets picked from the measured front.

use super::*;

/// The Balanced bar of the issue: mismatch < 0.5 %, position median < 0.1 and p99 < 1 texel,
/// normal median < 1°.
fn meets_balanced(m: &Measured) -> bool {
    m.mismatch_percent < 0.5
        && m.position_median_texels < 0.1
        && m.position_p99_texels < 1.0
        && m.normal_median_degrees < 1.0
}

/// Draft, for a fast preview: mismatch < 5 %, position median < 0.5 texel.
fn meets_draft(m: &Measured) -> bool {
    m.mismatch_percent < 5.0 && m.position_median_texels < 0.5
}

/// Draft, Balanced and Exact from the preset grid's measurements (those that exist).
pub(super) fn pick_presets(results: &[(&str, Config, Measured)]) -> Vec<(&'static str, Config, Measured)> {
    let grid: Vec<&(&str, Config, Measured)> =
        results.iter().filter(|(s, _, _)| s.starts_with("preset grid")).collect();
    let cheapest = |ok: &dyn Fn(&Measured) -> bool| {
        // Cost is steps per pixel: it does not vary from run to run as frame times do here.
        grid.iter()
            .filter(|(_, _, m)| ok(m))
            .min_by(|a, b| a.2.steps_per_pixel.total_cmp(&b.2.steps_per_pixel))
            .copied()
    };
    // Exact: the lowest mismatch, then the lowest position p99, then median.
    let exact = grid.iter().copied().min_by(|a, b| {
        (a.2.mismatch_percent, a.2.position_p99_texels, a.2.position_median_texels)
            .partial_cmp(&(b.2.mismatch_percent, b.2.position_p99_texels, b.2.position_median_texels))
            .expect("finite")
    });
    [("Draft", cheapest(&meets_draft)), ("Balanced", cheapest(&meets_balanced)), ("Exact", exact)]
        .into_iter()
        .filter_map(|(name, pick)| pick.map(|(_, c, m)| (name, *c, *m)))
        .collect()
}

/// The presets as the JSON the renderer embeds (`renderer::presets`).
pub(super) fn presets_json(presets: &[(&str, Config, Measured)]) -> String {
    let entries: Vec<serde_json::Value> = presets
        .iter()
        .map(|(name, c, m)| {
            serde_json::json!({
                "name": name,
                "quality": c.quality,
                "map_side": c.map_side,
                "mismatch_percent": m.mismatch_percent,
                "position_median_texels": m.position_median_texels,
                "position_p99_texels": m.position_p99_texels,
                "normal_median_degrees": m.normal_median_degrees,
                "steps_per_pixel": m.steps_per_pixel,
                "frame_ms": m.frame_ms,
            })
        })
        .collect();
    serde_json::to_string_pretty(&entries).expect("JSON") + "\n"
}
