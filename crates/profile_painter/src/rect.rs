//! Pixel rectangles: what an edit touched, in texel indices.

/// A half-open rectangle of pixels `[x0, x1) × [y0, y1)` (columns × rows from the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct DirtyRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl DirtyRect {
    /// The empty rectangle.
    pub const EMPTY: Self = Self { x0: 0, y0: 0, x1: 0, y1: 0 };

    /// The whole `width × height` image.
    pub fn full(width: u32, height: u32) -> Self {
        Self { x0: 0, y0: 0, x1: width, y1: height }
    }

    /// The pixels whose squares meet the real box `[min, max]` (texel coordinates, y down),
    /// clipped to a `width × height` image.
    pub fn covering(min: [f32; 2], max: [f32; 2], width: u32, height: u32) -> Self {
        let clip =
            |v: f32, limit: u32| -> u32 { if v.is_nan() { 0 } else { v.clamp(0.0, limit as f32) as u32 } };
        let rect = Self {
            x0: clip(min[0].floor(), width),
            y0: clip(min[1].floor(), height),
            x1: clip(max[0].ceil(), width),
            y1: clip(max[1].ceil(), height),
        };
        if rect.is_empty() { Self::EMPTY } else { rect }
    }

    /// Whether it holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }

    /// The smallest rectangle holding both.
    pub fn union(self, other: Self) -> Self {
        if self.is_empty() {
            return other;
        }
        if other.is_empty() {
            return self;
        }
        Self {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    /// The pixels in both (empty when they do not meet).
    pub fn intersect(self, other: Self) -> Self {
        let rect = Self {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        };
        if rect.is_empty() { Self::EMPTY } else { rect }
    }

    /// Whether pixel (x, y) lies inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
}
