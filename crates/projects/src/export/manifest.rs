//! `manifest.json`: every file, units, parameters, the shader's interface (from
//! [`super::interface`]) with the project's uniform values, and what the three.js package reads.

use renderer::{FrameSettings, FrameUniforms, RenderMaps, ShapeBox, SolidExtent};
use serde_json::{Value, json};

use super::ExportedFile;
use super::interface::{self, BINDINGS, Block, LAYOUT_BITS};
use super::maps::DistanceRange;
use super::shaders::{ENTRY_POINTS, GlslNames};
use crate::Project;

/// The manifest's format name and version.
pub const MANIFEST_FORMAT: &str = "revbump-export";
/// See [`MANIFEST_FORMAT`]. Version 2: the `View` / `Solid` uniform blocks.
pub const MANIFEST_VERSION: u32 = 2;

/// Size of the example frame whose `View` values the manifest lists.
pub const EXAMPLE_SIZE: [u32; 2] = [1280, 720];

/// The glTF `extras`: the variant parameters and where the maps are.
pub fn gltf_extras(project: &Project) -> Value {
    json!({
        "revbump": {
            "params": project.params,
            "shape_map": "shape_rgba8.png (or shape_rgba16.png / shape.exr / shape_f32.bin), see manifest.json",
            "depth_map": (project.height_map.is_some() || !project.relief.is_empty())
                .then_some("depth_rgba8.png (or depth_rgba16.png / depth.exr / depth_f32.bin)"),
            "object_space": "the _REVBUMP_OBJECT attribute: revbump object space, profile width = 1, +Y up, axis = Y",
            "shader": "revolution.wgsl / .glsl / .hlsl, see USAGE.md",
            "real_size": real_size(project)
        }
    })
}

/// The material as the manifest lists it: sRGB and linear base colour, roughness, metalness,
/// and the studio environment the shader's ambient light comes from.
pub fn material_json(material: &renderer::Material) -> Value {
    let linear = material.linear_base_colour();
    let env = |v: renderer::environment::Linear| v.to_array();
    json!({
        "base_colour": material.base_colour,
        "base_colour_linear": linear,
        "roughness": material.roughness,
        "metalness": material.metalness,
        "what": "metallic-roughness as glTF's pbrMetallicRoughness: base_colour is sRGB-encoded (solid.base_colour holds base_colour_linear); the shader's ambient light is the studio environment below, weighted by light.ambient",
        "environment": {
            "sky_zenith": env(renderer::environment::SKY_ZENITH),
            "sky_horizon": env(renderer::environment::SKY_HORIZON),
            "floor": env(renderer::environment::FLOOR)
        }
    })
}

/// The object's real size: its height in metres and the metres per object unit that the glTF
/// node's scale applies; `null` for a unitless project.
pub fn real_size(project: &Project) -> Value {
    match (project.real_height_m, project.metres_per_unit()) {
        (Some(height_m), Some(metres_per_unit)) => json!({
            "height_m": height_m,
            "metres_per_unit": metres_per_unit,
            "what": "height_m is the solid's height from its lowest to its highest point (y_bot - e to y_top + e); metres_per_unit = height_m / that height in object units, the scale from object units to metres"
        }),
        _ => Value::Null,
    }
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
    /// The GLSL interface names.
    pub glsl_names: &'a GlslNames,
    /// Every other file of the export.
    pub files: &'a [ExportedFile],
}

/// The uniform values of a frame of the project's camera at [`EXAMPLE_SIZE`].
pub fn example_frame(input: &ManifestInput<'_>) -> FrameUniforms {
    let settings = FrameSettings {
        params: input.project.params,
        camera: input.project.camera,
        light: input.project.light,
        material: input.project.material,
        quality: input.project.quality,
        size: EXAMPLE_SIZE,
        write_misses: false,
    };
    FrameUniforms::new(input.maps, input.shape_box, &settings)
}

fn block_json(block: Block, words: &[f32], glsl: Value) -> Value {
    let fields: Vec<Value> = interface::offsets(block)
        .into_iter()
        .map(|(field, offset)| {
            let value = &words[offset / 4..(offset + field.size()) / 4];
            let mut entry = json!({
                "name": field.name, "offset": offset, "size": field.size(), "type": field.kind,
                "meaning": field.meaning,
            });
            match block {
                Block::View => {
                    entry["source"] = json!(field.source);
                    entry["example_value"] = json!(value);
                }
                Block::Solid => entry["value"] = json!(value),
            }
            entry
        })
        .collect();
    let (name, binding) = match block {
        Block::View => ("View", 0),
        Block::Solid => ("Solid", 1),
    };
    json!({
        "struct": name, "group": 0, "binding": binding, "size_bytes": interface::block_size(block),
        "glsl_block": glsl, "fields": fields
    })
}

fn uniforms(input: &ManifestInput<'_>) -> Value {
    let frame = example_frame(input);
    let names = input.glsl_names;
    json!({
        "view": block_json(
            Block::View,
            bytemuck::cast_slice(std::slice::from_ref(&frame.view)),
            json!({ "vertex": names.view_block_vertex, "fragment": names.view_block_fragment }),
        ),
        "view_example": { "size": EXAMPLE_SIZE, "camera": input.project.camera, "depth": "reversed Z, infinite far plane: depth = near / distance, viewport.z = 0" },
        "solid": block_json(
            Block::Solid,
            bytemuck::cast_slice(std::slice::from_ref(&frame.solid)),
            json!({ "fragment": names.solid_block }),
        ),
        "layout_bits": LAYOUT_BITS.iter().map(|bit| json!({ "field": "solid.flags.z", "value": bit.value, "meaning": bit.meaning })).collect::<Vec<_>>(),
    })
}

/// The profile's inked rows, for engines that recompute the tight box when the variant
/// parameters change (the three.js package's `setParameters`): `[y_lo, r_outer]` per row.
fn extent_json(extent: &SolidExtent) -> Value {
    json!({
        "y_top": extent.y_top,
        "y_bot": extent.y_bot,
        "texel_size": extent.texel_size,
        "inked_rows": extent.inked_rows.iter().map(|&(y_lo, _, r_outer)| [y_lo, r_outer]).collect::<Vec<_>>(),
        "cell_radius": "R_max = texel_size + max over rows of r_outer + max over g ∈ [0, y_row − (y_bot − e)] of √(ρ(g)² − g²), ρ(g) = e + b·clamp(y_top − y_row + g, 0, c), y_row = max(y_lo, y_bot − e); rows with y_lo + texel_size < y_bot − e are skipped"
    })
}

/// The manifest text.
pub fn manifest(input: &ManifestInput<'_>) -> String {
    let domain = input.maps.shape_domain;
    let shape_box = input.shape_box;
    let files: Vec<Value> =
        input.files.iter().map(|f| json!({ "file": f.name, "what": f.what, "bytes": f.bytes })).collect();
    let names = input.glsl_names;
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
        "real_size": real_size(input.project),
        "light": input.project.light,
        "material": material_json(&input.project.material),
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
                "shape_f32.bin": "the values themselves, float32 little-endian RGBA, row 0 first, no header",
                "shape.exr": "the values themselves, float32 RGBA",
                "shape_rgba8.png": "R, G = (gradient + 1) / 2; B = (d - distance_offset) / distance_scale; A = shape; unorm8",
                "shape_rgba16.png": "the same, unorm16"
            },
            "gpu_format": "rgba32float from shape_f32.bin or the EXR (solid.flags.z & 1 = 0), or rgba8unorm from the 8-bit PNG (solid.flags.z & 1 = 1, solid.decode.xy = distance_offset, distance_scale); read with textureLoad / texelFetch, no sampler, no mipmaps, no sRGB, row 0 at texel row 0"
        },
        "depth_map": {
            "size": input.maps.relief_size,
            "derivative_scale": input.depth.map(|(_, scale)| scale),
            "files": {
                "depth_f32.bin": "(dH/du, dH/dv) float32 little-endian RG, row 0 first, no header (a 1 × 1 map of zeros without a height map)",
                "depth.exr": "(dH/du, dH/dv, H, 1) float32 (only with a height map)",
                "depth_rgba8.png": "R, G = 128 + 127 × derivative / derivative_scale; B = H; A = 255 (only with a height map)",
                "depth_rgba16.png": "R, G = 32768 + 32767 × derivative / derivative_scale; B = H; A = 65535 (only with a height map)"
            },
            "gpu_format": "rg32float from depth_f32.bin or the EXR's R and G (solid.flags.z & 2 = 0), or rgba8unorm from the 8-bit PNG (solid.flags.z & 2 = 2, solid.decode.z = derivative_scale)"
        },
        "shape_box": {
            "min": [shape_box.min.x, shape_box.min.y, shape_box.min.z],
            "max": [shape_box.max.x, shape_box.max.y, shape_box.max.z],
            "r_max": shape_box.cell_radius,
            "repetition_pitch": 2.0 * shape_box.cell_radius,
            "triangles": ShapeBox::TRIANGLES.len(),
            "files": ["shape_box.obj", "shape_box.mtl", "shape_box.gltf", "shape_box.bin"],
            "draw": "back faces (cull front faces) so that the camera may be inside the box; the engine's usual depth test; vertex positions in object space"
        },
        "solid_extent": extent_json(&input.maps.extent),
        "bindings": BINDINGS.iter().map(|b| json!({ "group": 0, "binding": b.binding, "name": b.name, "what": b.what, "hlsl_register": b.hlsl_register })).collect::<Vec<_>>(),
        "entry_points": ENTRY_POINTS.iter().map(|e| json!({ "name": e.name, "purpose": e.purpose })).collect::<Vec<_>>(),
        "glsl_names": names,
        "outputs": {
            "fs_main": [
                { "location": 0, "what": "colour, rgba: sRGB-encoded if view.viewport.w = 0, linear if 1" },
                { "location": 1, "what": "hit flag, hit position xyz (object space)" },
                { "location": 2, "what": "geometric normal xyz (object space), ray-march steps" },
                { "builtin": "frag_depth", "what": "the hit's depth in the engine's convention (view.viewport.z)" }
            ],
            "fs_geometry": [
                { "location": 0, "what": "hit position in view space, 1" },
                { "location": 1, "what": "bumped unit normal in view space, 0" },
                { "builtin": "frag_depth", "what": "the hit's depth in the engine's convention (view.viewport.z)" }
            ],
            "fs_depth": [
                { "location": 0, "what": "the depth in r, g, b; 1 (a colour target may be attached)" },
                { "builtin": "frag_depth", "what": "the hit's depth in the engine's convention (view.viewport.z)" }
            ]
        },
        "uniforms": uniforms(input),
        "three": {
            "module": "three/revbump.js",
            "shaders": "three/shaders.js",
            "example": "three/example.html",
            "shape_map": "shape_f32.bin",
            "depth_map": "depth_f32.bin"
        },
        "files": files
    });
    serde_json::to_string_pretty(&document).expect("a JSON value always serializes")
}
