//! Delaunay triangulation of the edge sites' feet, for their Voronoi diagram.
//!
//! Guibas & Stolfi's divide and conquer on a quad-edge structure (kept primal: each directed
//! edge knows its origin and its neighbours counterclockwise and clockwise around it): the
//! points sorted by x (then y) are split in halves, each triangulated (the two halves of the
//! top levels in parallel), and the halves are merged bottom-up along their common tangents.
//! The feet lie along curves, often collinear and cocircular on straight and round edges; the
//! merges cost about as much as the edges they cross, whatever the order of the feet.
//!
//! The predicates are exact in integers: the points are rounded onto a fixed-point grid
//! ([`FixedPoints`], steps far below an f32 ulp of the coordinates) where `orient2d` fits 64
//! bits and `incircle` 128; the tests check them against Shewchuk's adaptive floating-point
//! predicates (the `robust` crate).
//! Points that round to the same grid point are duplicates: one of them is triangulated.
//! The triangulation is the exact Delaunay triangulation of the rounded points: every convex
//! hull edge is there, and no starting triangle's far corners are involved.
//!
//! `fixed.rs` holds the fixed-point grid and its exact predicates.

mod fixed;

use fixed::{FixedPoints, bounds, fixed_incircle, fixed_orient};

const NONE: u32 = u32::MAX;

/// A Delaunay edge between two points, in one of its two directions, and the triangles on
/// either side of it (the reverse has them swapped: [`Self::reversed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct DelaunayEdge {
    pub from: u32,
    pub to: u32,
    /// The triangle (an index into the triangles) on the left of `from` → `to` (by
    /// `orient2d`: counterclockwise), and the one on its right; [`NO_TRIANGLE`] where that side
    /// has none (an edge of the convex hull).
    pub left: u32,
    pub right: u32,
}

impl DelaunayEdge {
    /// The same edge directed `to` → `from`.
    pub fn reversed(self) -> Self {
        Self { from: self.to, to: self.from, left: self.right, right: self.left }
    }
}

/// See [`DelaunayEdge`].
pub(super) const NO_TRIANGLE: u32 = NONE;

/// The Delaunay triangulation's memory, kept from one bake to the next where the caller asks
/// (fresh arrays of this size are mapped page by page: their first touches cost more than a
/// small triangulation), else given back as soon as each part is done with.
#[derive(Default)]
pub(super) struct Triangulator {
    fixed: Vec<[i64; 2]>,
    keyed: [Vec<(u64, u32)>; 2],
    ids: Vec<u32>,
    mesh: QuadEdges,
    /// The top level's right half, triangulated beside the left one.
    right: QuadEdges,
    face: Vec<u32>,
    seen: Vec<bool>,
    /// The mesh's counterclockwise hull edge leaving its first point, until it is extracted
    /// (`None`: no mesh, fewer than two distinct points).
    hull: Option<u32>,
    /// The last mesh's memory is kept for the next (see [`Self::mesh`]).
    keep_memory: bool,
}

impl Triangulator {
    /// The Delaunay triangulation of `points` as a mesh, for [`Self::extract`]; with
    /// `keep_memory` its memory is kept for the next one, else given back part by part (the
    /// sort's scratch once the mesh is made, the rings before the edges are listed, the rest
    /// once they are).
    pub fn mesh(&mut self, points: &[[f64; 2]], keep_memory: bool) {
        self.keep_memory = keep_memory;
        // Few points are cut across x alone (no medians to find, no hulls to walk).
        self.mesh_with_cuts(points, |distinct| distinct > ALTERNATING_CUTS_POINTS);
    }

    /// [`Self::mesh`], cutting across the longer side at every level where
    /// `alternating(distinct points)` (see [`QuadEdges::triangulate`]).
    fn mesh_with_cuts(&mut self, points: &[[f64; 2]], alternating: impl Fn(usize) -> bool) {
        self.hull = None;
        let n = points.len();
        if n < 2 || n >= (NONE / 8) as usize {
            self.fixed.clear();
            return;
        }
        let (low, high) = bounds(points);
        let grid = FixedPoints::new(low, high);
        let Self { fixed, keyed, ids, mesh, right, hull, keep_memory, .. } = self;
        fixed.clear();
        fixed.extend(points.iter().map(|&p| grid.fixed(p)));
        distinct(fixed, keyed, ids);
        if ids.len() < 2 {
            return;
        }
        mesh.clear(ids.len());
        // `distinct` lists the points by x then y.
        let sorted = !alternating(ids.len());
        let (_, [first_hull, _]) = mesh.triangulate(fixed, ids, sorted, right);
        if !*keep_memory {
            // Hundreds of megabytes for a dense edge: given back as soon as they are done with,
            // rather than held through the extraction and the rows.
            (*keyed, *ids, *right) = Default::default();
        }
        *hull = Some(first_hull);
    }

    /// The last mesh's edges (each once, in one direction) and triangles (see
    /// [`QuadEdges::extract`]; none without a mesh).
    pub fn extract(&mut self, edges: &mut Vec<DelaunayEdge>, triangles: &mut Vec<[u32; 3]>) {
        edges.clear();
        triangles.clear();
        let Some(hull) = self.hull.take() else {
            return;
        };
        let large = !self.keep_memory;
        if large {
            self.fixed = Vec::new();
        }
        self.mesh.extract(hull, (&mut self.face, &mut self.seen), edges, triangles, large);
        if large {
            *self = Self::default();
        }
    }
}

/// Triangulations of more points cut across the longer side at every level (see
/// [`QuadEdges::triangulate`]; at 1024² a smooth edge has 3 000 feet, noise a million).
const ALTERNATING_CUTS_POINTS: usize = 1 << 16;

/// The ids of the distinct grid points, by x then y (of a point and its duplicates, the
/// lowest id), into `ids`; `keyed` is scratch memory.
fn distinct(fixed: &[[i64; 2]], [keyed, other]: &mut [Vec<(u64, u32)>; 2], ids: &mut Vec<u32>) {
    // Coordinates lie within [0, 2³⁰]: x and y side by side in one key.
    keyed.clear();
    keyed.extend(fixed.iter().enumerate().map(|(id, &[x, y])| (((x as u64) << 31) | y as u64, id as u32)));
    // By the key's top 12 bits (x's) into buckets, then each bucket by comparison (points of
    // one vertical run share a bucket): two passes and small sorts, where a comparison sort of
    // all the pairs took 40 ns a point and a byte-wise radix sort 30.
    const BUCKET_BITS: u32 = 12;
    // Keys lie below 2⁶² (x within 2³⁰, shifted by 31).
    let shift = 62 - BUCKET_BITS;
    let mut start = vec![0usize; (1 << BUCKET_BITS) + 1];
    for &(key, _) in keyed.iter() {
        start[(key >> shift) as usize + 1] += 1;
    }
    for bucket in 0..1 << BUCKET_BITS {
        start[bucket + 1] += start[bucket];
    }
    other.resize(keyed.len(), (0, 0));
    let mut next = start.clone();
    for &entry in keyed.iter() {
        let bucket = (entry.0 >> shift) as usize;
        other[next[bucket]] = entry;
        next[bucket] += 1;
    }
    for bucket in start.windows(2) {
        if bucket[1] - bucket[0] > 1 {
            other[bucket[0]..bucket[1]].sort_unstable();
        }
    }
    std::mem::swap(keyed, other);
    keyed.dedup_by_key(|entry| entry.0);
    ids.clear();
    ids.extend(keyed.iter().map(|&(_, id)| id));
}

/// The order a cut splits points in: by x then y (a cut across x), or by y then −x (across y:
/// the same order turned a quarter, which keeps orientations, so one merge serves both).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Frame {
    AcrossX,
    AcrossY,
}

impl Frame {
    /// The frame that cuts the longer side of the bounding box of `ids`.
    fn across_longer_side(points: &[[i64; 2]], ids: &[u32]) -> Self {
        let (mut low, mut high) = ([i64::MAX; 2], [i64::MIN; 2]);
        for &id in ids {
            let p = points[id as usize];
            for axis in 0..2 {
                low[axis] = low[axis].min(p[axis]);
                high[axis] = high[axis].max(p[axis]);
            }
        }
        if high[0] - low[0] >= high[1] - low[1] { Frame::AcrossX } else { Frame::AcrossY }
    }

    /// A point's place in the frame's order.
    #[inline(always)]
    fn key(self, [x, y]: [i64; 2]) -> (i64, i64) {
        match self {
            Frame::AcrossX => (x, y),
            Frame::AcrossY => (y, -x),
        }
    }
}

/// Halves of at least this many points are triangulated in parallel.
const PARALLEL_POINTS: usize = 1024;

/// A triangulation as directed edges: edge `e` and its reverse `e ^ 1` are made together.
/// Aligned to its own cache lines: the halves triangulated in parallel push edges into two of
/// these side by side in [`Triangulator`], and lengths sharing a line ran both at half speed.
#[derive(Default)]
#[repr(align(128))]
struct QuadEdges {
    /// The point each directed edge leaves from ([`NONE`]: deleted).
    origin: Vec<u32>,
    /// The next directed edge counterclockwise around the same origin, and the next clockwise.
    onext: Vec<u32>,
    oprev: Vec<u32>,
    /// Deleted edges (the even one of each pair), whose slots the next new edges take: a
    /// merge deletes about as many edges as the triangulation keeps, and without reuse the
    /// lists grew to twice its size.
    free: Vec<u32>,
}

/// The reverse of directed edge `e`.
#[inline(always)]
fn sym(e: u32) -> u32 {
    e ^ 1
}

impl QuadEdges {
    #[inline(always)]
    fn dest(&self, e: u32) -> u32 {
        self.origin[sym(e) as usize]
    }

    #[inline(always)]
    fn onext(&self, e: u32) -> u32 {
        self.onext[e as usize]
    }

    #[inline(always)]
    fn oprev(&self, e: u32) -> u32 {
        self.oprev[e as usize]
    }

    /// The next edge counterclockwise around the face on the left of `e`.
    #[inline(always)]
    fn lnext(&self, e: u32) -> u32 {
        self.oprev(sym(e))
    }

    /// The previous edge around the face on the right of `e`.
    #[inline(always)]
    fn rprev(&self, e: u32) -> u32 {
        self.onext(sym(e))
    }

    /// A new edge from point `from` to point `to`, alone in its rings.
    fn make_edge(&mut self, from: u32, to: u32) -> u32 {
        if let Some(e) = self.free.pop() {
            let (i, j) = (e as usize, e as usize + 1);
            (self.origin[i], self.origin[j]) = (from, to);
            (self.onext[i], self.onext[j]) = (e, e + 1);
            (self.oprev[i], self.oprev[j]) = (e, e + 1);
            return e;
        }
        let e = self.origin.len() as u32;
        self.origin.extend([from, to]);
        self.onext.extend([e, e + 1]);
        self.oprev.extend([e, e + 1]);
        e
    }

    /// Guibas & Stolfi's splice on the origin rings: joins the rings of `a` and `b` if they are
    /// apart, splits them if they are one.
    fn splice(&mut self, a: u32, b: u32) {
        let (a_next, b_next) = (self.onext(a), self.onext(b));
        self.onext[a as usize] = b_next;
        self.onext[b as usize] = a_next;
        self.oprev[b_next as usize] = a;
        self.oprev[a_next as usize] = b;
    }

    /// A new edge from the destination of `a` to the origin of `b`, with the faces of `a` and `b`
    /// on its left.
    fn connect(&mut self, a: u32, b: u32) -> u32 {
        let e = self.make_edge(self.dest(a), self.origin[b as usize]);
        self.splice(e, self.lnext(a));
        self.splice(sym(e), b);
        e
    }

    fn delete(&mut self, e: u32) {
        self.splice(e, self.oprev(e));
        self.splice(sym(e), self.oprev(sym(e)));
        self.origin[e as usize] = NONE;
        self.origin[sym(e) as usize] = NONE;
        self.free.push(e & !1);
    }

    /// Triangulates the points `ids` (into `points`; distinct, at least 2; reordered here) into
    /// `self`. Returns the frame of its last cut and, in that frame's order, the
    /// counterclockwise convex hull edge leaving the first point and the clockwise one leaving
    /// the last.
    ///
    /// With `sorted` (`ids` by x then y), every cut is across x, at the middle of the list.
    /// Otherwise each cut is across the longer side of the points' bounding box, at the median
    /// (Dwyer's alternating cuts): cutting only across x, the feet of a dense edge (noise)
    /// split into slivers a texel wide and a map tall, each of whose merges runs the whole
    /// height. The halves of the top levels are triangulated in parallel.
    ///
    /// `spare` is memory for the right half where the halves are triangulated in parallel.
    fn triangulate(
        &mut self,
        points: &[[i64; 2]],
        ids: &mut [u32],
        sorted: bool,
        spare: &mut QuadEdges,
    ) -> (Frame, [u32; 2]) {
        if ids.len() <= 3 {
            if !sorted {
                ids.sort_unstable_by_key(|&id| points[id as usize]);
            }
            return (Frame::AcrossX, self.base_case(points, ids));
        }
        let frame = if sorted { Frame::AcrossX } else { Frame::across_longer_side(points, ids) };
        let middle = ids.len() / 2;
        if !sorted {
            ids.select_nth_unstable_by_key(middle, |&id| frame.key(points[id as usize]));
        }
        let (left, right) = ids.split_at_mut(middle);
        let (left_hull, right_hull) = if left.len() + right.len() >= 2 * PARALLEL_POINTS {
            spare.clear(right.len());
            // Halves this large split again in parallel: in fresh memory (large maps only).
            let (left_hull, (right_frame, right_hull)) = rayon::join(
                || self.triangulate(points, left, sorted, &mut QuadEdges::default()),
                || spare.triangulate(points, right, sorted, &mut QuadEdges::default()),
            );
            let offset = self.append(spare);
            (left_hull, (right_frame, right_hull.map(|e| e + offset)))
        } else {
            (self.triangulate(points, left, sorted, spare), self.triangulate(points, right, sorted, spare))
        };
        // The hull edges in this cut's frame: as returned, or found around the hull.
        let in_frame = |mesh: &Self, (hull_frame, hull): (Frame, [u32; 2])| {
            if hull_frame == frame { hull } else { mesh.extremes(points, frame, hull[0]) }
        };
        let [left_out, left_in] = in_frame(self, left_hull);
        let [right_in, right_out] = in_frame(self, right_hull);
        (frame, self.merge(points, [left_out, left_in], [right_in, right_out]).into())
    }

    /// Copies `other`'s edges after `self`'s; returns the offset added to their numbers.
    fn append(&mut self, other: &QuadEdges) -> u32 {
        let offset = self.origin.len() as u32;
        self.origin.extend_from_slice(&other.origin);
        self.onext.extend(other.onext.iter().map(|&e| e + offset));
        self.oprev.extend(other.oprev.iter().map(|&e| e + offset));
        self.free.extend(other.free.iter().map(|&e| e + offset));
        offset
    }

    /// No edges, and room for a triangulation of `points` points.
    fn clear(&mut self, points: usize) {
        // At most 3n − 3 edges, two directed edges each.
        let half_edges = 6 * points;
        for list in [&mut self.origin, &mut self.onext, &mut self.oprev] {
            list.clear();
            list.reserve(half_edges);
        }
        self.free.clear();
    }

    /// Two or three points (by x then y): an edge, a triangle, or a chain of two edges
    /// (collinear). Returns the counterclockwise hull edge leaving the first point and the
    /// clockwise one leaving the last.
    fn base_case(&mut self, points: &[[i64; 2]], ids: &[u32]) -> [u32; 2] {
        let ccw = |a: u32, b: u32, c: u32| {
            fixed_orient(points[a as usize], points[b as usize], points[c as usize]) > 0
        };
        match *ids {
            [a, b] => {
                let e = self.make_edge(a, b);
                [e, sym(e)]
            }
            [a, b, c] => {
                let first = self.make_edge(a, b);
                let second = self.make_edge(b, c);
                self.splice(sym(first), second);
                if ccw(a, b, c) {
                    self.connect(second, first);
                    [first, sym(second)]
                } else if ccw(a, c, b) {
                    let third = self.connect(second, first);
                    [sym(third), third]
                } else {
                    // Collinear: a chain along the line.
                    [first, sym(second)]
                }
            }
            _ => unreachable!("two or three points"),
        }
    }

    /// From `hull`, a convex hull edge with the outer face on its right: the counterclockwise
    /// hull edge leaving the first point in `frame`'s order and the clockwise one leaving the
    /// last, the hull edges a merge along a cut of that frame starts from. A walk around the
    /// hull (every edge of a collinear chain, both ways).
    fn extremes(&self, points: &[[i64; 2]], frame: Frame, hull: u32) -> [u32; 2] {
        let key = |e: u32| frame.key(points[self.origin[e as usize] as usize]);
        let (mut first, mut last_into) = (hull, hull);
        let mut e = self.rprev(hull);
        while e != hull {
            if key(e) < key(first) {
                first = e;
            }
            if key(sym(e)) > key(sym(last_into)) {
                last_into = e;
            }
            e = self.rprev(e);
        }
        [first, sym(last_into)]
    }

    /// Merges two triangulations side by side (every point of the left one before every point
    /// of the right one in a [`Frame`]'s order), each given by its outer and inner convex hull
    /// edges as [`Self::extremes`] finds them (`[left_out, left_in]`, `[right_in, right_out]`);
    /// returns the counterclockwise hull edge leaving the first point and the clockwise one
    /// leaving the last.
    fn merge(
        &mut self,
        points: &[[i64; 2]],
        [mut left_out, mut left_in]: [u32; 2],
        [mut right_in, mut right_out]: [u32; 2],
    ) -> (u32, u32) {
        let p = |v: u32| points[v as usize];
        let ccw = |a: u32, b: u32, c: u32| fixed_orient(p(a), p(b), p(c)) > 0;
        let in_circle = |a: u32, b: u32, c: u32, d: u32| fixed_incircle(p(a), p(b), p(c), p(d)) > 0;
        // The lower common tangent.
        loop {
            if ccw(self.origin[right_in as usize], self.origin[left_in as usize], self.dest(left_in)) {
                left_in = self.lnext(left_in);
            } else if ccw(self.origin[left_in as usize], self.dest(right_in), self.origin[right_in as usize])
            {
                right_in = self.rprev(right_in);
            } else {
                break;
            }
        }
        let mut base = self.connect(sym(right_in), left_in);
        if self.origin[left_in as usize] == self.origin[left_out as usize] {
            left_out = sym(base);
        }
        if self.origin[right_in as usize] == self.origin[right_out as usize] {
            right_out = base;
        }
        // Up from the tangent: each step joins the base's ends to the next point on one side,
        // deleting the edges that point's circle shows are no longer Delaunay.
        loop {
            let left = self.candidate(points, base, self.onext(sym(base)), Self::onext);
            let right = self.candidate(points, base, self.oprev(base), Self::oprev);
            base = match (left, right) {
                (None, None) => break,
                (Some(left), Some(right))
                    if !in_circle(
                        self.dest(left),
                        self.origin[left as usize],
                        self.origin[right as usize],
                        self.dest(right),
                    ) =>
                {
                    self.connect(sym(base), sym(left))
                }
                (Some(left), None) => self.connect(sym(base), sym(left)),
                (_, Some(right)) => self.connect(right, sym(base)),
            };
        }
        (left_out, right_out)
    }

    /// A merge step's candidate on one side of `base` (which runs from the right side to the
    /// left): from `first`, an edge out of one of the base's ends, each next by `next` around
    /// that end, the first whose circle through the base's ends holds the one after it not,
    /// deleting those before it (no longer Delaunay); `None` where `first` does not rise above
    /// the base.
    #[inline(always)]
    fn candidate(
        &mut self,
        points: &[[i64; 2]],
        base: u32,
        first: u32,
        next: impl Fn(&Self, u32) -> u32,
    ) -> Option<u32> {
        let p = |v: u32| points[v as usize];
        let (from, to) = (self.origin[base as usize], self.dest(base));
        // Above the base: on its right.
        if fixed_orient(p(self.dest(first)), p(to), p(from)) <= 0 {
            return None;
        }
        let mut candidate = first;
        while fixed_incircle(p(to), p(from), p(self.dest(candidate)), p(self.dest(next(self, candidate)))) > 0
        {
            let following = next(self, candidate);
            self.delete(candidate);
            candidate = following;
        }
        Some(candidate)
    }

    /// The triangulation's edges (each once, in one direction) and triangles
    /// (counterclockwise); `hull` is a convex hull edge with the outer face on
    /// its right. `face` and `seen` are scratch memory. With `release` the rings around the
    /// points and `seen` are given back once the triangles are found, before the edges are
    /// listed (the mesh is then left without its rings).
    fn extract(
        &mut self,
        hull: u32,
        (face, seen): (&mut Vec<u32>, &mut Vec<bool>),
        edges: &mut Vec<DelaunayEdge>,
        triangles: &mut Vec<[u32; 3]>,
        release: bool,
    ) {
        face.clear();
        face.resize(self.origin.len(), NONE);
        seen.clear();
        seen.resize(self.origin.len(), false);
        // The outer face first (every edge of a collinear chain, both ways): every other face
        // is a triangle, counterclockwise, so no orientation need be tested.
        let mut e = sym(hull);
        loop {
            seen[e as usize] = true;
            e = self.lnext(e);
            if e == sym(hull) {
                break;
            }
        }
        for e in 0..self.origin.len() as u32 {
            if self.origin[e as usize] == NONE || seen[e as usize] {
                continue;
            }
            let (second, third) = (self.lnext(e), self.lnext(self.lnext(e)));
            debug_assert_eq!(self.lnext(third), e, "an inner face is a triangle");
            for edge in [e, second, third] {
                face[edge as usize] = triangles.len() as u32;
                seen[edge as usize] = true;
            }
            triangles.push([e, second, third].map(|edge| self.origin[edge as usize]));
        }
        if release {
            (self.onext, self.oprev, *seen) = Default::default();
        }
        // Each live edge once, as its even direction (half the list; the reverse is the odd
        // one), exactly as many as there are (a filtered iterator would grow the list by
        // doubling).
        edges.reserve_exact(self.origin.len() / 2 - self.free.len());
        edges.extend(
            (0..self.origin.len() as u32).step_by(2).filter(|&e| self.origin[e as usize] != NONE).map(|e| {
                DelaunayEdge {
                    from: self.origin[e as usize],
                    to: self.dest(e),
                    left: face[e as usize],
                    right: face[sym(e) as usize],
                }
            }),
        );
    }
}

/// The lowest and highest coordinate of the points along each axis (±∞ reversed for none).
#[cfg(test)]
mod tests {
    use robust::{Coord, incircle, orient2d};

    use super::*;

    fn coord(points: &[[f64; 2]], i: u32) -> Coord<f64> {
        Coord { x: points[i as usize][0], y: points[i as usize][1] }
    }

    /// The points as the triangulation sees them: on its fixed-point grid.
    fn on_fixed_grid(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let (low, high) = bounds(points);
        let grid = FixedPoints::new(low, high);
        points.iter().map(|&p| grid.fixed(p).map(|v| v as f64)).collect()
    }

    /// The convex hull's corners, counterclockwise (Andrew's monotone chain).
    fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let mut sorted = points.to_vec();
        sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        sorted.dedup();
        if sorted.len() < 3 {
            return sorted;
        }
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let mut hull: Vec<[f64; 2]> = Vec::new();
        for pass in [sorted.clone(), sorted.iter().rev().copied().collect()] {
            let start = hull.len();
            for p in pass {
                while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                    hull.pop();
                }
                hull.push(p);
            }
            hull.pop();
        }
        hull
    }

    /// Every triangle of real points (on the fixed-point grid) has no point strictly inside its
    /// circumcircle, and the edges come in pairs.
    fn assert_delaunay(points: &[[f64; 2]]) {
        for alternating in [false, true] {
            let (mut edges, mut triangles) = (Vec::new(), Vec::new());
            let mut triangulator = Triangulator::default();
            triangulator.mesh_with_cuts(points, |_| alternating);
            triangulator.extract(&mut edges, &mut triangles);
            assert_triangulation_is_delaunay(points, &edges, &triangles);
        }
    }

    /// See [`assert_delaunay`]; of many edges only a sample is checked against every point.
    fn assert_triangulation_is_delaunay(points: &[[f64; 2]], edges: &[DelaunayEdge], triangles: &[[u32; 3]]) {
        let points = &on_fixed_grid(points)[..];
        // Both directions of every edge.
        let edges = &edges.iter().flat_map(|&e| [e, e.reversed()]).collect::<Vec<_>>()[..];
        let index: std::collections::HashMap<(u32, u32), usize> =
            edges.iter().enumerate().map(|(k, e)| ((e.from, e.to), k)).collect();
        for &[a, b, c] in triangles {
            let edge = |u: u32, w: u32| index.contains_key(&(u, w));
            assert!(edge(a, b) && edge(b, c) && edge(c, a), "triangle {a} {b} {c} has its edges");
            assert!(orient2d(coord(points, a), coord(points, b), coord(points, c)) > 0.0, "counterclockwise");
        }
        // Each edge's side triangles hold it, on the side named; the reverse edge has them
        // swapped.
        for e in edges {
            for (t, sign) in [(e.left, 1.0), (e.right, -1.0)] {
                if t == NO_TRIANGLE {
                    continue;
                }
                let v = triangles[t as usize];
                assert!(v.contains(&e.from) && v.contains(&e.to), "{e:?}: triangle {v:?}");
                let apex = v.into_iter().find(|&u| u != e.from && u != e.to).unwrap();
                let o = orient2d(coord(points, e.from), coord(points, e.to), coord(points, apex));
                assert!(o * sign > 0.0, "{e:?}: apex {apex} on the wrong side");
            }
            let reverse = &edges[index[&(e.to, e.from)]];
            assert_eq!((reverse.left, reverse.right), (e.right, e.left));
        }
        // The triangles tile the convex hull of the distinct points: their areas add up to
        // the hull's (twice the areas, exact in these magnitudes).
        let twice_area = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        };
        let triangles_area: f64 = triangles
            .iter()
            .map(|&[a, b, c]| twice_area(points[a as usize], points[b as usize], points[c as usize]))
            .sum();
        let hull = convex_hull(points);
        let hull_area: f64 =
            (1..hull.len().saturating_sub(1)).map(|k| twice_area(hull[0], hull[k], hull[k + 1])).sum();
        assert!(
            (triangles_area - hull_area).abs() <= 1e-9 * hull_area.abs().max(1.0),
            "triangles {triangles_area} for a hull of {hull_area}"
        );
        let edges: Vec<(u32, u32)> = edges.iter().map(|e| (e.from, e.to)).collect();
        let set: std::collections::HashSet<(u32, u32)> = edges.iter().copied().collect();
        assert_eq!(set.len(), edges.len(), "each directed edge once");
        for &(a, b) in &edges {
            assert!(set.contains(&(b, a)), "edge {a}–{b} in both directions");
        }
        let c = |i: u32| coord(points, i);
        for &(a, b) in edges.iter().step_by((edges.len() / 3000).max(1)) {
            // Some empty circle passes through a and b: the edge is locally Delaunay against
            // every third point on either side, checked through the triangles they form.
            let (mut left, mut right) = (None::<u32>, None::<u32>);
            for q in 0..points.len() as u32 {
                let o = orient2d(c(a), c(b), c(q));
                let better = |best: Option<u32>, ccw: bool| match best {
                    None => true,
                    Some(r) => {
                        let inside = if ccw {
                            incircle(c(a), c(b), c(r), c(q))
                        } else {
                            incircle(c(b), c(a), c(r), c(q))
                        };
                        inside > 0.0
                    }
                };
                if o > 0.0 && better(left, true) {
                    left = Some(q);
                } else if o < 0.0 && better(right, false) {
                    right = Some(q);
                }
            }
            if let (Some(l), Some(r)) = (left, right) {
                assert!(incircle(c(a), c(b), c(l), c(r)) <= 0.0, "edge {a}–{b} is not Delaunay");
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// The integer predicates agree in sign with Shewchuk's exact ones on the grid
        /// (coordinates within [0, 2³⁰], on a coarse lattice so that degenerate cases are
        /// common).
        #[test]
        fn integer_predicates_agree_with_shewchuks(
            grid in proptest::collection::vec((0i64..6, 0i64..6), 4),
            scale in 0u32..28,
        ) {
            let points: Vec<[i64; 2]> = grid.iter().map(|&(x, y)| [x << scale, y << scale]).collect();
            let c = |p: [i64; 2]| Coord { x: p[0] as f64, y: p[1] as f64 };
            let [a, b, q, d] = [points[0], points[1], points[2], points[3]];
            let orient = orient2d(c(a), c(b), c(q));
            let orient_sign = if orient > 0.0 { 1 } else if orient < 0.0 { -1 } else { 0 };
            proptest::prop_assert_eq!(fixed_orient(a, b, q).signum(), orient_sign);
            proptest::prop_assert_eq!(fixed_incircle(a, b, q, d) > 0, incircle(c(a), c(b), c(q), c(d)) > 0.0);
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// Random points on a coarse grid (collinear, cocircular and repeated points in
        /// plenty) and points along arcs, as the feet of an edge lie, triangulate to Delaunay.
        #[test]
        fn random_grid_and_arc_points_triangulate_to_delaunay(
            grid in proptest::collection::vec((0u8..12, 0u8..12), 0..60),
            arc in proptest::collection::vec(0.0f64..std::f64::consts::TAU, 0..40),
            radius in 2.0f64..30.0,
        ) {
            let mut points: Vec<[f64; 2]> = grid.iter().map(|&(x, y)| [x as f64 * 0.5, y as f64 * 0.5]).collect();
            points.extend(arc.iter().map(|&a| [20.0 + radius * a.cos(), 20.0 + radius * a.sin()]));
            assert_delaunay(&points);
        }
    }

    /// Enough points for the top levels' halves to be triangulated in parallel and merged across
    /// the two meshes: feet along a vase-like outline (long straight and round runs), a lattice
    /// patch and random points.
    #[test]
    fn halves_triangulated_in_parallel_merge_to_delaunay() {
        let mut points: Vec<[f64; 2]> = (0..1500)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 1500.0;
                [300.0 + 180.0 * a.cos() + 40.0 * (3.0 * a).sin(), 300.0 + 250.0 * a.sin()]
            })
            .collect();
        points.extend((0..600).map(|k| [120.5, 40.5 + k as f64 * 0.75]));
        points.extend((0..400).map(|k| [400.5 + (k % 20) as f64, 500.5 + (k / 20) as f64]));
        let mut random = crate::stress::Xorshift::new(0x9e37_79b9_7f4a_7c15);
        points.extend((0..800).map(|_| {
            let bits = random.next_u64();
            [(bits % 60_000) as f64 / 100.0, ((bits >> 20) % 60_000) as f64 / 100.0]
        }));
        assert!(points.len() >= 2 * PARALLEL_POINTS);
        assert_delaunay(&points);
    }

    #[test]
    fn grids_lines_duplicates_and_random_points_triangulate_to_delaunay() {
        let grid: Vec<[f64; 2]> = (0..49).map(|i| [(i % 7) as f64 + 0.5, (i / 7) as f64 + 0.5]).collect();
        assert_delaunay(&grid);
        let line: Vec<[f64; 2]> = (0..12).map(|i| [i as f64 * 0.75, 3.0]).collect();
        assert_delaunay(&line);
        // A span of a power of two: the largest grid coordinate is 2³⁰ itself.
        let span: Vec<[f64; 2]> =
            vec![[0.0, 0.0], [8.0, 0.0], [4.0, 3.0], [8.0, 8.0], [0.0, 8.0], [2.5, 6.0]];
        assert_delaunay(&span);
        let mut random = crate::stress::Xorshift::new(0x2545_f491_4f6c_dd1d);
        let mut unit = move || (random.next_u64() % 10_000) as f64 / 100.0;
        let mut random: Vec<[f64; 2]> = (0..300).map(|_| [unit(), unit()]).collect();
        random[7] = random[3];
        assert_delaunay(&random);
        let circle: Vec<[f64; 2]> = (0..64)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 64.0;
                [(20.0 * a.cos()).round() + 0.5, (20.0 * a.sin()).round() + 0.5]
            })
            .collect();
        assert_delaunay(&circle);
    }
}
