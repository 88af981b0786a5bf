//! Vector profile paths: closed outlines of cubic Bézier segments that add to or cut from the
//! painted profile, kept as vectors so that any map size rasterizes them exactly
//! ([`crate::coverage`]).
//!
//! Glossary:
//! - **width units**: path coordinates. x = column / W (so x = 1 is the profile's right edge and
//!   x = 0 the revolution axis), y = row / W down from the profile's top edge; one width unit is
//!   one object unit (CONTRACT §1). A path is the same shape at every map size.
//! - **node**: a point the outline passes through, with two **handles** (offsets from the point,
//!   width units): `handle_in` shapes the segment arriving at the node, `handle_out` the one
//!   leaving it. Both zero make a corner.
//! - **segment**: the cubic Bézier from node k to node k + 1 (the last node joins the first:
//!   paths are always closed) with control points `p_k`, `p_k + out_k`, `p_{k+1} + in_{k+1}`,
//!   `p_{k+1}`.
//! - **flattening**: the polyline that replaces each segment for rasterization, within
//!   [`FLATTEN_TOLERANCE_TEXELS`] of the curve.

/// Most nodes one path may have.
pub const MAX_PATH_NODES: usize = 65_536;

/// Most paths one profile may have.
pub const MAX_PATHS: usize = 4_096;

/// Largest coordinate magnitude of a node or handle, width units (a profile is at most 16384
/// widths tall).
pub const MAX_COORDINATE: f64 = 65_536.0;

/// Largest distance between a flattened segment and its curve, texels. Each texel's coverage
/// then differs from the curve's exact area by less than about 1.5 × this (a chord crossing a
/// texel is at most √2 long): a tenth of the 16-bit coverage step (1.5 × 10⁻⁵).
pub const FLATTEN_TOLERANCE_TEXELS: f64 = 1e-6;

/// Most chords one segment is flattened into, whatever its size.
const MAX_CHORDS_PER_SEGMENT: usize = 1 << 16;

/// What a path does to the coverage beneath it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PathMode {
    /// Coverage becomes at least the path's (`max`).
    #[default]
    Add,
    /// Coverage becomes at most the path's complement (`min(c, 1 − p)`).
    Cut,
}

/// One node of a path, width units.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PathNode {
    /// The point the outline passes through.
    pub point: [f64; 2],
    /// Offset of the handle shaping the segment that arrives here.
    pub handle_in: [f64; 2],
    /// Offset of the handle shaping the segment that leaves here.
    pub handle_out: [f64; 2],
}

impl PathNode {
    /// A corner node (both handles zero).
    pub fn corner(point: [f64; 2]) -> Self {
        Self { point, handle_in: [0.0; 2], handle_out: [0.0; 2] }
    }

    /// A smooth node whose handles are `out` and its mirror.
    pub fn smooth(point: [f64; 2], out: [f64; 2]) -> Self {
        Self { point, handle_in: [-out[0], -out[1]], handle_out: out }
    }
}

/// A closed outline that adds to or cuts from the profile.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ProfilePath {
    /// The nodes in order; the outline runs from each to the next and from the last to the first.
    pub nodes: Vec<PathNode>,
    /// Whether it adds or cuts.
    pub mode: PathMode,
}

/// Why a path cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError {
    /// Fewer than two nodes enclose nothing.
    #[error("a path needs at least 2 nodes, this one has {0}")]
    TooFewNodes(usize),
    /// More nodes than [`MAX_PATH_NODES`].
    #[error("a path may have at most {MAX_PATH_NODES} nodes, this one has {0}")]
    TooManyNodes(usize),
    /// More paths than [`MAX_PATHS`].
    #[error("a profile may have at most {MAX_PATHS} paths, this one has {0}")]
    TooManyPaths(usize),
    /// A coordinate is not finite or exceeds [`MAX_COORDINATE`].
    #[error("node {node} has a coordinate that is not a number within ±{MAX_COORDINATE} widths")]
    BadCoordinate {
        /// Index of the node.
        node: usize,
    },
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

impl ProfilePath {
    /// A circle of `radius` around `center` (width units) as 8 smooth nodes, each 45° arc a cubic
    /// with handles of length `4/3 · tan(π/16) · radius`: within 4.2 × 10⁻⁶ · radius of the circle.
    pub fn circle(center: [f64; 2], radius: f64, mode: PathMode) -> Self {
        let handle = 4.0 / 3.0 * (std::f64::consts::PI / 16.0).tan() * radius;
        let nodes = (0..8)
            .map(|k| {
                let angle = k as f64 * std::f64::consts::FRAC_PI_4;
                let (sin, cos) = angle.sin_cos();
                let point = [center[0] + radius * cos, center[1] + radius * sin];
                PathNode::smooth(point, [-handle * sin, handle * cos])
            })
            .collect();
        Self { nodes, mode }
    }

    /// A polygon through `points` (width units): corners only.
    pub fn polygon(points: &[[f64; 2]], mode: PathMode) -> Self {
        Self { nodes: points.iter().copied().map(PathNode::corner).collect(), mode }
    }

    /// Checks the node count and coordinates.
    pub fn validate(&self) -> Result<(), PathError> {
        let count = self.nodes.len();
        if count < 2 {
            return Err(PathError::TooFewNodes(count));
        }
        if count > MAX_PATH_NODES {
            return Err(PathError::TooManyNodes(count));
        }
        let good = |v: [f64; 2]| v.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE);
        match self.nodes.iter().position(|n| !(good(n.point) && good(n.handle_in) && good(n.handle_out))) {
            Some(node) => Err(PathError::BadCoordinate { node }),
            None => Ok(()),
        }
    }

    /// Splits segment `segment` (from node `segment` to the next) at parameter `t` ∈ (0, 1)
    /// by de Casteljau's construction: a new node there, the outline unchanged. Returns the new
    /// node's index.
    pub fn insert_node(&mut self, segment: usize, t: f64) -> usize {
        let count = self.nodes.len();
        let next = (segment + 1) % count;
        let [p0, p1, p2, p3] = self.segments().nth(segment).expect("a segment of this path");
        let lerp = |a: [f64; 2], b: [f64; 2]| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        let (q0, q1, q2) = (lerp(p0, p1), lerp(p1, p2), lerp(p2, p3));
        let (r0, r1) = (lerp(q0, q1), lerp(q1, q2));
        let s = lerp(r0, r1);
        let offset = |a: [f64; 2], from: [f64; 2]| [a[0] - from[0], a[1] - from[1]];
        self.nodes[segment].handle_out = offset(q0, p0);
        self.nodes[next].handle_in = offset(q2, p3);
        let node = PathNode { point: s, handle_in: offset(r0, s), handle_out: offset(r1, s) };
        self.nodes.insert(segment + 1, node);
        segment + 1
    }

    /// Turns node `index` into a corner (both handles zero), or a corner into a smooth node
    /// whose handles run parallel to the line between its neighbours, a third of the way to each.
    pub fn toggle_smooth(&mut self, index: usize) {
        let count = self.nodes.len();
        let node = &self.nodes[index];
        if node.handle_in != [0.0; 2] || node.handle_out != [0.0; 2] {
            self.nodes[index] = PathNode::corner(node.point);
            return;
        }
        let (prev, next) =
            (self.nodes[(index + count - 1) % count].point, self.nodes[(index + 1) % count].point);
        let out = [(next[0] - prev[0]) / 6.0, (next[1] - prev[1]) / 6.0];
        self.nodes[index] = PathNode::smooth(node.point, out);
    }

    /// The control points of every segment, width units.
    pub fn segments(&self) -> impl Iterator<Item = [[f64; 2]; 4]> + '_ {
        let count = self.nodes.len();
        (0..count).map(move |k| {
            let (a, b) = (&self.nodes[k], &self.nodes[(k + 1) % count]);
            [a.point, add(a.point, a.handle_out), add(b.point, b.handle_in), b.point]
        })
    }

    /// The smallest box holding every control point (and so the whole outline), width units:
    /// `(min, max)`; `None` without nodes.
    pub fn bounds(&self) -> Option<([f64; 2], [f64; 2])> {
        let mut points = self.segments().flatten();
        let first = points.next()?;
        Some(points.fold((first, first), |(lo, hi), p| {
            ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
        }))
    }

    /// The outline as a closed polyline in texels (width units × `texels_per_unit`), each
    /// segment within [`FLATTEN_TOLERANCE_TEXELS`] of its curve. The first point is not
    /// repeated at the end.
    pub fn flatten(&self, texels_per_unit: f64) -> Vec<[f64; 2]> {
        let mut polyline = Vec::new();
        for control in self.segments() {
            let [p0, p1, p2, p3] = control.map(|p| [p[0] * texels_per_unit, p[1] * texels_per_unit]);
            let chords = chord_count([p0, p1, p2, p3]);
            polyline.push(p0);
            for step in 1..chords {
                polyline.push(cubic_at([p0, p1, p2, p3], step as f64 / chords as f64));
            }
        }
        polyline
    }
}

/// Chords that keep a cubic within tolerance of its polyline: one for a straight segment (its
/// handles on the line through its ends: any back-and-forth along a line encloses no area),
/// else Wang's formula (the distance is at most `3/4 · max‖Δ²P‖ / n²` for `n` uniform chords).
fn chord_count([p0, p1, p2, p3]: [[f64; 2]; 4]) -> usize {
    let chord = [p3[0] - p0[0], p3[1] - p0[1]];
    let length = chord[0].hypot(chord[1]);
    let off_line = |p: [f64; 2]| {
        let d = [p[0] - p0[0], p[1] - p0[1]];
        if length > 0.0 { (d[0] * chord[1] - d[1] * chord[0]).abs() / length } else { d[0].hypot(d[1]) }
    };
    if off_line(p1).max(off_line(p2)) <= FLATTEN_TOLERANCE_TEXELS {
        return 1;
    }
    let second =
        |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (a[0] - 2.0 * b[0] + c[0]).hypot(a[1] - 2.0 * b[1] + c[1]);
    let bend = second(p0, p1, p2).max(second(p1, p2, p3));
    let chords = (0.75 * bend / FLATTEN_TOLERANCE_TEXELS).sqrt().ceil();
    (chords as usize).clamp(1, MAX_CHORDS_PER_SEGMENT)
}

/// The cubic's point at parameter `t` ∈ [0, 1].
pub fn cubic_at([p0, p1, p2, p3]: [[f64; 2]; 4], t: f64) -> [f64; 2] {
    let s = 1.0 - t;
    let (a, b, c, d) = (s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
    [a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0], a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1]]
}

/// Checks a profile's whole path list.
pub fn validate_paths(paths: &[ProfilePath]) -> Result<(), PathError> {
    if paths.len() > MAX_PATHS {
        return Err(PathError::TooManyPaths(paths.len()));
    }
    paths.iter().try_for_each(ProfilePath::validate)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_nodes_lie_on_the_circle_and_its_curve_stays_within_the_stated_error() {
        let path = ProfilePath::circle([0.5, 0.5], 0.25, PathMode::Add);
        assert_eq!(path.nodes.len(), 8);
        let worst = path
            .segments()
            .flat_map(|c| (0..=64).map(move |k| cubic_at(c, k as f64 / 64.0)))
            .map(|p| ((p[0] - 0.5).hypot(p[1] - 0.5) - 0.25).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 4.3e-6 * 0.25, "radial error {worst}");
    }

    #[test]
    fn flattening_stays_within_tolerance_of_the_curve() {
        let path = ProfilePath::circle([0.0, 0.0], 1.0, PathMode::Add);
        let scale = 500.0;
        let polyline = path.flatten(scale);
        // Every chord's midpoint lies within the tolerance (plus the cubic's own error) of the circle.
        let worst = (0..polyline.len())
            .map(|k| {
                let (a, b) = (polyline[k], polyline[(k + 1) % polyline.len()]);
                let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                (scale - mid[0].hypot(mid[1])).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst <= 4.3e-6 * scale + FLATTEN_TOLERANCE_TEXELS, "{worst}");
    }

    #[test]
    fn inserting_a_node_keeps_the_outline() {
        let original = ProfilePath::circle([0.4, 0.6], 0.3, PathMode::Add);
        let mut split = original.clone();
        let index = split.insert_node(2, 0.37);
        assert_eq!((index, split.nodes.len()), (3, 9));
        let on_original = |p: [f64; 2]| {
            let control = original.segments().nth(2).unwrap();
            (0..=2000)
                .map(|k| cubic_at(control, k as f64 / 2000.0))
                .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                .fold(f64::MAX, f64::min)
        };
        for segment in [2, 3] {
            let control = split.segments().nth(segment).unwrap();
            for k in 0..=10 {
                assert!(
                    on_original(cubic_at(control, k as f64 / 10.0)) < 2e-4,
                    "segment {segment} left the curve"
                );
            }
        }
    }

    #[test]
    fn toggling_a_node_makes_a_corner_or_a_smooth_node() {
        let mut path = ProfilePath::polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], PathMode::Add);
        path.toggle_smooth(1);
        let node = path.nodes[1];
        assert_eq!(node.handle_out, [-node.handle_in[0], -node.handle_in[1]]);
        assert!(node.handle_out != [0.0; 2]);
        path.toggle_smooth(1);
        assert_eq!(path.nodes[1], PathNode::corner([1.0, 0.0]));
    }

    #[test]
    fn straight_segments_are_one_chord() {
        let square = ProfilePath::polygon(&[[0.1, 0.1], [0.9, 0.1], [0.9, 0.9]], PathMode::Add);
        assert_eq!(square.flatten(4096.0).len(), 3);
        let circle = ProfilePath::circle([0.5, 0.5], 0.25, PathMode::Add);
        assert!(circle.flatten(1024.0).len() > 8 * 100);
    }

    #[test]
    fn validation_names_the_problem() {
        assert_eq!(
            ProfilePath::polygon(&[[0.0, 0.0]], PathMode::Add).validate(),
            Err(PathError::TooFewNodes(1))
        );
        let mut path = ProfilePath::polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], PathMode::Cut);
        assert_eq!(path.validate(), Ok(()));
        path.nodes[2].handle_in[1] = f64::NAN;
        assert_eq!(path.validate(), Err(PathError::BadCoordinate { node: 2 }));
    }
}
