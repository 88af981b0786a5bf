//! Prints how long each stage of the shape bake takes on the example vase (a development aid
//! beside the criterion benchmark): `cargo run --release -p profile_painter --example
//! stage_timings -- 1024`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size: u32 = std::env::args().nth(1).map_or(Ok(1024), |s| s.parse())?;
    let profile = profile_painter::demo::vase(size, size)?;
    let mut baker = profile_painter::bake::ShapeBaker::default();
    let mut map = profile_painter::bake::ShapeMapRgba8::default();
    for _ in 0..5 {
        let start = std::time::Instant::now();
        baker.bake_rgba8_into(&profile, Default::default(), &mut map);
        let t = baker.last_timings();
        println!(
            "{size}²: full RGBA8 bake {:.1} ms (sites {:.1}, refine {:.1}, transforms {:.1}, distance + packing {:.1}), {} texels",
            start.elapsed().as_secs_f64() * 1e3,
            t.sites_ms,
            t.refine_ms,
            t.transform_ms,
            t.distance_ms,
            map.texels.len()
        );
    }
    Ok(())
}
