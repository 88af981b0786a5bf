//! Painting operations: coverage, continuity, dirty rectangles, undo/redo.

use profile_painter::paint::{Brush, PaintMode, PaintOp};
use profile_painter::{Canvas, DirtyRect, Profile};
use proptest::prelude::*;

fn changed_pixels_within(before: &Profile, after: &Profile, rect: DirtyRect) -> bool {
    (0..before.height()).all(|y| {
        (0..before.width()).all(|x| {
            before.coverage()[before.index(x, y)] == after.coverage()[after.index(x, y)]
                || rect.contains(x, y)
        })
    })
}

#[test]
fn hard_dab_is_solid_inside_and_empty_outside() {
    let mut profile = Profile::new(64, 64).unwrap();
    let brush = Brush { radius: 10.0, hardness: 1.0, opacity: 1.0 };
    let op = PaintOp::Segment { from: [32.0, 32.0], to: [32.0, 32.0], brush, mode: PaintMode::Paint };
    let before = profile.clone();
    let rect = op.apply_untracked(&mut profile);
    assert!(changed_pixels_within(&before, &profile, rect));
    assert_eq!(profile.coverage_at(32, 32), 1.0);
    assert_eq!(profile.coverage_at(32 + 8, 32), 1.0, "well inside the radius");
    assert_eq!(profile.coverage_at(32 + 11, 32), 0.0, "beyond the radius");
    // Total coverage is the disc's area, π r², within 1 %.
    let area: f32 =
        (0..64).flat_map(|y| (0..64).map(move |x| (x, y))).map(|(x, y)| profile.coverage_at(x, y)).sum();
    let expected = std::f32::consts::PI * 100.0;
    assert!((area - expected).abs() < 0.01 * expected, "area {area} vs {expected}");
}

#[test]
fn soft_brush_falls_off_smoothly() {
    let brush = Brush { radius: 10.0, hardness: 0.0, opacity: 1.0 };
    let samples: Vec<f32> = (0..=10).map(|d| brush.falloff(d as f32)).collect();
    assert!(samples.windows(2).all(|w| w[0] >= w[1]), "{samples:?}");
    assert!(samples[0] > 0.99 && samples[10] < 0.01 && samples[5] > 0.2 && samples[5] < 0.8, "{samples:?}");
}

#[test]
fn a_fast_stroke_leaves_no_gap() {
    let mut canvas = Canvas::new(Profile::new(256, 32).unwrap());
    let brush = Brush { radius: 2.0, hardness: 1.0, opacity: 1.0 };
    canvas.begin_stroke(brush, PaintMode::Paint, [5.0, 16.0]);
    // Two pointer samples 240 texels apart: one segment must cover everything between.
    canvas.stroke_to([245.0, 16.0]);
    canvas.end_stroke();
    for x in 5..245 {
        assert!(canvas.profile().is_solid(x, 15) && canvas.profile().is_solid(x, 16), "gap at column {x}");
    }
    assert_eq!(canvas.undo_len(), 1, "a whole stroke is one undo step");
}

#[test]
fn eraser_removes_ink_and_shapes_are_anti_aliased() {
    let mut profile = Profile::new(40, 40).unwrap();
    let rect =
        PaintOp::Rectangle { corner_a: [10.25, 10.0], corner_b: [30.75, 20.5], mode: PaintMode::Paint };
    rect.apply_untracked(&mut profile);
    let area: f32 =
        (0..40).flat_map(|y| (0..40).map(move |x| (x, y))).map(|(x, y)| profile.coverage_at(x, y)).sum();
    assert!((area - 20.5 * 10.5).abs() < 0.01, "exact area coverage, got {area}");
    assert!((profile.coverage_at(10, 12) - 0.75).abs() < 1e-4, "left edge pixel is 3/4 covered");
    let eraser = PaintOp::Segment {
        from: [20.0, 0.0],
        to: [20.0, 40.0],
        brush: Brush { radius: 3.0, hardness: 1.0, opacity: 1.0 },
        mode: PaintMode::Erase,
    };
    eraser.apply_untracked(&mut profile);
    assert_eq!(profile.coverage_at(20, 15), 0.0);
    assert_eq!(profile.coverage_at(12, 15), 1.0);
}

#[test]
fn ellipse_area_matches() {
    let mut profile = Profile::new(100, 100).unwrap();
    PaintOp::Ellipse { center: [50.3, 49.7], radii: [30.0, 18.0], mode: PaintMode::Paint }
        .apply_untracked(&mut profile);
    let area: f32 =
        (0..100).flat_map(|y| (0..100).map(move |x| (x, y))).map(|(x, y)| profile.coverage_at(x, y)).sum();
    let expected = std::f32::consts::PI * 30.0 * 18.0;
    assert!((area - expected).abs() < 0.005 * expected, "area {area} vs {expected}");
}

#[test]
fn flood_fill_stays_inside_the_outline() {
    let mut profile = Profile::new(50, 50).unwrap();
    // A closed square outline.
    for (a, b) in [
        ([10.0, 10.0], [40.0, 10.0]),
        ([40.0, 10.0], [40.0, 40.0]),
        ([40.0, 40.0], [10.0, 40.0]),
        ([10.0, 40.0], [10.0, 10.0]),
    ] {
        PaintOp::Segment {
            from: a,
            to: b,
            brush: Brush { radius: 1.5, hardness: 1.0, opacity: 1.0 },
            mode: PaintMode::Paint,
        }
        .apply_untracked(&mut profile);
    }
    let rect = PaintOp::FloodFill { seed: [25, 25], mode: PaintMode::Paint }.apply_untracked(&mut profile);
    assert!(profile.is_solid(25, 25) && profile.is_solid(13, 37));
    assert!(!profile.is_solid(2, 2) && !profile.is_solid(45, 25), "fill leaked outside");
    assert!(rect.x0 >= 10 && rect.x1 <= 41 && rect.y0 >= 10 && rect.y1 <= 41, "{rect:?}");
}

#[test]
fn invert_twice_is_identity_and_clear_empties() {
    let mut profile = profile_painter::demo::vase(64, 96).unwrap();
    let original = profile.clone();
    PaintOp::Invert.apply_untracked(&mut profile);
    assert_ne!(profile, original);
    PaintOp::Invert.apply_untracked(&mut profile);
    assert_eq!(profile, original);
    PaintOp::Clear.apply_untracked(&mut profile);
    assert!(profile.coverage().iter().all(|&c| c == 0));
}

#[test]
fn undo_keeps_only_changed_tiles() {
    let mut canvas = Canvas::new(Profile::new(4096, 4096).unwrap());
    canvas.apply(&PaintOp::Segment {
        from: [100.0, 100.0],
        to: [100.0, 100.0],
        brush: Brush { radius: 5.0, hardness: 1.0, opacity: 1.0 },
        mode: PaintMode::Paint,
    });
    // One 64 × 64 tile of 16-bit texels, not a 32 MiB image.
    assert_eq!(canvas.history_bytes(), 64 * 64 * 2);
}

#[test]
fn history_budget_drops_the_oldest_steps() {
    let mut canvas = Canvas::with_history_budget(Profile::new(512, 512).unwrap(), 64 * 64 * 2 * 10);
    for i in 0..40 {
        let at = [(i * 12 % 500) as f32 + 6.0, (i * 37 % 500) as f32 + 6.0];
        canvas.apply(&PaintOp::Segment {
            from: at,
            to: at,
            brush: Brush { radius: 2.0, hardness: 1.0, opacity: 1.0 },
            mode: PaintMode::Paint,
        });
    }
    assert!(canvas.history_bytes() <= 64 * 64 * 2 * 10, "{}", canvas.history_bytes());
    assert!(canvas.undo_len() < 40 && canvas.undo_len() >= 2);
}

#[derive(Clone, Debug)]
enum Action {
    Op(PaintOp),
    Stroke(Vec<[f32; 2]>, Brush, PaintMode),
}

fn point() -> impl Strategy<Value = [f32; 2]> {
    [-10.0f32..110.0, -10.0f32..90.0]
}

fn mode() -> impl Strategy<Value = PaintMode> {
    prop_oneof![Just(PaintMode::Paint), Just(PaintMode::Erase)]
}

fn brush() -> impl Strategy<Value = Brush> {
    (0.1f32..20.0, 0.0f32..=1.0, 0.0f32..=1.0).prop_map(|(radius, hardness, opacity)| Brush {
        radius,
        hardness,
        opacity,
    })
}

fn action() -> impl Strategy<Value = Action> {
    prop_oneof![
        (point(), point(), brush(), mode())
            .prop_map(|(from, to, brush, mode)| Action::Op(PaintOp::Segment { from, to, brush, mode })),
        (point(), point(), mode()).prop_map(|(corner_a, corner_b, mode)| Action::Op(PaintOp::Rectangle {
            corner_a,
            corner_b,
            mode
        })),
        (point(), [0.0f32..40.0, 0.0f32..40.0], mode())
            .prop_map(|(center, radii, mode)| Action::Op(PaintOp::Ellipse { center, radii, mode })),
        ([0u32..100, 0u32..80], mode())
            .prop_map(|(seed, mode)| Action::Op(PaintOp::FloodFill { seed, mode })),
        Just(Action::Op(PaintOp::Invert)),
        Just(Action::Op(PaintOp::Clear)),
        (proptest::collection::vec(point(), 1..6), brush(), mode())
            .prop_map(|(points, brush, mode)| Action::Stroke(points, brush, mode)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Every operation changes only pixels inside the rectangle it reports; undoing everything
    /// restores the original exactly, and redoing everything restores the result exactly.
    #[test]
    fn dirty_rects_hold_every_change_and_undo_redo_are_exact(actions in proptest::collection::vec(action(), 1..12)) {
        let original = profile_painter::demo::vase(100, 80).unwrap();
        let mut canvas = Canvas::new(original.clone());
        for action in &actions {
            let before = canvas.profile().clone();
            let rect = match action {
                Action::Op(op) => canvas.apply(op),
                Action::Stroke(points, brush, mode) => {
                    let mut rect = canvas.begin_stroke(*brush, *mode, points[0]);
                    for &p in &points[1..] {
                        rect = rect.union(canvas.stroke_to(p));
                    }
                    canvas.end_stroke();
                    rect
                }
            };
            prop_assert!(changed_pixels_within(&before, canvas.profile(), rect));
        }
        let result = canvas.profile().clone();
        while canvas.undo().is_some() {}
        prop_assert_eq!(canvas.profile(), &original);
        while canvas.redo().is_some() {}
        prop_assert_eq!(canvas.profile(), &result);
    }
}
