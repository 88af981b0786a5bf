//! Every WGSL module of the renderer parses and validates with naga, on the CPU, and its
//! uniform structs have exactly the layout of their Rust mirrors.

use renderer::shader::REVOLUTION_WGSL;
use renderer::{SolidUniforms, ViewUniforms};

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
    for (name, size) in [("View", size_of::<ViewUniforms>()), ("Solid", size_of::<SolidUniforms>())] {
        let block = module
            .types
            .iter()
            .find(|(_, ty)| ty.name.as_deref() == Some(name))
            .map(|(_, ty)| ty)
            .unwrap_or_else(|| panic!("a {name} struct"));
        let naga::TypeInner::Struct { members, span } = &block.inner else {
            panic!("{name} is not a struct")
        };
        assert_eq!(*span as usize, size, "WGSL {name} size vs its Rust mirror");
        // Members are mat4x4 (64 bytes) or vec4 (16 bytes), packed without gaps.
        let mut offset = 0u32;
        for member in members {
            assert_eq!(member.offset, offset, "offset of {name}.{:?}", member.name);
            let naga::TypeInner::Matrix { .. } = module.types[member.ty].inner else {
                offset += 16;
                continue;
            };
            offset += 64;
        }
        assert_eq!(offset as usize, size, "{name} has no padding at its end");
    }
    let entry_points: Vec<_> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(
        entry_points,
        [
            "vs_main",
            "vs_instanced",
            "fs_main",
            "fs_geometry",
            "fs_depth",
            "fs_floor",
            "fs_viewport",
            "vs_ground",
            "fs_ground",
            "fs_ground_targets"
        ]
    );
}
