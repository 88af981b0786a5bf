//! Prints how long each stage of the shape bake takes on a stress profile (a development aid
//! beside the criterion benchmark), the best of 5 bakes per stage: `cargo run --release -p
//! profile_painter --example stage_timings -- 1024 noise` (kinds: vase, noise, blocks, text,
//! photo).

use profile_painter::stress::StressProfile;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: u32 = std::env::args().nth(1).map_or(Ok(1024), |s| s.parse())?;
    let kind_name = std::env::args().nth(2).unwrap_or_else(|| "vase".into());
    let kind =
        StressProfile::from_name(&kind_name).ok_or_else(|| format!("no stress profile {kind_name}"))?;
    let profile = kind.profile(size)?;
    let mut baker = profile_painter::bake::ShapeBaker::default();
    let mut map = profile_painter::bake::ShapeMapRgba8::default();
    let mut best = [f64::INFINITY; 7];
    for _ in 0..5 {
        let start = std::time::Instant::now();
        baker.bake_rgba8_into(&profile, Default::default(), &mut map);
        let total = start.elapsed().as_secs_f64() * 1e3;
        let t = baker.last_timings();
        for (b, v) in best.iter_mut().zip([
            total,
            t.sites_ms,
            t.refine_ms,
            t.corners_ms,
            t.far_field_ms,
            t.triangulation_ms,
            t.distance_ms,
        ]) {
            *b = b.min(v);
        }
    }
    println!(
        "{kind_name} {size}²: full RGBA8 bake {:.1} ms (best of 5; stages' best: sites {:.1}, normals {:.1}, corners {:.1}, far-field sites {:.1}, triangulation + stamps {:.1}, rows + distance + packing {:.1}), {} texels, {} sites ({} corners) of which {} triangulated",
        best[0],
        best[1],
        best[2],
        best[3],
        best[4],
        best[5],
        best[6],
        map.texels.len(),
        baker.last_timings().sites,
        baker.last_timings().corner_sites,
        baker.last_timings().far_field_sites
    );
    Ok(())
}
