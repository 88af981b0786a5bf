//! The real editor driven by egui_kittest with the wgpu renderer (lavapipe in CI): a pointer
//! stroke on the canvas changes the profile and triggers a bake, the rendered viewport (the
//! ray march through the paint callback) changes with it; undo and redo restore the exact
//! profiles.

use std::time::{Duration, Instant};

use editor::app::EditorApp;
use egui_kittest::Harness;

fn harness() -> Harness<'static, EditorApp> {
    Harness::builder().with_size(egui::vec2(1100.0, 700.0)).wgpu().build_eframe(|creation| {
        EditorApp::from_creation(creation, projects::Project::example(), None).unwrap()
    })
}

/// Steps the UI until the newest requested bake has arrived (the bake runs on its own thread).
fn wait_for_bake(harness: &mut Harness<'_, EditorApp>) {
    let started = Instant::now();
    loop {
        harness.step();
        let app = harness.state();
        if app.baked_generation() == app.requested_generation() {
            return;
        }
        assert!(started.elapsed() < Duration::from_secs(60), "the bake never arrived");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The rendered window's right half (the viewport), as RGBA bytes.
fn viewport_pixels(harness: &mut Harness<'_, EditorApp>) -> Vec<u8> {
    let image = harness.render().expect("the wgpu test renderer renders");
    let (w, h) = image.dimensions();
    let mut pixels = Vec::new();
    for y in 0..h {
        for x in w * 3 / 4..w {
            pixels.extend_from_slice(&image.get_pixel(x, y).0);
        }
    }
    pixels
}

/// How many viewport pixels are lit surface rather than the dark background.
fn lit_pixels(pixels: &[u8]) -> usize {
    pixels.chunks_exact(4).filter(|p| p[0] > 120 && p[1] > 120).count()
}

fn pointer(harness: &mut Harness<'_, EditorApp>, event: egui::Event) {
    harness.event(event);
    harness.step();
}

#[test]
fn a_stroke_changes_the_profile_and_the_bake_follows_and_undo_redo_restore_it() {
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let before = harness.state().profile().clone();
    let first_bake = harness.state().baked_generation();
    let viewport_before = viewport_pixels(&mut harness);
    assert!(lit_pixels(&viewport_before) > 1000, "the viewport shows no object");
    let rect = harness.state().canvas_rect().expect("the canvas was drawn");

    // Drag across the empty right part of the canvas.
    let from = rect.lerp_inside(egui::vec2(0.85, 0.15));
    let to = rect.lerp_inside(egui::vec2(0.75, 0.45));
    pointer(&mut harness, egui::Event::PointerMoved(from));
    pointer(
        &mut harness,
        egui::Event::PointerButton {
            pos: from,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers: egui::Modifiers::NONE,
        },
    );
    for k in 1..=10 {
        pointer(&mut harness, egui::Event::PointerMoved(from.lerp(to, k as f32 / 10.0)));
    }
    pointer(
        &mut harness,
        egui::Event::PointerButton {
            pos: to,
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers: egui::Modifiers::NONE,
        },
    );
    let after = harness.state().profile().clone();
    assert_ne!(before, after, "the stroke painted nothing");
    let painted = before.coverage().iter().zip(after.coverage()).filter(|(a, b)| a != b).count();
    assert!(painted > 100, "only {painted} texels changed");

    wait_for_bake(&mut harness);
    assert!(harness.state().baked_generation() > first_bake, "no new bake reached the viewport");
    harness.step();
    let viewport_after = viewport_pixels(&mut harness);
    let changed =
        viewport_before.chunks_exact(4).zip(viewport_after.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "the viewport did not change with the profile ({changed} pixels)");

    // Undo restores the exact profile, redo the painted one.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().profile(), &before);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    harness.step();
    assert_eq!(harness.state().profile(), &after);
}

#[test]
fn ctrl_s_saves_and_the_file_reopens_as_the_same_project() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("saved.revbump");
    let mut harness =
        Harness::builder().with_size(egui::vec2(1100.0, 700.0)).wgpu().build_eframe(|creation| {
            EditorApp::from_creation(creation, projects::Project::example(), Some(path.clone())).unwrap()
        });
    wait_for_bake(&mut harness);
    // Paint something so the saved profile differs from the example's.
    let rect = harness.state().canvas_rect().unwrap();
    let at = rect.lerp_inside(egui::vec2(0.85, 0.2));
    pointer(&mut harness, egui::Event::PointerMoved(at));
    for pressed in [true, false] {
        pointer(
            &mut harness,
            egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            },
        );
    }
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    harness.step();
    let saved = projects::load(&path).expect("Ctrl+S wrote a loadable project");
    assert_eq!(&saved.profile, harness.state().profile());
    assert_ne!(saved.profile, projects::Project::example().profile, "the dab was saved");
    assert_eq!(saved.params, projects::Project::example().params);
    assert_eq!(saved.height_map, projects::Project::example().height_map);
}
