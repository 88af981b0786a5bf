//! Writes the built-in examples into `examples/` at the repository root: the vase's profile and
//! height map as PNG (what `revbump new` takes) and its project file, and the traced goblet's
//! project file (`projects::examples::goblet`).
//!
//! `cargo run -p projects --example write_example`; a test checks the committed files match.

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    std::fs::create_dir_all(&dir)?;
    let project = projects::Project::example();
    std::fs::write(dir.join("vase.png"), project.profile.to_png_bytes()?)?;
    if let Some(height_map) = &project.height_map {
        std::fs::write(dir.join("fluted.png"), height_map.to_png_bytes()?)?;
    }
    projects::save(&project, &dir.join("vase.revbump"))?;
    projects::save(&projects::examples::goblet(), &dir.join("goblet.revbump"))?;
    println!("wrote {}", dir.display());
    Ok(())
}
