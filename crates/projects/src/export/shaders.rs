//! Engine shaders from the one WGSL source: the WGSL itself, GLSL 330 core and GLSL ES 300
//! (one file per stage and entry point) and HLSL (shader model 5.1, every entry point),
//! translated by naga from the validated module, so every exported file comes from IR that
//! passed naga's validator. The GLSL names naga gives the blocks, samplers and vertex input are
//! read back from its reflection and the text, for the manifest, `USAGE.md` and the three.js
//! package.

use naga::back::{glsl, hlsl};
use naga::valid::{Capabilities, ValidationFlags, Validator};
use serde::Serialize;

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

/// An entry point engines use, the file-name part it gets and what it is for.
pub struct EntryPoint {
    /// Stage.
    pub stage: naga::ShaderStage,
    /// Name in the WGSL.
    pub name: &'static str,
    /// File-name part of its GLSL files.
    pub file_part: &'static str,
    /// What it is for.
    pub purpose: &'static str,
}

/// The entry points engines use (the editor-only and benchmark ones are left out).
pub const ENTRY_POINTS: [EntryPoint; 5] = [
    EntryPoint {
        stage: naga::ShaderStage::Vertex,
        name: "vs_main",
        file_part: "vert",
        purpose: "the shape box: clip position, the box point and the eye in object space",
    },
    EntryPoint {
        stage: naga::ShaderStage::Fragment,
        name: "fs_main",
        file_part: "frag",
        purpose: "the project's shading (location 0), hit and position (1), normal and steps (2), depth",
    },
    EntryPoint {
        stage: naga::ShaderStage::Fragment,
        name: "fs_geometry",
        file_part: "geometry.frag",
        purpose: "for the engine's own lighting: view-space hit position (location 0) and bumped normal (1), depth",
    },
    EntryPoint {
        stage: naga::ShaderStage::Fragment,
        name: "fs_depth",
        file_part: "depth.frag",
        purpose: "depth only, for shadow maps and depth pre-passes",
    },
    EntryPoint {
        stage: naga::ShaderStage::Vertex,
        name: "vs_instanced",
        file_part: "instanced.vert",
        purpose: "instances anywhere: the box with a per-instance model matrix (columns at locations 1–4, after view.world_from_object), for hardware instancing",
    },
];

/// The names naga's GLSL gives the shader's interface (the same in GLSL 330 and ES 300).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GlslNames {
    /// The vertex input: the box corner, object space (vec3).
    pub position_attribute: String,
    /// The uniform block of `View` in the vertex stage.
    pub view_block_vertex: String,
    /// The uniform block of `View` in the fragment stage.
    pub view_block_fragment: String,
    /// The uniform block of `Solid` (fragment stage only).
    pub solid_block: String,
    /// The `sampler2D` of the shape map.
    pub shape_map: String,
    /// The `sampler2D` of the depth map.
    pub depth_map: String,
}

fn parse_and_validate() -> Result<(naga::Module, naga::valid::ModuleInfo), ExportError> {
    let module = naga::front::wgsl::parse_str(renderer::shader::REVOLUTION_WGSL)
        .map_err(|e| ExportError::Shader(format!("the WGSL source does not parse: {e}")))?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .map_err(|e| ExportError::Shader(format!("the WGSL source does not validate: {e}")))?;
    // The pipeline-overridable constants at their defaults (every choice read from `solid` at
    // run time: `renderer::gpu::Specialization::GENERIC`): GLSL and HLSL have no overrides.
    let (module, info) =
        naga::back::pipeline_constants::process_overrides(&module, &info, None, &Default::default())
            .map_err(|e| ExportError::Shader(format!("the WGSL source's overrides: {e}")))?;
    Ok((module.into_owned(), info.into_owned()))
}

/// One GLSL translation and naga's reflection of it.
struct Glsl {
    text: String,
    reflection: glsl::ReflectionInfo,
}

fn translate_glsl(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    version: glsl::Version,
    entry: &EntryPoint,
) -> Result<Glsl, ExportError> {
    let options =
        glsl::Options { version, writer_flags: glsl::WriterFlags::empty(), ..glsl::Options::default() };
    let pipeline =
        glsl::PipelineOptions { shader_stage: entry.stage, entry_point: entry.name.into(), multiview: None };
    let fail = |e: &dyn std::fmt::Display| ExportError::Shader(format!("glsl {version} {}: {e}", entry.name));
    let mut text = String::new();
    let mut writer = glsl::Writer::new(&mut text, module, info, &options, &pipeline, Default::default())
        .map_err(|e| fail(&e))?;
    let reflection = writer.write().map_err(|e| fail(&e))?;
    Ok(Glsl { text, reflection })
}

/// The name naga gave the uniform block or sampler of `@binding(binding)`.
fn binding_name(module: &naga::Module, glsl: &Glsl, binding: u32) -> Option<String> {
    let bound = |handle: naga::Handle<naga::GlobalVariable>| {
        module.global_variables[handle].binding.as_ref().is_some_and(|b| b.group == 0 && b.binding == binding)
    };
    let uniform = glsl.reflection.uniforms.iter().find(|(handle, _)| bound(**handle)).map(|(_, name)| name);
    let texture =
        glsl.reflection.texture_mapping.iter().find(|(_, m)| bound(m.texture)).map(|(name, _)| name);
    uniform.or(texture).cloned()
}

fn glsl_names(module: &naga::Module, vertex: &Glsl, fragment: &Glsl) -> Result<GlslNames, ExportError> {
    let missing = |what: &str| ExportError::Shader(format!("naga's GLSL has no {what}"));
    let name = |glsl: &Glsl, binding: u32, what: &str| {
        binding_name(module, glsl, binding).ok_or_else(|| missing(what))
    };
    let position_attribute = vertex
        .text
        .lines()
        .find_map(|line| line.strip_prefix("layout(location = 0) in vec3 ")?.strip_suffix(';'))
        .ok_or_else(|| missing("vertex input at location 0"))?
        .to_owned();
    Ok(GlslNames {
        position_attribute,
        view_block_vertex: name(vertex, 0, "View block in the vertex stage")?,
        view_block_fragment: name(fragment, 0, "View block in the fragment stage")?,
        solid_block: name(fragment, 1, "Solid block")?,
        shape_map: name(fragment, 2, "shape-map sampler")?,
        depth_map: name(fragment, 3, "depth-map sampler")?,
    })
}

/// The shaders of an export.
pub struct Shaders {
    /// Every file: `revolution.wgsl`; `revolution[_es300].{vert,frag,geometry.frag,depth.frag}.glsl`;
    /// `revolution.hlsl`.
    pub files: Vec<ShaderFile>,
    /// The GLSL interface names.
    pub glsl_names: GlslNames,
    /// The GLSL ES 300 text of each of [`ENTRY_POINTS`], in that order, for the three.js
    /// package.
    pub es300: Vec<String>,
}

/// Translates the WGSL source into every exported language.
pub fn shader_files() -> Result<Shaders, ExportError> {
    let (module, info) = parse_and_validate()?;
    let mut files = vec![ShaderFile {
        name: "revolution.wgsl".into(),
        text: renderer::shader::REVOLUTION_WGSL.into(),
        kind: "wgsl".into(),
    }];
    let mut es300 = Vec::new();
    let mut names = None;
    for (version, prefix, label) in [
        (glsl::Version::Desktop(330), "revolution", "glsl 330 core"),
        (glsl::Version::new_gles(300), "revolution_es300", "glsl es 300"),
    ] {
        let mut translated = Vec::new();
        for entry in &ENTRY_POINTS {
            let glsl = translate_glsl(&module, &info, version, entry)?;
            files.push(ShaderFile {
                name: format!("{prefix}.{}.glsl", entry.file_part),
                text: glsl.text.clone(),
                kind: format!("{label}, {} stage, entry point {}", stage_name(entry.stage), entry.name),
            });
            translated.push(glsl);
        }
        names = Some(glsl_names(&module, &translated[0], &translated[1])?);
        if version.is_es() {
            es300 = translated.into_iter().map(|glsl| glsl.text).collect();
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
        kind: "hlsl shader model 5.1, entry points vs_main, vs_instanced (vertex), fs_main, fs_geometry, fs_depth (pixel)"
            .into(),
    });
    let glsl_names = names.expect("two GLSL versions were translated");
    Ok(Shaders { files, glsl_names, es300 })
}

fn stage_name(stage: naga::ShaderStage) -> &'static str {
    match stage {
        naga::ShaderStage::Vertex => "vertex",
        naga::ShaderStage::Fragment => "fragment",
        _ => "other",
    }
}

/// A GLSL ES 300 program text without its `#version` line, which three.js writes itself.
pub fn without_version_line(text: &str) -> String {
    text.lines().filter(|line| !line.starts_with("#version")).collect::<Vec<_>>().join("\n") + "\n"
}

/// A GLSL ES 300 program turned into code to include in another program's shader (three.js's
/// own materials): no `#version` line, `main` renamed to `function_name`, fragment outputs made
/// plain globals the caller reads after calling it, and the vertex input renamed to
/// `position_attribute` (the host program's own attribute).
pub fn as_included_function(
    text: &str,
    function_name: &str,
    names: &GlslNames,
    position_attribute: &str,
) -> String {
    let input = format!("layout(location = 0) in vec3 {};", names.position_attribute);
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("#version") {
            continue;
        }
        if line == input {
            out += &format!("#define {} {position_attribute}\n", names.position_attribute);
            continue;
        }
        if line == "void main() {" {
            out += &format!("void {function_name}() {{\n");
            continue;
        }
        let output = line.strip_prefix("layout(location = ").and_then(|rest| rest.split_once(") out "));
        if let Some((_, declaration)) = output {
            out += declaration;
            out.push('\n');
            continue;
        }
        out += line;
        out.push('\n');
    }
    out
}
