//! `project.json`: the serialized shape of everything but the layers' pixels.

use profile_painter::relief::{ReliefKind, ReliefLayer};
use profile_painter::{PathMode, PathNode, ProfilePath};
use renderer::{Camera, Light, Material, Params, Quality};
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

/// The contents of `project.json`, format version 3 (version 1 lacks `real_height_m`, version 2
/// `paths`, `reference`, `relief` and `material`).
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
    /// The surface's material.
    pub material: Material,
    /// Quality settings.
    pub quality: Quality,
    /// The profile layer.
    pub profile: LayerEntry,
    /// The optional height-map layer.
    pub height_map: Option<LayerEntry>,
    /// The object's real height in metres, `null` when unitless.
    pub real_height_m: Option<f32>,
    /// The profile's vector paths, composited over the profile layer in order.
    pub paths: Vec<PathJson>,
    /// The reference image under the canvas, `null` without one.
    pub reference: Option<ReferenceJson>,
    /// Relief generators added to the height map, in order.
    pub relief: Vec<ReliefJson>,
}

/// One relief generator: its kind, parameters and signed depth.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ReliefJson {
    /// Grooves around.
    Flutes {
        /// Grooves around.
        count: u32,
        /// 0 smooth … 1 V.
        sharpness: f32,
        /// Height at the peaks, [−1, 1].
        depth: f32,
    },
    /// Bands down.
    Rings {
        /// Bands down.
        count: u32,
        /// 0 smooth … 1 V.
        sharpness: f32,
        /// Height at the peaks, [−1, 1].
        depth: f32,
    },
    /// Diamonds.
    Knurl {
        /// Diamonds around.
        count: u32,
        /// 0 rounded … 1 sharp.
        sharpness: f32,
        /// Height at the peaks, [−1, 1].
        depth: f32,
    },
    /// Value noise.
    Noise {
        /// Coarsest cells around.
        scale: u32,
        /// Which noise.
        seed: u32,
        /// Height at the peaks, [−1, 1].
        depth: f32,
    },
}

impl From<&ReliefLayer> for ReliefJson {
    fn from(layer: &ReliefLayer) -> Self {
        let depth = layer.depth;
        match layer.kind {
            ReliefKind::Flutes { count, sharpness } => Self::Flutes { count, sharpness, depth },
            ReliefKind::Rings { count, sharpness } => Self::Rings { count, sharpness, depth },
            ReliefKind::Knurl { count, sharpness } => Self::Knurl { count, sharpness, depth },
            ReliefKind::Noise { scale, seed } => Self::Noise { scale, seed, depth },
        }
    }
}

impl From<&ReliefJson> for ReliefLayer {
    fn from(layer: &ReliefJson) -> Self {
        match *layer {
            ReliefJson::Flutes { count, sharpness, depth } => {
                Self { kind: ReliefKind::Flutes { count, sharpness }, depth }
            }
            ReliefJson::Rings { count, sharpness, depth } => {
                Self { kind: ReliefKind::Rings { count, sharpness }, depth }
            }
            ReliefJson::Knurl { count, sharpness, depth } => {
                Self { kind: ReliefKind::Knurl { count, sharpness }, depth }
            }
            ReliefJson::Noise { scale, seed, depth } => {
                Self { kind: ReliefKind::Noise { scale, seed }, depth }
            }
        }
    }
}

/// Where the reference image is stored and how it is placed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceJson {
    /// Its PNG member and pixel size.
    pub image: LayerEntry,
    /// Top-left corner, width units (x from the axis, y down from the profile's top).
    pub origin: [f32; 2],
    /// Width, width units.
    pub width: f32,
    /// Opacity, 0 to 1.
    pub opacity: f32,
}

/// One vector path in `project.json`: width units (x = column / W from the axis, y = row / W
/// down from the top).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathJson {
    /// `"add"` or `"cut"`.
    pub mode: PathModeJson,
    /// The nodes, in order; the path is closed.
    pub nodes: Vec<NodeJson>,
}

/// What a path does: `"add"` or `"cut"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PathModeJson {
    /// Adds coverage.
    Add,
    /// Cuts coverage.
    Cut,
}

/// One node: its point and its two handles (offsets from the point).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeJson {
    /// The point, width units.
    pub point: [f64; 2],
    /// Handle of the arriving segment, offset from the point.
    #[serde(rename = "in")]
    pub handle_in: [f64; 2],
    /// Handle of the leaving segment, offset from the point.
    #[serde(rename = "out")]
    pub handle_out: [f64; 2],
}

impl From<&ProfilePath> for PathJson {
    fn from(path: &ProfilePath) -> Self {
        Self {
            mode: match path.mode {
                PathMode::Add => PathModeJson::Add,
                PathMode::Cut => PathModeJson::Cut,
            },
            nodes: path
                .nodes
                .iter()
                .map(|n| NodeJson { point: n.point, handle_in: n.handle_in, handle_out: n.handle_out })
                .collect(),
        }
    }
}

impl From<&PathJson> for ProfilePath {
    fn from(path: &PathJson) -> Self {
        Self {
            mode: match path.mode {
                PathModeJson::Add => PathMode::Add,
                PathModeJson::Cut => PathMode::Cut,
            },
            nodes: path
                .nodes
                .iter()
                .map(|n| PathNode { point: n.point, handle_in: n.handle_in, handle_out: n.handle_out })
                .collect(),
        }
    }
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
