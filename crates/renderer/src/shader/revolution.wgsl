// revbump: revolution-bump mapping, one shader for all four variants and repetition.
//
// The solid (CONTRACT §2): { p : y_bot − e ≤ p.y ≤ y_top + e  and  f(p) ≤ 0 } with
// f(p) = d(p) − e − b·clamp(y_top − p.y, 0, c), d the distance to the solid of revolution,
// read from the shape map in p's meridian half-plane (r = √(x² + z²), y).
//
// A convex proxy of the solid is drawn: the 12-triangle shape box by its back faces (the
// camera may be inside it), or the renderer's low-polygon hull inside the box (`hull.rs`), by
// its front faces from outside the box (`steps.w` says which); the vertex stage hands each
// fragment the proxy point it covers and the eye, both in object space, so the ray needs no
// window coordinates: no viewport origin, no y direction. The fragment clips the ray to the
// box, starts it at the proxy where front faces are drawn, and marches. `cpu.rs` is the CPU
// twin: the same steps in the same f32 arithmetic, most under the same names;
// `tests/gpu_vs_cpu.rs` holds the two renders' hit masks, positions, normals and colours
// together.
//
// Inputs: `view` is what an engine already has each frame (model, view and projection
// matrices, the viewport size, its depth convention); `solid` holds constants of the project.

// Set per frame by the engine.
struct View {
    world_from_object: mat4x4<f32>, // the model matrix
    view_from_world: mat4x4<f32>,   // the view matrix (inverse of the camera's world matrix)
    clip_from_view: mat4x4<f32>,    // the projection matrix: perspective or orthographic
    viewport: vec4<f32>,            // viewport width, height (pixels); depth range (0: NDC z ∈ [0, 1], 1: [−1, 1]); colour (0: sRGB-encoded, 1: linear)
}

// Constants of the project (manifest.json lists them).
struct Solid {
    box_min: vec4<f32>,        // xyz box minimum, w repetition pitch
    box_max: vec4<f32>,        // xyz box maximum, w R_max
    variant: vec4<f32>,        // e, b, c, a
    profile: vec4<f32>,        // y_top, y_bot, profile height H/W
    shape_domain: vec4<f32>,   // texels per unit, y of row 0's top edge, width, height
    decode: vec4<f32>,         // distance offset, distance scale, derivative scale, hit epsilon
    relief: vec4<f32>,         // tu, tv, depth-map width, height
    light: vec4<f32>,          // xyz unit direction to the light, w ambient
    base_colour: vec4<f32>,    // xyz linear base colour, w 1
    material: vec4<f32>,       // perceptual roughness, metalness, studio ground drawn (0/1), unused
    steps: vec4<f32>,          // minimum step (object units), minimum step (pixels), distance clamp (object units; 1e30: none), proxy faces drawn (0: back, 1: front)
    counts: vec4<f32>,         // nx, nz, iterations, refinement (whole numbers)
    flags: vec4<f32>,          // stepping (1 = paper), shadows, RGBA8 bits, write misses (whole numbers)
    live: vec4<f32>,           // while painting: texels x0, y0, x1, y1 holding every changed site (unused for exact maps)
}

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<uniform> solid: Solid;
@group(0) @binding(2) var shape_map: texture_2d<f32>;
@group(0) @binding(3) var depth_map: texture_2d<f32>;

// Pipeline-overridable constants: run-time choices that a pipeline may fix when it is made
// (`renderer::gpu::Specialization`), so that the compiler drops the paths its frames never take.
// A software rasterizer (lavapipe) runs both sides of every branch under a mask, so on it each
// path costs whether taken or not. −1, the default (what engines get), reads the choice from
// `solid` at run time; 0 (no) or 1 (yes) fixes it, and must agree with `solid`.
// The shape map is RGBA8 (`flags.z` bit 0).
override SHAPE_RGBA8: i32 = -1;
// The distance is read clamped while painting (`steps.z` < 1e30).
override LIVE_CLAMP: i32 = -1;
// The solid is repeated on a grid of more than one cell (`counts.xy`).
override REPEATED: i32 = -1;
// Soft self-shadows (`flags.y`).
override SELF_SHADOW: i32 = -1;
// The micro-relief tilts the normal (`variant.w`, a ≠ 0).
override BUMPED: i32 = -1;
// A hit is refined by at least one evaluation (`counts.w` ≥ 1).
override REFINED: i32 = -1;

fn shape_is_rgba8() -> bool {
    if SHAPE_RGBA8 >= 0 {
        return SHAPE_RGBA8 == 1;
    }
    return (u32(solid.flags.z) & 1u) != 0u;
}

fn live_clamped() -> bool {
    if LIVE_CLAMP >= 0 {
        return LIVE_CLAMP == 1;
    }
    return solid.steps.z < 1.0e30;
}

fn repeated() -> bool {
    if REPEATED >= 0 {
        return REPEATED == 1;
    }
    return solid.counts.x > 1.0 || solid.counts.y > 1.0;
}

fn self_shadowed() -> bool {
    if SELF_SHADOW >= 0 {
        return SELF_SHADOW == 1;
    }
    return solid.flags.y != 0.0;
}

fn bumped() -> bool {
    if BUMPED >= 0 {
        return BUMPED == 1;
    }
    return solid.variant.w != 0.0;
}

fn refined() -> bool {
    if REFINED >= 0 {
        return REFINED == 1;
    }
    return u32(solid.counts.w) > 0u;
}

// (No PI: three.js defines it as a macro in the GLSL this becomes.)
const TAU: f32 = 6.28318530717958647692;
const SHADOW_ITERATIONS: u32 = 48u;
// REFINE_SETTLED of frame.rs.
const REFINE_SETTLED: f32 = 0.01;
// The planar steps of frame.rs (PLANAR_REACH_TEXELS, PLANAR_CAP, PLANAR_OVERSHOOT,
// PLANAR_MIN_SLOPE); see `march`.
const PLANAR_REACH_TEXELS: f32 = 8.0;
const PLANAR_CAP: f32 = 4.0;
const PLANAR_OVERSHOOT: f32 = 1.05;
const PLANAR_MIN_SLOPE: f32 = 0.05;
const SHADOW_SOFTNESS: f32 = 8.0;
// The studio environment of environment.rs: sky from horizon to zenith over a dark floor.
const SKY_ZENITH: vec3<f32> = vec3<f32>(1.0, 1.0, 1.0);
const SKY_HORIZON: vec3<f32> = vec3<f32>(0.72, 0.76, 0.82);
const FLOOR: vec3<f32> = vec3<f32>(0.2, 0.19, 0.18);
// BACKGROUND_SRGB8 of solid.rs, as unorm values.
const BACKGROUND: vec4<f32> = vec4<f32>(38.0 / 255.0, 40.0 / 255.0, 46.0 / 255.0, 1.0);

// ---------------------------------------------------------------- sampling

// One shape-map texel decoded to (∂d/∂r, ∂d/∂y, d, shape). While a stroke is open the
// distance is read clamped to ±steps.z with a zero gradient beyond (the texels a stroke step
// did not re-bake stay lower bounds of the new field); 1e30 for an exact map.
fn shape_texel(i: i32, j: i32, clamp: f32) -> vec4<f32> {
    let raw = textureLoad(shape_map, vec2<i32>(i, j), 0);
    var texel = raw;
    if shape_is_rgba8() {
        texel = vec4<f32>(raw.x * 2.0 - 1.0, raw.y * 2.0 - 1.0,
                          solid.decode.x + solid.decode.y * raw.z, raw.w);
    }
    if live_clamped() && abs(texel.z) >= clamp {
        return vec4<f32>(0.0, 0.0, select(-clamp, clamp, texel.z >= 0.0), texel.w);
    }
    return texel;
}

// The clamp of the distance of the four texels around the sample (sc, tc) (texel coordinates,
// centres at whole numbers), object units (renderer::live): none for an exact map (steps.z =
// 1e30); while painting the band, or beyond it the sample's distance from the rectangle `live`
// of texels holding every changed site less 1.5 texels, which no changed site comes nearer to
// any of the four.
fn live_clamp(sc: f32, tc: f32) -> f32 {
    let band = solid.steps.z;
    if !live_clamped() {
        return band;
    }
    let sample = vec2<f32>(sc + 0.5, tc + 0.5);
    let outside = max(max(solid.live.xy - sample, sample - solid.live.zw), vec2<f32>(0.0));
    return max(band, (length(outside) - 1.5) / solid.shape_domain.x);
}

fn lerp4(a: vec4<f32>, b: vec4<f32>, t: f32) -> vec4<f32> {
    return a * (1.0 - t) + b * t;
}

fn lerp2(a: vec2<f32>, b: vec2<f32>, t: f32) -> vec2<f32> {
    return a * (1.0 - t) + b * t;
}

// The shape map at continuous texel coordinates (s, t), texel centres at +0.5, clamped to the
// edge (column 0 mirrored across the axis reads as clamped): bilinear weights over the four
// nearest texels' tangent planes (see `planar`) for d, plain bilinear for the gradient.
fn shape_bilinear(s: f32, t: f32) -> vec4<f32> {
    let w = solid.shape_domain.z;
    let h = solid.shape_domain.w;
    let sc = clamp(s - 0.5, 0.0, w - 1.0);
    let tc = clamp(t - 0.5, 0.0, h - 1.0);
    let i0 = floor(sc);
    let j0 = floor(tc);
    let fs = sc - i0;
    let ft = tc - j0;
    let i = i32(i0);
    let j = i32(j0);
    let i1 = min(i + 1, i32(w) - 1);
    let j1 = min(j + 1, i32(h) - 1);
    let clamp = live_clamp(sc, tc);
    let top = lerp4(planar(shape_texel(i, j, clamp), sc - f32(i), tc - f32(j)),
                    planar(shape_texel(i1, j, clamp), sc - f32(i1), tc - f32(j)), fs);
    let bottom = lerp4(planar(shape_texel(i, j1, clamp), sc - f32(i), tc - f32(j1)),
                       planar(shape_texel(i1, j1, clamp), sc - f32(i1), tc - f32(j1)), fs);
    return lerp4(top, bottom, ft);
}

// A texel's distance carried to an offset (ds, dt) texels away (t runs down, y up) along its
// own unit gradient: the texel's tangent plane. Blending tangent planes instead of values
// reproduces straight edges exactly and keeps corners sharp, where plain bilinear
// interpolation of a distance field rounds them.
fn planar(texel: vec4<f32>, ds: f32, dt: f32) -> vec4<f32> {
    return vec4<f32>(texel.x, texel.y, texel.z + (texel.x * ds - texel.y * dt) / solid.shape_domain.x, texel.w);
}

// The distance d at (r, y) of the meridian half-plane and its direction of increase
// (unnormalized), as (d, ∂/∂r, ∂/∂y). Beyond the map's domain q = the nearest domain point:
// d ≥ √(|p − q|² + d(q)²), a lower bound (the solid lies inside the domain).
fn distance_at(r: f32, y: f32) -> vec3<f32> {
    let tpu = solid.shape_domain.x;
    let y_top_map = solid.shape_domain.y;
    let r_end = solid.shape_domain.z / tpu;
    let y_end = y_top_map - solid.shape_domain.w / tpu;
    let q = vec2<f32>(min(r, r_end), clamp(y, y_end, y_top_map));
    let texel = shape_bilinear(q.x * tpu, (y_top_map - q.y) * tpu);
    let offset = vec2<f32>(r, y) - q;
    let offset_sq = dot(offset, offset);
    if offset_sq > 0.0 {
        let dq = max(texel.z, 0.0);
        return vec3<f32>(sqrt(offset_sq + dq * dq), offset + dq * texel.xy);
    }
    return vec3<f32>(texel.z, texel.xy);
}

// The depth map's (∂H/∂u, ∂H/∂v) at texel (i, j).
fn relief_texel(i: i32, j: i32) -> vec2<f32> {
    let raw = textureLoad(depth_map, vec2<i32>(i, j), 0);
    if (u32(solid.flags.z) & 2u) != 0u {
        return (raw.xy * 255.0 - 128.0) / 127.0 * solid.decode.z;
    }
    return raw.xy;
}

// Bilinear depth map at (u, v) ∈ [0, 1)², wrapping in u, clamped in v.
fn relief_bilinear(u: f32, v: f32) -> vec2<f32> {
    let w = solid.relief.z;
    let h = solid.relief.w;
    let s = u * w - 0.5;
    let tc = clamp(v * h - 0.5, 0.0, h - 1.0);
    let i0 = floor(s);
    let j0 = floor(tc);
    let fs = s - i0;
    let ft = tc - j0;
    let wi = i32(w);
    let i = (i32(i0) + wi) % wi;
    let i1 = (i + 1) % wi;
    let j = i32(j0);
    let j1 = min(j + 1, i32(h) - 1);
    let top = lerp2(relief_texel(i, j), relief_texel(i1, j), fs);
    let bottom = lerp2(relief_texel(i, j1), relief_texel(i1, j1), fs);
    return lerp2(top, bottom, ft);
}

// ---------------------------------------------------------------- the solid

// The xz centre of the repetition cell holding p.
fn cell_centre(p: vec3<f32>) -> vec2<f32> {
    if !repeated() {
        return vec2<f32>(0.0);
    }
    let pitch = solid.box_min.w;
    let n = solid.counts.xy;
    let index = clamp(floor(p.xz / pitch + 0.5 * n), vec2<f32>(0.0), n - 1.0);
    return (index + 0.5 - 0.5 * n) * pitch;
}

// How far the ray may go from p before leaving its cell (in x or z), object units. The grid's
// outer walls do not count: beyond them lies no other copy (only the box's margin).
fn cell_exit(p: vec3<f32>, centre: vec2<f32>, dir: vec3<f32>) -> f32 {
    let pitch = solid.box_min.w;
    let half_pitch = 0.5 * pitch;
    let inner = 0.5 * pitch * solid.counts.xy - 0.25 * pitch;
    var exit = 3.0e38;
    if !repeated() {
        return exit;
    }
    if solid.counts.x > 1.0 && dir.x != 0.0 {
        let wall = centre.x + select(-half_pitch, half_pitch, dir.x > 0.0);
        if abs(wall) < inner.x {
            exit = min(exit, (wall - p.x) / dir.x);
        }
    }
    if solid.counts.y > 1.0 && dir.z != 0.0 {
        let wall = centre.y + select(-half_pitch, half_pitch, dir.z > 0.0);
        if abs(wall) < inner.y {
            exit = min(exit, (wall - p.z) / dir.z);
        }
    }
    return max(exit, 0.0);
}

// (f, slab, d − e) at a point of one copy (cell-local coordinates). The solid is f ≤ 0 and
// slab ≤ 0.
fn field(p: vec3<f32>) -> vec3<f32> {
    return field_of(p, distance_at(length(p.xz), p.y).x);
}

// `field` at p from its distance d.
fn field_of(p: vec3<f32>, d: f32) -> vec3<f32> {
    let e = solid.variant.x;
    let depth = solid.profile.x - p.y;
    let f = d - e - solid.variant.y * clamp(depth, 0.0, solid.variant.z);
    let slab = max(solid.profile.y - e - p.y, p.y - solid.profile.x - e);
    return vec3<f32>(f, slab, d - e);
}

// The gradient of f = d − e − b·clamp(depth, 0, c) at p from its distance_at (d, ∂/∂r,
// ∂/∂y): the map's gradient made unit, turned about the axis, plus the bevel's b; not unit.
// At the axis (r → 0) the radial part is dropped.
fn f_gradient(p: vec3<f32>, dist: vec3<f32>) -> vec3<f32> {
    var g = dist.yz;
    let g_length = length(g);
    if g_length > 0.0 {
        g = g / g_length;
    }
    let r = length(p.xz);
    var radial = vec2<f32>(0.0);
    if r > 1.0e-7 {
        radial = p.xz / r;
    }
    let depth = solid.profile.x - p.y;
    var bevel = 0.0;
    if depth > 0.0 && depth < solid.variant.z {
        bevel = solid.variant.y;
    }
    return vec3<f32>(g.x * radial.x, g.y + bevel, g.x * radial.y);
}

// The implicit function of the solid, max(f, slab): negative inside.
fn inside_value(p: vec3<f32>) -> f32 {
    let v = field(p);
    return max(v.x, v.y);
}

// A lower bound of the distance to the solid along a ray of direction dir (safe stepping):
// d is 1-Lipschitz and the bevel term changes by at most b·|Δy| = b·|dir.y|·step, so f/(1 +
// b|dir.y|) never passes the surface. The paper's stepping takes d − e instead, which can.
fn step_bound(v: vec3<f32>, dir: vec3<f32>) -> f32 {
    if solid.flags.x == 1.0 {
        return max(v.z, v.y);
    }
    return safe_bound(v, dir);
}

// A safe step from the meridian half-plane (safe stepping; 0 where it does not apply): d is
// 1-Lipschitz in (r, y), and along the ray r(t) = √(r_c² + a·(t − t_c)²) (a = |dir.xz|²,
// r_c the ray's closest approach to the axis) moves by at most |r'|·s + a/(2 r_c)·s² in a step
// s, y by |dir.y|·s, so f = d − e − b·clamp(depth, 0, c) stays ≥ 0 while that plus
// (1 + b)·|dir.y|·s is ≤ f. Near the closest approach r' ≈ 0 and the step is ≈ √(2 r_c f / a),
// far longer than f: rays passing by a silhouette no longer creep along it.
fn meridian_step(p: vec3<f32>, dir: vec3<f32>, f: f32) -> f32 {
    let across = dot(dir.xz, dir.xz);
    let r_sq = dot(p.xz, p.xz);
    if solid.flags.x == 1.0 || f <= 0.0 || across < 1.0e-12 || r_sq <= 0.0 {
        return 0.0;
    }
    let radial = dot(p.xz, dir.xz);
    let closest_sq = r_sq - radial * radial / across;
    if closest_sq <= 1.0e-12 {
        return 0.0;
    }
    let curvature = across / (2.0 * sqrt(closest_sq));
    let linear = abs(radial) / sqrt(r_sq) + (1.0 + solid.variant.y) * abs(dir.y);
    return 2.0 * f / (linear + sqrt(linear * linear + 4.0 * curvature * f));
}

fn safe_bound(v: vec3<f32>, dir: vec3<f32>) -> f32 {
    let lipschitz = 1.0 + solid.variant.y * abs(dir.y);
    return max(v.x / lipschitz, v.y);
}

// The ray's parameter interval where the solid may lie, (t_enter, t_exit); empty when t_exit <
// t_enter. t_enter ≥ 0, so an eye inside starts at the eye. The shape box, and for one copy
// also the cylinder r ≤ R_max (`box_max.w`) that holds a revolved solid: rays through the
// box's corners beyond it, and the lengths of ray there, are not marched.
fn solid_interval(origin: vec3<f32>, dir: vec3<f32>) -> vec2<f32> {
    let span = box_interval(origin, dir);
    if repeated() {
        return span;
    }
    return clip_to_cylinder(span, origin, dir, solid.box_max.w);
}

// `span` cut to where the ray lies within `radius` of the y axis; (span.x, −1) where it
// never does. Solved about the ray's closest approach to the axis, which keeps far eyes precise.
fn clip_to_cylinder(span: vec2<f32>, origin: vec3<f32>, dir: vec3<f32>, radius: f32) -> vec2<f32> {
    let across = dot(dir.xz, dir.xz);
    if across < 1.0e-12 {
        // Along the axis: inside the cylinder throughout, or never.
        if dot(origin.xz, origin.xz) > radius * radius {
            return vec2<f32>(span.x, -1.0);
        }
        return span;
    }
    let t_closest = -dot(origin.xz, dir.xz) / across;
    let closest = origin.xz + t_closest * dir.xz;
    let half_chord_sq = radius * radius - dot(closest, closest);
    if half_chord_sq < 0.0 {
        return vec2<f32>(span.x, -1.0);
    }
    let half_span = sqrt(half_chord_sq / across);
    return vec2<f32>(max(span.x, t_closest - half_span), min(span.y, t_closest + half_span));
}

// The ray's parameter interval inside the shape box, (t_enter, t_exit); empty when t_exit <
// t_enter. t_enter ≥ 0, so an eye inside the box starts at the eye.
fn box_interval(origin: vec3<f32>, dir: vec3<f32>) -> vec2<f32> {
    let tiny = vec3<f32>(1.0e-30);
    let safe_dir = select(dir, select(-tiny, tiny, dir >= vec3<f32>(0.0)), abs(dir) < tiny);
    let inverse = 1.0 / safe_dir;
    let t0 = (solid.box_min.xyz - origin) * inverse;
    let t1 = (solid.box_max.xyz - origin) * inverse;
    let near = min(t0, t1);
    let far = max(t0, t1);
    let t_enter = max(max(max(near.x, near.y), near.z), 0.0);
    let t_exit = min(min(far.x, far.y), far.z);
    return vec2<f32>(t_enter, t_exit);
}

struct March {
    hit: bool,
    t: f32,
    steps: u32,
}

// Ray march through the box: bounded steps on the distance field (never shorter than the
// minimum step nor than `footprint` = (a, b) → a + b·t, a fraction of the pixel's width at t;
// never past a cell wall), a hit when the bound drops below ε; a step that went inside is
// refined between the last outside and the inside point.
//
// Planar steps (safe stepping, float and half-float maps): within PLANAR_REACH_TEXELS of the surface, where sphere tracing
// closes in only geometrically (slowest along grazing rays), a step goes to where the ray meets
// the tangent plane of the surface, f / (−∇f · dir) (`f_gradient`), PLANAR_OVERSHOOT beyond it (so that it
// tends to land inside and be refined) and at most PLANAR_CAP bounds. A planar step that landed
// outside, its two bounds not covering it, with f rising along the ray (the nearest surface
// behind, as after passing through a thin part) is taken back to the bound's safe step.
fn march(origin: vec3<f32>, dir: vec3<f32>, footprint: vec2<f32>) -> March {
    var result = March(false, 0.0, 0u);
    let span = solid_interval(origin, dir);
    if span.y < span.x {
        return result;
    }
    let epsilon = solid.decode.w;
    let min_step = solid.steps.x;
    // Planar steps with safe stepping on float and half-float maps (an RGBA8 map's 8-bit
    // gradient tilts the tangent plane by up to half a degree).
    var planar_reach = PLANAR_REACH_TEXELS / solid.shape_domain.x;
    if solid.flags.x == 1.0 || shape_is_rgba8() {
        planar_reach = 0.0;
    }
    var t = span.x;
    var t_outside = t;
    var value_outside = 0.0;
    var value_inside = 0.0;
    var inside = false;
    // The bound before the last step and that step, where it was a planar one; else −1.
    var planar_bound = -1.0;
    var planar_step = 0.0;
    // Brackets up to this wide are refined by regula falsi, wider ones first bisected.
    var narrow = 4.0 * min_step;
    let iterations = u32(solid.counts.z);
    for (var i = 0u; i < iterations; i += 1u) {
        let p = origin + t * dir;
        let centre = cell_centre(p);
        let local = p - vec3<f32>(centre.x, 0.0, centre.y);
        let dist = distance_at(length(local.xz), local.y);
        let v = field_of(local, dist.x);
        result.steps += 1u;
        let bound = step_bound(v, dir);
        let value = max(v.x, v.y);
        // Inside is tested on the solid itself: the paper's d − e does not see the bevel.
        if value < 0.0 {
            result.hit = true;
            inside = true;
            value_inside = value;
            // A planar step's bracket ends just past the surface, on a nearly flat f:
            // regula falsi from the start.
            if planar_bound >= 0.0 {
                narrow = max(narrow, t - t_outside);
            }
            break;
        }
        // How fast f falls along the ray, −∇f · dir, is derived only where a planar step needs it.
        if planar_bound >= 0.0 && planar_bound + bound < planar_step && -dot(f_gradient(local, dist), dir) <= 0.0 {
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
        let least = max(min_step, footprint.x + t * footprint.y);
        var step = max(max(bound, least), meridian_step(local, dir, v.x));
        planar_bound = -1.0;
        if bound < planar_reach && v.x >= v.y {
            let slope = -dot(f_gradient(local, dist), dir);
            if slope > PLANAR_MIN_SLOPE {
                // Not past the interval's far end (a safe step may go there: nothing lies beyond).
                let planar = min(min(PLANAR_OVERSHOOT * v.x / slope, PLANAR_CAP * bound), span.y - t);
                if planar > step {
                    step = planar;
                    planar_bound = bound;
                }
            }
        }
        step = min(step, cell_exit(p, centre, dir) + 0.01 * min_step);
        planar_step = step;
        t += step;
        if t > span.y {
            break;
        }
    }
    if result.hit && inside {
        let refined = refine(origin, dir, vec2<f32>(t_outside, t), vec2<f32>(value_outside, value_inside), narrow);
        t = refined.x;
        result.steps += u32(refined.y);
    }
    result.t = t;
    return result;
}

// The surface between t_outside (implicit value f_out > 0) and t_inside (f_in < 0), with at
// most `counts.w` evaluations: bisection while the bracket is wider than `narrow` (four minimum
// steps, or a planar step's bracket: a secant on a wide bracket from a sphere-traced step may
// land far from the surface), regula falsi (Illinois rule) once it is narrow,
// where the field is nearly linear; then the secant root of the last bracket, which alone is as
// accurate as eight bisections on a bracket one minimum step wide. An evaluation within
// REFINE_SETTLED hit tolerances of 0 is the surface (a hundredth of the hit tolerance: far
// below the map's reconstruction error) and ends the search. Returns (t, evaluations).
fn refine(origin: vec3<f32>, dir: vec3<f32>, bracket: vec2<f32>, values: vec2<f32>, narrow: f32) -> vec2<f32> {
    var lo = bracket.x;
    var hi = bracket.y;
    var f_lo = values.x;
    var f_hi = values.y;
    var side = 0;
    let settled = REFINE_SETTLED * solid.decode.w;
    let refinement = u32(solid.counts.w);
    if refined() {
        for (var k = 0u; k < refinement; k += 1u) {
            var mid = 0.5 * (lo + hi);
            if hi - lo <= narrow {
                mid = secant_root(lo, hi, f_lo, f_hi);
            }
            let p = origin + mid * dir;
            let centre = cell_centre(p);
            let f_mid = inside_value(p - vec3<f32>(centre.x, 0.0, centre.y));
            if abs(f_mid) <= settled {
                return vec2<f32>(mid, f32(k + 1u));
            }
            if f_mid < 0.0 {
                hi = mid;
                f_hi = f_mid;
                if side == -1 {
                    f_lo = 0.5 * f_lo;
                }
                side = -1;
            } else {
                lo = mid;
                f_lo = f_mid;
                if side == 1 {
                    f_hi = 0.5 * f_hi;
                }
                side = 1;
            }
        }
    }
    if hi - lo <= narrow {
        return vec2<f32>(secant_root(lo, hi, f_lo, f_hi), f32(refinement));
    }
    return vec2<f32>(0.5 * (lo + hi), f32(refinement));
}

// Where the line through (lo, f_lo) and (hi, f_hi) crosses 0, kept inside the bracket (its
// midpoint where the values do not straddle 0 or the division degenerates).
fn secant_root(lo: f32, hi: f32, f_lo: f32, f_hi: f32) -> f32 {
    let root = hi - f_hi * (hi - lo) / (f_hi - f_lo);
    if f_lo > 0.0 && f_hi < 0.0 && root > lo && root < hi {
        return root;
    }
    return 0.5 * (lo + hi);
}

// Unit geometric normal (before bump) at a cell-local point: the gradient of the active term,
// f or a slab face. At the axis (r → 0) the radial part is dropped; a vanishing gradient
// falls back to facing the ray.
fn geometric_normal(p: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    let e = solid.variant.x;
    let dist = distance_at(length(p.xz), p.y);
    let f = field_of(p, dist.x).x;
    let above = p.y - solid.profile.x - e;
    let below = solid.profile.y - e - p.y;
    if above >= f && above >= below {
        return vec3<f32>(0.0, 1.0, 0.0);
    }
    if below >= f {
        return vec3<f32>(0.0, -1.0, 0.0);
    }
    let n = f_gradient(p, dist);
    let n_length = length(n);
    if n_length < 1.0e-12 {
        return -dir;
    }
    return n / n_length;
}

// The normal perturbed by the micro-relief: displacement a·H(u, v) along n, in the tangent
// frame T (around the axis), B = n × T (down the profile).
fn bumped_normal(p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let a = solid.variant.w;
    if !bumped() {
        return n;
    }
    let r = length(p.xz);
    // atan2(0, 0) is undefined in SPIR-V: on the axis u = 0.
    var u = 0.0;
    if r > 1.0e-7 {
        u = fract(atan2(p.z, p.x) / TAU);
    }
    let v = 1.0 - p.y / solid.profile.z;
    let tiles = solid.relief.xy;
    let slope = relief_bilinear(fract(u * tiles.x), fract(v * tiles.y)) * tiles;
    var around = vec3<f32>(0.0, 0.0, 1.0);
    if r > 1.0e-7 {
        around = vec3<f32>(-p.z, 0.0, p.x) / r;
    }
    var t = around - n * dot(n, around);
    let t_length = length(t);
    if t_length < 1.0e-6 {
        return n;
    }
    t = t / t_length;
    let bt = cross(n, t);
    let r_safe = max(r, 0.5 / solid.shape_domain.x);
    let dh_dt = a * slope.x / (TAU * r_safe);
    let dh_db = a * slope.y * (-bt.y) / solid.profile.z;
    return normalize(n - dh_dt * t - dh_db * bt);
}

// Soft self-shadow towards the light: 1 lit, 0 fully shadowed.
fn shadow(p: vec3<f32>, n: vec3<f32>) -> f32 {
    if !self_shadowed() {
        return 1.0;
    }
    return shadow_march(p, n, SHADOW_SOFTNESS);
}

// The solid's soft shadow at p (on a surface of normal n) towards the light: 1 lit, 0 fully
// shadowed, the penumbra min(softness · bound / t); whatever the self-shadow flag.
fn shadow_march(p: vec3<f32>, n: vec3<f32>, softness: f32) -> f32 {
    let dir = solid.light.xyz;
    let epsilon = solid.decode.w;
    let min_step = solid.steps.x;
    let origin = p + n * (4.0 * epsilon + min_step);
    let span = solid_interval(origin, dir);
    var lit = 1.0;
    var t = max(span.x, min_step);
    for (var i = 0u; i < SHADOW_ITERATIONS; i += 1u) {
        if t > span.y {
            break;
        }
        let q = origin + t * dir;
        let centre = cell_centre(q);
        let local = q - vec3<f32>(centre.x, 0.0, centre.y);
        let bound = safe_bound(field(local), dir);
        if bound < epsilon {
            return 0.0;
        }
        lit = min(lit, softness * bound / t);
        t += min(max(bound, min_step), cell_exit(q, centre, dir) + 0.01 * min_step);
    }
    return clamp(lit, 0.0, 1.0);
}

fn srgb_encode(linear: f32) -> f32 {
    let x = clamp(linear, 0.0, 1.0);
    if x <= 0.0031308 {
        return 12.92 * x;
    }
    return 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

// The studio environment's radiance along unit direction d, its horizon blurred over `blur`
// (0.02: sharp, 1: the cosine-weighted irradiance of a surface facing d).
fn environment(d: vec3<f32>, blur: f32) -> vec3<f32> {
    let sky = mix(SKY_HORIZON, SKY_ZENITH, clamp(d.y, 0.0, 1.0));
    return mix(FLOOR, sky, smoothstep(-blur, blur, d.y));
}

// Metallic-roughness shading (glTF's model): GGX specular with Smith–Schlick visibility and
// Lambert diffuse under the directional light, the studio environment as ambient light (its
// specular part through Karis' analytic split-sum fit); sRGB-encoded colour.
fn shade(n: vec3<f32>, dir: vec3<f32>, lit: f32) -> vec4<f32> {
    let l = solid.light.xyz;
    let ambient = solid.light.w;
    let base = solid.base_colour.xyz;
    let roughness = clamp(solid.material.x, 0.03, 1.0);
    let metalness = solid.material.y;
    let v = -dir;
    let n_dot_v = max(dot(n, v), 1.0e-4);
    let n_dot_l = max(dot(n, l), 0.0);
    let f0 = mix(vec3<f32>(0.04), base, metalness);
    let diffuse_colour = base * (1.0 - metalness);
    var direct = diffuse_colour * n_dot_l;
    if n_dot_l > 0.0 {
        let h = normalize(l + v);
        let n_dot_h = max(dot(n, h), 0.0);
        let v_dot_h = max(dot(v, h), 0.0);
        let alpha = roughness * roughness;
        let alpha2 = alpha * alpha;
        let denominator = n_dot_h * n_dot_h * (alpha2 - 1.0) + 1.0;
        let distribution = alpha2 / (0.5 * TAU * denominator * denominator);
        let k = (roughness + 1.0) * (roughness + 1.0) / 8.0;
        let visibility = 1.0 / ((n_dot_l * (1.0 - k) + k) * (n_dot_v * (1.0 - k) + k) * 4.0);
        let fresnel = f0 + (vec3<f32>(1.0) - f0) * pow(1.0 - v_dot_h, 5.0);
        direct += 0.5 * TAU * distribution * visibility * fresnel * n_dot_l;
    }
    let c0 = vec4<f32>(-1.0, -0.0275, -0.572, 0.022);
    let c1 = vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let fit = roughness * c0 + c1;
    let a004 = min(fit.x * fit.x, exp2(-9.28 * n_dot_v)) * fit.x + fit.y;
    let scale_bias = vec2<f32>(-1.04, 1.04) * a004 + fit.zw;
    let reflected = reflect(dir, n);
    let specular_ambient = environment(reflected, 0.02 + roughness * roughness) * (f0 * scale_bias.x + scale_bias.y);
    let ambient_light = diffuse_colour * environment(n, 1.0) + specular_ambient;
    let linear = ambient * ambient_light + (1.0 - ambient) * direct * lit;
    if view.viewport.w != 0.0 {
        // An sRGB target encodes itself.
        return vec4<f32>(clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
    }
    return vec4<f32>(srgb_encode(linear.x), srgb_encode(linear.y), srgb_encode(linear.z), 1.0);
}

// ---------------------------------------------------------------- camera

// The inverse of an affine matrix's 3 × 3 part applied to v: rows of the adjugate over the
// determinant.
fn inverse_linear_times(m: mat4x4<f32>, v: vec3<f32>) -> vec3<f32> {
    let a0 = m[0].xyz;
    let a1 = m[1].xyz;
    let a2 = m[2].xyz;
    let r0 = cross(a1, a2);
    let r1 = cross(a2, a0);
    let r2 = cross(a0, a1);
    return vec3<f32>(dot(r0, v), dot(r1, v), dot(r2, v)) / dot(a0, r0);
}

// The eye in object space as a homogeneous point: (x, y, z, 1) for a perspective projection,
// (direction towards the viewer, 0) for an orthographic one (clip_from_view[3][3] = 1). The
// view and model matrices are affine; the projection says where the eye is in view space.
fn eye_in_object_space(view_from_object: mat4x4<f32>) -> vec4<f32> {
    let w = 1.0 - view.clip_from_view[3][3];
    let eye_in_view = vec3<f32>(0.0, 0.0, 1.0 - w);
    let xyz = inverse_linear_times(view_from_object, eye_in_view - w * view_from_object[3].xyz);
    return vec4<f32>(xyz, w);
}

struct Ray {
    origin: vec3<f32>,
    dir: vec3<f32>,
}

// The ray from the eye through an object-space point (one the pixel covers), unit direction;
// an orthographic ray starts a box diagonal before that point, outside the box.
fn ray_through(point: vec3<f32>, eye: vec4<f32>) -> Ray {
    if eye.w != 0.0 {
        let origin = eye.xyz / eye.w;
        return Ray(origin, normalize(point - origin));
    }
    let dir = normalize(-eye.xyz);
    return Ray(point - length(solid.box_max.xyz - solid.box_min.xyz) * dir, dir);
}

// The smallest step's pixel term (a, b): a + b·t object units at ray distance t, the
// `steps.y` fraction of one pixel's width (perspective: grows with t; orthographic: constant).
fn pixel_footprint(view_from_object: mat4x4<f32>) -> vec2<f32> {
    let pixel = 2.0 / (view.clip_from_view[1][1] * view.viewport.y) * solid.steps.y;
    let orthographic = view.clip_from_view[3][3];
    let units_per_object_unit = length(view_from_object[1].xyz);
    return vec2<f32>(orthographic * pixel / units_per_object_unit, (1.0 - orthographic) * pixel);
}

// The engine's depth of an object-space point: NDC z, or NDC z mapped from [−1, 1] to [0, 1].
fn fragment_depth(p: vec3<f32>, view_from_object: mat4x4<f32>) -> f32 {
    let clip = view.clip_from_view * (view_from_object * vec4<f32>(p, 1.0));
    let z = clip.z / clip.w;
    if view.viewport.z != 0.0 {
        return 0.5 * z + 0.5;
    }
    return z;
}

// ---------------------------------------------------------------- entry points

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) object_position: vec3<f32>, // the box point, object space
    @location(1) @interpolate(flat) eye: vec4<f32>, // see eye_in_object_space
    // The columns of view_from_object (per draw, or per instance).
    @location(2) @interpolate(flat) view_from_object_x: vec4<f32>,
    @location(3) @interpolate(flat) view_from_object_y: vec4<f32>,
    @location(4) @interpolate(flat) view_from_object_z: vec4<f32>,
    @location(5) @interpolate(flat) view_from_object_w: vec4<f32>,
}

fn box_vertex(position: vec3<f32>, view_from_object: mat4x4<f32>) -> Varyings {
    var out: Varyings;
    out.clip = view.clip_from_view * (view_from_object * vec4<f32>(position, 1.0));
    out.object_position = position;
    out.eye = eye_in_object_space(view_from_object);
    out.view_from_object_x = view_from_object[0];
    out.view_from_object_y = view_from_object[1];
    out.view_from_object_z = view_from_object[2];
    out.view_from_object_w = view_from_object[3];
    return out;
}

fn view_from_object_of(in: Varyings) -> mat4x4<f32> {
    return mat4x4<f32>(in.view_from_object_x, in.view_from_object_y, in.view_from_object_z, in.view_from_object_w);
}

// The shape box of one object: `view.world_from_object` places it.
@vertex
fn vs_main(@location(0) position: vec3<f32>) -> Varyings {
    return box_vertex(position, view.view_from_world * view.world_from_object);
}

// Instances anywhere (hardware instancing): each instance's own model matrix, columns at
// locations 1–4, after `view.world_from_object`.
@vertex
fn vs_instanced(
    @location(0) position: vec3<f32>,
    @location(1) instance_x: vec4<f32>,
    @location(2) instance_y: vec4<f32>,
    @location(3) instance_z: vec4<f32>,
    @location(4) instance_w: vec4<f32>,
) -> Varyings {
    let instance = mat4x4<f32>(instance_x, instance_y, instance_z, instance_w);
    return box_vertex(position, view.view_from_world * view.world_from_object * instance);
}

// What a pixel's ray found: the march, and on a hit the point, its cell-local point and the
// geometric normal.
struct Surface {
    ray: Ray,
    march: March,
    p: vec3<f32>,
    local: vec3<f32>,
    normal: vec3<f32>,
}

// Drawn by its back faces (`steps.w` = 0), the proxy hands over where the ray leaves it, and
// the march starts at the box entry (or at an eye inside the box); drawn by its front faces
// (`steps.w` = 1), where the ray enters it, and the march starts there: any closed convex proxy
// holding the solid (the box, the hull) works either way. A uniform says which, not
// `front_facing`, whose sense engines flip for back-side materials.
fn find_surface(in: Varyings) -> Surface {
    let through = ray_through(in.object_position, in.eye);
    // March from the box or proxy entry, not the eye: far eyes keep their precision near the
    // solid.
    var t_start = solid_interval(through.origin, through.dir).x;
    if solid.steps.w == 1.0 {
        t_start = max(t_start, dot(in.object_position - through.origin, through.dir));
    }
    let origin = through.origin + t_start * through.dir;
    let ray = Ray(origin, through.dir);
    let m = march(origin, ray.dir, pixel_footprint(view_from_object_of(in)));
    var s = Surface(ray, m, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    if m.hit {
        s.p = origin + m.t * ray.dir;
        let centre = cell_centre(s.p);
        s.local = s.p - vec3<f32>(centre.x, 0.0, centre.y);
        s.normal = geometric_normal(s.local, ray.dir);
    }
    return s;
}

// A hit's colour: the project's shading of its bumped normal, with its self-shadow.
fn surface_colour(s: Surface) -> vec4<f32> {
    let shading_normal = bumped_normal(s.local, s.normal);
    return shade(shading_normal, s.ray.dir, shadow(s.p, shading_normal));
}

struct Shaded {
    @location(0) colour: vec4<f32>,
    @location(1) hit_position: vec4<f32>, // hit, x, y, z
    @location(2) normal_steps: vec4<f32>, // nx, ny, nz, steps
    @builtin(frag_depth) depth: f32,
}

// The engines' entry point and `revbump render`'s: the project's shading, the AOVs, the depth.
@fragment
fn fs_main(in: Varyings) -> Shaded {
    let s = find_surface(in);
    var out: Shaded;
    if !s.march.hit {
        if solid.flags.w == 0.0 {
            discard;
        }
        out.colour = BACKGROUND;
        out.hit_position = vec4<f32>(0.0);
        out.normal_steps = vec4<f32>(0.0, 0.0, 0.0, f32(s.march.steps));
        out.depth = 0.0;
        return out;
    }
    out.colour = surface_colour(s);
    out.hit_position = vec4<f32>(1.0, s.p);
    out.normal_steps = vec4<f32>(s.normal, f32(s.march.steps));
    out.depth = fragment_depth(s.p, view_from_object_of(in));
    return out;
}

struct Geometry {
    @location(0) view_position: vec4<f32>, // xyz: the hit in view space; w: 1
    @location(1) view_normal: vec4<f32>,   // xyz: the bumped unit normal in view space; w: 0
    @builtin(frag_depth) depth: f32,
}

// For an engine's own lighting (three.js 'standard' shading, deferred G-buffers): the hit and
// its bumped normal in view space, and the depth. Misses are discarded.
@fragment
fn fs_geometry(in: Varyings) -> Geometry {
    let s = find_surface(in);
    if !s.march.hit {
        discard;
    }
    let view_from_object = view_from_object_of(in);
    let n = bumped_normal(s.local, s.normal);
    // Normals transform by the inverse transpose: Σ n_i · (row i of the inverse).
    let a0 = view_from_object[0].xyz;
    let a1 = view_from_object[1].xyz;
    let a2 = view_from_object[2].xyz;
    let n_view = cross(a1, a2) * n.x + cross(a2, a0) * n.y + cross(a0, a1) * n.z;
    var out: Geometry;
    out.view_position = vec4<f32>((view_from_object * vec4<f32>(s.p, 1.0)).xyz, 1.0);
    out.view_normal = vec4<f32>(normalize(n_view * sign(dot(a0, cross(a1, a2)))), 0.0);
    out.depth = fragment_depth(s.p, view_from_object_of(in));
    return out;
}

struct DepthOnly {
    @location(0) depth_colour: vec4<f32>, // the depth in rgb, 1: targets need an output (WebGL)
    @builtin(frag_depth) depth: f32,
}

// Depth only (shadow maps, depth pre-passes): misses discarded, hits write their depth.
@fragment
fn fs_depth(in: Varyings) -> DepthOnly {
    let s = find_surface(in);
    if !s.march.hit {
        discard;
    }
    let depth = fragment_depth(s.p, view_from_object_of(in));
    return DepthOnly(vec4<f32>(vec3<f32>(depth), 1.0), depth);
}

// The fill-rate floor for benchmarks: the same box, targets and depth write, no march.
@fragment
fn fs_floor(in: Varyings) -> Shaded {
    var out: Shaded;
    out.colour = BACKGROUND;
    out.hit_position = vec4<f32>(0.0);
    out.normal_steps = vec4<f32>(0.0);
    out.depth = in.clip.z;
    return out;
}

// The editor's viewport: colour only (inside egui's render pass, no depth buffer), misses
// discarded so the panel behind shows through.
@fragment
fn fs_viewport(in: Varyings) -> @location(0) vec4<f32> {
    let s = find_surface(in);
    if !s.march.hit {
        discard;
    }
    return surface_colour(s);
}

// ---------------------------------------------------------------- studio ground

// The editor's studio ground (`GroundPipeline`): a square in the plane of the box's bottom
// (y_bot − e, where the solid stands), GROUND_EXTENT × the box's largest side from its centre,
// lit by the light and the environment, darkened by the solid's shadow (the self-shadow's
// march), fading out towards its rim. Drawn before the solid, premultiplied alpha.
const GROUND_EXTENT: f32 = 3.0;
const GROUND_ALBEDO: vec3<f32> = vec3<f32>(0.55, 0.55, 0.56);
// Sharper than the self-shadow's: the ground lies far from most of the solid, and the
// penumbra must fade out before the rays leave the box (where no bound is read).
const GROUND_SHADOW_SOFTNESS: f32 = 32.0;

struct GroundVaryings {
    @builtin(position) clip: vec4<f32>,
    @location(0) object: vec3<f32>,
}

fn ground_half_size() -> f32 {
    let size = solid.box_max.xyz - solid.box_min.xyz;
    return GROUND_EXTENT * max(size.x, max(size.y, size.z));
}

@vertex
fn vs_ground(@builtin(vertex_index) index: u32) -> GroundVaryings {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(1.0, -1.0),
    );
    let corner = corners[index];
    let centre = 0.5 * (solid.box_min.xz + solid.box_max.xz);
    let half_size = ground_half_size();
    let p = vec3<f32>(centre.x + corner.x * half_size, solid.box_min.y, centre.y + corner.y * half_size);
    var out: GroundVaryings;
    out.clip = view.clip_from_view * view.view_from_world * view.world_from_object * vec4<f32>(p, 1.0);
    out.object = p;
    return out;
}

// The ground's colour at p, premultiplied by its alpha (it fades out towards its rim).
fn ground_colour(p: vec3<f32>) -> vec4<f32> {
    let up = vec3<f32>(0.0, 1.0, 0.0);
    let lit = shadow_march(p, up, GROUND_SHADOW_SOFTNESS);
    let ambient = solid.light.w;
    let direct = max(solid.light.y, 0.0) * lit;
    let linear = GROUND_ALBEDO * (ambient * environment(up, 1.0) + (1.0 - ambient) * direct);
    let centre = 0.5 * (solid.box_min.xz + solid.box_max.xz);
    let rim = length(p.xz - centre) / ground_half_size();
    let alpha = 1.0 - smoothstep(0.3, 1.0, rim);
    var colour = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if view.viewport.w == 0.0 {
        colour = vec3<f32>(srgb_encode(colour.x), srgb_encode(colour.y), srgb_encode(colour.z));
    }
    return vec4<f32>(colour * alpha, alpha);
}

// The ground in the editor's viewport: colour only, premultiplied alpha.
@fragment
fn fs_ground(in: GroundVaryings) -> @location(0) vec4<f32> {
    return ground_colour(in.object);
}

struct GroundTargets {
    @location(0) colour: vec4<f32>,
    @location(1) hit_position: vec4<f32>,
    @location(2) normal_steps: vec4<f32>,
}

// The ground in offscreen renders (`revbump render`): the colour blended over the background,
// zero AOVs (it is not the solid), the plane's own depth, written and tested, so that the
// solid's depth write decides which is in front.
@fragment
fn fs_ground_targets(in: GroundVaryings) -> GroundTargets {
    return GroundTargets(ground_colour(in.object), vec4<f32>(0.0), vec4<f32>(0.0));
}
