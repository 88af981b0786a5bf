//! Engine shaders from the one WGSL source: the WGSL itself, GLSL 330 core and GLSL ES 300
//! (one file per stage) and HLSL (shader model 5.1, both entry points), translated by naga from
//! the validated module, so every exported file comes from IR that passed naga's validator.

use naga::back::{glsl, hlsl};
use naga::valid::{Capabilities, ValidationFlags, Validator};

use super::ExportError;

/// One exported shader file.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderFile {
    /// File name inside the export folder.
    pub name: String,
    /// Its text.
    pub text: String,
    /// Language and stage, for the manifest ("glsl 330 core, vertex", …).
    pub kind: String,
}

/// The vertex and fragment entry points engines use (the editor-only ones are left out).
pub const ENTRY_POINTS: [(naga::ShaderStage, &str, &str); 2] =
    [(naga::ShaderStage::Vertex, "vs_main", "vert"), (naga::ShaderStage::Fragment, "fs_main", "frag")];

fn parse_and_validate() -> Result<(naga::Module, naga::valid::ModuleInfo), ExportError> {
    let module = naga::front::wgsl::parse_str(renderer::shader::REVOLUTION_WGSL)
        .map_err(|e| ExportError::Shader(format!("the WGSL source does not parse: {e}")))?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .map_err(|e| ExportError::Shader(format!("the WGSL source does not validate: {e}")))?;
    Ok((module, info))
}

/// Every exported shader: `revolution.wgsl`, `revolution.{vert,frag}.glsl` (330 core),
/// `revolution_es300.{vert,frag}.glsl`, `revolution.hlsl`.
pub fn shader_files() -> Result<Vec<ShaderFile>, ExportError> {
    let (module, info) = parse_and_validate()?;
    let mut files = vec![ShaderFile {
        name: "revolution.wgsl".into(),
        text: renderer::shader::REVOLUTION_WGSL.into(),
        kind: "wgsl".into(),
    }];
    for (version, prefix, label) in [
        (glsl::Version::Desktop(330), "revolution", "glsl 330 core"),
        (glsl::Version::new_gles(300), "revolution_es300", "glsl es 300"),
    ] {
        for (stage, entry_point, suffix) in ENTRY_POINTS {
            let options = glsl::Options {
                version,
                writer_flags: glsl::WriterFlags::empty(),
                ..glsl::Options::default()
            };
            let pipeline = glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: entry_point.into(),
                multiview: None,
            };
            let mut text = String::new();
            let mut writer =
                glsl::Writer::new(&mut text, &module, &info, &options, &pipeline, Default::default())
                    .map_err(|e| ExportError::Shader(format!("{label} {entry_point}: {e}")))?;
            writer.write().map_err(|e| ExportError::Shader(format!("{label} {entry_point}: {e}")))?;
            files.push(ShaderFile {
                name: format!("{prefix}.{suffix}.glsl"),
                text,
                kind: format!("{label}, {} stage, entry point {entry_point}", stage_name(stage)),
            });
        }
    }
    let options = hlsl::Options { shader_model: hlsl::ShaderModel::V5_1, ..hlsl::Options::default() };
    let pipeline = hlsl::PipelineOptions { entry_point: None };
    let mut text = String::new();
    let fragment = hlsl::FragmentEntryPoint::new(&module, "fs_main");
    hlsl::Writer::new(&mut text, &options, &pipeline)
        .write(&module, &info, fragment.as_ref())
        .map_err(|e| ExportError::Shader(format!("hlsl: {e}")))?;
    files.push(ShaderFile {
        name: "revolution.hlsl".into(),
        text,
        kind: "hlsl shader model 5.1, entry points vs_main (vertex) and fs_main (pixel)".into(),
    });
    Ok(files)
}

fn stage_name(stage: naga::ShaderStage) -> &'static str {
    match stage {
        naga::ShaderStage::Vertex => "vertex",
        naga::ShaderStage::Fragment => "fragment",
        _ => "other",
    }
}
