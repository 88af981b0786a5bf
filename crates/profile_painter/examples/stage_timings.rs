//! Prints how long each stage of the shape bake takes on the example vase (a development aid
//! beside the criterion benchmark), the best of 9 bakes per stage: `cargo run --release -p
//! profile_painter --example stage_timings -- 1024`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: u32 = std::env::args().nth(1).map_or(Ok(1024), |s| s.parse())?;
    let profile = profile_painter::demo::vase(size, size)?;
    let mut baker = profile_painter::bake::ShapeBaker::default();
    let mut map = profile_painter::bake::ShapeMapRgba8::default();
    let mut best = [f64::INFINITY; 5];
    for _ in 0..9 {
        let start = std::time::Instant::now();
        baker.bake_rgba8_into(&profile, Default::default(), &mut map);
        let total = start.elapsed().as_secs_f64() * 1e3;
        let t = baker.last_timings();
        for (b, v) in best.iter_mut().zip([total, t.sites_ms, t.refine_ms, t.triangulation_ms, t.distance_ms])
        {
            *b = b.min(v);
        }
    }
    println!(
        "{size}²: full RGBA8 bake {:.1} ms (best of 9; stages' best: sites {:.1}, refine {:.1}, triangulation {:.1}, rows + distance + packing {:.1}), {} texels",
        best[0],
        best[1],
        best[2],
        best[3],
        best[4],
        map.texels.len()
    );
    Ok(())
}
