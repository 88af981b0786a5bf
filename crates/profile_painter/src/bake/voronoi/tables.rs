//! The row walk's tables: per site in x order, its groups of Delaunay neighbours further right
//! with the bisectors between them and where their Voronoi edges end; and each site's
//! neighbour lists.

use rayon::prelude::*;

use super::super::delaunay::{DelaunayEdge, NO_TRIANGLE};
use super::super::edt::NO_SITE;
use super::rows::Boundary;

/// Up to [`GROUP`] Delaunay neighbours further right of a site, with the bisectors between
/// them: one cache line, and a fixed-size group keeps the walk's inner loop free of
/// unpredictable branches.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
pub(super) struct RightGroup {
    /// The bisector with neighbour k crosses row y (texel units) at `x = a[k] + b[k]·y`; unused
    /// lanes have a = +∞. Single precision: a crossing off by 10⁻³ texel only moves texels that
    /// are as near to both sites to within that.
    pub a: [f32; GROUP],
    pub b: [f32; GROUP],
    /// Where the Voronoi edge with neighbour k ends going down (texel y, +∞: never): until the
    /// rows reach it, the row below crosses from this cell into that neighbour's too.
    pub end: [f32; GROUP],
    /// The neighbours' places in x order.
    pub rank: [u32; GROUP],
}

impl RightGroup {
    /// Lane `k`'s boundary where the row at height `centre_y` crosses it.
    #[inline(always)]
    pub(super) fn boundary(&self, k: usize, centre_y: f32) -> Boundary {
        let (a, b) = (self.a[k], self.b[k]);
        Boundary { cross: a + b * centre_y, a, b, end: self.end[k], rank: self.rank[k] }
    }
}

/// Right neighbours per group (most sites have at most this many).
pub(super) const GROUP: usize = 4;

pub(super) const EMPTY_GROUP: RightGroup = RightGroup {
    a: [f32::INFINITY; GROUP],
    b: [0.0; GROUP],
    end: [f32::INFINITY; GROUP],
    rank: [NO_SITE; GROUP],
};

/// A site's groups as one word: the first group's index × 8 + the number of groups (7: look
/// the number up in `group_count`).
pub(super) fn group_code(first: usize, count: usize) -> u32 {
    ((first as u32) << 3) | count.min(7) as u32
}

/// The Voronoi vertices of a triangulation: every triangle's circumcentre and radius (texel
/// units; NaN for a degenerate triangle, which a Delaunay triangle of distinct points is not).
pub(super) fn voronoi_vertices(points: &[[f64; 2]], triangles: &[[u32; 3]], vertices: &mut Vec<[f64; 3]>) {
    triangles
        .par_iter()
        .with_min_len(1024)
        .map(|&[p, q, r]| {
            let (p, q, r) = (points[p as usize], points[q as usize], points[r as usize]);
            // A square root, not `hypot` (a libm call, several times slower): texel-scale
            // values neither overflow nor underflow.
            circumcentre(p, q, r).map_or([f64::NAN; 3], |[x, y]| {
                let (dx, dy) = (x - p[0], y - p[1]);
                [x, y, (dx * dx + dy * dy).sqrt()]
            })
        })
        .collect_into_vec(vertices);
}

/// The walk's tables, per site in x order: its groups of right neighbours with their bisectors
/// and edge ends (from the triangulation's edges and its Voronoi vertices).
pub(super) fn walk_tables(
    points: &[[f64; 2]],
    rank: &[u32],
    edges: &[DelaunayEdge],
    vertices: &[[f64; 3]],
    [code_of_rank, group_count]: [&mut Vec<u32>; 2],
    right: &mut Vec<RightGroup>,
) {
    // Each site's edges to neighbours further right, in groups: every edge directed from its
    // left end (none where both ends have the same x).
    let rightwards = |&edge: &DelaunayEdge| {
        let (from_x, to_x) = (points[edge.from as usize][0], points[edge.to as usize][0]);
        if to_x > from_x { Some(edge) } else { (from_x > to_x).then(|| edge.reversed()) }
    };
    let mut right_count = vec![0u32; points.len()];
    for edge in edges.iter().filter_map(rightwards) {
        right_count[rank[edge.from as usize] as usize] += 1;
    }
    group_count.clear();
    code_of_rank.clear();
    let mut groups = 0;
    for &count in &right_count {
        let count = (count as usize).div_ceil(GROUP);
        code_of_rank.push(group_code(groups, count));
        group_count.push(count as u32);
        groups += count;
    }
    right.clear();
    right.resize(groups, EMPTY_GROUP);
    let centre_y = |t: u32| if t == NO_TRIANGLE { f64::NAN } else { vertices[t as usize][1] };
    right_count.fill(0);
    for edge in edges.iter().filter_map(rightwards) {
        let (s, t) = (edge.from as usize, edge.to as usize);
        let place = rank[s] as usize;
        let k = right_count[place] as usize;
        right_count[place] += 1;
        let group = &mut right[(code_of_rank[place] >> 3) as usize + k / GROUP];
        let lane = k % GROUP;
        // The bisector of s and t (t.x > s.x) on the row at height y: |q − s|² = |q − t|²
        // at x = (s.x + t.x)/2 + ((y − t.y)² − (y − s.y)²) / (2 (t.x − s.x)), linear in y;
        // (y − ty)² − (y − sy)² = (sy − ty)(2y − sy − ty).
        let ([sx, sy], [tx, ty]) = (points[s], points[t]);
        let inverse = 1.0 / (2.0 * (tx - sx));
        group.b[lane] = (2.0 * (sy - ty) * inverse) as f32;
        group.a[lane] = (0.5 * (sx + tx) - (sy - ty) * (sy + ty) * inverse) as f32;
        group.rank[lane] = rank[t];
        // The dual Voronoi edge joins the circumcentres of the triangles on either side.
        // With only the left one (a convex-hull edge) it is a ray from that circumcentre
        // away from the triangle: upwards (to smaller y), t lying right of s. With only the
        // right one, or none (all feet collinear), it goes on downwards.
        let (left, right) = (centre_y(edge.left), centre_y(edge.right));
        group.end[lane] = match (left.is_nan(), right.is_nan()) {
            (false, false) => left.max(right) as f32,
            (false, true) => left as f32,
            _ => f32::INFINITY,
        };
    }
}

/// Each site's neighbours in a graph, as one list.
#[derive(Default)]
pub(super) struct NeighbourLists {
    /// `start[id]..start[id + 1]` index site `id`'s neighbours in `ids`.
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl NeighbourLists {
    /// The lists of `n` sites from the edges of a graph (each once, in either direction; both
    /// ends list each other, in the order of the edges).
    pub(super) fn rebuild(&mut self, n: usize, edges: &[DelaunayEdge]) {
        let Self { start, ids } = self;
        start.clear();
        start.resize(n + 1, 0);
        for edge in edges {
            start[edge.from as usize + 1] += 1;
            start[edge.to as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        ids.clear();
        ids.resize(2 * edges.len(), 0);
        let mut next = start[..n].to_vec();
        for edge in edges {
            for (from, to) in [(edge.from, edge.to), (edge.to, edge.from)] {
                ids[next[from as usize] as usize] = to;
                next[from as usize] += 1;
            }
        }
    }

    /// The neighbours of site `id`.
    pub(super) fn of(&self, id: u32) -> &[u32] {
        &self.ids[self.start[id as usize] as usize..self.start[id as usize + 1] as usize]
    }
}

/// The circumcentre of a triangle (`None` for a degenerate one).
fn circumcentre(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> Option<[f64; 2]> {
    let (bx, by) = (q[0] - p[0], q[1] - p[1]);
    let (cx, cy) = (r[0] - p[0], r[1] - p[1]);
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let d = 2.0 * (bx * cy - by * cx);
    let centre = [p[0] + (cy * b2 - by * c2) / d, p[1] + (bx * c2 - cx * b2) / d];
    centre.iter().all(|v| v.is_finite()).then_some(centre)
}
