//! Edge sites of the anti-aliased distance bake: the pixels the profile's edge crosses, each
//! with the straight piece of edge it holds (Gustavson & Strand's `edgedf` from the coverage),
//! and the normal refinement that makes barely-touched pixels accurate.

use rayon::prelude::*;

use super::build::Build;
use crate::profile::{COVERAGE_ONE, Profile, SOLID_THRESHOLD};

/// Half the length of a site's edge segment, in texels.
pub(super) const SEGMENT_HALF_LENGTH: f32 = 0.5;

/// Most sites gathered around a site to refine its normal (a 7 × 7 window holds about 20 on
/// an edge; a window full of sites, 49).
const NORMAL_CANDIDATES: usize = 64;

/// Pixels per run checked at once when skipping uniform parts of a row.
const SKIP_RUN: usize = 32;

/// One edge site: a segment one texel long through `foot`, across its outward unit normal
/// (texel space, y down), in pixel `pixel`.
#[derive(Clone, Copy, Debug)]
pub(super) struct EdgeSite {
    pub foot: [f32; 2],
    pub normal: [f32; 2],
    pub pixel: (u32, u32),
    /// A corner site ([`DomainCoverage::sharpen_corners`]): `foot` is the corner and the edge
    /// runs from it to these two points (the neighbouring sites' feet on either edge) instead of
    /// along one segment.
    pub arms: Option<[[f32; 2]; 2]>,
}

/// Neighbouring sites whose normals turn by more than 60° (cos < ½) meet at a corner.
const CORNER_COS: f32 = 0.5;

/// Above cos 30° (rounded up, so float error never skips a corner): normals all this close to
/// one normal turn by less than 60° pairwise.
const NO_CORNER_COS: f32 = 0.867;

/// Sharp corners: the per-pixel straight-edge model rounds a corner inside a pixel (a 57° rim
/// by half a texel). Where two sites within two pixels of a site turn by more than 60°, their
/// edge lines cross within 1.5 texels of the site, and that corner predicts the site pixel's
/// own coverage, the site becomes the corner: its foot is the crossing and its edge two arms
/// back to those sites' feet, so the distance field keeps the corner sharp. The coverage test
/// keeps curves (and unrelated pieces of edge) as they were.
/// A crossing is only taken when the corner model predicts the coverage of the site's pixel
/// and its 8 neighbours to within this (so two unrelated pieces of edge never make a corner).
const CORNER_COVERAGE_TOLERANCE: f32 = 0.06;

/// Most vertices of a unit pixel clipped by two half-planes: a cut keeps the vertices inside
/// (on the line counts as inside) and adds its two crossings.
const CLIPPED_VERTICES: usize = 8;

/// A convex polygon of at most [`CLIPPED_VERTICES`] vertices, in fixed memory (the corner test
/// clips nine pixels per candidate corner: no allocation per clip).
#[derive(Clone, Copy)]
struct Polygon {
    vertices: [[f32; 2]; CLIPPED_VERTICES],
    count: usize,
}

impl Polygon {
    fn push(&mut self, vertex: [f32; 2]) {
        self.vertices[self.count] = vertex;
        self.count += 1;
    }
}

/// Area of the unit pixel with lower corner `origin` inside both half-planes `n·x ≤ c`.
fn clipped_pixel_area(origin: [f32; 2], planes: &[([f32; 2], f32); 2]) -> f32 {
    let mut polygon = Polygon { vertices: [[0.0; 2]; CLIPPED_VERTICES], count: 0 };
    for corner in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
        polygon.push([origin[0] + corner[0], origin[1] + corner[1]]);
    }
    for &(n, c) in planes {
        let mut clipped = Polygon { vertices: [[0.0; 2]; CLIPPED_VERTICES], count: 0 };
        let vertices = &polygon.vertices[..polygon.count];
        for k in 0..vertices.len() {
            let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
            let (da, db) = (n[0] * a[0] + n[1] * a[1] - c, n[0] * b[0] + n[1] * b[1] - c);
            if da <= 0.0 {
                clipped.push(a);
            }
            if (da < 0.0) != (db < 0.0) && da != db {
                let t = da / (da - db);
                clipped.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        polygon = clipped;
        if polygon.count == 0 {
            return 0.0;
        }
    }
    let vertices = &polygon.vertices[..polygon.count];
    let mut twice_area = 0.0;
    for k in 0..vertices.len() {
        let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
        twice_area += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * twice_area.abs()
}

impl DomainCoverage<'_> {
    /// Turns the sites at sharp corners into corner sites, in place (every site reads its
    /// neighbours as they were: the corners are found first, then written).
    pub(super) fn sharpen_corners(&self, sites: &mut [EdgeSite], rows: &SiteRows) {
        let all = &*sites;
        let corners: Vec<(usize, EdgeSite)> = all
            .par_iter()
            .enumerate()
            .filter_map(|(id, site)| {
                let corner = self.corner_of(site, all, rows);
                corner.arms.is_some().then_some((id, corner))
            })
            .collect();
        for (id, corner) in corners {
            sites[id] = corner;
        }
    }

    /// `site` as a corner site where it lies at a sharp corner, else itself.
    fn corner_of(&self, site: &EdgeSite, sites: &[EdgeSite], rows: &SiteRows) -> EdgeSite {
        // Sites up to two pixels away: right next to a corner the sites see both edges and
        // their normals are blends; two pixels out they are clean.
        let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
        let mut around = [0u32; 24];
        let mut count = 0;
        rows.for_each_around(x, y, 2, |id| {
            if sites[id as usize].pixel != site.pixel && count < around.len() {
                around[count] = id;
                count += 1;
            }
        });
        let around = &around[..count];
        // Normals all within 30° of this site's turn by less than 60° pairwise: no pair
        // can make a corner (the common case along smooth edges, tested in one pass).
        let n = site.normal;
        if around.iter().all(|&id| {
            let m = sites[id as usize].normal;
            n[0] * m[0] + n[1] * m[1] > NO_CORNER_COS
        }) {
            return *site;
        }
        // Among pairs turning by more than 60°, the one farthest out (the cleanest
        // normals), then the sharpest turn: the first such pair in `around`'s order.
        let best = sharpest_farthest_pair(around, |id| {
            let other = &sites[id as usize];
            let reach = (other.pixel.0 as i64 - x as i64).abs().max((other.pixel.1 as i64 - y as i64).abs());
            (other.normal, reach as u32)
        });
        let Some((a, b)) = best else { return *site };
        let (sa, sb) = (&sites[a as usize], &sites[b as usize]);
        let (na, nb) = (sa.normal, sb.normal);
        let det = na[0] * nb[1] - na[1] * nb[0];
        if det.abs() < 0.3 {
            return *site; // nearly parallel or opposite (a thin line): no corner
        }
        let ca = na[0] * sa.foot[0] + na[1] * sa.foot[1];
        let cb = nb[0] * sb.foot[0] + nb[1] * sb.foot[1];
        let corner = [(ca * nb[1] - cb * na[1]) / det, (na[0] * cb - nb[0] * ca) / det];
        let centre = [site.pixel.0 as f32 + 0.5, site.pixel.1 as f32 + 0.5];
        if (corner[0] - centre[0]).abs() > 0.75 || (corner[1] - centre[1]).abs() > 0.75 {
            return *site;
        }
        // Convex when B's foot lies inside A's half-plane: the solid is the intersection
        // of the two half-planes; concave: their union.
        let convex = na[0] * sb.foot[0] + na[1] * sb.foot[1] < ca;
        // The corner model must predict the coverage of the site's pixel and of its 8
        // neighbours: a true corner between straight edges does, a chance crossing of
        // two unrelated pieces of edge (curved or soft blobs) does not.
        let predicted = |x: i64, y: i64| {
            let origin = [x as f32, y as f32];
            if convex {
                clipped_pixel_area(origin, &[(na, ca), (nb, cb)])
            } else {
                1.0 - clipped_pixel_area(origin, &[([-na[0], -na[1]], -ca), ([-nb[0], -nb[1]], -cb)])
            }
        };
        let (px, py) = (site.pixel.0 as i64, site.pixel.1 as i64);
        for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
            if (predicted(px + dx, py + dy) - self.at(px + dx, py + dy)).abs() > CORNER_COVERAGE_TOLERANCE {
                return *site;
            }
        }
        let bisector = [na[0] + nb[0], na[1] + nb[1]];
        let length = bisector[0].hypot(bisector[1]);
        let normal = if length > 1e-6 { [bisector[0] / length, bisector[1] / length] } else { site.normal };
        EdgeSite { foot: corner, normal, pixel: site.pixel, arms: Some([sa.foot, sb.foot]) }
    }
}

/// Of the pairs of `around` (by `of(id)`: normal and reach, 1 or 2 pixels) whose normals turn
/// by more than 60°, the one with the largest sum of reaches, then the sharpest turn; the first
/// in the list's order (a before b, b after a) among equals. The sums are tried from the
/// largest down, each over the list's own normals in fixed-length lanes (no lookups, no branch
/// per pair).
fn sharpest_farthest_pair(around: &[u32], of: impl Fn(u32) -> ([f32; 2], u32)) -> Option<(u32, u32)> {
    // As few lanes as hold the list (near a smooth edge, a dozen sites or so).
    match around.len() {
        0..=8 => sharpest_farthest_pair_in::<8>(around, of),
        9..=16 => sharpest_farthest_pair_in::<16>(around, of),
        _ => sharpest_farthest_pair_in::<24>(around, of),
    }
}

/// [`sharpest_farthest_pair`] over `LANES` lanes (at least `around.len()`).
#[inline(always)]
fn sharpest_farthest_pair_in<const LANES: usize>(
    around: &[u32],
    of: impl Fn(u32) -> ([f32; 2], u32),
) -> Option<(u32, u32)> {
    // Normals by coordinate; lanes past the list have a reach no sum matches.
    let (mut normal_x, mut normal_y) = ([0.0f32; LANES], [0.0f32; LANES]);
    let mut reaches = [i32::MIN / 2; LANES];
    for (k, &id) in around.iter().enumerate() {
        let (normal, reach) = of(id);
        (normal_x[k], normal_y[k], reaches[k]) = (normal[0], normal[1], reach as i32);
    }
    let order: [i32; LANES] = std::array::from_fn(|k| k as i32);
    for sum in (2..=4).rev() {
        // Per first site a, the sharpest turn with any later b, and only where it beats the
        // best so far, the first such b.
        let mut best: Option<(usize, usize)> = None;
        let mut best_turn = f32::NEG_INFINITY;
        for a in 0..around.len() {
            let (ax, ay, partner_reach) = (normal_x[a], normal_y[a], sum - reaches[a]);
            let mut turns = [f32::NEG_INFINITY; LANES];
            for b in 0..LANES {
                let cos = ax * normal_x[b] + ay * normal_y[b];
                let valid = (order[b] > a as i32) & (reaches[b] == partner_reach) & (cos < CORNER_COS);
                turns[b] = if valid { -cos } else { f32::NEG_INFINITY };
            }
            let row_best = turns.iter().fold(f32::NEG_INFINITY, |m, &t| if t > m { t } else { m });
            if row_best > best_turn {
                best_turn = row_best;
                best = turns.iter().position(|&t| t == row_best).map(|b| (a, b));
            }
        }
        if let Some((a, b)) = best {
            return Some((around[a], around[b]));
        }
    }
    None
}

/// Coverage in [0, 1] of the padded domain, with the axis mirror and empty space beyond.
pub(super) struct DomainCoverage<'a> {
    pub profile: &'a Profile,
    pub pad: i64,
}

/// Whether the [`SKIP_RUN`] pixels of `row` from `x` on all hold `value` (no row: the padding,
/// all 0). Without early exits, so that the test vectorizes; a function that always inlines (as
/// a closure or through `Option::map_or` the compiler left it a call).
#[inline(always)]
fn run_is_uniform(row: Option<&[u16]>, x: usize, value: u16) -> bool {
    match row {
        Some(row) => row[x..x + SKIP_RUN].iter().fold(0, |any, &c| any | (c ^ value)) == 0,
        None => value == 0,
    }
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

    /// Calls `found(x)` for every edge site of domain row `y` with x < `x_end`.
    pub fn for_each_site_in_row(&self, y: i64, x_end: i64, mut found: impl FnMut(i64)) {
        let w = self.profile.width() as usize;
        let row = |y: i64| {
            let j = y - self.pad;
            (j >= 0 && j < self.profile.height() as i64)
                .then(|| &self.profile.coverage()[j as usize * w..(j as usize + 1) * w])
        };
        let (above, here, below) = (row(y - 1), row(y), row(y + 1));
        let mut x = 0usize;
        let x_end = x_end as usize;
        while x < x_end {
            // Skip a run whose pixels and 4-neighbours are all empty or all full.
            if x > 0
                && x + SKIP_RUN < w
                && let Some(here) = here
            {
                let value = here[x];
                let uniform = |r: Option<&[u16]>| run_is_uniform(r, x, value);
                if (value == 0 || value == COVERAGE_ONE) && here[x - 1] == value {
                    if here[x + SKIP_RUN] == value && uniform(Some(here)) && uniform(above) && uniform(below)
                    {
                        x += SKIP_RUN;
                        continue;
                    }
                    // Not the whole run: skip the pixels before the first one that differs in
                    // any of the three rows (their 4-neighbours all equal theirs), less the last
                    // (its right neighbour differs).
                    let differs = |r: Option<&[u16]>, k: usize| match r {
                        Some(r) => r[x + k] != value,
                        None => value != 0,
                    };
                    let uniform_length = (0..SKIP_RUN)
                        .position(|k| differs(Some(here), k) || differs(above, k) || differs(below, k))
                        .unwrap_or(SKIP_RUN);
                    if uniform_length >= 2 {
                        x += uniform_length - 1;
                        continue;
                    }
                }
            }
            if self.is_site_in_rows(x, above, here, below) {
                found(x as i64);
            }
            x += 1;
        }
    }

    /// A pixel is an edge site when the edge crosses it or its border: a fractional pixel with
    /// a 4-neighbour on the other side of the coverage-½ threshold (flat fractional regions, a
    /// uniform 60 % ink say, are not edges), or a full pixel next to an empty one and vice versa
    /// (hard edges). Left of column 0 is the axis mirror (the pixel itself); outside the
    /// profile is empty.
    fn is_site_in_rows(
        &self,
        x: usize,
        above: Option<&[u16]>,
        here: Option<&[u16]>,
        below: Option<&[u16]>,
    ) -> bool {
        let at = |r: Option<&[u16]>, x: usize| r.and_then(|r| r.get(x).copied()).unwrap_or(0);
        let c = at(here, x);
        let left = if x == 0 { c } else { at(here, x - 1) };
        let neighbours = [left, at(here, x + 1), at(above, x), at(below, x)];
        match c {
            0 => neighbours.contains(&COVERAGE_ONE),
            COVERAGE_ONE => neighbours.contains(&0),
            _ => {
                let solid = c >= SOLID_THRESHOLD;
                neighbours.iter().any(|&n| (n >= SOLID_THRESHOLD) != solid)
            }
        }
    }

    pub fn site(&self, x: i64, y: i64) -> EdgeSite {
        let c = |dx: i64, dy: i64| self.at(x + dx, y + dy);
        let s2 = std::f32::consts::SQRT_2;
        let gx = (c(1, -1) + s2 * c(1, 0) + c(1, 1)) - (c(-1, -1) + s2 * c(-1, 0) + c(-1, 1));
        let gy = (c(-1, 1) + s2 * c(0, 1) + c(1, 1)) - (c(-1, -1) + s2 * c(0, -1) + c(1, -1));
        let length = (gx * gx + gy * gy).sqrt();
        let coverage = c(0, 0);
        let centre = [x as f32 + 0.5, y as f32 + 0.5];
        let pixel = (x as u32, y as u32);
        if length < 1e-6 {
            // A symmetric neighbourhood has no coverage gradient: a line one pixel thick, a lone
            // pixel, a checkerboard. The edge then lies on the border with a 4-neighbour on the
            // other side of the threshold.
            let solid = self.raw(x, y) >= SOLID_THRESHOLD;
            let border = [(0i64, -1i64), (0, 1), (1, 0), (-1, 0)]
                .into_iter()
                .find(|&(dx, dy)| (self.raw(x + dx, y + dy) >= SOLID_THRESHOLD) != solid);
            return match border {
                Some((dx, dy)) => {
                    let towards = [dx as f32, dy as f32];
                    // Outward runs from solid to empty: towards the border from a solid pixel.
                    let normal = if solid { towards } else { [-towards[0], -towards[1]] };
                    EdgeSite {
                        foot: [centre[0] + 0.5 * towards[0], centre[1] + 0.5 * towards[1]],
                        normal,
                        pixel,
                        arms: None,
                    }
                }
                None => EdgeSite { foot: centre, normal: [1.0, 0.0], pixel, arms: None },
            };
        }
        // Coverage grows into the solid, so the outward normal is against its gradient.
        let normal = [-gx / length, -gy / length];
        let offset = edge_offset(normal, coverage);
        EdgeSite {
            foot: [centre[0] - offset * normal[0], centre[1] - offset * normal[1]],
            normal,
            pixel,
            arms: None,
        }
    }
}

/// Signed distance (texels) from a pixel's centre to a straight edge with unit normal `normal`
/// crossing the pixel so that it covers `coverage` of it; positive when the centre is outside.
pub fn edge_offset(normal: [f32; 2], coverage: f32) -> f32 {
    let (mut gx, mut gy) = (normal[0].abs(), normal[1].abs());
    if gx < gy {
        std::mem::swap(&mut gx, &mut gy);
    }
    if gy < 1e-6 {
        return 0.5 - coverage;
    }
    let a1 = 0.5 * gy / gx;
    if coverage < a1 {
        0.5 * (gx + gy) - (2.0 * gx * gy * coverage).sqrt()
    } else if coverage < 1.0 - a1 {
        (0.5 - coverage) * gx
    } else {
        -0.5 * (gx + gy) + (2.0 * gx * gy * (1.0 - coverage)).sqrt()
    }
}

/// Lanes of the normal refinement's segment search.
const AROUND_LANES: usize = 8;

/// Up to [`NORMAL_CANDIDATES`] plain sites' segments (feet, tangents, pixel centres) in
/// separate arrays of [`AROUND_LANES`] lanes; entries past `count` up to a whole number of lanes
/// lie far away (`pad`).
#[derive(Default)]
struct AroundSegments {
    groups: [AroundGroup; NORMAL_CANDIDATES / AROUND_LANES],
    count: usize,
}

#[derive(Clone, Copy, Default)]
struct AroundGroup {
    foot_x: [f32; AROUND_LANES],
    foot_y: [f32; AROUND_LANES],
    tangent_x: [f32; AROUND_LANES],
    tangent_y: [f32; AROUND_LANES],
    pixel_x: [f32; AROUND_LANES],
    pixel_y: [f32; AROUND_LANES],
}

impl AroundSegments {
    /// Adds a site without corner arms (the refinement runs before corners are made); past
    /// [`NORMAL_CANDIDATES`] sites are left out.
    #[inline(always)]
    fn push(&mut self, site: &EdgeSite) {
        let k = self.count;
        if k < NORMAL_CANDIDATES {
            let (group, lane) = (&mut self.groups[k / AROUND_LANES], k % AROUND_LANES);
            (group.foot_x[lane], group.foot_y[lane]) = (site.foot[0], site.foot[1]);
            (group.tangent_x[lane], group.tangent_y[lane]) = (-site.normal[1], site.normal[0]);
            (group.pixel_x[lane], group.pixel_y[lane]) = (site.pixel.0 as f32, site.pixel.1 as f32);
            self.count += 1;
        }
    }

    /// Fills the lanes past the last site up to a whole number of lanes with far sites.
    #[inline(always)]
    fn pad(&mut self) {
        for k in self.count..self.count.next_multiple_of(AROUND_LANES) {
            let (group, lane) = (&mut self.groups[k / AROUND_LANES], k % AROUND_LANES);
            (group.foot_x[lane], group.foot_y[lane]) = (1e15, 1e15);
            (group.pixel_x[lane], group.pixel_y[lane]) = (-1e9, -1e9);
        }
    }

    /// The squared distance (texels²) from `p`, the centre of a pixel, to the nearest segment of
    /// the sites within 2 pixels of that pixel in both axes (each segment through its site's
    /// foot along the tangent, ± [`SEGMENT_HALF_LENGTH`]); +∞ if none.
    #[inline(always)]
    fn nearest_sq(&self, p: [f32; 2]) -> f32 {
        let (pixel_x, pixel_y) = (p[0] - 0.5, p[1] - 0.5);
        let mut best = [f32::INFINITY; AROUND_LANES];
        for g in &self.groups[..self.count.div_ceil(AROUND_LANES)] {
            for k in 0..AROUND_LANES {
                // `&`, not `&&`: no branch per lane.
                let within =
                    ((g.pixel_x[k] - pixel_x).abs() <= 2.0) & ((g.pixel_y[k] - pixel_y).abs() <= 2.0);
                let v = [p[0] - g.foot_x[k], p[1] - g.foot_y[k]];
                let (tx, ty) = (g.tangent_x[k], g.tangent_y[k]);
                let along = v[0] * tx + v[1] * ty;
                // `clamp` as comparisons (it carries NaN handling that does not vectorize).
                let along = if along > SEGMENT_HALF_LENGTH { SEGMENT_HALF_LENGTH } else { along };
                let along = if along < -SEGMENT_HALF_LENGTH { -SEGMENT_HALF_LENGTH } else { along };
                let foot = [g.foot_x[k] + along * tx, g.foot_y[k] + along * ty];
                let d = [p[0] - foot[0], p[1] - foot[1]];
                let distance_sq = d[0] * d[0] + d[1] * d[1];
                best[k] = if within & (distance_sq < best[k]) { distance_sq } else { best[k] };
            }
        }
        // Halving in a tree with plain comparisons: folded lane after lane through `f32::min`
        // (which carries NaN handling; the distances are never NaN) it was a chain of dependent
        // steps, four times per site.
        let mut width = AROUND_LANES;
        while width > 1 {
            width /= 2;
            for k in 0..width {
                best[k] = if best[k + width] < best[k] { best[k + width] } else { best[k] };
            }
        }
        best[0]
    }
}

/// Columns per block of [`SiteRows`]' index into a row.
const ROW_BLOCK: usize = 16;

/// The sites of each pixel row, for lookups around a pixel without a `width × height` grid.
#[derive(Default)]
pub(super) struct SiteRows {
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
}

impl SiteRows {
    /// Indexes `sites` (in row order, columns ascending within a row) of a grid `width ×
    /// height`.
    pub fn rebuild(&mut self, sites: &[EdgeSite], width: usize, height: usize) {
        self.start.clear();
        self.start.resize(height + 1, 0);
        for site in sites {
            self.start[site.pixel.1 as usize + 1] += 1;
        }
        for y in 0..height {
            self.start[y + 1] += self.start[y];
        }
        self.column.clear();
        self.column.extend(sites.iter().map(|site| site.pixel.0));
        self.blocks = width.div_ceil(ROW_BLOCK) + 1;
        self.block_start.clear();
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
        let rows = self.start.len() - 1;
        for row in y.saturating_sub(reach)..(y + reach + 1).min(rows) {
            self.for_each_in_row(row, x, reach, &mut found);
        }
    }

    /// The sites of pixel row `row` within `reach` columns of column `x`, columns ascending.
    #[inline(always)]
    fn for_each_in_row(&self, row: usize, x: usize, reach: usize, found: &mut impl FnMut(u32)) {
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

impl DomainCoverage<'_> {
    /// Every edge site of a `width × height` domain, in row order, in a list of exactly their
    /// number: each band of rows first lists its sites' pixels (4 bytes each), then every site
    /// is made in its place (lists of sites grown by doubling and merged held up to three
    /// times the sites' memory).
    pub fn find_sites(&self, width: usize, height: usize) -> Vec<EdgeSite> {
        const BAND: usize = 16;
        let (pad, profile_height) = (self.pad as usize, self.profile.height() as usize);
        let x_end = (self.profile.width() as i64 + 1).min(width as i64);
        // A domain is at most 32 768 × 49 152 pixels (MAX_SIDE and MAX_PAD_TEXELS).
        assert!(width <= 1 << 16 && height <= 1 << 16, "domain {width}×{height}");
        let pixels: Vec<Vec<(u16, u16)>> = (0..height.div_ceil(BAND))
            .into_par_iter()
            .map(|band| {
                let mut pixels = Vec::new();
                // Only rows touching the profile can hold sites.
                for y in (band * BAND..((band + 1) * BAND).min(height))
                    .filter(|&y| y + 1 >= pad && y <= pad + profile_height)
                {
                    self.for_each_site_in_row(y as i64, x_end, |x| pixels.push((x as u16, y as u16)));
                }
                pixels
            })
            .collect();
        let placeholder = EdgeSite { foot: [0.0; 2], normal: [1.0, 0.0], pixel: (0, 0), arms: None };
        let mut sites = vec![placeholder; pixels.iter().map(Vec::len).sum()];
        let mut parts = Vec::with_capacity(pixels.len());
        let mut rest = &mut sites[..];
        for band in &pixels {
            let (part, after) = rest.split_at_mut(band.len());
            parts.push(part);
            rest = after;
        }
        parts.into_par_iter().zip(&pixels).for_each(|(part, band)| {
            for (site, &(x, y)) in part.iter_mut().zip(band) {
                *site = self.site(i64::from(x), i64::from(y));
            }
        });
        sites
    }

    /// Re-estimates every site's normal from the distance to the segments around it: the
    /// coverage gradient is a poor normal where a pixel is barely touched, while that first
    /// distance estimate is smooth. On x86-64 CPUs with AVX2 each site's search runs compiled
    /// for it (8 lanes a vector instead of 4), the same operations in the same order.
    #[allow(unsafe_code)]
    pub fn refine_normals(&self, sites: &mut [EdgeSite], rows: &SiteRows, width: usize, height: usize) {
        let build = Build::for_this_cpu();
        let all = &*sites;
        // Only the new feet and normals are held beside the sites (every site reads its
        // neighbours' first estimates), then written over them.
        let refined: Vec<([f32; 2], [f32; 2])> = all
            .par_iter()
            .map_init(AroundSegments::default, |around, site| {
                let refined = match build {
                    Build::Portable => self.refined_site(around, site, all, rows, [width, height]),
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `Build::Avx2` is chosen only where the CPU has AVX2.
                    Build::Avx2 => unsafe {
                        self.refined_site_avx2(around, site, all, rows, [width, height])
                    },
                };
                (refined.foot, refined.normal)
            })
            .collect();
        sites
            .par_iter_mut()
            .zip(refined)
            .for_each(|(site, (foot, normal))| (site.foot, site.normal) = (foot, normal));
    }

    /// [`Self::refined_site`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn refined_site_avx2(
        &self,
        around: &mut AroundSegments,
        site: &EdgeSite,
        sites: &[EdgeSite],
        rows: &SiteRows,
        size: [usize; 2],
    ) -> EdgeSite {
        self.refined_site(around, site, sites, rows, size)
    }

    /// The first distance estimate at pixel (px, py): to the nearest of the segments
    /// `around`, negative inside (a method, not a closure, so that it inlines into the AVX2
    /// build).
    #[inline(always)]
    fn local_signed(&self, around: &AroundSegments, px: usize, py: usize) -> f32 {
        let best = around.nearest_sq([px as f32 + 0.5, py as f32 + 0.5]);
        let solid = self.raw(px as i64, py as i64) >= SOLID_THRESHOLD;
        if solid { -best.sqrt() } else { best.sqrt() }
    }

    /// `site` with its normal re-estimated ([`Self::refine_normals`]), `around` being scratch
    /// memory and `[width, height]` the domain's size.
    #[inline(always)]
    fn refined_site(
        &self,
        around: &mut AroundSegments,
        site: &EdgeSite,
        sites: &[EdgeSite],
        rows: &SiteRows,
        [width, height]: [usize; 2],
    ) -> EdgeSite {
        let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
        let (x0, x1) = (x.saturating_sub(1), (x + 1).min(width - 1));
        let (y0, y1) = (y.saturating_sub(1), (y + 1).min(height - 1));
        // The sites within 2 pixels (in both axes) of each of the four pixels around,
        // gathered once (all lie within 3 pixels of this one), their segments in
        // separate arrays so each pixel's search runs over whole lanes (it vectorizes).
        around.count = 0;
        rows.for_each_around(x, y, 3, |id| around.push(&sites[id as usize]));
        around.pad();
        let around = &*around;
        let local_signed = |px: usize, py: usize| self.local_signed(around, px, py);
        let gx = (local_signed(x1, y) - local_signed(x0, y)) / (x1 - x0).max(1) as f32;
        let gy = (local_signed(x, y1) - local_signed(x, y0)) / (y1 - y0).max(1) as f32;
        let length = gx.hypot(gy);
        if length.is_nan() || length <= 1e-3 {
            return *site;
        }
        let normal = [gx / length, gy / length];
        let offset = edge_offset(normal, self.at(x as i64, y as i64));
        let centre = [x as f32 + 0.5, y as f32 + 0.5];
        EdgeSite {
            foot: [centre[0] - offset * normal[0], centre[1] - offset * normal[1]],
            normal,
            pixel: site.pixel,
            arms: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The normal refinement compiled for AVX2 gives every site of a vase the same foot and
    /// normal, bit for bit, as the build for any CPU.
    #[test]
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn refinement_for_avx2_matches_refinement_for_any_cpu() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("this CPU has no AVX2: only the build for any CPU runs here");
            return;
        }
        let profile = crate::demo::vase(256, 256).unwrap();
        let coverage = DomainCoverage { profile: &profile, pad: 3 };
        let (width, height) = (259, 262);
        let sites = coverage.find_sites(width, height);
        let mut rows = SiteRows::default();
        rows.rebuild(&sites, width, height);
        let mut around = AroundSegments::default();
        let bits = |site: EdgeSite| [site.foot, site.normal].map(|v| v.map(f32::to_bits));
        assert!(sites.len() > 500);
        for site in &sites {
            let portable = coverage.refined_site(&mut around, site, &sites, &rows, [width, height]);
            // SAFETY: the CPU has AVX2, checked above.
            let avx2 =
                unsafe { coverage.refined_site_avx2(&mut around, site, &sites, &rows, [width, height]) };
            assert_eq!(bits(portable), bits(avx2), "site at {:?}", site.pixel);
        }
    }
}
