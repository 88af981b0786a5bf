//! Every WGSL module of the renderer parses and validates with naga, on the CPU, and its
//! uniform struct has exactly the layout of the Rust mirror.

use renderer::FrameUniforms;
use renderer::shader::REVOLUTION_WGSL;

#[test]
fn revolution_shader_validates_and_matches_the_uniform_mirror() {
    let module = naga::front::wgsl::parse_str(REVOLUTION_WGSL).unwrap_or_else(|error| {
        panic!("revolution.wgsl does not parse:\n{}", error.emit_to_string(REVOLUTION_WGSL))
    });
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    if let Err(error) = validator.validate(&module) {
        panic!("revolution.wgsl does not validate:\n{}", error.emit_to_string(REVOLUTION_WGSL));
    }
    let frame = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some("Frame"))
        .map(|(_, ty)| ty)
        .expect("a Frame struct");
    let naga::TypeInner::Struct { members, span } = &frame.inner else { panic!("Frame is not a struct") };
    assert_eq!(*span as usize, size_of::<FrameUniforms>(), "WGSL Frame size vs FrameUniforms");
    // Every member is 16 bytes (vec4) except the leading mat4x4 (64): offsets follow.
    let mut offset = 0u32;
    for member in members {
        assert_eq!(member.offset, offset, "offset of Frame.{:?}", member.name);
        offset += if offset == 0 { 64 } else { 16 };
    }
    let entry_points: Vec<_> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(entry_points, ["vs_main", "fs_main", "fs_floor", "fs_viewport"]);
}
