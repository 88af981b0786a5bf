//! The shader's interface as data: the two uniform blocks field by field, the bindings, the
//! flag bits and the depth switch. `manifest.json` and `USAGE.md` are both written from these
//! tables, and a test holds them against the WGSL source, so the three agree by construction.

use renderer::{SolidUniforms, ViewUniforms};

/// Which uniform block a field lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// `View`, binding 0: set by the engine every frame.
    View,
    /// `Solid`, binding 1: constants of the project.
    Solid,
}

/// One field of a uniform block.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// Its name in the WGSL struct (and in the Rust mirror).
    pub name: &'static str,
    /// WGSL type: `mat4x4<f32>` (64 bytes, column-major) or `vec4<f32>` (16 bytes).
    pub kind: &'static str,
    /// What it holds, component by component.
    pub meaning: &'static str,
    /// For `View` fields: where an engine gets it (three.js names in brackets).
    pub source: &'static str,
}

impl Field {
    /// Its size in bytes.
    pub fn size(&self) -> usize {
        if self.kind.starts_with("mat4x4") { 64 } else { 16 }
    }
}

/// The `View` block: what the engine already has each frame.
pub const VIEW_FIELDS: [Field; 4] = [
    Field {
        name: "world_from_object",
        kind: "mat4x4<f32>",
        meaning: "the model matrix: world space from revbump object space; any affine transform (translation, rotation, non-uniform scale)",
        source: "the object's world matrix [object.matrixWorld]",
    },
    Field {
        name: "view_from_world",
        kind: "mat4x4<f32>",
        meaning: "the view matrix: view space (looking down −Z, +Y up) from world space",
        source: "the inverse of the camera's world matrix [camera.matrixWorldInverse]",
    },
    Field {
        name: "clip_from_view",
        kind: "mat4x4<f32>",
        meaning: "the projection matrix, perspective ([3][3] = 0) or orthographic ([3][3] = 1); any near/far planes, reversed or not",
        source: "the camera's projection matrix [camera.projectionMatrix]",
    },
    Field {
        name: "viewport",
        kind: "vec4<f32>",
        meaning: "x: viewport width, y: viewport height (pixels); z: depth range, 0 when NDC z ∈ [0, 1] is the depth (WebGPU, Vulkan, Direct3D, Metal, OpenGL with glClipControl ZERO_TO_ONE, three.js with reversedDepthBuffer), 1 when NDC z ∈ [−1, 1] (OpenGL and WebGL by default, three.js by default); w: colour output, 0 sRGB-encoded (UNORM targets), 1 linear (sRGB targets)",
        source: "the render target's size in pixels and the API's depth convention [renderer.getDrawingBufferSize, renderer.capabilities.reversedDepthBuffer]",
    },
];

/// The `Solid` block: constants of the project, whose values the manifest lists.
pub const SOLID_FIELDS: [Field; 14] = [
    Field {
        name: "box_min",
        kind: "vec4<f32>",
        meaning: "xyz: shape box minimum (object units); w: repetition pitch 2·R_max",
        source: "",
    },
    Field {
        name: "box_max",
        kind: "vec4<f32>",
        meaning: "xyz: shape box maximum (object units); w: R_max",
        source: "",
    },
    Field {
        name: "variant",
        kind: "vec4<f32>",
        meaning: "e, b, c (1e30 for no chamfer limit), a — object units but b (a slope)",
        source: "",
    },
    Field {
        name: "profile",
        kind: "vec4<f32>",
        meaning: "y_top, y_bot, profile height H/W (object units), unused",
        source: "",
    },
    Field {
        name: "shape_domain",
        kind: "vec4<f32>",
        meaning: "shape map: texels per object unit, y of the top edge of row 0, width, height (texels)",
        source: "",
    },
    Field {
        name: "decode",
        kind: "vec4<f32>",
        meaning: "x, y: distance offset and scale of an RGBA8 shape map (d = x + y × B); z: derivative scale of an RGBA8 depth map; w: hit epsilon (object units)",
        source: "",
    },
    Field {
        name: "relief",
        kind: "vec4<f32>",
        meaning: "relief tiles tu, tv; depth-map width, height (texels)",
        source: "",
    },
    Field {
        name: "light",
        kind: "vec4<f32>",
        meaning: "xyz: unit direction towards the light, object space; w: ambient",
        source: "",
    },
    Field {
        name: "base_colour",
        kind: "vec4<f32>",
        meaning: "xyz: the material's base colour, linear (manifest.json's material.base_colour is sRGB-encoded); w: 1",
        source: "",
    },
    Field {
        name: "material",
        kind: "vec4<f32>",
        meaning: "x: perceptual roughness; y: metalness (glTF's pbrMetallicRoughness); z: the studio ground is drawn (0/1; vs_ground and fs_ground, before the solid); w: unused",
        source: "",
    },
    Field {
        name: "steps",
        kind: "vec4<f32>",
        meaning: "x: minimum march step (object units); y: minimum step as a fraction of one pixel's width; z: the distance is read clamped to ±z (object units; 1e30 in exports: not clamped); w: which faces of the proxy are drawn (0: back faces, as the exported shape box is drawn, the ray starts at the box; 1: front faces of a convex proxy holding the solid, the ray starts where it enters it)",
        source: "",
    },
    Field {
        name: "counts",
        kind: "vec4<f32>",
        meaning: "whole numbers: copies nx, nz; march iterations; refinement steps (bisection while the bracket is wide, regula falsi once narrow)",
        source: "",
    },
    Field {
        name: "flags",
        kind: "vec4<f32>",
        meaning: "whole numbers: x stepping (0 safe, 1 the paper's); y self-shadows (0/1); z map layouts (bits below); w write misses (0: discard, 1: background colour and zero outputs)",
        source: "",
    },
    Field {
        name: "live",
        kind: "vec4<f32>",
        meaning: "the editor's while painting: shape-map texels x0, y0, x1, y1 holding every changed edge site, beyond whose steps.z band a texel is read clamped to its distance from them; unused where steps.z is 1e30 (exports: zeros)",
        source: "",
    },
];

/// A bit of `Solid.flags.z`: which map is in the RGBA8 layout.
#[derive(Clone, Copy, Debug)]
pub struct FlagBit {
    /// Its value (1 << bit).
    pub value: u32,
    /// What setting it means.
    pub meaning: &'static str,
    /// The test the WGSL makes of it.
    pub wgsl_test: &'static str,
}

/// The bits of `flags.z`.
pub const LAYOUT_BITS: [FlagBit; 2] = [
    FlagBit {
        value: 1,
        meaning: "the shape map is `rgba8unorm` in the paper's layout (`shape_rgba8.png`; set `decode.xy`); 0: `rgba32float` (`shape.exr`, `shape_f32.bin`)",
        wgsl_test: "(u32(solid.flags.z) & 1u)",
    },
    FlagBit {
        value: 2,
        meaning: "the depth map is `rgba8unorm` (`depth_rgba8.png`; set `decode.z`); 0: `rg32float` (R and G of `depth.exr`, or `depth_f32.bin`)",
        wgsl_test: "(u32(solid.flags.z) & 2u)",
    },
];

/// One resource binding of group 0.
#[derive(Clone, Copy, Debug)]
pub struct Binding {
    /// `@binding(n)`.
    pub binding: u32,
    /// Its WGSL variable name.
    pub name: &'static str,
    /// Its WGSL declaration after `var` (`<uniform> view: View`, …).
    pub wgsl: &'static str,
    /// What to bind.
    pub what: &'static str,
    /// HLSL register.
    pub hlsl_register: &'static str,
}

/// Group 0, in binding order.
pub const BINDINGS: [Binding; 4] = [
    Binding {
        binding: 0,
        name: "view",
        wgsl: "var<uniform> view: View",
        what: "uniform buffer, struct `View` (208 bytes): set every frame",
        hlsl_register: "b0",
    },
    Binding {
        binding: 1,
        name: "solid",
        wgsl: "var<uniform> solid: Solid",
        what: "uniform buffer, struct `Solid` (224 bytes): the project's constants, values in `manifest.json`",
        hlsl_register: "b1",
    },
    Binding {
        binding: 2,
        name: "shape_map",
        wgsl: "var shape_map: texture_2d<f32>",
        what: "2-D texture, the shape map: `rgba32float` from `shape_f32.bin` or `shape.exr`, or `rgba8unorm` from `shape_rgba8.png` (flags.z & 1)",
        hlsl_register: "t2",
    },
    Binding {
        binding: 3,
        name: "depth_map",
        wgsl: "var depth_map: texture_2d<f32>",
        what: "2-D texture, the depth map: `rg32float` from `depth_f32.bin` or `depth.exr` (R, G), or `rgba8unorm` from `depth_rgba8.png` (flags.z & 2)",
        hlsl_register: "t3",
    },
];

/// A block's fields.
pub fn fields(block: Block) -> &'static [Field] {
    match block {
        Block::View => &VIEW_FIELDS,
        Block::Solid => &SOLID_FIELDS,
    }
}

/// A block's size in bytes, from the Rust mirror the renderer uploads.
pub fn block_size(block: Block) -> usize {
    match block {
        Block::View => size_of::<ViewUniforms>(),
        Block::Solid => size_of::<SolidUniforms>(),
    }
}

/// `(field, byte offset)` of a block, in order.
pub fn offsets(block: Block) -> Vec<(Field, usize)> {
    let mut offset = 0;
    fields(block)
        .iter()
        .map(|&field| {
            let at = offset;
            offset += field.size();
            (field, at)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_cover_the_uniform_blocks_exactly() {
        for block in [Block::View, Block::Solid] {
            let listed: usize = fields(block).iter().map(Field::size).sum();
            assert_eq!(listed, block_size(block), "{block:?}");
        }
        assert!(BINDINGS[0].what.contains(&format!("({} bytes)", block_size(Block::View))));
        assert!(BINDINGS[1].what.contains(&format!("({} bytes)", block_size(Block::Solid))));
    }

    #[test]
    fn the_tables_match_the_wgsl_source() {
        let wgsl = renderer::shader::REVOLUTION_WGSL;
        for (block, name) in [(Block::View, "View"), (Block::Solid, "Solid")] {
            let start = wgsl.find(&format!("struct {name} {{")).unwrap();
            let body = &wgsl[start..start + wgsl[start..].find('}').unwrap()];
            let declared: Vec<(&str, &str)> = body
                .lines()
                .skip(1)
                .filter_map(|line| line.split("//").next()?.trim().strip_suffix(','))
                .filter_map(|line| line.split_once(": "))
                .collect();
            let listed: Vec<(&str, &str)> = fields(block).iter().map(|f| (f.name, f.kind)).collect();
            assert_eq!(declared, listed, "struct {name}");
        }
        for binding in BINDINGS {
            let declaration = format!("@group(0) @binding({}) {};", binding.binding, binding.wgsl);
            assert!(wgsl.contains(&declaration), "{declaration}");
        }
        for bit in LAYOUT_BITS {
            assert!(wgsl.contains(&format!("{} != 0u", bit.wgsl_test)), "{}", bit.wgsl_test);
        }
    }
}
