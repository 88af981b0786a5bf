//! What the editor's kittest binaries share: the editor in a window, waiting for the bake
//! thread, pointer input (events, clicks, drags), and the rendered viewport's pixels. Each binary uses a part of it.
#![allow(dead_code)]

use std::time::{Duration, Instant};

use editor::app::EditorApp;
use egui_kittest::Harness;

/// The editor on `project` (saved at `path`, if any) in a window of `size` points, drawn by
/// wgpu (lavapipe in CI).
pub fn editor(
    size: egui::Vec2,
    project: projects::Project,
    path: Option<std::path::PathBuf>,
) -> Harness<'static, EditorApp> {
    Harness::builder()
        .with_size(size)
        .wgpu()
        .build_eframe(move |creation| EditorApp::from_creation(creation, project, path).unwrap())
}

/// Steps the UI until the newest requested bake has arrived (the bake runs on its own thread).
pub fn wait_for_bake(harness: &mut Harness<'_, EditorApp>) {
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

/// One input event, then a frame.
pub fn pointer(harness: &mut Harness<'_, EditorApp>, event: egui::Event) {
    harness.event(event);
    harness.step();
}

/// The primary button pressed or released at `pos`.
pub fn button(harness: &mut Harness<'_, EditorApp>, pos: egui::Pos2, pressed: bool) {
    let modifiers = egui::Modifiers::NONE;
    pointer(
        harness,
        egui::Event::PointerButton { pos, button: egui::PointerButton::Primary, pressed, modifiers },
    );
}

/// A click (press and release without moving) at `pos`.
pub fn click(harness: &mut Harness<'_, EditorApp>, pos: egui::Pos2) {
    pointer(harness, egui::Event::PointerMoved(pos));
    button(harness, pos, true);
    button(harness, pos, false);
}

/// A press at `from`, a drag in `steps` moves to `to`, a release there.
pub fn drag(harness: &mut Harness<'_, EditorApp>, from: egui::Pos2, to: egui::Pos2, steps: u32) {
    pointer(harness, egui::Event::PointerMoved(from));
    button(harness, from, true);
    for k in 1..=steps {
        pointer(harness, egui::Event::PointerMoved(from.lerp(to, k as f32 / steps as f32)));
    }
    button(harness, to, false);
}

/// The part of a rendered window inside `rect` (points; the harness renders at 1 pixel/point).
pub fn crop(image: &image::RgbaImage, rect: egui::Rect) -> image::RgbaImage {
    let (x, y) = (rect.min.x.max(0.0) as u32, rect.min.y.max(0.0) as u32);
    let w = (rect.width() as u32).min(image.width() - x);
    let h = (rect.height() as u32).min(image.height() - y);
    image::imageops::crop_imm(image, x, y, w, h).to_image()
}

/// The rendered viewport (the ray-marched 3-D view, without the panels around it), as RGBA bytes.
pub fn viewport_pixels(harness: &mut Harness<'_, EditorApp>) -> Vec<u8> {
    let image = harness.render().expect("the wgpu test renderer renders");
    let rect = harness.state().viewport_rect().expect("the viewport was drawn");
    crop(&image, rect).into_raw()
}
