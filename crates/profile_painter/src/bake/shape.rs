//! The shape map: signed distance to the profile's edge with sub-texel accuracy from the
//! anti-aliased coverage, its unit gradient, and the binary shape.
//!
//! Method (an anti-aliased EDT in the spirit of Gustavson & Strand 2011, made separable):
//! 1. Edge sites: every pixel with fractional coverage, and every full pixel touching an empty
//!    one (and vice versa). For each, the coverage gradient (3 × 3, √2-weighted) gives the edge
//!    normal, and the coverage gives the edge's offset from the pixel centre exactly for a
//!    straight edge (Gustavson's `edgedf`): the site is a short edge segment.
//! 2. The exact feature transform ([`super::edt`]) finds every pixel's nearest site centre.
//! 3. Every pixel takes the nearest of the edge segments of its own and its 8 neighbours'
//!    nearest sites; the gradient is the unit vector from that foot point, so it is unit length
//!    by construction. The sign comes from the pixel's own solidity (negative inside).
//!
//! The axis (column 0's left edge) is not an edge: coverage is mirrored across it, so a solid
//! touching the axis continues through it, as the solid of revolution does.

use rayon::prelude::*;

use super::edt::{FeatureTransform, NO_SITE, feature_transform};
use crate::profile::{COVERAGE_ONE, Profile, SOLID_THRESHOLD};

/// Half the length of a site's edge segment, in texels.
const SEGMENT_HALF_LENGTH: f32 = 0.5;

/// Most steps taken along the edge from the nearest site centre towards the nearest segment.
const MAX_EDGE_WALK: usize = 8;

/// Options of the shape-map bake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ShapeBakeOptions {
    /// Empty texels added beyond the profile on the outer (right), top and bottom sides, so the
    /// distance field covers the space an extended or beveled solid reaches.
    pub pad_texels: u32,
}

/// Where a map's texels lie in object space (CONTRACT §1 units: the profile's width is 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapDomain {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Texels per object unit (the profile's width W).
    pub texels_per_unit: f32,
    /// Object y of the top edge of texel row 0.
    pub y_max: f32,
}

impl MapDomain {
    /// Object r of the centre of texel column `column`.
    pub fn r_at(&self, column: u32) -> f32 {
        (column as f32 + 0.5) / self.texels_per_unit
    }

    /// Object y of the centre of texel row `row` (rows from the top).
    pub fn y_at(&self, row: u32) -> f32 {
        self.y_max - (row as f32 + 0.5) / self.texels_per_unit
    }

    /// Largest radius covered, object units.
    pub fn r_max(&self) -> f32 {
        self.width as f32 / self.texels_per_unit
    }

    /// Lowest y covered, object units.
    pub fn y_min(&self) -> f32 {
        self.y_max - self.height as f32 / self.texels_per_unit
    }
}

/// The float shape map: per texel `[∂d/∂r, ∂d/∂y, d, shape]` with d the signed distance in
/// object units (negative inside), its unit gradient in object space (+y up), and shape 1 for a
/// solid texel, 0 otherwise. Rows from the top.
#[derive(Clone, Debug)]
pub struct ShapeMap {
    /// Where the texels lie.
    pub domain: MapDomain,
    /// Row-major texels.
    pub texels: Vec<[f32; 4]>,
}

impl ShapeMap {
    /// The texel at (column, row).
    pub fn texel(&self, column: u32, row: u32) -> [f32; 4] {
        self.texels[row as usize * self.domain.width as usize + column as usize]
    }
}

/// One edge site: a short segment with its outward unit normal (texel space, y down).
#[derive(Clone, Copy, Debug)]
struct EdgeSite {
    foot: [f32; 2],
    normal: [f32; 2],
    pixel: (u32, u32),
}

/// Coverage in [0, 1] of the padded domain, with the axis mirror and empty space beyond.
struct DomainCoverage<'a> {
    profile: &'a Profile,
    pad: i64,
}

impl DomainCoverage<'_> {
    fn at(&self, x: i64, y: i64) -> f32 {
        let x = if x < 0 { -1 - x } else { x };
        let y = y - self.pad;
        if x >= self.profile.width() as i64 || y < 0 || y >= self.profile.height() as i64 {
            return 0.0;
        }
        self.profile.coverage()[y as usize * self.profile.width() as usize + x as usize] as f32
            / COVERAGE_ONE as f32
    }

    fn raw(&self, x: i64, y: i64) -> u16 {
        let x = if x < 0 { -1 - x } else { x };
        let y = y - self.pad;
        if x >= self.profile.width() as i64 || y < 0 || y >= self.profile.height() as i64 {
            return 0;
        }
        self.profile.coverage()[y as usize * self.profile.width() as usize + x as usize]
    }

    /// Whether (x, y) is an edge site.
    fn is_site(&self, x: i64, y: i64) -> bool {
        let c = self.raw(x, y);
        match c {
            0 => [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|&(dx, dy)| self.raw(x + dx, y + dy) == COVERAGE_ONE),
            COVERAGE_ONE => {
                [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|&(dx, dy)| self.raw(x + dx, y + dy) == 0)
            }
            _ => true,
        }
    }

    fn site(&self, x: i64, y: i64) -> EdgeSite {
        let c = |dx: i64, dy: i64| self.at(x + dx, y + dy);
        let s2 = std::f32::consts::SQRT_2;
        let gx = (c(1, -1) + s2 * c(1, 0) + c(1, 1)) - (c(-1, -1) + s2 * c(-1, 0) + c(-1, 1));
        let gy = (c(-1, 1) + s2 * c(0, 1) + c(1, 1)) - (c(-1, -1) + s2 * c(0, -1) + c(1, -1));
        let length = (gx * gx + gy * gy).sqrt();
        let coverage = c(0, 0);
        let centre = [x as f32 + 0.5, y as f32 + 0.5];
        if length < 1e-6 {
            // No direction (an isolated fractional pixel): a point at the centre.
            return EdgeSite { foot: centre, normal: [1.0, 0.0], pixel: (x as u32, y as u32) };
        }
        // Coverage grows into the solid, so the outward normal is against its gradient.
        let normal = [-gx / length, -gy / length];
        let offset = edge_offset(normal, coverage);
        EdgeSite {
            foot: [centre[0] - offset * normal[0], centre[1] - offset * normal[1]],
            normal,
            pixel: (x as u32, y as u32),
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

/// Distance (texels) from `p` to a site's segment, and the foot point on it.
fn distance_to_site(p: [f32; 2], site: &EdgeSite) -> (f32, [f32; 2]) {
    let v = [p[0] - site.foot[0], p[1] - site.foot[1]];
    let tangent = [-site.normal[1], site.normal[0]];
    let along = (v[0] * tangent[0] + v[1] * tangent[1]).clamp(-SEGMENT_HALF_LENGTH, SEGMENT_HALF_LENGTH);
    let foot = [site.foot[0] + along * tangent[0], site.foot[1] + along * tangent[1]];
    let d = [p[0] - foot[0], p[1] - foot[1]];
    ((d[0] * d[0] + d[1] * d[1]).sqrt(), foot)
}

/// Bakes the float shape map of a profile.
pub fn bake_shape_map(profile: &Profile, options: ShapeBakeOptions) -> ShapeMap {
    let pad = options.pad_texels as usize;
    let width = profile.width() as usize + pad;
    let height = profile.height() as usize + 2 * pad;
    let coverage = DomainCoverage { profile, pad: pad as i64 };
    let domain = MapDomain {
        width: width as u32,
        height: height as u32,
        texels_per_unit: profile.width() as f32,
        y_max: (profile.height() as usize + pad) as f32 / profile.width() as f32,
    };

    // 1. Edge sites, found row by row in parallel, then numbered in row order.
    let rows: Vec<Vec<(u32, EdgeSite)>> = (0..height)
        .into_par_iter()
        .map(|y| {
            let y = y as i64;
            let mut sites = Vec::new();
            // Only rows touching the profile can hold sites.
            if y + 1 < pad as i64 || y > (pad + profile.height() as usize) as i64 {
                return sites;
            }
            for x in 0..(profile.width() as i64 + 1).min(width as i64) {
                if coverage.is_site(x, y) {
                    sites.push((x as u32, coverage.site(x, y)));
                }
            }
            sites
        })
        .collect();
    let mut site_ids = vec![NO_SITE; width * height];
    let mut sites = Vec::with_capacity(rows.iter().map(Vec::len).sum());
    let mut positions = Vec::with_capacity(sites.capacity());
    for (y, row) in rows.into_iter().enumerate() {
        for (x, site) in row {
            site_ids[y * width + x as usize] = sites.len() as u32;
            sites.push(site);
            positions.push((x as usize, y));
        }
    }

    // 2. Nearest site centre for every texel.
    let transform = feature_transform(&site_ids, width, height);
    drop(site_ids);

    // 2b. The coverage gradient is a poor normal where a pixel is barely touched; the first
    // distance estimate around each site is smooth and gives a far better one.
    let signed = |x: usize, y: usize| {
        let solid = coverage.raw(x as i64, y as i64) >= SOLID_THRESHOLD;
        let sign = if solid { -1.0 } else { 1.0 };
        nearest_edge(&transform, &sites, x, y, solid).map_or(0.0, |(d, _)| sign * d)
    };
    let refined: Vec<EdgeSite> = positions
        .par_iter()
        .zip(&sites)
        .map(|(&(x, y), site)| {
            let (x0, x1) = (x.saturating_sub(1), (x + 1).min(width - 1));
            let (y0, y1) = (y.saturating_sub(1), (y + 1).min(height - 1));
            let gx = (signed(x1, y) - signed(x0, y)) / (x1 - x0).max(1) as f32;
            let gy = (signed(x, y1) - signed(x, y0)) / (y1 - y0).max(1) as f32;
            let length = gx.hypot(gy);
            if !(length > 1e-3) {
                return *site;
            }
            let normal = [gx / length, gy / length];
            let offset = edge_offset(normal, coverage.at(x as i64, y as i64));
            let centre = [x as f32 + 0.5, y as f32 + 0.5];
            EdgeSite {
                foot: [centre[0] - offset * normal[0], centre[1] - offset * normal[1]],
                normal,
                pixel: site.pixel,
            }
        })
        .collect();
    let sites = refined;

    // 3. Sub-texel distance and gradient.
    let unit = 1.0 / profile.width() as f32;
    let far = (width as f32).hypot(height as f32) * 2.0 * unit;
    let mut texels = vec![[0.0f32; 4]; width * height];
    texels.par_chunks_mut(width).enumerate().for_each(|(y, row)| {
        for (x, texel) in row.iter_mut().enumerate() {
            let solid = coverage.raw(x as i64, y as i64) >= SOLID_THRESHOLD;
            let shape = if solid { 1.0 } else { 0.0 };
            let Some((distance, gradient)) = nearest_edge(&transform, &sites, x, y, solid) else {
                *texel = [1.0, 0.0, if solid { -far } else { far }, shape];
                continue;
            };
            let sign = if solid { -1.0 } else { 1.0 };
            // Object space has +y up: flip the texel-space y component.
            *texel = [gradient[0], -gradient[1], sign * distance * unit, shape];
        }
    });
    ShapeMap { domain, texels }
}

/// Unsigned distance (texels) from texel (x, y)'s centre to the nearest candidate edge segment,
/// and the unit gradient of the signed distance there (texel space, y down): away from the foot
/// point outside, towards it inside, the site's outward normal on the edge itself.
fn nearest_edge(
    transform: &FeatureTransform,
    sites: &[EdgeSite],
    x: usize,
    y: usize,
    solid: bool,
) -> Option<(f32, [f32; 2])> {
    let p = [x as f32 + 0.5, y as f32 + 0.5];
    let (width, height) = (transform.width, transform.height);
    let nearest_around = |cx: usize, cy: usize| {
        (cy.saturating_sub(1)..(cy + 2).min(height))
            .flat_map(move |ny| (cx.saturating_sub(1)..(cx + 2).min(width)).map(move |nx| (nx, ny)))
            .map(|(nx, ny)| transform.nearest[ny * width + nx])
            .filter(|&id| id != NO_SITE)
    };
    let mut best: Option<(f32, [f32; 2], u32)> = None;
    let mut consider = |id: u32, best: &mut Option<(f32, [f32; 2], u32)>| {
        let (distance, foot) = distance_to_site(p, &sites[id as usize]);
        if best.is_none_or(|(d, _, _)| distance < d) {
            *best = Some((distance, foot, id));
            true
        } else {
            false
        }
    };
    // The nearest site centres of this texel and its neighbours, ...
    for id in nearest_around(x, y) {
        consider(id, &mut best);
    }
    // ... then walk along the edge while a neighbouring site's segment is nearer: the nearest
    // centre need not carry the segment holding the true foot point.
    for _ in 0..MAX_EDGE_WALK {
        let Some((_, _, id)) = best else { break };
        let at = sites[id as usize].pixel;
        let mut improved = false;
        for candidate in nearest_around(at.0 as usize, at.1 as usize) {
            improved |= consider(candidate, &mut best);
        }
        if !improved {
            break;
        }
    }
    let best = best.map(|(d, foot, id)| (d, foot, &sites[id as usize]));
    let (distance, foot, site) = best?;
    let gradient = if distance > 1e-4 {
        let sign = if solid { -1.0 } else { 1.0 };
        [sign * (p[0] - foot[0]) / distance, sign * (p[1] - foot[1]) / distance]
    } else {
        site.normal
    };
    Some((distance, gradient))
}
