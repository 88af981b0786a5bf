//! Files written by earlier revbump versions keep loading to the same project. Each format
//! version has a fixture here (`fixtures/vN_*.revbump`), written once by that version and never
//! regenerated; version 1 is the first format.

use projects::{Project, load};
use renderer::{Camera, Light, MapPrecision, Params, Quality, Stepping};

/// The project `fixtures/v1_small.revbump` was saved from (by `revbump` 0.1.0, format 1).
fn v1_project() -> Project {
    let mut project = Project::new(profile_painter::demo::vase(32, 48).unwrap(), None);
    project.params = Params {
        extension: 0.02,
        bevel: 0.4,
        chamfer: Some(0.1),
        bump: 0.005,
        repeat: [2, 3],
        ..Params::default()
    };
    project.camera = Camera { eye: [1.5, 1.0, 2.0], target: [0.0, 0.6, 0.0], fovy_degrees: 35.0 };
    project.light = Light { direction: [0.3, 0.9, 0.2], ambient: 0.2, shadows: true };
    project.quality =
        Quality { iterations: 96, refinement: 6, stepping: Stepping::Paper, precision: MapPrecision::Rgba8 };
    project
}

#[test]
fn version_1_files_load_unchanged() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v1_small.revbump");
    let loaded = load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(loaded, v1_project());
}
