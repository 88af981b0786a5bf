//! The real editor driven by egui_kittest with the wgpu renderer (lavapipe in CI): a pointer
//! stroke on the canvas changes the profile and triggers a bake, the rendered viewport (the
//! ray march through the paint callback) changes with it; undo and redo restore the exact
//! profiles.

use std::time::{Duration, Instant};

mod support;

use editor::app::EditorApp;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use support::{crop, drag, editor, pointer, viewport_pixels, wait_for_bake};

fn harness() -> Harness<'static, EditorApp> {
    editor(egui::vec2(1100.0, 700.0), projects::Project::example(), None)
}

/// How many viewport pixels are lit surface rather than the dark background.
fn lit_pixels(pixels: &[u8]) -> usize {
    pixels.chunks_exact(4).filter(|p| p[0] > 120 && p[1] > 120).count()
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
        // Draw every step, so the GPU copy follows patch by patch.
        wait_for_bake(&mut harness);
        harness.render().expect("the wgpu test renderer renders");
    }
    // Mid-stroke the viewport shows the patched, band-clamped maps; it must already look like
    // the exact bake that follows the release.
    wait_for_bake(&mut harness);
    harness.step();
    let viewport_live = viewport_pixels(&mut harness);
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
    let differ = |a: &[u8], b: &[u8]| a.iter().zip(b).any(|(x, y)| x.abs_diff(*y) > 8);
    let live_off = viewport_live
        .chunks_exact(4)
        .zip(viewport_after.chunks_exact(4))
        .filter(|(a, b)| differ(a, b))
        .count();
    assert!(live_off * 50 < changed, "the live preview differs from the exact bake in {live_off} pixels");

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
    let mut harness = editor(egui::vec2(1100.0, 700.0), projects::Project::example(), Some(path.clone()));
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

#[test]
fn moving_a_parameter_slider_changes_the_render() {
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let before = viewport_pixels(&mut harness);
    assert_eq!(harness.state().params().bevel, 0.0);
    let slider = harness.get_by_role_and_label(egui::accesskit::Role::Slider, "bevel slope b").rect();
    drag(&mut harness, slider.left_center() + egui::vec2(2.0, 0.0), slider.center(), 5);
    let bevel = harness.state().params().bevel;
    assert!(bevel > 0.5, "the slider did not move b ({bevel})");
    wait_for_bake(&mut harness);
    harness.step();
    let after = viewport_pixels(&mut harness);
    let changed = before.chunks_exact(4).zip(after.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "the render did not change with b ({changed} pixels)");

    // Once the view holds still, the status bar's frame cost is measured on the same device.
    let started = Instant::now();
    let cost = loop {
        harness.step();
        if let Some(cost) = harness.state().frame_cost() {
            break cost.expect("the frame is measured");
        }
        assert!(started.elapsed() < Duration::from_secs(60), "no frame measurement arrived");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(cost.frame_ms > 0.0 && cost.steps_per_pixel >= 1.0, "{cost:?}");
}

#[test]
fn the_viewport_and_canvas_match_their_snapshots() {
    let mut harness = editor(egui::vec2(900.0, 560.0), projects::Project::example(), None);
    wait_for_bake(&mut harness);
    harness.step();
    let image = harness.render().expect("the wgpu test renderer renders");
    let viewport = harness.state().viewport_rect().unwrap();
    let canvas = harness.state().canvas_rect().unwrap();
    egui_kittest::image_snapshot(&crop(&image, viewport), "viewport_example");
    egui_kittest::image_snapshot(&crop(&image, canvas), "canvas_example");
}

#[test]
fn rectangle_fill_and_zoom_tools_edit_as_drawn_and_undo() {
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let original = harness.state().profile().clone();
    let (w, h) = (original.width() as f32, original.height() as f32);
    let screen = |harness: &Harness<'_, EditorApp>, u: f32, v: f32| {
        let rect = harness.state().canvas_rect().unwrap();
        rect.min + egui::vec2(u * rect.width(), v * rect.height())
    };

    // Rectangle: the dragged box becomes solid, nothing outside it changes.
    harness.state_mut().select_tool(editor::app::Tool::Rectangle);
    harness.step();
    let (from, to) = (screen(&harness, 0.70, 0.10), screen(&harness, 0.90, 0.20));
    drag(&mut harness, from, to, 4);
    let painted = harness.state().profile().clone();
    let (x0, x1, y0, y1) = ((0.70 * w) as u32, (0.90 * w) as u32, (0.10 * h) as u32, (0.20 * h) as u32);
    for row in 0..original.height() {
        for column in 0..original.width() {
            let inside = column > x0 + 1 && column + 1 < x1 && row > y0 + 1 && row + 1 < y1;
            let outside = column + 1 < x0 || column > x1 + 1 || row + 1 < y0 || row > y1 + 1;
            if inside {
                assert!(painted.is_solid(column, row), "({column}, {row}) inside the rectangle is empty");
            } else if outside {
                let i = original.index(column, row);
                assert_eq!(painted.coverage()[i], original.coverage()[i], "({column}, {row}) changed");
            }
        }
    }

    // Fill: a click in the empty space by the right border fills the empty region it is in
    // (the right border column is part of it); undo takes it back.
    harness.state_mut().select_tool(editor::app::Tool::Fill);
    harness.step();
    let row = original.height() / 2;
    assert!(!painted.is_solid(original.width() - 1, row), "the test needs empty space there");
    let at = screen(&harness, (original.width() as f32 - 1.5) / w, (row as f32 + 0.5) / h);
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
    let filled = harness.state().profile();
    let border = original.width() - 1;
    assert!((0..filled.height()).all(|row| filled.is_solid(border, row)), "the fill left the border empty");
    let solid = |p: &profile_painter::Profile| p.coverage().iter().filter(|&&c| c >= u16::MAX / 2).count();
    assert!(solid(filled) > solid(&painted) + 1000);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().profile(), &painted);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().profile(), &original);

    // Zoom: scrolling over the canvas zooms in about the pointer, keeping the texel under it.
    assert_eq!(harness.state().canvas_zoom(), None);
    let rect = harness.state().canvas_rect().unwrap();
    let at = rect.lerp_inside(egui::vec2(0.5, 0.5));
    pointer(&mut harness, egui::Event::PointerMoved(at));
    for _ in 0..5 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, 200.0),
            modifiers: egui::Modifiers::NONE,
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        harness.step();
    }
    for _ in 0..20 {
        harness.step();
    }
    let zoomed = harness.state().canvas_rect().unwrap();
    assert!(zoomed.width() > rect.width() * 1.5, "no zoom: {} → {}", rect.width(), zoomed.width());
    let texel_before = (at - rect.min) / rect.width();
    let texel_after = (at - zoomed.min) / zoomed.width();
    assert!((texel_before - texel_after).length() < 0.01, "{:.4?} → {:.4?}", texel_before, texel_after);
}

#[test]
fn new_asks_about_unsaved_changes_and_save_as_then_open_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("round trip.revbump");
    let mut harness = harness();
    wait_for_bake(&mut harness);
    assert!(!harness.state().is_modified());
    let rect = harness.state().canvas_rect().unwrap();
    drag(&mut harness, rect.lerp_inside(egui::vec2(0.8, 0.3)), rect.lerp_inside(egui::vec2(0.9, 0.4)), 3);
    assert!(harness.state().is_modified());
    let painted = harness.state().profile().clone();

    // New with unsaved changes asks first; Cancel keeps everything.
    harness.state_mut().request(editor::app::FileAction::New([64, 32]));
    harness.step();
    harness.step();
    assert!(harness.state().asks());
    harness.get_by_label("Cancel").click();
    harness.step();
    harness.step();
    assert!(!harness.state().asks());
    assert_eq!(harness.state().profile(), &painted);

    // Save As writes the file, remembers it, and clears the modified flag.
    harness.state_mut().request(editor::app::FileAction::SaveAs(path.clone()));
    harness.step();
    assert!(!harness.state().is_modified(), "{}", harness.state().status());
    assert_eq!(harness.state().path(), Some(path.as_path()));
    assert_eq!(harness.state().prefs().recent.first(), Some(&path));

    // Now New goes through without asking; then Discard is needed after another edit.
    harness.state_mut().request(editor::app::FileAction::New([64, 32]));
    harness.step();
    assert!(!harness.state().asks());
    assert_eq!((harness.state().profile().width(), harness.state().profile().height()), (64, 32));
    let rect = harness.state().canvas_rect().unwrap();
    drag(&mut harness, rect.lerp_inside(egui::vec2(0.2, 0.2)), rect.lerp_inside(egui::vec2(0.3, 0.3)), 2);
    harness.state_mut().request(editor::app::FileAction::Open(path.clone()));
    harness.step();
    harness.step();
    assert!(harness.state().asks());
    harness.get_by_label("Discard changes").click();
    harness.step();
    harness.step();
    assert_eq!(harness.state().profile(), &painted, "{}", harness.state().status());
    assert!(!harness.state().is_modified());
    wait_for_bake(&mut harness);
}

#[test]
fn importing_a_profile_and_a_height_map_rebakes_and_bad_files_change_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let before_profile = harness.state().profile().clone();
    let before_view = viewport_pixels(&mut harness);

    // A file that is not a PNG: a clear message, nothing lost.
    let junk = dir.path().join("junk.png");
    std::fs::write(&junk, b"not an image").unwrap();
    harness.state_mut().request(editor::app::FileAction::ImportProfile(junk.clone()));
    harness.step();
    assert_eq!(harness.state().profile(), &before_profile);
    assert!(!harness.state().status().is_empty(), "no message for a broken file");
    harness.state_mut().request(editor::app::FileAction::LoadHeightMap(junk));
    harness.step();
    assert!(!harness.state().is_modified());

    // A height map of strong rings changes the render; the profile stays.
    let rings = profile_painter::HeightMap::from_fn(64, 64, |_, row| ((row / 4) % 2) as f32).unwrap();
    let rings_path = dir.path().join("rings.png");
    std::fs::write(&rings_path, rings.to_png_bytes().unwrap()).unwrap();
    harness.state_mut().request(editor::app::FileAction::LoadHeightMap(rings_path));
    wait_for_bake(&mut harness);
    harness.step();
    assert!(harness.state().is_modified());
    assert_eq!(harness.state().current_project().height_map.as_ref(), Some(&rings));
    let with_rings = viewport_pixels(&mut harness);
    let changed = before_view.chunks_exact(4).zip(with_rings.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "the height map did not change the render ({changed} pixels)");

    // A profile PNG of the same size replaces the profile as one undoable step.
    let block = profile_painter::Profile::from_fn(before_profile.width(), before_profile.height(), |i, j| {
        (i < 200 && (100..600).contains(&j)) as u8 as f32
    })
    .unwrap();
    let block_path = dir.path().join("block.png");
    std::fs::write(&block_path, block.to_png_bytes().unwrap()).unwrap();
    harness.state_mut().request(editor::app::FileAction::ImportProfile(block_path));
    wait_for_bake(&mut harness);
    assert_eq!(harness.state().profile(), &block);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().profile(), &before_profile);
}

#[test]
fn autosaved_work_is_offered_back_after_a_crash_and_a_save_clears_it() {
    let dir = tempfile::tempdir().unwrap();
    let recovery = dir.path().join("recovery");
    let path = dir.path().join("vase.revbump");
    projects::save(&projects::Project::example(), &path).unwrap();
    let open = |path: std::path::PathBuf, recovery: std::path::PathBuf| {
        Harness::builder().with_size(egui::vec2(1100.0, 700.0)).wgpu().build_eframe(move |creation| {
            let project = projects::load(&path).unwrap();
            EditorApp::from_creation(creation, project, Some(path.clone()))
                .unwrap()
                .with_recovery_dir(Some(recovery.clone()))
        })
    };

    // Paint, autosave, and "crash" (drop the window without saving).
    let painted = {
        let mut harness = open(path.clone(), recovery.clone());
        wait_for_bake(&mut harness);
        assert!(!harness.state().asks());
        let rect = harness.state().canvas_rect().unwrap();
        drag(&mut harness, rect.lerp_inside(egui::vec2(0.8, 0.2)), rect.lerp_inside(egui::vec2(0.9, 0.5)), 4);
        harness.state_mut().autosave_now();
        harness.state().profile().clone()
    };
    assert_ne!(painted, projects::Project::example().profile);

    // Reopening offers the work back; Recover restores it, still unsaved.
    let mut harness = open(path.clone(), recovery.clone());
    harness.step();
    harness.step();
    assert!(harness.state().asks(), "no recovery offer");
    harness.get_by_label("Recover").click();
    harness.step();
    harness.step();
    assert_eq!(harness.state().profile(), &painted);
    assert!(harness.state().is_modified());
    assert_eq!(
        projects::load(&path).unwrap().profile,
        projects::Project::example().profile,
        "the file is untouched"
    );

    // Saving clears the slot: the next session starts without an offer.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    harness.step();
    assert_eq!(projects::load(&path).unwrap().profile, painted);
    drop(harness);
    let mut harness = open(path, recovery);
    harness.step();
    harness.step();
    assert!(!harness.state().asks(), "an offer after a clean save");
}

#[test]
fn export_from_the_editor_writes_the_current_project() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("engine");
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let rect = harness.state().canvas_rect().unwrap();
    drag(&mut harness, rect.lerp_inside(egui::vec2(0.8, 0.2)), rect.lerp_inside(egui::vec2(0.9, 0.5)), 3);
    harness.state_mut().request(editor::app::FileAction::Export(out.clone()));
    let started = Instant::now();
    while harness.state().exporting() {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(120), "the export never finished");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(harness.state().status().starts_with("exported"), "{}", harness.state().status());
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    // The export holds the painted profile, not the file's: its map is that profile's bake.
    let profile = harness.state().profile();
    let maps =
        renderer::RenderMaps::bake(profile, None, &harness.state().params(), Default::default()).unwrap();
    assert_eq!(manifest["shape_map"]["size"][0], maps.shape_domain.width);
    let exr = image::open(out.join("shape.exr")).unwrap().into_rgba32f();
    let renderer::maps::ShapeTexels::Float(texels) = &maps.shape else { unreachable!() };
    assert_eq!(exr.get_pixel(100, 100).0, texels[100 * maps.shape_domain.width as usize + 100]);
}

/// Whether lit surface reaches the outermost pixel rows or columns of the viewport.
fn lit_at_the_border(harness: &mut Harness<'_, EditorApp>) -> bool {
    let image = harness.render().expect("the wgpu test renderer renders");
    let rect = harness.state().viewport_rect().expect("the viewport was drawn");
    let view = crop(&image, rect);
    let (w, h) = view.dimensions();
    let lit = |x: u32, y: u32| {
        let p = view.get_pixel(x, y).0;
        p[0] > 120 && p[1] > 120
    };
    (0..w).any(|x| lit(x, 1) || lit(x, h - 2)) || (0..h).any(|y| lit(1, y) || lit(w - 2, y))
}

#[test]
fn frame_shows_the_whole_solid_after_zooming_in() {
    let mut harness = harness();
    // The lit pixels counted are the solid's alone.
    harness.state_mut().show_ground(false);
    wait_for_bake(&mut harness);
    let rect = harness.state().viewport_rect().expect("the viewport was drawn");
    // Zoom far in over the viewport: the solid overflows it.
    harness.event(egui::Event::PointerMoved(rect.center()));
    for _ in 0..40 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, 60.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Unknown,
            modifiers: egui::Modifiers::NONE,
        });
        harness.step();
    }
    harness.run_steps(20);
    let zoomed = harness.state().view_camera();
    assert!(lit_at_the_border(&mut harness), "zooming in did not make the solid overflow the view");
    harness.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::F);
    harness.run_steps(2);
    let framed = harness.state().view_camera();
    assert_ne!(zoomed, framed, "Shift+F did not move the camera");
    let direction = |c: &renderer::Camera| {
        let d = [0, 1, 2].map(|i| c.target[i] - c.eye[i]);
        let n = d.iter().map(|v| v * v).sum::<f32>().sqrt();
        d.map(|v| v / n)
    };
    let (a, b) = (direction(&zoomed), direction(&framed));
    assert!(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > 0.999, "framing turned the view");
    let pixels = viewport_pixels(&mut harness);
    assert!(!lit_at_the_border(&mut harness), "after Shift+F the solid still touches the view's border");
    assert!(
        lit_pixels(&pixels) > pixels.len() / 4 / 10,
        "the framed solid is small: {} lit pixels",
        lit_pixels(&pixels)
    );
}

#[test]
fn render_image_writes_the_pixels_revbump_render_makes() {
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let dir = tempfile::tempdir().unwrap();
    let from_editor = dir.path().join("editor.png");
    harness.state_mut().set_render_size([160, 90]);
    harness.state_mut().request(editor::app::FileAction::RenderImage(from_editor.clone()));
    let started = Instant::now();
    while harness.state().exporting() {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(120), "the render never finished");
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.step();
    assert!(harness.state().status().starts_with("rendered "), "{}", harness.state().status());
    let camera = harness.state().view_camera();
    let [e, t] = [camera.eye, camera.target];
    let from_cli = dir.path().join("cli.png");
    let project = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/vase.revbump");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_revbump"))
        .arg("render")
        .arg(project)
        .args(["--size", "160x90", "--out"])
        .arg(&from_cli)
        .arg("--camera")
        .arg(format!("{},{},{},{},{},{},{}", e[0], e[1], e[2], t[0], t[1], t[2], camera.fovy_degrees))
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let a = image::open(&from_editor).unwrap().to_rgba8();
    let b = image::open(&from_cli).unwrap().to_rgba8();
    assert_eq!(a.dimensions(), (160, 90));
    assert!(a == b, "File → Render image… and revbump render differ");
    assert!(lit_pixels(a.as_raw()) > 500, "the rendered image shows no object");
}

#[test]
fn the_turntable_turns_the_view_about_the_axis() {
    let mut harness = harness();
    wait_for_bake(&mut harness);
    let before = harness.state().view_camera();
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Turntable").click();
    harness.run_steps(30);
    let after = harness.state().view_camera();
    assert_eq!(before.target, after.target, "the turntable moved the target");
    let radius = |c: &renderer::Camera| (c.eye[0] - c.target[0]).hypot(c.eye[2] - c.target[2]);
    assert!((radius(&before) - radius(&after)).abs() < 1e-3 * radius(&before), "the distance changed");
    assert!((before.eye[1] - after.eye[1]).abs() < 1e-4, "the height changed");
    let moved = (before.eye[0] - after.eye[0]).hypot(before.eye[2] - after.eye[2]);
    assert!(moved > 1e-3 * radius(&before), "the view did not turn: moved {moved}");
}

#[test]
fn a_real_size_draws_rulers_and_is_saved_with_the_project() {
    // Tall enough that the parameter panel's Size section is on screen.
    let mut harness = editor(egui::vec2(1100.0, 1400.0), projects::Project::example(), None);
    wait_for_bake(&mut harness);
    let canvas = harness.state().canvas_rect().expect("the canvas was drawn");
    let before = harness.render().expect("the wgpu test renderer renders");
    harness.get_by_label("real size").click();
    harness.run_steps(2);
    let project = harness.state().current_project();
    assert_eq!(project.real_height_m, Some(0.3), "the real size starts at 30 cm");
    assert!(harness.state().is_modified(), "a real size is a change to save");
    // The rulers darken a band along the canvas panel's left edge.
    let after = harness.render().expect("the wgpu test renderer renders");
    let x = (canvas.left() - 0.0).max(0.0) as u32;
    let column_changed = (canvas.top() as u32..canvas.bottom() as u32)
        .filter(|&y| {
            (0..12).any(|dx| {
                before.get_pixel(x.saturating_sub(dx) + 8, y) != after.get_pixel(x.saturating_sub(dx) + 8, y)
            })
        })
        .count();
    assert!(
        column_changed > 20,
        "no ruler appeared at the canvas' left edge ({column_changed} rows changed)"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sized.revbump");
    harness.state_mut().request(editor::app::FileAction::SaveAs(path.clone()));
    harness.step();
    let reopened = projects::load(&path).unwrap();
    assert_eq!(reopened.real_height_m, Some(0.3));
    assert_eq!(reopened, harness.state().current_project());
}
