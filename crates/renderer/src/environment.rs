//! The studio environment: the ambient light the shader's metallic-roughness shading reflects
//! and diffuses (`shade` in `shader/revolution.wgsl` and its CPU twin). A sky brightening from
//! the horizon to the zenith over a dark floor, evaluated analytically per direction, so it
//! needs no texture and exports as three constants.
//!
//! Its radiance along a unit direction `d` with the horizon blurred over `blur`
//! (0.02: a sharp reflection, 1: the cosine-weighted irradiance of a surface facing `d`):
//! `mix(FLOOR, mix(SKY_HORIZON, SKY_ZENITH, clamp(d.y, 0, 1)), smoothstep(−blur, blur, d.y))`.
//! Rough surfaces reflect it blurred by `0.02 + roughness²`.

use glam::Vec3;

/// A linear RGB radiance.
pub type Linear = Vec3;

/// Linear radiance straight up.
pub const SKY_ZENITH: Vec3 = Vec3::new(1.0, 1.0, 1.0);
/// Linear radiance at the horizon, from above.
pub const SKY_HORIZON: Vec3 = Vec3::new(0.72, 0.76, 0.82);
/// Linear radiance below the horizon.
pub const FLOOR: Vec3 = Vec3::new(0.2, 0.19, 0.18);

/// GLSL's smoothstep.
pub(crate) fn smoothstep(low: f32, high: f32, x: f32) -> f32 {
    let t = ((x - low) / (high - low)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The environment's radiance along unit direction `d`, the horizon blurred over `blur`.
pub fn radiance(d: Vec3, blur: f32) -> Vec3 {
    let sky = SKY_HORIZON.lerp(SKY_ZENITH, d.y.clamp(0.0, 1.0));
    FLOOR.lerp(sky, smoothstep(-blur, blur, d.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shader_uses_the_same_constants() {
        let wgsl = crate::shader::REVOLUTION_WGSL;
        for (name, value) in [("SKY_ZENITH", SKY_ZENITH), ("SKY_HORIZON", SKY_HORIZON), ("FLOOR", FLOOR)] {
            let line =
                format!("const {name}: vec3<f32> = vec3<f32>({:?}, {:?}, {:?});", value.x, value.y, value.z);
            assert!(wgsl.contains(&line), "revolution.wgsl lacks `{line}`");
        }
        assert_eq!(radiance(Vec3::Y, 0.02), SKY_ZENITH);
        assert_eq!(radiance(-Vec3::Y, 1.0), FLOOR);
    }
}
