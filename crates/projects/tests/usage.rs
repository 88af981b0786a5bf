//! `USAGE.md` names only what the shader has: every `view.*` / `solid.*` field it names is a
//! field of the manifest's uniform blocks and of the WGSL structs, every binding row matches the
//! manifest and the WGSL declaration, every layout bit is the manifest's, and every GLSL name
//! in the manifest is in the guide and in the GLSL files.

use serde_json::Value;

#[test]
fn usage_names_only_what_the_manifest_and_the_shader_have() {
    let dir = tempfile::tempdir().unwrap();
    let project = projects::Project::example();
    projects::export::export_project(&project, "example", dir.path(), &mut |_| {}).unwrap();
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let usage = read("USAGE.md");
    let manifest: Value = serde_json::from_str(&read("manifest.json")).unwrap();
    let wgsl = read("revolution.wgsl");

    let fields = |block: &str| -> Vec<String> {
        manifest["uniforms"][block]["fields"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["name"].as_str().unwrap().to_owned())
            .collect()
    };
    let mut named = 0;
    for (prefix, block, wgsl_struct) in
        [("view.", "view", "struct View {"), ("solid.", "solid", "struct Solid {")]
    {
        let known = fields(block);
        let start = wgsl.find(wgsl_struct).unwrap();
        let body = &wgsl[start..start + wgsl[start..].find('}').unwrap()];
        for piece in usage.split('`').skip(1).step_by(2) {
            let Some(rest) = piece.strip_prefix(prefix) else { continue };
            let field = rest.split(|c: char| !(c.is_alphanumeric() || c == '_')).next().unwrap();
            assert!(
                known.iter().any(|k| k == field),
                "USAGE names {prefix}{field}, the manifest has {known:?}"
            );
            assert!(
                body.contains(&format!("    {field}: ")),
                "USAGE names {prefix}{field}, the WGSL struct lacks it"
            );
            named += 1;
        }
        for field in &known {
            assert!(usage.contains(&format!("`{prefix}{field}`")), "USAGE does not describe {prefix}{field}");
        }
    }
    assert!(named >= 15, "USAGE names {named} fields");

    for binding in manifest["bindings"].as_array().unwrap() {
        let (number, name) = (binding["binding"].as_u64().unwrap(), binding["name"].as_str().unwrap());
        assert!(usage.contains(&format!("| {number} | `{name}` |")), "USAGE lacks binding {number} {name}");
        assert!(wgsl.contains(&format!("@group(0) @binding({number}) var")), "WGSL lacks binding {number}");
        let register = binding["hlsl_register"].as_str().unwrap();
        assert!(usage.contains(&format!("`{register}`")), "USAGE lacks register {register}");
        assert!(read("revolution.hlsl").contains(&format!("register({register})")), "HLSL lacks {register}");
    }
    for bit in manifest["uniforms"]["layout_bits"].as_array().unwrap() {
        let value = bit["value"].as_u64().unwrap();
        assert!(usage.contains(&format!("- `{value}`: ")), "USAGE lacks layout bit {value}");
        assert!(
            wgsl.contains(&format!("(u32(solid.flags.z) & {value}u) != 0u")),
            "WGSL does not test bit {value}"
        );
    }
    let frag = read("revolution_es300.frag.glsl");
    let vert = read("revolution_es300.vert.glsl");
    for (key, name) in manifest["glsl_names"].as_object().unwrap() {
        let name = name.as_str().unwrap();
        assert!(usage.contains(&format!("`{name}`")), "USAGE lacks the GLSL name {key} = {name}");
        assert!(frag.contains(name) || vert.contains(name), "the GLSL lacks {key} = {name}");
    }
}
