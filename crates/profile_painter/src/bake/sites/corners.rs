//! Corner sites: where two sites near a site turn by more than 60° and their edge lines cross
//! where the corner model predicts the pixels' coverage, the site becomes the corner.

use rayon::prelude::*;

use super::{DomainCoverage, EdgeSite, SiteRows, Sites, binary_corners};

/// Neighbouring sites whose normals turn by more than 60° (cos < ½) meet at a corner.
pub(super) const CORNER_COS: f32 = 0.5;

/// A corner lies within this many texels of its site pixel's centre, in x and in y.
pub(super) const CORNER_REACH: f32 = 0.75;

/// Above cos 30° (rounded up, so float error never skips a corner): normals all this close to
/// one normal turn by less than 60° pairwise.
const NO_CORNER_COS: f32 = 0.867;

/// Two edge lines whose normals' cross product (the sine of their turn) is smaller than this
/// are nearly parallel or nearly opposite (the two sides of a thin line): they make no corner.
pub(super) const MIN_CORNER_SINE: f32 = 0.3;

/// Normals with a lower cosine than this are within 16.3° of opposite, so their sine is below
/// 0.28, short of [`MIN_CORNER_SINE`] by more than float error: where the sharpest pair is
/// sought, the first such pair settles it (the sharpest is at least as opposite, so no corner),
/// and the rest of the pairs need not be read. Along dense, ragged edges (noise) nearly every
/// site sees both sides of a one-pixel line within two pixels.
const OPPOSITE_COS: f32 = -0.96;
// sin² = 1 − cos² at the bound (0.0784) stays below MIN_CORNER_SINE² less a margin.
const _: () = assert!(1.0 - OPPOSITE_COS * OPPOSITE_COS < MIN_CORNER_SINE * MIN_CORNER_SINE - 0.01);

/// Sharp corners: the per-pixel straight-edge model rounds a corner inside a pixel (a 57° rim
/// by half a texel). Where two sites within two pixels of a site turn by more than 60°, their
/// edge lines cross within 1.5 texels of the site, and that corner predicts the site pixel's
/// own coverage, the site becomes the corner: its foot is the crossing and its edge two arms
/// back to those sites' feet, so the distance field keeps the corner sharp. The coverage test
/// keeps curves (and unrelated pieces of edge) as they were.
/// A crossing is only taken when the corner model predicts the coverage of the site's pixel
/// and its 8 neighbours to within this (so two unrelated pieces of edge never make a corner).
pub(super) const CORNER_COVERAGE_TOLERANCE: f32 = 0.06;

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

/// Area of the unit pixel [0, 1]² inside both half-planes `n·u ≤ c`, in the pixel's own
/// coordinates u (see [`half_plane_in_pixel`]: in texel coordinates the clip's products of two
/// coordinates near 1 000 round by a few hundredths, the corner test's tolerance itself).
fn clipped_pixel_area(planes: &[([f32; 2], f32); 2]) -> f32 {
    let mut polygon = Polygon { vertices: [[0.0; 2]; CLIPPED_VERTICES], count: 0 };
    for corner in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] {
        polygon.push(corner);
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

/// The half-plane n·x ≤ n·`point` (texel coordinates) in the coordinates of the pixel with
/// lower corner `origin`, u = x − origin: (n, n·(point − origin)), from the point's offset
/// from the pixel (a few texels, exact), not from two products of texel coordinates.
fn half_plane_in_pixel(n: [f32; 2], point: [f32; 2], origin: [f32; 2]) -> ([f32; 2], f32) {
    (n, n[0] * (point[0] - origin[0]) + n[1] * (point[1] - origin[1]))
}

/// Whether [`DomainCoverage::corner_of`] skips the pixels that no corner model can match.
#[derive(Clone, Copy)]
enum PreTest {
    On,
    #[cfg_attr(not(test), allow(dead_code))]
    Off,
}

impl DomainCoverage<'_> {
    /// Turns the sites at sharp corners into corner sites, in place, their arms numbered in
    /// site order (every site reads its neighbours as they were: the corners are found first,
    /// then written).
    pub(in super::super) fn sharpen_corners(&self, sites: &mut Sites, rows: &SiteRows) {
        let all = &sites.list[..];
        let corners: Vec<(usize, EdgeSite, [[f32; 2]; 2])> = all
            .par_iter()
            .enumerate()
            .filter_map(|(id, site)| {
                self.corner_of(site, all, rows, PreTest::On).map(|(corner, arms)| (id, corner, arms))
            })
            .collect();
        sites.arms.clear();
        for (id, corner, arms) in corners {
            sites.list[id] = EdgeSite { corner: sites.arms.len() as u32, ..corner };
            sites.arms.push(arms);
        }
    }

    /// Which corner models the 3 × 3 pixels around pixel (x, y) can match to within
    /// [`CORNER_COVERAGE_TOLERANCE`]: `(convex, concave)`. A convex corner's solid W is convex,
    /// so along any translation the area it covers of a pixel, |W ∩ (q + t)|, has a concave square
    /// root on its support (Brunn–Minkowski) and never dips: of three equally spaced pixels in a
    /// line, the middle one's coverage is at least the lesser of the ends'. A concave corner's
    /// empty part is convex, so there the coverage never peaks. Each of the three coverages may
    /// be off the model by the tolerance, so the test allows twice it. Where all nine pixels are
    /// solid or empty, only the few patterns `binary_corners` lists can be matched at all. On
    /// noise nearly every pixel fails both, and its corner search is skipped; the result is the
    /// same either way.
    fn corner_models_possible(&self, x: i64, y: i64) -> (bool, bool) {
        let raw = self.raw_neighbourhood(x, y);
        match super::binary_pattern(&raw) {
            Some(pattern) => binary_models_possible()[usize::from(pattern)],
            None => models_possible_by_lines(&super::detect::coverage_of(&raw)),
        }
    }

    /// `site` as a corner site, with its arms, where it lies at a sharp corner; `pre_test`
    /// says whether pixels no corner model can match are skipped first (the bake's way) or
    /// searched all the same (the test's reference).
    fn corner_of(
        &self,
        site: &EdgeSite,
        sites: &[EdgeSite],
        rows: &SiteRows,
        pre_test: PreTest,
    ) -> Option<(EdgeSite, [[f32; 2]; 2])> {
        let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
        let (convex_possible, concave_possible) = match pre_test {
            PreTest::On => self.corner_models_possible(x as i64, y as i64),
            PreTest::Off => (true, true),
        };
        if !convex_possible && !concave_possible {
            return None;
        }
        // Sites up to two pixels away: right next to a corner the sites see both edges and
        // their normals are blends; two pixels out they are clean.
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
            return None;
        }
        // Among pairs turning by more than 60°, the one farthest out (the cleanest
        // normals), then the sharpest turn: the first such pair in `around`'s order (none
        // where that pair is nearly opposite).
        let best = sharpest_farthest_pair(around, |id| {
            let other = &sites[id as usize];
            let reach = (other.pixel.0 as i64 - x as i64).abs().max((other.pixel.1 as i64 - y as i64).abs());
            (other.normal, reach as u32)
        });
        let (a, b) = best?;
        let (sa, sb) = (&sites[a as usize], &sites[b as usize]);
        let (na, nb) = (sa.normal, sb.normal);
        let det = na[0] * nb[1] - na[1] * nb[0];
        if det.abs() < MIN_CORNER_SINE {
            return None;
        }
        let ca = na[0] * sa.foot[0] + na[1] * sa.foot[1];
        let cb = nb[0] * sb.foot[0] + nb[1] * sb.foot[1];
        let corner = [(ca * nb[1] - cb * na[1]) / det, (na[0] * cb - nb[0] * ca) / det];
        let centre = [site.pixel.0 as f32 + 0.5, site.pixel.1 as f32 + 0.5];
        if (corner[0] - centre[0]).abs() > CORNER_REACH || (corner[1] - centre[1]).abs() > CORNER_REACH {
            return None;
        }
        // Convex when B's foot lies inside A's half-plane: the solid is the intersection
        // of the two half-planes; concave: their union.
        let convex = na[0] * sb.foot[0] + na[1] * sb.foot[1] < ca;
        if !(if convex { convex_possible } else { concave_possible }) {
            return None;
        }
        // The corner model must predict the coverage of the site's pixel and of its 8
        // neighbours: a true corner between straight edges does, a chance crossing of
        // two unrelated pieces of edge (curved or soft blobs) does not.
        let predicted = |x: i64, y: i64| {
            let origin = [x as f32, y as f32];
            if convex {
                clipped_pixel_area(&[
                    half_plane_in_pixel(na, sa.foot, origin),
                    half_plane_in_pixel(nb, sb.foot, origin),
                ])
            } else {
                let ([ma, mb], [fa, fb]) = ([[-na[0], -na[1]], [-nb[0], -nb[1]]], [sa.foot, sb.foot]);
                1.0 - clipped_pixel_area(&[
                    half_plane_in_pixel(ma, fa, origin),
                    half_plane_in_pixel(mb, fb, origin),
                ])
            }
        };
        let (px, py) = (site.pixel.0 as i64, site.pixel.1 as i64);
        for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
            if (predicted(px + dx, py + dy) - self.at(px + dx, py + dy)).abs() > CORNER_COVERAGE_TOLERANCE {
                return None;
            }
        }
        let bisector = [na[0] + nb[0], na[1] + nb[1]];
        let length = bisector[0].hypot(bisector[1]);
        let normal = if length > 1e-6 { [bisector[0] / length, bisector[1] / length] } else { site.normal };
        Some((EdgeSite::plain(corner, normal, site.pixel), [sa.foot, sb.foot]))
    }
}

/// The line test of [`DomainCoverage::corner_models_possible`] on 3 × 3 coverages `c`:
/// `(convex, concave)`.
fn models_possible_by_lines(c: &[f32; 9]) -> (bool, bool) {
    const SLACK: f32 = 2.0 * CORNER_COVERAGE_TOLERANCE + 1e-4;
    const LINES: [(usize, usize, usize); 8] =
        [(0, 1, 2), (3, 4, 5), (6, 7, 8), (0, 3, 6), (1, 4, 7), (2, 5, 8), (0, 4, 8), (2, 4, 6)];
    let (mut convex, mut concave) = (true, true);
    for (a, middle, b) in LINES {
        convex &= c[middle] >= c[a].min(c[b]) - SLACK;
        concave &= c[middle] <= c[a].max(c[b]) + SLACK;
    }
    (convex, concave)
}

/// [`DomainCoverage::corner_models_possible`] of each of the 512 binary patterns (bit `k` of
/// the index: pixel `k` solid): the line test on its coverages of 0 and 1 and the patterns
/// `binary_corners` lists, made once. On noise every site's pattern is binary, and the line
/// test's comparisons were a tenth of the bake's corner stage.
fn binary_models_possible() -> &'static [(bool, bool); 512] {
    static TABLE: std::sync::OnceLock<[(bool, bool); 512]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|pattern| {
            let pattern = pattern as u16;
            let (convex, concave) =
                models_possible_by_lines(&std::array::from_fn(|k| f32::from(pattern >> k & 1)));
            (
                convex && binary_corners::convex_possible(pattern),
                concave && binary_corners::concave_possible(pattern),
            )
        })
    })
}

/// Of the pairs of `around` (by `of(id)`: normal and reach, 1 or 2 pixels) whose normals turn
/// by more than 60°, the one with the largest sum of reaches, then the sharpest turn; the first
/// in the list's order (a before b, b after a) among equals. `None` where there is no such pair,
/// and also where that pair's normals are within 16.3° of opposite ([`OPPOSITE_COS`]: no corner),
/// found at the first pair of its sum that is. The sites are split by reach first, so each sum
/// scans only its own pairs (both 2 pixels out, one of each, both 1), the farthest first: along
/// dense edges (noise) the first sum already holds a pair.
fn sharpest_farthest_pair(around: &[u32], of: impl Fn(u32) -> ([f32; 2], u32)) -> Option<(u32, u32)> {
    // A 5 × 5 window less its centre: at most 24 sites, 16 of them 2 pixels out.
    let mut normals = [[0.0f32; 2]; 24];
    let (mut near, mut far) = ([0u8; 24], [0u8; 24]);
    let (mut near_count, mut far_count) = (0, 0);
    let mut is_far = [false; 24];
    for (k, &id) in around.iter().enumerate().take(24) {
        let (normal, reach) = of(id);
        normals[k] = normal;
        is_far[k] = reach >= 2;
        if is_far[k] {
            far[far_count] = k as u8;
            far_count += 1;
        } else {
            near[near_count] = k as u8;
            near_count += 1;
        }
    }
    let (near, far) = (&near[..near_count], &far[..far_count]);
    let cos = |a: u8, b: u8| {
        let (n, m) = (normals[a as usize], normals[b as usize]);
        n[0] * m[0] + n[1] * m[1]
    };
    // The lowest cosine below CORNER_COS over the pairs (a, b) of `list`, a before b, the first
    // in the list's order among equals: `Sum::Pair`; `Sum::Opposite` at the first pair below
    // OPPOSITE_COS.
    let sharpest_within = |list: &[u8]| {
        let (mut best, mut best_cos) = (Sum::Empty, CORNER_COS);
        for (i, &a) in list.iter().enumerate() {
            for &b in &list[i + 1..] {
                let c = cos(a, b);
                if c < best_cos {
                    if c < OPPOSITE_COS {
                        return Sum::Opposite;
                    }
                    (best, best_cos) = (Sum::Pair(a, b), c);
                }
            }
        }
        best
    };
    let mixed = || {
        // One of each reach, a before b in the list whichever reach comes first.
        let (mut best, mut best_cos) = (Sum::Empty, CORNER_COS);
        for a in 0..around.len().min(24) as u8 {
            let others = if is_far[a as usize] { near } else { far };
            for &b in others.iter().filter(|&&b| b > a) {
                let c = cos(a, b);
                if c < best_cos {
                    if c < OPPOSITE_COS {
                        return Sum::Opposite;
                    }
                    (best, best_cos) = (Sum::Pair(a, b), c);
                }
            }
        }
        best
    };
    let mut found = sharpest_within(far);
    if let Sum::Empty = found {
        found = mixed();
    }
    if let Sum::Empty = found {
        found = sharpest_within(near);
    }
    match found {
        Sum::Pair(a, b) => Some((around[a as usize], around[b as usize])),
        Sum::Empty | Sum::Opposite => None,
    }
}

/// What one sum of reaches holds, in [`sharpest_farthest_pair`]: no pair turning by more than
/// 60°, its sharpest such pair (positions in `around`), or a nearly opposite pair (so its
/// sharpest is one too).
#[derive(Clone, Copy)]
enum Sum {
    Empty,
    Pair(u8, u8),
    Opposite,
}

#[cfg(test)]
mod tests {
    use super::super::SiteRows;
    use super::*;
    use crate::profile::Profile;
    use proptest::prelude::*;

    /// An anti-aliased profile of triangles (16 × 16 samples a pixel), each solid or cut out of a
    /// full field: convex and concave corners of any angle at sub-pixel positions.
    fn triangles_profile(size: u32, triangles: &[([f32; 6], bool)]) -> Profile {
        let inside = |[ax, ay, bx, by, cx, cy]: [f32; 6], x: f32, y: f32| {
            let side = |px: f32, py: f32, qx: f32, qy: f32| (qx - px) * (y - py) - (qy - py) * (x - px);
            let (d1, d2, d3) = (side(ax, ay, bx, by), side(bx, by, cx, cy), side(cx, cy, ax, ay));
            (d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0) || (d1 <= 0.0 && d2 <= 0.0 && d3 <= 0.0)
        };
        Profile::from_fn(size, size, |i, j| {
            let mut covered = 0;
            for k in 0..256 {
                let (x, y) =
                    (i as f32 + ((k % 16) as f32 + 0.5) / 16.0, j as f32 + ((k / 16) as f32 + 0.5) / 16.0);
                let solid = triangles.iter().fold(
                    false,
                    |solid, &(t, cut)| {
                        if inside(t, x, y) { !cut } else { solid }
                    },
                );
                covered += u32::from(solid);
            }
            covered as f32 / 256.0
        })
        .unwrap()
    }

    /// The corner sites of `profile` (padded by 2) and the first site that the
    /// corner search makes differently with the pre-test than without, described.
    fn pre_test_disagreement(profile: &Profile) -> (usize, Option<String>) {
        let coverage = DomainCoverage { profile, pad: 2 };
        let (width, height) = (profile.width() as usize + 2, profile.height() as usize + 4);
        let mut sites = coverage.find_sites(width, height);
        let mut rows = SiteRows::default();
        rows.rebuild(&sites, width, height);
        coverage.refine_normals(&mut sites, &rows, width, height);
        let bits = |found: Option<(EdgeSite, [[f32; 2]; 2])>| {
            found.map(|(site, arms)| {
                (
                    site.foot.map(f32::to_bits),
                    site.normal.map(f32::to_bits),
                    arms.map(|a| a.map(f32::to_bits)),
                )
            })
        };
        let mut corners = 0;
        for site in &sites {
            let with = bits(coverage.corner_of(site, &sites, &rows, PreTest::On));
            let without = bits(coverage.corner_of(site, &sites, &rows, PreTest::Off));
            if with != without {
                return (corners, Some(format!("site at {:?}: {with:?} against {without:?}", site.pixel)));
            }
            corners += usize::from(with.is_some());
        }
        (corners, None)
    }

    /// The corner sites of `profile` (unpadded): their pixels and feet, moved back by `shift`.
    fn corner_sites(profile: &Profile, shift: [u16; 2]) -> Vec<((u16, u16), [f32; 2])> {
        let coverage = DomainCoverage { profile, pad: 0 };
        let (width, height) = (profile.width() as usize, profile.height() as usize);
        let mut sites = Sites { list: coverage.find_sites(width, height), arms: Vec::new() };
        let mut rows = SiteRows::default();
        rows.rebuild(&sites.list, width, height);
        coverage.refine_normals(&mut sites.list, &rows, width, height);
        coverage.sharpen_corners(&mut sites, &rows);
        let shifted = |site: &EdgeSite| {
            let pixel = (site.pixel.0 - shift[0], site.pixel.1 - shift[1]);
            (pixel, [site.foot[0] - f32::from(shift[0]), site.foot[1] - f32::from(shift[1])])
        };
        sites.list.iter().filter(|site| site.corner != super::super::NOT_A_CORNER).map(shifted).collect()
    }

    /// A triangle's corners are found alike 3 000 texels from the axis and 2 500 rows down as
    /// near the origin: the corner model's coverages are clipped in each pixel's own
    /// coordinates (clipped in texel coordinates, they were off by up to 0.05 at (900, 700) and
    /// 0.23 at (3000, 2500), against a tolerance of 0.06).
    #[test]
    fn corners_are_found_alike_anywhere_in_a_large_map() {
        let near = triangles_profile(96, &[([20.3, 75.6, 70.16, 75.6, 20.3, 24.6], false)]);
        let shift = [3000u16, 2500];
        let [dx, dy] = shift.map(u32::from);
        let far = Profile::from_fn(96 + dx, 96 + dy, |i, j| {
            if i >= dx && j >= dy { near.coverage_at(i - dx, j - dy) } else { 0.0 }
        })
        .unwrap();
        let (here, there) = (corner_sites(&near, [0, 0]), corner_sites(&far, shift));
        assert_eq!(here.len(), 3, "the triangle's three corners: {here:?}");
        assert_eq!(here.len(), there.len(), "{here:?} against {there:?}");
        for ((pixel, foot), (far_pixel, far_foot)) in here.iter().zip(&there) {
            assert_eq!(pixel, far_pixel);
            let apart = (foot[0] - far_foot[0]).abs().max((foot[1] - far_foot[1]).abs());
            assert!(apart < 2e-3, "{foot:?} against {far_foot:?}");
        }
    }

    /// The pre-test keeps the corners of triangles and of triangular holes (those of the
    /// accuracy test's corners, `aa_accuracy`): the proptest below has corners to lose.
    #[test]
    fn the_corner_pre_test_keeps_triangles_corners() {
        let triangles = [[20.3, 75.6, 70.16, 75.6, 20.3, 24.6], [30.7, 20.45, 75.2, 80.8, 15.25, 70.1]];
        for (k, triangle) in triangles.into_iter().enumerate() {
            let solid = triangles_profile(96, &[(triangle, false)]);
            let hole =
                triangles_profile(96, &[([0.0, 0.0, 200.0, 0.0, 0.0, 200.0], false), (triangle, true)]);
            for (name, profile) in [("solid", solid), ("hole", hole)] {
                let (corners, wrong) = pre_test_disagreement(&profile);
                assert!(wrong.is_none(), "triangle {k} ({name}): {}", wrong.unwrap_or_default());
                assert!(corners >= 2, "triangle {k} ({name}): {corners} corner sites");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The pre-test only skips pixels where the corner search finds no corner: on profiles
        /// of triangles (convex and concave corners), hard rectangles, discs, thin lines and
        /// noise, every site comes out the same with it as without.
        #[test]
        fn the_corner_pre_test_skips_no_corner(
            triangles in prop::collection::vec((prop::array::uniform6(0.0f32..64.0), any::<bool>()), 1..4),
            shapes in prop::collection::vec((0.0f32..40.0, 0.0f32..40.0, 0.5f32..12.0, 0u8..4), 0..3),
            seed in any::<u32>(),
            use_triangles in any::<bool>(),
        ) {
            let profile = if use_triangles {
                triangles_profile(64, &triangles)
            } else {
                crate::bake::reference::profile_of_shapes(40, 40, &shapes, seed)
            };
            let (_, wrong) = pre_test_disagreement(&profile);
            prop_assert!(wrong.is_none(), "{}", wrong.unwrap_or_default());
        }

        /// The pair search picks what its definition says, found by trying every pair: the
        /// largest sum of reaches, then the lowest cosine below [`CORNER_COS`], then the first
        /// pair in the list's order; none where that pair is nearly opposite, and then its sine
        /// is one the corner search rejects.
        #[test]
        fn the_pair_search_picks_the_farthest_then_sharpest_pair(
            sites in prop::collection::vec((0.0f32..std::f32::consts::TAU, 1u32..3), 0..25),
            coarse in any::<bool>(),
        ) {
            // Coarse angles make equal cosines, so that the order among equals is tested too.
            let of = |id: u32| {
                let (angle, reach) = sites[id as usize];
                let angle = if coarse { (angle * 2.0).round() * 0.5 } else { angle };
                ([angle.cos(), angle.sin()], reach)
            };
            let around: Vec<u32> = (0..sites.len() as u32).collect();
            let mut expected: Option<((u32, f32), (u32, u32))> = None;
            for a in 0..around.len() as u32 {
                for b in a + 1..around.len() as u32 {
                    let ((na, ra), (nb, rb)) = (of(a), of(b));
                    let cos = na[0] * nb[0] + na[1] * nb[1];
                    let key = (ra + rb, -cos);
                    let better = expected.is_none_or(|(best, _)| key.0 > best.0 || (key.0 == best.0 && key.1 > best.1));
                    if cos < CORNER_COS && better {
                        expected = Some((key, (a, b)));
                    }
                }
            }
            if let Some(((_, negative_cos), (a, b))) = expected
                && -negative_cos < OPPOSITE_COS
            {
                let ((na, _), (nb, _)) = (of(a), of(b));
                prop_assert!((na[0] * nb[1] - na[1] * nb[0]).abs() < MIN_CORNER_SINE);
            }
            let expected = expected.filter(|((_, negative_cos), _)| -negative_cos >= OPPOSITE_COS);
            prop_assert_eq!(sharpest_farthest_pair(&around, of), expected.map(|(_, pair)| pair));
        }
    }
}
