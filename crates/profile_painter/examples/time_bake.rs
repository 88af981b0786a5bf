//! temp
fn main() {
    let n: u32 = std::env::args().nth(1).unwrap().parse().unwrap();
    let p = profile_painter::demo::vase(n, n).unwrap();
    let mut baker = profile_painter::bake::ShapeBaker::default();
    let mut map = profile_painter::bake::bake_shape_map(&p, Default::default());
    for _ in 0..5 {
        let t = std::time::Instant::now();
        baker.bake_into(&p, Default::default(), &mut map);
        let t1 = t.elapsed();
        let b = map.to_rgba8();
        eprintln!("bake {:?} pack {:?} {}", t1, t.elapsed() - t1, b.texels.len());
    }
}
