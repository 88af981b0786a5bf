//! The fixed-point grid of the triangulation's exact predicates: points rounded to steps of
//! 2⁻ᵏ texel with the largest coordinate within 2³⁰, where `orient2d` fits 64 bits and
//! `incircle` 128.

pub(super) fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let (mut low, mut high) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for axis in 0..2 {
            low[axis] = low[axis].min(p[axis]);
            high[axis] = high[axis].max(p[axis]);
        }
    }
    (low, high)
}

/// The fixed-point grid the points are triangulated on: coordinates from the points' lowest
/// corner in steps of 2⁻ᵏ (k the largest that keeps every coordinate within 2³⁰), so that the
/// predicates are exact in 64- and 128-bit integers. At the largest coordinate the step is
/// 2⁻⁷ of an f32 ulp; the triangulation is the Delaunay one of the points so rounded, and points
/// that round to the same grid point are duplicates.
pub(super) struct FixedPoints {
    low: [f64; 2],
    steps_per_unit: f64,
}

/// Largest fixed-point coordinate (see [`FixedPoints`]).
const FIXED_MAX: f64 = (1u64 << 30) as f64;

impl FixedPoints {
    pub(super) fn new(low: [f64; 2], high: [f64; 2]) -> Self {
        let span = (high[0] - low[0]).max(high[1] - low[1]);
        // The largest power of two with span × 2ᵏ ≤ 2³⁰ (2⁻³⁰ steps for a single point).
        let mut steps_per_unit = FIXED_MAX;
        while span * steps_per_unit > FIXED_MAX {
            steps_per_unit *= 0.5;
        }
        Self { low, steps_per_unit }
    }

    /// The grid point nearest to a point of the bounding box (halves rounded up: the offsets
    /// from the lowest corner are never negative, so adding ½ and truncating rounds them, where
    /// `round` is a library call on baseline x86-64).
    pub(super) fn fixed(&self, [x, y]: [f64; 2]) -> [i64; 2] {
        [
            ((x - self.low[0]) * self.steps_per_unit + 0.5) as i64,
            ((y - self.low[1]) * self.steps_per_unit + 0.5) as i64,
        ]
    }
}

/// Twice the signed area of triangle a, b, c (positive counterclockwise, as `orient2d`), exact
/// for coordinates within [0, 2³⁰].
#[inline(always)]
pub(super) fn fixed_orient(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Positive where d lies inside the circle through a, b, c (counterclockwise), zero on it, as
/// `incircle`; exact for coordinates within [0, 2³⁰]: differences within 2³⁰, lifts and
/// cross products within 2⁶¹, their products within 2¹²², the sum within 2¹²⁴.
#[inline(always)]
pub(super) fn fixed_incircle(a: [i64; 2], b: [i64; 2], c: [i64; 2], d: [i64; 2]) -> i128 {
    let [adx, ady] = [a[0] - d[0], a[1] - d[1]];
    let [bdx, bdy] = [b[0] - d[0], b[1] - d[1]];
    let [cdx, cdy] = [c[0] - d[0], c[1] - d[1]];
    let lift = |x: i64, y: i64| i128::from(x * x + y * y);
    lift(adx, ady) * i128::from(bdx * cdy - cdx * bdy)
        + lift(bdx, bdy) * i128::from(cdx * ady - adx * cdy)
        + lift(cdx, cdy) * i128::from(adx * bdy - bdx * ady)
}
