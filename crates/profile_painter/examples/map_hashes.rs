//! Prints a hash of the baked shape maps (float and RGBA8) of every stress profile, to show a
//! change of the bake's code leaves its output unchanged: `cargo run --release -p
//! profile_painter --example map_hashes`.

use std::hash::{DefaultHasher, Hash, Hasher};

use profile_painter::bake::{ShapeBakeOptions, ShapeBaker, ShapeMapRgba8, bake_shape_map};
use profile_painter::stress::StressProfile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for size in [256u32, 1024] {
        for kind in StressProfile::ALL {
            let profile = kind.profile(size)?;
            let options = ShapeBakeOptions { pad_texels: size / 64 };
            let float = bake_shape_map(&profile, options);
            let mut float_hash = DefaultHasher::new();
            float.texels.iter().flatten().for_each(|v| v.to_bits().hash(&mut float_hash));
            let mut rgba = ShapeMapRgba8::default();
            ShapeBaker::default().bake_rgba8_into(&profile, options, &mut rgba);
            let mut rgba_hash = DefaultHasher::new();
            rgba.texels.hash(&mut rgba_hash);
            rgba.distance_offset.to_bits().hash(&mut rgba_hash);
            rgba.distance_scale.to_bits().hash(&mut rgba_hash);
            println!(
                "{:>6} {size:>5}²: float {:016x} rgba8 {:016x}",
                kind.name(),
                float_hash.finish(),
                rgba_hash.finish()
            );
        }
    }
    Ok(())
}
