//! Finding the edge sites: every pixel the edge crosses, its first normal (the coverage
//! gradient) and its foot (the edge's offset from the pixel centre, `edgedf`).

use rayon::prelude::*;

use super::{DomainCoverage, EdgeSite, binary_pattern};
use crate::profile::{COVERAGE_ONE, SOLID_THRESHOLD};

/// Pixels per run checked at once when skipping uniform parts of a row.
const SKIP_RUN: usize = 32;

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
    /// Every edge site of a `width × height` domain, in row order, in a list of exactly their
    /// number: each band of rows first lists its sites' pixels (4 bytes each), then every site
    /// is made straight into its place (lists of sites grown by doubling and merged held up to
    /// three times the sites' memory).
    pub fn find_sites(&self, width: usize, height: usize) -> Vec<EdgeSite> {
        const BAND: usize = 16;
        let (pad, profile_height) = (self.pad as usize, self.profile.height() as usize);
        let x_end = (self.profile.width() as i64 + 1).min(width as i64);
        // A domain is at most 32 768 × 49 152 pixels (MAX_SIDE and MAX_PAD_TEXELS).
        assert!(width < 1 << 16 && height < 1 << 16, "domain {width}×{height}");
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
        let pixels: Vec<(u16, u16)> = pixels.concat();
        let mut sites = Vec::new();
        pixels.par_iter().map(|&(x, y)| self.site(i64::from(x), i64::from(y))).collect_into_vec(&mut sites);
        sites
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

    /// Stored coverage of the 3 × 3 pixels around domain pixel (x, y), row by row: read straight
    /// from the profile's rows inside it, through [`Self::raw`] (the axis mirror, empty beyond)
    /// at its borders.
    #[inline(always)]
    pub(super) fn raw_neighbourhood(&self, x: i64, y: i64) -> [u16; 9] {
        let (w, h) = (self.profile.width() as i64, self.profile.height() as i64);
        let j = y - self.pad;
        if x >= 1 && x + 1 < w && j >= 1 && j + 1 < h {
            let coverage = self.profile.coverage();
            return std::array::from_fn(|k| {
                let (dx, dy) = (k as i64 % 3 - 1, k as i64 / 3 - 1);
                coverage[((j + dy) * w + x + dx) as usize]
            });
        }
        std::array::from_fn(|k| self.raw(x + k as i64 % 3 - 1, y + k as i64 / 3 - 1))
    }

    /// The edge site at domain pixel (x, y): its first normal and foot from the 3 × 3 coverages
    /// ([`first_normal_and_offset`]; where all nine are 0 or 1, from the table of the 512
    /// binary patterns that the same function made).
    pub fn site(&self, x: i64, y: i64) -> EdgeSite {
        let raw = self.raw_neighbourhood(x, y);
        let (normal, offset) = match binary_pattern(&raw) {
            Some(pattern) => binary_first_sites()[usize::from(pattern)],
            None => first_normal_and_offset(&coverage_of(&raw), |dx, dy| {
                self.raw(x + dx, y + dy) >= SOLID_THRESHOLD
            }),
        };
        EdgeSite::at_offset((x as u16, y as u16), normal, offset)
    }
}

/// Stored coverages as coverages in [0, 1] (as [`DomainCoverage::at`] divides them).
#[inline(always)]
pub(super) fn coverage_of(raw: &[u16; 9]) -> [f32; 9] {
    raw.map(|r| r as f32 / COVERAGE_ONE as f32)
}

/// A site's first outward normal and its edge's offset from the pixel centre (texels, as
/// [`EdgeSite::at_offset`] takes them), from the 3 × 3 coverages `around` (row by row) and
/// whether the pixel at (dx, dy) from it is solid.
fn first_normal_and_offset(around: &[f32; 9], solid_at: impl Fn(i64, i64) -> bool) -> ([f32; 2], f32) {
    let c = |dx: i64, dy: i64| around[((dy + 1) * 3 + dx + 1) as usize];
    let s2 = std::f32::consts::SQRT_2;
    let gx = (c(1, -1) + s2 * c(1, 0) + c(1, 1)) - (c(-1, -1) + s2 * c(-1, 0) + c(-1, 1));
    let gy = (c(-1, 1) + s2 * c(0, 1) + c(1, 1)) - (c(-1, -1) + s2 * c(0, -1) + c(1, -1));
    let length = (gx * gx + gy * gy).sqrt();
    if length < 1e-6 {
        // A symmetric neighbourhood has no coverage gradient: a line one pixel thick, a lone
        // pixel, a checkerboard. The edge then lies on the border with a 4-neighbour on the
        // other side of the threshold: half a texel towards it.
        let solid = solid_at(0, 0);
        let border =
            [(0i64, -1i64), (0, 1), (1, 0), (-1, 0)].into_iter().find(|&(dx, dy)| solid_at(dx, dy) != solid);
        return match border {
            Some((dx, dy)) => {
                let towards = [dx as f32, dy as f32];
                // Outward runs from solid to empty: towards the border from a solid pixel.
                if solid { (towards, -0.5) } else { ([-towards[0], -towards[1]], 0.5) }
            }
            None => ([1.0, 0.0], 0.0),
        };
    }
    // Coverage grows into the solid, so the outward normal is against its gradient.
    let normal = [-gx / length, -gy / length];
    (normal, edge_offset(normal, c(0, 0)))
}

/// [`first_normal_and_offset`] of every binary 3 × 3 pattern ([`binary_pattern`]'s bits), made
/// once: thresholded profiles (noise, text, scans) are all such pixels.
fn binary_first_sites() -> &'static [([f32; 2], f32); 512] {
    static TABLE: std::sync::OnceLock<[([f32; 2], f32); 512]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|pattern| {
            let solid = |k: usize| pattern >> k & 1 == 1;
            let around = std::array::from_fn(|k| if solid(k) { 1.0 } else { 0.0 });
            first_normal_and_offset(&around, |dx, dy| solid(((dy + 1) * 3 + dx + 1) as usize))
        })
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stress::StressProfile;

    /// The table of binary patterns gives every site of the binary stress profiles the normal
    /// and offset that the coverages themselves give, bit for bit (the table's bits and the
    /// neighbourhood's order agree); every site of these profiles is read from the table.
    #[test]
    fn binary_sites_from_the_table_match_their_coverages() {
        for kind in [StressProfile::Noise, StressProfile::Text, StressProfile::Blocks] {
            let profile = kind.profile(64).unwrap();
            let coverage = DomainCoverage { profile: &profile, pad: 2 };
            let sites = coverage.find_sites(profile.width() as usize + 2, profile.height() as usize + 4);
            assert!(sites.len() > 100);
            for site in &sites {
                let (x, y) = (i64::from(site.pixel.0), i64::from(site.pixel.1));
                let raw = coverage.raw_neighbourhood(x, y);
                assert!(binary_pattern(&raw).is_some());
                let around = coverage_of(&raw);
                let (normal, offset) = first_normal_and_offset(&around, |dx, dy| {
                    coverage.raw(x + dx, y + dy) >= SOLID_THRESHOLD
                });
                let direct = EdgeSite::at_offset(site.pixel, normal, offset);
                let bits = |v: [f32; 2]| v.map(f32::to_bits);
                assert_eq!(
                    (bits(site.normal), bits(site.foot)),
                    (bits(direct.normal), bits(direct.foot)),
                    "{kind:?} at ({x}, {y})"
                );
            }
        }
    }
}
