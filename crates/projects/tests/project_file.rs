//! The project file: exact round trips, atomic save, typed errors on damaged input.

use std::io::{Cursor, Write};

use profile_painter::{PathMode, ProfilePath};
use projects::{CURRENT_VERSION, Project, ProjectError, load, load_bytes, save, to_bytes};
use proptest::prelude::*;
use renderer::{MapPrecision, Stepping};
use zip::write::SimpleFileOptions;

fn sample_project() -> Project {
    let mut project = Project::example();
    project.params.extension = 0.03125;
    project.params.bevel = 0.7;
    project.params.chamfer = Some(0.2);
    project.params.bump = -0.0123;
    project.params.repeat = [3, 2];
    project.params.relief_tiles = [4.0, 2.5];
    project.camera.eye = [1.1, 2.2, 3.3];
    project.camera.fovy_degrees = 33.3;
    project.light.direction = [0.1, 0.9, -0.3];
    project.light.shadows = true;
    project.quality.iterations = 96;
    project.quality.refinement = 12;
    project.quality.stepping = Stepping::Paper;
    project.quality.precision = MapPrecision::Rgba8;
    project.paths = vec![
        ProfilePath::circle([0.0, 0.9], 0.2, PathMode::Add),
        ProfilePath::polygon(&[[0.1, 0.2], [0.3, 0.25], [0.2, 0.4]], PathMode::Cut),
    ];
    project
}

/// Rewrites the archive with `project.json` replaced (the layers kept).
fn with_manifest(bytes: &[u8], edit: impl Fn(&mut serde_json::Value)) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
    let mut writer = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for i in 0..archive.len() {
        let mut member = archive.by_index(i).unwrap();
        let name = member.name().unwrap().to_string();
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut member, &mut data).unwrap();
        if name == "project.json" {
            let mut json: serde_json::Value = serde_json::from_slice(&data).unwrap();
            edit(&mut json);
            data = serde_json::to_vec(&json).unwrap();
        }
        writer.start_file(name, SimpleFileOptions::default()).unwrap();
        writer.write_all(&data).unwrap();
    }
    writer.finish().unwrap().into_inner()
}

#[test]
fn save_then_load_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vase.revbump");
    let project = sample_project();
    save(&project, &path).unwrap();
    let loaded = load(&path).unwrap();
    assert_eq!(loaded.profile.coverage(), project.profile.coverage(), "profile layer bit-exact");
    assert_eq!(loaded.height_map, project.height_map, "height layer bit-exact");
    assert_eq!(loaded, project, "parameters exact");
    // Only the project file is left: no temporary files.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, vec![std::ffi::OsString::from("vase.revbump")]);
    // Saving again over it replaces it.
    let mut changed = project.clone();
    changed.params.bump = 0.5;
    changed.height_map = None;
    save(&changed, &path).unwrap();
    assert_eq!(load(&path).unwrap(), changed);
}

#[test]
fn the_profile_layer_is_a_viewable_16_bit_grey_png() {
    let bytes = to_bytes(&sample_project()).unwrap();
    let mut archive = zip::ZipArchive::new(Cursor::new(&bytes[..])).unwrap();
    let mut png = Vec::new();
    std::io::Read::read_to_end(&mut archive.by_name("profile.png").unwrap(), &mut png).unwrap();
    let image = image::load_from_memory(&png).unwrap();
    assert!(matches!(image, image::DynamicImage::ImageLuma16(_)));
    // Ink is dark: the vase's middle is black, the corner white.
    let grey = image.into_luma16();
    assert_eq!(grey.get_pixel(0, 384).0[0], 0);
    assert_eq!(grey.get_pixel(511, 0).0[0], u16::MAX);
}

#[test]
fn damaged_files_give_typed_errors() {
    let good = to_bytes(&sample_project()).unwrap();
    assert!(matches!(load_bytes(b"hello, not a zip"), Err(ProjectError::NotAZip(_))));
    assert!(matches!(load_bytes(&[]), Err(ProjectError::NotAZip(_))));
    assert!(load_bytes(&good[..good.len() / 2]).is_err());
    assert!(load_bytes(&good[..good.len() - 10]).is_err());

    let newer = with_manifest(&good, |json| json["version"] = serde_json::json!(CURRENT_VERSION + 1));
    let error = load_bytes(&newer).unwrap_err();
    assert!(
        matches!(error, ProjectError::NewerVersion { found, supported } if found == CURRENT_VERSION + 1 && supported == CURRENT_VERSION),
        "{error}"
    );
    assert!(error.to_string().contains("newer revbump"), "{error}");

    let wrong_format = with_manifest(&good, |json| json["format"] = serde_json::json!("blender"));
    assert!(matches!(load_bytes(&wrong_format), Err(ProjectError::WrongFormat { .. })));

    let negative = with_manifest(&good, |json| json["params"]["extension"] = serde_json::json!(-1.0));
    let error = load_bytes(&negative).unwrap_err();
    assert!(matches!(error, ProjectError::BadParameter(_)), "{error}");
    assert!(error.to_string().contains("extension"), "{error}");

    let nan = with_manifest(&good, |json| json["params"]["bump"] = serde_json::json!("NaN"));
    assert!(matches!(load_bytes(&nan), Err(ProjectError::BadJson(_))));

    let huge = with_manifest(&good, |json| json["params"]["bevel"] = serde_json::json!(1e300));
    assert!(matches!(load_bytes(&huge), Err(ProjectError::BadParameter(_)) | Err(ProjectError::BadJson(_))));

    let wrong_size = with_manifest(&good, |json| json["profile"]["width"] = serde_json::json!(100));
    assert!(matches!(load_bytes(&wrong_size), Err(ProjectError::BadLayer { layer: "profile", .. })));

    let wrong_member =
        with_manifest(&good, |json| json["profile"]["file"] = serde_json::json!("../../etc/passwd"));
    assert!(matches!(load_bytes(&wrong_member), Err(ProjectError::BadLayer { .. })));

    // An archive without project.json.
    let mut writer = zip::ZipWriter::new(Cursor::new(Vec::new()));
    writer.start_file("profile.png", SimpleFileOptions::default()).unwrap();
    writer.write_all(b"x").unwrap();
    let bytes = writer.finish().unwrap().into_inner();
    assert!(matches!(load_bytes(&bytes), Err(ProjectError::MissingMember("project.json"))));

    // Too many members.
    let mut writer = zip::ZipWriter::new(Cursor::new(Vec::new()));
    for i in 0..40 {
        writer.start_file(format!("junk{i}"), SimpleFileOptions::default()).unwrap();
    }
    let bytes = writer.finish().unwrap().into_inner();
    assert!(matches!(load_bytes(&bytes), Err(ProjectError::TooManyMembers(40))));
}

#[test]
fn a_failed_save_leaves_the_old_file_and_no_debris() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("keep.revbump");
    let project = sample_project();
    save(&project, &path).unwrap();
    let mut invalid = project.clone();
    invalid.params.extension = f32::NAN;
    assert!(matches!(save(&invalid, &path), Err(ProjectError::BadParameter(_))));
    assert_eq!(load(&path).unwrap(), project);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // Saving into a folder that does not exist fails cleanly.
    assert!(matches!(save(&project, &dir.path().join("missing/x.revbump")), Err(ProjectError::Io { .. })));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Truncated, bit-flipped or overwritten files never panic: they load or give an error.
    #[test]
    fn mutated_files_never_panic(cut in 0.0f64..1.0, flips in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 0..8)) {
        let good = to_bytes(&Project::new(profile_painter::demo::vase(24, 40).unwrap(), None)).unwrap();
        let mut bytes = good[..((good.len() as f64 * cut) as usize).max(1)].to_vec();
        for (position, value) in flips {
            let index = ((bytes.len() - 1) as f64 * position) as usize;
            bytes[index] ^= value;
        }
        let _ = load_bytes(&bytes);
    }
}

#[test]
fn paths_are_kept_as_vectors_and_bad_paths_are_refused_with_a_reason() {
    let project = sample_project();
    let bytes = to_bytes(&project).unwrap();
    let loaded = load_bytes(&bytes).unwrap();
    assert_eq!(loaded.paths, project.paths);
    assert_ne!(*loaded.solid_profile(), loaded.profile, "the paths change the solid");

    let mut bad = sample_project();
    bad.paths[1].nodes.truncate(1);
    let error = to_bytes(&bad).unwrap_err().to_string();
    assert!(error.contains("at least 2 nodes"), "{error}");
    let edited = with_manifest(&bytes, |json| json["paths"][0]["nodes"][3]["point"][0] = 1e300.into());
    let error = load_bytes(&edited).unwrap_err().to_string();
    assert!(error.contains("node 3"), "{error}");
}
