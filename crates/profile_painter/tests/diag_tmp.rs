mod common;
use common::{half_plane, rasterize};
use profile_painter::bake::{ShapeBakeOptions, bake_shape_map};
#[test]
fn diag() {
    let sd = half_plane(80.0, 80.0, 7.5f32.to_radians());
    let p = rasterize(160, 160, sd);
    let map = bake_shape_map(&p, ShapeBakeOptions::default());
    for (i, j) in
        [(60u32, 80u32), (70, 80), (78, 80), (79, 80), (80, 80), (81, 80), (90, 80), (100, 80), (110, 80)]
    {
        let t = map.texel(i, j);
        println!(
            "{i},{j}: truth {:.3} got {:.3} grad {:.3},{:.3}",
            sd(i as f32 + 0.5, j as f32 + 0.5),
            t[2] * 160.0,
            t[0],
            t[1]
        );
    }
}
