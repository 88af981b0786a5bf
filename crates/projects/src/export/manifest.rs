//! `manifest.json` (every file, units, parameters, bindings, the uniform block) and `USAGE.md`.

use renderer::{FrameSettings, FrameUniforms, RenderMaps, ShapeBox};
use serde_json::{Value, json};

use super::ExportedFile;
use super::maps::DistanceRange;
use crate::Project;

/// The manifest's format name and version.
pub const MANIFEST_FORMAT: &str = "revbump-export";
/// See [`MANIFEST_FORMAT`].
pub const MANIFEST_VERSION: u32 = 1;

/// Size of the example frame whose uniform values the manifest lists.
const EXAMPLE_SIZE: [u32; 2] = [1280, 720];

/// The fields of the `Frame` uniform block in order: name, meaning, whether the engine sets it
/// per frame (camera and image) or it is a constant of the project. Every field is 16 bytes but
/// the first (a column-major 4 × 4 matrix, 64 bytes).
pub const FRAME_FIELDS: [(&str, &str, bool); 17] = [
    (
        "clip_from_object",
        "object space to clip space, column-major; reversed Z with an infinite far plane (depth = near / distance)",
        true,
    ),
    ("eye", "xyz: the eye in object space; w: near-plane distance", true),
    ("camera_right", "xyz: camera right × tan(fovy/2) × aspect", true),
    ("camera_up", "xyz: camera up × tan(fovy/2)", true),
    ("camera_forward", "xyz: unit view direction", true),
    ("box_min", "xyz: shape box minimum; w: repetition pitch 2·R_max", false),
    ("box_max", "xyz: shape box maximum; w: R_max", false),
    ("variant", "e, b, c (1e30 for no chamfer limit), a — object units but b (a slope)", false),
    ("profile", "y_top, y_bot, profile height H/W, unused", false),
    ("shape_domain", "shape map: texels per unit, y of the top edge of row 0, width, height (texels)", false),
    (
        "decode",
        "distance offset, distance scale (RGBA8 shape map: d = offset + scale × B), derivative scale (RGBA8 depth map), hit epsilon (object units)",
        false,
    ),
    ("relief", "relief tiles tu, tv; depth-map width, height (texels)", false),
    ("light", "xyz: unit direction towards the light; w: ambient", false),
    (
        "image",
        "image width, height (pixels); minimum step (object units); minimum step per unit of ray distance",
        true,
    ),
    ("counts", "u32: copies nx, nz; march iterations; bisection steps", false),
    (
        "flags",
        "u32: stepping (0 safe, 1 paper), shadows (0/1), RGBA8 layouts (bit 0 shape map, bit 1 depth map), write misses (0/1)",
        false,
    ),
    (
        "viewport",
        "image origin in the framebuffer (pixels), linear colour output for sRGB targets (0/1), unused, unused",
        true,
    ),
];

/// The glTF `extras`: the variant parameters and where the maps are.
pub fn gltf_extras(project: &Project) -> Value {
    json!({
        "revbump": {
            "params": project.params,
            "shape_map": "shape_rgba8.png (or shape_rgba16.png / shape.exr), see manifest.json",
            "depth_map": project.height_map.as_ref().map(|_| "depth_rgba8.png (or depth_rgba16.png / depth.exr)"),
            "object_space": "the _REVBUMP_OBJECT attribute: revbump object space, profile width = 1, +Y up, axis = Y",
            "shader": "revolution.wgsl / .glsl / .hlsl; draw back faces"
        }
    })
}

/// What the manifest describes.
pub struct ManifestInput<'a> {
    /// The exported project.
    pub project: &'a Project,
    /// Where it came from (file name), for the record.
    pub source_name: &'a str,
    /// Its maps (float layout).
    pub maps: &'a RenderMaps,
    /// Its shape box.
    pub shape_box: &'a ShapeBox,
    /// The PNG layouts' distance range.
    pub range: DistanceRange,
    /// Depth-map size and derivative scale, when there is a height map.
    pub depth: Option<([u32; 2], f32)>,
    /// Every other file of the export.
    pub files: &'a [ExportedFile],
}

fn uniform_block(input: &ManifestInput<'_>) -> Value {
    let settings = FrameSettings {
        params: input.project.params,
        camera: input.project.camera,
        light: input.project.light,
        quality: input.project.quality,
        size: EXAMPLE_SIZE,
        write_misses: false,
    };
    let frame = FrameUniforms::new(input.maps, input.shape_box, &settings);
    let words: &[u32] = bytemuck::cast_slice(std::slice::from_ref(&frame));
    let mut offset = 0usize;
    let fields: Vec<Value> = FRAME_FIELDS
        .iter()
        .map(|&(name, meaning, per_frame)| {
            let (size, kind) = match name {
                "clip_from_object" => (64, "mat4x4<f32>"),
                "counts" | "flags" => (16, "vec4<u32>"),
                _ => (16, "vec4<f32>"),
            };
            let slice = &words[offset / 4..(offset + size) / 4];
            let example: Vec<Value> = if kind == "vec4<u32>" {
                slice.iter().map(|&w| json!(w)).collect()
            } else {
                slice.iter().map(|&w| json!(f32::from_bits(w))).collect()
            };
            let entry = json!({
                "name": name, "offset": offset, "size": size, "type": kind, "meaning": meaning,
                "set_per_frame": per_frame, "example_value": example
            });
            offset += size;
            entry
        })
        .collect();
    json!({
        "struct": "Frame",
        "binding": { "group": 0, "binding": 0 },
        "size_bytes": size_of::<FrameUniforms>(),
        "example_frame": { "size": EXAMPLE_SIZE, "camera": input.project.camera },
        "fields": fields
    })
}

/// The manifest text.
pub fn manifest(input: &ManifestInput<'_>) -> String {
    let domain = input.maps.shape_domain;
    let shape_box = input.shape_box;
    let files: Vec<Value> =
        input.files.iter().map(|f| json!({ "file": f.name, "what": f.what, "bytes": f.bytes })).collect();
    let document = json!({
        "format": MANIFEST_FORMAT,
        "version": MANIFEST_VERSION,
        "generator": concat!("revbump ", env!("CARGO_PKG_VERSION")),
        "project": input.source_name,
        "units": {
            "object_space": "right-handed, +Y up, the revolution axis is the Y axis; the profile's width is 1 object unit",
            "distances": "object units (d, e, c, positions); b is a slope (dimensionless)",
            "map_layout": "row 0 is the top (y = y_max), column 0 touches the axis (r = 0); texel (i, j) centre: r = (i + 0.5) / texels_per_unit, y = y_max - (j + 0.5) / texels_per_unit",
            "depth_map_layout": "u around the axis (one turn = 1), v down the profile (its height = 1); derivatives per unit of u and v"
        },
        "params": input.project.params,
        "light": input.project.light,
        "quality": input.project.quality,
        "camera": input.project.camera,
        "shape_map": {
            "size": [domain.width, domain.height],
            "texels_per_unit": domain.texels_per_unit,
            "y_max": domain.y_max,
            "padding_texels": input.maps.pad_texels,
            "channels": ["d/dr of d", "d/dy of d", "d: signed distance, object units, negative inside", "shape: 1 solid, 0 empty"],
            "distance_offset": input.range.offset,
            "distance_scale": input.range.scale,
            "files": {
                "shape_rgba8.png": "R, G = (gradient + 1) / 2; B = (d - distance_offset) / distance_scale; A = shape; unorm8",
                "shape_rgba16.png": "the same, unorm16",
                "shape.exr": "the values themselves, float32 RGBA"
            },
            "gpu_format": "rgba32float from the EXR (flags bit 0 = 0), or rgba8unorm from the 8-bit PNG (flags bit 0 = 1, decode.xy = distance_offset, distance_scale); read with textureLoad / texelFetch, no sampler, no mipmaps, no sRGB"
        },
        "depth_map": input.depth.map(|(size, scale)| json!({
            "size": size,
            "derivative_scale": scale,
            "files": {
                "depth_rgba8.png": "R, G = 128 + 127 × derivative / derivative_scale; B = H; A = 255",
                "depth_rgba16.png": "R, G = 32768 + 32767 × derivative / derivative_scale; B = H; A = 65535",
                "depth.exr": "(dH/du, dH/dv, H, 1) float32"
            },
            "gpu_format": "rg32float from the EXR's R and G (flags bit 1 = 0), or rgba8unorm from the 8-bit PNG (flags bit 1 = 1, decode.z = derivative_scale)"
        })),
        "shape_box": {
            "min": [shape_box.min.x, shape_box.min.y, shape_box.min.z],
            "max": [shape_box.max.x, shape_box.max.y, shape_box.max.z],
            "r_max": shape_box.cell_radius,
            "repetition_pitch": 2.0 * shape_box.cell_radius,
            "triangles": ShapeBox::TRIANGLES.len(),
            "files": ["shape_box.obj", "shape_box.mtl", "shape_box.gltf", "shape_box.bin"],
            "draw": "back faces (cull front faces), depth test greater (reversed Z), the vertex position in object space"
        },
        "bindings": [
            { "group": 0, "binding": 0, "name": "frame", "kind": "uniform buffer, struct Frame (see uniforms)" },
            { "group": 0, "binding": 1, "name": "shape_map", "kind": "texture_2d<f32>, the shape map" },
            { "group": 0, "binding": 2, "name": "depth_map", "kind": "texture_2d<f32>, the depth map (1 × 1 of zeros without a height map)" }
        ],
        "outputs": [
            { "location": 0, "what": "colour, rgba (linear if viewport.y = 1, else sRGB-encoded)" },
            { "location": 1, "what": "hit flag, hit position xyz (object space)" },
            { "location": 2, "what": "normal xyz (object space), ray-march steps" },
            { "builtin": "frag_depth", "what": "reversed-Z depth of the hit" }
        ],
        "uniforms": uniform_block(input),
        "files": files
    });
    serde_json::to_string_pretty(&document).expect("a JSON value always serializes")
}

/// The short usage guide written next to the shaders.
pub fn usage_guide() -> String {
    include_str!("usage.md").to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_listed_fields_cover_the_uniform_block_exactly() {
        let listed: usize =
            FRAME_FIELDS.iter().map(|(name, _, _)| if *name == "clip_from_object" { 64 } else { 16 }).sum();
        assert_eq!(listed, size_of::<FrameUniforms>());
    }
}
