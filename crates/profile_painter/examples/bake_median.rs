//! Prints the median time of a number of full RGBA8 bakes of a stress profile (the example
//! vase unless named: see `profile_painter::stress`), reusing the baker as the editor and the
//! criterion benchmark do: `bake_median SIZE RUNS [KIND]` prints `SIZE MEDIAN_MS`, the line
//! format of `benches/opencv_edt.py`, so that `benches/compare_opencv.sh` can time both in
//! alternating rounds seconds apart.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let size: u32 = args.next().ok_or("usage: bake_median SIZE RUNS [KIND]")?.parse()?;
    let runs: usize = args.next().ok_or("usage: bake_median SIZE RUNS [KIND]")?.parse()?;
    if runs == 0 {
        return Err("RUNS must be at least 1".into());
    }
    let kind = args.next().unwrap_or_else(|| "vase".into());
    let kind = profile_painter::stress::StressProfile::from_name(&kind)
        .ok_or_else(|| format!("no stress profile {kind}"))?;
    let profile = kind.profile(size)?;
    let mut baker = profile_painter::bake::ShapeBaker::default();
    let mut map = profile_painter::bake::ShapeMapRgba8::default();
    // Warm-up bakes: memory sized and touched, as in a baker that has baked before.
    for _ in 0..3 {
        baker.bake_rgba8_into(&profile, Default::default(), &mut map);
    }
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = std::time::Instant::now();
            baker.bake_rgba8_into(&profile, Default::default(), &mut map);
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!("{size} {:.3}", times[runs / 2]);
    Ok(())
}
