//! The shader's two uniform blocks as `#[repr(C)]` Pod mirrors of the WGSL structs: `View`,
//! what an engine sets every frame (model, view and projection matrices, viewport size, depth
//! convention), and `Solid`, the project's constants. Built once per frame and read both by the
//! GPU shader and by the CPU twin, so the two start from the very same numbers.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

use crate::maps::RenderMaps;
use crate::scene::{Camera, Light, Material, Params, Quality, Stepping};
use crate::solid::ShapeBox;

/// Stand-in for c = ∞ in the uniforms (WGSL arithmetic on infinities is not portable).
pub const UNLIMITED_CHAMFER: f32 = 1.0e30;

/// A march stops as a hit when the lower bound of the distance to the solid is below this,
/// texels.
pub const HIT_EPSILON_TEXELS: f32 = 0.01;
/// Refinement ends at an evaluation within this fraction of the hit tolerance of the surface:
/// a hundredth of it (10⁻⁴ texel), far below the maps' reconstruction error (the shader's
/// `REFINE_SETTLED`).
pub const REFINE_SETTLED: f32 = 0.01;

/// Planar steps reach this far from the surface, texels: within it a march step goes to where
/// the ray meets the surface's tangent plane (the shader's `march`), beyond it sphere tracing's
/// bound is already a long step.
pub const PLANAR_REACH_TEXELS: f32 = 8.0;
/// A planar step is at most this many times the safe bound: it passes through solid only where
/// the ray's chord through it lies within those few bounds of another surface, and a step that
/// may have done so (landed outside, uncovered by its bounds, f rising) is taken back.
pub const PLANAR_CAP: f32 = 4.0;
/// A planar step goes this much beyond the tangent plane's crossing, so that it tends to land
/// just inside a convex surface (which lies behind its tangent plane) and be refined there.
pub const PLANAR_OVERSHOOT: f32 = 1.05;
/// Planar steps are taken only where f falls at least this fast along the ray (−∇f · dir):
/// nearly tangent rays would aim at a crossing far away.
pub const PLANAR_MIN_SLOPE: f32 = 0.05;

/// The smallest march step, texels: bounds the iterations spent on grazing rays; a step through
/// the surface is caught by the sign of f and refined (the shader's `refine`).
pub const MIN_STEP_TEXELS: f32 = 0.1;

/// The smallest march step also grows with the distance t along the ray, to this fraction of
/// the width one pixel covers there: a step may then pass through solid only where the ray's
/// chord through it is shorter than that, and grazing rays no longer spend their iterations
/// creeping along the surface. Half a pixel lost thin rims seen edge-on (a cone's base rim from
/// above: 0.5 % of its pixels); a tenth keeps them.
pub const MIN_STEP_PIXELS: f32 = 0.1;

/// The background colour of rendered images (sRGB, 8-bit), where no solid is hit.
pub const BACKGROUND_SRGB8: [u8; 4] = [38, 40, 46, 255];

/// How an engine's depth buffer reads normalized device z: the one switch an engine sets
/// besides its matrices. A reversed depth buffer needs no switch of its own: its projection
/// matrix already maps near to 1 and far to 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DepthRange {
    /// NDC z ∈ [0, 1] is the depth: WebGPU, Vulkan, Direct3D, Metal, OpenGL with
    /// `glClipControl(…, GL_ZERO_TO_ONE)` (three.js with `reversedDepthBuffer`).
    #[default]
    ZeroToOne,
    /// NDC z ∈ [−1, 1], depth = (z + 1) / 2: OpenGL's and WebGL's default (three.js).
    MinusOneToOne,
}

/// Mirror of the WGSL `View` uniform struct: what an engine sets every frame, all of which it
/// already has. Column-major matrices.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ViewUniforms {
    /// The model matrix: world space from object space (any affine transform).
    pub world_from_object: [[f32; 4]; 4],
    /// The view matrix: view space (camera looking down −Z, +Y up) from world space.
    pub view_from_world: [[f32; 4]; 4],
    /// The projection matrix, perspective or orthographic (`[3][3]` = 0 or 1).
    pub clip_from_view: [[f32; 4]; 4],
    /// Viewport width and height (pixels); depth range (0: [`DepthRange::ZeroToOne`], 1:
    /// [`DepthRange::MinusOneToOne`]); colour output (0: sRGB-encoded, 1: linear for sRGB
    /// targets).
    pub viewport: [f32; 4],
}

/// Mirror of the WGSL `Solid` uniform struct: constants of the project (variant, maps, box,
/// light, quality); changes only when those do. Counts and flags are whole numbers stored as
/// f32, so that engines whose uniform blocks hold only floats (three.js) can carry them.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SolidUniforms {
    /// xyz: shape box minimum; w: repetition pitch 2 R_max.
    pub box_min: [f32; 4],
    /// xyz: shape box maximum; w: R_max.
    pub box_max: [f32; 4],
    /// e, b, c (UNLIMITED_CHAMFER for ∞), a.
    pub variant: [f32; 4],
    /// y_top, y_bot, the profile height H/W, unused.
    pub profile: [f32; 4],
    /// Shape map: texels per unit, y of the top edge of row 0, width, height (texels).
    pub shape_domain: [f32; 4],
    /// RGBA8 decoding: distance offset, distance scale, derivative scale; w: hit epsilon
    /// (object units).
    pub decode: [f32; 4],
    /// Relief tiles tu, tv; depth-map width and height (texels).
    pub relief: [f32; 4],
    /// xyz: unit direction towards the light, object space; w: ambient.
    pub light: [f32; 4],
    /// xyz: base colour, linear; w: 1.
    pub base_colour: [f32; 4],
    /// Perceptual roughness, metalness; the studio ground drawn (0/1); unused.
    pub material: [f32; 4],
    /// Minimum step (object units); minimum step as a fraction of a pixel's width
    /// ([`MIN_STEP_PIXELS`]); the distance clamp while painting (object units,
    /// [`UNLIMITED_CHAMFER`] for none: [`RenderMaps::live_band_texels`]); unused.
    pub steps: [f32; 4],
    /// Copies nx, nz; march iterations; refinement steps.
    pub counts: [f32; 4],
    /// Stepping (0 safe, 1 paper), shadows (0/1), RGBA8 layouts (bit 0 shape map, bit 1 depth
    /// map), write misses (0/1).
    pub flags: [f32; 4],
    /// While painting: the rectangle of shape-map texels (x0, y0, x1, y1, domain coordinates)
    /// holding every changed site, beyond whose band the clamp is the distance from it
    /// ([`RenderMaps::live_changed`]); zeros (unused) for an exact map.
    pub live: [f32; 4],
}

/// Both uniform blocks of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameUniforms {
    /// Per frame: matrices and viewport.
    pub view: ViewUniforms,
    /// The project's constants.
    pub solid: SolidUniforms,
}

/// Everything a frame needs besides the maps.
#[derive(Clone, Copy, Debug)]
pub struct FrameSettings {
    /// Variant parameters.
    pub params: Params,
    /// Camera.
    pub camera: Camera,
    /// Light.
    pub light: Light,
    /// The surface's material.
    pub material: Material,
    /// Quality (iterations, refinement, stepping).
    pub quality: Quality,
    /// Image size in pixels.
    pub size: [u32; 2],
    /// Whether misses write the background and AOV zeros (offscreen renders with AOVs) instead
    /// of being discarded (the viewport, where other geometry shows through).
    pub write_misses: bool,
}

/// An orthonormal camera basis: right, up, forward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraBasis {
    /// Image right.
    pub right: Vec3,
    /// Image up.
    pub up: Vec3,
    /// View direction.
    pub forward: Vec3,
}

impl CameraBasis {
    /// The basis of a camera with up = +Y (CONTRACT §3). Looking straight along ±Y, where +Y
    /// gives no horizon, image up is −Z looking down and +Z looking up (the far side of the
    /// default camera's view stays at the top).
    pub fn of(camera: &Camera) -> Self {
        let forward = (Vec3::from(camera.target) - Vec3::from(camera.eye)).normalize();
        let world_up =
            if forward.y.abs() > 0.999_99 { Vec3::new(0.0, 0.0, forward.y.signum()) } else { Vec3::Y };
        let right = forward.cross(world_up).normalize();
        let up = right.cross(forward);
        Self { right, up, forward }
    }
}

/// The view matrix of a camera: view space from object space (revbump's camera lives in
/// object space; the model matrix of its renders is the identity).
pub fn view_from_camera(camera: &Camera) -> Mat4 {
    let basis = CameraBasis::of(camera);
    let eye = Vec3::from(camera.eye);
    Mat4::from_cols(
        Vec4::new(basis.right.x, basis.up.x, -basis.forward.x, 0.0),
        Vec4::new(basis.right.y, basis.up.y, -basis.forward.y, 0.0),
        Vec4::new(basis.right.z, basis.up.z, -basis.forward.z, 0.0),
        Vec4::new(-basis.right.dot(eye), -basis.up.dot(eye), basis.forward.dot(eye), 1.0),
    )
}

/// The perspective projection of `revbump render`: reversed Z with an infinite far plane
/// (depth = near / distance, [`DepthRange::ZeroToOne`]), the near plane just in front of the
/// box, or a tiny fraction of its size from inside it.
pub fn reversed_z_projection(camera: &Camera, shape_box: &ShapeBox, size: [u32; 2]) -> Mat4 {
    let aspect = size[0].max(1) as f32 / size[1].max(1) as f32;
    let tan_half = (0.5 * camera.fovy_degrees.to_radians()).tan();
    let eye = Vec3::from(camera.eye);
    let diagonal = (shape_box.max - shape_box.min).length().max(1e-6);
    let outside_gap = (shape_box.min - eye).max(eye - shape_box.max).max(Vec3::ZERO).length();
    // Clipping works on view depth: a corner ray at angle θ reaches the box at depth gap·cos θ.
    let corner_cos = 1.0 / (1.0 + (tan_half * aspect).powi(2) + tan_half * tan_half).sqrt();
    let near = (0.5 * outside_gap * corner_cos).max(1e-5 * diagonal);
    Mat4::from_cols(
        Vec4::new(1.0 / (tan_half * aspect), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0 / tan_half, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.0, -1.0),
        Vec4::new(0.0, 0.0, near, 0.0),
    )
}

impl ViewUniforms {
    /// An engine's view: its model, view and projection matrices, viewport size (pixels) and
    /// depth convention; colours sRGB-encoded.
    pub fn new(
        world_from_object: Mat4,
        view_from_world: Mat4,
        clip_from_view: Mat4,
        size: [u32; 2],
        depth_range: DepthRange,
    ) -> Self {
        Self {
            world_from_object: world_from_object.to_cols_array_2d(),
            view_from_world: view_from_world.to_cols_array_2d(),
            clip_from_view: clip_from_view.to_cols_array_2d(),
            viewport: [
                size[0].max(1) as f32,
                size[1].max(1) as f32,
                match depth_range {
                    DepthRange::ZeroToOne => 0.0,
                    DepthRange::MinusOneToOne => 1.0,
                },
                0.0,
            ],
        }
    }

    /// View space from object space: view × model, as the vertex stage forms it.
    pub fn view_from_object(&self) -> Mat4 {
        Mat4::from_cols_array_2d(&self.view_from_world) * Mat4::from_cols_array_2d(&self.world_from_object)
    }

    /// Clip space from object space: projection × view × model.
    pub fn clip_from_object(&self) -> Mat4 {
        Mat4::from_cols_array_2d(&self.clip_from_view) * self.view_from_object()
    }

    /// The image size in pixels.
    pub fn size(&self) -> [u32; 2] {
        [self.viewport[0] as u32, self.viewport[1] as u32]
    }
}

impl SolidUniforms {
    /// The project's constants for these maps, box and settings (camera and size unused).
    pub fn new(maps: &RenderMaps, shape_box: &ShapeBox, settings: &FrameSettings) -> Self {
        let FrameSettings { params, light, material, quality, write_misses, .. } = *settings;
        let texels_per_unit = maps.shape_domain.texels_per_unit;
        let texel = 1.0 / texels_per_unit;
        let light_direction = Vec3::from(light.direction).normalize();
        Self {
            box_min: shape_box.min.extend(2.0 * shape_box.cell_radius).to_array(),
            box_max: shape_box.max.extend(shape_box.cell_radius).to_array(),
            variant: [
                params.extension,
                params.bevel,
                params.chamfer.unwrap_or(UNLIMITED_CHAMFER).min(UNLIMITED_CHAMFER),
                params.bump,
            ],
            profile: [maps.extent.y_top, maps.extent.y_bot, maps.profile_height_units, 0.0],
            shape_domain: [
                texels_per_unit,
                maps.shape_domain.y_max,
                maps.shape_domain.width as f32,
                maps.shape_domain.height as f32,
            ],
            decode: [
                maps.distance_offset,
                maps.distance_scale,
                maps.derivative_scale,
                HIT_EPSILON_TEXELS * texel,
            ],
            relief: [
                params.relief_tiles[0],
                params.relief_tiles[1],
                maps.relief_size[0] as f32,
                maps.relief_size[1] as f32,
            ],
            light: light_direction.extend(light.ambient).to_array(),
            base_colour: Vec3::from(material.linear_base_colour()).extend(1.0).to_array(),
            material: [material.roughness, material.metalness, if light.ground { 1.0 } else { 0.0 }, 0.0],
            steps: [MIN_STEP_TEXELS * texel, MIN_STEP_PIXELS, maps.distance_clamp(), 0.0],
            counts: [
                params.repeat[0] as f32,
                params.repeat[1] as f32,
                quality.iterations as f32,
                quality.refinement as f32,
            ],
            flags: [
                match quality.stepping {
                    Stepping::Safe => 0.0,
                    Stepping::Paper => 1.0,
                },
                if light.shadows { 1.0 } else { 0.0 },
                (maps.is_rgba8() as u32 | (maps.relief_is_rgba8() as u32) << 1) as f32,
                if write_misses { 1.0 } else { 0.0 },
            ],
            live: match maps.live_band_texels {
                Some(_) => {
                    let rect = maps.live_changed;
                    [rect.x0 as f32, rect.y0 as f32, rect.x1 as f32, rect.y1 as f32]
                }
                None => [0.0; 4],
            },
        }
    }
}

impl FrameUniforms {
    /// Whether the studio ground is drawn under the solid ([`Light::ground`]).
    pub fn ground_drawn(&self) -> bool {
        self.solid.material[2] != 0.0
    }

    /// The uniforms of a `revbump render` frame: the settings' camera looking at the object
    /// (model = identity) through [`reversed_z_projection`].
    pub fn new(maps: &RenderMaps, shape_box: &ShapeBox, settings: &FrameSettings) -> Self {
        let view = ViewUniforms::new(
            Mat4::IDENTITY,
            view_from_camera(&settings.camera),
            reversed_z_projection(&settings.camera, shape_box, settings.size),
            settings.size,
            DepthRange::ZeroToOne,
        );
        Self { view, solid: SolidUniforms::new(maps, shape_box, settings) }
    }

    /// The uniforms as the renderer draws `shape_box`'s proxy: by its front faces where this
    /// frame's eye is outside the box ([`ShapeBox::draws_front_faces`]; `solid.steps[3]` = 1,
    /// each ray starts where it enters the proxy), else by its back faces (0: how engines draw
    /// the exported box, the value [`FrameUniforms::new`] leaves).
    pub fn drawing_proxy(mut self, shape_box: &ShapeBox) -> Self {
        let front = shape_box.draws_front_faces(crate::cpu::eye_in_object_space(&self.view));
        self.solid.steps[3] = if front { 1.0 } else { 0.0 };
        self
    }

    /// Whether the proxy is drawn by its front faces (`solid.steps[3]` = 1).
    pub fn front_faces_drawn(&self) -> bool {
        self.solid.steps[3] == 1.0
    }

    /// Selects linear colour output, for sRGB targets (which encode themselves).
    pub fn with_linear_output(mut self, linear_output: bool) -> Self {
        self.view.viewport[3] = if linear_output { 1.0 } else { 0.0 };
        self
    }

    /// The image size in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.view.size()
    }
}
