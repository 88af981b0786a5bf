//! Delaunay triangulation of the edge sites' feet, for their Voronoi diagram.
//!
//! Randomized incremental construction with Lawson flips (Guibas, Knuth & Sharir), the points
//! inserted in a biased randomized insertion order (Amenta, Choi & Rote: random rounds of
//! doubling size, each sorted along a Z-order curve) and located by a visibility walk from the
//! previous insertion. The feet lie along curves, often collinear and cocircular on straight
//! and round edges; a sweep-hull construction (`delaunator`) needed ~100 flips per foot there
//! (16 ms for 6 083 feet), against about 6 in random order.
//!
//! The predicates are exact in integers: the points are rounded onto a fixed-point grid
//! ([`FixedPoints`], steps far below an f32 ulp of the coordinates) where `orient2d` fits 64
//! bits and `incircle` 128. Shewchuk's adaptive floating-point predicates (the `robust` crate,
//! which the tests check these against) took their slow exact path on every collinear run of
//! feet, zeroing kilobytes of scratch each time: 5.7 M instructions of a 1024² bake's 110 M.
//!
//! The triangulation starts from a triangle far larger than the points (2²⁴ times their extent;
//! its predicates take 128 and 256 bits), whose corners are then dropped: Delaunay edges between
//! two real points are only lost where nearly collinear points on the convex hull put the dual
//! Voronoi edge that far away, far outside any map.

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
    /// How many real points there are: `points` holds them, then the three far corners of the
    /// starting triangle.
    real: u32,
    /// The points on the fixed-point grid (see [`FixedPoints`]), then the far corners.
    points: Vec<[i64; 2]>,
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
    let (low, high) = bounds(points);
    let grid = FixedPoints::new(low, high);
    let span = grid.fixed(high).into_iter().max().unwrap_or(0).max(1);
    let (centre, extent) = (span / 2, span << 24);
    // Counterclockwise: +y is "up" to the predicates, whatever the texel convention.
    let corners = [
        [centre - 2 * extent, centre - extent],
        [centre + 2 * extent, centre - extent],
        [centre, centre + 2 * extent],
    ];
    let mut builder = Builder {
        real: n as u32,
        points: points.iter().map(|&p| grid.fixed(p)).chain(corners).collect(),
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
    for id in insertion_order(points, &builder.points[..n], low, high) {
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

/// The lowest and highest coordinate of the points along each axis (±∞ reversed for none).
fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let (mut low, mut high) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for axis in 0..2 {
            low[axis] = low[axis].min(p[axis]);
            high[axis] = high[axis].max(p[axis]);
        }
    }
    (low, high)
}

/// A biased randomized insertion order: a deterministic shuffle cut into rounds of doubling
/// size, each in Z-order so the walks from one insertion to the next are short. In linear time:
/// a Fisher–Yates shuffle gives each point its round, a radix sort puts all points in Z-order,
/// and a stable counting pass groups them by round (comparison sorts of the shuffle and of the
/// rounds took ≈ 2.5 M instructions of a 1024² bake, on the thread everything else waits for).
/// Points on the same grid point as one of lower index (`fixed`: the grid points) and with the
/// same Z key are left out: the Z-order puts them side by side (a fifth of the feet at 1024²,
/// exact duplicates from both pixels across an axis-aligned hard edge), and each would otherwise
/// cost a walk. Two points that round to one grid point across a Z cell's border are still both
/// listed; [`Builder::insert`] skips the second.
fn insertion_order(points: &[[f64; 2]], fixed: &[[i64; 2]], low: [f64; 2], high: [f64; 2]) -> Vec<u32> {
    let n = points.len();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut random = move || {
        // SplitMix64.
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut h = state;
        h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^ (h >> 31)
    };
    let mut shuffled: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        // A uniform place in 0..=i by multiply-shift (no division).
        let j = (((random() >> 32) * (i as u64 + 1)) >> 32) as usize;
        shuffled.swap(i, j);
    }
    // Rounds of 16, 16, 32, 64, … points of the shuffle.
    let mut round = vec![0u8; n];
    let (mut start, mut end, mut rounds) = (0, n.min(16), 0u8);
    while start < n {
        for &id in &shuffled[start..end] {
            round[id as usize] = rounds;
        }
        rounds += 1;
        (start, end) = (end, (end * 2).min(n));
    }
    let scale = [65535.0 / (high[0] - low[0]).max(1e-9), 65535.0 / (high[1] - low[1]).max(1e-9)];
    let spread = |v: f64| {
        // An i32 cast: conversions to u64 take several instructions on baseline x86-64.
        let mut x = (v as i32 as u32) & 0xffff;
        x = (x | (x << 8)) & 0x00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333;
        (x | (x << 1)) & 0x5555_5555
    };
    let mut keyed: Vec<(u32, u32)> = points
        .iter()
        .enumerate()
        .map(|(id, p)| {
            (spread((p[0] - low[0]) * scale[0]) | (spread((p[1] - low[1]) * scale[1]) << 1), id as u32)
        })
        .collect();
    // Least significant digit first, 8 bits a pass: stable, so the Z-order is complete.
    let mut other = vec![(0u32, 0u32); n];
    for shift in [0, 8, 16, 24] {
        let mut start = [0usize; 257];
        for &(key, _) in &keyed {
            start[((key >> shift) & 0xff) as usize + 1] += 1;
        }
        for digit in 0..256 {
            start[digit + 1] += start[digit];
        }
        for &entry in &keyed {
            let digit = ((entry.0 >> shift) & 0xff) as usize;
            other[start[digit]] = entry;
            start[digit] += 1;
        }
        std::mem::swap(&mut keyed, &mut other);
    }
    // Duplicates share a Z key: each run of equal keys (a point or two) is compared within.
    const DUPLICATE: u8 = u8::MAX;
    let mut run = 0;
    for i in 1..n {
        if keyed[i].0 != keyed[run].0 {
            run = i;
            continue;
        }
        let id = keyed[i].1;
        for &(_, earlier) in &keyed[run..i] {
            if fixed[earlier as usize] == fixed[id as usize] && round[earlier as usize] != DUPLICATE {
                round[id.max(earlier) as usize] = DUPLICATE;
                break;
            }
        }
    }
    // Grouped by round, each round keeping the Z-order.
    let mut start = vec![0usize; rounds as usize + 1];
    for &id in &shuffled {
        if round[id as usize] != DUPLICATE {
            start[round[id as usize] as usize + 1] += 1;
        }
    }
    for r in 0..rounds as usize {
        start[r + 1] += start[r];
    }
    let mut order = vec![0u32; start[rounds as usize]];
    for &(_, id) in &keyed {
        let r = round[id as usize];
        if r != DUPLICATE {
            order[start[r as usize]] = id;
            start[r as usize] += 1;
        }
    }
    order
}

/// The fixed-point grid the points are triangulated on: coordinates from the points' lowest
/// corner in steps of 2⁻ᵏ (k the largest that keeps every coordinate within 2³⁰), so that the
/// predicates are exact in 64- and 128-bit integers. At the largest coordinate the step is
/// 2⁻⁷ of an f32 ulp; the triangulation is the Delaunay one of the points so rounded, and points
/// that round to the same grid point are duplicates.
struct FixedPoints {
    low: [f64; 2],
    steps_per_unit: f64,
}

/// Largest fixed-point coordinate (see [`FixedPoints`]).
const FIXED_MAX: f64 = (1u64 << 30) as f64;

impl FixedPoints {
    fn new(low: [f64; 2], high: [f64; 2]) -> Self {
        let span = (high[0] - low[0]).max(high[1] - low[1]);
        // The largest power of two with span × 2ᵏ ≤ 2³⁰ (2⁻³⁰ steps for a single point).
        let mut steps_per_unit = FIXED_MAX;
        while span * steps_per_unit > FIXED_MAX {
            steps_per_unit *= 0.5;
        }
        Self { low, steps_per_unit }
    }

    fn fixed(&self, [x, y]: [f64; 2]) -> [i64; 2] {
        [
            ((x - self.low[0]) * self.steps_per_unit).round() as i64,
            ((y - self.low[1]) * self.steps_per_unit).round() as i64,
        ]
    }
}

/// Twice the signed area of triangle a, b, c (positive counterclockwise, as `orient2d`), exact
/// for coordinates within [0, 2³⁰].
#[inline(always)]
fn fixed_orient(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Positive where d lies inside the circle through a, b, c (counterclockwise), zero on it, as
/// `incircle`; exact for coordinates within [0, 2³⁰]: differences within 2³⁰, lifts and
/// cross products within 2⁶¹, their products within 2¹²², the sum within 2¹²⁴.
#[inline(always)]
fn fixed_incircle(a: [i64; 2], b: [i64; 2], c: [i64; 2], d: [i64; 2]) -> i128 {
    let [adx, ady] = [a[0] - d[0], a[1] - d[1]];
    let [bdx, bdy] = [b[0] - d[0], b[1] - d[1]];
    let [cdx, cdy] = [c[0] - d[0], c[1] - d[1]];
    let lift = |x: i64, y: i64| i128::from(x * x + y * y);
    lift(adx, ady) * i128::from(bdx * cdy - cdx * bdy)
        + lift(bdx, bdy) * i128::from(cdx * ady - adx * cdy)
        + lift(cdx, cdy) * i128::from(adx * bdy - bdx * ady)
}

/// The sign of [`fixed_orient`] (−1, 0 or 1) where some of the points may be far corners
/// (coordinates within 2⁵⁶): differences within 2⁵⁷, products within 2¹¹⁴, in 128 bits.
fn far_orient(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i64 {
    let d = |p: [i64; 2], q: [i64; 2], axis: usize| i128::from(p[axis] - q[axis]);
    (d(b, a, 0) * d(c, a, 1) - d(b, a, 1) * d(c, a, 0)).signum() as i64
}

/// Whether [`fixed_incircle`] is positive where some of the points may be far corners
/// (coordinates within 2⁵⁶): lifts and cross products within 2¹¹⁵, their products within
/// 2²³⁰, summed in 256 bits.
fn far_incircle_is_positive(a: [i64; 2], b: [i64; 2], c: [i64; 2], d: [i64; 2]) -> bool {
    let [adx, ady] = [a[0] - d[0], a[1] - d[1]].map(i128::from);
    let [bdx, bdy] = [b[0] - d[0], b[1] - d[1]].map(i128::from);
    let [cdx, cdy] = [c[0] - d[0], c[1] - d[1]].map(i128::from);
    let lift = |x: i128, y: i128| x * x + y * y;
    let sum = Wide::product(lift(adx, ady), bdx * cdy - cdx * bdy)
        .plus(Wide::product(lift(bdx, bdy), cdx * ady - adx * cdy))
        .plus(Wide::product(lift(cdx, cdy), adx * bdy - bdx * ady));
    sum.high > 0 || (sum.high == 0 && sum.low > 0)
}

/// A signed 256-bit integer, `high × 2¹²⁸ + low` (two's complement), for
/// [`far_incircle_is_positive`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Wide {
    high: i128,
    low: u128,
}

impl Wide {
    /// The exact product of `a` and `b`.
    fn product(a: i128, b: i128) -> Self {
        let (x, y) = (a.unsigned_abs(), b.unsigned_abs());
        let halves = |v: u128| (v >> 64, v & u128::from(u64::MAX));
        let ((x1, x0), (y1, y0)) = (halves(x), halves(y));
        let (middle, middle_carry) = (x0 * y1).overflowing_add(x1 * y0);
        let (low, low_carry) = (x0 * y0).overflowing_add(middle << 64);
        let high = (x1 * y1)
            .wrapping_add(middle >> 64)
            .wrapping_add(u128::from(middle_carry) << 64)
            .wrapping_add(u128::from(low_carry));
        let magnitude = Self { high: high as i128, low };
        if (a < 0) != (b < 0) { magnitude.negated() } else { magnitude }
    }

    fn negated(self) -> Self {
        let low = (!self.low).wrapping_add(1);
        Self { high: (!self.high).wrapping_add(i128::from(low == 0)), low }
    }

    fn plus(self, other: Self) -> Self {
        let (low, carry) = self.low.overflowing_add(other.low);
        Self { high: self.high.wrapping_add(other.high).wrapping_add(i128::from(carry)), low }
    }
}

impl Builder {
    fn point(&self, id: u32) -> [i64; 2] {
        self.points[id as usize]
    }

    /// The sign of twice the signed area of a, b, c (positive counterclockwise), exactly.
    #[inline(always)]
    fn orient(&self, a: u32, b: u32, c: u32) -> i64 {
        let (pa, pb, pc) = (self.point(a), self.point(b), self.point(c));
        if a < self.real && b < self.real && c < self.real {
            fixed_orient(pa, pb, pc)
        } else {
            far_orient(pa, pb, pc)
        }
    }

    /// Whether `d` lies strictly inside the circle through `a`, `b`, `c` (counterclockwise),
    /// exactly.
    #[inline(always)]
    fn in_circle(&self, a: u32, b: u32, c: u32, d: u32) -> bool {
        let (pa, pb, pc, pd) = (self.point(a), self.point(b), self.point(c), self.point(d));
        if a < self.real && b < self.real && c < self.real && d < self.real {
            fixed_incircle(pa, pb, pc, pd) > 0
        } else {
            far_incircle_is_positive(pa, pb, pc, pd)
        }
    }

    /// The triangle containing point `p` (inside or on its border), by a visibility walk: on a
    /// Delaunay triangulation it always ends, so it needs no random edge order; the edge just
    /// crossed is not tested again.
    fn locate(&self, p: u32, mut t: u32) -> u32 {
        let mut from = NONE;
        for _ in 0..4 * self.triangles.len() + 16 {
            let triangle = self.triangles[t as usize];
            let crossed = (0..3).find(|&k| {
                triangle.n[k] != from && self.orient(triangle.v[NEXT[k]], triangle.v[NEXT[k + 1]], p) < 0
            });
            match crossed {
                Some(k) => (from, t) = (t, triangle.n[k]),
                None => return t,
            }
        }
        (0..self.triangles.len() as u32)
            .find(|&t| {
                let v = self.triangles[t as usize].v;
                (0..3).all(|k| self.orient(v[(k + 1) % 3], v[(k + 2) % 3], p) >= 0)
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
        if triangle.v.iter().any(|&v| self.point(v) == position) {
            return None;
        }
        let on_edge = (0..3).find(|&k| self.orient(triangle.v[(k + 1) % 3], triangle.v[(k + 2) % 3], p) == 0);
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
        if !self.in_circle(p, a, b, q) {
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

    /// Every triangle of real points (on the fixed-point grid) has no point strictly inside its
    /// circumcircle, and the edges come in pairs.
    fn assert_delaunay(points: &[[f64; 2]]) {
        let (mut edges, mut triangles) = (Vec::new(), Vec::new());
        delaunay_triangulation(points, &mut edges, &mut triangles);
        let points = &on_fixed_grid(points)[..];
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
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// The integer predicates agree in sign with Shewchuk's exact ones: on the grid
        /// (coordinates within [0, 2³⁰], on a coarse lattice so that degenerate cases are
        /// common), and with far corners (within 2⁵⁶, multiples of 8 so that floats hold them
        /// exactly).
        #[test]
        fn integer_predicates_agree_with_shewchuks(
            grid in proptest::collection::vec((0i64..6, 0i64..6), 4),
            scale in 0u32..28,
            far in proptest::collection::vec((-(1i64 << 53)..(1i64 << 53), -(1i64 << 53)..(1i64 << 53)), 4),
            far_count in 0usize..4,
        ) {
            let mut points: Vec<[i64; 2]> = grid.iter().map(|&(x, y)| [x << scale, y << scale]).collect();
            for (point, &(x, y)) in points.iter_mut().zip(&far).take(far_count) {
                *point = [x * 8, y * 8];
            }
            let c = |p: [i64; 2]| Coord { x: p[0] as f64, y: p[1] as f64 };
            let [a, b, q, d] = [points[0], points[1], points[2], points[3]];
            let orient = orient2d(c(a), c(b), c(q));
            let orient_sign = if orient > 0.0 { 1 } else if orient < 0.0 { -1 } else { 0 };
            proptest::prop_assert_eq!(far_orient(a, b, q), orient_sign);
            let inside = incircle(c(a), c(b), c(q), c(d)) > 0.0;
            proptest::prop_assert_eq!(far_incircle_is_positive(a, b, q, d), inside);
            if far_count == 0 {
                proptest::prop_assert_eq!(fixed_orient(a, b, q).signum(), far_orient(a, b, q));
                proptest::prop_assert_eq!(fixed_incircle(a, b, q, d) > 0, inside);
            }
        }
    }

    /// The 256-bit product against 128-bit products where those fit, and one that does not.
    #[test]
    fn wide_products_are_exact() {
        for (a, b) in [(3i128, -7i128), (-(1 << 60), 1 << 60), (0, -5), (-(1 << 100), -(1 << 20))] {
            let product = a * b;
            let expected = Wide { high: if product < 0 { -1 } else { 0 }, low: product as u128 };
            assert_eq!(Wide::product(a, b), expected, "{a} × {b}");
        }
        // (2¹¹⁵ + 1)² = 2²³⁰ + 2¹¹⁶ + 1.
        let big = (1i128 << 115) + 1;
        assert_eq!(Wide::product(big, big), Wide { high: 1 << 102, low: (1u128 << 116) + 1 });
        assert_eq!(Wide::product(-big, big), Wide { high: 1 << 102, low: (1u128 << 116) + 1 }.negated());
        let sum = Wide::product(-big, big).plus(Wide::product(big, big));
        assert_eq!(sum, Wide { high: 0, low: 0 });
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
