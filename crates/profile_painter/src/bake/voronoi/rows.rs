//! The row walk: each row of texels through the Voronoi cells it crosses, from the row
//! above's cells, and the fill of its texels' feet.

use super::super::build::Build;
use super::super::edt::NO_SITE;
use super::tables::GROUP;
use super::{FILL, FootVoronoi, NearestRow};
use crate::bake::build::in_build;

impl FootVoronoi {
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
        let groups = &self.right[first_group..first_group + count];
        let mut best = Boundary { cross: f32::INFINITY, a: 0.0, b: 0.0, end: 0.0, rank: NO_SITE };
        // The runner-up's crossing: only where it ties with the first is a second look needed.
        let mut second_cross = f32::INFINITY;
        for group in groups {
            for k in 0..GROUP {
                let boundary = group.boundary(k, centre_y);
                if boundary.cross < best.cross {
                    second_cross = best.cross;
                    best = boundary;
                } else if boundary.cross < second_cross {
                    second_cross = boundary.cross;
                }
            }
        }
        if best.rank == NO_SITE {
            return None;
        }
        // Crossings within rounding of the first (two sites a hair apart, whose bisectors with
        // this cell's site cross the row at almost one point): the row enters the cell of the
        // site nearest to that point, which is the cell that holds it (by exact f64 distances;
        // the wrong one of two such cells need not touch the cells the row crosses next).
        let last_tied = best.cross + 1e-5 * (best.cross.abs() + 1.0);
        if second_cross > last_tied {
            return Some(best);
        }
        let point = [f64::from(best.cross), f64::from(centre_y)];
        let distance_sq = |rank: u32| {
            let [x, y] = self.foot_by_rank[rank as usize];
            (point[0] - f64::from(x)).powi(2) + (point[1] - f64::from(y)).powi(2)
        };
        let mut best_sq = distance_sq(best.rank);
        for group in groups {
            for k in 0..GROUP {
                let boundary = group.boundary(k, centre_y);
                if boundary.cross <= last_tied && boundary.rank != best.rank {
                    let candidate_sq = distance_sq(boundary.rank);
                    if candidate_sq < best_sq {
                        (best, best_sq) = (boundary, candidate_sq);
                    }
                }
            }
        }
        Some(best)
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

    /// Row `y`'s cells and each texel's foot, into `walk` (from the row above's cells
    /// there, if any), `first` being the site nearest to the row's first texel.
    /// `walk` is sized for the rows ([`RowWalk::size_for`]). On x86-64 CPUs with AVX2 the
    /// fill runs compiled for it.
    pub(super) fn walk_row(&self, y: usize, first: u32, walk: &mut RowWalk) {
        self.walk_row_with(y, first, walk, Build::for_this_cpu());
    }

    /// [`Self::walk_row`] with the fill built as `build` says.
    #[inline(always)]
    pub(super) fn walk_row_with(&self, y: usize, first: u32, walk: &mut RowWalk, build: Build) {
        let RowWalk { nearest, above, cells, ends } = walk;
        self.cross_row(y, first, above, cells);
        in_build!(
            build,
            self.fill(cells, y as f32 + 0.5, ends, nearest),
            self.fill_avx2(cells, y as f32 + 0.5, ends, nearest)
        );
        std::mem::swap(above, cells);
    }

    /// [`Self::fill`] compiled for AVX2: a run's [`FILL`] feet are one store per coordinate (two
    /// with SSE), and the fill is bound by its stores (most runs are one or two texels).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn fill_avx2(
        &self,
        cells: &RowCells,
        centre_y: f32,
        ends: &mut Vec<u32>,
        nearest: &mut NearestRow,
    ) {
        self.fill(cells, centre_y, ends, nearest)
    }

    /// Each texel's foot from the cells its row (texel centres at `centre_y`) crosses.
    #[inline(always)]
    pub(super) fn fill(
        &self,
        cells: &RowCells,
        centre_y: f32,
        ends: &mut Vec<u32>,
        nearest: &mut NearestRow,
    ) {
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

/// A row's crossing from one cell into the next.
#[derive(Clone, Copy)]
pub(super) struct Boundary {
    /// Where the row crosses the bisector (texel x).
    pub(super) cross: f32,
    /// The bisector as x = a + b·y.
    pub(super) a: f32,
    pub(super) b: f32,
    /// Where its Voronoi edge ends going down (texel y).
    pub(super) end: f32,
    /// The next cell's site, x-order rank.
    pub(super) rank: u32,
}

/// The cells a row crosses, left to right, and the boundaries between them (boundary k lies
/// between cells k and k + 1, where the row crosses it at x = a + b·y), in separate arrays so
/// that the crossings are computed in vectors where they are needed (not stored: a stretch of
/// cells copied from the row above is one copy fewer).
#[derive(Default)]
pub(super) struct RowCells {
    cell: Vec<RowCell>,
    a: Vec<f32>,
    b: Vec<f32>,
    end: Vec<f32>,
}

impl RowCells {
    pub(super) fn clear(&mut self) {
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
pub(super) struct RowWalk {
    pub nearest: NearestRow,
    /// The cells of the row above (after a row: of that row), and of the current row.
    pub above: RowCells,
    pub cells: RowCells,
    /// Scratch: where each cell's texels end.
    pub ends: Vec<u32>,
}

impl RowWalk {
    /// A walk's memory for rows of `width` texels, allocated at once (a row crosses fewer cells
    /// than it has texels, mostly).
    pub(super) fn for_width(width: usize) -> Self {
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
    pub(super) fn size_for(&mut self, width: usize) {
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
pub(super) fn ordered_bits(value: f32) -> u32 {
    let bits = value.to_bits();
    if bits >> 31 == 1 { !bits } else { bits | 1 << 31 }
}
