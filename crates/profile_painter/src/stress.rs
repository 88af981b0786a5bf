//! Profiles that stress the bake: the inputs a user can bring whose edges are long, dense or
//! many (a thresholded scan, stippling, text), beside the example vase. The benchmarks, the
//! memory test and `benches/compare_opencv.sh` time the same images.
//!
//! Every profile is binary (coverage 0 or 1, as thresholding an image gives) except the vase,
//! and deterministic: the same size gives the same pixels on every machine.

use crate::demo;
use crate::profile::{COVERAGE_ONE, Profile, ProfileError};

/// One kind of stress profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StressProfile {
    /// The example vase (anti-aliased, one long smooth edge).
    Vase,
    /// Every pixel solid or empty at random, p = ½: about one edge site per texel.
    Noise,
    /// Blocks of 16 × 16 texels solid or empty at random: long straight edges and many corners.
    Blocks,
    /// Lines of text in a 5 × 7 pixel font, each glyph pixel 3 × 3 texels: many short edges.
    Text,
    /// A smooth random field (four octaves of value noise) thresholded at ½, like a thresholded
    /// photograph: long curved edges everywhere.
    Photo,
}

impl StressProfile {
    /// Every kind, in the benchmarks' order.
    pub const ALL: [StressProfile; 5] = [Self::Vase, Self::Noise, Self::Blocks, Self::Text, Self::Photo];

    /// The kind's name in benchmark ids and file names.
    pub fn name(self) -> &'static str {
        match self {
            Self::Vase => "vase",
            Self::Noise => "noise",
            Self::Blocks => "blocks",
            Self::Text => "text",
            Self::Photo => "photo",
        }
    }

    /// The kind named `name` (see [`StressProfile::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|kind| kind.name() == name)
    }

    /// The profile at `size × size` texels.
    pub fn profile(self, size: u32) -> Result<Profile, ProfileError> {
        match self {
            Self::Vase => demo::vase(size, size),
            Self::Noise => binary(size, |x, y| hash(x, y, 1) & 1 == 1),
            Self::Blocks => binary(size, |x, y| hash(x / 16, y / 16, 2) & 1 == 1),
            Self::Text => binary(size, text_pixel),
            Self::Photo => binary(size, |x, y| value_noise(x as f32, y as f32) > 0.5),
        }
    }
}

/// Marsaglia's xorshift64 (shifts 13, 7, 17): the deterministic random numbers of the tests and
/// benchmarks' inputs. Not for anything that needs statistical quality.
#[derive(Clone, Debug)]
pub struct Xorshift(u64);

impl Xorshift {
    /// A generator from a non-zero seed (zero stays zero forever, so it is replaced).
    pub fn new(seed: u64) -> Self {
        Self(if seed == 0 { 0x9E37_79B9_7F4A_7C15 } else { seed })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

fn binary(size: u32, solid: impl Fn(u32, u32) -> bool) -> Result<Profile, ProfileError> {
    let mut coverage = Vec::with_capacity(size as usize * size as usize);
    for y in 0..size {
        coverage.extend((0..size).map(|x| if solid(x, y) { COVERAGE_ONE } else { 0 }));
    }
    Profile::from_coverage(size, size, coverage)
}

/// A well-mixed 32-bit hash of a lattice point and a seed.
fn hash(x: u32, y: u32, seed: u32) -> u32 {
    let mut h = x.wrapping_mul(0x9E37_79B9) ^ y.wrapping_mul(0x85EB_CA6B) ^ seed.wrapping_mul(0xC2B2_AE35);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^ (h >> 16)
}

/// Four octaves of smoothly interpolated lattice noise in [0, 1], the coarsest with a period
/// of 64 texels.
fn value_noise(x: f32, y: f32) -> f32 {
    let mut sum = 0.0;
    let mut weight = 0.5;
    let mut cell = 64.0;
    for octave in 0..4 {
        let (u, v) = (x / cell, y / cell);
        let (i, j) = (u.floor(), v.floor());
        let (fu, fv) = (u - i, v - j);
        let (su, sv) = (fu * fu * (3.0 - 2.0 * fu), fv * fv * (3.0 - 2.0 * fv));
        let corner = |di: u32, dj: u32| {
            (hash(i as u32 + di, j as u32 + dj, 10 + octave) >> 8) as f32 / (1u32 << 24) as f32
        };
        let top = corner(0, 0) + su * (corner(1, 0) - corner(0, 0));
        let bottom = corner(0, 1) + su * (corner(1, 1) - corner(0, 1));
        sum += weight * (top + sv * (bottom - top));
        weight *= 0.5;
        cell *= 0.5;
    }
    sum / (1.0 - weight * 2.0)
}

/// Texels per glyph pixel, and the glyph cell (5 × 7 pixels, one pixel of spacing around).
const GLYPH_SCALE: u32 = 3;
const CELL_WIDTH: u32 = 6 * GLYPH_SCALE;
const CELL_HEIGHT: u32 = 9 * GLYPH_SCALE;

/// The repeated line of text.
const LINE: &[u8] = b"REVOLUTION BUMP ";

/// The 5 × 7 glyph of a letter of [`LINE`], one row of bits (most significant = left) per line.
fn glyph(letter: u8) -> Option<[u8; 7]> {
    Some(match letter {
        b'B' => [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E],
        b'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        b'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        b'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        b'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        b'N' => [0x11, 0x19, 0x15, 0x13, 0x11, 0x11, 0x11],
        b'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        b'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        b'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        b'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        b'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        b'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04],
        _ => return None,
    })
}

fn text_pixel(x: u32, y: u32) -> bool {
    let (cell_x, cell_y) = (x / CELL_WIDTH, y / CELL_HEIGHT);
    // Each line starts a few glyphs further on, so columns of the page differ.
    let Some(rows) = glyph(LINE[((cell_x + 3 * cell_y) % LINE.len() as u32) as usize]) else { return false };
    let (px, py) = ((x % CELL_WIDTH) / GLYPH_SCALE, (y % CELL_HEIGHT) / GLYPH_SCALE);
    if !(1..=5).contains(&px) || !(1..=7).contains(&py) {
        return false;
    }
    rows[py as usize - 1] >> (5 - px) & 1 == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_edges_and_both_sides() {
        for kind in StressProfile::ALL {
            let profile = kind.profile(256).unwrap();
            let solid = profile.coverage().iter().filter(|&&c| c == COVERAGE_ONE).count();
            let total = profile.coverage().len();
            assert!(solid > total / 20 && solid < total * 19 / 20, "{kind:?}: {solid} of {total} solid");
            assert_eq!(StressProfile::from_name(kind.name()), Some(kind));
        }
    }

    #[test]
    fn noise_is_about_half_solid_and_deterministic() {
        let a = StressProfile::Noise.profile(128).unwrap();
        let b = StressProfile::Noise.profile(128).unwrap();
        assert_eq!(a.coverage(), b.coverage());
        let solid = a.coverage().iter().filter(|&&c| c > 0).count() as f64 / a.coverage().len() as f64;
        assert!((0.45..0.55).contains(&solid), "{solid}");
    }
}
