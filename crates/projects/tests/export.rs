//! `projects::export` read back with other people's readers: the OBJ with tobj, the glTF with
//! the gltf crate, the maps with the image crate; the exported WGSL re-validated by naga; the
//! manifest lists exactly the files written.

use std::path::Path;

use profile_painter::bake::{ShapeBakeOptions, bake_depth_map, bake_shape_map};
use projects::Project;
use projects::export::{ExportError, export_project};
use renderer::{MapPrecision, RenderMaps};

fn export_example(directory: &Path) -> (Project, Vec<projects::export::ExportedFile>) {
    let project = Project::example();
    let mut stages = Vec::new();
    let files =
        export_project(&project, "example", directory, &mut |stage| stages.push(stage.to_owned())).unwrap();
    assert_eq!(stages, projects::export::STAGES.map(str::to_owned));
    (project, files)
}

fn shape_box(project: &Project) -> renderer::ShapeBox {
    let maps =
        RenderMaps::bake(&project.profile, project.height_map.as_ref(), &project.params, MapPrecision::Float)
            .unwrap();
    maps.shape_box(&project.params)
}

#[test]
fn obj_and_gltf_read_back_as_the_renderers_shape_box() {
    let dir = tempfile::tempdir().unwrap();
    let (project, _) = export_example(dir.path());
    let expected = shape_box(&project);
    let corners: Vec<[f32; 3]> = expected.corners().iter().map(|c| c.to_array()).collect();

    // OBJ through tobj: 8 positions, 12 triangles, texture coordinates u v of each corner.
    let (models, materials) = tobj::load_obj(
        dir.path().join("shape_box.obj"),
        &tobj::LoadOptions { single_index: true, ..Default::default() },
    )
    .unwrap();
    assert_eq!(models.len(), 1);
    assert_eq!(materials.unwrap().len(), 1);
    let mesh = &models[0].mesh;
    assert_eq!(mesh.indices.len(), 36);
    let positions: Vec<[f32; 3]> = mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    for p in &positions {
        assert!(corners.contains(p), "{p:?} is not a corner of the shape box");
        for axis in 0..3 {
            assert!(p[axis] >= expected.min[axis] && p[axis] <= expected.max[axis]);
        }
    }
    for (p, uv) in positions.iter().zip(mesh.texcoords.chunks_exact(2)) {
        assert_eq!([p[0], p[1]], [uv[0], uv[1]], "vt u v is the object-space x y");
    }
    // tobj keeps two texture components; the third (w = z) is read here directly.
    let obj = std::fs::read_to_string(dir.path().join("shape_box.obj")).unwrap();
    let vt: Vec<[f32; 3]> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("vt "))
        .map(|l| {
            let v: Vec<f32> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert_eq!(vt, corners);

    // glTF through the gltf crate: positions, the object-space attribute, indices, bounds, extras.
    let (document, buffers, _) = gltf::import(dir.path().join("shape_box.gltf")).unwrap();
    let mesh = document.meshes().next().unwrap();
    let primitive = mesh.primitives().next().unwrap();
    let reader = primitive.reader(|buffer| Some(&buffers[buffer.index()]));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    assert_eq!(positions, corners);
    let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    let expected_indices: Vec<u32> =
        renderer::ShapeBox::TRIANGLES.iter().flatten().map(|&i| i as u32).collect();
    assert_eq!(indices, expected_indices);
    let bounds = primitive.bounding_box();
    assert_eq!(bounds.min, expected.min.to_array());
    assert_eq!(bounds.max, expected.max.to_array());
    let (_, object) = primitive
        .attributes()
        .find(|(semantic, _)| *semantic == gltf::Semantic::Extras("REVBUMP_OBJECT".into()))
        .expect("the _REVBUMP_OBJECT attribute");
    let object: Vec<[f32; 3]> =
        gltf::accessor::Iter::<[f32; 3]>::new(object, |buffer| Some(&buffers[buffer.index()][..]))
            .unwrap()
            .collect();
    assert_eq!(object, corners);
    let extras = mesh.extras().as_ref().expect("extras on the mesh").get();
    let extras: serde_json::Value = serde_json::from_str(extras).unwrap();
    assert_eq!(extras["revbump"]["params"]["bump"].as_f64().unwrap() as f32, project.params.bump);
}

#[test]
fn maps_read_back_equal_the_bake_within_their_precision() {
    let dir = tempfile::tempdir().unwrap();
    let (project, _) = export_example(dir.path());
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    let maps =
        RenderMaps::bake(&project.profile, project.height_map.as_ref(), &project.params, MapPrecision::Float)
            .unwrap();
    let shape = bake_shape_map(&project.profile, ShapeBakeOptions { pad_texels: maps.pad_texels });
    let offset = manifest["shape_map"]["distance_offset"].as_f64().unwrap() as f32;
    let scale = manifest["shape_map"]["distance_scale"].as_f64().unwrap() as f32;
    assert_eq!(manifest["shape_map"]["size"][0], shape.domain.width);

    let exr = image::open(dir.path().join("shape.exr")).unwrap().into_rgba32f();
    let png16 = image::open(dir.path().join("shape_rgba16.png")).unwrap().into_rgba16();
    let png8 = image::open(dir.path().join("shape_rgba8.png")).unwrap().into_rgba8();
    assert_eq!(exr.dimensions(), (shape.domain.width, shape.domain.height));
    for (k, texel) in shape.texels.iter().enumerate() {
        let (x, y) = ((k as u32) % shape.domain.width, (k as u32) / shape.domain.width);
        assert_eq!(exr.get_pixel(x, y).0, *texel, "EXR texel ({x}, {y})");
        let decode = |raw: [f32; 4], quantum: f32| {
            let got = [raw[0] * 2.0 - 1.0, raw[1] * 2.0 - 1.0, offset + scale * raw[2], raw[3]];
            let tolerance = [quantum, quantum, 0.5 * quantum * scale + 1e-6, 0.0];
            for c in 0..4 {
                assert!(
                    (got[c] - texel[c]).abs() <= tolerance[c] + 1e-6,
                    "({x}, {y}) channel {c}: {} vs {}",
                    got[c],
                    texel[c]
                );
            }
        };
        decode(png16.get_pixel(x, y).0.map(|v| v as f32 / 65535.0), 1.0 / 65535.0);
        decode(png8.get_pixel(x, y).0.map(|v| v as f32 / 255.0), 1.0 / 255.0);
    }

    let height_map = project.height_map.as_ref().unwrap();
    let depth = bake_depth_map(height_map);
    let derivative_scale = manifest["depth_map"]["derivative_scale"].as_f64().unwrap() as f32;
    let exr = image::open(dir.path().join("depth.exr")).unwrap().into_rgba32f();
    let png16 = image::open(dir.path().join("depth_rgba16.png")).unwrap().into_rgba16();
    for (k, texel) in depth.texels.iter().enumerate() {
        let (x, y) = ((k as u32) % depth.width, (k as u32) / depth.width);
        let e = exr.get_pixel(x, y).0;
        assert_eq!([e[0], e[1]], *texel);
        let p = png16.get_pixel(x, y).0;
        for c in 0..2 {
            let got = (p[c] as f32 - 32768.0) / 32767.0 * derivative_scale;
            assert!((got - texel[c]).abs() <= derivative_scale / 32767.0, "depth ({x}, {y}) {c}");
        }
    }
}

#[test]
fn shaders_validate_and_the_manifest_lists_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let (_, files) = export_example(dir.path());
    let wgsl = std::fs::read_to_string(dir.path().join("revolution.wgsl")).unwrap();
    let module = naga::front::wgsl::parse_str(&wgsl).unwrap();
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap();
    for (file, needles) in [
        ("revolution.vert.glsl", &["#version 330 core", "void main()"][..]),
        ("revolution.frag.glsl", &["#version 330 core", "gl_FragDepth"]),
        ("revolution_es300.frag.glsl", &["#version 300 es", "gl_FragDepth"]),
        ("revolution_es300.geometry.frag.glsl", &["#version 300 es", "gl_FragDepth"]),
        ("revolution_es300.depth.frag.glsl", &["#version 300 es", "gl_FragDepth"]),
        (
            "revolution.hlsl",
            &["vs_main", "fs_main", "fs_geometry", "fs_depth", "register(t2)", "register(b1)"],
        ),
        ("three/shaders.js", &["export const vertexShader", "export const geometryChunk"]),
        ("three/revbump.js", &["export class RevbumpObject"]),
    ] {
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        for needle in needles {
            assert!(text.contains(needle), "{file} lacks {needle}");
        }
    }
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    let mut listed: Vec<String> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["file"].as_str().unwrap().to_owned())
        .collect();
    listed.push("manifest.json".into());
    listed.sort();
    let mut on_disk: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name != "three")
        .chain(
            std::fs::read_dir(dir.path().join("three"))
                .unwrap()
                .map(|e| format!("three/{}", e.unwrap().file_name().to_string_lossy())),
        )
        .collect();
    on_disk.sort();
    assert_eq!(listed, on_disk);
    for file in &files {
        assert_eq!(std::fs::metadata(dir.path().join(&file.name)).unwrap().len() as usize, file.bytes);
    }
    assert_eq!(manifest["uniforms"]["view"]["size_bytes"], 208);
    assert_eq!(manifest["uniforms"]["solid"]["size_bytes"], 224);
}

#[test]
fn an_empty_profile_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let project = Project::new(profile_painter::Profile::new(32, 32).unwrap(), None);
    let error = export_project(&project, "empty", &out, &mut |_| {}).unwrap_err();
    assert!(matches!(error, ExportError::EmptyProfile), "{error}");
    assert!(!out.exists());
}

#[test]
fn the_real_height_scales_the_gltf_node_and_is_in_the_manifest() {
    for real_height_m in [None, Some(0.3f32)] {
        let dir = tempfile::tempdir().unwrap();
        let project = Project { real_height_m, ..Project::example() };
        export_project(&project, "example", dir.path(), &mut |_| {}).unwrap();
        let (document, _, _) = gltf::import(dir.path().join("shape_box.gltf")).unwrap();
        let node = document.nodes().next().unwrap();
        let (_, _, scale) = node.transform().decomposed();
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
        match real_height_m {
            None => {
                assert_eq!(scale, [1.0; 3]);
                assert!(manifest["real_size"].is_null());
            }
            Some(height) => {
                // The solid spans y_bot - e .. y_top + e; scaled, that is the real height.
                let (y_top, y_bot) = project.profile.y_extent().unwrap();
                let expected = height / (y_top - y_bot + 2.0 * project.params.extension);
                for s in scale {
                    assert!((s - expected).abs() < 1e-6 * expected, "node scale {s}, expected {expected}");
                }
                assert!((manifest["real_size"]["height_m"].as_f64().unwrap() - height as f64).abs() < 1e-6);
                let per_unit = manifest["real_size"]["metres_per_unit"].as_f64().unwrap();
                assert!((per_unit - expected as f64).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn the_material_reaches_the_gltf_and_the_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let material = renderer::Material { base_colour: [0.93, 0.74, 0.38], roughness: 0.32, metalness: 1.0 };
    let project = Project { material, ..Project::example() };
    export_project(&project, "brass", dir.path(), &mut |_| {}).unwrap();
    let (document, _, _) = gltf::import(dir.path().join("shape_box.gltf")).unwrap();
    let primitive = document.meshes().next().unwrap().primitives().next().unwrap();
    let pbr = primitive.material().pbr_metallic_roughness();
    let linear = material.linear_base_colour();
    assert_eq!(pbr.base_color_factor(), [linear[0], linear[1], linear[2], 1.0]);
    assert_eq!((pbr.metallic_factor(), pbr.roughness_factor()), (1.0, 0.32));
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["material"]["metalness"], 1.0);
    assert_eq!(manifest["material"]["base_colour_linear"][0].as_f64().unwrap() as f32, linear[0]);
    // The shader's uniform carries the same linear colour.
    let fields = manifest["uniforms"]["solid"]["fields"].as_array().unwrap();
    let base = fields.iter().find(|f| f["name"] == "base_colour").expect("solid.base_colour");
    assert_eq!(base["value"][2].as_f64().unwrap() as f32, linear[2]);
}
