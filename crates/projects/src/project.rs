//! The project in memory: profile + height map + parameters + camera/light + quality.

use std::borrow::Cow;

use profile_painter::relief::ReliefLayer;
use profile_painter::{HeightMap, Profile, ProfilePath, demo};
use renderer::{Camera, Light, Material, Params, Quality};

use crate::ProjectError;

/// Everything a scene needs, and nothing else.
#[derive(Clone, Debug, PartialEq)]
pub struct Project {
    /// The painted base profile (the pixel layer under [`Self::paths`]).
    pub profile: Profile,
    /// Vector paths composited over the painted profile, in order
    /// ([`profile_painter::coverage`]); see [`Self::solid_profile`].
    pub paths: Vec<ProfilePath>,
    /// The micro-relief height map, if any (painted or imported: the base under
    /// [`Self::relief`]).
    pub height_map: Option<HeightMap>,
    /// Relief generators added to the height map ([`profile_painter::relief`]); see
    /// [`Self::solid_height_map`].
    pub relief: Vec<ReliefLayer>,
    /// Variant parameters (e, b, c, a, repetition, relief tiling).
    pub params: Params,
    /// The camera.
    pub camera: Camera,
    /// The light.
    pub light: Light,
    /// The surface's material (base colour, roughness, metalness).
    pub material: Material,
    /// Speed/accuracy settings.
    pub quality: Quality,
    /// A picture under the profile canvas to trace; not part of the solid.
    pub reference: Option<crate::ReferenceImage>,
    /// The object's real height, metres: the solid's height from its lowest to its highest
    /// point (e and b included). `None` keeps the project unitless. Exports write the scale it
    /// gives; the canvas shows rulers in it.
    pub real_height_m: Option<f32>,
}

/// The largest real height a project may have, metres.
pub const MAX_REAL_HEIGHT_M: f32 = 1000.0;

/// Metres per object unit of `profile`'s solid under `params` when it is `real_height_m` tall
/// (from y_bot − e to y_top + e); `None` for an empty profile.
pub fn metres_per_unit(profile: &Profile, params: &Params, real_height_m: f32) -> Option<f32> {
    let (y_top, y_bot) = profile.y_extent()?;
    let solid_height = y_top - y_bot + 2.0 * params.extension;
    (solid_height > 0.0).then(|| real_height_m / solid_height)
}

impl Project {
    /// A project for `profile` with default parameters and a camera framing the solid.
    pub fn new(profile: Profile, height_map: Option<HeightMap>) -> Self {
        let camera = match (profile.solid_radius(), profile.y_extent()) {
            (Some(radius), Some((y_top, y_bot))) => Camera::framing(radius, y_bot, y_top),
            _ => Camera::framing(1.0, 0.0, profile.height_units()),
        };
        Self {
            profile,
            paths: Vec::new(),
            height_map,
            relief: Vec::new(),
            params: Params::default(),
            camera,
            light: Light::default(),
            material: Material::default(),
            quality: Quality::default(),
            real_height_m: None,
            reference: None,
        }
    }

    /// The built-in example: a 512 × 768 vase with fluted micro-relief.
    pub fn example() -> Self {
        let profile = demo::vase(512, 768).expect("the example's size is valid");
        let height_map = demo::fluted_height_map(512, 256).expect("the example's size is valid");
        let mut project = Self::new(profile, Some(height_map));
        project.params.bump = 0.01;
        project
    }

    /// Metres per object unit where the real height is set: the real height over the solid's
    /// height in object units (from y_bot − e to y_top + e).
    pub fn metres_per_unit(&self) -> Option<f32> {
        metres_per_unit(&self.solid_profile(), &self.params, self.real_height_m?)
    }

    /// The height map the relief is made of: the base height map plus the generators
    /// (the base itself when there are none; `None` when there is neither). Bake this, not
    /// [`Self::height_map`].
    pub fn solid_height_map(&self) -> Option<Cow<'_, HeightMap>> {
        if self.relief.is_empty() {
            return self.height_map.as_ref().map(Cow::Borrowed);
        }
        profile_painter::relief::relief_height_map(self.height_map.as_ref(), &self.relief)
            .expect("the base's size was valid, or the default size is")
            .map(Cow::Owned)
    }

    /// The profile the solid is made of: the painted profile with the paths composited exactly
    /// (the painted profile itself when there are none). Bake this, not [`Self::profile`].
    pub fn solid_profile(&self) -> Cow<'_, Profile> {
        if self.paths.is_empty() {
            Cow::Borrowed(&self.profile)
        } else {
            Cow::Owned(profile_painter::coverage::composed_profile(&self.profile, &self.paths))
        }
    }

    /// Checks every setting against what the renderer handles.
    pub fn validate(&self) -> Result<(), ProjectError> {
        self.params.validate()?;
        self.camera.validate()?;
        self.light.validate()?;
        self.material.validate()?;
        self.quality.validate()?;
        profile_painter::relief::validate_relief(&self.relief)
            .map_err(|e| ProjectError::BadRelief(e.to_string()))?;
        profile_painter::path::validate_paths(&self.paths)
            .map_err(|e| ProjectError::BadPaths(e.to_string()))?;
        if let Some(reference) = &self.reference {
            reference.validate()?;
        }
        if let Some(height) = self.real_height_m {
            renderer::scene::check("real height (metres)", height, 1e-6, MAX_REAL_HEIGHT_M)?;
        }
        Ok(())
    }
}
