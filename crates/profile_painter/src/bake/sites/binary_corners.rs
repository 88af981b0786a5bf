//! Which binary 3 × 3 neighbourhoods a corner model can match: the corner search's pre-test
//! where every pixel is solid or empty, as thresholded images (scans, text, stippling) are.
//!
//! The corner search (`corners.rs`) accepts a corner only where its model — a wedge with its
//! apex within 0.75 texel of the site pixel's centre (Chebyshev), its two edges turning by more
//! than 60° and crossing at a sine of at least 0.3 — predicts each of the 9 pixels' coverage
//! within 0.06. Where the coverages are all 0 or 1, the wedge's edges may then cross pixels only
//! in slivers, so few of the 512 patterns are possible at all: [`CONVEX_PATTERNS`] lists 17 (no
//! pixel, one corner pixel, two pixels along the block's border, and the 2 × 2 quadrants of
//! pixel-aligned corners), a superset of those some wedge matches, found by a branch and bound
//! over every wedge (the test below). A concave corner's empty part is such a wedge. On binary
//! noise the search is then skipped at nearly every site: it would gather the site's neighbours
//! and pair their normals to find no corner.
//!
//! Pattern bits: those of [`super::binary_pattern`].

/// The patterns that a convex corner model (the intersection of two half-planes) may predict
/// within the corner test's tolerance: those the branch and bound
/// `the_binary_patterns_are_those_a_wedge_can_match` cannot rule out (a superset: it stops
/// splitting boxes of wedges at a finite size).
const CONVEX_PATTERNS: PatternSet = [
    0x0040_0010_0800_025b,
    0x0000_0000_0000_0101,
    0x0000_0000_0000_0000,
    0x0000_0000_0100_0001,
    0x0000_0001_0000_0001,
    0x0000_0000_0000_0000,
    0x0001_0000_0000_0001,
    0x0000_0000_0000_0000,
];

/// A set of binary patterns, bit `p % 64` of word `p / 64` for pattern `p`.
type PatternSet = [u64; 8];

/// Whether `set` holds `pattern`.
#[inline(always)]
fn holds(set: &PatternSet, pattern: u16) -> bool {
    set[usize::from(pattern) / 64] >> (pattern % 64) & 1 == 1
}

/// Whether a convex corner model can match binary `pattern`.
#[inline(always)]
pub(super) fn convex_possible(pattern: u16) -> bool {
    holds(&CONVEX_PATTERNS, pattern)
}

/// Whether a concave corner model (the union of two half-planes) can match binary `pattern`:
/// its empty part is the convex wedge of the opposite normals, which turn alike, so the
/// pattern's complement must be a convex one.
#[inline(always)]
pub(super) fn concave_possible(pattern: u16) -> bool {
    convex_possible(!pattern & 0x1ff)
}

#[cfg(test)]
mod tests {
    use super::super::corners::{CORNER_COS, CORNER_COVERAGE_TOLERANCE, CORNER_REACH, MIN_CORNER_SINE};
    use super::*;
    use rayon::prelude::*;
    use std::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2, TAU};

    /// The corner test's coverage tolerance, with a margin for its f32 arithmetic (it clips
    /// each pixel in the pixel's own coordinates).
    const TOLERANCE: f64 = CORNER_COVERAGE_TOLERANCE as f64 + 1e-3;

    /// How far beyond [`CORNER_REACH`] a model's apex may lie: the search checks the reach on
    /// the crossing computed in f32 texel coordinates, while the model's edges pass through
    /// the feet; near 32 768 texels an ulp is 0.004 and the crossing's error, divided by a sine
    /// down to 0.3, up to about 0.03.
    const APEX_ROUNDING: f64 = 0.05;

    /// A box of wedges is split until its pixels' coverages are decided and spread less than
    /// this: the smaller, the fewer patterns listed that no wedge matches, and the longer the
    /// search (0.1: 25 patterns, among them three pixels in a line, which every straight edge
    /// along pixel borders shows; 0.05: 17 patterns in 20 million boxes).
    const DECIDED_SPREAD: f64 = 0.05;

    /// Area of pixel [ox, ox + 1] × [oy, oy + 1] inside both half-planes n·(x − apex) ≤ 0.
    fn wedge_area(apex: [f64; 2], normals: [[f64; 2]; 2], origin: [f64; 2]) -> f64 {
        let mut polygon = [[0.0f64; 2]; 8];
        for (k, c) in [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]].iter().enumerate() {
            polygon[k] = [origin[0] + c[0] - apex[0], origin[1] + c[1] - apex[1]];
        }
        let mut count = 4;
        for n in normals {
            let (mut clipped, mut kept) = ([[0.0f64; 2]; 8], 0);
            for k in 0..count {
                let (a, b) = (polygon[k], polygon[(k + 1) % count]);
                let (da, db) = (n[0] * a[0] + n[1] * a[1], n[0] * b[0] + n[1] * b[1]);
                if da <= 0.0 {
                    clipped[kept] = a;
                    kept += 1;
                }
                if (da < 0.0) != (db < 0.0) && da != db {
                    let t = da / (da - db);
                    clipped[kept] = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                    kept += 1;
                }
            }
            (polygon, count) = (clipped, kept);
        }
        let twice: f64 = (0..count)
            .map(|k| {
                let (a, b) = (polygon[k], polygon[(k + 1) % count]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        0.5 * twice.abs()
    }

    /// Whether some turn in [lo, hi] (radians) is one the corner search takes: more than 60°
    /// (cos < [`CORNER_COS`]) with a sine of at least [`MIN_CORNER_SINE`] in size (both widened
    /// by 0.1° for f32 rounding).
    fn turn_allowed(lo: f64, hi: f64) -> bool {
        if hi - lo >= TAU {
            return true;
        }
        let margin = 0.1f64.to_radians();
        let (least, sine) = (f64::from(CORNER_COS).acos(), f64::from(MIN_CORNER_SINE).asin());
        let arcs = [(least - margin, PI - sine + margin), (PI + sine - margin, TAU - least + margin)];
        let shift = (lo / TAU).floor() * TAU;
        (-1..=2).any(|turns| {
            arcs.iter().any(|&(a, b)| {
                let (a, b) = (a + shift + f64::from(turns) * TAU, b + shift + f64::from(turns) * TAU);
                lo <= b && a <= hi
            })
        })
    }

    /// A box of wedges: apex within `apex_half` (Chebyshev) of `apex`, the normals' angles
    /// within `angle_half` of `angles`.
    #[derive(Clone, Copy)]
    struct Wedges {
        apex: [f64; 2],
        apex_half: f64,
        angles: [f64; 2],
        angle_half: [f64; 2],
    }

    impl Wedges {
        /// The box halved across `apex` (four quarters) or across one angle (two halves).
        fn split(self, apex: bool) -> Vec<Wedges> {
            if apex {
                let h = 0.5 * self.apex_half;
                return [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
                    .map(|(sx, sy)| Wedges {
                        apex: [self.apex[0] + sx * h, self.apex[1] + sy * h],
                        apex_half: h,
                        ..self
                    })
                    .to_vec();
            }
            let which = usize::from(self.angle_half[1] > self.angle_half[0]);
            let h = 0.5 * self.angle_half[which];
            [-1.0, 1.0]
                .map(|sign| {
                    let (mut angles, mut angle_half) = (self.angles, self.angle_half);
                    angles[which] += sign * h;
                    angle_half[which] = h;
                    Wedges { angles, angle_half, ..self }
                })
                .to_vec()
        }
    }

    /// Every pattern some wedge of `wedges` may match, added to `found`; returns the boxes
    /// visited. Each pixel's coverage over the box lies within a spread of its value at the
    /// box's centre, summed over the two edge lines: none from a line that stays clear of the
    /// pixel (its points near the pixel move by at most the apex's shift plus R·dθ, R the
    /// farthest the pixel reaches from the apex); else a shift v of the apex moves the coverage
    /// by at most |v| times the line's length near the pixel, and a turn dθ of the line about
    /// the apex by at most dθ R². Wedges with the angles swapped, or with the apex below the
    /// diagonal x = y, are the same or mirrored ones and are skipped.
    fn search(wedges: Wedges, found: &mut PatternSet) -> u64 {
        let Wedges { apex, apex_half, angles, angle_half } = wedges;
        let turn = angles[0] - angles[1];
        let skipped = angles[0] - angle_half[0] > angles[1] + angle_half[1]
            || apex[1] + apex_half < apex[0] - apex_half
            || !turn_allowed(turn - angle_half[0] - angle_half[1], turn + angle_half[0] + angle_half[1]);
        if skipped {
            return 1;
        }
        let normals = angles.map(|a| [a.cos(), a.sin()]);
        let shift = SQRT_2 * apex_half;
        let translation = shift * (SQRT_2 + 2.0 * shift);
        let (mut pattern, mut ambiguous) = (0u16, 0u16);
        let (mut widest, mut widest_translation) = (0.0f64, 0.0f64);
        for k in 0..9 {
            let origin = [(k % 3) as f64 - 1.0, (k / 3) as f64 - 1.0];
            let area = wedge_area(apex, normals, origin);
            let reach = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
                .iter()
                .map(|c| {
                    let dx = (origin[0] + c[0] - apex[0]).abs() + apex_half;
                    let dy = (origin[1] + c[1] - apex[1]).abs() + apex_half;
                    dx.hypot(dy)
                })
                .fold(0.0, f64::max);
            let centre = [origin[0] + 0.5 - apex[0], origin[1] + 0.5 - apex[1]];
            let (mut spread, mut spread_translation) = (0.0, 0.0);
            for (n, h) in normals.iter().zip(angle_half) {
                let clear = (n[0] * centre[0] + n[1] * centre[1]).abs();
                if clear <= FRAC_1_SQRT_2 + shift + reach * h {
                    spread += translation + reach * reach * h;
                    spread_translation += translation;
                }
            }
            if spread > widest {
                (widest, widest_translation) = (spread, spread_translation);
            }
            match (area - spread <= TOLERANCE, area + spread >= 1.0 - TOLERANCE) {
                (false, false) => return 1,
                (false, true) => pattern |= 1 << k,
                (true, false) => {}
                (true, true) => ambiguous |= 1 << k,
            }
        }
        // Decided (or so small that it will not be): every pattern its undecided pixels allow.
        if widest < 0.02 || (ambiguous == 0 && widest < DECIDED_SPREAD) {
            for p in (0..512u16).filter(|p| p & !ambiguous == pattern) {
                insert(found, p);
            }
            return 1;
        }
        let parts = wedges.split(widest_translation >= widest - widest_translation);
        1 + parts.into_iter().map(|part| search(part, found)).sum::<u64>()
    }

    /// Adds `pattern` to `set`.
    fn insert(set: &mut PatternSet, pattern: u16) {
        set[usize::from(pattern) / 64] |= 1 << (pattern % 64);
    }

    /// `pattern` with pixel (dx, dy) moved to `to(dx, dy)`.
    fn moved(pattern: u16, to: impl Fn(i32, i32) -> (i32, i32)) -> u16 {
        (0..9).filter(|k| pattern >> k & 1 == 1).fold(0, |moved, k| {
            let (dx, dy) = to(k % 3 - 1, k / 3 - 1);
            moved | 1 << ((dy + 1) * 3 + dx + 1)
        })
    }

    /// The patterns [`CONVEX_PATTERNS`] lists are exactly those the branch and bound finds a
    /// wedge may match (apex within [`CORNER_REACH`] and [`APEX_ROUNDING`] of the site pixel's
    /// centre; the pixel spans [0, 1]²). The search covers the apexes of one quarter, [0.5, 1.3]²,
    /// above its diagonal;
    /// turning the wedges by 90° about the pixel's centre and mirroring them in the diagonal
    /// covers the rest (the limits on their turn do not change) and moves the patterns alike.
    #[test]
    fn the_binary_patterns_are_those_a_wedge_can_match() {
        let half = (f64::from(CORNER_REACH) + APEX_ROUNDING) / 2.0;
        let start = Wedges {
            apex: [0.5 + half, 0.5 + half],
            apex_half: half,
            angles: [PI, PI],
            angle_half: [PI, PI],
        };
        let mut parts = vec![start];
        for _ in 0..4 {
            parts = parts.into_iter().flat_map(|part| part.split(false)).collect();
        }
        let (quarter, boxes) = parts
            .into_par_iter()
            .map(|part| {
                let mut found = PatternSet::default();
                let boxes = search(part, &mut found);
                (found, boxes)
            })
            .reduce(
                || (PatternSet::default(), 0),
                |(a, m), (b, n)| (std::array::from_fn(|w| a[w] | b[w]), m + n),
            );
        let mut found = PatternSet::default();
        for p in (0..512u16).filter(|&p| holds(&quarter, p)) {
            for mut q in [p, moved(p, |x, y| (y, x))] {
                for _ in 0..4 {
                    insert(&mut found, q);
                    q = moved(q, |x, y| (-y, x));
                }
            }
        }
        let count: u32 = found.iter().map(|w| w.count_ones()).sum();
        println!("{count} patterns from {boxes} boxes: {found:#018x?}");
        assert_eq!(found, CONVEX_PATTERNS, "regenerate CONVEX_PATTERNS from the list printed above");
    }
}
