//! Files written by earlier revbump versions keep loading to the same project. Each format
//! version has a fixture here (`fixtures/vN_*.revbump`), written once by that version and never
//! regenerated; version 1 is the first format, version 2 adds the real height, version 3 the
//! paths, the reference image, the relief generators and the material.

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
    project.light = Light { direction: [0.3, 0.9, 0.2], ambient: 0.2, shadows: true, ground: false };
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

/// The project `fixtures/v2_small.revbump` was saved from (format 2): version 1's with a real
/// height of 30 cm.
fn v2_project() -> Project {
    Project { real_height_m: Some(0.3), ..v1_project() }
}

#[test]
fn version_1_files_open_as_unitless_projects_of_the_current_version() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v1_small.revbump");
    let loaded = load(&path).unwrap();
    assert_eq!(loaded.real_height_m, None);
    assert!(loaded.paths.is_empty());
    // Saved again, it is a current-version file that reopens as the same project.
    let bytes = projects::to_bytes(&loaded).unwrap();
    assert_eq!(projects::load_bytes(&bytes).unwrap(), loaded);
    let json = zip_member(&bytes, "project.json");
    let value: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(value["version"], projects::CURRENT_VERSION);
    assert!(value["real_height_m"].is_null());
    assert_eq!(value["paths"], serde_json::json!([]));
}

#[test]
fn version_2_files_load_unchanged() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v2_small.revbump");
    let loaded = load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(loaded, v2_project());
    let json = zip_member(&std::fs::read(&path).unwrap(), "project.json");
    let value: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(value["version"], 2, "the fixture is a version 2 file");
}

/// The project `fixtures/v3_small.revbump` was saved from (format 3): version 2's with a path,
/// a cut path, a 4 × 2 reference picture, two relief generators and a material.
pub fn v3_project() -> Project {
    use profile_painter::relief::{ReliefKind, ReliefLayer};
    use profile_painter::{PathMode, PathNode, ProfilePath};
    let picture =
        image::RgbaImage::from_fn(4, 2, |x, y| image::Rgba([60 * x as u8, 200 - 90 * y as u8, 17, 255]));
    Project {
        paths: vec![
            ProfilePath::circle([0.0, 0.75], 0.3, PathMode::Add),
            ProfilePath {
                nodes: vec![
                    PathNode::corner([0.1, 0.6]),
                    PathNode::smooth([0.4, 0.7], [0.05, 0.1]),
                    PathNode::corner([0.1, 0.9]),
                ],
                mode: PathMode::Cut,
            },
        ],
        reference: Some(projects::ReferenceImage {
            image: std::sync::Arc::new(picture),
            origin: [-0.25, 0.125],
            width: 1.5,
            opacity: 0.7,
        }),
        relief: vec![
            ReliefLayer { kind: ReliefKind::Knurl { count: 12, sharpness: 0.5 }, depth: 0.25 },
            ReliefLayer { kind: ReliefKind::Noise { scale: 3, seed: 7 }, depth: -0.5 },
        ],
        material: renderer::Material { base_colour: [0.8, 0.3, 0.2], roughness: 0.6, metalness: 0.25 },
        ..v2_project()
    }
}

#[test]
fn version_3_files_load_unchanged() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v3_small.revbump");
    let loaded = load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(loaded, v3_project());
    let json = zip_member(&std::fs::read(&path).unwrap(), "project.json");
    let value: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(value["version"], 3, "the fixture is a version 3 file");
}

#[test]
fn version_2_files_open_with_no_paths_relief_or_reference_and_the_grey_material() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/v2_small.revbump");
    let loaded = load(&path).unwrap();
    assert!(loaded.paths.is_empty() && loaded.relief.is_empty() && loaded.reference.is_none());
    assert_eq!(loaded.material, renderer::Material::default());
    assert_eq!(*loaded.solid_profile(), loaded.profile);
}

fn zip_member(bytes: &[u8], name: &str) -> Vec<u8> {
    use std::io::Read as _;
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut member = archive.by_name(name).unwrap();
    let mut out = Vec::new();
    member.read_to_end(&mut out).unwrap();
    out
}
