//! Relief generators: flutes, rings, knurling and noise, combinable, evaluated into the height
//! map H(u, v) (CONTRACT §1: u around the axis, wrapping; v down the profile; 1 = high).
//!
//! Each layer gives a pattern g(u, v) ∈ [0, 1] scaled by its signed `depth`; the height map is
//! the painted or imported base (0 without one) plus every layer, clamped to [0, 1]. Patterns
//! repeat a whole number of times around u, so the seam at u = 0 is invisible. The depth-map
//! bake differentiates the combined map like any other, so it stays exact.
//!
//! Glossary: **count** — repeats around (flutes, knurling) or down (rings) the object;
//! **sharpness** — 0 gives a smooth cosine wave, 1 a sharp V.

use crate::height_map::HeightMap;
use crate::profile::ProfileError;

/// Most repeats a generator may have.
pub const MAX_COUNT: u32 = 4096;

/// Size of the relief map when there is no base height map to take it from, texels (u × v).
pub const DEFAULT_RELIEF_SIZE: [u32; 2] = [1024, 512];

/// A relief pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReliefKind {
    /// Vertical grooves around the object (`count` around u).
    Flutes {
        /// Grooves around.
        count: u32,
        /// 0 smooth … 1 V-shaped.
        sharpness: f32,
    },
    /// Horizontal bands down the object (`count` down v).
    Rings {
        /// Bands down the profile.
        count: u32,
        /// 0 smooth … 1 V-shaped.
        sharpness: f32,
    },
    /// Crossed diagonal grooves leaving diamond-shaped pyramids (`count` around u and down v).
    Knurl {
        /// Diamonds around (and down).
        count: u32,
        /// 0 rounded … 1 sharp pyramids.
        sharpness: f32,
    },
    /// Smooth value noise, tileable around u, four octaves.
    Noise {
        /// Cells of the coarsest octave around u (and down v).
        scale: u32,
        /// Which noise.
        seed: u32,
    },
}

/// One generator with its signed depth (a fraction of the height map's range; negative cuts in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReliefLayer {
    /// The pattern.
    pub kind: ReliefKind,
    /// Height added at the pattern's peaks, in [−1, 1].
    pub depth: f32,
}

/// Why a relief layer cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReliefError {
    /// A count or scale is 0 or over [`MAX_COUNT`].
    #[error("relief layer {layer}: the count must be 1 to {MAX_COUNT}, not {count}")]
    BadCount {
        /// Layer index.
        layer: usize,
        /// The count given.
        count: u32,
    },
    /// Depth outside [−1, 1] or sharpness outside [0, 1].
    #[error("relief layer {layer}: {what} {value} is outside {range}")]
    OutOfRange {
        /// Layer index.
        layer: usize,
        /// "depth" or "sharpness".
        what: &'static str,
        /// The value.
        value: f32,
        /// The allowed range.
        range: &'static str,
    },
}

/// A periodic wave of phase `t` (period 1) in [0, 1]: 1 at t = ½, 0 at whole t.
fn wave(t: f32, sharpness: f32) -> f32 {
    let phase = t - t.floor();
    let smooth = 0.5 - 0.5 * (std::f32::consts::TAU * phase).cos();
    let sharp = 1.0 - (2.0 * phase - 1.0).abs();
    smooth + sharpness.clamp(0.0, 1.0) * (sharp - smooth)
}

fn hash(x: u32, y: u32, seed: u32) -> f32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0x00ff_ffff) as f32 / 16_777_215.0
}

/// Value noise with `cells` lattice cells around u (wrapping) and down v.
fn value_noise(u: f32, v: f32, cells: u32, seed: u32) -> f32 {
    let (x, y) = (u * cells as f32, v * cells as f32);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let smooth = |t: f32| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (smooth(fx), smooth(fy));
    let column = |k: f32| (k as i64).rem_euclid(cells as i64) as u32;
    let (c0, c1) = (column(x0), column(x0 + 1.0));
    let (r0, r1) = (y0.max(0.0) as u32, (y0 + 1.0).max(0.0) as u32);
    let top = hash(c0, r0, seed) + sx * (hash(c1, r0, seed) - hash(c0, r0, seed));
    let bottom = hash(c0, r1, seed) + sx * (hash(c1, r1, seed) - hash(c0, r1, seed));
    top + sy * (bottom - top)
}

impl ReliefKind {
    /// The pattern at (u, v), in [0, 1].
    pub fn pattern(&self, u: f32, v: f32) -> f32 {
        match *self {
            ReliefKind::Flutes { count, sharpness } => wave(u * count as f32, sharpness),
            ReliefKind::Rings { count, sharpness } => wave(v * count as f32, sharpness),
            ReliefKind::Knurl { count, sharpness } => {
                let n = count as f32;
                wave(n * (u + v), sharpness).min(wave(n * (u - v), sharpness))
            }
            ReliefKind::Noise { scale, seed } => {
                let mut sum = 0.0;
                let mut weight = 0.5;
                for octave in 0..4 {
                    sum += weight * value_noise(u, v, scale << octave, seed.wrapping_add(octave));
                    weight *= 0.5;
                }
                sum / 0.9375
            }
        }
    }

    fn count(&self) -> u32 {
        match *self {
            ReliefKind::Flutes { count, .. }
            | ReliefKind::Rings { count, .. }
            | ReliefKind::Knurl { count, .. } => count,
            ReliefKind::Noise { scale, .. } => scale,
        }
    }

    fn sharpness(&self) -> Option<f32> {
        match *self {
            ReliefKind::Flutes { sharpness, .. }
            | ReliefKind::Rings { sharpness, .. }
            | ReliefKind::Knurl { sharpness, .. } => Some(sharpness),
            ReliefKind::Noise { .. } => None,
        }
    }
}

/// Checks every layer's counts and ranges.
pub fn validate_relief(layers: &[ReliefLayer]) -> Result<(), ReliefError> {
    for (layer, l) in layers.iter().enumerate() {
        let count = l.kind.count();
        if count == 0 || count > MAX_COUNT {
            return Err(ReliefError::BadCount { layer, count });
        }
        if !(l.depth.is_finite() && (-1.0..=1.0).contains(&l.depth)) {
            return Err(ReliefError::OutOfRange { layer, what: "depth", value: l.depth, range: "[-1, 1]" });
        }
        if let Some(s) = l.kind.sharpness()
            && !(0.0..=1.0).contains(&s)
        {
            return Err(ReliefError::OutOfRange { layer, what: "sharpness", value: s, range: "[0, 1]" });
        }
    }
    Ok(())
}

/// The height map of `base` (or of zero height at [`DEFAULT_RELIEF_SIZE`] without one) plus
/// every layer, clamped to [0, 1]; `None` when there is neither a base nor a layer.
pub fn relief_height_map(
    base: Option<&HeightMap>,
    layers: &[ReliefLayer],
) -> Result<Option<HeightMap>, ProfileError> {
    if layers.is_empty() {
        return Ok(base.cloned());
    }
    let [width, height] = base.map_or(DEFAULT_RELIEF_SIZE, |b| [b.width(), b.height()]);
    HeightMap::from_fn(width, height, |i, j| {
        // Texel centres: u = (i + ½)/W, v = (j + ½)/H.
        let (u, v) = ((i as f32 + 0.5) / width as f32, (j as f32 + 0.5) / height as f32);
        let start = base.map_or(0.0, |b| b.value_at(i, j));
        let total = layers.iter().fold(start, |h, layer| h + layer.depth * layer.kind.pattern(u, v));
        total.clamp(0.0, 1.0)
    })
    .map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_stay_in_range_and_wrap_around_u() {
        let kinds = [
            ReliefKind::Flutes { count: 24, sharpness: 0.3 },
            ReliefKind::Rings { count: 7, sharpness: 1.0 },
            ReliefKind::Knurl { count: 40, sharpness: 0.6 },
            ReliefKind::Noise { scale: 6, seed: 9 },
        ];
        for kind in kinds {
            for k in 0..200 {
                let (u, v) = (k as f32 / 200.0, (k * 7 % 200) as f32 / 200.0);
                let g = kind.pattern(u, v);
                assert!((0.0..=1.0).contains(&g), "{kind:?} at {u}, {v}: {g}");
                // Around the seam: u and u + 1 are the same place.
                assert!((kind.pattern(u + 1.0, v) - g).abs() < 1e-3, "{kind:?} seam");
            }
        }
    }

    #[test]
    fn flutes_have_count_grooves_and_sharpness_shapes_them() {
        let flutes = ReliefKind::Flutes { count: 8, sharpness: 0.0 };
        let zeros = (0..800).filter(|k| flutes.pattern(*k as f32 / 800.0, 0.5) < 1e-6).count();
        assert_eq!(zeros, 8);
        let sharp = ReliefKind::Flutes { count: 8, sharpness: 1.0 };
        // A V is linear: a quarter period is halfway up.
        assert!((sharp.pattern(1.0 / 32.0, 0.0) - 0.5).abs() < 1e-5);
    }

    #[test]
    fn layers_add_to_the_base_and_clamp() {
        let base = HeightMap::from_fn(16, 8, |_, _| 0.5).unwrap();
        let layers = [ReliefLayer { kind: ReliefKind::Rings { count: 2, sharpness: 0.0 }, depth: 0.8 }];
        let map = relief_height_map(Some(&base), &layers).unwrap().unwrap();
        assert_eq!((map.width(), map.height()), (16, 8));
        assert!(map.values().contains(&u16::MAX), "clamped at 1");
        assert!(relief_height_map(None, &[]).unwrap().is_none());
        assert_eq!(
            validate_relief(&[ReliefLayer { depth: 2.0, ..layers[0] }]).unwrap_err().to_string(),
            "relief layer 0: depth 2 is outside [-1, 1]"
        );
    }
}
