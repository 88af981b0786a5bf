//! The feature transform of the shape bake: for every texel, the exact nearest edge-site foot
//! point, found by walking each row of texels through the Voronoi diagram of the feet.
//!
//! The edge sites are few (of the order of the perimeter in texels), so their Delaunay
//! triangulation ([`super::delaunay`]) costs little. A row of
//! texels crosses the Voronoi cells of only some of the sites; starting in the cell of the
//! row's first texel (a greedy walk on the Delaunay graph, which ends at the nearest site), the
//! row leaves the current cell where it first crosses the bisector with a Delaunay neighbour
//! further right, and enters that neighbour's cell. Each row costs one step per cell it
//! crosses plus one per texel, and the result is exact for sub-texel points (a separable
//! transform picks one site per column by y alone, which is inexact where the edge runs
//! steeply through a column). Each row is handed to the caller as per-texel sites and feet, so
//! the shape bake computes its texels while the row is in cache
//! ([`FootVoronoi::rows_in_bands`]).

use rayon::prelude::*;

use super::delaunay::delaunay_edges;
use super::edt::NO_SITE;

/// Rows per task of the row walk.
pub(super) const ROW_BAND: usize = 8;

/// Up to [`GROUP`] Delaunay neighbours further right of a site, with the bisectors between
/// them: one cache line, and a fixed-size group keeps the walk's inner loop free of
/// unpredictable branches.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct RightGroup {
    /// The bisector with neighbour k crosses row y (texel units) at x = a[k] + b[k]·y; unused
    /// lanes have a = +∞. Single precision: a crossing off by 10⁻³ texel only moves texels that
    /// are as near to both sites to within that.
    a: [f32; GROUP],
    b: [f32; GROUP],
    /// Where the neighbours' own groups are ([`group_code`]), so the walk's next step needs no
    /// other lookup.
    next: [u32; GROUP],
    /// The neighbours' places in x order.
    rank: [u32; GROUP],
}

/// Right neighbours per group (most sites have at most this many).
const GROUP: usize = 4;

const EMPTY_GROUP: RightGroup =
    RightGroup { a: [f32::INFINITY; GROUP], b: [0.0; GROUP], next: [NO_SITE; GROUP], rank: [NO_SITE; GROUP] };

/// A site's groups as one word: the first group's index × 8 + the number of groups (7: look
/// the number up in `group_count`).
fn group_code(first: usize, count: usize) -> u32 {
    ((first as u32) << 3) | count.min(7) as u32
}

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
    /// The feet in x order (f32, as the texel pass uses them).
    foot_by_rank: Vec<[f32; 2]>,
    /// The groups of right neighbours (larger x) of the site of rank `r`, as [`group_code`],
    /// and how many groups it has.
    code_of_rank: Vec<u32>,
    group_count: Vec<u32>,
    /// The neighbours further right and the bisectors with them as `x = a + b·y`: on a row of
    /// texels a cell's border is one multiply-add away.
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
        self.foot_by_rank.clear();
        self.foot_by_rank.extend(self.by_x.iter().map(|&id| feet[id as usize]));
        let (points, neighbours, start) = (&self.points, &self.neighbours, &self.start);
        let bisector = |s: usize, t: usize| {
            let ([sx, sy], [tx, ty]) = (points[s], points[t]);
            let inverse = 1.0 / (2.0 * (tx - sx));
            // (y − ty)² − (y − sy)² = (sy − ty)(2y − sy − ty)
            let b = 2.0 * (sy - ty) * inverse;
            let a = 0.5 * (sx + tx) - (sy - ty) * (sy + ty) * inverse;
            (a as f32, b as f32)
        };
        let right_of = |id: usize| {
            let sx = points[id][0];
            neighbours[start[id] as usize..start[id + 1] as usize]
                .iter()
                .filter(move |&&t| points[t as usize][0] > sx)
        };
        self.group_count.clear();
        self.code_of_rank.clear();
        let mut groups = 0;
        for &id in &self.by_x {
            let count = right_of(id as usize).count().div_ceil(GROUP);
            self.code_of_rank.push(group_code(groups, count));
            self.group_count.push(count as u32);
            groups += count;
        }
        self.right.clear();
        self.right.resize(groups, EMPTY_GROUP);
        for (rank, &id) in self.by_x.iter().enumerate() {
            let first = (self.code_of_rank[rank] >> 3) as usize;
            for (k, &t) in right_of(id as usize).enumerate() {
                let (a, b) = bisector(id as usize, t as usize);
                let t_rank = self.rank[t as usize];
                let group = &mut self.right[first + k / GROUP];
                let lane = k % GROUP;
                (group.a[lane], group.b[lane]) = (a, b);
                (group.next[lane], group.rank[lane]) = (self.code_of_rank[t_rank as usize], t_rank);
            }
        }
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
    /// calling `run(x0, x1, rank)` for every run of texels `x0..x1` nearest to the site of
    /// x-order rank `rank`.
    #[inline(always)]
    fn walk_row(&self, y: usize, first: u32, mut run: impl FnMut(usize, usize, u32)) {
        let width = self.width;
        let centre_y = y as f32 + 0.5;
        let mut rank = self.rank[first as usize];
        let (mut code, mut x) = (self.code_of_rank[rank as usize], 0usize);
        loop {
            // The row leaves the cell at its first crossing with the bisector of a neighbour
            // further right (neighbours further left only get farther along the row).
            let first_group = (code >> 3) as usize;
            let count = match code & 7 {
                7 => self.group_count[rank as usize] as usize,
                count => count as usize,
            };
            let (mut exit, mut next_code, mut next_rank) = (f32::INFINITY, NO_SITE, NO_SITE);
            for group in &self.right[first_group..first_group + count] {
                for k in 0..GROUP {
                    let crossing = group.a[k] + group.b[k] * centre_y;
                    let nearer = crossing < exit;
                    exit = if nearer { crossing } else { exit };
                    next_code = if nearer { group.next[k] } else { next_code };
                    next_rank = if nearer { group.rank[k] } else { next_rank };
                }
            }
            // Texels whose centre x + ½ lies before the exit (a centre right on it is as near
            // to both sites). An i32 cast: libm `floor` is not inlined on baseline x86-64.
            let end =
                if next_rank == NO_SITE { width } else { (((exit + 0.5) as i32).max(0) as usize).min(width) };
            if end > x {
                run(x, end, rank);
                x = end;
            }
            if x >= width {
                return;
            }
            // Every step moves to a site further right, so the walk ends.
            (rank, code) = (next_rank, next_code);
        }
    }

    /// The nearest site of every texel, handed over row by row. `bands` yields one item per
    /// band of [`ROW_BAND`] rows (the caller's outputs for those rows, e.g. zipped
    /// `par_chunks_mut(width * ROW_BAND)`); for every row `y`, `visit(item, y, row_in_band,
    /// nearest)` gets the site with each texel's nearest foot and that foot
    /// ([`NearestRow::site`] is [`NO_SITE`] everywhere when there are no sites). Bands run in
    /// parallel.
    pub fn rows_in_bands<B: Send>(
        &self,
        bands: impl IndexedParallelIterator<Item = B>,
        visit: impl Fn(&mut B, usize, usize, &NearestRow) + Sync + Send,
    ) {
        let (width, height) = (self.width, self.height);
        // Each band's first texel's nearest site, found going down the first column (a greedy
        // walk from a far site would cross much of the diagram for every band).
        let mut band_starts = Vec::with_capacity(height.div_ceil(ROW_BAND));
        let mut start = self.entry;
        for y0 in (0..height).step_by(ROW_BAND) {
            if start != NO_SITE {
                start = self.nearest_from(start, [0.5, y0 as f64 + 0.5]);
            }
            band_starts.push(start);
        }
        bands.enumerate().for_each_init(NearestRow::default, |nearest, (band, mut item)| {
            // Room for runs written [`FILL`] texels at a time past the row's end, and for whole
            // chunks of the texel pass.
            nearest.width = width;
            let padded = NearestRow::padded(width);
            if nearest.site.len() != padded {
                nearest.site.resize(padded, NO_SITE);
                nearest.foot_x.resize(padded, 0.0);
                nearest.foot_y.resize(padded, 0.0);
            }
            let y0 = band * ROW_BAND;
            let mut first = band_starts[band];
            for y in y0..(y0 + ROW_BAND).min(height) {
                if first != NO_SITE {
                    first = self.nearest_from(first, [0.5, y as f64 + 0.5]);
                    let NearestRow { site, foot_x, foot_y, .. } = nearest;
                    self.walk_row(y, first, |x0, x1, rank| {
                        let (id, [fx, fy]) = (self.by_x[rank as usize], self.foot_by_rank[rank as usize]);
                        // Most runs are a few texels: write FILL at once (the next run, or
                        // nothing, is beyond), then the rest.
                        site[x0..x0 + FILL].fill(id);
                        foot_x[x0..x0 + FILL].fill(fx);
                        foot_y[x0..x0 + FILL].fill(fy);
                        for x in x0 + FILL..x1 {
                            (site[x], foot_x[x], foot_y[x]) = (id, fx, fy);
                        }
                    });
                    // Texels past the end take the last one's site: every lane of the texel
                    // pass stays finite.
                    let last = (site[width - 1], foot_x[width - 1], foot_y[width - 1]);
                    for x in width..padded {
                        (site[x], foot_x[x], foot_y[x]) = last;
                    }
                }
                visit(&mut item, y, y - y0, nearest);
            }
        });
    }
}

#[cfg(test)]
impl FootVoronoi {
    /// Checks the walk against brute force: the first texel (of the `feet` given to
    /// [`FootVoronoi::prepare`]) whose found foot is farther than the nearest by more than
    /// `tolerance` texels, described; `None` when every texel has its nearest.
    pub(super) fn first_wrong_texel(&self, feet: &[[f32; 2]], tolerance: f64) -> Option<String> {
        let width = self.width;
        let mut found = vec![NO_SITE; width * self.height];
        if width > 0 {
            self.rows_in_bands(found.par_chunks_mut(width * ROW_BAND), |band, _, dy, nearest| {
                band[dy * width..(dy + 1) * width].copy_from_slice(&nearest.site[..width])
            });
        }
        for (index, &id) in found.iter().enumerate() {
            let (x, y) = (index % width, index / width);
            if feet.is_empty() {
                if id != NO_SITE {
                    return Some(format!("texel ({x}, {y}): site {id} without any feet"));
                }
                continue;
            }
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let distance = |f: [f32; 2]| (p[0] - f[0] as f64).hypot(p[1] - f[1] as f64);
            let best = feet.iter().map(|&f| distance(f)).fold(f64::INFINITY, f64::min);
            let got = distance(feet[id as usize]);
            if got - best > tolerance {
                return Some(format!(
                    "{width}×{} with {} feet, texel ({x}, {y}): {got} against {best}",
                    self.height,
                    feet.len()
                ));
            }
        }
        None
    }
}

/// Texels a run writes at once.
const FILL: usize = 4;

/// The texel pass's chunk of texels: [`NearestRow`] holds whole chunks.
pub(super) const ROW_CHUNK: usize = 16;

/// Per texel of a row: the site with the nearest foot point and that foot (texel coordinates,
/// y down), in separate arrays so the texel pass loads them in vectors. Each holds
/// [`NearestRow::padded`] entries; those past the row's end repeat its last texel's.
#[derive(Default)]
pub(super) struct NearestRow {
    /// Texels in the row.
    pub width: usize,
    pub site: Vec<u32>,
    pub foot_x: Vec<f32>,
    pub foot_y: Vec<f32>,
}

impl NearestRow {
    /// The entries held for a row of `width` texels: whole [`ROW_CHUNK`]s, and room for a
    /// [`FILL`] past the end.
    pub fn padded(width: usize) -> usize {
        (width + FILL).next_multiple_of(ROW_CHUNK)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(feet: &[[f32; 2]], width: usize, height: usize, tolerance: f64) {
        let mut voronoi = FootVoronoi::default();
        voronoi.prepare(feet, width, height);
        if let Some(wrong) = voronoi.first_wrong_texel(feet, tolerance) {
            panic!("{wrong}");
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
        // A wide domain: the cell borders are held in single precision (x up to 4000 texels).
        let mut random = random_source(0x5851_f42d);
        let mut unit = move || (random() % 65536) as f32 / 65536.0;
        let wide: Vec<[f32; 2]> = (0..700).map(|_| [unit() * 4000.0, unit() * 40.0]).collect();
        check(&wide, 4000, 40, 2e-3);
        let line: Vec<[f32; 2]> = (0..20).map(|k| [3.25 + k as f32 * 1.5, 2.0 + k as f32 * 0.75]).collect();
        check(&line, 40, 30, 1e-9);
        let vertical: Vec<[f32; 2]> = (0..20).map(|k| [5.3, 1.0 + k as f32]).collect();
        check(&vertical, 12, 25, 1e-9);
    }
}
