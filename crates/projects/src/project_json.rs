//! `project.json`: the serialized shape of everything but the layers' pixels.

use renderer::{Camera, Light, Params, Quality};
use serde::{Deserialize, Serialize};

/// The name and size of one PNG layer member.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerEntry {
    /// Member name inside the zip.
    pub file: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
}

/// The contents of `project.json`, format version 2 (version 1 lacks `real_height_m`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectJson {
    /// Always [`crate::FORMAT_NAME`].
    pub format: String,
    /// The format version the file was written in.
    pub version: u32,
    /// Variant parameters.
    pub params: Params,
    /// Camera.
    pub camera: Camera,
    /// Light.
    pub light: Light,
    /// Quality settings.
    pub quality: Quality,
    /// The profile layer.
    pub profile: LayerEntry,
    /// The optional height-map layer.
    pub height_map: Option<LayerEntry>,
    /// The object's real height in metres, `null` when unitless.
    pub real_height_m: Option<f32>,
}

/// Only the format name and version, read first so that a newer file is reported as such even
/// when the rest of its shape has changed.
#[derive(Deserialize)]
pub struct VersionProbe {
    /// Format name.
    pub format: String,
    /// Format version.
    pub version: u32,
}
