//! The project in memory: profile + height map + parameters + camera/light + quality.

use profile_painter::{HeightMap, Profile, demo};
use renderer::{Camera, Light, Params, Quality};

use crate::ProjectError;

/// Everything a scene needs, and nothing else.
#[derive(Clone, Debug, PartialEq)]
pub struct Project {
    /// The painted base profile.
    pub profile: Profile,
    /// The micro-relief height map, if any.
    pub height_map: Option<HeightMap>,
    /// Variant parameters (e, b, c, a, repetition, relief tiling).
    pub params: Params,
    /// The camera.
    pub camera: Camera,
    /// The light.
    pub light: Light,
    /// Speed/accuracy settings.
    pub quality: Quality,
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
            height_map,
            params: Params::default(),
            camera,
            light: Light::default(),
            quality: Quality::default(),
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

    /// Checks every setting against what the renderer handles.
    pub fn validate(&self) -> Result<(), ProjectError> {
        self.params.validate()?;
        self.camera.validate()?;
        self.light.validate()?;
        self.quality.validate()?;
        Ok(())
    }
}
