//! Export for engines (`revbump export`): the baked maps (paper-layout RGBA8 PNG, 16-bit PNG,
//! float EXR), the shape box (OBJ + MTL, glTF 2.0), the shaders (WGSL, GLSL 330 core and ES 300,
//! HLSL, all from the one WGSL source through naga), raw float maps and a three.js package for
//! the web, a usage guide and a `manifest.json` that lists every file with its units and how to
//! bind it. All files of one export are written
//! together atomically: a failed export leaves nothing half-written.

pub mod interface;
mod manifest;
pub mod maps;
pub mod mesh;
pub mod shaders;
pub mod three;
mod usage;

pub use manifest::{EXAMPLE_SIZE, MANIFEST_FORMAT, MANIFEST_VERSION};

use std::path::{Path, PathBuf};

use profile_painter::bake::ShapeMap;
use renderer::maps::{ReliefTexels, ShapeTexels};
use renderer::{MapPrecision, RenderMaps};

use crate::Project;

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The profile has no ink: there is no solid to export.
    #[error("the profile is empty: paint something before exporting")]
    EmptyProfile,
    /// The project's settings are out of range.
    #[error("the project's settings are invalid: {0}")]
    BadParameter(#[from] renderer::SceneError),
    /// A shader could not be translated or validated.
    #[error("shader export failed: {0}")]
    Shader(String),
    /// An image could not be encoded.
    #[error("could not encode an image: {0}")]
    Encode(String),
    /// The files could not be written.
    #[error("could not write the export into {}: {error}", directory.display())]
    Io {
        /// The export folder.
        directory: PathBuf,
        /// The system's reason.
        error: std::io::Error,
    },
}

/// One written file.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportedFile {
    /// Its name inside the export folder.
    pub name: String,
    /// What it holds, for the manifest and the summary.
    pub what: String,
    /// Its size, bytes.
    pub bytes: usize,
}

fn add(files: &mut Vec<(ExportedFile, Vec<u8>)>, name: &str, what: String, bytes: Vec<u8>) {
    files.push((ExportedFile { name: name.into(), what, bytes: bytes.len() }, bytes));
}

/// The stages of an export, for progress bars.
pub const STAGES: [&str; 5] = ["baking maps", "encoding maps", "shape box", "shaders", "writing files"];

/// Exports `project` into `directory` (created if missing). `progress` is called at the start of
/// each of the [`STAGES`]. Returns the files written, manifest included.
pub fn export_project(
    project: &Project,
    source_name: &str,
    directory: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<ExportedFile>, ExportError> {
    project.params.validate()?;
    project.camera.validate()?;
    project.light.validate()?;
    project.quality.validate()?;

    progress(STAGES[0]);
    let maps = RenderMaps::bake(
        &project.solid_profile(),
        project.solid_height_map().as_deref(),
        &project.params,
        MapPrecision::Float,
    )
    .ok_or(ExportError::EmptyProfile)?;
    let shape_box = maps.shape_box(&project.params);
    let ShapeTexels::Float(texels) = &maps.shape else { unreachable!("baked in the float layout") };
    let ReliefTexels::Float(relief) = &maps.relief else { unreachable!("baked in the float layout") };
    let shape = ShapeMap { domain: maps.shape_domain, texels: texels.clone() };

    progress(STAGES[1]);
    let mut files: Vec<(ExportedFile, Vec<u8>)> = Vec::new();
    let range = maps::DistanceRange::of(&shape);
    let [png8, png16, exr] = maps::shape_files(&shape, range)?;
    add(&mut files, "shape_rgba8.png", "shape map, paper layout, 8 bits per channel".into(), png8);
    add(&mut files, "shape_rgba16.png", "shape map, paper layout, 16 bits per channel".into(), png16);
    add(&mut files, "shape.exr", "shape map, 32-bit float (∂d/∂r, ∂d/∂y, d, shape)".into(), exr);
    add(
        &mut files,
        "shape_f32.bin",
        "shape map, raw float32 little-endian RGBA, row 0 first (for the web)".into(),
        texels.iter().flatten().flat_map(|v| v.to_le_bytes()).collect(),
    );
    add(
        &mut files,
        "depth_f32.bin",
        "depth map, raw float32 little-endian RG (∂H/∂u, ∂H/∂v), row 0 first (for the web)".into(),
        relief.iter().flatten().flat_map(|v| v.to_le_bytes()).collect(),
    );
    let depth = match &project.height_map {
        Some(height_map) => {
            let depth = maps::bake_depth(height_map);
            let ([png8, png16, exr], scale) = maps::depth_files(&depth, height_map)?;
            add(&mut files, "depth_rgba8.png", "depth map, 8 bits per channel".into(), png8);
            add(&mut files, "depth_rgba16.png", "depth map, 16 bits per channel".into(), png16);
            add(&mut files, "depth.exr", "depth map, 32-bit float (∂H/∂u, ∂H/∂v, H, 1)".into(), exr);
            Some(([depth.width, depth.height], scale))
        }
        None => None,
    };

    progress(STAGES[2]);
    let extras = manifest::gltf_extras(project);
    let (obj, mtl) = mesh::obj_and_mtl(&shape_box, "shape_box.mtl", "shape_rgba8.png");
    add(
        &mut files,
        "shape_box.obj",
        "shape box, Wavefront OBJ (vt u v w = object-space position)".into(),
        obj.into_bytes(),
    );
    add(&mut files, "shape_box.mtl", "shape box material".into(), mtl.into_bytes());
    let (gltf, bin) =
        mesh::gltf(&shape_box, "shape_box.bin", extras, project.metres_per_unit(), &project.material);
    add(&mut files, "shape_box.gltf", "shape box, glTF 2.0 (parameters in extras)".into(), gltf.into_bytes());
    add(&mut files, "shape_box.bin", "shape box, glTF buffer".into(), bin);

    progress(STAGES[3]);
    let shaders = shaders::shader_files()?;
    for shader in &shaders.files {
        add(&mut files, &shader.name, shader.kind.clone(), shader.text.clone().into_bytes());
    }
    add(
        &mut files,
        "USAGE.md",
        "how to bind the maps, uniforms and mesh in each language".into(),
        usage::usage_guide(&shaders.glsl_names).into_bytes(),
    );
    for (name, what, text) in three::package_files(&shaders) {
        add(&mut files, &name, what.into(), text.into_bytes());
    }

    progress(STAGES[4]);
    let listed: Vec<ExportedFile> = files.iter().map(|(file, _)| file.clone()).collect();
    let manifest_json = manifest::manifest(&manifest::ManifestInput {
        project,
        source_name,
        maps: &maps,
        shape_box: &shape_box,
        range,
        depth,
        glsl_names: &shaders.glsl_names,
        files: &listed,
    });
    add(
        &mut files,
        "manifest.json",
        "this list, units, parameters and bindings".into(),
        manifest_json.into_bytes(),
    );

    std::fs::create_dir_all(directory.join(three::FOLDER))
        .map_err(|error| ExportError::Io { directory: directory.to_path_buf(), error })?;
    let paths: Vec<(PathBuf, &[u8])> =
        files.iter().map(|(file, bytes)| (directory.join(&file.name), bytes.as_slice())).collect();
    let borrowed: Vec<(&Path, &[u8])> = paths.iter().map(|(path, bytes)| (path.as_path(), *bytes)).collect();
    crate::file::write_files_atomically(&borrowed)
        .map_err(|error| ExportError::Io { directory: directory.to_path_buf(), error })?;
    Ok(files.into_iter().map(|(file, _)| file).collect())
}
