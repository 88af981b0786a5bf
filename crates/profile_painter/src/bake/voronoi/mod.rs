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

//!
//! Files: `tables.rs` builds each site's right neighbours with their bisectors (the walk's
//! tables) from the triangulation; `rows.rs` walks a row through the cells and fills its texels'
//! feet; `bounds.rs` bounds the distances from the diagram before any texel is solved.

mod bounds;
mod rows;
mod tables;

use rayon::prelude::*;

use super::delaunay::{DelaunayEdge, Triangulator};
use super::edt::NO_SITE;
use rows::{RowWalk, ordered_bits};
use tables::{NeighbourLists, RightGroup, voronoi_vertices, walk_tables};

/// Rows per task of the row walk (32: 33 tasks at 1024², which two threads share evenly; each
/// band's first row walks every cell, about 1 % more instructions than bands of 64).
pub(super) const ROW_BAND: usize = 32;

/// Diagrams of up to this many feet keep their memory for the next bake (a baker reused, as
/// the editor's is, does not fault it in afresh)...
const KEPT_MEMORY_POINTS: usize = 1 << 16;

/// ... where the map has at least this many texels per foot: a diagram holds several hundred
/// bytes per foot through the bake, and kept beside a smaller map it would outweigh it.
const KEPT_MEMORY_TEXELS_PER_POINT: usize = 16;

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
    /// units; NaN for a degenerate triangle), until [`Self::release_vertices`].
    vertices: Vec<[f64; 3]>,
    /// The triangulation's memory, and its edges (each once) and triangles until the walk's
    /// tables are made from them (kept between bakes where `keep_memory`, else given back).
    triangulator: Triangulator,
    edges: Vec<DelaunayEdge>,
    triangles: Vec<[u32; 3]>,
    /// A site in the triangulation (duplicate points are left out of it), [`NO_SITE`] when
    /// there are no sites.
    entry: u32,
    width: usize,
    height: usize,
    /// This diagram's memory is kept for the next (see [`KEPT_MEMORY_POINTS`]).
    keep_memory: bool,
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
        self.keep_memory =
            n <= KEPT_MEMORY_POINTS && n.saturating_mul(KEPT_MEMORY_TEXELS_PER_POINT) <= width * height;
        let Self { points, by_x, by_x_keys, rank, foot_by_rank, triangulator, keep_memory, .. } = self;
        let (points, keep_memory) = (&*points, *keep_memory);
        rayon::join(
            || triangulator.mesh(points, keep_memory),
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
                if !keep_memory {
                    *by_x_keys = Vec::new();
                }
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
        voronoi_vertices(&self.points, &self.triangles, &mut self.vertices);
        let large = !self.keep_memory;
        if large {
            // Done with once the vertices are made; a large diagram gives its memory back as
            // soon as each part is done with rather than holding it through the rows.
            self.triangles = Vec::new();
        }
        let Self { graph, vertices, right, code_of_rank, group_count, rank, points, edges, .. } = self;
        let edges = &*edges;
        // The longer first: this thread starts on it, and the other joins in with the lists when
        // it is free.
        rayon::join(
            || walk_tables(points, rank, edges, vertices, [code_of_rank, group_count], right),
            || graph.rebuild(n, edges),
        );
        // Any site with a neighbour (a duplicate foot has none), or the only site.
        self.entry = match n {
            0 => NO_SITE,
            1 => 0,
            _ => self.edges.first().map_or(0, |edge| edge.from),
        };
        if large {
            // The walk reads the tables and the lists only.
            self.edges = Vec::new();
        }
    }

    /// Gives back the Voronoi vertices of a large diagram once [`Self::distance_bounds`] is
    /// done with them (the rows do not read them).
    pub fn release_vertices(&mut self) {
        if !self.keep_memory {
            self.vertices = Vec::new();
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::build::Build;

    fn check(feet: &[[f32; 2]], width: usize, height: usize, tolerance: f64) {
        let mut voronoi = FootVoronoi::default();
        voronoi.prepare(feet, width, height);
        if let Some(wrong) = voronoi.first_wrong_texel(feet, tolerance) {
            panic!("{wrong}");
        }
    }

    fn random_source(seed: u64) -> impl FnMut() -> u64 {
        let mut random = crate::stress::Xorshift::new(seed);
        move || random.next_u64()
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
        if !crate::bake::build::avx2_here("the AVX2 row fill against the fill for any CPU") {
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
