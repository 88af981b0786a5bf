//! Analytic ground truth for the renderer: profiles whose exact 2-D distance is known in closed
//! form, rasterized with anti-aliasing, and exact ray intersections with the contract's solid
//! (CONTRACT §2) computed in f64 from those closed forms — independent of the rest of this
//! crate (its own rays, its own distance, its own root finding). The accuracy tests and
//! `revbump bench accuracy` measure the renderer against it.

use profile_painter::Profile;
use rayon::prelude::*;

/// A profile shape with an exact signed distance in the meridian half-plane (r ≥ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Sphere: a half-disc on the axis, centre height `cy`, radius `radius`.
    Sphere {
        /// Centre height.
        cy: f64,
        /// Radius.
        radius: f64,
    },
    /// Cylinder: r ≤ radius, y0 ≤ y ≤ y1.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Bottom.
        y0: f64,
        /// Top.
        y1: f64,
    },
    /// Cone: the triangle (0, y0), (radius, y0), (0, y1).
    Cone {
        /// Base radius.
        radius: f64,
        /// Base height.
        y0: f64,
        /// Apex height.
        y1: f64,
    },
    /// Torus: a disc of radius `minor` centred at (major, cy).
    Torus {
        /// Distance of the tube's centre from the axis.
        major: f64,
        /// Tube radius.
        minor: f64,
        /// Centre height.
        cy: f64,
    },
}

fn length(x: f64, y: f64) -> f64 {
    x.hypot(y)
}

impl Shape {
    /// The four test shapes, fitting a profile of width 1 and height `height`.
    pub fn all(height: f64) -> [(&'static str, Shape); 4] {
        let mid = 0.5 * height;
        [
            ("sphere", Shape::Sphere { cy: mid, radius: 0.42 }),
            ("cylinder", Shape::Cylinder { radius: 0.37, y0: mid - 0.33, y1: mid + 0.31 }),
            ("cone", Shape::Cone { radius: 0.43, y0: mid - 0.3, y1: mid + 0.36 }),
            ("torus", Shape::Torus { major: 0.5, minor: 0.21, cy: mid }),
        ]
    }

    /// Exact signed distance at (r, y), r ≥ 0, negative inside (the axis is not a boundary:
    /// the shape is mirrored across it, as the solid of revolution is).
    pub fn distance(&self, r: f64, y: f64) -> f64 {
        match *self {
            Shape::Sphere { cy, radius } => length(r, y - cy) - radius,
            Shape::Cylinder { radius, y0, y1 } => {
                let half = 0.5 * (y1 - y0);
                let qx = r.abs() - radius;
                let qy = (y - 0.5 * (y0 + y1)).abs() - half;
                length(qx.max(0.0), qy.max(0.0)) + qx.max(qy).min(0.0)
            }
            Shape::Cone { radius, y0, y1 } => {
                // The isosceles triangle (−R, y0), (R, y0), (0, y1), mirrored across the axis.
                triangle_distance([(-radius, y0), (radius, y0), (0.0, y1)], (r, y))
            }
            Shape::Torus { major, minor, cy } => length(r - major, y - cy) - minor,
        }
    }

    /// Rasterizes the shape into a `width` × `height` profile with `samples`² supersampling
    /// (anti-aliased coverage).
    pub fn rasterize(&self, width: u32, height: u32, samples: u32) -> Profile {
        let texel = 1.0 / width as f64;
        let total = (samples * samples) as f32;
        Profile::from_fn(width, height, |i, j| {
            let mut inside = 0u32;
            for sy in 0..samples {
                for sx in 0..samples {
                    let r = (i as f64 + (sx as f64 + 0.5) / samples as f64) * texel;
                    let y = (height as f64 - j as f64 - (sy as f64 + 0.5) / samples as f64) * texel;
                    if self.distance(r, y) < 0.0 {
                        inside += 1;
                    }
                }
            }
            inside as f32 / total
        })
        .unwrap()
    }
}

/// Exact signed distance to a triangle (vertices in any order).
fn triangle_distance(v: [(f64, f64); 3], p: (f64, f64)) -> f64 {
    let mut best = f64::INFINITY;
    let mut crossings = 0;
    for k in 0..3 {
        let a = v[k];
        let b = v[(k + 1) % 3];
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let (wx, wy) = (p.0 - a.0, p.1 - a.1);
        let t = ((wx * ex + wy * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
        best = best.min(length(wx - ex * t, wy - ey * t));
        // Even–odd rule for the sign.
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) * ex / ey {
            crossings += 1;
        }
    }
    if crossings % 2 == 1 { -best } else { best }
}

/// The variant parameters in f64, and the profile's contract y_top / y_bot.
#[derive(Clone, Copy, Debug)]
pub struct ExactSolid {
    /// The shape.
    pub shape: Shape,
    /// e.
    pub e: f64,
    /// b.
    pub b: f64,
    /// c (∞ allowed).
    pub c: f64,
    /// y_top of the rasterized profile (CONTRACT §1).
    pub y_top: f64,
    /// y_bot of the rasterized profile.
    pub y_bot: f64,
    /// Copies in X and Z.
    pub repeat: [u32; 2],
    /// The repetition pitch 2 R_max (see [`ExactSolid::largest_radius`]).
    pub pitch: f64,
}

impl ExactSolid {
    /// The exact solid of `shape` with the variant `params`, for its rasterized `profile`
    /// (whose ink extent gives y_top and y_bot); `None` for an empty profile.
    pub fn new(shape: Shape, params: &crate::Params, profile: &Profile) -> Option<Self> {
        let (y_top, y_bot) = profile.y_extent()?;
        let mut solid = Self {
            shape,
            e: params.extension as f64,
            b: params.bevel as f64,
            c: params.chamfer.map_or(f64::INFINITY, f64::from),
            y_top: y_top as f64,
            y_bot: y_bot as f64,
            repeat: params.repeat,
            pitch: 0.0,
        };
        solid.pitch = 2.0 * solid.largest_radius();
        Some(solid)
    }
}

/// An exact hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactHit {
    /// Hit point, object space.
    pub position: [f64; 3],
    /// Unit normal of the implicit function there.
    pub normal: [f64; 3],
}

impl ExactSolid {
    fn local(&self, p: [f64; 3]) -> [f64; 3] {
        let centre = |x: f64, n: u32| {
            let n = n as f64;
            let index = (x / self.pitch + 0.5 * n).floor().clamp(0.0, n - 1.0);
            (index + 0.5 - 0.5 * n) * self.pitch
        };
        [p[0] - centre(p[0], self.repeat[0]), p[1], p[2] - centre(p[2], self.repeat[1])]
    }

    /// The implicit function max(f, slab) of the contract's solid at a cell-local point.
    pub fn implicit_local(&self, p: [f64; 3]) -> f64 {
        let r = length(p[0], p[2]);
        let depth = self.y_top - p[1];
        let f = self.shape.distance(r, p[1]) - self.e - self.b * depth.clamp(0.0, self.c);
        let slab = (self.y_bot - self.e - p[1]).max(p[1] - self.y_top - self.e);
        f.max(slab)
    }

    /// The implicit function at any point (repetition included).
    pub fn implicit(&self, p: [f64; 3]) -> f64 {
        self.implicit_local(self.local(p))
    }

    /// The unit normal at a point by central differences of the implicit function.
    pub fn normal(&self, p: [f64; 3]) -> [f64; 3] {
        let local = self.local(p);
        let h = 1e-7;
        let mut g = [0.0; 3];
        for axis in 0..3 {
            let mut plus = local;
            let mut minus = local;
            plus[axis] += h;
            minus[axis] -= h;
            g[axis] = (self.implicit_local(plus) - self.implicit_local(minus)) / (2.0 * h);
        }
        let norm = length(length(g[0], g[1]), g[2]);
        assert!(norm > 0.0 && norm.is_finite(), "the exact normal at {p:?} is undefined");
        g.map(|v| v / norm)
    }

    /// The largest radius of one copy of the solid (CONTRACT §2: half the repetition pitch),
    /// found on the exact distance: for 4001 heights across the slab, the outermost r with
    /// f ≤ 0 (scanned inwards, then bisected).
    pub fn largest_radius(&self) -> f64 {
        let mut largest: f64 = 0.0;
        let (lo, hi) = (self.y_bot - self.e, self.y_top + self.e);
        let f = |r: f64, y: f64| {
            self.shape.distance(r, y) - self.e - self.b * (self.y_top - y).clamp(0.0, self.c)
        };
        for k in 0..=4000 {
            let y = lo + (hi - lo) * k as f64 / 4000.0;
            let mut r = 8.0;
            while r > 0.0 && f(r, y) > 0.0 {
                r -= 1e-3;
            }
            if r <= 0.0 && f(0.0, y) > 0.0 {
                continue;
            }
            let (mut inside, mut outside) = (r.max(0.0), r + 1e-3);
            for _ in 0..50 {
                let mid = 0.5 * (inside + outside);
                if f(mid, y) <= 0.0 { inside = mid } else { outside = mid }
            }
            largest = largest.max(inside);
        }
        largest
    }

    /// The first intersection of the ray `origin + t·dir` (0 ≤ t ≤ t_max) with the solid: the
    /// ray is clipped to the slab and to the repetition grid's extent, then sphere-traced on the
    /// exact distance with the exact Lipschitz bound 1 + b|dir.y| (each copy lies in its own
    /// cell, so cell walls are stepped onto), then bisected to f64 precision.
    pub fn trace(&self, origin: [f64; 3], dir: [f64; 3], t_max: f64) -> Option<ExactHit> {
        let half = 0.5 * self.pitch;
        let low = [-half * self.repeat[0] as f64, self.y_bot - self.e, -half * self.repeat[1] as f64];
        let high = [half * self.repeat[0] as f64, self.y_top + self.e, half * self.repeat[1] as f64];
        let (mut t_enter, mut t_exit) = (0.0f64, t_max);
        for axis in 0..3 {
            if dir[axis] == 0.0 {
                if origin[axis] < low[axis] || origin[axis] > high[axis] {
                    return None;
                }
                continue;
            }
            let a = (low[axis] - origin[axis]) / dir[axis];
            let b = (high[axis] - origin[axis]) / dir[axis];
            t_enter = t_enter.max(a.min(b));
            t_exit = t_exit.min(a.max(b));
        }
        if t_exit < t_enter {
            return None;
        }
        let lipschitz = 1.0 + self.b * dir[1].abs();
        let at = |t: f64| [origin[0] + t * dir[0], origin[1] + t * dir[1], origin[2] + t * dir[2]];
        let wall_distance = |p: [f64; 3]| {
            let mut exit = f64::INFINITY;
            for (axis, n) in [(0usize, self.repeat[0]), (2, self.repeat[1])] {
                if n > 1 && dir[axis] != 0.0 {
                    let local = self.local(p)[axis];
                    let wall = if dir[axis] > 0.0 { half - local } else { -half - local };
                    exit = exit.min(wall / dir[axis]);
                }
            }
            exit.max(0.0)
        };
        // The least step: a ray can only pass through solid unseen where its chord through it
        // is shorter than this (a penetration of ~1e-7 units), far below any tolerance.
        let least_step = 1e-4;
        let mut t = t_enter;
        let mut previous = t;
        while t <= t_exit {
            let p = at(t);
            let value = self.implicit(p);
            if value < 1e-10 {
                // Refine between the last point known outside and here.
                let (mut lo, mut hi) = if value > 0.0 { (t, t) } else { (previous, t) };
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if self.implicit(at(mid)) < 0.0 { hi = mid } else { lo = mid }
                }
                let position = at(0.5 * (lo + hi));
                return Some(ExactHit { position, normal: self.normal(position) });
            }
            previous = t;
            let step = (value / lipschitz).min(wall_distance(p) + 1e-9);
            t += step.max(least_step);
        }
        None
    }
}

/// A contract camera (CONTRACT §3) in f64: the ray through pixel (col, row)'s centre.
#[derive(Clone, Copy, Debug)]
pub struct ExactCamera {
    eye: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
    forward: [f64; 3],
    tan_half: f64,
    size: [u32; 2],
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = length(length(v[0], v[1]), v[2]);
    v.map(|c| c / n)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

impl ExactCamera {
    /// Perspective, up = +Y; looking straight along ±Y, image up is −Z looking down and +Z
    /// looking up (revbump's documented convention where +Y gives no horizon).
    pub fn new(eye: [f64; 3], target: [f64; 3], fovy_degrees: f64, size: [u32; 2]) -> Self {
        let forward = normalize([target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]]);
        let world_up =
            if forward[1].abs() > 0.999_99 { [0.0, 0.0, forward[1].signum()] } else { [0.0, 1.0, 0.0] };
        let right = normalize(cross(forward, world_up));
        let up = cross(right, forward);
        Self { eye, right, up, forward, tan_half: (0.5 * fovy_degrees.to_radians()).tan(), size }
    }

    /// The eye.
    pub fn eye(&self) -> [f64; 3] {
        self.eye
    }

    /// Unit direction through the centre of pixel (col, row), row 0 at the top.
    pub fn ray(&self, col: u32, row: u32) -> [f64; 3] {
        let aspect = self.size[0] as f64 / self.size[1] as f64;
        let x = (2.0 * (col as f64 + 0.5) / self.size[0] as f64 - 1.0) * self.tan_half * aspect;
        let y = (1.0 - 2.0 * (row as f64 + 0.5) / self.size[1] as f64) * self.tan_half;
        normalize([0, 1, 2].map(|k| self.forward[k] + x * self.right[k] + y * self.up[k]))
    }
}

/// Per-pixel agreement between a render's AOVs and the exact solid.
#[derive(Clone, Debug, Default)]
pub struct Agreement {
    /// Pixels the exact solid covers.
    pub object_pixels: usize,
    /// Pixels where the render and the exact solid disagree on hit/miss.
    pub mask_mismatches: usize,
    /// Median distance between rendered and exact hit points, texels.
    pub position_median_texels: f64,
    /// 99th percentile of that distance, texels.
    pub position_p99_texels: f64,
    /// Largest such distance, texels.
    pub position_max_texels: f64,
    /// Median angle between rendered and exact normals, degrees.
    pub normal_median_degrees: f64,
    /// 99th percentile of that angle, degrees.
    pub normal_p99_degrees: f64,
    /// Pixels with a NaN or infinite AOV value (must be 0).
    pub non_finite: usize,
}

impl Agreement {
    /// Mask mismatches as a fraction of object pixels.
    pub fn mismatch_fraction(&self) -> f64 {
        self.mask_mismatches as f64 / self.object_pixels.max(1) as f64
    }
}

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn percentile(values: &mut [f64], fraction: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * fraction).round() as usize]
}

/// The exact hit of every pixel of `camera`'s image (row-major), rays cut at `t_max`.
pub fn exact_hits(camera: &ExactCamera, solid: &ExactSolid, t_max: f64) -> Vec<Option<ExactHit>> {
    let [width, height] = camera.size;
    (0..width * height)
        .into_par_iter()
        .map(|index| solid.trace(camera.eye, camera.ray(index % width, index / width), t_max))
        .collect()
}

/// Compares AOVs `(height, width, 8)` with the exact solid seen through `camera`.
///
/// # Panics
/// If `aov` does not hold one entry per pixel of the camera's image.
pub fn compare(
    aov: &[[f32; 8]],
    camera: &ExactCamera,
    solid: &ExactSolid,
    texel: f64,
    t_max: f64,
) -> Agreement {
    let [width, height] = camera.size;
    assert_eq!(aov.len(), (width * height) as usize, "one AOV entry per pixel");
    compare_hits(aov, &exact_hits(camera, solid, t_max), texel)
}

/// Compares AOVs with precomputed exact hits (one per pixel, as [`exact_hits`] gives).
///
/// # Panics
/// If the lengths differ.
pub fn compare_hits(aov: &[[f32; 8]], exact: &[Option<ExactHit>], texel: f64) -> Agreement {
    assert_eq!(aov.len(), exact.len(), "one AOV entry per exact pixel");
    let mut agreement = Agreement::default();
    let mut positions = Vec::new();
    let mut angles = Vec::new();
    for (rendered, exact) in aov.iter().zip(exact) {
        if rendered.iter().any(|v| !v.is_finite()) {
            agreement.non_finite += 1;
        }
        let hit = rendered[0] != 0.0;
        if exact.is_some() {
            agreement.object_pixels += 1;
        }
        if hit != exact.is_some() {
            agreement.mask_mismatches += 1;
        }
        if let (true, Some(exact)) = (hit, exact) {
            let d = [0, 1, 2].map(|k| rendered[1 + k] as f64 - exact.position[k]);
            positions.push(length(length(d[0], d[1]), d[2]) / texel);
            let dot: f64 = (0..3).map(|k| rendered[4 + k] as f64 * exact.normal[k]).sum();
            angles.push(dot.clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    agreement.position_max_texels = positions.iter().cloned().fold(0.0, f64::max);
    agreement.position_p99_texels = percentile(&mut positions.clone(), 0.99);
    agreement.position_median_texels = median(&mut positions);
    agreement.normal_median_degrees = median(&mut angles.clone());
    agreement.normal_p99_degrees = percentile(&mut angles, 0.99);
    agreement
}
