//! Bounds of the distance from the texel centres to their nearest foot, from the Voronoi
//! diagram, before any texel is solved (the RGBA8 bake packs in one pass with them).

use super::super::edt::NO_SITE;
use super::FootVoronoi;
use super::rows::RowWalk;

/// The least distance bound (texels) [`FootVoronoi::distance_bounds`] gives a side: texels
/// within a texel or two of the edge may be counted on the wrong side.
const MIN_DISTANCE_BOUND: f64 = 2.0;

impl FootVoronoi {
    /// Bounds of the distance (texels) from the texel centres to their nearest foot, on the
    /// solid side and on the empty side (`solid(x, y)`: texel solidity), before any texel is
    /// solved. Within a Voronoi cell clipped to the rectangle of texel centres the distance to
    /// the cell's site peaks at a corner of the clipped cell: a Voronoi vertex inside (its
    /// circumradius) or a point on the rectangle's border (within half a texel of a border
    /// texel's distance, the distance being 1-Lipschitz). Each such peak is counted on the side
    /// of the texel holding it: a cell runs from its foot on the edge to both sides, and a
    /// segment from the foot changes side only within about a texel of the foot, so only peaks
    /// within a texel or two of the edge can be counted on the wrong side; both bounds are at
    /// least [`MIN_DISTANCE_BOUND`] texels. `None` without feet. The bounds are only an estimate
    /// where the feet are not a real edge's: the caller checks them.
    pub fn distance_bounds(&self, solid: impl Fn(usize, usize) -> bool + Sync) -> Option<[f64; 2]> {
        let (width, height) = (self.width, self.height);
        if self.entry == NO_SITE || width == 0 || height == 0 {
            return None;
        }
        let count = |mut bounds: [f64; 2], (x, y, distance): (usize, usize, f64)| {
            let side = usize::from(!solid(x, y));
            bounds[side] = bounds[side].max(distance);
            bounds
        };
        let merge = |a: [f64; 2], b: [f64; 2]| [a[0].max(b[0]), a[1].max(b[1])];
        let (right, bottom) = (width as f64 - 0.5, height as f64 - 0.5);
        let vertices = || {
            self.vertices
                .iter()
                .filter(|&&[x, y, _]| (0.5..=right).contains(&x) && (0.5..=bottom).contains(&y))
                .map(|&[x, y, radius]| (x as usize, y as usize, radius))
                .fold([MIN_DISTANCE_BOUND; 2], count)
        };
        // The top and bottom rows through the diagram as the texel rows go (a greedy walk per
        // texel would cross as many cells, each step measuring every neighbour).
        let row = |y: usize| {
            let mut walk = RowWalk::default();
            walk.size_for(width);
            let first = self.nearest_from(self.entry, [0.5, y as f64 + 0.5]);
            self.walk_row(y, first, &mut walk);
            let feet = walk.nearest.foot_x[..width].iter().zip(&walk.nearest.foot_y);
            let at = |(x, (&foot_x, &foot_y)): (usize, (&f32, &f32))| {
                let p = [x as f64 + 0.5, y as f64 + 0.5];
                let (dx, dy) = (p[0] - f64::from(foot_x), p[1] - f64::from(foot_y));
                (x, y, (dx * dx + dy * dy).sqrt() + 0.5)
            };
            feet.enumerate().map(at).fold([MIN_DISTANCE_BOUND; 2], count)
        };
        // The left and right columns, each walked from one texel's nearest site to the next's.
        let side = |texels: &mut dyn Iterator<Item = (usize, usize)>| {
            let mut site = self.entry;
            texels
                .map(|(x, y)| {
                    let centre = [x as f64 + 0.5, y as f64 + 0.5];
                    site = self.nearest_from(site, centre);
                    (x, y, self.distance_sq(site, centre).sqrt() + 0.5)
                })
                .fold([MIN_DISTANCE_BOUND; 2], count)
        };
        let ((inner, top), (bottom_row, (left, right_column))) = rayon::join(
            || rayon::join(vertices, || row(0)),
            || {
                rayon::join(
                    || row(height - 1),
                    || {
                        rayon::join(
                            || side(&mut (0..height).map(|y| (0, y))),
                            || side(&mut (0..height).map(|y| (width - 1, y))),
                        )
                    },
                )
            },
        );
        Some([inner, top, bottom_row, left, right_column].into_iter().fold([MIN_DISTANCE_BOUND; 2], merge))
    }
}
