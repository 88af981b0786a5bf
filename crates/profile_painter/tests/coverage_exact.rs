//! Exact area coverage against analytic areas: a disc (closed-form integral of the circle over
//! each texel) and polygons (each texel's square clipped by the polygon, shoelace area), to
//! 1e-5 per texel; and a proptest that the coverage of random polygons sums to their area.
//!
//! `cargo test -p profile_painter --test coverage_exact -- --nocapture` prints the worst errors.

use profile_painter::coverage::{composed_profile, coverage};
use profile_painter::path::{PathMode, ProfilePath};
use profile_painter::{DirtyRect, Profile};
use proptest::prelude::*;

/// ∫ √(r² − t²) dt.
fn circle_primitive(t: f64, radius: f64) -> f64 {
    let t = t.clamp(-radius, radius);
    0.5 * (t * (radius * radius - t * t).max(0.0).sqrt() + radius * radius * (t / radius).asin())
}

/// The exact area of the disc (centre `c`, `radius`) inside `[x0, x1] × [y0, y1]`: the integral
/// over x of the chord's part inside [y0, y1], in closed form between the x where its case
/// changes.
fn disc_rect_area(c: [f64; 2], radius: f64, [x0, x1]: [f64; 2], [y0, y1]: [f64; 2]) -> f64 {
    let (y0, y1) = (y0 - c[1], y1 - c[1]);
    let mut breaks = vec![x0 - c[0], x1 - c[0], -radius, radius];
    for y in [y0, y1] {
        if y.abs() < radius {
            let x = (radius * radius - y * y).sqrt();
            breaks.extend([-x, x]);
        }
    }
    let (lo, hi) = (x0 - c[0], x1 - c[0]);
    breaks.retain(|x| (lo..=hi).contains(x));
    breaks.sort_by(f64::total_cmp);
    let mut area = 0.0;
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if b <= a || a >= radius || b <= -radius {
            continue;
        }
        let mid = 0.5 * (a + b);
        let half_chord = (radius * radius - mid * mid).sqrt();
        let top_is_circle = half_chord < y1; // the upper bound is +s(x), else y1
        let bottom_is_circle = -half_chord > y0;
        if half_chord.min(y1) <= (-half_chord).max(y0) {
            continue;
        }
        let s_integral = circle_primitive(b, radius) - circle_primitive(a, radius);
        let upper = if top_is_circle { s_integral } else { y1 * (b - a) };
        let lower = if bottom_is_circle { -s_integral } else { y0 * (b - a) };
        area += upper - lower;
    }
    area
}

/// Sutherland–Hodgman: the polygon clipped to the half-plane where `inside` holds.
fn clip(polygon: &[[f64; 2]], inside: impl Fn([f64; 2]) -> f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for k in 0..polygon.len() {
        let (a, b) = (polygon[k], polygon[(k + 1) % polygon.len()]);
        let (da, db) = (inside(a), inside(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

fn shoelace(polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    0.5 * (0..n)
        .map(|k| {
            let (a, b) = (polygon[k], polygon[(k + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
}

/// The exact area of a convex polygon inside the texel (x, y).
fn convex_polygon_texel_area(polygon: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let mut piece = polygon.to_vec();
    piece = clip(&piece, |p| p[0] - x);
    piece = clip(&piece, |p| x + 1.0 - p[0]);
    piece = clip(&piece, |p| p[1] - y);
    piece = clip(&piece, |p| y + 1.0 - p[1]);
    if piece.len() < 3 { 0.0 } else { shoelace(&piece).abs() }
}

/// A circle as a polygon whose chords stray at most `sagitta` texels inside it.
fn circle_polyline(c: [f64; 2], radius: f64, sagitta: f64) -> Vec<[f64; 2]> {
    let step = 2.0 * (1.0 - sagitta / radius).acos();
    let count = (std::f64::consts::TAU / step).ceil() as usize;
    (0..count)
        .map(|k| {
            let angle = std::f64::consts::TAU * k as f64 / count as f64;
            [c[0] + radius * angle.cos(), c[1] + radius * angle.sin()]
        })
        .collect()
}

#[test]
fn disc_coverage_matches_the_exact_circle_area_to_1e_5_per_texel() {
    for (side, center, radius) in
        [(64u32, [31.3, 30.7], 20.45), (256, [0.0, 128.0], 100.2), (512, [250.1, 260.9], 199.7)]
    {
        // The polygon is exact to 1e-9 texel of the circle: its own area error is negligible.
        let polyline = circle_polyline(center, radius, 1e-9);
        let mut out = vec![0.0; (side * side) as usize];
        coverage(&[&polyline], DirtyRect::full(side, side), &mut out);
        let mut worst = 0.0f64;
        for y in 0..side {
            for x in 0..side {
                let exact =
                    disc_rect_area(center, radius, [x as f64, x as f64 + 1.0], [y as f64, y as f64 + 1.0]);
                worst = worst.max((out[(y * side + x) as usize] - exact).abs());
            }
        }
        println!("disc r = {radius} on {side}²: worst texel error {worst:.2e}");
        assert!(worst < 1e-5, "disc r = {radius}: worst texel error {worst:e}");
    }
}

#[test]
fn polygon_coverage_matches_clipped_areas_to_1e_5_per_texel() {
    // A convex heptagon with no edge on the grid.
    let heptagon: Vec<[f64; 2]> = (0..7)
        .map(|k| {
            let angle = 0.3 + std::f64::consts::TAU * k as f64 / 7.0;
            [24.37 + 17.9 * angle.cos(), 21.71 + 15.3 * angle.sin()]
        })
        .collect();
    let mut out = vec![0.0; 48 * 48];
    coverage(&[&heptagon], DirtyRect::full(48, 48), &mut out);
    let mut worst = 0.0f64;
    for y in 0..48 {
        for x in 0..48 {
            let exact = convex_polygon_texel_area(&heptagon, x as f64, y as f64);
            worst = worst.max((out[y * 48 + x] - exact).abs());
        }
    }
    println!("heptagon: worst texel error {worst:.2e}");
    assert!(worst < 1e-5, "heptagon: worst texel error {worst:e}");
}

#[test]
fn a_stored_circle_path_is_its_exact_coverage_to_the_16_bit_step() {
    // The path's cubic circle at 256²: stored coverage within half a step (+ the cubic's own
    // 4.2e-6 · r radial error) of the exact disc.
    let side = 256u32;
    let path = ProfilePath::circle([0.0, 0.5], 0.4, PathMode::Add);
    let profile = composed_profile(&Profile::new(side, side).unwrap(), &[path]);
    let (center, radius) = ([0.0, 128.0], 0.4 * 256.0);
    let mut worst = 0.0f64;
    for y in 0..side {
        for x in 0..side {
            let exact =
                disc_rect_area(center, radius, [x as f64, x as f64 + 1.0], [y as f64, y as f64 + 1.0]);
            let stored = f64::from(profile.coverage()[profile.index(x, y)]) / 65535.0;
            worst = worst.max((stored - exact).abs());
        }
    }
    println!("circle path at 256²: worst stored texel error {worst:.2e}");
    assert!(worst < 1e-5 + 4.2e-6 * radius * 1.5, "{worst:e}");
}

#[test]
fn a_cut_path_inside_an_add_path_leaves_the_exact_ring() {
    // Compositing is exact where at most one outline crosses a texel: here the cut lies wholly
    // inside the added square.
    let side = 64u32;
    let outer = [[0.1, 0.13], [0.61, 0.1], [0.64, 0.62], [0.12, 0.6]];
    let inner = [[0.2, 0.21], [0.5, 0.23], [0.47, 0.49], [0.22, 0.5]];
    let texels = |points: &[[f64; 2]]| points.iter().map(|p| [p[0] * 64.0, p[1] * 64.0]).collect::<Vec<_>>();
    let paths = [ProfilePath::polygon(&outer, PathMode::Add), ProfilePath::polygon(&inner, PathMode::Cut)];
    let ring = composed_profile(&Profile::new(side, side).unwrap(), &paths);
    let (outer, inner) = (texels(&outer), texels(&inner));
    let mut worst = 0.0f64;
    for y in 0..side {
        for x in 0..side {
            let (fx, fy) = (x as f64, y as f64);
            let exact = convex_polygon_texel_area(&outer, fx, fy) - convex_polygon_texel_area(&inner, fx, fy);
            let stored = f64::from(ring.coverage()[ring.index(x, y)]) / 65535.0;
            worst = worst.max((stored - exact).abs());
        }
    }
    assert!(worst <= 0.5 / 65535.0 + 1e-12, "ring: worst stored texel error {worst:e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn coverage_of_a_star_polygon_sums_to_its_area(
        radii in prop::collection::vec(2.0f64..14.0, 3..24),
        cx in 14.0f64..18.0,
        cy in 14.0f64..18.0,
        phase in 0.0f64..6.3,
    ) {
        // A star-shaped polygon around (cx, cy): simple, possibly non-convex.
        let n = radii.len();
        let polygon: Vec<[f64; 2]> = radii
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let angle = phase + std::f64::consts::TAU * k as f64 / n as f64;
                [cx + r * angle.cos(), cy + r * angle.sin()]
            })
            .collect();
        let mut out = vec![0.0; 32 * 32];
        coverage(&[&polygon], DirtyRect::full(32, 32), &mut out);
        let total: f64 = out.iter().sum();
        prop_assert!((total - shoelace(&polygon).abs()).abs() < 1e-9 * total.max(1.0));
        prop_assert!(out.iter().all(|&c| (0.0..=1.0).contains(&c)));
    }
}
