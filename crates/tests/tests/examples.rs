//! The shipped example files are what the code generates, and bake cleanly.

use profile_painter::bake::{ShapeBakeOptions, ShapeBaker, bake_depth_map, bake_shape_map};
use profile_painter::{HeightMap, Profile};
use projects::Project;

fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn committed_examples_match_the_built_in_project() {
    let built_in = Project::example();
    let profile = Profile::from_image_bytes(&std::fs::read(examples().join("vase.png")).unwrap()).unwrap();
    assert_eq!(
        profile, built_in.profile,
        "examples/vase.png is stale: cargo run -p projects --example write_example"
    );
    let height = HeightMap::from_image_bytes(&std::fs::read(examples().join("fluted.png")).unwrap()).unwrap();
    assert_eq!(Some(height), built_in.height_map);
    assert_eq!(projects::load(&examples().join("vase.revbump")).unwrap(), built_in);
    assert_eq!(
        projects::load(&examples().join("goblet.revbump")).unwrap(),
        projects::examples::goblet(),
        "examples/goblet.revbump is stale: cargo run -p projects --example write_example"
    );
}

#[test]
fn the_example_bakes_into_sane_maps() {
    let project = Project::example();
    let map = bake_shape_map(&project.profile, ShapeBakeOptions { pad_texels: 16 });
    assert_eq!((map.domain.width, map.domain.height), (512 + 16, 768 + 32));
    for texel in &map.texels {
        assert!(texel.iter().all(|v| v.is_finite()));
        assert!((texel[0].hypot(texel[1]) - 1.0).abs() < 1e-4, "unit gradient");
        if texel[3] == 1.0 {
            assert!(texel[2] <= 0.0, "solid texels have non-positive distance");
        } else {
            assert!(texel[2] >= 0.0, "empty texels have non-negative distance");
        }
    }
    // The padding is empty space: its distance grows outward.
    let corner = map.texel(map.domain.width - 1, 0);
    assert!(corner[2] > 0.0 && corner[3] == 0.0);
    // The axis is not an edge: a solid texel in column 0 is deep inside.
    let middle_row = map.domain.height / 2;
    assert!(map.texel(0, middle_row)[2] < -0.1);
    let packed = map.to_rgba8();
    for (byte, exact) in packed.texels.iter().zip(&map.texels) {
        assert!((packed.distance_of(byte[2]) - exact[2]).abs() <= packed.distance_scale / 255.0 * 0.5 + 1e-6);
        assert_eq!(byte[3] == 255, exact[3] == 1.0);
    }
    // Baking straight to RGBA8 gives the same R, G and A bytes as packing the float map, in one
    // pass, with a distance range bounded beforehand that holds the map's own and is at most
    // 3 texels wider at either end.
    let mut direct = packed.clone();
    direct.texels.clear();
    let mut baker = ShapeBaker::default();
    baker.bake_rgba8_into(&project.profile, ShapeBakeOptions { pad_texels: 16 }, &mut direct);
    assert_eq!(baker.last_timings().rgba8_passes, 1);
    let rga = |t: &[u8; 4]| [t[0], t[1], t[3]];
    assert!(direct.texels.iter().zip(&packed.texels).all(|(a, b)| rga(a) == rga(b)));
    let texel = 1.0 / map.domain.texels_per_unit;
    let (low, high) = (direct.distance_offset, direct.distance_offset + direct.distance_scale);
    let (min, max) = (packed.distance_offset, packed.distance_offset + packed.distance_scale);
    assert!(low <= min && max <= high && min - low <= 3.0 * texel && high - max <= 3.0 * texel);
    for (byte, exact) in direct.texels.iter().zip(&map.texels) {
        assert!((direct.distance_of(byte[2]) - exact[2]).abs() <= direct.distance_scale / 255.0 * 0.5 + 1e-6);
    }
    let depth = bake_depth_map(project.height_map.as_ref().unwrap());
    assert!(depth.texels.iter().flatten().all(|v| v.is_finite()));
}
