//! Painting operations on a [`Profile`]: anti-aliased brush segments, shapes, flood fill, invert
//! and clear. Each reports the rectangle of pixels it may have changed.
//!
//! Coordinates are in texels on the canvas, x to the right and y **down** (image rows), so pixel
//! (i, j) spans [i, i+1] × [j, j+1] and its centre is (i + 0.5, j + 0.5).

use crate::profile::{COVERAGE_ONE, Profile, SOLID_THRESHOLD, quantize_unit};
use crate::rect::DirtyRect;

/// Smallest brush radius, in texels (a dab still covers about one pixel).
pub const MIN_BRUSH_RADIUS: f32 = 0.5;

/// A round brush.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Brush {
    /// Radius in texels (clamped to at least [`MIN_BRUSH_RADIUS`]).
    pub radius: f32,
    /// 1 = hard edge (anti-aliased over one texel); 0 = smooth falloff from the centre.
    pub hardness: f32,
    /// Peak coverage the brush lays down (paint) or removes (erase), in [0, 1].
    pub opacity: f32,
}

impl Default for Brush {
    fn default() -> Self {
        Self { radius: 8.0, hardness: 1.0, opacity: 1.0 }
    }
}

impl Brush {
    /// Coverage in [0, 1] this brush lays at `distance` texels from its path.
    pub fn falloff(&self, distance: f32) -> f32 {
        let radius = self.radius.max(MIN_BRUSH_RADIUS);
        let hardness = self.hardness.clamp(0.0, 1.0);
        // Box-filtered hard edge: exact area coverage for a straight edge through the pixel.
        let hard = (radius - distance + 0.5).clamp(0.0, 1.0);
        let soft_width = radius * (1.0 - hardness);
        let soft = if soft_width > 1e-3 {
            smoothstep(((radius - distance) / soft_width).clamp(0.0, 1.0))
        } else {
            1.0
        };
        hard.min(soft) * self.opacity.clamp(0.0, 1.0)
    }

    fn reach(&self) -> f32 {
        self.radius.max(MIN_BRUSH_RADIUS) + 1.0
    }
}

fn smoothstep(t: f32) -> f32 {
    t * t * (3.0 - 2.0 * t)
}

/// Whether an operation adds coverage or takes it away.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PaintMode {
    /// Coverage becomes max(old, laid): painting over ink never lightens it.
    #[default]
    Paint,
    /// Coverage becomes min(old, 1 − laid).
    Erase,
}

impl PaintMode {
    fn composite(self, old: u16, laid: u16) -> u16 {
        match self {
            Self::Paint => old.max(laid),
            Self::Erase => old.min(COVERAGE_ONE - laid),
        }
    }
}

/// One painting operation. A stroke is a sequence of [`PaintOp::Segment`]s; because compositing
/// is max/min, overlapping segments of one stroke never build up darker joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PaintOp {
    /// The brush swept from `from` to `to` (a capsule; `from == to` is a single dab). Also the
    /// straight-line tool.
    Segment {
        /// Start point, texels.
        from: [f32; 2],
        /// End point, texels.
        to: [f32; 2],
        /// The brush.
        brush: Brush,
        /// Paint or erase.
        mode: PaintMode,
    },
    /// A filled axis-aligned rectangle between two corners, with exact area anti-aliasing.
    Rectangle {
        /// One corner, texels.
        corner_a: [f32; 2],
        /// The opposite corner, texels.
        corner_b: [f32; 2],
        /// Paint or erase.
        mode: PaintMode,
    },
    /// A filled axis-aligned ellipse, anti-aliased over one texel.
    Ellipse {
        /// Centre, texels.
        center: [f32; 2],
        /// Semi-axes, texels (at least half a texel).
        radii: [f32; 2],
        /// Paint or erase.
        mode: PaintMode,
    },
    /// The 4-connected region of pixels with the seed's solidity becomes fully solid (paint) or
    /// fully empty (erase).
    FloodFill {
        /// Seed pixel (column, row).
        seed: [u32; 2],
        /// Paint or erase.
        mode: PaintMode,
    },
    /// Coverage becomes 1 − coverage everywhere.
    Invert,
    /// Everything becomes empty.
    Clear,
}

impl PaintOp {
    /// Applies the operation without undo tracking; returns the rectangle it may have changed.
    pub fn apply_untracked(&self, profile: &mut Profile) -> DirtyRect {
        self.apply(profile, &mut |_, _| {})
    }

    /// Applies the operation. `before_change` is called once with the rectangle about to change,
    /// before any pixel in it changes (the undo history snapshots it there). Returns that
    /// rectangle.
    pub fn apply(
        &self,
        profile: &mut Profile,
        before_change: &mut dyn FnMut(&Profile, DirtyRect),
    ) -> DirtyRect {
        let (width, height) = (profile.width(), profile.height());
        match *self {
            Self::Segment { from, to, brush, mode } => {
                let reach = brush.reach();
                let min = [from[0].min(to[0]) - reach, from[1].min(to[1]) - reach];
                let max = [from[0].max(to[0]) + reach, from[1].max(to[1]) + reach];
                let rect = DirtyRect::covering(min, max, width, height);
                before_change(profile, rect);
                paint_rect(profile, rect, mode, |p| brush.falloff(distance_to_segment(p, from, to)));
                rect
            }
            Self::Rectangle { corner_a, corner_b, mode } => {
                let lo = [corner_a[0].min(corner_b[0]), corner_a[1].min(corner_b[1])];
                let hi = [corner_a[0].max(corner_b[0]), corner_a[1].max(corner_b[1])];
                let rect = DirtyRect::covering(lo, hi, width, height);
                before_change(profile, rect);
                paint_rect(profile, rect, mode, |p| {
                    let overlap = |axis: usize| {
                        ((p[axis] + 0.5).min(hi[axis]) - (p[axis] - 0.5).max(lo[axis])).clamp(0.0, 1.0)
                    };
                    overlap(0) * overlap(1)
                });
                rect
            }
            Self::Ellipse { center, radii, mode } => {
                let radii = radii.map(|r| r.abs().max(MIN_BRUSH_RADIUS));
                let min = [center[0] - radii[0] - 1.0, center[1] - radii[1] - 1.0];
                let max = [center[0] + radii[0] + 1.0, center[1] + radii[1] + 1.0];
                let rect = DirtyRect::covering(min, max, width, height);
                before_change(profile, rect);
                paint_rect(profile, rect, mode, |p| {
                    (0.5 - ellipse_signed_distance(p, center, radii)).clamp(0.0, 1.0)
                });
                rect
            }
            Self::FloodFill { seed, mode } => {
                if seed[0] >= width || seed[1] >= height {
                    return DirtyRect::EMPTY;
                }
                let (spans, rect) = flood_region(profile, seed);
                before_change(profile, rect);
                let value = match mode {
                    PaintMode::Paint => COVERAGE_ONE,
                    PaintMode::Erase => 0,
                };
                for (row, x0, x1) in spans {
                    let start = profile.index(x0, row);
                    profile.coverage_mut()[start..start + (x1 - x0) as usize].fill(value);
                }
                rect
            }
            Self::Invert => {
                let rect = DirtyRect::full(width, height);
                before_change(profile, rect);
                profile.coverage_mut().iter_mut().for_each(|c| *c = COVERAGE_ONE - *c);
                rect
            }
            Self::Clear => {
                let rect = DirtyRect::full(width, height);
                before_change(profile, rect);
                profile.coverage_mut().fill(0);
                rect
            }
        }
    }
}

/// Composites `laid_at(pixel centre)` ∈ [0, 1] into every pixel of `rect`.
fn paint_rect(profile: &mut Profile, rect: DirtyRect, mode: PaintMode, laid_at: impl Fn([f32; 2]) -> f32) {
    let width = profile.width() as usize;
    let coverage = profile.coverage_mut();
    for row in rect.y0..rect.y1 {
        let line = &mut coverage[row as usize * width..][..width];
        for column in rect.x0..rect.x1 {
            let laid = quantize_unit(laid_at([column as f32 + 0.5, row as f32 + 0.5]));
            if laid > 0 {
                let c = &mut line[column as usize];
                *c = mode.composite(*c, laid);
            }
        }
    }
}

/// Euclidean distance from `p` to the segment `a`–`b` (a point when they coincide).
pub fn distance_to_segment(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let length_sq = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if length_sq > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / length_sq).clamp(0.0, 1.0) } else { 0.0 };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1]];
    (d[0] * d[0] + d[1] * d[1]).sqrt()
}

/// First-order signed distance to an ellipse (negative inside), accurate near its boundary.
fn ellipse_signed_distance(p: [f32; 2], center: [f32; 2], radii: [f32; 2]) -> f32 {
    let q = [(p[0] - center[0]) / radii[0], (p[1] - center[1]) / radii[1]];
    let length = (q[0] * q[0] + q[1] * q[1]).sqrt();
    if length < 1e-6 {
        return -radii[0].min(radii[1]);
    }
    // f = |q| − 1 and |∇f| = |(qx / rx, qy / ry)| / |q|.
    let gradient = [q[0] / radii[0], q[1] / radii[1]];
    let gradient_length = (gradient[0] * gradient[0] + gradient[1] * gradient[1]).sqrt() / length;
    (length - 1.0) / gradient_length
}

/// The 4-connected region of pixels with the seed's solidity, as row spans `(row, x0, x1)`, and
/// its bounding rectangle.
fn flood_region(profile: &Profile, seed: [u32; 2]) -> (Vec<(u32, u32, u32)>, DirtyRect) {
    let (width, height) = (profile.width(), profile.height());
    let target = profile.is_solid(seed[0], seed[1]);
    let matches = |x: u32, y: u32| (profile.coverage()[profile.index(x, y)] >= SOLID_THRESHOLD) == target;
    let mut visited = vec![0u64; (width as usize * height as usize).div_ceil(64)];
    let mut is_visited = |x: u32, y: u32, mark: bool| {
        let index = profile.index(x, y);
        let (word, bit) = (index / 64, 1u64 << (index % 64));
        let was = visited[word] & bit != 0;
        if mark {
            visited[word] |= bit;
        }
        was
    };
    let mut spans = Vec::new();
    let mut rect = DirtyRect::EMPTY;
    let mut stack = vec![seed];
    while let Some([x, y]) = stack.pop() {
        if is_visited(x, y, false) || !matches(x, y) {
            continue;
        }
        let mut x0 = x;
        while x0 > 0 && matches(x0 - 1, y) && !is_visited(x0 - 1, y, false) {
            x0 -= 1;
        }
        let mut x1 = x + 1;
        while x1 < width && matches(x1, y) && !is_visited(x1, y, false) {
            x1 += 1;
        }
        for xi in x0..x1 {
            is_visited(xi, y, true);
        }
        spans.push((y, x0, x1));
        rect = rect.union(DirtyRect { x0, y0: y, x1, y1: y + 1 });
        for ny in [y.wrapping_sub(1), y + 1] {
            if ny >= height {
                continue;
            }
            // Push one seed per run of matching, unvisited pixels in the neighbouring row.
            let mut xi = x0;
            while xi < x1 {
                if matches(xi, ny) && !is_visited(xi, ny, false) {
                    stack.push([xi, ny]);
                    while xi < x1 && matches(xi, ny) {
                        xi += 1;
                    }
                } else {
                    xi += 1;
                }
            }
        }
    }
    (spans, rect)
}
