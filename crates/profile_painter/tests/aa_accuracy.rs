//! Sub-texel accuracy of the anti-aliased distance bake against analytic distances, compared
//! with the binary EDT on the thresholded mask.

mod common;

use common::{disc, half_plane, median_max, rasterize};
use profile_painter::bake::{ShapeBakeOptions, bake_shape_map, edt};

/// Errors (texels) of the AA bake and of the binary EDT at every pixel `keep` accepts, plus the
/// AA bake's gradient angle errors (degrees) and gradient length deviations.
struct Errors {
    aa: Vec<f32>,
    binary: Vec<f32>,
    angle_deg: Vec<f32>,
    length: Vec<f32>,
}

fn measure(
    width: u32,
    height: u32,
    sd: impl Fn(f32, f32) -> f32 + Copy,
    keep: impl Fn(f32, f32) -> bool,
) -> Errors {
    let profile = rasterize(width, height, sd);
    let map = bake_shape_map(&profile, ShapeBakeOptions::default());
    let binary = edt::signed_distance(&profile.solid_mask(), width as usize, height as usize);
    let mut errors = Errors { aa: vec![], binary: vec![], angle_deg: vec![], length: vec![] };
    let h = 0.01;
    for j in 0..height {
        for i in 0..width {
            let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
            if !keep(x, y) {
                continue;
            }
            let truth = sd(x, y);
            let texel = map.texel(i, j);
            errors.aa.push((texel[2] * width as f32 - truth).abs());
            errors.binary.push((binary[(j * width + i) as usize] - truth).abs());
            // Analytic gradient in object space (+y up) by central differences.
            let gx = (sd(x + h, y) - sd(x - h, y)) / (2.0 * h);
            let gy = -(sd(x, y + h) - sd(x, y - h)) / (2.0 * h);
            let length = texel[0].hypot(texel[1]);
            errors.length.push((length - 1.0).abs());
            let cos = ((texel[0] * gx + texel[1] * gy) / (length * gx.hypot(gy))).clamp(-1.0, 1.0);
            errors.angle_deg.push(cos.acos().to_degrees());
        }
    }
    errors
}

fn report(name: &str, errors: Errors) -> [(f32, f32); 4] {
    let aa = median_max(errors.aa);
    let binary = median_max(errors.binary);
    let angle = median_max(errors.angle_deg);
    let length = median_max(errors.length);
    println!(
        "{name:<28} AA median {:.4} max {:.4} | binary median {:.4} max {:.4} | gradient angle median {:.3}° max {:.3}° | |∇|−1 max {:.2e}",
        aa.0, aa.1, binary.0, binary.1, angle.0, angle.1, length.1
    );
    [aa, binary, angle, length]
}

/// Reports every case, then fails on the first one out of bounds; returns the largest binary
/// EDT error seen, for the comparison.
fn check(cases: Vec<(String, Errors)>) -> f32 {
    let results: Vec<_> = cases.into_iter().map(|(name, errors)| (report(&name, errors), name)).collect();
    for ([aa, _, angle, length], name) in &results {
        // About twice the worst median measured (0.0226 texel, docs/bake.md).
        assert!(aa.0 <= 0.04, "{name}: AA median error {} texel", aa.0);
        assert!(aa.1 <= 0.3, "{name}: AA max error {} texel", aa.1);
        assert!(length.1 < 1e-4, "{name}: gradient not unit length ({})", length.1);
        assert!(angle.0 < 1.0, "{name}: gradient angle median {}°", angle.0);
    }
    results.iter().map(|([_, binary, _, _], _)| binary.1).fold(0.0, f32::max)
}

#[test]
fn disc_distances_are_sub_texel_accurate() {
    let cases = [(96.3, 80.7, 40.2), (100.5, 100.5, 12.75), (70.0, 64.25, 55.6), (90.1, 95.9, 3.3)].map(
        |(cx, cy, radius)| {
            (format!("disc r={radius} at ({cx}, {cy})"), measure(192, 192, disc(cx, cy, radius), |_, _| true))
        },
    );
    let binary_max = check(cases.into());
    assert!(binary_max >= 0.5, "the binary EDT's max error {binary_max} should show what AA buys");
}

#[test]
fn straight_edges_are_sub_texel_accurate_at_any_angle_and_offset() {
    let (width, height) = (160u32, 160u32);
    let mut cases = Vec::new();
    for angle_deg in [0.0f32, 7.5, 22.5, 30.0, 45.0, 63.4, 90.0, 121.0, 180.0, 243.0] {
        for offset in [0.0f32, 0.25, 0.5, 0.8] {
            let (px, py) = (80.0 + offset, 80.0 + offset * 0.5);
            let sd = half_plane(px, py, angle_deg.to_radians());
            // Ignore pixels nearer to the image border (top, bottom, right: empty beyond) than to
            // the line, and to the axis mirror on the left, where the field is not the half-plane's.
            let keep = move |x: f32, y: f32| {
                let border = (y).min(height as f32 - y).min(width as f32 - x).min(x);
                sd(x, y).abs() + 2.0 < border
            };
            cases.push((format!("edge {angle_deg}° offset {offset}"), measure(width, height, sd, keep)));
        }
    }
    let binary_max = check(cases);
    assert!(binary_max >= 0.5, "the binary EDT's max error {binary_max} should show what AA buys");
}

/// Exact signed distance (texels, y down) to the triangle `v` (either winding).
fn triangle(v: [(f32, f32); 3]) -> impl Fn(f32, f32) -> f32 + Copy {
    move |x, y| {
        let mut best = f32::INFINITY;
        let mut crossings = 0;
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let (ex, ey) = (b.0 - a.0, b.1 - a.1);
            let (wx, wy) = (x - a.0, y - a.1);
            let t = ((wx * ex + wy * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
            best = best.min((wx - ex * t).hypot(wy - ey * t));
            if (a.1 > y) != (b.1 > y) && x < a.0 + (y - a.1) * ex / ey {
                crossings += 1;
            }
        }
        if crossings % 2 == 1 { -best } else { best }
    }
}

/// Corners are the AA bake's weak spot: one straight edge per pixel rounds them. Corner sites
/// (`sites::sharpen_corners`) bring the median error within 4 texels of a corner from ≈ 0.095
/// to ≈ 0.02–0.025 texel where both edges are clean two pixels out (triangles 0 and 1); the
/// largest error stays ≈ 0.5 texel at single texels right at acute corners, and triangle 2's
/// corners are not yet recognised (median 0.094). Bounds: median ≤ 0.1, max ≤ 0.6 texel (the
/// binary EDT: medians 0.23–0.30, max up to 0.81).
#[test]
fn corner_distances_stay_within_bounds() {
    // Triangles with corners of 30° to 100° at sub-pixel positions; every texel within 4 texels
    // of a corner.
    let mut cases = Vec::new();
    for (k, v) in [
        [(40.3, 150.6), (140.16, 150.6), (40.3, 49.2)],
        [(60.7, 40.45), (150.2, 160.8), (30.25, 140.1)],
        [(100.5, 30.3), (160.4, 150.75), (40.6, 150.75)],
    ]
    .into_iter()
    .enumerate()
    {
        let sd = triangle(v);
        let keep = move |x: f32, y: f32| v.iter().any(|c| (x - c.0).hypot(y - c.1) < 4.0);
        cases.push((format!("triangle {k} corners"), measure(192, 192, sd, keep)));
    }
    for (name, errors) in cases {
        let [aa, binary, _, length] = report(&name, errors);
        assert!(aa.0 <= 0.1 && aa.1 <= 0.6, "{name}: AA median {} max {} texel", aa.0, aa.1);
        assert!(aa.0 < binary.0 && aa.1 < binary.1, "{name}: no better than the binary EDT");
        assert!(length.1 < 1e-4, "{name}: gradient not unit length");
    }
}
