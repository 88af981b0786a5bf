//! The shape box as a mesh engines import: Wavefront OBJ + MTL and glTF 2.0 (`.gltf` + `.bin`).
//!
//! The box is the renderer's own ([`renderer::RenderMaps::shape_box`]): 8 corners, 12 triangles,
//! counter-clockwise seen from outside. Its 3-D texture coordinates are the corners' positions
//! in revbump's object space (the profile's width is one unit, +Y up, the revolution axis is
//! the Y axis): the shader marches in those coordinates, so an engine may place, scale and
//! rotate the mesh freely and still hand the shader the object-space point of each fragment.
//! In OBJ they are `vt u v w` lines; glTF has no 3-component TEXCOORD, so they are the
//! application attribute `_REVBUMP_OBJECT` (VEC3 float) next to POSITION (equal to it here).

use renderer::ShapeBox;
use serde_json::json;

/// Name of the glTF attribute holding the object-space coordinates.
pub const GLTF_OBJECT_ATTRIBUTE: &str = "_REVBUMP_OBJECT";

/// Outward normals of the box faces, in the order of [`ShapeBox::TRIANGLES`] (two per face).
const FACE_NORMALS: [[f32; 3]; 6] =
    [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0]];

/// The OBJ text (referencing `material_file`), and the MTL text.
pub fn obj_and_mtl(shape_box: &ShapeBox, material_file: &str, shape_map: &str) -> (String, String) {
    let mut obj = String::new();
    obj.push_str("# revbump shape box: 8 corners, 12 triangles, counter-clockwise from outside.\n");
    obj.push_str("# vt u v w = the corner in revbump object space (profile width = 1, +Y up, axis = Y);\n");
    obj.push_str("# feed it to the shader as the object-space position. Draw back faces (cull front\n");
    obj.push_str("# faces) so the camera may be inside the box.\n");
    obj.push_str(&format!("mtllib {material_file}\no revbump_shape_box\n"));
    let corners = shape_box.corners();
    for c in &corners {
        obj.push_str(&format!("v {} {} {}\n", c.x, c.y, c.z));
    }
    for c in &corners {
        obj.push_str(&format!("vt {} {} {}\n", c.x, c.y, c.z));
    }
    for n in FACE_NORMALS {
        obj.push_str(&format!("vn {} {} {}\n", n[0], n[1], n[2]));
    }
    obj.push_str("usemtl revbump_shape_box\ns off\n");
    for (k, triangle) in ShapeBox::TRIANGLES.iter().enumerate() {
        let n = k / 2 + 1;
        let [a, b, c] = triangle.map(|i| i + 1);
        obj.push_str(&format!("f {a}/{a}/{n} {b}/{b}/{n} {c}/{c}/{n}\n"));
    }
    let mtl = format!(
        "# revbump shape box material: the surface is made by the exported ray-march shader.\n\
         # The shape map is bound as a texture the shader reads with texelFetch / textureLoad.\n\
         newmtl revbump_shape_box\nKd 0.8 0.8 0.8\nd 1\nillum 1\nmap_Kd {shape_map}\n"
    );
    (obj, mtl)
}

/// The glTF JSON (referencing `bin_file`) and the binary buffer. `extras` is stored on the
/// mesh and the node (the variant parameters and how to bind the maps).
pub fn gltf(
    shape_box: &ShapeBox,
    bin_file: &str,
    extras: serde_json::Value,
    metres_per_unit: Option<f32>,
    material: &renderer::Material,
) -> (String, Vec<u8>) {
    let corners = shape_box.corners();
    let mut bin = Vec::new();
    for c in &corners {
        for v in [c.x, c.y, c.z] {
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    let positions_bytes = bin.len();
    for triangle in ShapeBox::TRIANGLES {
        for i in triangle {
            bin.extend_from_slice(&i.to_le_bytes());
        }
    }
    let indices_bytes = bin.len() - positions_bytes;
    let (min, max) = (shape_box.min, shape_box.max);
    let linear = material.linear_base_colour();
    let mut node = json!({ "mesh": 0, "name": "revbump_shape_box", "extras": extras.clone() });
    if let Some(scale) = metres_per_unit {
        // glTF's unit is the metre: the node's scale gives the object its real size.
        node["scale"] = json!([scale, scale, scale]);
    }
    let document = json!({
        "asset": { "version": "2.0", "generator": concat!("revbump ", env!("CARGO_PKG_VERSION")) },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [node],
        "meshes": [{
            "name": "revbump_shape_box",
            "primitives": [{
                "attributes": { "POSITION": 0, GLTF_OBJECT_ATTRIBUTE: 0 },
                "indices": 1,
                "material": 0,
                "mode": 4
            }],
            "extras": extras
        }],
        // What engines that shade the box themselves show: the project's material.
        "materials": [{
            "name": "revbump",
            "pbrMetallicRoughness": {
                "baseColorFactor": [linear[0], linear[1], linear[2], 1.0],
                "metallicFactor": material.metalness,
                "roughnessFactor": material.roughness
            }
        }],
        "buffers": [{ "uri": bin_file, "byteLength": bin.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": positions_bytes, "target": 34962 },
            { "buffer": 0, "byteOffset": positions_bytes, "byteLength": indices_bytes, "target": 34963 }
        ],
        "accessors": [
            {
                "bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                "min": [min.x, min.y, min.z], "max": [max.x, max.y, max.z]
            },
            { "bufferView": 1, "componentType": 5123, "count": ShapeBox::TRIANGLES.len() * 3, "type": "SCALAR" }
        ]
    });
    let text = serde_json::to_string_pretty(&document).expect("a JSON value always serializes");
    (text, bin)
}
