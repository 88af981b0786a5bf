//! The feature transform of the shape bake: for every texel, the exact nearest edge-site foot
//! point, found by following each row of texels through the Voronoi diagram of the feet.
//!
//! The edge sites are few (of the order of the perimeter in texels), so their Delaunay
//! triangulation ([`super::delaunay`]) costs little. A row of texels crosses the Voronoi cells
//! of only some of the sites, in increasing x of their feet. The first row of a band of rows
//! starts in the cell of its first texel (a greedy walk on the Delaunay graph, which ends at the
//! nearest site) and walks: it leaves the current cell where it first crosses the bisector with
//! a Delaunay neighbour further right, and enters that neighbour's cell. Every further row
//! starts from the cells of the row above: the cells a horizontal line crosses change only
//! where it passes a Voronoi vertex, so the row above's cells are copied (their crossings
//! recomputed, one multiply-add each) up to a Voronoi edge that ends between the two rows, and
//! only from there does the row walk, until it is back in a cell of the row above. The result
//! is exact for sub-texel points (a separable transform picks one site per column by y alone,
//! which is inexact where the edge runs steeply through a column). Each row is handed to the
//! caller as per-texel sites and feet, so the shape bake computes its texels while the row is in
//! cache ([`FootVoronoi::rows_in_bands`]).

use rayon::prelude::*;

use super::build::Build;
use super::delaunay::{DelaunayEdge, NO_TRIANGLE, Triangulator};
use super::edt::NO_SITE;

/// The least distance bound (texels) [`FootVoronoi::distance_bounds`] gives a side: texels
/// within a texel or two of the edge may be counted on the wrong side.
pub(super) const MIN_DISTANCE_BOUND: f64 = 2.0;

/// Rows per task of the row walk (32: 33 tasks at 1024², which two threads share evenly; each
/// band's first row walks every cell, about 1 % more instructions than bands of 64).
pub(super) const ROW_BAND: usize = 32;

/// Up to [`GROUP`] Delaunay neighbours further right of a site, with the bisectors between
/// them: one cache line, and a fixed-size group keeps the walk's inner loop free of
/// unpredictable branches.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct RightGroup {
    /// The bisector with neighbour k crosses row y (texel units) at `x = a[k] + b[k]·y`; unused
    /// lanes have a = +∞. Single precision: a crossing off by 10⁻³ texel only moves texels that
    /// are as near to both sites to within that.
    a: [f32; GROUP],
    b: [f32; GROUP],
    /// Where the Voronoi edge with neighbour k ends going down (texel y, +∞: never): until the
    /// rows reach it, the row below crosses from this cell into that neighbour's too.
    end: [f32; GROUP],
    /// The neighbours' places in x order.
    rank: [u32; GROUP],
}

/// Right neighbours per group (most sites have at most this many).
const GROUP: usize = 4;

const EMPTY_GROUP: RightGroup = RightGroup {
    a: [f32::INFINITY; GROUP],
    b: [0.0; GROUP],
    end: [f32::INFINITY; GROUP],
    rank: [NO_SITE; GROUP],
};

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
    /// Each site's Delaunay neighbours.
    graph: NeighbourLists,
    /// Site ids in increasing foot x, and each site's place in that order.
    by_x: Vec<u32>,
    /// Scratch: the sort keys of `by_x`.
    by_x_keys: Vec<u64>,
    rank: Vec<u32>,
    /// The foot (f32, as the texel pass uses it) of each rank.
    foot_by_rank: Vec<[f32; 2]>,
    /// The groups of right neighbours (larger x) of the site of rank `r`, as [`group_code`],
    /// and how many groups it has.
    code_of_rank: Vec<u32>,
    group_count: Vec<u32>,
    /// The neighbours further right and the bisectors with them as `x = a + b·y`: on a row of
    /// texels a cell's border is one multiply-add away.
    right: Vec<RightGroup>,
    /// The Voronoi vertices: the circumcentres of the triangles and their radii (texel
    /// units; NaN for a degenerate triangle).
    vertices: Vec<[f64; 3]>,
    /// The triangulation's edges and triangles, and its memory (kept between bakes).
    triangulator: Triangulator,
    edges: Vec<DelaunayEdge>,
    triangles: Vec<[u32; 3]>,
    /// A site in the triangulation (duplicate points are left out of it), [`NO_SITE`] when
    /// there are no sites.
    entry: u32,
    width: usize,
    height: usize,
}

impl FootVoronoi {
    /// The diagram of the feet (texel coordinates, y down) of the sites of a `width × height`
    /// grid: [`Self::triangulate`], then [`Self::build_tables`].
    #[cfg(test)]
    pub fn prepare(&mut self, feet: &[[f32; 2]], width: usize, height: usize) {
        self.triangulate(feet, width, height);
        self.build_tables();
    }

    /// Triangulates the feet (texel coordinates, y down) of the sites of a `width × height`
    /// grid (its mesh: [`Self::build_tables`] takes its edges and triangles out), ordering them
    /// by x meanwhile (the triangulation's halves are tasks of their own: the other thread takes
    /// one once the order is done).
    pub fn triangulate(&mut self, feet: &[[f32; 2]], width: usize, height: usize) {
        self.width = width;
        self.height = height;
        self.points.clear();
        self.points.extend(feet.iter().map(|&[x, y]| [x as f64, y as f64]));
        let n = feet.len();
        let Self { points, by_x, by_x_keys, rank, foot_by_rank, triangulator, .. } = self;
        let points = &*points;
        rayon::join(
            || triangulator.mesh(points),
            || {
                // The walk visits sites in increasing x: numbered that way (`by_x`), their data
                // lie in the order a row reads them.
                // Sorted as keys (x's bits in an order-preserving form, then the id), not through
                // the ids (each comparison loading two points: 0.15 ms at 1024²).
                by_x_keys.clear();
                by_x_keys.extend(
                    feet.iter()
                        .enumerate()
                        .map(|(id, &[x, _])| (u64::from(ordered_bits(x)) << 32) | id as u64),
                );
                by_x_keys.sort_unstable();
                by_x.clear();
                by_x.extend(by_x_keys.iter().map(|&key| key as u32));
                rank.clear();
                rank.resize(n, 0);
                for (place, &id) in by_x.iter().enumerate() {
                    rank[id as usize] = place as u32;
                }
                foot_by_rank.clear();
                foot_by_rank.extend(by_x.iter().map(|&id| feet[id as usize]));
            },
        );
    }

    /// The triangulation's edges and triangles ([`Self::triangulate`] first), then the sites'
    /// neighbour lists and the walk's tables from them.
    pub fn build_tables(&mut self) {
        let n = self.points.len();
        self.triangulator.extract(&mut self.edges, &mut self.triangles);
        let Self {
            graph, vertices, right, code_of_rank, group_count, rank, points, edges, triangles, ..
        } = self;
        let (edges, triangles) = (&*edges, &*triangles);
        // The longer first: this thread starts on it, and the other joins in with the lists when
        // it is free.
        rayon::join(
            || walk_tables(points, rank, edges, triangles, vertices, [code_of_rank, group_count], right),
            || graph.rebuild(n, edges),
        );
        // Any site with a neighbour (a duplicate foot has none), or the only site.
        self.entry = match n {
            0 => NO_SITE,
            1 => 0,
            _ => self.edges.first().map_or(0, |edge| edge.from),
        };
    }

    /// Bounds of the distance (texels) from the texel centres to their nearest foot, on the
    /// solid side and on the empty side (`solid(x, y)`: texel solidity), before any texel is
    /// solved. Within a Voronoi cell clipped to the rectangle of texel centres the distance to
    /// the cell's site peaks at a corner of the clipped cell: a Voronoi vertex inside (its
    /// circumradius) or a point on the rectangle's border (within half a texel of a border
    /// texel's distance, the distance being 1-Lipschitz). Each such peak is counted on the side
    /// of the texel holding it: a cell runs from its foot on the edge to both sides, and a
    /// segment from the foot changes side only within about a texel of the foot, so only peaks
    /// within a texel or two of the edge can be counted on the wrong side; both bounds are at
    /// least [`MIN_DISTANCE_BOUND`] texels. `None` without feet. The bounds are only an estimate
    /// where the feet are not a real edge's: the caller checks them.
    pub fn distance_bounds(&self, solid: impl Fn(usize, usize) -> bool + Sync) -> Option<[f64; 2]> {
        let (width, height) = (self.width, self.height);
        if self.entry == NO_SITE || width == 0 || height == 0 {
            return None;
        }
        let count = |mut bounds: [f64; 2], (x, y, distance): (usize, usize, f64)| {
            let side = usize::from(!solid(x, y));
            bounds[side] = bounds[side].max(distance);
            bounds
        };
        let merge = |a: [f64; 2], b: [f64; 2]| [a[0].max(b[0]), a[1].max(b[1])];
        let (right, bottom) = (width as f64 - 0.5, height as f64 - 0.5);
        let vertices = || {
            self.vertices
                .iter()
                .filter(|&&[x, y, _]| (0.5..=right).contains(&x) && (0.5..=bottom).contains(&y))
                .map(|&[x, y, radius]| (x as usize, y as usize, radius))
                .fold([MIN_DISTANCE_BOUND; 2], count)
        };
        // The top and bottom rows through the diagram as the texel rows go (a greedy walk per
        // texel would cross as many cells, each step measuring every neighbour).
        let row = |y: usize| {
            let mut walk = RowWalk::default();
            walk.size_for(width);
            let first = self.nearest_from(self.entry, [0.5, y as f64 + 0.5]);
            self.walk_row(y, first, &mut walk);
            let feet = walk.nearest.foot_x[..width].iter().zip(&walk.nearest.foot_y);
            let at = |(x, (&foot_x, &foot_y)): (usize, (&f32, &f32))| {
                let p = [x as f64 + 0.5, y as f64 + 0.5];
                let (dx, dy) = (p[0] - f64::from(foot_x), p[1] - f64::from(foot_y));
                (x, y, (dx * dx + dy * dy).sqrt() + 0.5)
            };
            feet.enumerate().map(at).fold([MIN_DISTANCE_BOUND; 2], count)
        };
        // The left and right columns, each walked from one texel's nearest site to the next's.
        let side = |texels: &mut dyn Iterator<Item = (usize, usize)>| {
            let mut site = self.entry;
            texels
                .map(|(x, y)| {
                    let centre = [x as f64 + 0.5, y as f64 + 0.5];
                    site = self.nearest_from(site, centre);
                    (x, y, self.distance_sq(site, centre).sqrt() + 0.5)
                })
                .fold([MIN_DISTANCE_BOUND; 2], count)
        };
        let ((inner, top), (bottom_row, (left, right_column))) = rayon::join(
            || rayon::join(vertices, || row(0)),
            || {
                rayon::join(
                    || row(height - 1),
                    || {
                        rayon::join(
                            || side(&mut (0..height).map(|y| (0, y))),
                            || side(&mut (0..height).map(|y| (width - 1, y))),
                        )
                    },
                )
            },
        );
        Some([inner, top, bottom_row, left, right_column].into_iter().fold([MIN_DISTANCE_BOUND; 2], merge))
    }

    /// The Delaunay neighbours of site `id`: the sites whose Voronoi cells touch its own.
    pub fn neighbours(&self, id: u32) -> &[u32] {
        self.graph.of(id)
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

    /// Where the row at height `centre_y` leaves the cell of the site of x-order rank `rank`:
    /// its first crossing with the bisector of a neighbour further right (neighbours further
    /// left only get farther along the row); `None` when there is none.
    #[inline(always)]
    fn exit(&self, rank: u32, centre_y: f32) -> Option<Boundary> {
        let code = self.code_of_rank[rank as usize];
        let first_group = (code >> 3) as usize;
        let count = match code & 7 {
            7 => self.group_count[rank as usize] as usize,
            count => count as usize,
        };
        let mut best = Boundary { cross: f32::INFINITY, a: 0.0, b: 0.0, end: 0.0, rank: NO_SITE };
        for group in &self.right[first_group..first_group + count] {
            for k in 0..GROUP {
                let cross = group.a[k] + group.b[k] * centre_y;
                if cross < best.cross {
                    best = Boundary {
                        cross,
                        a: group.a[k],
                        b: group.b[k],
                        end: group.end[k],
                        rank: group.rank[k],
                    };
                }
            }
        }
        (best.rank != NO_SITE).then_some(best)
    }

    /// The cells row `y` crosses, into `new`, from those of the row above (`old`, empty for a
    /// band's first row), `first` being the site nearest to the
    /// row's first texel. Between two rows the cells change only where the row above crossed a
    /// Voronoi edge that ends before this row (or at the row's ends): elsewhere the cells are
    /// copied and only the crossings recomputed, one multiply-add each; from a changed place the
    /// row walks cell by cell until it is back in a cell of the row above whose next edge
    /// goes on.
    fn cross_row(&self, y: usize, first: u32, old: &mut RowCells, new: &mut RowCells) {
        let centre_y = y as f32 + 0.5;
        // Cells entered at or past the last texel centre hold no texel.
        let last_centre = self.width as f32 - 0.5;
        new.clear();
        let mut cell = self.rank[first as usize];
        new.push_cell(cell, self.foot_by_rank[cell as usize]);
        // The first cell of `old` not passed yet.
        let mut scan = 0;
        loop {
            while scan < old.cell.len() && old.cell[scan].rank < cell {
                scan += 1;
            }
            if scan < old.cell.len() && old.cell[scan].rank == cell {
                // A cell of the row above: its edges go on until one ends above this row.
                let from = scan;
                let to = old.first_stop(from, centre_y, last_centre);
                new.cell.extend_from_slice(&old.cell[from + 1..=to]);
                new.a.extend_from_slice(&old.a[from..to]);
                new.b.extend_from_slice(&old.b[from..to]);
                new.end.extend_from_slice(&old.end[from..to]);
                cell = old.cell[to].rank;
                scan = to;
                if to < old.a.len() && old.end[to] > centre_y {
                    // The next cell begins past the last texel centre.
                    return;
                }
            }
            // A walk step.
            match self.exit(cell, centre_y) {
                Some(exit) if exit.cross < last_centre => {
                    new.push(exit, self.foot_by_rank[exit.rank as usize]);
                    cell = exit.rank;
                }
                _ => return,
            }
        }
    }

    /// The nearest foot of every texel, handed over row by row. `bands` yields one item per
    /// band of [`ROW_BAND`] rows (the caller's outputs for those rows, e.g. zipped
    /// `par_chunks_mut(width * ROW_BAND)`); for every row `y`, `visit(item, y, row_in_band,
    /// nearest)` gets each texel's nearest foot ([`NearestRow::no_feet`] when there are no
    /// sites). Bands run in parallel.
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
        // One task per band (not rayon's few large pieces): where the host takes a core away for
        // a while, the other takes over all but the band in hand.
        bands.with_max_len(1).enumerate().for_each_init(
            || RowWalk::for_width(width),
            |walk, (band, mut item)| {
                let y0 = band * ROW_BAND;
                let mut first = band_starts[band];
                walk.above.clear();
                walk.size_for(width);
                walk.nearest.no_feet = self.entry == NO_SITE;
                for y in y0..(y0 + ROW_BAND).min(height) {
                    if first != NO_SITE {
                        first = self.nearest_from(first, [0.5, y as f64 + 0.5]);
                        self.walk_row(y, first, walk);
                    }
                    visit(&mut item, y, y - y0, &walk.nearest);
                }
            },
        );
    }

    /// Row `y`'s cells and each texel's foot, into `walk` (from the row above's cells
    /// there, if any), `first` being the site nearest to the row's first texel.
    /// `walk` is sized for the rows ([`RowWalk::size_for`]). On x86-64 CPUs with AVX2 the
    /// fill runs compiled for it.
    fn walk_row(&self, y: usize, first: u32, walk: &mut RowWalk) {
        self.walk_row_with(y, first, walk, Build::for_this_cpu());
    }

    /// [`Self::walk_row`] with the fill built as `build` says.
    #[inline(always)]
    fn walk_row_with(&self, y: usize, first: u32, walk: &mut RowWalk, build: Build) {
        let RowWalk { nearest, above, cells, ends } = walk;
        self.cross_row(y, first, above, cells);
        match build {
            Build::Portable => self.fill(cells, y as f32 + 0.5, ends, nearest),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Build::Avx2` is chosen only where the CPU has AVX2.
            #[allow(unsafe_code)]
            Build::Avx2 => unsafe { self.fill_avx2(cells, y as f32 + 0.5, ends, nearest) },
        }
        std::mem::swap(above, cells);
    }

    /// [`Self::fill`] compiled for AVX2: a run's [`FILL`] feet are one store per coordinate (two
    /// with SSE), and the fill is bound by its stores (most runs are one or two texels).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2(&self, cells: &RowCells, centre_y: f32, ends: &mut Vec<u32>, nearest: &mut NearestRow) {
        self.fill(cells, centre_y, ends, nearest)
    }

    /// Each texel's foot from the cells its row (texel centres at `centre_y`) crosses.
    #[inline(always)]
    fn fill(&self, cells: &RowCells, centre_y: f32, ends: &mut Vec<u32>, nearest: &mut NearestRow) {
        let width = nearest.width;
        // The texel each cell ends before: texels whose centre x + ½ lies before the crossing (a
        // centre right on it is as near to both sites). Rounded by adding 2²³, so the loop
        // vectorizes (casts from float saturate lane by lane on baseline x86-64).
        let limit = width as f32;
        ends.clear();
        ends.extend(cells.a.iter().zip(&cells.b).map(|(&a, &b)| {
            let cross = a + b * centre_y;
            let clamped = if cross > limit {
                limit
            } else if cross >= 0.0 {
                cross
            } else {
                0.0
            };
            (clamped + 8_388_608.0).to_bits() & 0x7f_ffff
        }));
        ends.push(width as u32);
        let NearestRow { foot_x, foot_y, .. } = nearest;
        // Slices of the padded length: runs start at most at `width`, so every write of FILL
        // texels fits.
        let padded = width + FILL;
        let (foot_x, foot_y) = (&mut foot_x[..padded], &mut foot_y[..padded]);
        let mut x = 0;
        // The ends lie within 0..=width (clamped above).
        for (&end, &RowCell { foot: [fx, fy], .. }) in ends.iter().zip(&cells.cell) {
            let end = end as usize;
            // FILL texels whatever the run's length (the next run, or nothing, is beyond; a cell
            // without texels is overwritten by the next): most runs are shorter, and a loop on
            // their length mispredicted its exit.
            *<&mut [f32; FILL]>::try_from(&mut foot_x[x..x + FILL]).expect("FILL texels") = [fx; FILL];
            *<&mut [f32; FILL]>::try_from(&mut foot_y[x..x + FILL]).expect("FILL texels") = [fy; FILL];
            let mut t = x + FILL;
            while t < end {
                *<&mut [f32; FILL]>::try_from(&mut foot_x[t..t + FILL]).expect("FILL texels") = [fx; FILL];
                *<&mut [f32; FILL]>::try_from(&mut foot_y[t..t + FILL]).expect("FILL texels") = [fy; FILL];
                t += FILL;
            }
            x = x.max(end);
        }
        // Texels past the end take the last one's foot: every lane of the texel pass stays
        // finite.
        let last = (foot_x[width - 1], foot_y[width - 1]);
        for t in width..foot_x.len() {
            (foot_x[t], foot_y[t]) = last;
        }
    }
}

/// The walk's tables: the Voronoi vertices (every triangle's circumcentre and radius, NaN for a
/// degenerate one, which a Delaunay triangle of distinct points is not) and, per site in x
/// order, its groups of right neighbours with their bisectors and edge ends.
fn walk_tables(
    points: &[[f64; 2]],
    rank: &[u32],
    edges: &[DelaunayEdge],
    triangles: &[[u32; 3]],
    vertices: &mut Vec<[f64; 3]>,
    [code_of_rank, group_count]: [&mut Vec<u32>; 2],
    right: &mut Vec<RightGroup>,
) {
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
    // Each site's edges to neighbours further right, in groups.
    let is_right = |edge: &&DelaunayEdge| points[edge.to as usize][0] > points[edge.from as usize][0];
    let mut right_count = vec![0u32; points.len()];
    for edge in edges.iter().filter(is_right) {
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
    for edge in edges.iter().filter(is_right) {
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
struct NeighbourLists {
    /// `start[id]..start[id + 1]` index site `id`'s neighbours in `ids`.
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl NeighbourLists {
    /// The lists of `n` sites from the directed edges of a graph (each edge `from` → `to`).
    fn rebuild(&mut self, n: usize, edges: &[DelaunayEdge]) {
        let Self { start, ids } = self;
        start.clear();
        start.resize(n + 1, 0);
        for edge in edges {
            start[edge.from as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        ids.clear();
        ids.resize(edges.len(), 0);
        let mut next = start[..n].to_vec();
        for edge in edges {
            ids[next[edge.from as usize] as usize] = edge.to;
            next[edge.from as usize] += 1;
        }
    }

    /// The neighbours of site `id`.
    fn of(&self, id: u32) -> &[u32] {
        &self.ids[self.start[id as usize] as usize..self.start[id as usize + 1] as usize]
    }
}

/// A row's crossing from one cell into the next.
#[derive(Clone, Copy)]
struct Boundary {
    /// Where the row crosses the bisector (texel x).
    cross: f32,
    /// The bisector as x = a + b·y.
    a: f32,
    b: f32,
    /// Where its Voronoi edge ends going down (texel y).
    end: f32,
    /// The next cell's site, x-order rank.
    rank: u32,
}

/// The cells a row crosses, left to right, and the boundaries between them (boundary k lies
/// between cells k and k + 1, where the row crosses it at x = a + b·y), in separate arrays so
/// that the crossings are computed in vectors where they are needed (not stored: a stretch of
/// cells copied from the row above is one copy fewer).
#[derive(Default)]
struct RowCells {
    cell: Vec<RowCell>,
    a: Vec<f32>,
    b: Vec<f32>,
    end: Vec<f32>,
}

impl RowCells {
    fn clear(&mut self) {
        self.cell.clear();
        self.a.clear();
        self.b.clear();
        self.end.clear();
    }

    /// Starts the row in the cell of the site of x-order rank `rank`, with foot `foot`.
    fn push_cell(&mut self, rank: u32, foot: [f32; 2]) {
        self.cell.push(RowCell { rank, foot });
    }

    /// The first boundary from `from` on whose Voronoi edge ends above the row at `centre_y` or
    /// that the row crosses at or past `last_centre` (the number of boundaries if none).
    #[inline(always)]
    fn first_stop(&self, from: usize, centre_y: f32, last_centre: f32) -> usize {
        let stops = |k: usize| self.end[k] <= centre_y || self.a[k] + self.b[k] * centre_y >= last_centre;
        let mut k = from;
        // Whole chunks first: their test vectorizes.
        while k + STOP_CHUNK <= self.a.len() {
            let (end, a, b) =
                (&self.end[k..k + STOP_CHUNK], &self.a[k..k + STOP_CHUNK], &self.b[k..k + STOP_CHUNK]);
            let mut any = false;
            for j in 0..STOP_CHUNK {
                any |= (end[j] <= centre_y) | (a[j] + b[j] * centre_y >= last_centre);
            }
            if any {
                break;
            }
            k += STOP_CHUNK;
        }
        while k < self.a.len() && !stops(k) {
            k += 1;
        }
        k
    }

    /// Crosses `boundary` into its cell, whose site's foot is `foot`.
    fn push(&mut self, boundary: Boundary, foot: [f32; 2]) {
        self.a.push(boundary.a);
        self.b.push(boundary.b);
        self.end.push(boundary.end);
        self.cell.push(RowCell { rank: boundary.rank, foot });
    }
}

/// A cell a row crosses: its site's x-order rank and foot (texel coordinates, y down), together
/// so that a stretch of cells copied from the row above is one copy and the fill reads the feet
/// in order (a load per cell through the rank waited on the cache).
#[derive(Clone, Copy)]
struct RowCell {
    rank: u32,
    foot: [f32; 2],
}

/// Boundaries tested at once for the end of a stretch of unchanged cells.
const STOP_CHUNK: usize = 8;

/// One worker's memory for the rows of its bands.
#[derive(Default)]
struct RowWalk {
    nearest: NearestRow,
    /// The cells of the row above (after a row: of that row), and of the current row.
    above: RowCells,
    cells: RowCells,
    /// Scratch: where each cell's texels end.
    ends: Vec<u32>,
}

impl RowWalk {
    /// A walk's memory for rows of `width` texels, allocated at once (a row crosses fewer cells
    /// than it has texels, mostly).
    fn for_width(width: usize) -> Self {
        let cells = || RowCells {
            cell: Vec::with_capacity(width),
            a: Vec::with_capacity(width),
            b: Vec::with_capacity(width),
            end: Vec::with_capacity(width),
        };
        let mut walk =
            Self { above: cells(), cells: cells(), ends: Vec::with_capacity(width + 1), ..Self::default() };
        walk.size_for(width);
        walk
    }

    /// Room for rows of `width` texels: runs are written [`FILL`] texels at a time past the
    /// row's end, and the texel pass reads whole chunks.
    fn size_for(&mut self, width: usize) {
        let nearest = &mut self.nearest;
        nearest.width = width;
        let padded = NearestRow::padded(width);
        if nearest.foot_x.len() != padded {
            nearest.foot_x.resize(padded, 0.0);
            nearest.foot_y.resize(padded, 0.0);
        }
    }
}

/// `value`'s bits as an unsigned number in [`f32::total_cmp`]'s order.
fn ordered_bits(value: f32) -> u32 {
    let bits = value.to_bits();
    if bits >> 31 == 1 { !bits } else { bits | 1 << 31 }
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

#[cfg(test)]
impl FootVoronoi {
    /// Checks the walk against brute force: the first texel (of the `feet` given to
    /// [`FootVoronoi::prepare`]) whose found foot is farther than the nearest by more than
    /// `tolerance` texels, described; `None` when every texel has its nearest.
    pub(super) fn first_wrong_texel(&self, feet: &[[f32; 2]], tolerance: f64) -> Option<String> {
        let width = self.width;
        // Each texel's foot; NaN for none.
        let mut found = vec![[f32::NAN; 2]; width * self.height];
        if width > 0 {
            self.rows_in_bands(found.par_chunks_mut(width * ROW_BAND), |band, _, dy, nearest| {
                if !nearest.no_feet {
                    let feet = nearest.foot_x.iter().zip(&nearest.foot_y).map(|(&x, &y)| [x, y]);
                    for (texel, foot) in band[dy * width..(dy + 1) * width].iter_mut().zip(feet) {
                        *texel = foot;
                    }
                }
            });
        }
        for (index, &foot) in found.iter().enumerate() {
            let (x, y) = (index % width, index / width);
            if feet.is_empty() {
                if !foot[0].is_nan() {
                    return Some(format!("texel ({x}, {y}): foot {foot:?} without any feet"));
                }
                continue;
            }
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let distance = |f: [f32; 2]| (p[0] - f[0] as f64).hypot(p[1] - f[1] as f64);
            let best = feet.iter().map(|&f| distance(f)).fold(f64::INFINITY, f64::min);
            let got = distance(foot);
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
const FILL: usize = 8;

/// The texel pass's chunk of texels: [`NearestRow`] holds whole chunks.
pub(super) const ROW_CHUNK: usize = 32;

/// Per texel of a row: the nearest foot point (texel coordinates, y down), in separate arrays
/// so the texel pass loads them in vectors. Each holds [`NearestRow::padded`] entries; those
/// past the row's end repeat its last texel's.
#[derive(Default)]
pub(super) struct NearestRow {
    /// Texels in the row.
    pub width: usize,
    /// There are no feet at all (nor edges): the arrays hold nothing meaningful.
    pub no_feet: bool,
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

    /// Tall domains (several bands of rows, each row after a band's first following the row
    /// above): feet along circles and straight edges as a profile's edge gives them, steep,
    /// horizontal and vertical runs among them, and random points.
    #[test]
    fn rows_that_follow_the_row_above_give_the_nearest() {
        let (width, height) = (150, 5 * ROW_BAND + 17);
        let mut feet = Vec::new();
        for k in 0..400 {
            let a = k as f32 * std::f32::consts::TAU / 400.0;
            feet.push([70.0 + 40.5 * a.cos(), 160.0 + 90.25 * a.sin()]);
        }
        for k in 0..120 {
            // Vertical and horizontal runs at texel centres, and a steep line.
            feet.push([20.5, 10.5 + k as f32]);
            feet.push([30.0 + k as f32 * 0.5, 300.5]);
            feet.push([130.0 + k as f32 * 0.1, 20.0 + k as f32 * 2.3]);
        }
        check(&feet, width, height, 1e-3);
        let mut random = random_source(0x1234_5678);
        let mut unit = move || (random() % 8192) as f32 / 8192.0;
        let scattered: Vec<[f32; 2]> =
            (0..300).map(|_| [unit() * width as f32, unit() * height as f32]).collect();
        check(&scattered, width, height, 1e-3);
    }

    /// Sub-texel points, duplicates and all-collinear sets.
    /// The fill compiled for AVX2 hands over the same feet, bit for bit, as the build for any
    /// CPU, row after row (rows that follow the row above included).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn fill_for_avx2_matches_fill_for_any_cpu() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("this CPU has no AVX2: only the build for any CPU runs here");
            return;
        }
        let mut random = random_source(0x7f4a_7c15);
        let mut unit = move || (random() % 8192) as f32 / 8192.0;
        let (width, height) = (203, 3 * ROW_BAND + 5);
        let mut feet: Vec<[f32; 2]> =
            (0..40).map(|_| [unit() * width as f32, unit() * height as f32]).collect();
        for k in 0..500 {
            let a = k as f32 * std::f32::consts::TAU / 500.0;
            feet.push([100.0 + 70.25 * a.cos(), 50.0 + 30.5 * a.sin()]);
        }
        let mut voronoi = FootVoronoi::default();
        voronoi.prepare(&feet, width, height);
        let [mut portable, mut avx2] = [RowWalk::default(), RowWalk::default()];
        let mut first = voronoi.entry;
        for y in 0..height {
            first = voronoi.nearest_from(first, [0.5, y as f64 + 0.5]);
            for (walk, build) in [(&mut portable, Build::Portable), (&mut avx2, Build::Avx2)] {
                walk.size_for(width);
                voronoi.walk_row_with(y, first, walk, build);
            }
            let bits = |row: &NearestRow| -> Vec<[u32; 2]> {
                row.foot_x[..width].iter().zip(&row.foot_y).map(|(x, y)| [x.to_bits(), y.to_bits()]).collect()
            };
            assert_eq!(bits(&portable.nearest), bits(&avx2.nearest), "row {y}");
        }
    }

    #[test]
    fn ordered_bits_sort_as_total_cmp() {
        let mut values =
            vec![0.0f32, -0.0, 1.5, -1.5, 1e-40, -1e-40, f32::INFINITY, f32::NEG_INFINITY, 3.0e9];
        values.extend([f32::NAN, -f32::NAN, f32::MIN_POSITIVE, 4095.75, 0.5]);
        for &a in &values {
            for &b in &values {
                assert_eq!(ordered_bits(a).cmp(&ordered_bits(b)), a.total_cmp(&b), "{a} against {b}");
            }
        }
    }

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
