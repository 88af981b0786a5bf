//! The CPU twin of `shader/revolution.wgsl`: the same functions, in the same order, with the
//! same f32 arithmetic and the same texel fetches, multi-threaded over image rows. Used by
//! `--backend cpu`, by tests as the reference the GPU is held to, and where no adapter exists.

use std::f32::consts::TAU;

use glam::{BVec3, Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};
use rayon::prelude::*;

use crate::environment;
use crate::frame::{
    BACKGROUND_SRGB8, FrameUniforms, PLANAR_CAP, PLANAR_MIN_SLOPE, PLANAR_OVERSHOOT, PLANAR_REACH_TEXELS,
    REFINE_SETTLED, ViewUniforms,
};
use crate::hull::ShapeHull;
use crate::image::RenderImage;
use crate::maps::{ReliefTexels, RenderMaps};
use crate::solid::ShapeBox;

const SHADOW_ITERATIONS: u32 = 48;
const SHADOW_SOFTNESS: f32 = 8.0;
const GROUND_EXTENT: f32 = 3.0;
const GROUND_ALBEDO: Vec3 = Vec3::new(0.55, 0.55, 0.56);
const GROUND_SHADOW_SOFTNESS: f32 = 32.0;

/// What one pixel's march found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct March {
    /// Whether the ray hit the solid.
    pub hit: bool,
    /// Ray parameter of the hit (object units along the unit direction).
    pub t: f32,
    /// March iterations plus bisection steps spent.
    pub steps: u32,
}

/// One pixel's result: colour (sRGB, 8-bit) and the 8 AOV channels (CONTRACT §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelResult {
    /// sRGB colour with alpha.
    pub colour: [u8; 4],
    /// hit, x, y, z, nx, ny, nz, steps.
    pub aov: [f32; 8],
}

/// The shader's view of the scene: uniforms plus the maps (its "textures").
pub struct CpuShader<'a> {
    frame: &'a FrameUniforms,
    maps: &'a RenderMaps,
    variant: Vec4,
    profile: Vec4,
    domain: Vec4,
    decode: Vec4,
    relief: Vec4,
    light: Vec4,
    base_colour: Vec4,
    material: Vec4,
    steps: Vec4,
    counts: Vec4,
    flags: Vec4,
    box_min: Vec4,
    box_max: Vec4,
    eye: Vec4,
    footprint: Vec2,
    object_from_view: Mat4,
    /// The proxy the GPU rasterizes (by its front faces where `steps.w` = 1).
    hull: ShapeHull,
}

fn lerp2(a: Vec2, b: Vec2, t: f32) -> Vec2 {
    a * (1.0 - t) + b * t
}

fn fract(x: f32) -> f32 {
    x - x.floor()
}

fn srgb_encode(linear: f32) -> f32 {
    let x = linear.clamp(0.0, 1.0);
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// Rounds a unorm value to 8 bits as a render target does.
fn unorm8(value: f32) -> u8 {
    (value.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

impl<'a> CpuShader<'a> {
    /// Binds the uniforms and maps, for the box drawn as `frame.solid.steps[3]` says (what an
    /// engine draws with the exported shape box: its back faces).
    pub fn new(frame: &'a FrameUniforms, maps: &'a RenderMaps) -> Self {
        let (box_min, box_max) =
            (Vec3::from_slice(&frame.solid.box_min), Vec3::from_slice(&frame.solid.box_max));
        let hull = ShapeHull::of_box(Vec2::new(box_max.x, box_max.z), box_min.y, box_max.y);
        Self::bind(frame, maps, hull, *frame)
    }

    /// Binds the uniforms and maps for `shape_box` drawn as the renderer draws it: its proxy,
    /// by the faces [`FrameUniforms::drawing_proxy`] picks.
    pub fn with_proxy(frame: &'a FrameUniforms, maps: &'a RenderMaps, shape_box: &ShapeBox) -> Self {
        Self::bind(frame, maps, shape_box.hull, frame.drawing_proxy(shape_box))
    }

    fn bind(frame: &'a FrameUniforms, maps: &'a RenderMaps, hull: ShapeHull, drawn: FrameUniforms) -> Self {
        Self {
            frame,
            maps,
            variant: Vec4::from(frame.solid.variant),
            profile: Vec4::from(frame.solid.profile),
            domain: Vec4::from(frame.solid.shape_domain),
            decode: Vec4::from(frame.solid.decode),
            relief: Vec4::from(frame.solid.relief),
            light: Vec4::from(frame.solid.light),
            base_colour: Vec4::from(frame.solid.base_colour),
            material: Vec4::from(frame.solid.material),
            steps: Vec4::from(drawn.solid.steps),
            counts: Vec4::from(frame.solid.counts),
            flags: Vec4::from(frame.solid.flags),
            box_min: Vec4::from(frame.solid.box_min),
            box_max: Vec4::from(frame.solid.box_max),
            eye: eye_in_object_space(&frame.view),
            footprint: pixel_footprint(&frame.view, frame.solid.steps[1]),
            object_from_view: frame.view.view_from_object().inverse(),
            hull,
        }
    }

    // ------------------------------------------------------------ sampling

    fn shape_bilinear(&self, s: f32, t: f32) -> Vec4 {
        self.maps.shape_sample(s, t)
    }

    /// (d, ∂/∂r, ∂/∂y) at (r, y) of the meridian half-plane; see the shader.
    pub fn distance_at(&self, r: f32, y: f32) -> Vec3 {
        let tpu = self.domain.x;
        let y_top_map = self.domain.y;
        let r_end = self.domain.z / tpu;
        let y_end = y_top_map - self.domain.w / tpu;
        let q = Vec2::new(r.min(r_end), y.clamp(y_end, y_top_map));
        let texel = self.shape_bilinear(q.x * tpu, (y_top_map - q.y) * tpu);
        let offset = Vec2::new(r, y) - q;
        let offset_sq = offset.dot(offset);
        if offset_sq > 0.0 {
            let dq = texel.z.max(0.0);
            let direction = offset + dq * texel.xy();
            return Vec3::new((offset_sq + dq * dq).sqrt(), direction.x, direction.y);
        }
        Vec3::new(texel.z, texel.x, texel.y)
    }

    fn relief_texel(&self, i: i32, j: i32) -> Vec2 {
        let index = j as usize * self.maps.relief_size[0] as usize + i as usize;
        match &self.maps.relief {
            ReliefTexels::Float(texels) => Vec2::from(texels[index]),
            ReliefTexels::Half(texels) => Vec2::from(texels[index].map(crate::maps::from_half)),
            ReliefTexels::Rgba8(texels) => {
                let raw = Vec2::new(texels[index][0] as f32 / 255.0, texels[index][1] as f32 / 255.0);
                (raw * 255.0 - 128.0) / 127.0 * self.decode.z
            }
        }
    }

    fn relief_bilinear(&self, u: f32, v: f32) -> Vec2 {
        let w = self.relief.z;
        let h = self.relief.w;
        let s = u * w - 0.5;
        let tc = (v * h - 0.5).clamp(0.0, h - 1.0);
        let i0 = s.floor();
        let j0 = tc.floor();
        let fs = s - i0;
        let ft = tc - j0;
        let wi = w as i32;
        let i = (i0 as i32 + wi) % wi;
        let i1 = (i + 1) % wi;
        let j = j0 as i32;
        let j1 = (j + 1).min(h as i32 - 1);
        let top = lerp2(self.relief_texel(i, j), self.relief_texel(i1, j), fs);
        let bottom = lerp2(self.relief_texel(i, j1), self.relief_texel(i1, j1), fs);
        lerp2(top, bottom, ft)
    }

    // ------------------------------------------------------------ the solid

    fn cell_centre(&self, p: Vec3) -> Vec2 {
        let pitch = self.box_min.w;
        let n = self.counts.xy();
        let index = ((Vec2::new(p.x, p.z) / pitch + 0.5 * n).floor()).clamp(Vec2::ZERO, n - 1.0);
        (index + 0.5 - 0.5 * n) * pitch
    }

    fn cell_exit(&self, p: Vec3, centre: Vec2, dir: Vec3) -> f32 {
        let pitch = self.box_min.w;
        let half_pitch = 0.5 * pitch;
        let inner = 0.5 * pitch * self.counts.xy() - 0.25 * pitch;
        let mut exit = 3.0e38f32;
        if self.counts.x > 1.0 && dir.x != 0.0 {
            let wall = centre.x + if dir.x > 0.0 { half_pitch } else { -half_pitch };
            if wall.abs() < inner.x {
                exit = exit.min((wall - p.x) / dir.x);
            }
        }
        if self.counts.y > 1.0 && dir.z != 0.0 {
            let wall = centre.y + if dir.z > 0.0 { half_pitch } else { -half_pitch };
            if wall.abs() < inner.y {
                exit = exit.min((wall - p.z) / dir.z);
            }
        }
        exit.max(0.0)
    }

    /// (f, slab, d − e) at a cell-local point.
    pub fn field(&self, p: Vec3) -> Vec3 {
        self.field_of(p, self.distance_at(Vec2::new(p.x, p.z).length(), p.y).x)
    }

    /// [`Self::field`] at `p` from its distance `d`; see the shader's `field_of`.
    fn field_of(&self, p: Vec3, d: f32) -> Vec3 {
        let e = self.variant.x;
        let depth = self.profile.x - p.y;
        let f = d - e - self.variant.y * depth.clamp(0.0, self.variant.z);
        let slab = (self.profile.y - e - p.y).max(p.y - self.profile.x - e);
        Vec3::new(f, slab, d - e)
    }

    /// ∇f at `p` from its [`Self::distance_at`], not unit; see the shader's `f_gradient`.
    fn f_gradient(&self, p: Vec3, dist: Vec3) -> Vec3 {
        let mut g = Vec2::new(dist.y, dist.z);
        let g_length = g.length();
        if g_length > 0.0 {
            g /= g_length;
        }
        let r = Vec2::new(p.x, p.z).length();
        let radial = if r > 1.0e-7 { Vec2::new(p.x, p.z) / r } else { Vec2::ZERO };
        let depth = self.profile.x - p.y;
        let bevel = if depth > 0.0 && depth < self.variant.z { self.variant.y } else { 0.0 };
        Vec3::new(g.x * radial.x, g.y + bevel, g.x * radial.y)
    }

    fn inside_value(&self, p: Vec3) -> f32 {
        let v = self.field(p);
        v.x.max(v.y)
    }

    fn step_bound(&self, v: Vec3, dir: Vec3) -> f32 {
        if self.flags.x == 1.0 {
            return v.z.max(v.y);
        }
        self.safe_bound(v, dir)
    }

    /// A safe step from the meridian half-plane; see the shader's `meridian_step`.
    fn meridian_step(&self, p: Vec3, dir: Vec3, f: f32) -> f32 {
        if self.flags.x == 1.0 {
            return 0.0;
        }
        meridian_step(p, dir, f, self.variant.y)
    }

    fn safe_bound(&self, v: Vec3, dir: Vec3) -> f32 {
        let lipschitz = 1.0 + self.variant.y * dir.y.abs();
        (v.x / lipschitz).max(v.y)
    }

    /// The ray's interval where the solid may lie, (t_enter ≥ 0, t_exit), empty when t_exit <
    /// t_enter: the shape box, and for one copy also the cylinder r ≤ R_max holding the revolved
    /// solid; see the shader's `solid_interval`.
    pub fn solid_interval(&self, origin: Vec3, dir: Vec3) -> Vec2 {
        let span = self.box_interval(origin, dir);
        if self.repeated() {
            return span;
        }
        clip_to_cylinder(span, origin, dir, self.box_max.w)
    }

    /// Whether the solid is repeated on a grid of more than one copy.
    fn repeated(&self) -> bool {
        self.counts.x > 1.0 || self.counts.y > 1.0
    }

    /// The ray's interval inside the shape box, (t_enter ≥ 0, t_exit).
    pub fn box_interval(&self, origin: Vec3, dir: Vec3) -> Vec2 {
        let tiny = Vec3::splat(1.0e-30);
        let signed_tiny = Vec3::select(dir.cmpge(Vec3::ZERO), tiny, -tiny);
        let small: BVec3 = dir.abs().cmplt(tiny);
        let safe_dir = Vec3::select(small, signed_tiny, dir);
        let inverse = 1.0 / safe_dir;
        let t0 = (self.box_min.xyz() - origin) * inverse;
        let t1 = (self.box_max.xyz() - origin) * inverse;
        let near = t0.min(t1);
        let far = t0.max(t1);
        let t_enter = near.x.max(near.y).max(near.z).max(0.0);
        let t_exit = far.x.min(far.y).min(far.z);
        Vec2::new(t_enter, t_exit)
    }

    fn local(p: Vec3, centre: Vec2) -> Vec3 {
        p - Vec3::new(centre.x, 0.0, centre.y)
    }

    /// The ray march of one ray, smallest step's pixel term `footprint`; see the shader's
    /// `march` (planar steps included).
    pub fn march(&self, origin: Vec3, dir: Vec3, footprint: Vec2) -> March {
        let mut result = March { hit: false, t: 0.0, steps: 0 };
        let span = self.solid_interval(origin, dir);
        if span.y < span.x {
            return result;
        }
        let epsilon = self.decode.w;
        let min_step = self.steps.x;
        let rgba8 = (self.flags.z as u32) & 1 != 0;
        let planar_reach =
            if self.flags.x == 1.0 || rgba8 { 0.0 } else { PLANAR_REACH_TEXELS / self.domain.x };
        let mut t = span.x;
        let mut t_outside = t;
        let (mut value_outside, mut value_inside) = (0.0f32, 0.0f32);
        let mut inside = false;
        let (mut planar_bound, mut planar_step) = (-1.0f32, 0.0f32);
        let mut narrow = 4.0 * min_step;
        for _ in 0..self.counts.z as u32 {
            let p = origin + t * dir;
            let centre = self.cell_centre(p);
            let local = Self::local(p, centre);
            let dist = self.distance_at(Vec2::new(local.x, local.z).length(), local.y);
            let v = self.field_of(local, dist.x);
            result.steps += 1;
            let bound = self.step_bound(v, dir);
            let value = v.x.max(v.y);
            // Inside is tested on the solid itself: the paper's d − e does not see the bevel.
            if value < 0.0 {
                result.hit = true;
                inside = true;
                value_inside = value;
                if planar_bound >= 0.0 {
                    narrow = narrow.max(t - t_outside);
                }
                break;
            }
            if planar_bound >= 0.0
                && planar_bound + bound < planar_step
                && -self.f_gradient(local, dist).dot(dir) <= 0.0
            {
                t = t_outside + planar_bound;
                planar_bound = -1.0;
                continue;
            }
            if bound < epsilon {
                result.hit = true;
                break;
            }
            t_outside = t;
            value_outside = value;
            let least = min_step.max(footprint.x + t * footprint.y);
            let mut step = bound.max(least).max(self.meridian_step(local, dir, v.x));
            planar_bound = -1.0;
            if bound < planar_reach && v.x >= v.y {
                let slope = -self.f_gradient(local, dist).dot(dir);
                if slope > PLANAR_MIN_SLOPE {
                    let planar = (PLANAR_OVERSHOOT * v.x / slope).min(PLANAR_CAP * bound).min(span.y - t);
                    if planar > step {
                        step = planar;
                        planar_bound = bound;
                    }
                }
            }
            step = step.min(self.cell_exit(p, centre, dir) + 0.01 * min_step);
            planar_step = step;
            t += step;
            if t > span.y {
                break;
            }
        }
        if result.hit && inside {
            let evaluations;
            (t, evaluations) =
                self.refine(origin, dir, [t_outside, t], [value_outside, value_inside], narrow);
            result.steps += evaluations;
        }
        result.t = t;
        result
    }

    /// The surface inside a bracket and the evaluations spent; see the shader's `refine`.
    fn refine(
        &self,
        origin: Vec3,
        dir: Vec3,
        bracket: [f32; 2],
        values: [f32; 2],
        narrow: f32,
    ) -> (f32, u32) {
        let ([mut lo, mut hi], [mut f_lo, mut f_hi]) = (bracket, values);
        let mut side = 0;
        let settled = REFINE_SETTLED * self.decode.w;
        let refinement = self.counts.w as u32;
        for k in 0..refinement {
            let mid = if hi - lo <= narrow { secant_root(lo, hi, f_lo, f_hi) } else { 0.5 * (lo + hi) };
            let p = origin + mid * dir;
            let centre = self.cell_centre(p);
            let f_mid = self.inside_value(Self::local(p, centre));
            if f_mid.abs() <= settled {
                return (mid, k + 1);
            }
            if f_mid < 0.0 {
                (hi, f_hi) = (mid, f_mid);
                if side == -1 {
                    f_lo *= 0.5;
                }
                side = -1;
            } else {
                (lo, f_lo) = (mid, f_mid);
                if side == 1 {
                    f_hi *= 0.5;
                }
                side = 1;
            }
        }
        let t = if hi - lo <= narrow { secant_root(lo, hi, f_lo, f_hi) } else { 0.5 * (lo + hi) };
        (t, refinement)
    }

    /// Unit geometric normal at a cell-local point; see the shader.
    pub fn geometric_normal(&self, p: Vec3, dir: Vec3) -> Vec3 {
        let e = self.variant.x;
        let dist = self.distance_at(Vec2::new(p.x, p.z).length(), p.y);
        let f = self.field_of(p, dist.x).x;
        let above = p.y - self.profile.x - e;
        let below = self.profile.y - e - p.y;
        if above >= f && above >= below {
            return Vec3::Y;
        }
        if below >= f {
            return -Vec3::Y;
        }
        let n = self.f_gradient(p, dist);
        let n_length = n.length();
        if n_length < 1.0e-12 {
            return -dir;
        }
        n / n_length
    }

    fn bumped_normal(&self, p: Vec3, n: Vec3) -> Vec3 {
        let a = self.variant.w;
        if a == 0.0 {
            return n;
        }
        let r = Vec2::new(p.x, p.z).length();
        let u = if r > 1.0e-7 { fract(p.z.atan2(p.x) / TAU) } else { 0.0 };
        let v = 1.0 - p.y / self.profile.z;
        let tiles = Vec2::new(self.relief.x, self.relief.y);
        let slope = self.relief_bilinear(fract(u * tiles.x), fract(v * tiles.y)) * tiles;
        let around = if r > 1.0e-7 { Vec3::new(-p.z, 0.0, p.x) / r } else { Vec3::Z };
        let mut t = around - n * n.dot(around);
        let t_length = t.length();
        if t_length < 1.0e-6 {
            return n;
        }
        t /= t_length;
        let bt = n.cross(t);
        let r_safe = r.max(0.5 / self.domain.x);
        let dh_dt = a * slope.x / (TAU * r_safe);
        let dh_db = a * slope.y * (-bt.y) / self.profile.z;
        (n - dh_dt * t - dh_db * bt).normalize()
    }

    fn shadow(&self, p: Vec3, n: Vec3) -> f32 {
        if self.flags.y == 0.0 {
            return 1.0;
        }
        self.shadow_march(p, n, SHADOW_SOFTNESS)
    }

    /// See the shader's `shadow_march`.
    fn shadow_march(&self, p: Vec3, n: Vec3, softness: f32) -> f32 {
        let dir = self.light.xyz();
        let epsilon = self.decode.w;
        let min_step = self.steps.x;
        let origin = p + n * (4.0 * epsilon + min_step);
        let span = self.solid_interval(origin, dir);
        let mut lit = 1.0f32;
        let mut t = span.x.max(min_step);
        for _ in 0..SHADOW_ITERATIONS {
            if t > span.y {
                break;
            }
            let q = origin + t * dir;
            let centre = self.cell_centre(q);
            let bound = self.safe_bound(self.field(Self::local(q, centre)), dir);
            if bound < epsilon {
                return 0.0;
            }
            lit = lit.min(softness * bound / t);
            t += bound.max(min_step).min(self.cell_exit(q, centre, dir) + 0.01 * min_step);
        }
        lit.clamp(0.0, 1.0)
    }

    fn shade(&self, n: Vec3, dir: Vec3, lit: f32) -> Vec4 {
        let l = self.light.xyz();
        let ambient = self.light.w;
        let base = self.base_colour.xyz();
        let roughness = self.material.x.clamp(0.03, 1.0);
        let metalness = self.material.y;
        let v = -dir;
        let n_dot_v = n.dot(v).max(1.0e-4);
        let n_dot_l = n.dot(l).max(0.0);
        let f0 = Vec3::splat(0.04).lerp(base, metalness);
        let diffuse_colour = base * (1.0 - metalness);
        let mut direct = diffuse_colour * n_dot_l;
        if n_dot_l > 0.0 {
            let h = (l + v).normalize();
            let n_dot_h = n.dot(h).max(0.0);
            let v_dot_h = v.dot(h).max(0.0);
            let alpha = roughness * roughness;
            let alpha2 = alpha * alpha;
            let denominator = n_dot_h * n_dot_h * (alpha2 - 1.0) + 1.0;
            let distribution = alpha2 / (0.5 * TAU * denominator * denominator);
            let k = (roughness + 1.0) * (roughness + 1.0) / 8.0;
            let visibility = 1.0 / ((n_dot_l * (1.0 - k) + k) * (n_dot_v * (1.0 - k) + k) * 4.0);
            let fresnel = f0 + (Vec3::ONE - f0) * (1.0 - v_dot_h).powf(5.0);
            direct += 0.5 * TAU * distribution * visibility * fresnel * n_dot_l;
        }
        let c0 = Vec4::new(-1.0, -0.0275, -0.572, 0.022);
        let c1 = Vec4::new(1.0, 0.0425, 1.04, -0.04);
        let fit = roughness * c0 + c1;
        let a004 = (fit.x * fit.x).min((-9.28 * n_dot_v).exp2()) * fit.x + fit.y;
        let scale_bias = Vec2::new(-1.04, 1.04) * a004 + Vec2::new(fit.z, fit.w);
        let reflected = dir - 2.0 * n.dot(dir) * n;
        let specular_ambient = environment::radiance(reflected, 0.02 + roughness * roughness)
            * (f0 * scale_bias.x + Vec3::splat(scale_bias.y));
        let ambient_light = diffuse_colour * environment::radiance(n, 1.0) + specular_ambient;
        let linear = ambient * ambient_light + (1.0 - ambient) * direct * lit;
        if self.frame.view.viewport[3] != 0.0 {
            return linear.clamp(Vec3::ZERO, Vec3::ONE).extend(1.0);
        }
        Vec4::new(srgb_encode(linear.x), srgb_encode(linear.y), srgb_encode(linear.z), 1.0)
    }

    /// The proxy point that pixel centre `pixel` (framebuffer coordinates, y down) covers, as
    /// the rasterized faces hand it to the fragment shader: where the pixel's ray enters the
    /// proxy (front faces drawn) or leaves it (back faces). `None` where the ray misses the
    /// proxy or meets it behind the eye (no fragment there on the GPU).
    pub fn proxy_point(&self, pixel: Vec2) -> Option<Vec3> {
        let (origin, dir) = self.pixel_ray(pixel);
        let (enter, exit) = self.hull.ray_interval(origin, dir)?;
        if self.front_faces_drawn() {
            (enter > 0.0).then(|| origin + enter * dir)
        } else {
            (exit >= enter.max(0.0)).then(|| origin + exit * dir)
        }
    }

    /// The ray of pixel centre `pixel` in object space: from the eye (perspective) or from
    /// behind the box (orthographic), unit direction.
    fn pixel_ray(&self, pixel: Vec2) -> (Vec3, Vec3) {
        let view = &self.frame.view;
        let size = Vec2::new(view.viewport[0], view.viewport[1]);
        let ndc = Vec2::new(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
        let p = Mat4::from_cols_array_2d(&view.clip_from_view);
        // A view-space point the pixel's ray passes: at view depth 1 (perspective, w_clip = −z)
        // or on the camera's plane z = 0 (orthographic). Solved from the projection directly, not
        // through its inverse, whose near plane may be tiny.
        let on_ray = if self.eye.w != 0.0 {
            Vec4::new((ndc.x + p.z_axis.x) / p.x_axis.x, (ndc.y + p.z_axis.y) / p.y_axis.y, -1.0, 1.0)
        } else {
            Vec4::new((ndc.x - p.w_axis.x) / p.x_axis.x, (ndc.y - p.w_axis.y) / p.y_axis.y, 0.0, 1.0)
        };
        let a = (self.object_from_view * on_ray).xyz();
        if self.eye.w != 0.0 {
            let eye = self.eye.xyz() / self.eye.w;
            (eye, (a - eye).normalize())
        } else {
            let dir = (-self.eye.xyz()).normalize();
            let centre = 0.5 * (self.box_min.xyz() + self.box_max.xyz());
            let back = (a - centre).length() + (self.box_max.xyz() - self.box_min.xyz()).length();
            (a - back * dir, dir)
        }
    }

    /// See the shader's `ground_half_size`.
    fn ground_half_size(&self) -> f32 {
        let size = self.box_max.xyz() - self.box_min.xyz();
        GROUND_EXTENT * size.x.max(size.y).max(size.z)
    }

    /// Where pixel centre `pixel`'s ray meets the studio ground (when the frame draws it): the
    /// ray parameter and the ground's premultiplied colour there; see the shader's
    /// `ground_colour`.
    fn ground(&self, pixel: Vec2) -> Option<(f32, Vec4)> {
        if self.material.z == 0.0 {
            return None;
        }
        let (origin, dir) = self.pixel_ray(pixel);
        let t = (self.box_min.y - origin.y) / dir.y;
        if !(t > 0.0 && t.is_finite()) {
            return None;
        }
        let p = origin + t * dir;
        let centre =
            0.5 * (Vec2::new(self.box_min.x, self.box_min.z) + Vec2::new(self.box_max.x, self.box_max.z));
        let half_size = self.ground_half_size();
        if (p.x - centre.x).abs() > half_size || (p.z - centre.y).abs() > half_size {
            return None;
        }
        let p = Vec3::new(p.x, self.box_min.y, p.z);
        let lit = self.shadow_march(p, Vec3::Y, GROUND_SHADOW_SOFTNESS);
        let ambient = self.light.w;
        let direct = self.light.y.max(0.0) * lit;
        let linear =
            GROUND_ALBEDO * (ambient * environment::radiance(Vec3::Y, 1.0) + (1.0 - ambient) * direct);
        let rim = (Vec2::new(p.x, p.z) - centre).length() / half_size;
        let alpha = 1.0 - environment::smoothstep(0.3, 1.0, rim);
        let mut colour = linear.clamp(Vec3::ZERO, Vec3::ONE);
        if self.frame.view.viewport[3] == 0.0 {
            colour = Vec3::new(srgb_encode(colour.x), srgb_encode(colour.y), srgb_encode(colour.z));
        }
        Some((t, (colour * alpha).extend(alpha)))
    }

    /// Where the march starts along the ray through `point`: the box entry, or with front faces
    /// drawn the point itself where that is farther; see the shader's `find_surface`.
    fn march_origin(&self, point: Vec3) -> (Vec3, Vec3) {
        let (through, dir) = self.ray_through(point);
        let mut t_start = self.solid_interval(through, dir).x;
        if self.front_faces_drawn() {
            t_start = t_start.max((point - through).dot(dir));
        }
        (through + t_start * dir, dir)
    }

    /// Whether the proxy's front faces are drawn (`steps.w` = 1, [`FrameUniforms::drawing_proxy`]).
    fn front_faces_drawn(&self) -> bool {
        self.steps.w == 1.0
    }

    /// The ray through an object-space point; see the shader's `ray_through`.
    fn ray_through(&self, point: Vec3) -> (Vec3, Vec3) {
        if self.eye.w != 0.0 {
            let origin = self.eye.xyz() / self.eye.w;
            return (origin, (point - origin).normalize());
        }
        let dir = (-self.eye.xyz()).normalize();
        (point - (self.box_max.xyz() - self.box_min.xyz()).length() * dir, dir)
    }

    /// Shades the pixel whose centre is at `pixel` (framebuffer coordinates, y down): the
    /// solid, or where it misses or lies behind the studio ground (when drawn), the ground
    /// blended over the background with zero AOVs, as the GPU's depth test leaves it.
    pub fn pixel(&self, pixel: Vec2) -> PixelResult {
        let solid = self.solid_pixel(pixel);
        let Some((t_ground, premultiplied)) = self.ground(pixel) else { return solid };
        let (origin, dir) = self.pixel_ray(pixel);
        let in_front = solid.aov[0] == 1.0
            && (Vec3::new(solid.aov[1], solid.aov[2], solid.aov[3]) - origin).dot(dir) <= t_ground;
        if in_front {
            return solid;
        }
        let background = Vec4::from(BACKGROUND_SRGB8.map(|c| c as f32 / 255.0));
        let blended = premultiplied + background * (1.0 - premultiplied.w);
        PixelResult { colour: blended.to_array().map(unorm8), aov: [0.0; 8] }
    }

    /// The solid alone at pixel centre `pixel`.
    fn solid_pixel(&self, pixel: Vec2) -> PixelResult {
        let miss = |steps: u32| {
            let mut aov = [0.0; 8];
            aov[7] = steps as f32;
            PixelResult { colour: BACKGROUND_SRGB8, aov }
        };
        let Some(point) = self.proxy_point(pixel) else { return miss(0) };
        let (origin, dir) = self.march_origin(point);
        let m = self.march(origin, dir, self.footprint);
        if !m.hit {
            return miss(m.steps);
        }
        let p = origin + m.t * dir;
        let centre = self.cell_centre(p);
        let local = Self::local(p, centre);
        let n = self.geometric_normal(local, dir);
        let shading_normal = self.bumped_normal(local, n);
        let colour = self.shade(shading_normal, dir, self.shadow(p, shading_normal));
        PixelResult {
            colour: colour.to_array().map(unorm8),
            aov: [1.0, p.x, p.y, p.z, n.x, n.y, n.z, m.steps as f32],
        }
    }
}

/// See the shader's `secant_root`.
fn secant_root(lo: f32, hi: f32, f_lo: f32, f_hi: f32) -> f32 {
    let root = hi - f_hi * (hi - lo) / (f_hi - f_lo);
    if f_lo > 0.0 && f_hi < 0.0 && root > lo && root < hi { root } else { 0.5 * (lo + hi) }
}

/// The inverse of an affine matrix's 3 × 3 part applied to `v`; see the shader's
/// `inverse_linear_times`.
fn inverse_linear_times(m: &Mat4, v: Vec3) -> Vec3 {
    let (a0, a1, a2) = (m.x_axis.xyz(), m.y_axis.xyz(), m.z_axis.xyz());
    let (r0, r1, r2) = (a1.cross(a2), a2.cross(a0), a0.cross(a1));
    Vec3::new(r0.dot(v), r1.dot(v), r2.dot(v)) / a0.dot(r0)
}

/// The eye in object space, homogeneous; see the shader's `eye_in_object_space`.
pub fn eye_in_object_space(view: &ViewUniforms) -> Vec4 {
    let view_from_object = view.view_from_object();
    let w = 1.0 - view.clip_from_view[3][3];
    let eye_in_view = Vec3::new(0.0, 0.0, 1.0 - w);
    inverse_linear_times(&view_from_object, eye_in_view - w * view_from_object.w_axis.xyz()).extend(w)
}

/// The longest step from `p` along unit `dir` over which a field `f` = d − e − b·clamp(depth, 0,
/// c) (d 1-Lipschitz in the meridian half-plane, bevel slope `bevel`) stays ≥ 0: the ray's
/// point moves in (r, y) by at most |r'|·s + a/(2 r_c)·s² and |dir.y|·s (a = |dir.xz|², r_c
/// its closest approach to the axis). 0 where it does not apply; see the shader's
/// `meridian_step`.
fn meridian_step(p: Vec3, dir: Vec3, f: f32, bevel: f32) -> f32 {
    let (p_xz, dir_xz) = (Vec2::new(p.x, p.z), Vec2::new(dir.x, dir.z));
    let across = dir_xz.dot(dir_xz);
    let r_sq = p_xz.dot(p_xz);
    if f <= 0.0 || across < 1.0e-12 || r_sq <= 0.0 {
        return 0.0;
    }
    let radial = p_xz.dot(dir_xz);
    let closest_sq = r_sq - radial * radial / across;
    if closest_sq <= 1.0e-12 {
        return 0.0;
    }
    let curvature = across / (2.0 * closest_sq.sqrt());
    let linear = radial.abs() / r_sq.sqrt() + (1.0 + bevel) * dir.y.abs();
    2.0 * f / (linear + (linear * linear + 4.0 * curvature * f).sqrt())
}

/// `span` cut to where the ray lies within `radius` of the y axis, `(span.x, −1)` where it never
/// does; see the shader's `clip_to_cylinder`.
fn clip_to_cylinder(span: Vec2, origin: Vec3, dir: Vec3, radius: f32) -> Vec2 {
    let (origin_xz, dir_xz) = (Vec2::new(origin.x, origin.z), Vec2::new(dir.x, dir.z));
    let across = dir_xz.dot(dir_xz);
    if across < 1.0e-12 {
        if origin_xz.dot(origin_xz) > radius * radius {
            return Vec2::new(span.x, -1.0);
        }
        return span;
    }
    let t_closest = -origin_xz.dot(dir_xz) / across;
    let closest = origin_xz + t_closest * dir_xz;
    let half_chord_sq = radius * radius - closest.dot(closest);
    if half_chord_sq < 0.0 {
        return Vec2::new(span.x, -1.0);
    }
    let half_span = (half_chord_sq / across).sqrt();
    Vec2::new(span.x.max(t_closest - half_span), span.y.min(t_closest + half_span))
}

/// The smallest step's pixel term; see the shader's `pixel_footprint`.
fn pixel_footprint(view: &ViewUniforms, min_step_pixels: f32) -> Vec2 {
    let pixel = 2.0 / (view.clip_from_view[1][1] * view.viewport[1]) * min_step_pixels;
    let orthographic = view.clip_from_view[3][3];
    let units_per_object_unit = view.view_from_object().y_axis.xyz().length();
    Vec2::new(orthographic * pixel / units_per_object_unit, (1.0 - orthographic) * pixel)
}

/// The pixels of a frame whose ray meets `shape_box`'s proxy, as drawn on the GPU: the
/// denominator of steps per pixel (a ray the cylinder clip drops takes no step, but its pixel
/// is covered).
pub fn proxy_pixel_count(frame: &FrameUniforms, maps: &RenderMaps, shape_box: &ShapeBox) -> usize {
    let shader = CpuShader::with_proxy(frame, maps, shape_box);
    let [width, height] = frame.size();
    (0..height)
        .into_par_iter()
        .map(|row| {
            (0..width)
                .filter(|&col| shader.proxy_point(Vec2::new(col as f32 + 0.5, row as f32 + 0.5)).is_some())
                .count()
        })
        .sum()
}

/// Renders a whole image on the CPU (all cores), `shape_box`'s proxy drawn as on the GPU.
/// Pixels whose ray misses the proxy are the background with zero AOVs, as on the GPU where
/// nothing is rasterized there.
pub fn render_cpu(maps: &RenderMaps, frame: &FrameUniforms, shape_box: &ShapeBox) -> RenderImage {
    let [width, height] = frame.size().map(|side| side as usize);
    let shader = CpuShader::with_proxy(frame, maps, shape_box);
    let mut image = RenderImage::new(width as u32, height as u32);
    image.colour.par_chunks_mut(width).zip(image.aov.par_chunks_mut(width)).enumerate().for_each(
        |(row, (colours, aovs))| {
            for col in 0..width {
                let result = shader.pixel(Vec2::new(col as f32 + 0.5, row as f32 + 0.5));
                colours[col] = result.colour;
                aovs[col] = result.aov;
            }
        },
    );
    image
}

#[cfg(test)]
mod ground_tests {
    use super::*;

    #[test]
    fn the_ground_and_march_constants_are_the_shaders() {
        let wgsl = crate::shader::REVOLUTION_WGSL;
        for line in [
            format!("const GROUND_EXTENT: f32 = {GROUND_EXTENT:?};"),
            format!(
                "const GROUND_ALBEDO: vec3<f32> = vec3<f32>({:?}, {:?}, {:?});",
                GROUND_ALBEDO.x, GROUND_ALBEDO.y, GROUND_ALBEDO.z
            ),
            format!("const GROUND_SHADOW_SOFTNESS: f32 = {GROUND_SHADOW_SOFTNESS:?};"),
            format!("const SHADOW_SOFTNESS: f32 = {SHADOW_SOFTNESS:?};"),
            format!("const PLANAR_REACH_TEXELS: f32 = {PLANAR_REACH_TEXELS:?};"),
            format!("const PLANAR_CAP: f32 = {PLANAR_CAP:?};"),
            format!("const PLANAR_OVERSHOOT: f32 = {PLANAR_OVERSHOOT:?};"),
            format!("const PLANAR_MIN_SLOPE: f32 = {PLANAR_MIN_SLOPE:?};"),
            format!("const REFINE_SETTLED: f32 = {REFINE_SETTLED:?};"),
        ] {
            assert!(wgsl.contains(&line), "revolution.wgsl lacks `{line}`");
        }
    }
}

#[cfg(test)]
mod ray_bound_tests {
    use super::*;
    use proptest::prelude::*;

    fn radius_at(origin: Vec3, dir: Vec3, t: f32) -> f32 {
        let p = origin + t * dir;
        Vec2::new(p.x, p.z).length()
    }

    proptest! {
        /// Against sampling the ray: the clipped interval holds every point of the span within
        /// the radius and none beyond it (up to f32 rounding of the chord's ends).
        #[test]
        fn the_clip_keeps_exactly_the_span_within_the_radius(
            origin in prop::array::uniform3(-20.0f32..20.0),
            dir in prop::array::uniform3(-1.0f32..1.0),
            radius in 0.05f32..5.0,
        ) {
            let dir = Vec3::from(dir);
            prop_assume!(dir.length() > 0.1);
            let dir = dir.normalize();
            let origin = Vec3::from(origin);
            let span = Vec2::new(0.0, 60.0);
            let clipped = clip_to_cylinder(span, origin, dir, radius);
            let slack = 1e-3 * (1.0 + origin.length());
            for k in 0..=2000 {
                let t = span.y * k as f32 / 2000.0;
                let r = radius_at(origin, dir, t);
                let kept = t >= clipped.x && t <= clipped.y;
                if r < radius - slack {
                    prop_assert!(kept, "t = {t} at r = {r} < {radius} was cut: {clipped:?}");
                }
                if r > radius + slack {
                    prop_assert!(!kept, "t = {t} at r = {r} > {radius} was kept: {clipped:?}");
                }
            }
        }
    }

    proptest! {
        /// Along the whole meridian step the ray's point moves in the meridian half-plane, plus
        /// the bevel's b·|Δy|, by no more than f: a 1-Lipschitz d cannot reach 0 within it.
        #[test]
        fn the_meridian_step_stays_within_the_field(
            p in prop::array::uniform3(-2.0f32..2.0),
            dir in prop::array::uniform3(-1.0f32..1.0),
            f in 1.0e-4f32..1.0,
            bevel in 0.0f32..3.0,
        ) {
            let dir = Vec3::from(dir);
            prop_assume!(dir.length() > 0.1);
            let (p, dir) = (Vec3::from(p), dir.normalize());
            let step = meridian_step(p, dir, f, bevel);
            let start = Vec2::new(Vec2::new(p.x, p.z).length(), p.y);
            for k in 0..=400 {
                let s = step * k as f32 / 400.0;
                let q = p + s * dir;
                let moved = (Vec2::new(Vec2::new(q.x, q.z).length(), q.y) - start).length();
                let change = moved + bevel * dir.y.abs() * s;
                prop_assert!(change <= f * (1.0 + 1e-3) + 1e-5, "at {s} of {step}: {change} > {f}");
            }
        }
    }

    #[test]
    fn rays_along_the_axis_are_kept_inside_and_cut_outside() {
        let span = Vec2::new(1.0, 3.0);
        assert_eq!(clip_to_cylinder(span, Vec3::new(0.5, 9.0, 0.0), -Vec3::Y, 1.0), span);
        let outside = clip_to_cylinder(span, Vec3::new(1.5, 9.0, 0.0), -Vec3::Y, 1.0);
        assert!(outside.y < outside.x, "{outside:?}");
        let missing = clip_to_cylinder(span, Vec3::new(-5.0, 0.0, 2.0), Vec3::X, 1.0);
        assert!(missing.y < missing.x, "{missing:?}");
    }
}
