//! The whole-bake reference: every texel's distance by brute force, from the same edge sites —
//! the nearest of all edge segments where one lies within the band, else the nearest of all
//! feet — against the fast bake (the stamps, the far-field filter and the Voronoi walk), on
//! random small profiles with the filter forced on and off.

use proptest::prelude::*;

use super::near_field::{BAND, NearField};
use super::shape::{ShapeBakeOptions, ShapeBaker, ShapeMap};
use crate::profile::Profile;

/// The first texel whose fast distance is off the brute-force one, described; `None` when all
/// agree to 2·10⁻⁴ texel (+ 10⁻⁶ of the distance: both are single precision).
fn first_disagreement(profile: &Profile, options: ShapeBakeOptions, filter: bool) -> Option<String> {
    let mut baker = ShapeBaker::default();
    baker.filter_override = Some(filter);
    let mut map = ShapeMap { domain: Default::default(), texels: Vec::new() };
    baker.bake_into(profile, options, &mut map);
    let mut lap = || 0.0;
    let (domain, sites, ()) = baker.prepare(profile, options, &mut lap, |_, _| ());
    if sites.list.is_empty() {
        return None;
    }
    let texels_per_unit = domain.texels_per_unit;
    for y in 0..domain.height {
        for x in 0..domain.width {
            let p = [x as f32 + 0.5, y as f32 + 0.5];
            let segment = NearField::brute_force_distance(&sites, p);
            let foot = || {
                let distance = |f: [f32; 2]| ((p[0] - f[0]).powi(2) + (p[1] - f[1]).powi(2)).sqrt();
                sites.list.iter().map(|site| distance(site.foot)).fold(f32::INFINITY, f32::min)
            };
            let expected = if segment <= BAND { segment } else { foot() };
            let texel = map.texel(x, y);
            let found = texel[2].abs() * texels_per_unit;
            let solid = texel[3] == 1.0;
            let sign_ok = if solid { texel[2] <= 0.0 } else { texel[2] >= 0.0 };
            if (found - expected).abs() > 2e-4 + 1e-6 * expected || !sign_ok {
                return Some(format!(
                    "texel ({x}, {y}) of {}×{} (filter {filter}, {} sites): {} against {expected}",
                    domain.width,
                    domain.height,
                    sites.list.len(),
                    texel[2] * texels_per_unit
                ));
            }
        }
    }
    None
}

/// A profile of anti-aliased discs (kind 0), hard rectangles (1), thin lines (2) and patches
/// of binary noise (3), each `(centre x, centre y, size, kind)` in pixels.
pub(super) fn profile_of_shapes(
    width: u32,
    height: u32,
    shapes: &[(f32, f32, f32, u8)],
    seed: u32,
) -> Profile {
    Profile::from_fn(width, height, |i, j| {
        let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
        let mut coverage: f32 = 0.0;
        for &(cx, cy, r, kind) in shapes {
            let inside_box = (x - cx).abs() < r && (y - cy).abs() < r * 0.5;
            coverage = coverage.max(match kind {
                0 => (r - ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() + 0.5).clamp(0.0, 1.0),
                1 => f32::from(u8::from(inside_box)),
                2 => f32::from(u8::from((x - cx).abs() < 0.6)),
                _ => {
                    let hash = (i.wrapping_mul(0x9E37_79B9) ^ j.wrapping_mul(0x85EB_CA6B) ^ seed)
                        .wrapping_mul(0x7FEB_352D);
                    f32::from(u8::from(inside_box && hash >> 31 == 1))
                }
            });
        }
        coverage
    })
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Whatever the profile, with the far-field filter on or off: the fast bake's distance of
    /// every texel is the brute-force one.
    #[test]
    fn the_bake_matches_brute_force_over_all_segments_and_feet(
        width in 1u32..48,
        height in 1u32..48,
        pad in 0u32..4,
        shapes in prop::collection::vec((0.0f32..48.0, 0.0f32..48.0, 0.5f32..14.0, 0u8..4), 0..5),
        seed in any::<u32>(),
        filter in any::<bool>(),
    ) {
        let profile = profile_of_shapes(width, height, &shapes, seed);
        let wrong = first_disagreement(&profile, ShapeBakeOptions { pad_texels: pad }, filter);
        prop_assert!(wrong.is_none(), "{}", wrong.unwrap_or_default());
    }
}

/// The stress profiles at a size where the reference still runs in seconds: noise (every texel
/// near an edge), blocks and text (open space between dense edges).
#[test]
fn stress_profiles_match_brute_force() {
    for kind in crate::stress::StressProfile::ALL {
        let profile = kind.profile(72).unwrap();
        for filter in [false, true] {
            let wrong = first_disagreement(&profile, ShapeBakeOptions { pad_texels: 2 }, filter);
            assert!(wrong.is_none(), "{kind:?}: {}", wrong.unwrap_or_default());
        }
    }
}
