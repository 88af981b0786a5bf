//! Which run-time choices of `revolution.wgsl` a pipeline fixes when it is made: its
//! pipeline-overridable constants `SHAPE_RGBA8`, `LIVE_CLAMP`, `REPEATED`, `SELF_SHADOW`,
//! `BUMPED` and `REFINED`.
//!
//! Why: lavapipe (llvmpipe) runs both sides of every branch under a lane mask, so each path of
//! the march's inner loop costs on every step whether a frame takes it or not — the RGBA8
//! decode and the painting clamp of each of the four texels a sample reads, the clamp's
//! distance to the changed rectangle, the repetition cell and its walls; and once a pixel, a
//! step of the shadow march, the relief's four reads and a refinement step where there are
//! none. Fixed at pipeline creation, the compiler drops them; on the example's hull the march
//! runs about a quarter faster (`bench render`, `docs/performance.md`). A hardware GPU skips an
//! untaken uniform branch anyway, and there the pipelines only hold fewer instructions.
//!
//! The values come from the frame's own uniforms ([`Specialization::of`]), picked at each draw
//! ([`super::FrameResources::draw`]), so a pipeline never disagrees with the `solid` block it
//! reads; engines get the shader's defaults, which read every choice from `solid`
//! ([`Specialization::GENERIC`]).

use crate::frame::SolidUniforms;

/// One pipeline-overridable constant: `None` reads the choice at run time (the shader's
/// default, −1), `Some(b)` fixes it.
type Choice = Option<bool>;

/// The values of the shader's pipeline-overridable constants for one pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Specialization {
    /// `SHAPE_RGBA8`: the shape map is RGBA8 (`solid.flags.z` bit 0).
    pub shape_rgba8: Choice,
    /// `LIVE_CLAMP`: the distance is read clamped while painting (`solid.steps.z` < 10³⁰).
    pub live_clamp: Choice,
    /// `REPEATED`: more than one repetition cell (`solid.counts.xy`).
    pub repeated: Choice,
    /// `SELF_SHADOW`: soft self-shadows (`solid.flags.y`).
    pub self_shadow: Choice,
    /// `BUMPED`: the micro-relief tilts the normal (`solid.variant.w` ≠ 0).
    pub bumped: Choice,
    /// `REFINED`: a hit is refined by at least one evaluation (`solid.counts.w` ≥ 1).
    pub refined: Choice,
}

impl Specialization {
    /// Every choice read at run time: the shader as engines get it.
    pub const GENERIC: Self = Self {
        shape_rgba8: None,
        live_clamp: None,
        repeated: None,
        self_shadow: None,
        bumped: None,
        refined: None,
    };

    /// Every choice fixed to what `solid` says, as the renderer draws it.
    pub fn of(solid: &SolidUniforms) -> Self {
        Self {
            shape_rgba8: Some(solid.flags[2] as u32 & 1 != 0),
            live_clamp: Some(solid.steps[2] < 1.0e30),
            repeated: Some(solid.counts[0] > 1.0 || solid.counts[1] > 1.0),
            self_shadow: Some(solid.flags[1] != 0.0),
            bumped: Some(solid.variant[3] != 0.0),
            refined: Some(solid.counts[3] as u32 > 0),
        }
    }

    /// The pipeline constants, for `wgpu::PipelineCompilationOptions::constants`.
    pub fn constants(&self) -> [(&'static str, f64); 6] {
        let value = |choice: Choice| match choice {
            None => -1.0,
            Some(fixed) => f64::from(u8::from(fixed)),
        };
        [
            ("SHAPE_RGBA8", value(self.shape_rgba8)),
            ("LIVE_CLAMP", value(self.live_clamp)),
            ("REPEATED", value(self.repeated)),
            ("SELF_SHADOW", value(self.self_shadow)),
            ("BUMPED", value(self.bumped)),
            ("REFINED", value(self.refined)),
        ]
    }

    /// A compact code of the specialization (two bits a choice), for an atomic.
    pub(super) fn code(&self) -> u16 {
        let bits = |choice: Choice| match choice {
            None => 0,
            Some(false) => 1,
            Some(true) => 2,
        };
        bits(self.shape_rgba8)
            | bits(self.live_clamp) << 2
            | bits(self.repeated) << 4
            | bits(self.self_shadow) << 6
            | bits(self.bumped) << 8
            | bits(self.refined) << 10
    }

    /// The specialization of [`Self::code`].
    pub(super) fn from_code(code: u16) -> Self {
        let choice = |bits: u16| match bits & 3 {
            1 => Some(false),
            2 => Some(true),
            _ => None,
        };
        Self {
            shape_rgba8: choice(code),
            live_clamp: choice(code >> 2),
            repeated: choice(code >> 4),
            self_shadow: choice(code >> 6),
            bumped: choice(code >> 8),
            refined: choice(code >> 10),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        let choices = [None, Some(false), Some(true)];
        for code in 0..3u16.pow(6) {
            let digit = |k: u32| choices[usize::from(code / 3u16.pow(k) % 3)];
            let s = Specialization {
                shape_rgba8: digit(0),
                live_clamp: digit(1),
                repeated: digit(2),
                self_shadow: digit(3),
                bumped: digit(4),
                refined: digit(5),
            };
            assert_eq!(Specialization::from_code(s.code()), s);
        }
    }

    #[test]
    fn every_constant_is_declared_by_the_shader() {
        for (name, _) in Specialization::GENERIC.constants() {
            let declaration = format!("override {name}: i32 = -1;");
            assert!(
                crate::shader::REVOLUTION_WGSL.contains(&declaration),
                "revolution.wgsl lacks `{declaration}`"
            );
        }
    }
}
