//! Delaunay triangulation of the edge sites' feet, for their Voronoi diagram.
//!
//! Randomized incremental construction with Lawson flips (Guibas, Knuth & Sharir), the points
//! inserted in a biased randomized insertion order (Amenta, Choi & Rote: random rounds of
//! doubling size, each sorted along a Z-order curve) and located by a visibility walk from the
//! previous insertion, with Shewchuk's exact `orient2d` and `incircle` predicates (the `robust`
//! crate). The feet lie along curves, often collinear and cocircular on straight and round
//! edges; a sweep-hull construction (`delaunator`) needed ~100 flips per foot there (16 ms for
//! 6 083 feet), against about 6 in random order.
//!
//! The triangulation starts from a triangle far larger than the points (2²⁴ times their extent),
//! whose corners are then dropped: Delaunay edges between two real points are only lost where
//! nearly collinear points on the convex hull put the dual Voronoi edge that far away, far
//! outside any map.

use robust::{Coord, incircle, orient2d};

const NONE: u32 = u32::MAX;

/// `NEXT[k]` = (k + 1) mod 3, `NEXT[k + 1]` = (k + 2) mod 3.
const NEXT: [usize; 4] = [1, 2, 0, 1];

/// A counterclockwise triangle (by `orient2d`); `n[k]` is the triangle across the edge opposite
/// `v[k]` (from `v[k + 1]` to `v[k + 2]`).
#[derive(Clone, Copy)]
struct Triangle {
    v: [u32; 3],
    n: [u32; 3],
}

struct Builder {
    /// The points, then the three far corners of the starting triangle.
    points: Vec<Coord<f64>>,
    triangles: Vec<Triangle>,
    /// Triangles whose edge opposite the new point (`v[0]`) may be illegal.
    stack: Vec<u32>,
}

/// A directed Delaunay edge between two points, and the triangles on either side of it.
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

/// See [`DelaunayEdge`].
pub(super) const NO_TRIANGLE: u32 = NONE;

/// Every Delaunay edge between two of `points`, once in each direction, into `edges`, and every
/// triangle of three of them (counterclockwise by `orient2d`), into `triangles` (both cleared
/// first). Duplicate points are left out (they have no edges).
pub(super) fn delaunay_triangulation(
    points: &[[f64; 2]],
    edges: &mut Vec<DelaunayEdge>,
    triangles: &mut Vec<[u32; 3]>,
) {
    edges.clear();
    triangles.clear();
    let n = points.len();
    if n < 2 || n >= NONE as usize - 3 {
        return;
    }
    let (mut low, mut high) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for axis in 0..2 {
            low[axis] = low[axis].min(p[axis]);
            high[axis] = high[axis].max(p[axis]);
        }
    }
    let centre = [0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1])];
    let extent = (high[0] - low[0]).max(high[1] - low[1]).max(1.0) * (1u64 << 24) as f64;
    // Counterclockwise for orient2d: +y is "up" to it, whatever the texel convention.
    let corners = [
        [centre[0] - 2.0 * extent, centre[1] - extent],
        [centre[0] + 2.0 * extent, centre[1] - extent],
        [centre[0], centre[1] + 2.0 * extent],
    ];
    let mut builder = Builder {
        points: points.iter().chain(&corners).map(|&[x, y]| Coord { x, y }).collect(),
        triangles: Vec::with_capacity(2 * n + 1),
        stack: Vec::new(),
    };
    builder.triangles.push(Triangle { v: [n as u32, n as u32 + 1, n as u32 + 2], n: [NONE; 3] });
    // Jump and walk: each cell of a grid over the points (about 4 cells per point) remembers a
    // triangle touching the last point inserted in it, and a point's walk starts there (or at
    // the last point's triangle while its cell is empty). Along a curve the previous point of
    // the insertion order lies beyond many thin triangles; a point of the same cell is near.
    let side = ((4 * n) as f64).sqrt().ceil() as usize;
    let cell_size = [(high[0] - low[0]).max(1e-9) / side as f64, (high[1] - low[1]).max(1e-9) / side as f64];
    let cell_of = |[x, y]: [f64; 2]| {
        let column = (((x - low[0]) / cell_size[0]) as usize).min(side - 1);
        let row = (((y - low[1]) / cell_size[1]) as usize).min(side - 1);
        row * side + column
    };
    let mut cell_triangle = vec![NONE; side * side];
    let mut last = 0u32;
    for id in insertion_order(points, low, high) {
        let cell = cell_of(points[id as usize]);
        let hint = if cell_triangle[cell] == NONE { last } else { cell_triangle[cell] };
        if let Some(t) = builder.insert(id, hint) {
            (last, cell_triangle[cell]) = (t, t);
        }
    }
    let renumbered: Vec<u32> = builder
        .triangles
        .iter()
        .map(|t| {
            if t.v.iter().all(|&v| (v as usize) < n) {
                triangles.push(t.v);
                triangles.len() as u32 - 1
            } else {
                NONE
            }
        })
        .collect();
    for (index, t) in builder.triangles.iter().enumerate() {
        for k in 0..3 {
            let (from, to) = (t.v[(k + 1) % 3], t.v[(k + 2) % 3]);
            if (from as usize) < n && (to as usize) < n {
                let right = if t.n[k] == NONE { NONE } else { renumbered[t.n[k] as usize] };
                edges.push(DelaunayEdge { from, to, left: renumbered[index], right });
            }
        }
    }
}

/// A biased randomized insertion order: a deterministic shuffle cut into rounds of doubling
/// size, each sorted along a Z-order curve so the walks from one insertion to the next are
/// short.
fn insertion_order(points: &[[f64; 2]], low: [f64; 2], high: [f64; 2]) -> Vec<u32> {
    let hash = |i: u64| {
        let mut h = i.wrapping_add(0x9e37_79b9_7f4a_7c15);
        h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^ (h >> 31)
    };
    let mut keyed: Vec<(u64, u32)> = (0..points.len() as u32).map(|i| (hash(i as u64), i)).collect();
    keyed.sort_unstable();
    let scale = [65535.0 / (high[0] - low[0]).max(1e-9), 65535.0 / (high[1] - low[1]).max(1e-9)];
    let spread = |v: f64| {
        // An i32 cast: conversions to u64 take several instructions on baseline x86-64.
        let mut x = (v as i32 as u64) & 0xffff;
        x = (x | (x << 8)) & 0x00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333;
        (x | (x << 1)) & 0x5555_5555
    };
    for entry in &mut keyed {
        let p = points[entry.1 as usize];
        entry.0 = spread((p[0] - low[0]) * scale[0]) | (spread((p[1] - low[1]) * scale[1]) << 1);
    }
    let mut start = 0;
    let mut end = keyed.len().min(16);
    while start < keyed.len() {
        keyed[start..end].sort_unstable();
        start = end;
        end = (end * 2).min(keyed.len());
    }
    keyed.into_iter().map(|(_, id)| id).collect()
}

impl Builder {
    fn point(&self, id: u32) -> Coord<f64> {
        self.points[id as usize]
    }

    fn orient(&self, a: u32, b: u32, c: u32) -> f64 {
        orient2d(self.point(a), self.point(b), self.point(c))
    }

    /// The triangle containing point `p` (inside or on its border), by a visibility walk: on a
    /// Delaunay triangulation it always ends, so it needs no random edge order; the edge just
    /// crossed is not tested again.
    fn locate(&self, p: u32, mut t: u32) -> u32 {
        let mut from = NONE;
        for _ in 0..4 * self.triangles.len() + 16 {
            let triangle = self.triangles[t as usize];
            let crossed = (0..3).find(|&k| {
                triangle.n[k] != from && self.orient(triangle.v[NEXT[k]], triangle.v[NEXT[k + 1]], p) < 0.0
            });
            match crossed {
                Some(k) => (from, t) = (t, triangle.n[k]),
                None => return t,
            }
        }
        (0..self.triangles.len() as u32)
            .find(|&t| {
                let v = self.triangles[t as usize].v;
                (0..3).all(|k| self.orient(v[(k + 1) % 3], v[(k + 2) % 3], p) >= 0.0)
            })
            .unwrap_or(0)
    }

    /// In triangle `t`, points the neighbour entry that was `old` to `new`.
    fn relink(&mut self, t: u32, old: u32, new: u32) {
        if t == NONE {
            return;
        }
        for k in 0..3 {
            if self.triangles[t as usize].n[k] == old {
                self.triangles[t as usize].n[k] = new;
                return;
            }
        }
    }

    /// Triangle `t` rotated so that index 0 is vertex position `k`.
    fn rotated(&self, t: u32, k: usize) -> Triangle {
        let old = self.triangles[t as usize];
        Triangle {
            v: [old.v[k], old.v[(k + 1) % 3], old.v[(k + 2) % 3]],
            n: [old.n[k], old.n[(k + 1) % 3], old.n[(k + 2) % 3]],
        }
    }

    /// Inserts point `p`, searching from triangle `hint`; returns a triangle touching it, or
    /// `None` for a duplicate point.
    fn insert(&mut self, p: u32, hint: u32) -> Option<u32> {
        let t = self.locate(p, hint);
        let triangle = self.triangles[t as usize];
        let position = self.point(p);
        if triangle.v.iter().any(|&v| {
            let q = self.point(v);
            q.x == position.x && q.y == position.y
        }) {
            return None;
        }
        let on_edge =
            (0..3).find(|&k| self.orient(triangle.v[(k + 1) % 3], triangle.v[(k + 2) % 3], p) == 0.0);
        match on_edge {
            None => self.split_in_three(p, t),
            Some(k) => self.split_in_four(p, t, k),
        }
        while let Some(t) = self.stack.pop() {
            self.legalize(t);
        }
        Some(t)
    }

    fn split_in_three(&mut self, p: u32, t: u32) {
        let Triangle { v: [v0, v1, v2], n: [n0, n1, n2] } = self.triangles[t as usize];
        let t1 = self.triangles.len() as u32;
        let t2 = t1 + 1;
        self.triangles[t as usize] = Triangle { v: [p, v1, v2], n: [n0, t1, t2] };
        self.triangles.push(Triangle { v: [p, v2, v0], n: [n1, t2, t] });
        self.triangles.push(Triangle { v: [p, v0, v1], n: [n2, t, t1] });
        self.relink(n1, t, t1);
        self.relink(n2, t, t2);
        self.stack.extend([t, t1, t2]);
    }

    /// `p` lies on the edge of `t` opposite its vertex position `k`.
    fn split_in_four(&mut self, p: u32, t: u32, k: usize) {
        let Triangle { v: [c, a, b], n: [u, n_bc, n_ca] } = self.rotated(t, k);
        let j = (0..3).find(|&j| self.triangles[u as usize].n[j] == t).expect("neighbours are mutual");
        let Triangle { v: [d, _, _], n: [_, n_ad, n_db] } = self.rotated(u, j);
        let t2 = self.triangles.len() as u32;
        let t4 = t2 + 1;
        self.triangles[t as usize] = Triangle { v: [p, c, a], n: [n_ca, u, t2] };
        self.triangles.push(Triangle { v: [p, b, c], n: [n_bc, t, t4] });
        self.triangles[u as usize] = Triangle { v: [p, a, d], n: [n_ad, t4, t] };
        self.triangles.push(Triangle { v: [p, d, b], n: [n_db, t2, u] });
        self.relink(n_bc, t, t2);
        self.relink(n_db, u, t4);
        self.stack.extend([t, t2, u, t4]);
    }

    /// Flips the edge of `t` opposite its new point `v[0]` if the triangle across it has its
    /// far vertex inside `t`'s circumcircle.
    fn legalize(&mut self, t: u32) {
        let Triangle { v: [p, a, b], n: [u, n_bp, n_pa] } = self.triangles[t as usize];
        if u == NONE {
            return;
        }
        let j = (0..3).find(|&j| self.triangles[u as usize].n[j] == t).expect("neighbours are mutual");
        let Triangle { v: [q, _, _], n: [_, n_aq, n_qb] } = self.rotated(u, j);
        if incircle(self.point(p), self.point(a), self.point(b), self.point(q)) <= 0.0 {
            return;
        }
        self.triangles[t as usize] = Triangle { v: [p, a, q], n: [n_aq, u, n_pa] };
        self.triangles[u as usize] = Triangle { v: [p, q, b], n: [n_qb, n_bp, t] };
        self.relink(n_aq, u, t);
        self.relink(n_bp, t, u);
        self.stack.extend([t, u]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coord(points: &[[f64; 2]], i: u32) -> Coord<f64> {
        Coord { x: points[i as usize][0], y: points[i as usize][1] }
    }

    /// Every triangle of real points has no point strictly inside its circumcircle, and the
    /// edges come in pairs.
    fn assert_delaunay(points: &[[f64; 2]]) {
        let (mut edges, mut triangles) = (Vec::new(), Vec::new());
        delaunay_triangulation(points, &mut edges, &mut triangles);
        for &[a, b, c] in &triangles {
            let edge = |u: u32, w: u32| edges.iter().any(|e| (e.from, e.to) == (u, w));
            assert!(edge(a, b) && edge(b, c) && edge(c, a), "triangle {a} {b} {c} has its edges");
            assert!(orient2d(coord(points, a), coord(points, b), coord(points, c)) > 0.0, "counterclockwise");
        }
        // Each edge's side triangles hold it, on the side named; the reverse edge has them
        // swapped.
        for e in &edges {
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
            let reverse = edges.iter().find(|r| (r.from, r.to) == (e.to, e.from)).unwrap();
            assert_eq!((reverse.left, reverse.right), (e.right, e.left));
        }
        let edges: Vec<(u32, u32)> = edges.iter().map(|e| (e.from, e.to)).collect();
        let set: std::collections::HashSet<(u32, u32)> = edges.iter().copied().collect();
        assert_eq!(set.len(), edges.len(), "each directed edge once");
        for &(a, b) in &edges {
            assert!(set.contains(&(b, a)), "edge {a}–{b} in both directions");
        }
        let c = |i: u32| coord(points, i);
        for &(a, b) in &edges {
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

    #[test]
    fn grids_lines_duplicates_and_random_points_triangulate_to_delaunay() {
        let grid: Vec<[f64; 2]> = (0..49).map(|i| [(i % 7) as f64 + 0.5, (i / 7) as f64 + 0.5]).collect();
        assert_delaunay(&grid);
        let line: Vec<[f64; 2]> = (0..12).map(|i| [i as f64 * 0.75, 3.0]).collect();
        assert_delaunay(&line);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut unit = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 10_000) as f64 / 100.0
        };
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
