//! The feature transform of the shape bake: for every texel, the exact nearest edge-site foot
//! point, found by walking each row of texels through the Voronoi diagram of the feet.
//!
//! The edge sites are few (of the order of the perimeter in texels), so their Delaunay
//! triangulation ([`super::delaunay`]) costs little. A row of
//! texels crosses the Voronoi cells of only some of the sites; starting in the cell of the
//! row's first texel (a greedy walk on the Delaunay graph, which ends at the nearest site), the
//! row leaves the current cell where it first crosses the bisector with a Delaunay neighbour
//! further right, and enters that neighbour's cell. Each row costs one step per cell it
//! crosses plus one per texel, instead of one per column holding a site as in a separable
//! transform, and the result is exact for sub-texel points (a separable transform picks one
//! site per column by y alone, which is inexact where the edge runs steeply through a column).
//! The rows are handed to the caller as runs of texels sharing a site, so the shape bake
//! computes each texel's distance while the row is in cache
//! ([`FootVoronoi::rows_in_bands`]).

use rayon::prelude::*;

use super::delaunay::delaunay_edges;
use super::edt::NO_SITE;

/// Rows per task of the row walk.
pub(super) const ROW_BAND: usize = 8;

/// Up to [`GROUP`] Delaunay neighbours further right of a site, with the bisectors between
/// them: a fixed-size group keeps the walk's inner loop free of unpredictable branches.
#[derive(Clone, Copy)]
struct RightGroup {
    /// The bisector with neighbour k crosses row y (texel units) at x = a[k] + b[k]·y; unused
    /// lanes have a = +∞.
    a: [f64; GROUP],
    b: [f64; GROUP],
    /// The neighbours' places in x order.
    rank: [u32; GROUP],
}

/// Right neighbours per group (most sites have at most this many).
const GROUP: usize = 4;

const EMPTY_GROUP: RightGroup =
    RightGroup { a: [f64::INFINITY; GROUP], b: [0.0; GROUP], rank: [NO_SITE; GROUP] };

/// The Voronoi diagram of the edge sites' feet, as each site's Delaunay neighbours.
#[derive(Default)]
pub(super) struct FootVoronoi {
    /// The feet, texel coordinates (y down).
    points: Vec<[f64; 2]>,
    /// `start[id]..start[id + 1]` indexes site `id`'s neighbours in `neighbours`.
    start: Vec<u32>,
    neighbours: Vec<u32>,
    /// Site ids in increasing foot x, and each site's place in that order.
    by_x: Vec<u32>,
    rank: Vec<u32>,
    /// `right_start[r]..right_start[r + 1]` indexes the neighbours further right (larger x)
    /// of the site of rank `r` in `right`.
    right_start: Vec<u32>,
    /// A neighbour further right and the bisector with it as `x = a + b·y`: on a row of
    /// texels the cells' border is one multiply-add away.
    right: Vec<RightGroup>,
    /// A site in the triangulation (duplicate points are left out of it), [`NO_SITE`] when
    /// there are no sites.
    entry: u32,
    width: usize,
    height: usize,
}

impl FootVoronoi {
    /// Triangulates the feet (texel coordinates, y down) of the sites of a `width × height`
    /// grid.
    pub fn prepare(&mut self, feet: &[[f32; 2]], width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.points.clear();
        self.points.extend(feet.iter().map(|&[x, y]| [x as f64, y as f64]));
        let n = feet.len();
        let mut degree = vec![0u32; n + 1];
        let mut edges = Vec::new();
        delaunay_edges(&self.points, &mut edges);
        for &(from, _) in &edges {
            degree[from as usize + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        self.neighbours.clear();
        self.neighbours.resize(edges.len(), 0);
        let mut next = degree.clone();
        for &(from, to) in &edges {
            self.neighbours[next[from as usize] as usize] = to;
            next[from as usize] += 1;
        }
        self.start = degree;
        // The walk visits sites in increasing x: numbered that way (`by_x`), their data lie in
        // the order a row reads them. The bisector of s and t (t.x > s.x) on the row at height
        // y: |q − s|² = |q − t|² at x = (s.x + t.x)/2 + ((y − t.y)² − (y − s.y)²) / (2 (t.x −
        // s.x)), linear in y.
        self.by_x.clear();
        self.by_x.extend(0..n as u32);
        self.by_x
            .sort_unstable_by(|&i, &j| self.points[i as usize][0].total_cmp(&self.points[j as usize][0]));
        self.rank.clear();
        self.rank.resize(n, 0);
        for (rank, &id) in self.by_x.iter().enumerate() {
            self.rank[id as usize] = rank as u32;
        }
        self.right_start.clear();
        self.right.clear();
        for &id in &self.by_x {
            let id = id as usize;
            self.right_start.push(self.right.len() as u32);
            let [sx, sy] = self.points[id];
            let mut lane = GROUP;
            for &t in &self.neighbours[self.start[id] as usize..self.start[id + 1] as usize] {
                let [tx, ty] = self.points[t as usize];
                if tx > sx {
                    let inverse = 1.0 / (2.0 * (tx - sx));
                    // (y − ty)² − (y − sy)² = (sy − ty)(2y − sy − ty)
                    let b = 2.0 * (sy - ty) * inverse;
                    let a = 0.5 * (sx + tx) - (sy - ty) * (sy + ty) * inverse;
                    if lane == GROUP {
                        self.right.push(EMPTY_GROUP);
                        lane = 0;
                    }
                    let group = self.right.last_mut().expect("pushed above");
                    (group.a[lane], group.b[lane], group.rank[lane]) = (a, b, self.rank[t as usize]);
                    lane += 1;
                }
            }
        }
        self.right_start.push(self.right.len() as u32);
        // Any site with a neighbour (a duplicate foot has none), or the only site.
        self.entry = match n {
            0 => NO_SITE,
            1 => 0,
            _ => edges.first().map_or(0, |&(from, _)| from),
        };
    }

    /// The Delaunay neighbours of site `id`: the sites whose Voronoi cells touch its own.
    pub fn neighbours(&self, id: u32) -> &[u32] {
        &self.neighbours[self.start[id as usize] as usize..self.start[id as usize + 1] as usize]
    }

    #[inline(always)]
    fn distance_sq(&self, id: u32, p: [f64; 2]) -> f64 {
        let q = self.points[id as usize];
        (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1])
    }

    /// The site nearest to `p`, by a greedy walk on the Delaunay graph from `from` (which ends
    /// at the nearest site of a Delaunay triangulation).
    fn nearest_from(&self, mut from: u32, p: [f64; 2]) -> u32 {
        let mut best_sq = self.distance_sq(from, p);
        loop {
            let mut next = from;
            for &t in self.neighbours(from) {
                let d = self.distance_sq(t, p);
                if d < best_sq {
                    best_sq = d;
                    next = t;
                }
            }
            if next == from {
                return from;
            }
            from = next;
        }
    }

    /// Walks row `y` from the cell of site `first` (the nearest to the row's first texel),
    /// calling `run(x0, x1, site)` for every run of texels `x0..x1` nearest to `site`.
    #[inline(always)]
    fn walk_row(&self, y: usize, first: u32, mut run: impl FnMut(usize, usize, u32)) {
        let width = self.width;
        let centre_y = y as f64 + 0.5;
        let (mut rank, mut x) = (self.rank[first as usize], 0usize);
        loop {
            // The row leaves the cell at its first crossing with the bisector of a neighbour
            // further right (neighbours further left only get farther along the row).
            let (mut exit, mut next) = (f64::INFINITY, NO_SITE);
            let range =
                self.right_start[rank as usize] as usize..self.right_start[rank as usize + 1] as usize;
            for group in &self.right[range] {
                for k in 0..GROUP {
                    let crossing = group.a[k] + group.b[k] * centre_y;
                    let nearer = crossing < exit;
                    exit = if nearer { crossing } else { exit };
                    next = if nearer { group.rank[k] } else { next };
                }
            }
            // Texels whose centre x + ½ lies before the exit (a centre right on it is as near
            // to both sites). Casts through i64: libm `floor` is not inlined on baseline x86-64,
            // and conversions to and from u64 take several instructions there.
            let end = (((exit + 0.5) as i64).max(0) as usize).min(width);
            if end > x {
                run(x, end, self.by_x[rank as usize]);
                x = end;
            }
            if x >= width {
                return;
            }
            if next == NO_SITE {
                run(x, width, self.by_x[rank as usize]);
                return;
            }
            // Every step moves to a site further right, so the walk ends.
            rank = next;
        }
    }

    /// The nearest site of every texel, handed over row by row. `bands` yields one item per
    /// band of [`ROW_BAND`] rows (the caller's outputs for those rows, e.g. zipped
    /// `par_chunks_mut(width * ROW_BAND)`); for every row `y`, `visit(item, y, row_in_band,
    /// sites)` gets the site with each texel's nearest foot ([`NO_SITE`] when there are no
    /// sites). Bands run in parallel.
    pub fn rows_in_bands<B: Send>(
        &self,
        bands: impl IndexedParallelIterator<Item = B>,
        visit: impl Fn(&mut B, usize, usize, &[u32]) + Sync + Send,
    ) {
        let (width, height) = (self.width, self.height);
        bands.enumerate().for_each_init(Vec::new, |sites, (band, mut item)| {
            if sites.len() != width {
                sites.resize(width, NO_SITE);
            }
            let y0 = band * ROW_BAND;
            let mut first = self.entry;
            for y in y0..(y0 + ROW_BAND).min(height) {
                if first != NO_SITE {
                    first = self.nearest_from(first, [0.5, y as f64 + 0.5]);
                    self.walk_row(y, first, |x0, x1, id| sites[x0..x1].fill(id));
                }
                visit(&mut item, y, y - y0, sites);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the squared distance from texel (x, y) to the nearest point.
    fn nearest_sq(feet: &[[f32; 2]], x: usize, y: usize) -> f64 {
        let p = [x as f64 + 0.5, y as f64 + 0.5];
        feet.iter()
            .map(|f| (p[0] - f[0] as f64).powi(2) + (p[1] - f[1] as f64).powi(2))
            .fold(f64::INFINITY, f64::min)
    }

    fn check(feet: &[[f32; 2]], width: usize, height: usize, tolerance: f64) {
        let mut voronoi = FootVoronoi::default();
        voronoi.prepare(feet, width, height);
        let mut found = vec![u32::MAX - 1; width * height];
        voronoi.rows_in_bands(found.par_chunks_mut(width * ROW_BAND), |band, _, dy, sites| {
            band[dy * width..(dy + 1) * width].copy_from_slice(sites)
        });
        for y in 0..height {
            for x in 0..width {
                let id = found[y * width + x];
                if feet.is_empty() {
                    assert_eq!(id, NO_SITE);
                    continue;
                }
                let truth = nearest_sq(feet, x, y);
                let f = feet[id as usize];
                let d = (x as f64 + 0.5 - f[0] as f64).powi(2) + (y as f64 + 0.5 - f[1] as f64).powi(2);
                assert!(
                    (d.sqrt() - truth.sqrt()).abs() <= tolerance,
                    "{width}×{height} with {} points, texel ({x}, {y}): {d} against {truth}",
                    feet.len()
                );
            }
        }
    }

    fn random_source(mut seed: u64) -> impl FnMut() -> u64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        }
    }

    /// Points at pixel centres (collinear and cocircular everywhere): the nearest is exact.
    #[test]
    fn points_at_pixel_centres_give_the_exact_nearest() {
        let mut random = random_source(0x2545_f491);
        for (width, height) in [(1, 1), (1, 9), (9, 1), (17, 33), (40, 23), (64, 3)] {
            for density in [0u64, 1, 2, 30, 100] {
                let mut feet = Vec::new();
                for y in 0..height {
                    for x in 0..width {
                        if random() % 100 < density {
                            feet.push([x as f32 + 0.5, y as f32 + 0.5]);
                        }
                    }
                }
                check(&feet, width, height, 0.0);
            }
        }
    }

    /// Sub-texel points, duplicates and all-collinear sets.
    #[test]
    fn sub_texel_points_give_the_nearest() {
        let mut random = random_source(0x9e37_79b9);
        let mut unit = move || (random() % 4096) as f32 / 4096.0;
        for (width, height, count) in [(31, 29, 1), (31, 29, 2), (50, 40, 60), (64, 64, 400), (7, 90, 30)] {
            let mut feet: Vec<[f32; 2]> =
                (0..count).map(|_| [unit() * width as f32, unit() * height as f32]).collect();
            if count > 3 {
                feet[1] = feet[0];
            }
            check(&feet, width, height, 1e-9);
        }
        let line: Vec<[f32; 2]> = (0..20).map(|k| [3.25 + k as f32 * 1.5, 2.0 + k as f32 * 0.75]).collect();
        check(&line, 40, 30, 1e-9);
        let vertical: Vec<[f32; 2]> = (0..20).map(|k| [5.3, 1.0 + k as f32]).collect();
        check(&vertical, 12, 25, 1e-9);
    }
}
