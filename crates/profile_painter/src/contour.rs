//! The profile's outline as polylines (marching squares on the ½-coverage level between pixel
//! centres), simplified to a tolerance (Douglas–Peucker), and what a lathe mesh of the same
//! silhouette accuracy would cost: the comparison the editor's status bar shows.
//!
//! Points are in texels, x to the right from the axis (the profile's left edge), y down.

use std::collections::BTreeMap;

use crate::profile::{COVERAGE_ONE, Profile};

/// A chain of points; `closed` when its last point joins its first.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// The points, texels.
    pub points: Vec<[f32; 2]>,
    /// Whether the chain is a loop.
    pub closed: bool,
}

/// The ½-coverage outlines of `profile` (outside the image counts as empty).
pub fn outline(profile: &Profile) -> Vec<Polyline> {
    let (w, h) = (profile.width() as i64, profile.height() as i64);
    let value = |x: i64, y: i64| -> f32 {
        if x < 0 || y < 0 || x >= w || y >= h {
            return 0.0;
        }
        profile.coverage()[(y * w + x) as usize] as f32 / COVERAGE_ONE as f32
    };
    // Edges of the grid of pixel centres, keyed by (x, y, horizontal) of their first centre.
    type EdgeKey = (i64, i64, bool);
    let crossing = |key: EdgeKey| -> [f32; 2] {
        let (x, y, horizontal) = key;
        let (x1, y1) = if horizontal { (x + 1, y) } else { (x, y + 1) };
        let (a, b) = (value(x, y), value(x1, y1));
        let t = ((0.5 - a) / (b - a)).clamp(0.0, 1.0);
        let centre = |x: i64, y: i64| [x as f32 + 0.5, y as f32 + 0.5];
        let (p, q) = (centre(x, y), centre(x1, y1));
        [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t]
    };
    // Ordered, so every run chains (and then simplifies) the outline from the same points.
    let mut next: BTreeMap<EdgeKey, EdgeKey> = BTreeMap::new();
    for y in -1..h {
        for x in -1..w {
            let inside =
                [value(x, y), value(x + 1, y), value(x + 1, y + 1), value(x, y + 1)].map(|v| v >= 0.5);
            let case = inside.iter().enumerate().fold(0, |c, (k, &i)| c | ((i as u8) << k));
            let top = (x, y, true);
            let right = (x + 1, y, false);
            let bottom = (x, y + 1, true);
            let left = (x, y, false);
            // Segments oriented with the inside on their right (y down), so chains are consistent.
            let segments: &[(EdgeKey, EdgeKey)] = match case {
                0 | 15 => &[],
                1 => &[(left, top)],
                2 => &[(top, right)],
                3 => &[(left, right)],
                4 => &[(right, bottom)],
                5 => &[(left, bottom), (right, top)],
                6 => &[(top, bottom)],
                7 => &[(left, bottom)],
                8 => &[(bottom, left)],
                9 => &[(bottom, top)],
                10 => &[(top, left), (bottom, right)],
                11 => &[(bottom, right)],
                12 => &[(right, left)],
                13 => &[(right, top)],
                _ => &[(top, left)],
            };
            for &(from, to) in segments {
                next.insert(from, to);
            }
        }
    }
    let mut lines = Vec::new();
    while let Some(&start) = next.keys().next() {
        let mut points = vec![crossing(start)];
        let mut at = start;
        let mut closed = false;
        while let Some(to) = next.remove(&at) {
            if to == start {
                closed = true;
                break;
            }
            points.push(crossing(to));
            at = to;
        }
        lines.push(Polyline { points, closed });
    }
    lines
}

/// `line` with as few points as keep every dropped point within `tolerance` texels.
pub fn simplify(line: &Polyline, tolerance: f32) -> Polyline {
    let points = &line.points;
    if points.len() < 3 {
        return line.clone();
    }
    let mut keep = vec![false; points.len()];
    if line.closed {
        // Split the loop at its first point and the point farthest from it.
        let far = (1..points.len())
            .max_by(|&a, &b| dist(points[0], points[a]).total_cmp(&dist(points[0], points[b])));
        let far = far.unwrap_or(points.len() / 2);
        keep[0] = true;
        keep[far] = true;
        mark(points, 0, far, tolerance, &mut keep);
        let mut wrapped: Vec<[f32; 2]> = points[far..].to_vec();
        wrapped.push(points[0]);
        let mut keep_wrapped = vec![false; wrapped.len()];
        mark(&wrapped, 0, wrapped.len() - 1, tolerance, &mut keep_wrapped);
        for (k, kept) in keep_wrapped.iter().enumerate().take(wrapped.len() - 1) {
            keep[far + k] |= kept;
        }
    } else {
        keep[0] = true;
        keep[points.len() - 1] = true;
        mark(points, 0, points.len() - 1, tolerance, &mut keep);
    }
    let points = points.iter().zip(&keep).filter(|(_, k)| **k).map(|(p, _)| *p).collect();
    Polyline { points, closed: line.closed }
}

fn dist(a: [f32; 2], b: [f32; 2]) -> f32 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Douglas–Peucker between `first` and `last` (both kept), iteratively.
fn mark(points: &[[f32; 2]], first: usize, last: usize, tolerance: f32, keep: &mut [bool]) {
    let mut stack = vec![(first, last)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (farthest, distance) = (a + 1..b)
            .map(|k| (k, crate::paint::distance_to_segment(points[k], points[a], points[b])))
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((a, 0.0));
        if distance > tolerance {
            keep[farthest] = true;
            stack.push((a, farthest));
            stack.push((farthest, b));
        }
    }
}

/// A lathe mesh equivalent to one revolved copy of the profile, at a silhouette tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatheEstimate {
    /// Segments around the axis (chord error within the tolerance at the largest radius).
    pub segments_around: u32,
    /// Profile polyline segments after simplification (those off the axis).
    pub profile_segments: u32,
    /// Triangles of the mesh: 2 per quad, 1 per quad touching the axis.
    pub triangles: u64,
}

/// The lathe mesh whose silhouette stays within `tolerance` texels of the profile's outline.
pub fn lathe_estimate(profile: &Profile, tolerance: f32) -> Option<LatheEstimate> {
    let lines: Vec<Polyline> = outline(profile).iter().map(|line| simplify(line, tolerance)).collect();
    let r_max = lines.iter().flat_map(|l| l.points.iter()).map(|p| p[0]).fold(0.0f32, f32::max);
    if r_max <= tolerance {
        return None;
    }
    // A chord of the circle of radius R over angle 2π/N sags R(1 − cos(π/N)).
    let segments_around = (std::f32::consts::PI / (1.0 - tolerance / r_max).acos()).ceil().max(3.0) as u32;
    let (mut profile_segments, mut triangles) = (0u32, 0u64);
    for line in &lines {
        let n = line.points.len();
        let count = if line.closed { n } else { n - 1 };
        for k in 0..count {
            let (a, b) = (line.points[k], line.points[(k + 1) % n]);
            let on_axis = |p: [f32; 2]| p[0] <= tolerance;
            let per_quad = match (on_axis(a), on_axis(b)) {
                (true, true) => continue,
                (false, false) => 2,
                _ => 1,
            };
            profile_segments += 1;
            triangles += per_quad * segments_around as u64;
        }
    }
    Some(LatheEstimate { segments_around, profile_segments, triangles })
}

/// A triangle mesh of the revolved profile, object space (profile width = 1, +Y up, the axis is
/// the Y axis), with flat normals per profile segment: the lathe mesh a conventional renderer
/// would draw for the same silhouette accuracy.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LatheMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals (outward).
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// The lathe mesh of [`lathe_estimate`]: the outline simplified to `tolerance` texels, each
/// segment revolved in `segments_around` steps (quads as two triangles, a fan where a segment
/// ends on the axis, nothing for segments along it).
pub fn lathe_mesh(profile: &Profile, tolerance: f32) -> Option<LatheMesh> {
    let estimate = lathe_estimate(profile, tolerance)?;
    let n = estimate.segments_around as usize;
    let (w, h) = (profile.width() as f32, profile.height() as f32);
    // Texel coordinates (x right from the axis, y down) to the meridian plane (r, y up).
    let meridian = |p: [f32; 2]| [p[0] / w, (h - p[1]) / w];
    let mut mesh = LatheMesh::default();
    for line in outline(profile).iter().map(|line| simplify(line, tolerance)) {
        let count = if line.closed { line.points.len() } else { line.points.len() - 1 };
        for k in 0..count {
            let (a, b) = (line.points[k], line.points[(k + 1) % line.points.len()]);
            let on_axis = |p: [f32; 2]| p[0] <= tolerance;
            if on_axis(a) && on_axis(b) {
                continue;
            }
            let (ma, mb) = (meridian(a), meridian(b));
            // Outlines keep the inside on their right in image coordinates (y down), so on
            // the left in the meridian plane (y up): the outward normal is (dy, −dr).
            let (dr, dy) = (mb[0] - ma[0], mb[1] - ma[1]);
            let length = dr.hypot(dy).max(1e-12);
            let normal_2d = [dy / length, -dr / length];
            let base = mesh.positions.len() as u32;
            for step in 0..=n {
                let angle = std::f32::consts::TAU * step as f32 / n as f32;
                let (sin, cos) = angle.sin_cos();
                for m in [ma, mb] {
                    mesh.positions.push([m[0] * cos, m[1], m[0] * sin]);
                    mesh.normals.push([normal_2d[0] * cos, normal_2d[1], normal_2d[0] * sin]);
                }
            }
            for step in 0..n as u32 {
                let (a0, b0, a1, b1) =
                    (base + 2 * step, base + 2 * step + 1, base + 2 * step + 2, base + 2 * step + 3);
                // One triangle where an end sits on the axis (its ring has collapsed).
                if !on_axis(a) {
                    mesh.indices.extend([a0, a1, b0]);
                }
                if !on_axis(b) {
                    mesh.indices.extend([b0, a1, b1]);
                }
            }
        }
    }
    Some(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rectangle_outlines_to_four_corners_and_a_cylinder_lathe() {
        // A 40 × 60 texel block touching the axis: a cylinder of radius 40 texels.
        let profile =
            Profile::from_fn(100, 100, |i, j| ((i < 40) && (20..80).contains(&j)) as u8 as f32).unwrap();
        let lines = outline(&profile);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].closed);
        let simple = simplify(&lines[0], 0.5);
        assert!(simple.points.len() <= 6, "{:?}", simple.points);
        let lathe = lathe_estimate(&profile, 0.5).unwrap();
        // Top and bottom discs (fans) and the side wall (quads); the marching-squares corner
        // cuts may survive simplification as one extra short segment each.
        assert!((3..=5).contains(&lathe.profile_segments), "{lathe:?}");
        let n = lathe.segments_around as u64;
        assert!(lathe.triangles >= 4 * n && lathe.triangles <= 8 * n, "{lathe:?}");
        // π / acos(1 − 0.5/40) ≈ 19.8.
        assert_eq!(lathe.segments_around, 20);
    }

    #[test]
    fn the_lathe_mesh_has_the_estimated_triangles_and_lies_on_the_solid() {
        let profile = crate::demo::vase(256, 384).unwrap();
        let estimate = lathe_estimate(&profile, 0.5).unwrap();
        let mesh = lathe_mesh(&profile, 0.5).unwrap();
        assert_eq!(mesh.indices.len() as u64, 3 * estimate.triangles);
        // Every vertex lies within a texel of the profile's edge: its meridian point is on the
        // ½-coverage outline of the profile, up to the simplification tolerance.
        let texel = 1.0 / 256.0;
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let r = p[0].hypot(p[2]);
            let (column, row) = ((r / texel) as i64, ((1.5 - p[1]) / texel) as i64);
            let mut near_edge = false;
            for dy in -2..=2 {
                for dx in -2..=2 {
                    let (x, y) = (column + dx, row + dy);
                    if x >= 0 && y >= 0 && x < 256 && y < 384 {
                        let solid = profile.is_solid(x as u32, y as u32);
                        near_edge |=
                            solid != profile.is_solid(column.clamp(0, 255) as u32, row.clamp(0, 383) as u32);
                    }
                }
            }
            assert!(near_edge || r < 2.0 * texel, "vertex {p:?} is not on the outline");
            assert!((n[0].hypot(n[1]).hypot(n[2]) - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn simplified_points_stay_within_tolerance_of_the_outline() {
        let profile = crate::demo::vase(256, 256).unwrap();
        for line in outline(&profile) {
            let simple = simplify(&line, 0.5);
            assert!(simple.points.len() < line.points.len() / 4);
            let n = simple.points.len();
            for p in &line.points {
                let nearest = (0..n)
                    .map(|k| {
                        crate::paint::distance_to_segment(*p, simple.points[k], simple.points[(k + 1) % n])
                    })
                    .fold(f32::INFINITY, f32::min);
                assert!(nearest <= 0.5 + 1e-4, "{nearest}");
            }
        }
    }
}
