//! Writes the benchmark's example-vase profiles as PNG (`vase_<N>.png`, by the contract's import
//! rule) into the folder given as the first argument, so other tools can time the same images.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).ok_or("usage: bench_profiles OUT_DIR")?);
    std::fs::create_dir_all(&dir)?;
    for size in [512u32, 1024, 2048, 4096] {
        let profile = profile_painter::demo::vase(size, size)?;
        std::fs::write(dir.join(format!("vase_{size}.png")), profile.to_png_bytes()?)?;
    }
    Ok(())
}
