//! Writes the benchmark's stress profiles as PNG (`<kind>_<N>.png`, by the contract's import
//! rule: see `profile_painter::stress`) into the folder given as the first argument, so other
//! tools (OpenCV, `revbump new --profile`) can time the same images.

use profile_painter::stress::StressProfile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).ok_or("usage: bench_profiles OUT_DIR")?);
    std::fs::create_dir_all(&dir)?;
    for size in [512u32, 1024, 2048, 4096] {
        for kind in StressProfile::ALL {
            let profile = kind.profile(size)?;
            std::fs::write(dir.join(format!("{}_{size}.png", kind.name())), profile.to_png_bytes()?)?;
        }
    }
    Ok(())
}
