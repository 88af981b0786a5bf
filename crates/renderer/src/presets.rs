//! The quality presets, as measured: `revbump bench accuracy` sweeps iterations and refinement
//! steps against exact intersections of analytic shapes and picks Draft, Balanced and Exact from
//! the measured front; full runs write them to `quality_presets.json`, embedded here, so the
//! editor can show each preset's measured error and cost next to it.

use serde::Deserialize;

use crate::scene::Quality;

/// One preset and what it measured.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct QualityPreset {
    /// "Draft", "Balanced" or "Exact".
    pub name: String,
    /// The settings.
    pub quality: Quality,
    /// The map side the measurement used, texels.
    pub map_side: u32,
    /// Hit-mask mismatch, percent of object pixels.
    pub mismatch_percent: f64,
    /// Median hit-position error, texels.
    pub position_median_texels: f64,
    /// 99th percentile of the hit-position error, texels.
    pub position_p99_texels: f64,
    /// Median normal error, degrees.
    pub normal_median_degrees: f64,
    /// Mean ray-march steps per covered pixel.
    pub steps_per_pixel: f64,
    /// Frame time at 800 × 600 on the measuring machine's adapter, milliseconds.
    pub frame_ms: f64,
}

/// The measured presets (empty until `revbump bench accuracy` has been run in full).
pub fn quality_presets() -> Vec<QualityPreset> {
    serde_json::from_str(include_str!("quality_presets.json")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_presets_parse_and_are_valid() {
        let text = include_str!("quality_presets.json");
        let presets: Vec<super::QualityPreset> = serde_json::from_str(text).expect("valid JSON");
        for preset in presets {
            preset.quality.validate().unwrap();
            assert!(preset.frame_ms > 0.0 && preset.steps_per_pixel >= 1.0, "{preset:?}");
        }
    }
}
