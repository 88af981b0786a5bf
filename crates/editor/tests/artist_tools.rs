//! The artist tools in the real editor (egui_kittest, wgpu on lavapipe): the pen tool (draw a
//! closed path of corner and smooth nodes, drag a handle, undo the drag, save, reopen, and get
//! the same profile, texel for texel), the reference image, the height-map canvas and the
//! relief generators.

mod support;

use editor::app::EditorApp;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use profile_painter::coverage::composed_profile;
use support::{click, drag, editor, pointer, viewport_pixels, wait_for_bake};

#[test]
fn a_pen_path_is_drawn_its_handle_edited_and_undone_and_it_saves_and_reopens_as_the_same_profile() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pen.revbump");
    let mut harness = editor(egui::vec2(1100.0, 760.0), projects::Project::example(), None);
    wait_for_bake(&mut harness);
    harness.get_by_label("Pen (P)").click();
    harness.step();
    let before = harness.state().profile().clone();
    let rect = harness.state().canvas_rect().expect("the canvas was drawn");
    let width = before.width() as f32;
    let zoom = rect.width() / width;

    // A corner, a smooth node dragged out, a corner, then a click on the first node closes it.
    let a = rect.lerp_inside(egui::vec2(0.70, 0.10));
    let b = rect.lerp_inside(egui::vec2(0.92, 0.22));
    let c = rect.lerp_inside(egui::vec2(0.72, 0.36));
    click(&mut harness, a);
    drag(&mut harness, b, b + egui::vec2(0.0, 40.0), 4);
    click(&mut harness, c);
    assert!(harness.state().paths().is_empty(), "the path is not closed yet");
    click(&mut harness, a);
    let paths = harness.state().paths().to_vec();
    assert_eq!(paths.len(), 1, "closing the path adds it");
    let nodes = &paths[0].nodes;
    assert_eq!(nodes.len(), 3);
    assert_eq!(nodes[0].handle_out, [0.0, 0.0], "a click makes a corner");
    let pulled = nodes[1].handle_out;
    assert!(pulled[1] * width as f64 * zoom as f64 > 35.0, "the drag pulled the handle down: {pulled:?}");
    assert_eq!(nodes[1].handle_in, [-pulled[0], -pulled[1]], "a dragged node is smooth");
    let drawn = harness.state().profile().clone();
    assert_ne!(drawn, before, "the closed path adds to the profile");
    assert_eq!(&drawn, &composed_profile(harness.state().pixels(), &paths));
    assert_eq!(harness.state().pixels(), &before, "the path leaves the pixels alone");

    // Drag the smooth node's outgoing handle outwards (where the canvas is now: the pen's
    // toolbar row may have changed with the selection).
    let rect = harness.state().canvas_rect().unwrap();
    let zoom = rect.width() / width;
    // Texels (x right from the axis, y down) to screen points.
    let screen = |texel: [f64; 2]| rect.min + egui::vec2(texel[0] as f32, texel[1] as f32) * zoom;
    let scale = width as f64;
    let tip = |n: &profile_painter::PathNode| {
        screen([(n.point[0] + n.handle_out[0]) * scale, (n.point[1] + n.handle_out[1]) * scale])
    };
    let from = tip(&nodes[1]);
    drag(&mut harness, from, from + egui::vec2(30.0, 10.0), 5);
    let edited = harness.state().paths().to_vec();
    assert_ne!(edited[0].nodes[1].handle_out, pulled, "the handle moved");
    assert_eq!(edited[0].nodes[1].point, nodes[1].point, "the node stayed");
    let incoming = edited[0].nodes[1].handle_in;
    let outgoing = edited[0].nodes[1].handle_out;
    let cross = incoming[0] * outgoing[1] - incoming[1] * outgoing[0];
    assert!(cross.abs() < 1e-9, "the smooth node's other handle turned with it");
    assert_ne!(harness.state().profile(), &drawn, "the edit reshaped the profile");

    // Undo restores the drawn path and its exact profile.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().paths(), paths.as_slice());
    assert_eq!(harness.state().profile(), &drawn);

    // Save, open something else, reopen: the same paths and profile.
    harness.state_mut().request(editor::app::FileAction::SaveAs(path.clone()));
    harness.step();
    assert!(!harness.state().is_modified(), "{}", harness.state().status());
    let saved = projects::load(&path).expect("the saved project loads");
    assert_eq!(saved.paths, paths, "the file keeps the path as vectors");
    harness.state_mut().request(editor::app::FileAction::New([64, 32]));
    harness.step();
    assert!(harness.state().paths().is_empty());
    harness.state_mut().request(editor::app::FileAction::Open(path.clone()));
    harness.step();
    harness.step();
    assert_eq!(harness.state().paths(), paths.as_slice(), "{}", harness.state().status());
    assert_eq!(harness.state().profile(), &drawn);
    wait_for_bake(&mut harness);
}

#[test]
fn a_reference_image_shows_under_the_canvas_and_is_saved_with_its_placement() {
    let dir = tempfile::tempdir().unwrap();
    let picture = dir.path().join("photo.png");
    let project_path = dir.path().join("traced.revbump");
    // A pure red picture, half as tall as wide.
    image::RgbaImage::from_pixel(64, 32, image::Rgba([255, 0, 0, 255])).save(&picture).unwrap();
    let mut harness = editor(
        egui::vec2(1100.0, 760.0),
        projects::Project::new(profile_painter::Profile::new(256, 256).unwrap(), None),
        None,
    );
    harness.step();
    let rect = harness.state().canvas_rect().unwrap();
    let probe = rect.lerp_inside(egui::vec2(0.5, 0.25));
    let pixel = |harness: &mut Harness<'_, EditorApp>| {
        let image = harness.render().unwrap();
        let p = image.get_pixel(probe.x as u32, probe.y as u32).0;
        [p[0], p[1], p[2]]
    };
    assert_eq!(pixel(&mut harness), [255, 255, 255], "an empty canvas is white");

    harness.state_mut().request(editor::app::FileAction::ImportReference(picture.clone()));
    harness.step();
    harness.step();
    assert!(harness.state().is_modified(), "{}", harness.state().status());
    let tinted = pixel(&mut harness);
    // Half-opacity red over white, the whole width: pink at a quarter of the height.
    assert!(tinted[0] > 240 && (100..=200).contains(&tinted[1]) && tinted[1] == tinted[2], "{tinted:?}");

    // "move": a drag on the canvas moves the picture, and paints nothing.
    harness.get_by_label("move").click();
    harness.step();
    let rect = harness.state().canvas_rect().unwrap();
    let zoom = rect.width() / 256.0;
    let profile = harness.state().profile().clone();
    let from = rect.lerp_inside(egui::vec2(0.5, 0.5));
    drag(&mut harness, from, from + egui::vec2(40.0, 20.0), 4);
    let moved = harness.state().current_project().reference.unwrap().origin;
    let expected = [40.0 / zoom / 256.0, 20.0 / zoom / 256.0];
    assert!(
        (moved[0] - expected[0]).abs() < 0.02 && (moved[1] - expected[1]).abs() < 0.02,
        "{moved:?} vs {expected:?}"
    );
    assert_eq!(harness.state().profile(), &profile, "moving the reference paints nothing");
    harness.get_by_label("move").click();
    harness.step();

    harness.get_by_label("Remove").click();
    harness.step();
    harness.step();
    assert_eq!(pixel(&mut harness), [255, 255, 255], "Remove takes it away");
    harness.state_mut().request(editor::app::FileAction::ImportReference(picture.clone()));
    harness.step();
    harness.state_mut().request(editor::app::FileAction::SaveAs(project_path.clone()));
    harness.step();
    let saved = projects::load(&project_path).unwrap();
    let reference = saved.reference.expect("the reference is saved");
    assert_eq!(reference.image.dimensions(), (64, 32));
    assert_eq!(reference.image.get_pixel(3, 3).0, [255, 0, 0, 255]);
    assert_eq!((reference.origin, reference.width, reference.opacity), ([0.0, 0.0], 1.0, 0.5));
}

#[test]
fn the_height_map_canvas_paints_the_relief_with_the_brush_and_undo_restores_it() {
    let mut harness = editor(egui::vec2(1100.0, 760.0), projects::Project::example(), None);
    wait_for_bake(&mut harness);
    let before = harness.state().height_map().cloned().expect("the example has a height map");
    let viewport_before = viewport_pixels(&mut harness);
    harness.get_by_label("Paint height map").click();
    harness.step();
    harness.step();
    let rect = harness.state().canvas_rect().expect("the height canvas was drawn");
    // u across, v down: the canvas has the height map's aspect.
    assert!((rect.width() / rect.height() - before.width() as f32 / before.height() as f32).abs() < 0.02);
    drag(&mut harness, rect.lerp_inside(egui::vec2(0.1, 0.5)), rect.lerp_inside(egui::vec2(0.9, 0.55)), 6);
    let painted = harness.state().height_map().cloned().unwrap();
    let raised = before.values().iter().zip(painted.values()).filter(|(a, b)| b > a).count();
    assert!(raised > 1000, "the stroke raised only {raised} texels");
    wait_for_bake(&mut harness);
    harness.step();
    let viewport_after = viewport_pixels(&mut harness);
    let changed =
        viewport_before.chunks_exact(4).zip(viewport_after.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 200, "the viewport did not follow the painted relief ({changed} pixels)");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.step();
    assert_eq!(harness.state().height_map(), Some(&before), "undo restores the height map");
    // Back on the profile, undo is the profile's again.
    harness.get_by_label("Paint profile").click();
    harness.step();
    assert_eq!(
        harness.state().canvas_rect().map(|r| (r.width() / r.height() * 100.0).round()),
        Some((512.0f32 / 768.0 * 100.0).round())
    );
}

#[test]
fn relief_generators_add_flutes_live_and_are_saved() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fluted.revbump");
    let mut harness = editor(
        egui::vec2(1100.0, 1400.0),
        projects::Project { height_map: None, ..projects::Project::example() },
        None,
    );
    wait_for_bake(&mut harness);
    let plain = viewport_pixels(&mut harness);
    assert!(harness.state().height_map().is_none());
    harness.get_by_label("Flutes").click();
    harness.step();
    wait_for_bake(&mut harness);
    harness.step();
    let fluted = viewport_pixels(&mut harness);
    let changed = plain.chunks_exact(4).zip(fluted.chunks_exact(4)).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "flutes did not change the viewport ({changed} pixels)");
    assert!(harness.state().is_modified());
    harness.state_mut().request(editor::app::FileAction::SaveAs(path.clone()));
    harness.step();
    let saved = projects::load(&path).unwrap();
    assert_eq!(saved.relief.len(), 1);
    assert!(matches!(saved.relief[0].kind, profile_painter::relief::ReliefKind::Flutes { count: 24, .. }));
    let relief = saved.solid_height_map().expect("flutes make a height map");
    // 24 grooves around: the middle row has 24 minima.
    let row = relief.height() / 2;
    let values: Vec<u16> =
        (0..relief.width()).map(|i| relief.values()[(row * relief.width() + i) as usize]).collect();
    let minima = (0..values.len())
        .filter(|&i| {
            let (l, r) = (values[(i + values.len() - 1) % values.len()], values[(i + 1) % values.len()]);
            values[i] < l && values[i] <= r
        })
        .count();
    assert_eq!(minima, 24);
}

#[test]
fn clicking_a_paths_outline_inserts_a_node_alt_click_toggles_it_and_delete_removes_it() {
    let mut harness = editor(egui::vec2(1100.0, 760.0), projects::Project::example(), None);
    wait_for_bake(&mut harness);
    harness.get_by_label("Pen (P)").click();
    harness.step();
    let rect = harness.state().canvas_rect().unwrap();
    let (a, b, c) = (
        rect.lerp_inside(egui::vec2(0.70, 0.10)),
        rect.lerp_inside(egui::vec2(0.95, 0.10)),
        rect.lerp_inside(egui::vec2(0.80, 0.30)),
    );
    for at in [a, b, c, a] {
        click(&mut harness, at);
    }
    let triangle = harness.state().paths().to_vec();
    assert_eq!(triangle[0].nodes.len(), 3);
    let profile = harness.state().profile().clone();
    // The canvas may have moved with the path row: find the edge a–b where it is now.
    let rect = harness.state().canvas_rect().unwrap();
    let screen = |p: [f64; 2]| rect.min + egui::vec2(p[0] as f32, p[1] as f32) * rect.width();
    let (pa, pb) = (triangle[0].nodes[0].point, triangle[0].nodes[1].point);
    let middle = screen([(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0]);
    click(&mut harness, middle);
    let split = harness.state().paths().to_vec();
    assert_eq!(split[0].nodes.len(), 4, "a click on the outline inserts a node");
    assert_eq!(harness.state().profile(), &profile, "inserting a node keeps the outline");
    // Alt+click the new node (the split of a straight edge, handles along it): a corner.
    pointer(&mut harness, egui::Event::PointerMoved(middle));
    let alt = egui::Modifiers { alt: true, ..egui::Modifiers::NONE };
    for pressed in [true, false] {
        pointer(
            &mut harness,
            egui::Event::PointerButton {
                pos: middle,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: alt,
            },
        );
    }
    // The split of a straight edge has handles along it; Alt+click makes it a corner.
    let inserted = harness.state().paths()[0].nodes[1];
    assert_eq!((inserted.handle_in, inserted.handle_out), ([0.0; 2], [0.0; 2]), "Alt+click made a corner");
    assert_eq!(harness.state().profile(), &profile, "a corner on a straight edge keeps the outline");
    harness.key_press(egui::Key::Delete);
    harness.step();
    assert_eq!(harness.state().paths()[0].nodes.len(), 3, "Delete removes the selected node");
    assert_eq!(harness.state().profile(), &profile);
}

#[test]
fn nodes_placed_near_the_axis_land_on_it() {
    let mut harness = editor(
        egui::vec2(1100.0, 760.0),
        projects::Project::new(profile_painter::Profile::new(256, 256).unwrap(), None),
        None,
    );
    harness.step();
    harness.get_by_label("Pen (P)").click();
    harness.step();
    let rect = harness.state().canvas_rect().unwrap();
    let near_axis = |v: f32| egui::pos2(rect.left() + 4.0, rect.top() + v * rect.height());
    let (a, b, c) = (near_axis(0.2), rect.lerp_inside(egui::vec2(0.6, 0.5)), near_axis(0.8));
    for at in [a, b, c, a] {
        click(&mut harness, at);
    }
    let nodes = &harness.state().paths()[0].nodes;
    assert_eq!(nodes.len(), 3);
    assert_eq!(
        (nodes[0].point[0], nodes[2].point[0]),
        (0.0, 0.0),
        "the nodes 4 points from the axis snapped onto it"
    );
    assert!(nodes[1].point[0] > 0.5);
    // Column 0 is solid over the whole height the path spans on the axis.
    let profile = harness.state().profile();
    let row = (0.5 * profile.height() as f32) as u32;
    assert_eq!(profile.coverage()[profile.index(0, row)], u16::MAX);
}
