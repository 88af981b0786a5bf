//! `revbump` end to end: the contract's `new` command, and clear failures that write nothing.

use std::process::Command;

fn revbump() -> Command {
    Command::new(env!("CARGO_BIN_EXE_revbump"))
}

fn examples() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn new_makes_a_project_from_the_example_pngs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("vase.revbump");
    let status = revbump()
        .args(["new", "--profile"])
        .arg(examples().join("vase.png"))
        .arg("--height-map")
        .arg(examples().join("fluted.png"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let project = projects::load(&out).unwrap();
    let profile =
        profile_painter::Profile::from_image_bytes(&std::fs::read(examples().join("vase.png")).unwrap())
            .unwrap();
    assert_eq!(project.profile, profile);
    assert_eq!(project.height_map.unwrap().width(), 512);
    assert_eq!(project.params, renderer::Params::default());
}

#[test]
fn bad_input_is_one_sentence_on_stderr_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.revbump");
    let not_png = dir.path().join("notes.png");
    std::fs::write(&not_png, "plain text").unwrap();
    let blank = dir.path().join("blank.png");
    image::GrayImage::from_pixel(8, 8, image::Luma([255])).save(&blank).unwrap();
    for (args, expected) in [
        (vec!["new", "--profile", "missing.png", "--out"], "cannot read missing.png"),
        (vec!["new", "--profile", not_png.to_str().unwrap(), "--out"], "not a readable PNG"),
        (vec!["new", "--profile", blank.to_str().unwrap(), "--out"], "has no solid pixel"),
    ] {
        let output = revbump().args(&args).arg(&out).output().unwrap();
        assert!(!output.status.success());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
        assert!(!out.exists(), "nothing written");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary files left");
}

#[test]
fn help_shows_the_offered_commands() {
    let output = revbump().arg("--help").output().unwrap();
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout).to_string();
    for offered in ["edit", "new", "render", "export", "bench"] {
        assert!(text.contains(offered), "{offered} missing: {text}");
    }
}

#[test]
fn the_editor_without_a_display_says_so_in_one_sentence() {
    let output = revbump().env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("needs a display"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
}

#[test]
fn export_writes_every_file_for_each_project_and_refuses_bad_ones_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let second = dir.path().join("column.revbump");
    let column = projects::Project::new(
        profile_painter::Profile::from_fn(64, 128, |i, _| (i < 20) as u8 as f32).unwrap(),
        None,
    );
    projects::save(&column, &second).unwrap();
    let out = dir.path().join("export");
    let output = revbump()
        .arg("export")
        .arg(examples().join("vase.revbump"))
        .arg(&second)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    for (name, has_depth) in [("vase", true), ("column", false)] {
        let folder = out.join(name);
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(folder.join("manifest.json")).unwrap()).unwrap();
        for file in manifest["files"].as_array().unwrap() {
            let path = folder.join(file["file"].as_str().unwrap());
            assert_eq!(
                std::fs::metadata(&path).unwrap().len(),
                file["bytes"].as_u64().unwrap(),
                "{}",
                path.display()
            );
        }
        assert_eq!(folder.join("depth.exr").exists(), has_depth);
        for file in ["shape_rgba8.png", "shape_box.obj", "shape_box.gltf", "revolution.hlsl", "USAGE.md"] {
            assert!(folder.join(file).exists(), "{name}: no {file}");
        }
    }

    // A damaged project among good ones: one sentence, nothing written for any of them.
    let damaged = dir.path().join("damaged.revbump");
    std::fs::write(&damaged, b"PK\x03\x04 not really").unwrap();
    let out2 = dir.path().join("export2");
    let output = revbump()
        .arg("export")
        .arg(examples().join("vase.revbump"))
        .arg(&damaged)
        .arg("--out")
        .arg(&out2)
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("damaged.revbump"), "{stderr}");
    assert!(!out2.exists());
}
