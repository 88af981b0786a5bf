//! Edge sites of the anti-aliased distance bake: the pixels the profile's edge crosses, each
//! with the straight piece of edge it holds (Gustavson & Strand's `edgedf` from the coverage).
//!
//! Files: `detect.rs` finds the sites and their first normals and feet; `refine.rs` re-estimates
//! the normals from the segments around; `corners.rs` turns sites at sharp corners into corner
//! sites, skipping the binary neighbourhoods no corner model can match (`binary_corners.rs`).
//! This file holds the site, the padded domain's coverage, the binary pattern of a 3 × 3
//! neighbourhood and the index of sites by row.

mod binary_corners;
mod corners;
mod dense_estimates;
mod detect;
mod refine;

use rayon::prelude::*;

use crate::profile::{COVERAGE_ONE, Profile, SOLID_THRESHOLD};

pub use detect::edge_offset;

/// Half the length of a site's edge segment, in texels.
pub(super) const SEGMENT_HALF_LENGTH: f32 = 0.5;

/// One edge site: a segment one texel long through `foot`, across its outward unit normal
/// (texel space, y down), in pixel `pixel` (24 bytes: noise holds about one a texel).
#[derive(Clone, Copy, Debug)]
pub(super) struct EdgeSite {
    pub foot: [f32; 2],
    pub normal: [f32; 2],
    /// A domain is at most 32 768 × 49 152 pixels (`MAX_SIDE` and `MAX_PAD_TEXELS`).
    pub pixel: (u16, u16),
    /// A corner site ([`DomainCoverage::sharpen_corners`]): its arms' number in
    /// [`Sites::arms`]; [`NOT_A_CORNER`] for a plain site.
    pub corner: u32,
}

/// [`EdgeSite::corner`] of a plain site.
pub(super) const NOT_A_CORNER: u32 = u32::MAX;

impl EdgeSite {
    /// A plain site.
    pub fn plain(foot: [f32; 2], normal: [f32; 2], pixel: (u16, u16)) -> Self {
        Self { foot, normal, pixel, corner: NOT_A_CORNER }
    }

    /// A plain site in `pixel` whose straight edge lies `offset` texels from the pixel's centre
    /// along `normal` (positive where the centre is outside, as [`edge_offset`] gives it): its
    /// foot is the centre less offset × normal.
    pub fn at_offset(pixel: (u16, u16), normal: [f32; 2], offset: f32) -> Self {
        let centre = [pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5];
        Self::plain([centre[0] - offset * normal[0], centre[1] - offset * normal[1]], normal, pixel)
    }
}

/// A bake's edge sites, in row order, and the arms of its corner sites (corners are few: held
/// apart, they do not widen every site).
#[derive(Default)]
pub(super) struct Sites {
    pub list: Vec<EdgeSite>,
    /// Per corner site, its edge's two arms from its foot (the corner): to the neighbouring
    /// sites' feet on either edge, instead of one segment.
    pub arms: Vec<[[f32; 2]; 2]>,
}

impl Sites {
    /// The arms of `site`, a corner site; `None` for a plain one.
    #[inline(always)]
    pub fn arms_of(&self, site: &EdgeSite) -> Option<[[f32; 2]; 2]> {
        (site.corner != NOT_A_CORNER).then(|| self.arms[site.corner as usize])
    }
}

/// Coverage in [0, 1] of the padded domain, with the axis mirror and empty space beyond.
pub(super) struct DomainCoverage<'a> {
    pub profile: &'a Profile,
    pub pad: i64,
}

impl DomainCoverage<'_> {
    /// Coverage in [0, 1] of domain pixel (x, y).
    pub fn at(&self, x: i64, y: i64) -> f32 {
        self.raw(x, y) as f32 / COVERAGE_ONE as f32
    }

    /// Whether domain pixel (x, y) is solid (by the contract's coverage rule).
    pub fn solid(&self, x: usize, y: usize) -> bool {
        self.raw(x as i64, y as i64) >= SOLID_THRESHOLD
    }

    /// Stored coverage of domain pixel (x, y): mirrored across the axis, 0 beyond the profile.
    pub fn raw(&self, x: i64, y: i64) -> u16 {
        let x = if x < 0 { -1 - x } else { x };
        let y = y - self.pad;
        if x >= self.profile.width() as i64 || y < 0 || y >= self.profile.height() as i64 {
            return 0;
        }
        self.profile.coverage()[y as usize * self.profile.width() as usize + x as usize]
    }
}

/// The binary pattern of a neighbourhood's 9 stored coverages (row by row from the top left,
/// as [`DomainCoverage::raw_neighbourhood`] reads them) where each is 0 or [`COVERAGE_ONE`]:
/// bit `k` set where pixel `k` is solid. Thresholded profiles are all such pixels.
///
/// Without a branch per pixel: on noise whether a pixel is solid is a coin toss, and a branch
/// on it was mispredicted about half the time (the detection and the corner pre-test read the
/// pattern of every site).
#[inline(always)]
pub(super) fn binary_pattern(raw: &[u16; 9]) -> Option<u16> {
    let (mut pattern, mut binary) = (0u16, true);
    for (k, &c) in raw.iter().enumerate() {
        pattern |= u16::from(c == COVERAGE_ONE) << k;
        binary &= (c == 0) | (c == COVERAGE_ONE);
    }
    binary.then_some(pattern)
}

/// Columns per block of [`SiteRows`]' index into a row.
const ROW_BLOCK: usize = 16;

/// Sites per texel from which [`SiteRows`] keeps a grid of site ids: along dense edges (noise,
/// text) a lookup then reads the window's pixels, no search; below, the grid would cost more
/// memory and filling than the lookups it saves.
const GRID_SITES_PER_TEXEL: f64 = 0.25;

/// No site at a pixel of [`SiteRows`]' grid.
const NO_SITE_HERE: u32 = u32::MAX;

/// The sites of each pixel row, for lookups around a pixel: where sites are sparse an index
/// into each row, without a `width × height` grid; where they are dense, that grid.
#[derive(Default)]
pub(super) struct SiteRows {
    /// Where sites are dense, every pixel's site id ([`NO_SITE_HERE`]: none), row-major; the
    /// index below is then left empty.
    grid: Vec<u32>,
    width: usize,
    /// `start[y]..start[y + 1]` are the ids of row y's sites (sites are numbered in row order,
    /// columns ascending).
    start: Vec<u32>,
    /// Every site's pixel column, by id.
    column: Vec<u32>,
    /// Per row, for each block of [`ROW_BLOCK`] columns (and one past the last), the first id
    /// of the row at or right of the block's first column: a lookup searches one block, not
    /// the whole row (a row of noise holds a site in most pixels).
    block_start: Vec<u32>,
    blocks: usize,
    /// The grid was given back ([`Self::release_grid`]): lookups would find no site.
    released: bool,
}

impl SiteRows {
    /// Gives back the grid of site ids (4 bytes a texel, where sites are dense) once the
    /// lookups are done: the rest of the bake does not read it, and a map of dense sites needs
    /// its memory most. No lookup may follow before the next [`Self::rebuild`].
    pub fn release_grid(&mut self) {
        self.released = !self.grid.is_empty();
        self.grid = Vec::new();
    }

    /// Whether the lookups read the grid of site ids (sites are dense).
    pub fn has_grid(&self) -> bool {
        !self.grid.is_empty()
    }

    /// The ids of the sites of pixel rows `rows` (clipped to the domain), one range: sites are
    /// numbered in row order.
    pub fn ids_of_rows(&self, rows: std::ops::Range<usize>) -> std::ops::Range<usize> {
        let last = self.start.len() - 1;
        self.start[rows.start.min(last)] as usize..self.start[rows.end.min(last)] as usize
    }

    /// Indexes `sites` (in row order, columns ascending within a row) of a grid `width ×
    /// height`.
    pub fn rebuild(&mut self, sites: &[EdgeSite], width: usize, height: usize) {
        let grid = sites.len() as f64 >= GRID_SITES_PER_TEXEL * (width * height) as f64;
        self.rebuild_with(sites, width, height, grid);
    }

    /// [`Self::rebuild`], with the grid of site ids or with the index into each row.
    pub(super) fn rebuild_with(&mut self, sites: &[EdgeSite], width: usize, height: usize, grid: bool) {
        self.released = false;
        self.start.clear();
        self.start.resize(height + 1, 0);
        for site in sites {
            self.start[site.pixel.1 as usize + 1] += 1;
        }
        for y in 0..height {
            self.start[y + 1] += self.start[y];
        }
        self.width = width;
        self.grid.clear();
        self.column.clear();
        self.block_start.clear();
        if grid {
            self.grid.resize(width * height, NO_SITE_HERE);
            let start = &self.start;
            self.grid.par_chunks_mut(width.max(1)).enumerate().for_each(|(y, row)| {
                for id in start[y]..start[y + 1] {
                    row[sites[id as usize].pixel.0 as usize] = id;
                }
            });
            return;
        }
        self.column.extend(sites.iter().map(|site| u32::from(site.pixel.0)));
        self.blocks = width.div_ceil(ROW_BLOCK) + 1;
        self.block_start.resize(height * self.blocks, 0);
        let (start, column) = (&self.start, &self.column);
        self.block_start.par_chunks_mut(self.blocks).enumerate().for_each(|(y, blocks)| {
            let (mut id, end) = (start[y] as usize, start[y + 1] as usize);
            for (block, first) in blocks.iter_mut().enumerate() {
                while id < end && (column[id] as usize) < block * ROW_BLOCK {
                    id += 1;
                }
                *first = id as u32;
            }
        });
    }

    /// Calls `found(id)` for every site within `reach` pixels of pixel (x, y) in both axes
    /// (itself included), rows in order, columns ascending.
    #[inline]
    pub fn for_each_around(&self, x: usize, y: usize, reach: usize, mut found: impl FnMut(u32)) {
        debug_assert!(!self.released, "a site lookup after the grid was given back");
        let rows = self.start.len() - 1;
        for row in y.saturating_sub(reach)..(y + reach + 1).min(rows) {
            self.for_each_in_row(row, x, reach, &mut found);
        }
    }

    /// Calls `found(id)` for every site exactly `reach` pixels from pixel (x, y) in the farther
    /// axis (the ring around [`Self::for_each_around`]'s window one smaller), rows in order,
    /// columns ascending.
    #[inline]
    pub fn for_each_on_ring(&self, x: usize, y: usize, reach: usize, mut found: impl FnMut(u32)) {
        debug_assert!(!self.released, "a site lookup after the grid was given back");
        let rows = self.start.len() - 1;
        for row in y.saturating_sub(reach)..(y + reach + 1).min(rows) {
            if row + reach == y || row == y + reach {
                self.for_each_in_row(row, x, reach, &mut found);
                continue;
            }
            if x >= reach {
                self.for_each_in_row(row, x - reach, 0, &mut found);
            }
            if x + reach < self.width {
                self.for_each_in_row(row, x + reach, 0, &mut found);
            }
        }
    }

    /// The sites of pixel row `row` within `reach` columns of column `x`, columns ascending.
    #[inline(always)]
    fn for_each_in_row(&self, row: usize, x: usize, reach: usize, found: &mut impl FnMut(u32)) {
        if !self.grid.is_empty() {
            let columns = x.saturating_sub(reach)..(x + reach + 1).min(self.width);
            for &id in &self.grid[row * self.width..][columns] {
                if id != NO_SITE_HERE {
                    found(id);
                }
            }
            return;
        }
        let (x0, x1) = (x.saturating_sub(reach) as u32, (x + reach) as u32);
        let end = self.start[row + 1] as usize;
        let block = (x0 as usize / ROW_BLOCK).min(self.blocks - 1);
        let blocks = &self.block_start[row * self.blocks..(row + 1) * self.blocks];
        let begin = blocks[block] as usize;
        let block_end = blocks.get(block + 1).map_or(end, |&next| next as usize);
        let first = begin + self.column[begin..block_end].partition_point(|&c| c < x0);
        for id in first..end {
            if self.column[id] > x1 {
                break;
            }
            found(id as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid of site ids and the index into each row find the same sites around every
    /// pixel, in the same order, on noise (where the bake keeps the grid) and on a vase.
    #[test]
    fn the_grid_and_the_row_index_find_the_same_sites() {
        let noise = crate::bake::reference::profile_of_shapes(48, 40, &[(24.0, 20.0, 22.0, 3)], 3);
        for profile in [noise, crate::demo::vase(64, 64).unwrap()] {
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let (width, height) = (profile.width() as usize + 2, profile.height() as usize + 4);
            let sites = coverage.find_sites(width, height);
            let (mut grid, mut index) = (SiteRows::default(), SiteRows::default());
            grid.rebuild_with(&sites, width, height, true);
            index.rebuild_with(&sites, width, height, false);
            assert!(!grid.grid.is_empty() && index.grid.is_empty());
            for y in 0..height {
                for x in 0..width {
                    for reach in [1, 2, 3] {
                        let (mut from_grid, mut from_index) = (Vec::new(), Vec::new());
                        grid.for_each_around(x, y, reach, |id| from_grid.push(id));
                        index.for_each_around(x, y, reach, |id| from_index.push(id));
                        assert_eq!(from_grid, from_index, "pixel ({x}, {y}), reach {reach}");
                        // The ring is the window less the window one smaller, in the same order.
                        let mut inner = Vec::new();
                        grid.for_each_around(x, y, reach - 1, |id| inner.push(id));
                        let ring: Vec<u32> =
                            from_grid.iter().copied().filter(|id| !inner.contains(id)).collect();
                        for rows in [&grid, &index] {
                            let mut on_ring = Vec::new();
                            rows.for_each_on_ring(x, y, reach, |id| on_ring.push(id));
                            assert_eq!(on_ring, ring, "ring at pixel ({x}, {y}), reach {reach}");
                        }
                    }
                }
            }
        }
    }
}
