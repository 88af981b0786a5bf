//! `USAGE.md`, written from the same tables as `manifest.json` ([`super::interface`] and the
//! GLSL names naga reported), so the guide names exactly the fields, bits and bindings the
//! shader has.

use std::fmt::Write;

use super::interface::{self, BINDINGS, Block, LAYOUT_BITS};
use super::shaders::{ENTRY_POINTS, GlslNames};

fn table(out: &mut String, block: Block) {
    out.push_str("| offset | field | type | meaning |\n|---:|---|---|---|\n");
    for (field, offset) in interface::offsets(block) {
        let block_name = match block {
            Block::View => "view",
            Block::Solid => "solid",
        };
        let _ = writeln!(
            out,
            "| {offset} | `{block_name}.{}` | `{}` | {} |",
            field.name, field.kind, field.meaning
        );
    }
}

/// The guide's text.
pub fn usage_guide(names: &GlslNames) -> String {
    let mut out = String::new();
    out.push_str(
        "# Using a revbump export\n\n\
         Everything here comes from one project and is generated with `manifest.json` from the same \
         tables: the files, units, parameters, both uniform blocks with each field's offset and the \
         project's values, the bindings and the GLSL names.\n\n\
         ## What to draw\n\n\
         Draw the **shape box** (`shape_box.obj` or `shape_box.gltf`: 8 corners, 12 triangles) with \
         the ray-march shader, with the engine's usual depth test and depth writes. Cull **front** \
         faces (draw back faces) so the camera may be inside the box. Each vertex's position is its \
         point in revbump object space (the OBJ's `vt u v w`, the glTF attribute `_REVBUMP_OBJECT`, \
         equal to the box's own positions). The profile's width is one object unit; +Y is up; the \
         revolution axis is the Y axis. The shader needs no window coordinates: no viewport origin, \
         no y flip, on every API.\n\n\
         ## Per frame: `View` (binding 0)\n\n\
         An engine sets only what it already has:\n\n",
    );
    for field in interface::VIEW_FIELDS {
        let _ = writeln!(out, "- `view.{}`: {}.", field.name, field.source);
    }
    out.push('\n');
    table(&mut out, Block::View);
    out.push_str(
        "\nA model transform gives the same picture as moving the camera the other way. The depth \
         switch `view.viewport.z` is the only convention to choose: a reversed depth buffer needs \
         nothing more, its projection matrix already maps near to 1 (test *greater*).\n\n\
         ## Constants: `Solid` (binding 1)\n\n\
         Upload once: `manifest.json` → `uniforms.solid.fields[].value` has every value of this \
         project. Counts and flags are whole numbers stored as floats.\n\n",
    );
    table(&mut out, Block::Solid);
    out.push_str("\nBits of `solid.flags.z`:\n\n");
    for bit in LAYOUT_BITS {
        let _ = writeln!(out, "- `{}`: {}", bit.value, bit.meaning);
    }
    out.push_str("\n## Resources (group 0)\n\n| binding | name | what | HLSL |\n|---|---|---|---|\n");
    for binding in BINDINGS {
        let _ = writeln!(
            out,
            "| {} | `{}` | {} | `{}` |",
            binding.binding, binding.name, binding.what, binding.hlsl_register
        );
    }
    out.push_str(
        "\nBoth textures are read with `textureLoad` / `texelFetch` and filtered in the shader: no \
         sampler, no mipmaps, no sRGB decoding, row 0 of the file in texel row 0 (`*_f32.bin` are \
         row 0 first; an EXR loader or a PNG loader that flips rows must be told not to).\n\n\
         ## Entry points\n\n",
    );
    for entry in &ENTRY_POINTS {
        let _ = writeln!(out, "- `{}`: {}.", entry.name, entry.purpose);
    }
    let _ = write!(
        out,
        "\n## Per target\n\n\
         ### three.js\n\n\
         Use the package in `three/`: `import {{ RevbumpObject }} from './three/revbump.js'`, then \
         `const object = await RevbumpObject.load('./manifest.json', {{ shading: 'standard' }})` \
         gives a `THREE.Mesh` to add to any scene, move, parent and light as usual; \
         `three/example.html` is a complete page. It sets `view` from `object.matrixWorld`, \
         `camera.matrixWorldInverse`, `camera.projectionMatrix` and the drawing buffer before each \
         render, and `viewport.z` from `renderer.capabilities.reversedDepthBuffer`. It draws the \
         object only: the editor's studio ground (`light.ground` in `manifest.json`, drawn by \
         `vs_ground` / `fs_ground` of `revolution.wgsl` in `revbump render`) is not part of it, \
         so with `light.ground` on, `'revbump'` shading shows the object as `revbump render` \
         does without its ground; a scene's own floor takes its place.\n\n\
         ### WebGPU / wgpu (WGSL)\n\n\
         `revolution.wgsl`, entry points above; the vertex input is `@location(0)` position: \
         vec3<f32>. Depth range 0 (`view.viewport.z = 0`). It declares six pipeline-overridable \
         constants, `SHAPE_RGBA8` (`solid.flags.z` bit 0), `LIVE_CLAMP` (`solid.steps.z` < 1e30), \
         `REPEATED` (`solid.counts.xy` above 1), `SELF_SHADOW` (`solid.flags.y`), `BUMPED` \
         (`solid.variant.w` ≠ 0) and `REFINED` (`solid.counts.w` ≥ 1): i32, −1 by default, which reads the choice \
         from `solid` at run time. A pipeline may set each to 0 or 1 where `solid` agrees, and \
         the compiler then drops the paths the frames never take (on a software rasterizer every \
         path of a branch costs); the GLSL and HLSL files are the defaults.\n\n\
         ### OpenGL / GLES (GLSL)\n\n\
         `revolution.*.glsl` (GLSL 330 core) and `revolution_es300.*.glsl` (GLSL ES 300, WebGL 2), one \
         file per entry point: `vert`, `frag`, `geometry.frag`, `depth.frag`. They use the engine's \
         matrices as they are (no flips, no clip-control calls); set `view.viewport.z = 1` for \
         OpenGL's default depth range, 0 with `glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)`. Names:\n\n\
         - vertex input: `{}` (vec3, the box corner);\n\
         - uniform blocks: `{}` (vertex) and `{}` (fragment), both the `View` data; `{}` (fragment), \
         the `Solid` data (std140);\n\
         - samplers: `{}` (shape map), `{}` (depth map);\n\
         - fragment outputs `_fs2p_location0`… in location order, then `gl_FragDepth`.\n\n\
         A program that puts its own `#version` line first (three.js does) takes the text without \
         the file's first line.\n\n\
         ### Direct3D / Unity / Unreal (HLSL)\n\n\
         `revolution.hlsl` (shader model 5.1): entry points above; constant buffers `b0` (`View`) and \
         `b1` (`Solid`), textures `t2` and `t3`, space 0. The matrices are column-major as uploaded. \
         Direct3D's depth range is 0 (`view.viewport.z = 0`). In Unity and Unreal pass the object's \
         model matrix, the camera's view and projection matrices as the engine gives them to shaders \
         (Unity: `unity_ObjectToWorld`, `UNITY_MATRIX_V`, `UNITY_MATRIX_P`; both engines use a \
         reversed depth buffer on Direct3D, which needs no switch).\n\n\
         ## Units\n\n\
         Distances (d, e, c, positions) are in object units; b is a slope. The shape map's texel (i, j) \
         has its centre at r = (i + ½) / texels_per_unit, y = y_max − (j + ½) / texels_per_unit (row 0 \
         at the top). The depth map's u runs once around the axis, v down the profile's height.\n",
        names.position_attribute,
        names.view_block_vertex,
        names.view_block_fragment,
        names.solid_block,
        names.shape_map,
        names.depth_map,
    );
    out
}
