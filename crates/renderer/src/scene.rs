//! The scene parameters, in object units (CONTRACT §1–3), with validation.

use serde::{Deserialize, Serialize};

/// Largest extension e, object units (four profile widths).
pub const MAX_EXTENSION: f32 = 4.0;
/// Largest bevel slope b.
pub const MAX_BEVEL: f32 = 64.0;
/// Largest finite chamfer depth c, object units.
pub const MAX_CHAMFER: f32 = 64.0;
/// Largest |bump scale a|.
pub const MAX_BUMP: f32 = 16.0;
/// Largest number of copies along X or Z.
pub const MAX_REPEAT: u32 = 256;
/// Largest relief tiling along u or v.
pub const MAX_RELIEF_TILES: f32 = 1024.0;
/// Largest ray-march iteration count.
pub const MAX_ITERATIONS: u32 = 4096;
/// Largest refinement count.
pub const MAX_REFINEMENT: u32 = 64;

/// A scene value out of range; the message names the value and its valid range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// A number is NaN or infinite where a finite one is needed.
    #[error("{name} must be a finite number, got {value}")]
    NotFinite {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f32,
    },
    /// A number is outside its range.
    #[error("{name} must be between {min} and {max}, got {value}")]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// The camera's eye and target coincide (or nearly: no view direction).
    #[error("the camera's eye and target are the same point")]
    DegenerateCamera,
    /// The light direction is the zero vector.
    #[error("the light direction must not be zero")]
    DegenerateLight,
}

/// Checks that `value` (named `name` in the error) is finite and within `min..=max`.
pub fn check(name: &'static str, value: f32, min: f32, max: f32) -> Result<(), SceneError> {
    if !value.is_finite() {
        return Err(SceneError::NotFinite { name, value });
    }
    if value < min || value > max {
        return Err(SceneError::OutOfRange { name, value: value as f64, min: min as f64, max: max as f64 });
    }
    Ok(())
}

fn check_count(name: &'static str, value: u32, min: u32, max: u32) -> Result<(), SceneError> {
    if value < min || value > max {
        return Err(SceneError::OutOfRange { name, value: value as f64, min: min as f64, max: max as f64 });
    }
    Ok(())
}

/// The one parameter set behind the four variants (CONTRACT §2). The rendered solid is
/// `{ p : y_bot − e ≤ p.y ≤ y_top + e  and  d(p) ≤ e + b · clamp(depth(p), 0, c) }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Extension e ≥ 0, object units.
    pub extension: f32,
    /// Bevel slope b ≥ 0 (dimensionless).
    pub bevel: f32,
    /// Chamfer depth c ≥ 0, object units; `None` is c = ∞ (no chamfer limit), `null` in JSON.
    pub chamfer: Option<f32>,
    /// Bump scale a (any real within ±[`MAX_BUMP`]; 0 = no bump), object units of relief at H = 1.
    pub bump: f32,
    /// Copies along X and Z, `[nx, nz]`, each ≥ 1.
    pub repeat: [u32; 2],
    /// Tiling of the height map around the axis and down the profile, `[tu, tv]`.
    pub relief_tiles: [f32; 2],
}

impl Default for Params {
    fn default() -> Self {
        Self {
            extension: 0.0,
            bevel: 0.0,
            chamfer: None,
            bump: 0.0,
            repeat: [1, 1],
            relief_tiles: [1.0, 1.0],
        }
    }
}

impl Params {
    /// Checks every value against its range.
    pub fn validate(&self) -> Result<(), SceneError> {
        check("extension e", self.extension, 0.0, MAX_EXTENSION)?;
        check("bevel slope b", self.bevel, 0.0, MAX_BEVEL)?;
        if let Some(chamfer) = self.chamfer {
            check("chamfer depth c", chamfer, 0.0, MAX_CHAMFER)?;
        }
        check("bump scale a", self.bump, -MAX_BUMP, MAX_BUMP)?;
        check_count("repeat nx", self.repeat[0], 1, MAX_REPEAT)?;
        check_count("repeat nz", self.repeat[1], 1, MAX_REPEAT)?;
        check("relief tiles tu", self.relief_tiles[0], 1e-3, MAX_RELIEF_TILES)?;
        check("relief tiles tv", self.relief_tiles[1], 1e-3, MAX_RELIEF_TILES)?;
        Ok(())
    }

    /// The chamfer depth as a number, `f32::INFINITY` for no limit.
    pub fn chamfer_depth(&self) -> f32 {
        self.chamfer.unwrap_or(f32::INFINITY)
    }
}

/// A perspective camera in object space (CONTRACT §3): up = +Y, vertical field of view in
/// degrees, aspect = width / height of the image.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Eye position, object units.
    pub eye: [f32; 3],
    /// Point looked at, object units.
    pub target: [f32; 3],
    /// Vertical field of view, degrees, in (0, 179].
    pub fovy_degrees: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self { eye: [2.2, 1.6, 3.2], target: [0.0, 0.75, 0.0], fovy_degrees: 40.0 }
    }
}

impl Camera {
    /// A camera looking at the middle of a solid of radius `radius` and height range
    /// `[y_min, y_max]` from the front and a little above, framing it whole.
    pub fn framing(radius: f32, y_min: f32, y_max: f32) -> Self {
        let fovy_degrees = 40.0f32;
        let centre = [0.0, 0.5 * (y_min + y_max), 0.0];
        let half_extent = (0.5 * (y_max - y_min)).max(radius).max(1e-3);
        let distance = 1.25 * half_extent / (0.5 * fovy_degrees.to_radians()).tan() + radius;
        let direction = [0.45f32, 0.3, 0.84];
        let length = direction.iter().map(|c| c * c).sum::<f32>().sqrt();
        let eye = [0, 1, 2].map(|i| centre[i] + direction[i] / length * distance);
        Self { eye, target: centre, fovy_degrees }
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), SceneError> {
        for (name, values) in [("camera eye", self.eye), ("camera target", self.target)] {
            for value in values {
                check(name, value, -1e6, 1e6)?;
            }
        }
        check("camera field of view (degrees)", self.fovy_degrees, 1e-3, 179.0)?;
        let gap: f32 = (0..3).map(|i| (self.eye[i] - self.target[i]).powi(2)).sum::<f32>().sqrt();
        let scale = self.eye.iter().chain(&self.target).fold(1.0f32, |m, v| m.max(v.abs()));
        if gap <= 1e-6 * scale {
            return Err(SceneError::DegenerateCamera);
        }
        Ok(())
    }
}

/// A directional light plus ambient (the studio environment, [`crate::environment`]), for the
/// metallic-roughness shading of [`Material`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Direction towards the light, object space (need not be unit length, must not be zero).
    pub direction: [f32; 3],
    /// Ambient intensity in [0, 1].
    pub ambient: f32,
    /// Whether surfaces cast soft self-shadows.
    pub shadows: bool,
    /// Whether the solid stands on the studio ground, in the plane of its lowest point, which
    /// takes its soft shadow (`vs_ground` / `fs_ground` of the shader).
    #[serde(default)]
    pub ground: bool,
}

impl Default for Light {
    fn default() -> Self {
        Self { direction: [0.5, 0.8, 0.6], ambient: 0.15, shadows: false, ground: false }
    }
}

impl Light {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SceneError> {
        for value in self.direction {
            check("light direction", value, -1e6, 1e6)?;
        }
        let largest = self.direction.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        if largest < 1e-12 {
            return Err(SceneError::DegenerateLight);
        }
        check("ambient light", self.ambient, 0.0, 1.0)
    }
}

/// The surface's look, metallic-roughness as glTF's `pbrMetallicRoughness` and three.js's
/// `MeshStandardMaterial`: GGX specular and Lambert diffuse under the light, and the studio
/// environment ([`crate::environment`]) as ambient light.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Base colour, sRGB-encoded components in [0, 1] (what a colour picker shows).
    pub base_colour: [f32; 3],
    /// Perceptual roughness in [0, 1]: 0 mirror-like, 1 matte.
    pub roughness: f32,
    /// Metalness in [0, 1]: 0 dielectric, 1 metal (the base colour tints the reflection).
    pub metalness: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self { base_colour: [0.9, 0.875, 0.85], roughness: 0.45, metalness: 0.0 }
    }
}

/// sRGB decoding of one component in [0, 1].
pub fn srgb_to_linear(encoded: f32) -> f32 {
    if encoded <= 0.04045 { encoded / 12.92 } else { ((encoded + 0.055) / 1.055).powf(2.4) }
}

impl Material {
    /// The base colour as linear components.
    pub fn linear_base_colour(&self) -> [f32; 3] {
        self.base_colour.map(srgb_to_linear)
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), SceneError> {
        for value in self.base_colour {
            check("base colour", value, 0.0, 1.0)?;
        }
        check("roughness", self.roughness, 0.0, 1.0)?;
        check("metalness", self.metalness, 0.0, 1.0)
    }
}

/// How the ray march steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stepping {
    /// Steps bounded by the implicit function's Lipschitz constant: never tunnels. For
    /// f = d − e − b·clamp(depth, 0, c), ∇f = ∇d + b·ŷ inside the bevel band, so |∇f| ≤ 1 + b
    /// (the √(1 + b²) of the issue holds only where ∇d ⊥ ŷ; above a flat top it is 1 + b).
    #[default]
    Safe,
    /// The paper's stepping: max(0, d − e), bisection once inside.
    Paper,
}

/// Texel layout of the baked maps the renderer samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapPrecision {
    /// The paper's RGBA8 layout.
    Rgba8,
    /// 16-bit (IEEE half) floats, uploaded as `Rgba16Float` / `Rg16Float`.
    Half,
    /// 32-bit floats.
    #[default]
    Float,
}

/// Speed/accuracy settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quality {
    /// Ray-march iterations per pixel, at most.
    pub iterations: u32,
    /// Refinement steps after a march that ended inside the solid: bisection while the bracket
    /// is wider than four minimum steps, regula falsi once narrow; the result is the secant root
    /// of the last bracket.
    pub refinement: u32,
    /// Stepping rule.
    pub stepping: Stepping,
    /// Map texel layout.
    pub precision: MapPrecision,
}

impl Default for Quality {
    fn default() -> Self {
        Self { iterations: 128, refinement: 8, stepping: Stepping::Safe, precision: MapPrecision::Float }
    }
}

impl Quality {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), SceneError> {
        check_count("iterations", self.iterations, 1, MAX_ITERATIONS)?;
        check_count("refinement steps", self.refinement, 0, MAX_REFINEMENT)
    }
}
