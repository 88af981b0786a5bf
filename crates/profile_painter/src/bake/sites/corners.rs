//! Corner sites: where two sites near a site turn by more than 60° and their edge lines cross
//! where the corner model predicts the pixels' coverage, the site becomes the corner.

use rayon::prelude::*;

use super::{DomainCoverage, EdgeSite, SiteRows};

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
    pub(in super::super) fn sharpen_corners(&self, sites: &mut [EdgeSite], rows: &SiteRows) {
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
