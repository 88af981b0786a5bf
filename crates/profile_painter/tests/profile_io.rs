//! The profile and height map: the contract's import rule, PNG round trips, typed errors, and
//! the depth map's derivatives.

use image::{ImageBuffer, ImageFormat, Luma, LumaA, Rgba};
use profile_painter::bake::bake_depth_map;
use profile_painter::image_io::ImageError;
use profile_painter::{HeightMap, MAX_SIDE, Profile, ProfileError};

fn png<P: image::PixelWithColorType>(image: ImageBuffer<P, Vec<P::Subpixel>>) -> Vec<u8>
where
    [P::Subpixel]: image::EncodableLayout,
{
    let mut bytes = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut bytes), ImageFormat::Png).unwrap();
    bytes
}

#[test]
fn black_ink_on_white_or_transparent_is_solid() {
    let white_with_ink = ImageBuffer::from_fn(4, 2, |x, _| Luma([if x < 2 { 0u8 } else { 255 }]));
    let profile = Profile::from_image_bytes(&png(white_with_ink)).unwrap();
    assert!(profile.is_solid(0, 0) && profile.is_solid(1, 1) && !profile.is_solid(2, 0));
    assert_eq!(profile.coverage_at(0, 0), 1.0);
    assert_eq!(profile.coverage_at(3, 0), 0.0);

    // Transparent black is empty; half-transparent black is half covered.
    let rgba = ImageBuffer::from_fn(3, 1, |x, _| Rgba([0u8, 0, 0, [0, 255, 128][x as usize]]));
    let profile = Profile::from_image_bytes(&png(rgba)).unwrap();
    assert_eq!(profile.coverage_at(0, 0), 0.0);
    assert_eq!(profile.coverage_at(1, 0), 1.0);
    assert!((profile.coverage_at(2, 0) - 128.0 / 255.0).abs() < 1e-4);

    // 16-bit grey with alpha keeps full precision.
    let grey_alpha = ImageBuffer::from_fn(1, 1, |_, _| LumaA([16_384u16, 65_535]));
    let profile = Profile::from_image_bytes(&png(grey_alpha)).unwrap();
    assert!((profile.coverage_at(0, 0) - (1.0 - 16_384.0 / 65_535.0)).abs() < 2e-5);
}

#[test]
fn profile_png_round_trip_is_bit_exact() {
    let profile = profile_painter::demo::vase(97, 143).unwrap();
    let again = Profile::from_image_bytes(&profile.to_png_bytes().unwrap()).unwrap();
    assert_eq!(again, profile);
    let height = profile_painter::demo::fluted_height_map(64, 32).unwrap();
    assert_eq!(HeightMap::from_image_bytes(&height.to_png_bytes().unwrap()).unwrap(), height);
}

#[test]
fn bad_images_give_typed_errors() {
    assert!(matches!(
        Profile::from_image_bytes(b"definitely not a png"),
        Err(ProfileError::Image(ImageError::Decode(_)))
    ));
    assert!(matches!(Profile::new(0, 5), Err(ProfileError::ZeroSize { .. })));
    assert!(matches!(Profile::new(MAX_SIDE + 1, 1), Err(ProfileError::TooLarge { .. })));
    let too_wide = ImageBuffer::from_fn(MAX_SIDE + 1, 1, |_, _| Luma([255u8]));
    assert!(matches!(
        Profile::from_image_bytes(&png(too_wide)),
        Err(ProfileError::Image(ImageError::TooLarge { width, .. })) if width == MAX_SIDE + 1
    ));
    // A truncated file.
    let bytes = profile_painter::demo::vase(32, 32).unwrap().to_png_bytes().unwrap();
    assert!(Profile::from_image_bytes(&bytes[..bytes.len() / 2]).is_err());
}

#[test]
fn solid_extent_follows_the_contract() {
    // 4 wide, 6 tall; rows 1..=3 solid up to column 2.
    let profile =
        Profile::from_fn(4, 6, |i, j| if (1..=3).contains(&j) && i <= 2 { 1.0 } else { 0.0 }).unwrap();
    let (y_top, y_bot) = profile.y_extent().unwrap();
    assert_eq!(y_top, (6.0 - 1.0) / 4.0);
    assert_eq!(y_bot, (6.0 - 3.0 - 1.0) / 4.0);
    assert_eq!(profile.solid_radius(), Some(3.0 / 4.0));
    assert_eq!(Profile::new(3, 3).unwrap().y_extent(), None);
}

#[test]
fn depth_map_derivatives_wrap_around_the_axis() {
    let (width, height) = (256u32, 64u32);
    let tau = std::f32::consts::TAU;
    let map = HeightMap::from_fn(width, height, |i, j| {
        let u = (i as f32 + 0.5) / width as f32;
        let v = (j as f32 + 0.5) / height as f32;
        0.5 + 0.25 * (tau * 3.0 * u).sin() + 0.2 * v
    })
    .unwrap();
    let depth = bake_depth_map(&map);
    for j in [0u32, 10, 63] {
        for i in [0u32, 1, 100, 255] {
            let u = (i as f32 + 0.5) / width as f32;
            let [du, dv] = depth.texels[(j * width + i) as usize];
            let expected_du = 0.25 * tau * 3.0 * (tau * 3.0 * u).cos();
            assert!(
                (du - expected_du).abs() < 0.01 * 4.72 + 0.01,
                "∂H/∂u at ({i}, {j}): {du} vs {expected_du}"
            );
            assert!((dv - 0.2).abs() < 0.01, "∂H/∂v at ({i}, {j}): {dv}");
        }
    }
    let packed = depth.to_rgba8(&map);
    for (texel, exact) in packed.texels.iter().zip(&depth.texels) {
        let step = packed.derivative_scale / 127.0;
        assert!((packed.derivative_of(texel[0]) - exact[0]).abs() <= step);
        assert!((packed.derivative_of(texel[1]) - exact[1]).abs() <= step);
    }
}
