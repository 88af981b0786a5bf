//! The quality presets, as measured: `revbump bench accuracy` sweeps iterations and refinement
//! steps against exact intersections of analytic shapes and picks Draft, Balanced and Exact from
//! the measured front; full runs write them to `quality_presets.json`, embedded here, so the
//! editor can show each preset's measured error and cost next to it.

use serde::Deserialize;

use crate::scene::{Params, Quality};

/// One of the contract's four variants at the parameters revbump offers it with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariantPreset {
    /// "revolution", "extended", "beveled" or "chamfered".
    pub name: &'static str,
    /// Extension e, object units.
    pub extension: f32,
    /// Bevel slope b.
    pub bevel: f32,
    /// Chamfer depth c, object units (`None`: unlimited).
    pub chamfer: Option<f32>,
}

/// The four variants, one list for the editor's preset buttons, `bench render`, `bench
/// accuracy` and the analytic tests.
pub const VARIANT_PRESETS: [VariantPreset; 4] = [
    VariantPreset { name: "revolution", extension: 0.0, bevel: 0.0, chamfer: None },
    VariantPreset { name: "extended", extension: 0.05, bevel: 0.0, chamfer: None },
    VariantPreset { name: "beveled", extension: 0.0, bevel: 0.3, chamfer: None },
    VariantPreset { name: "chamfered", extension: 0.0, bevel: 0.6, chamfer: Some(0.1) },
];

impl VariantPreset {
    /// `base` with this variant's e, b and c.
    pub fn params(&self, base: Params) -> Params {
        Params { extension: self.extension, bevel: self.bevel, chamfer: self.chamfer, ..base }
    }

    /// Whether `params` has this variant's e, b and c.
    pub fn matches(&self, params: &Params) -> bool {
        params.extension == self.extension && params.bevel == self.bevel && params.chamfer == self.chamfer
    }

    /// The name with its non-zero parameters, e.g. "chamfered (b = 0.6, c = 0.1)".
    pub fn label(&self) -> String {
        let mut values = Vec::new();
        if self.extension != 0.0 {
            values.push(format!("e = {}", self.extension));
        }
        if self.bevel != 0.0 {
            values.push(format!("b = {}", self.bevel));
        }
        if let Some(c) = self.chamfer {
            values.push(format!("c = {c}"));
        }
        if values.is_empty() {
            format!("{} (e = 0, b = 0)", self.name)
        } else {
            format!("{} ({})", self.name, values.join(", "))
        }
    }
}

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
