//! The texel data the renderer samples: the shape map and the depth map, in the float or the
//! paper's RGBA8 layout, exactly as uploaded to the GPU and as read by the CPU twin.

use profile_painter::bake::{
    DepthMap, MapDomain, ShapeBakeOptions, ShapeBaker, ShapeMap, ShapeMapRgba8, bake_depth_map,
};
use profile_painter::{DirtyRect, HeightMap, Profile};

use crate::scene::{MapPrecision, Params};
use glam::Vec4;

use crate::solid::{ShapeBox, SolidExtent};

/// Largest side of a baked shape map: padding for very large extensions or bevels is capped so
/// the map stays within every adapter's 2-D texture limit; beyond it the renderer uses a lower
/// bound of the distance (safe, not exact).
pub const MAX_MAP_SIDE: u32 = 8192;

/// Texels of padding a shape map may always have, beyond the profile's own (2^24, 256 MiB in
/// the float layout; a quarter of the profile's texels when that is more): padding is capped so
/// extreme bevels cannot exhaust memory, while a large profile still gets the few texels of
/// padding every variant needs.
pub const MAX_PAD_TEXELS_TOTAL: u64 = 1 << 24;

/// Shape-map texels: `[∂d/∂r, ∂d/∂y, d, shape]` (d in object units) or the paper's RGBA8.
#[derive(Clone, Debug)]
pub enum ShapeTexels {
    /// 32-bit floats, uploaded as `Rgba32Float`.
    Float(Vec<[f32; 4]>),
    /// The paper's layout, uploaded as `Rgba8Unorm`; d = offset + scale × B.
    Rgba8(Vec<[u8; 4]>),
    /// 16-bit floats (IEEE half bits), uploaded as `Rgba16Float`.
    Half(Vec<[u16; 4]>),
}

/// Depth-map texels: `[∂H/∂u, ∂H/∂v]` per unit of u (one turn) and v (the profile's height).
#[derive(Clone, Debug)]
pub enum ReliefTexels {
    /// 32-bit floats, uploaded as `Rg32Float`.
    Float(Vec<[f32; 2]>),
    /// R, G = `128 + 127 × derivative / scale`, uploaded as `Rgba8Unorm`.
    Rgba8(Vec<[u8; 4]>),
    /// 16-bit floats (IEEE half bits), uploaded as `Rg16Float`.
    Half(Vec<[u16; 2]>),
}

/// Everything a render samples, plus the numbers needed to decode it.
#[derive(Clone, Debug)]
pub struct RenderMaps {
    /// Where the shape map's texels lie in object space.
    pub shape_domain: MapDomain,
    /// The shape map.
    pub shape: ShapeTexels,
    /// RGBA8 only: d = `distance_offset + distance_scale × B`, object units.
    pub distance_offset: f32,
    /// RGBA8 only: see `distance_offset`.
    pub distance_scale: f32,
    /// Depth-map size in texels (1 × 1 of zeros without a height map).
    pub relief_size: [u32; 2],
    /// The depth map.
    pub relief: ReliefTexels,
    /// RGBA8 only: the derivative that R or G = 255 stands for.
    pub derivative_scale: f32,
    /// The profile's height H/W in object units (v runs over it).
    pub profile_height_units: f32,
    /// The ink extent (y_top, y_bot, rows), for the shape box.
    pub extent: SolidExtent,
    /// The padding the shape map was baked with, texels.
    pub pad_texels: u32,
    /// The padding the variant's solid needed; more than `pad_texels` when it was capped (the
    /// solid then reaches beyond the map, where the renderer only has a lower bound of d).
    pub pad_wanted: u32,
    /// While a stroke is open ([`crate::live`]): the distance is read clamped to ±this many
    /// texels (texels beyond read ±band with a zero gradient), so that the texels a stroke step
    /// did not re-bake stay lower bounds of the new field. `None` for an exact map.
    pub live_band_texels: Option<f32>,
    /// While live: the texels (domain coordinates, a rectangle of texel squares) within which
    /// the stroke's steps changed edge sites ([`crate::live`]). Beyond the band, a texel is read
    /// clamped only to its distance from this rectangle, which no changed site comes nearer
    /// than, so the march keeps its long steps away from the stroke.
    pub live_changed: DirtyRect,
}

impl RenderMaps {
    /// Bakes the maps of a profile for the given variant parameters (the shape map is padded to
    /// cover the variant's whole solid, up to [`MAX_MAP_SIDE`]); `None` for an empty profile.
    pub fn bake(
        profile: &Profile,
        height_map: Option<&HeightMap>,
        params: &Params,
        precision: MapPrecision,
    ) -> Option<Self> {
        let extent = SolidExtent::of(profile)?;
        let wanted = extent.pad_texels(params, profile.height_units());
        let room = MAX_MAP_SIDE
            .saturating_sub(profile.width())
            .min(MAX_MAP_SIDE.saturating_sub(profile.height()) / 2);
        let mut pad_texels = wanted.min(room);
        let texels = |pad: u32| (profile.width() + pad) as u64 * (profile.height() + 2 * pad) as u64;
        let own = texels(0);
        let budget = own + MAX_PAD_TEXELS_TOTAL.max(own / 4);
        while pad_texels > 0 && texels(pad_texels) > budget {
            pad_texels = pad_texels * 7 / 8;
        }
        let options = ShapeBakeOptions { pad_texels };
        let mut baker = ShapeBaker::default();
        let (shape_domain, shape, distance_offset, distance_scale) = match precision {
            MapPrecision::Float => {
                let mut map = ShapeMap { domain: MapDomain::default(), texels: Vec::new() };
                baker.bake_into(profile, options, &mut map);
                (map.domain, ShapeTexels::Float(map.texels), 0.0, 1.0)
            }
            MapPrecision::Half => {
                let mut map = ShapeMap { domain: MapDomain::default(), texels: Vec::new() };
                baker.bake_into(profile, options, &mut map);
                let texels = map.texels.iter().map(|t| t.map(to_half)).collect();
                (map.domain, ShapeTexels::Half(texels), 0.0, 1.0)
            }
            MapPrecision::Rgba8 => {
                let mut map = ShapeMapRgba8::default();
                baker.bake_rgba8_into(profile, options, &mut map);
                (map.domain, ShapeTexels::Rgba8(map.texels), map.distance_offset, map.distance_scale)
            }
        };
        let (relief_size, relief, derivative_scale) = match height_map {
            None => ([1, 1], ReliefTexels::Float(vec![[0.0; 2]]), 1.0),
            Some(height_map) => {
                let depth: DepthMap = bake_depth_map(height_map);
                let size = [depth.width, depth.height];
                match precision {
                    MapPrecision::Float => (size, ReliefTexels::Float(depth.texels), 1.0),
                    MapPrecision::Half => {
                        (size, ReliefTexels::Half(depth.texels.iter().map(|t| t.map(to_half)).collect()), 1.0)
                    }
                    MapPrecision::Rgba8 => {
                        let packed = depth.to_rgba8(height_map);
                        (size, ReliefTexels::Rgba8(packed.texels), packed.derivative_scale)
                    }
                }
            }
        };
        Some(Self {
            shape_domain,
            shape,
            distance_offset,
            distance_scale,
            relief_size,
            relief,
            derivative_scale,
            profile_height_units: profile.height_units(),
            extent,
            pad_texels,
            pad_wanted: wanted,
            live_band_texels: None,
            live_changed: DirtyRect::EMPTY,
        })
    }

    /// The clamp of the distance while painting, object units ([`Self::live_band_texels`];
    /// [`crate::frame::UNLIMITED_CHAMFER`] for none), as the shader's `solid.steps.z`.
    pub fn distance_clamp(&self) -> f32 {
        self.live_band_texels
            .map_or(crate::frame::UNLIMITED_CHAMFER, |band| band / self.shape_domain.texels_per_unit)
    }

    /// The clamp of texel (column, row)'s distance while painting, object units: the band, or
    /// beyond it the texel centre's distance from [`Self::live_changed`];
    /// [`crate::frame::UNLIMITED_CHAMFER`] for an exact map.
    pub fn texel_clamp(&self, column: i32, row: i32) -> f32 {
        self.clamp_at([column as f32 + 0.5, row as f32 + 0.5], 0.0)
    }

    /// The clamp of the four texels around the sample (sc, tc) (texel coordinates, centres at
    /// whole numbers), object units, as the shader's `live_clamp`: the band, or beyond it the
    /// sample's distance from [`Self::live_changed`] less 1.5 texels (at most every one of the
    /// four texels' [`Self::texel_clamp`], so it reads the same new field; see `crate::live`).
    fn sample_clamp(&self, sc: f32, tc: f32) -> f32 {
        self.clamp_at([sc + 0.5, tc + 0.5], 1.5)
    }

    /// [`live_clamp`] at `point` with these maps' band and rectangle; no clamp when exact.
    fn clamp_at(&self, point: [f32; 2], slack_texels: f32) -> f32 {
        let band = self.distance_clamp();
        if self.live_band_texels.is_none() {
            return band;
        }
        live_clamp(band, self.live_changed, self.shape_domain.texels_per_unit, point, slack_texels)
    }

    /// Shape-map texel (column, row) decoded as the shader's `shape_texel` decodes it:
    /// (∂d/∂r, ∂d/∂y, d, shape), the distance clamped to ±[`Self::texel_clamp`].
    pub fn shape_texel(&self, column: i32, row: i32) -> Vec4 {
        self.clamped_shape_texel(column, row, self.texel_clamp(column, row))
    }

    /// Shape-map texel (column, row) decoded, its distance clamped to ±`clamp` (object units).
    fn clamped_shape_texel(&self, column: i32, row: i32, clamp: f32) -> Vec4 {
        let texel = self.decoded_shape_texel(column, row);
        if texel.z.abs() >= clamp {
            return Vec4::new(0.0, 0.0, if texel.z >= 0.0 { clamp } else { -clamp }, texel.w);
        }
        texel
    }

    fn decoded_shape_texel(&self, column: i32, row: i32) -> Vec4 {
        let index = row as usize * self.shape_domain.width as usize + column as usize;
        match &self.shape {
            ShapeTexels::Float(texels) => Vec4::from(texels[index]),
            ShapeTexels::Half(texels) => Vec4::from(texels[index].map(from_half)),
            ShapeTexels::Rgba8(texels) => {
                let raw = Vec4::from(texels[index].map(|c| c as f32 / 255.0));
                Vec4::new(
                    raw.x * 2.0 - 1.0,
                    raw.y * 2.0 - 1.0,
                    self.distance_offset + self.distance_scale * raw.z,
                    raw.w,
                )
            }
        }
    }

    /// The shader's `shape_bilinear` in the same f32 arithmetic: the shape map at continuous
    /// texel coordinates (s, t) (centres at +0.5, clamped to the edge), d blended from the four
    /// nearest texels' tangent planes, the gradient and shape bilinearly.
    pub fn shape_sample(&self, s: f32, t: f32) -> Vec4 {
        let w = self.shape_domain.width as f32;
        let h = self.shape_domain.height as f32;
        let sc = (s - 0.5).clamp(0.0, w - 1.0);
        let tc = (t - 0.5).clamp(0.0, h - 1.0);
        let i0 = sc.floor();
        let j0 = tc.floor();
        let fs = sc - i0;
        let ft = tc - j0;
        let i = i0 as i32;
        let j = j0 as i32;
        let i1 = (i + 1).min(w as i32 - 1);
        let j1 = (j + 1).min(h as i32 - 1);
        let clamp = self.sample_clamp(sc, tc);
        let planar = |column: i32, row: i32| {
            let texel = self.clamped_shape_texel(column, row, clamp);
            let (ds, dt) = (sc - column as f32, tc - row as f32);
            let d = texel.z + (texel.x * ds - texel.y * dt) / self.shape_domain.texels_per_unit;
            Vec4::new(texel.x, texel.y, d, texel.w)
        };
        let lerp = |a: Vec4, b: Vec4, f: f32| a * (1.0 - f) + b * f;
        let top = lerp(planar(i, j), planar(i1, j), fs);
        let bottom = lerp(planar(i, j1), planar(i1, j1), fs);
        lerp(top, bottom, ft)
    }

    /// The distance d the renderer reconstructs at (r, y) inside the map's domain, object units
    /// ([`Self::shape_sample`] at the point's texel coordinates).
    pub fn reconstructed_distance(&self, r: f32, y: f32) -> f32 {
        let tpu = self.shape_domain.texels_per_unit;
        self.shape_sample(r * tpu, (self.shape_domain.y_max - y) * tpu).z
    }

    /// The largest radius R_max of one copy of the variant's solid as the renderer reconstructs
    /// it (CONTRACT §2: half the repetition pitch), object units: on every map row inside the
    /// slab and on the slab's two faces, the outermost zero of f = d − e − b·clamp(depth, 0, c)
    /// along r (the outermost texel centre with f ≤ 0, then bisection on the reconstruction).
    /// `None` when the solid reaches the map's outer edge (padding capped): then only the
    /// conservative [`SolidExtent::cell_radius`] is known.
    pub fn solid_radius(&self, params: &Params) -> Option<f32> {
        let domain = self.shape_domain;
        let (width, height) = (domain.width as usize, domain.height as usize);
        let tpu = domain.texels_per_unit;
        let e = params.extension;
        let (slab_bottom, slab_top) = (self.extent.y_bot - e, self.extent.y_top + e);
        let row_of = |y: f32| (domain.y_max - y) * tpu - 0.5;
        let mut heights: Vec<f32> = vec![slab_bottom, slab_top];
        let first = row_of(slab_top).ceil().max(0.0) as usize;
        let last = (row_of(slab_bottom).floor().max(0.0) as usize).min(height - 1);
        heights.extend((first..=last).map(|row| domain.y_max - (row as f32 + 0.5) / tpu));
        let mut largest: Option<f32> = None;
        // Float maps hold the exact (1-Lipschitz) distance at texel centres, so the scan may
        // leap over texels where f is large: no centre within f − 1 texels can have f ≤ 0.
        let may_leap = !self.is_rgba8();
        for y in heights {
            let rho = e + params.bevel * (self.extent.y_top - y).clamp(0.0, params.chamfer_depth());
            let f = |r: f32| self.reconstructed_distance(r, y) - rho;
            let centre = |i: usize| (i as f32 + 0.5) / tpu;
            let mut inner = None;
            let mut i = width;
            while i > 0 {
                let value = f(centre(i - 1));
                if value <= 0.0 {
                    inner = Some(i - 1);
                    break;
                }
                let leap = if may_leap { (value * tpu - 1.0).floor().max(1.0) as usize } else { 1 };
                i = i.saturating_sub(leap);
            }
            let Some(inner) = inner else { continue };
            if inner + 1 == width {
                return None;
            }
            let (mut inside, mut outside) = (centre(inner), centre(inner + 1));
            for _ in 0..24 {
                let mid = 0.5 * (inside + outside);
                if f(mid) <= 0.0 {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            largest = Some(largest.map_or(inside, |l: f32| l.max(inside)));
        }
        largest
    }

    /// The shape box of the variant: copies on a grid of pitch 2 R_max ([`Self::solid_radius`],
    /// or the conservative estimate where that is unknown), the box half a texel beyond the
    /// outermost copies' R_max (the bilinear field may bulge between rows), the slab in y.
    pub fn shape_box(&self, params: &Params) -> ShapeBox {
        let (conservative_half, y_bot, conservative_radius) = self.extent.box_bounds(params);
        let Some(radius) = self.solid_radius(params) else {
            return ShapeBox::new(&self.extent, params, conservative_half, y_bot, conservative_radius);
        };
        let margin = 0.5 * self.extent.texel_size;
        let half_x = radius * params.repeat[0] as f32 + margin;
        let half_z = radius * params.repeat[1] as f32 + margin;
        let half = glam::Vec3::new(half_x, conservative_half.y, half_z);
        ShapeBox::new(&self.extent, params, half, y_bot, radius)
    }

    /// Whether the shape map holds 32-bit floats (the layout patches and exports use).
    pub fn is_float(&self) -> bool {
        matches!(self.shape, ShapeTexels::Float(_))
    }

    /// Whether the shape map is in the RGBA8 layout.
    pub fn is_rgba8(&self) -> bool {
        matches!(self.shape, ShapeTexels::Rgba8(_))
    }

    /// Whether the depth map is in the RGBA8 layout.
    pub fn relief_is_rgba8(&self) -> bool {
        matches!(self.relief, ReliefTexels::Rgba8(_))
    }
}

/// An f32 as IEEE half bits (round to nearest even), as the GPU's `Rgba16Float` stores it.
pub fn to_half(value: f32) -> u16 {
    half::f16::from_f32(value).to_bits()
}

/// IEEE half bits as the f32 the GPU reads from an `Rgba16Float` texel (exact).
pub fn from_half(bits: u16) -> f32 {
    half::f16::from_bits(bits).to_f32()
}

/// The live clamp at `point` (texel coordinates), object units: `band` (object units), or
/// beyond it the point's distance from the rectangle `changed` (texel squares, domain
/// coordinates) less `slack_texels`.
pub(crate) fn live_clamp(
    band: f32,
    changed: DirtyRect,
    texels_per_unit: f32,
    [x, y]: [f32; 2],
    slack_texels: f32,
) -> f32 {
    let dx = (changed.x0 as f32 - x).max(x - changed.x1 as f32).max(0.0);
    let dy = (changed.y0 as f32 - y).max(y - changed.y1 as f32).max(0.0);
    band.max(((dx * dx + dy * dy).sqrt() - slack_texels) / texels_per_unit)
}
