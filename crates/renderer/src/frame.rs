//! The per-frame uniforms: a `#[repr(C)]` Pod mirror of the WGSL `Frame` struct, built once
//! from the scene and read both by the GPU shader and by the CPU twin, so the two start from
//! the very same numbers.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

use crate::maps::RenderMaps;
use crate::scene::{Camera, Light, Params, Quality, Stepping};
use crate::solid::ShapeBox;

/// Stand-in for c = ∞ in the uniforms (WGSL arithmetic on infinities is not portable).
pub const UNLIMITED_CHAMFER: f32 = 1.0e30;

/// A march stops as a hit when the lower bound of the distance to the solid is below this,
/// texels.
pub const HIT_EPSILON_TEXELS: f32 = 0.01;

/// The smallest march step, texels: bounds the iterations spent on grazing rays; a step through
/// the surface is caught by the sign of f and refined by bisection.
pub const MIN_STEP_TEXELS: f32 = 0.1;

/// The smallest march step also grows with the distance t along the ray, to this fraction of
/// the width one pixel covers there: a step may then pass through solid only where the ray's
/// chord through it is shorter than that, and grazing rays no longer spend their iterations
/// creeping along the surface. Half a pixel lost thin rims seen edge-on (a cone's base rim from
/// above: 0.5 % of its pixels); a tenth keeps them.
pub const MIN_STEP_PIXELS: f32 = 0.1;

/// The background colour of rendered images (sRGB, 8-bit), where no solid is hit.
pub const BACKGROUND_SRGB8: [u8; 4] = [38, 40, 46, 255];

/// Mirror of the WGSL `Frame` uniform struct (same field order; every field 16-byte sized).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// Object space to clip space, reversed Z with an infinite far plane (depth = near / distance).
    pub clip_from_object: [[f32; 4]; 4],
    /// xyz: the eye, object space; w: the near-plane distance.
    pub eye: [f32; 4],
    /// xyz: camera right × tan(fovy/2) × aspect.
    pub camera_right: [f32; 4],
    /// xyz: camera up × tan(fovy/2).
    pub camera_up: [f32; 4],
    /// xyz: unit view direction.
    pub camera_forward: [f32; 4],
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
    /// xyz: unit direction towards the light; w: ambient.
    pub light: [f32; 4],
    /// Image width and height (pixels); minimum step (object units); minimum step per unit of
    /// ray distance (the pixel footprint × MIN_STEP_PIXELS).
    pub image: [f32; 4],
    /// Copies nx, nz; march iterations; bisection steps.
    pub counts: [u32; 4],
    /// Stepping (0 safe, 1 paper), shadows (0/1), RGBA8 layouts (bit 0 shape map, bit 1 depth
    /// map), write misses (0/1).
    pub flags: [u32; 4],
    /// The image's origin in the framebuffer (pixels; 0, 0 offscreen), linear colour output for
    /// sRGB targets (0/1), unused.
    pub viewport: [f32; 4],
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

impl FrameUniforms {
    /// Builds the uniforms of a frame.
    pub fn new(maps: &RenderMaps, shape_box: &ShapeBox, settings: &FrameSettings) -> Self {
        let FrameSettings { params, camera, light, quality, size, write_misses } = *settings;
        let width = size[0].max(1) as f32;
        let height = size[1].max(1) as f32;
        let basis = CameraBasis::of(&camera);
        let tan_half = (0.5 * camera.fovy_degrees.to_radians()).tan();
        let aspect = width / height;
        let eye = Vec3::from(camera.eye);

        // Near plane: just in front of the box, or a tiny fraction of its size from inside it.
        let diagonal = (shape_box.max - shape_box.min).length().max(1e-6);
        let outside_gap = (shape_box.min - eye).max(eye - shape_box.max).max(Vec3::ZERO).length();
        // Clipping works on view depth: a corner ray at angle θ reaches the box at depth gap·cos θ.
        let corner_cos = 1.0 / (1.0 + (tan_half * aspect).powi(2) + tan_half * tan_half).sqrt();
        let near = (0.5 * outside_gap * corner_cos).max(1e-5 * diagonal);
        let view_from_object = Mat4::from_cols(
            Vec4::new(basis.right.x, basis.up.x, -basis.forward.x, 0.0),
            Vec4::new(basis.right.y, basis.up.y, -basis.forward.y, 0.0),
            Vec4::new(basis.right.z, basis.up.z, -basis.forward.z, 0.0),
            Vec4::new(-basis.right.dot(eye), -basis.up.dot(eye), basis.forward.dot(eye), 1.0),
        );
        // Reversed Z, infinite far: z_clip = near, w_clip = −z_view, so depth = near / distance.
        let clip_from_view = Mat4::from_cols(
            Vec4::new(1.0 / (tan_half * aspect), 0.0, 0.0, 0.0),
            Vec4::new(0.0, 1.0 / tan_half, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, -1.0),
            Vec4::new(0.0, 0.0, near, 0.0),
        );
        let clip_from_object = clip_from_view * view_from_object;

        let texels_per_unit = maps.shape_domain.texels_per_unit;
        let texel = 1.0 / texels_per_unit;
        let light_direction = Vec3::from(light.direction).normalize();
        Self {
            clip_from_object: clip_from_object.to_cols_array_2d(),
            eye: [eye.x, eye.y, eye.z, near],
            camera_right: (basis.right * tan_half * aspect).extend(0.0).to_array(),
            camera_up: (basis.up * tan_half).extend(0.0).to_array(),
            camera_forward: basis.forward.extend(0.0).to_array(),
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
            image: [width, height, MIN_STEP_TEXELS * texel, MIN_STEP_PIXELS * 2.0 * tan_half / height],
            counts: [params.repeat[0], params.repeat[1], quality.iterations, quality.refinement],
            flags: [
                match quality.stepping {
                    Stepping::Safe => 0,
                    Stepping::Paper => 1,
                },
                light.shadows as u32,
                maps.is_rgba8() as u32 | (maps.relief_is_rgba8() as u32) << 1,
                write_misses as u32,
            ],
            viewport: [0.0; 4],
        }
    }

    /// Places the image at `origin` (pixels) of a larger framebuffer, e.g. an egui panel, and
    /// selects linear colour output for sRGB targets.
    pub fn in_viewport(mut self, origin: [f32; 2], linear_output: bool) -> Self {
        self.viewport = [origin[0], origin[1], if linear_output { 1.0 } else { 0.0 }, 0.0];
        self
    }

    /// The eye, object space.
    pub fn eye(&self) -> Vec3 {
        Vec4::from(self.eye).truncate()
    }

    /// The unit ray direction through the centre of pixel (col, row), row 0 at the top
    /// (CONTRACT §3), as the shader computes it from the fragment position.
    pub fn ray_direction(&self, pixel_centre_x: f32, pixel_centre_y: f32) -> Vec3 {
        let ndc_x = 2.0 * pixel_centre_x / self.image[0] - 1.0;
        let ndc_y = 1.0 - 2.0 * pixel_centre_y / self.image[1];
        let forward = Vec4::from(self.camera_forward).truncate();
        let right = Vec4::from(self.camera_right).truncate();
        let up = Vec4::from(self.camera_up).truncate();
        (forward + ndc_x * right + ndc_y * up).normalize()
    }
}
