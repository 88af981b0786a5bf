//! The canvas's path layer: paths composite over the pixels, path edits undo and redo as steps,
//! converting paths to pixels keeps the profile exactly, and a new map size re-rasterizes them.

use profile_painter::coverage::composed_profile;
use profile_painter::path::{PathMode, ProfilePath};
use profile_painter::resample::resample;
use profile_painter::{Brush, Canvas, PaintMode, Profile};

fn circle() -> ProfilePath {
    ProfilePath::circle([0.0, 0.5], 0.3, PathMode::Add)
}

#[test]
fn path_edits_are_undo_steps_and_the_profile_follows() {
    let blank = Profile::new(128, 128).unwrap();
    let mut canvas = Canvas::new(blank.clone());
    canvas.set_paths(vec![circle()]);
    assert_eq!(canvas.profile(), &composed_profile(&blank, &[circle()]));
    assert_eq!(canvas.pixels(), &blank, "paths leave the pixel layer alone");

    // A live drag of a handle is one step.
    canvas.begin_path_edit();
    for k in 1..=5 {
        let mut moved = circle();
        moved.nodes[0].handle_out[0] += 0.01 * k as f64;
        canvas.edit_paths(vec![moved]);
    }
    canvas.end_path_edit();
    let dragged = canvas.profile().clone();
    assert_ne!(&dragged, &composed_profile(&blank, &[circle()]));
    assert_eq!(canvas.undo_len(), 2);

    canvas.undo().unwrap();
    assert_eq!(canvas.paths(), &[circle()]);
    assert_eq!(canvas.profile(), &composed_profile(&blank, &[circle()]));
    canvas.redo().unwrap();
    assert_eq!(canvas.profile(), &dragged);
    canvas.undo().unwrap();
    canvas.undo().unwrap();
    assert!(canvas.paths().is_empty());
    assert_eq!(canvas.profile(), &blank);
}

#[test]
fn converting_paths_to_pixels_keeps_the_profile_and_pixels_stay_paintable() {
    let mut canvas = Canvas::new(Profile::new(96, 160).unwrap());
    canvas.begin_stroke(Brush { radius: 6.0, ..Brush::default() }, PaintMode::Paint, [70.0, 20.0]);
    canvas.end_stroke();
    canvas.set_paths(vec![circle(), ProfilePath::circle([0.0, 0.5], 0.1, PathMode::Cut)]);
    let before = canvas.profile().clone();
    canvas.paths_to_pixels();
    assert!(canvas.paths().is_empty());
    assert_eq!(canvas.profile(), &before);
    assert_eq!(canvas.pixels(), &before);

    // Paint inside the former cut: the pixels take it.
    canvas.begin_stroke(Brush { radius: 3.0, ..Brush::default() }, PaintMode::Paint, [2.0, 80.0]);
    canvas.end_stroke();
    assert_ne!(canvas.profile(), &before);
    canvas.undo().unwrap();
    canvas.undo().unwrap();
    assert_eq!(canvas.paths().len(), 2);
    assert_eq!(canvas.profile(), &before);
}

#[test]
fn a_new_map_size_re_rasterizes_the_paths_exactly() {
    let mut canvas = Canvas::with_paths(Profile::new(64, 64).unwrap(), vec![circle()]);
    let larger = resample(canvas.pixels(), 256, 256).unwrap();
    canvas.replace(larger.clone());
    assert_eq!(canvas.profile(), &composed_profile(&larger, &[circle()]));
}
