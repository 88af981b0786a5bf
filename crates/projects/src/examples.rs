//! Built-in example projects: the painted vase ([`Project::example`]) and a goblet traced from a
//! photograph with the pen tool ([`goblet`]): a vector path over a reference image, fluted by
//! relief generators, in polished brass, with self-shadows.

use std::sync::Arc;

use profile_painter::Profile;
use profile_painter::coverage::composed_profile;
use profile_painter::demo::goblet_path;
use profile_painter::relief::{ReliefKind, ReliefLayer};
use renderer::{Light, Material};

use crate::{Project, ReferenceImage};

/// A stand-in for a photograph of the goblet: its silhouette (both halves) shaded like metal on
/// a light, slightly noisy backdrop, 800 × 600 pixels spanning x ∈ [−1, 1] width units.
fn goblet_photo() -> image::RgbaImage {
    let (width, height) = (800u32, 600u32);
    // The right half's mask at 400 × 600 texels (400 texels per width unit).
    let mask = composed_profile(&Profile::new(400, 600).expect("a valid size"), &[goblet_path()]);
    image::RgbaImage::from_fn(width, height, |x, y| {
        let column = if x < 400 { 399 - x } else { x - 400 };
        let inked = f32::from(mask.coverage()[mask.index(column, y)]) / 65535.0;
        let grain = ((x.wrapping_mul(7919) ^ y.wrapping_mul(104_729)) % 17) as f32 / 17.0;
        let backdrop = 225.0 + 12.0 * grain - 30.0 * (y as f32 / height as f32);
        let across = (column as f32 / 400.0).min(1.0);
        let metal = 70.0 + 150.0 * (1.0 - (across * 2.2 - 0.5).abs()).max(0.0);
        let mix = |object: f32| (backdrop + inked * (object - backdrop)).round().clamp(0.0, 255.0) as u8;
        image::Rgba([mix(metal), mix(metal * 0.8), mix(metal * 0.45), 255])
    })
}

/// The goblet: an empty 512 × 768 pixel layer, the traced path over the photo, 18 flutes and
/// two fine rings, polished brass, self-shadows, on the studio ground.
pub fn goblet() -> Project {
    let pixels = Profile::new(512, 768).expect("a valid size");
    let mut project = Project::new(composed_profile(&pixels, &[goblet_path()]), None);
    project.profile = pixels;
    project.paths = vec![goblet_path()];
    project.reference = Some(ReferenceImage {
        image: Arc::new(goblet_photo()),
        origin: [-1.0, 0.0],
        width: 2.0,
        opacity: 0.6,
    });
    project.relief = vec![
        ReliefLayer { kind: ReliefKind::Flutes { count: 18, sharpness: 0.35 }, depth: 0.8 },
        ReliefLayer { kind: ReliefKind::Rings { count: 40, sharpness: 0.0 }, depth: 0.15 },
    ];
    project.params.bump = 0.008;
    project.material = Material { base_colour: [0.93, 0.74, 0.38], roughness: 0.32, metalness: 1.0 };
    project.light = Light { ambient: 0.45, shadows: true, ground: true, ..Light::default() };
    project
}
