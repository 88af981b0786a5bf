//! The profile's outline as polylines (marching squares on the ½-coverage level between pixel
//! centres), simplified to a tolerance (Douglas–Peucker), and what a lathe mesh of the same
//! silhouette accuracy would cost: the comparison the editor's status bar shows.
//!
//! Points are in texels, x to the right from the axis (the profile's left edge), y down.

use std::collections::HashMap;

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
    let mut next: HashMap<EdgeKey, EdgeKey> = HashMap::new();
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
