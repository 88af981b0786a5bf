//! The exact EDT against a brute-force EDT on random masks (empty, full, 1×1, 1×N included),
//! and the signed distance likewise.

use profile_painter::bake::edt::{INFINITE_DISTANCE_SQ, distance_sq_to_mask, signed_distance};
use proptest::prelude::*;

fn brute_force_distance_sq(mask: &[bool], width: usize, height: usize) -> Vec<u32> {
    let sites: Vec<(i64, i64)> =
        (0..width * height).filter(|&i| mask[i]).map(|i| ((i % width) as i64, (i / width) as i64)).collect();
    (0..width * height)
        .map(|i| {
            let (x, y) = ((i % width) as i64, (i / width) as i64);
            sites
                .iter()
                .map(|&(sx, sy)| ((x - sx).pow(2) + (y - sy).pow(2)) as u32)
                .min()
                .unwrap_or(INFINITE_DISTANCE_SQ)
        })
        .collect()
}

fn brute_force_signed(mask: &[bool], width: usize, height: usize) -> Vec<f32> {
    let inverse: Vec<bool> = mask.iter().map(|&m| !m).collect();
    let to_solid = brute_force_distance_sq(mask, width, height);
    let to_empty = brute_force_distance_sq(&inverse, width, height);
    let magnitude =
        |d2: u32| if d2 == INFINITE_DISTANCE_SQ { f32::INFINITY } else { (d2 as f64).sqrt() as f32 - 0.5 };
    (0..mask.len()).map(|i| if mask[i] { -magnitude(to_empty[i]) } else { magnitude(to_solid[i]) }).collect()
}

/// Random masks: size 1…48 per side (1×1 and 1×N included), density from empty to full.
fn masks() -> impl Strategy<Value = (usize, usize, Vec<bool>)> {
    (1usize..48, 1usize..48, 0.0f64..=1.0).prop_flat_map(|(width, height, density)| {
        let cells =
            proptest::collection::vec(proptest::bool::weighted(density.clamp(0.0, 1.0)), width * height);
        (Just(width), Just(height), cells)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn exact_edt_equals_brute_force((width, height, mask) in masks()) {
        prop_assert_eq!(distance_sq_to_mask(&mask, width, height), brute_force_distance_sq(&mask, width, height));
    }

    #[test]
    fn signed_distance_equals_brute_force((width, height, mask) in masks()) {
        prop_assert_eq!(signed_distance(&mask, width, height), brute_force_signed(&mask, width, height));
    }
}

#[test]
fn edge_cases_empty_full_single_and_lines() {
    // Empty: no site anywhere.
    assert!(distance_sq_to_mask(&[false; 12], 4, 3).iter().all(|&d| d == INFINITE_DISTANCE_SQ));
    assert!(signed_distance(&[false; 12], 4, 3).iter().all(|&d| d == f32::INFINITY));
    // Full: every pixel is a site; inside distances are infinite (no empty pixel).
    assert!(distance_sq_to_mask(&[true; 12], 4, 3).iter().all(|&d| d == 0));
    assert!(signed_distance(&[true; 12], 4, 3).iter().all(|&d| d == f32::NEG_INFINITY));
    // 1×1.
    assert_eq!(distance_sq_to_mask(&[true], 1, 1), vec![0]);
    assert_eq!(distance_sq_to_mask(&[false], 1, 1), vec![INFINITE_DISTANCE_SQ]);
    // 1×N and N×1 with one site at the end.
    let mut line = vec![false; 9];
    line[8] = true;
    let expected: Vec<u32> = (0..9).map(|i: u32| (8 - i) * (8 - i)).collect();
    assert_eq!(distance_sq_to_mask(&line, 9, 1), expected);
    assert_eq!(distance_sq_to_mask(&line, 1, 9), expected);
}
