//! The near-edge search of the shape bake: a texel within [`BAND`] texels of its nearest foot
//! point takes its distance to the nearest edge segment instead.
//!
//! The nearest segment point q of such a texel p lies no farther than that foot, and q's site
//! has its foot within the site's reach (half a segment, or a corner's longer arm) of q; so
//! that site's foot lies within 2 × [`BAND`] + its reach of p's nearest foot. Every site gets,
//! once per bake, the list of the segments of all sites whose feet lie that near its own (found
//! around its pixel in the row index of the sites), and a texel searches only its nearest
//! foot's list: the search is exact, with no walk along the edge. The lists are stored in groups
//! of [`LANES`] segments, coordinates in separate arrays, so a texel measures its distance to a
//! whole group at once (`wide::f32x4`). A site with too many candidates for a list
//! ([`MAX_LIST_SEGMENTS`]: dense edges, noise) keeps none, and its texels search the sites around
//! them directly, so the lists' memory stays bounded.

use rayon::prelude::*;
use wide::f32x4;

use super::sites::{EdgeSite, SEGMENT_HALF_LENGTH, SiteRows};

/// Distance (texels) to the nearest foot point within which a texel searches the edge
/// segments.
pub(super) const BAND: f32 = 3.0;

/// Segments measured at once.
const LANES: usize = 4;

/// Far away (texels): unused lanes lie there, never nearest, their squared distance finite.
const NOWHERE: f32 = 1e15;

/// [`LANES`] edge segments, each as its centre, unit direction and half length (texels, y
/// down), and the site it belongs to. Unused lanes lie at [`NOWHERE`] with half length 0.
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct SegmentGroup {
    /// No point of these segments lies nearer than this (texels) to the listed site's foot.
    bound: f32,
    centre_x: [f32; LANES],
    centre_y: [f32; LANES],
    direction_x: [f32; LANES],
    direction_y: [f32; LANES],
    half_length: [f32; LANES],
    site: [u32; LANES],
}

const EMPTY_GROUP: SegmentGroup = SegmentGroup {
    bound: 0.0,
    centre_x: [NOWHERE; LANES],
    centre_y: [NOWHERE; LANES],
    direction_x: [0.0; LANES],
    direction_y: [0.0; LANES],
    half_length: [0.0; LANES],
    site: [0; LANES],
};

/// One edge segment as [`SegmentGroup`] holds it.
#[derive(Clone, Copy)]
struct Segment {
    centre: [f32; 2],
    direction: [f32; 2],
    half_length: f32,
}

impl Segment {
    /// The segment from `a` to `b` (a point for `a == b`).
    fn between(a: [f32; 2], b: [f32; 2]) -> Self {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy);
        let direction = if length > 0.0 { [dx / length, dy / length] } else { [0.0, 0.0] };
        Self { centre: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], direction, half_length: 0.5 * length }
    }

    /// Squared distance (texels²) from `p`, and `p` less the nearest point; the arithmetic of
    /// the grouped search.
    fn offset_from(&self, p: [f32; 2]) -> (f32, [f32; 2]) {
        let v = [p[0] - self.centre[0], p[1] - self.centre[1]];
        let along = v[0] * self.direction[0] + v[1] * self.direction[1];
        let h = self.half_length;
        let along = if along > h {
            h
        } else if along < -h {
            -h
        } else {
            along
        };
        let d = [v[0] - along * self.direction[0], v[1] - along * self.direction[1]];
        (d[0] * d[0] + d[1] * d[1], d)
    }
}

/// A site's edge: one segment of length 2 × [`SEGMENT_HALF_LENGTH`] through its foot along the
/// tangent, or a corner's two arms.
#[derive(Clone, Copy)]
struct SiteSegments {
    segments: [Segment; 2],
    count: usize,
    /// How far (texels) the segments reach from the foot.
    reach: f32,
}

impl SiteSegments {
    fn of(site: &EdgeSite) -> Self {
        match site.arms {
            None => {
                let direction = [-site.normal[1], site.normal[0]];
                let segment = Segment { centre: site.foot, direction, half_length: SEGMENT_HALF_LENGTH };
                Self { segments: [segment; 2], count: 1, reach: SEGMENT_HALF_LENGTH }
            }
            Some([first, second]) => {
                let segments = [Segment::between(site.foot, first), Segment::between(site.foot, second)];
                let reach = 2.0 * segments[0].half_length.max(segments[1].half_length);
                Self { segments, count: 2, reach }
            }
        }
    }
}

/// Most segments a site's list holds (≈ 21 on a smooth edge). Where more lie that near (edges a
/// few texels apart everywhere, noise), the site keeps no list and its texels search the sites
/// around it directly: the same segments, exact, slower, and the memory stays bounded.
const MAX_LIST_SEGMENTS: usize = 32;

/// Sites' lists are built in this many parts, in parallel.
const PARTS: usize = 8;

/// Every site's candidate segments, rebuilt for each bake (the memory is kept).
#[derive(Default)]
pub(super) struct EdgeCandidates {
    /// Sites per part: site `id`'s list is in part `id / part_len`.
    part_len: usize,
    parts: Vec<CandidatePart>,
    /// Each site's segments.
    segments: Vec<SiteSegments>,
    /// (site, corner) for every corner reaching farther than a plain segment and every site
    /// around it, in order.
    long_reach: Vec<(u32, u32)>,
    /// How far apart, in pixels along either axis, a site and a plain site on its list can be.
    window: usize,
    /// How far (texels, along either axis) a foot lies from its pixel's centre at most.
    offset: f32,
}

/// What the lists are built from.
struct ListContext<'a> {
    sites: &'a [EdgeSite],
    segments: &'a [SiteSegments],
    rows: &'a SiteRows,
    /// How far apart, in pixels along either axis, a site and a plain site on its list can be.
    window: usize,
    long_reach: &'a [(u32, u32)],
}

/// The lists of consecutive sites.
#[derive(Default)]
struct CandidatePart {
    /// `start[i]..start[i + 1]` index the groups of the part's site `i` in `groups`.
    start: Vec<u32>,
    groups: Vec<SegmentGroup>,
    /// Whether the part's site `i` has too many candidates for a list ([`MAX_LIST_SEGMENTS`]).
    dense: Vec<bool>,
    /// Scratch: one list's sites and how near their segments come to its site's foot.
    listed: Vec<(f32, u32)>,
}

impl EdgeCandidates {
    /// The lists of `sites` (`rows`: their row index).
    pub fn rebuild(&mut self, sites: &[EdgeSite], rows: &SiteRows) {
        sites.par_iter().with_min_len(512).map(SiteSegments::of).collect_into_vec(&mut self.segments);
        // How far apart, in pixels along either axis, the pixels of two listed sites can be: a
        // foot lies within `offset` of its pixel's centre.
        let offset = sites.iter().fold(0.0f32, |offset, site| {
            let centre = [site.pixel.0 as f32 + 0.5, site.pixel.1 as f32 + 0.5];
            offset.max((site.foot[0] - centre[0]).abs()).max((site.foot[1] - centre[1]).abs())
        });
        // The window of the plain sites (reach ½); the few corners with longer arms are
        // found from their side: the sites near a corner list it beside those in the window.
        let window_for = |reach: f32| (2.0 * BAND + reach + 2.0 * offset).ceil() as usize + 1;
        let window = window_for(SEGMENT_HALF_LENGTH);
        (self.window, self.offset) = (window, offset);
        let segments = &self.segments;
        let long_reach = &mut self.long_reach;
        long_reach.clear();
        for (corner, site) in sites.iter().enumerate() {
            let reach = segments[corner].reach;
            if reach > SEGMENT_HALF_LENGTH {
                let (x, y) = (site.pixel.0 as usize, site.pixel.1 as usize);
                rows.for_each_around(x, y, window_for(reach), |id| long_reach.push((id, corner as u32)));
            }
        }
        long_reach.sort_unstable();
        self.part_len = sites.len().div_ceil(PARTS).max(1);
        self.parts.resize_with(PARTS, CandidatePart::default);
        let (part_len, long_reach) = (self.part_len, &self.long_reach[..]);
        self.parts.par_iter_mut().enumerate().for_each(|(part_index, part)| {
            let first = (part_index * part_len).min(sites.len());
            let end = (first + part_len).min(sites.len());
            let context = ListContext { sites, segments, rows, window, long_reach };
            part.rebuild(first as u32..end as u32, &context);
        });
    }

    /// The nearest of site `id`'s candidates to `p`, `own_distance` (texels) from the site's
    /// foot: its squared distance (texels²), the site it belongs to and the segment. The
    /// earliest of equally near ones. Groups that cannot hold a nearer segment than found are
    /// not measured: a point of theirs lies at least `bound − own_distance` from `p`. A site
    /// without a list ([`MAX_LIST_SEGMENTS`]) has its candidates found again, from `sites` and
    /// their row index `rows`.
    #[inline(always)]
    fn nearest_of(
        &self,
        id: u32,
        p: [f32; 2],
        own_distance: f32,
        sites: &[EdgeSite],
        rows: &SiteRows,
    ) -> (f32, u32, Segment) {
        let (part_index, local) = (id as usize / self.part_len, id as usize % self.part_len);
        let part = &self.parts[part_index];
        if part.dense[local] {
            return self.nearest_of_dense(id, p, own_distance, sites, rows);
        }
        let (first, end) = (part.start[local] as usize, part.start[local + 1] as usize);
        // Four lanes explicitly (the auto-vectorizer splits them into pairs); group numbers as
        // floats (exact below 2²⁴) beside the distances, so their selects are blends too.
        let (px, py) = (f32x4::splat(p[0]), f32x4::splat(p[1]));
        let mut best_sq = f32x4::splat(f32::INFINITY);
        let mut best_group = f32x4::splat(0.0);
        let mut nearest_sq = f32::INFINITY;
        for (index, g) in part.groups[first..end].iter().enumerate() {
            // Slack for rounding in the bounds: a group measured too many costs only time.
            let gap = g.bound - own_distance - 1e-4;
            if gap > 0.0 && gap * gap >= nearest_sq {
                continue;
            }
            let (vx, vy) = (px - f32x4::from(g.centre_x), py - f32x4::from(g.centre_y));
            let (direction_x, direction_y) = (f32x4::from(g.direction_x), f32x4::from(g.direction_y));
            let half_length = f32x4::from(g.half_length);
            let along = (vx * direction_x + vy * direction_y).fast_min(half_length).fast_max(-half_length);
            let (dx, dy) = (vx - along * direction_x, vy - along * direction_y);
            let distance_sq = dx * dx + dy * dy;
            let nearer = distance_sq.simd_lt(best_sq);
            best_sq = nearer.bitselect(distance_sq, best_sq);
            best_group = nearer.bitselect(f32x4::splat(index as f32), best_group);
            nearest_sq = best_sq.to_array().iter().fold(nearest_sq, |a, &b| if b < a { b } else { a });
        }
        let (best_sq, best_group) = (best_sq.to_array(), best_group.to_array());
        let mut lane = 0;
        for k in 1..LANES {
            let nearer = best_sq[k] < best_sq[lane];
            let as_near_earlier = best_sq[k] == best_sq[lane] && best_group[k] < best_group[lane];
            if nearer || as_near_earlier {
                lane = k;
            }
        }
        let group = &part.groups[first + best_group[lane] as usize];
        let segment = Segment {
            centre: [group.centre_x[lane], group.centre_y[lane]],
            direction: [group.direction_x[lane], group.direction_y[lane]],
            half_length: group.half_length[lane],
        };
        (best_sq[lane], group.site[lane], segment)
    }

    /// [`Self::nearest_of`] for a site without a list: the sites whose feet lie within
    /// `own_distance` + their reach of `p` (where the nearest segment's site lies), found around
    /// `p` in the row index (the long-reaching corners from `own`'s pairs), one by one.
    #[cold]
    fn nearest_of_dense(
        &self,
        own: u32,
        p: [f32; 2],
        own_distance: f32,
        sites: &[EdgeSite],
        rows: &SiteRows,
    ) -> (f32, u32, Segment) {
        let mut best = (f32::INFINITY, own, self.segments[own as usize].segments[0]);
        let mut measure = |id: u32| {
            let site = &self.segments[id as usize];
            let foot = sites[id as usize].foot;
            let limit = own_distance + site.reach;
            // A little slack for rounding: a segment too many costs only time.
            let distance_sq = (foot[0] - p[0]).powi(2) + (foot[1] - p[1]).powi(2);
            if id != own && distance_sq > limit * limit * (1.0 + 1e-4) + 1e-6 {
                return;
            }
            for segment in &site.segments[..site.count] {
                let distance_sq = segment.offset_from(p).0;
                if distance_sq < best.0 {
                    best = (distance_sq, id, *segment);
                }
            }
        };
        measure(own);
        let window = (own_distance + SEGMENT_HALF_LENGTH + self.offset).ceil() as usize + 1;
        rows.for_each_around(p[0] as usize, p[1] as usize, window, |id| {
            if id != own && self.segments[id as usize].reach <= SEGMENT_HALF_LENGTH {
                measure(id);
            }
        });
        let long_reach = &self.long_reach[..];
        let pairs = long_reach.partition_point(|&(id, _)| id < own);
        for &(_, corner) in long_reach[pairs..].iter().take_while(|&&(id, _)| id == own) {
            if corner != own {
                measure(corner);
            }
        }
        best
    }
}

impl CandidatePart {
    /// The lists of sites `ids`: the segments of every site whose foot lies within
    /// 2 × [`BAND`] + its reach of the listed site's foot, the site's own first, then by how
    /// near they come to that foot. `window`: how far apart in pixels such sites can be.
    fn rebuild(&mut self, ids: std::ops::Range<u32>, context: &ListContext) {
        let segments = context.segments;
        let Self { start, groups, dense, listed } = self;
        start.clear();
        groups.clear();
        dense.clear();
        let mut corners = context.long_reach.partition_point(|&(id, _)| id < ids.start);
        for own in ids {
            start.push(groups.len() as u32);
            listed.clear();
            context.for_each_candidate(own, &mut corners, |bound, id| listed.push((bound, id)));
            let count: usize = listed.iter().map(|&(_, id)| segments[id as usize].count).sum();
            dense.push(count > MAX_LIST_SEGMENTS);
            if count > MAX_LIST_SEGMENTS {
                continue;
            }
            // Nearer rows first, so the search soon has a near segment; each group bounded by
            // its nearest site.
            let mut lane = LANES;
            for &(bound, id) in listed.iter() {
                let site = &segments[id as usize];
                for segment in &site.segments[..site.count] {
                    if lane == LANES {
                        groups.push(SegmentGroup { bound, ..EMPTY_GROUP });
                        lane = 0;
                    }
                    let group = groups.last_mut().expect("a group was pushed");
                    group.bound = group.bound.min(bound);
                    group.centre_x[lane] = segment.centre[0];
                    group.centre_y[lane] = segment.centre[1];
                    group.direction_x[lane] = segment.direction[0];
                    group.direction_y[lane] = segment.direction[1];
                    group.half_length[lane] = segment.half_length;
                    group.site[lane] = id;
                    lane += 1;
                }
            }
        }
        start.push(groups.len() as u32);
    }
}

impl ListContext<'_> {
    /// Calls `found(bound, id)` for site `own` and then every site whose foot lies within
    /// 2 × [`BAND`] + its reach of `own`'s (`bound`: how near its segments come to that foot),
    /// from `own`'s pixel row outwards. `corners` indexes `long_reach` at or before `own`'s
    /// pairs (it is moved past them; sites asked in increasing order can share it).
    #[inline(always)]
    fn for_each_candidate(&self, own: u32, corners: &mut usize, mut found: impl FnMut(f32, u32)) {
        let ListContext { sites, segments, rows, window, long_reach } = *self;
        let site = &sites[own as usize];
        let foot = site.foot;
        found(0.0, own);
        let mut consider = |id: u32| {
            let other = sites[id as usize].foot;
            let reach = segments[id as usize].reach;
            let limit = 2.0 * BAND + reach;
            let distance_sq = (other[0] - foot[0]).powi(2) + (other[1] - foot[1]).powi(2);
            // A little slack for rounding: a segment too many costs only a lane.
            if id != own && distance_sq <= limit * limit * (1.0 + 1e-4) {
                found((distance_sq.sqrt() - reach).max(0.0), id);
            }
        };
        rows.for_each_around_outwards(site.pixel.0 as usize, site.pixel.1 as usize, window, |id| {
            // Corners come from `long_reach` (once, even where also in the window).
            if segments[id as usize].reach <= SEGMENT_HALF_LENGTH {
                consider(id);
            }
        });
        *corners += long_reach[*corners..].partition_point(|&(id, _)| id < own);
        while let Some(&(_, corner)) = long_reach.get(*corners).filter(|&&(id, _)| id == own) {
            consider(corner);
            *corners += 1;
        }
    }
}

#[cfg(test)]
impl EdgeCandidates {
    /// How many sites keep no list (too many candidates).
    pub fn sites_without_list(&self) -> usize {
        self.parts.iter().map(|part| part.dense.iter().filter(|&&dense| dense).count()).sum()
    }

    /// The distance (texels) from `p` to the nearest segment of any site, by brute force.
    pub fn brute_force_distance(&self, p: [f32; 2]) -> f32 {
        let all = self.segments.iter().flat_map(|site| site.segments[..site.count].iter());
        all.map(|segment| segment.offset_from(p).0).fold(f32::INFINITY, f32::min).sqrt()
    }
}

/// Finds a texel's nearest edge segment from the site with its nearest foot point.
pub(super) struct EdgeSearch<'a> {
    pub candidates: &'a EdgeCandidates,
    pub sites: &'a [EdgeSite],
    /// The sites' row index (the search of sites without a list).
    pub rows: &'a SiteRows,
}

impl EdgeSearch<'_> {
    /// Unsigned distance (texels) from the texel centre `p` to the nearest edge segment, and
    /// the unit gradient of the signed distance there (texel space, y down): away from the
    /// nearest edge point outside, towards it inside, the site's outward normal on the edge
    /// itself. `own` is the site with the nearest foot point, within [`BAND`] of `p`.
    pub fn nearest(&self, p: [f32; 2], solid: bool, own: u32) -> (f32, [f32; 2]) {
        let foot = self.sites[own as usize].foot;
        // (Not `hypot`, a library call: this only bounds which groups are measured.)
        let own_distance = ((p[0] - foot[0]).powi(2) + (p[1] - foot[1]).powi(2)).sqrt();
        let best = self.candidates.nearest_of(own, p, own_distance, self.sites, self.rows);
        let (_, id, segment) = best;
        // The offset from the nearest point, by the same arithmetic.
        let (distance_sq, offset) = segment.offset_from(p);
        let distance = distance_sq.sqrt();
        let gradient = if distance > 1e-4 {
            // One division: packed divisions with idle lanes are very slow on some CPUs.
            let inverse = (if solid { -1.0 } else { 1.0 }) / distance;
            [offset[0] * inverse, offset[1] * inverse]
        } else {
            self.sites[id as usize].normal
        };
        (distance, gradient)
    }
}
