//! Live maps while painting: after each stroke step only the part of the shape map the step can
//! affect is re-baked, so the preview follows the brush at any map size.
//!
//! The trick is a *band*: while a stroke is open the renderer reads the shape map's distance
//! clamped to ±`band` (texels beyond the band read ±band with a zero gradient:
//! [`RenderMaps::live_band_texels`], the shader's `solid.steps.z`). Clamping makes every edit
//! local: a step that changes the profile inside rectangle D changes edge sites only within
//! D ⊕ m (m = [`SITE_REACH_TEXELS`]), and a texel farther than `band` from D ⊕ m keeps its
//! clamped value, because its nearest site closer than `band`, if any, is unchanged, and no new
//! site comes closer than `band`. So re-baking the window W = D ⊕ (m + band) from a crop holding
//! every site within `band` of W, W ⊕ (m + band), gives exactly the clamped field of the new
//! profile everywhere. The band is wider than the variant's reach (e + b·min(c, slab height)),
//! so every surface the renderer finds lies where the field is exact; beyond it the clamped
//! value is a lower bound of the distance, which keeps the march safe (it only takes shorter
//! steps there). The clamp is applied where the map is read, not written, so the first step of
//! a stroke re-bakes its window like any other instead of rewriting the whole map. When the
//! stroke ends, the caller bakes the exact unclamped map again.
//!
//! Beyond the band the clamp loosens with the distance from the stroke: let R be the rectangle
//! of texels holding every site the stroke's steps changed (the union of D ⊕ m, two texels to
//! spare for a site's segment beyond its pixel; [`RenderMaps::live_changed`]). A texel is read
//! clamped to c = max(band, its distance from R). No changed site lies nearer than that, so
//! wherever the texel's stored distance is below c it is the new field's; where it is not, the
//! new field is at least c. The read value is therefore min(|d_new|, c), exactly as a full
//! bake of the new profile clamped the same way, and the march away from the stroke keeps
//! steps as long as on an exact map. (Within band of R, c is the band, which also holds every
//! patched window, whose texels beyond the band are not the new field's.) Any clamp between
//! the band and c reads the new field's value clamped to it too, so the renderer computes one
//! per bilinear sample, the sample's distance from R less 1.5 texels, for its four texels.
//!
//! Patches are made in the 32-bit float layout only; RGBA8 and half-float maps are re-baked
//! whole ([`LiveMaps::patch`] says so by returning `None`), as is a step that changes the
//! map's padding (the solid grew beyond what the padding covers).

use profile_painter::bake::{MapDomain, ShapeBakeOptions, ShapeBaker, ShapeMap};
use profile_painter::{DirtyRect, HeightMap, Profile};

use crate::maps::{RenderMaps, ShapeTexels, live_clamp};
use crate::scene::{MapPrecision, Params};
use crate::solid::SolidExtent;

/// How far (texels) a change of coverage can move edge sites: site detection looks one texel
/// around, normal refinement and corner detection two more, with a texel to spare.
pub const SITE_REACH_TEXELS: u32 = 5;

/// The narrowest band, texels: wider than the renderer's bilinear footprint and the ray
/// march's minimum step by a good margin.
pub const MIN_BAND_TEXELS: f32 = 16.0;

/// Above this fraction of the map a patch is not worth it; the whole map is re-baked.
pub const MAX_PATCH_FRACTION: f64 = 0.5;

/// A rectangle of shape-map texels re-baked by one stroke step (domain coordinates: column from
/// the axis, row from the map's top).
#[derive(Clone, Debug, PartialEq)]
pub struct ShapePatch {
    /// The texels replaced.
    pub rect: DirtyRect,
    /// Their new values, row-major, `[∂d/∂r, ∂d/∂y, d, shape]` with d in object units.
    pub texels: Vec<[f32; 4]>,
    /// The profile's ink extent after the step.
    pub extent: SolidExtent,
    /// The band the maps are read clamped to from this step on, texels.
    pub band_texels: f32,
    /// The rectangle of texels (domain coordinates) holding every site changed since the last
    /// exact bake, as [`RenderMaps::live_changed`] after this step.
    pub changed: DirtyRect,
}

/// Float maps that follow edits by patches (see the module notes).
pub struct LiveMaps {
    maps: RenderMaps,
    /// Whether the shape map holds the exact unclamped field (no patch since the last full bake).
    exact: bool,
    /// The band the map is read clamped to while not exact, texels.
    band: f32,
    /// While not exact: the texels holding every changed site ([`RenderMaps::live_changed`]).
    changed: DirtyRect,
    baker: ShapeBaker,
    crop: ShapeMap,
}

impl RenderMaps {
    /// Writes a patch into the shape map (float layout; see [`LiveMaps::patch`]); from then on
    /// the map is read clamped to the patch's band.
    pub fn apply_patch(&mut self, patch: &ShapePatch) {
        self.live_band_texels = Some(patch.band_texels);
        self.live_changed = patch.changed;
        let ShapeTexels::Float(texels) = &mut self.shape else { return };
        let width = self.shape_domain.width as usize;
        let row_len = patch.rect.width() as usize;
        for (k, row) in (patch.rect.y0..patch.rect.y1).enumerate() {
            let start = row as usize * width + patch.rect.x0 as usize;
            texels[start..start + row_len].copy_from_slice(&patch.texels[k * row_len..(k + 1) * row_len]);
        }
        self.extent = patch.extent.clone();
    }
}

/// The band (texels) for a variant: wider than the farthest the surface lies from the profile's
/// edge, e + b·min(c, slab height), by four texels, and at least [`MIN_BAND_TEXELS`].
pub fn band_texels(params: &Params, extent: &SolidExtent) -> f32 {
    let slab_height = extent.y_top - extent.y_bot + 2.0 * params.extension;
    let reach = params.extension + params.bevel * params.chamfer_depth().min(slab_height);
    (reach / extent.texel_size + 4.0).max(MIN_BAND_TEXELS)
}

impl LiveMaps {
    /// A full exact bake (as [`RenderMaps::bake`]); `None` for an empty profile.
    pub fn bake(
        profile: &Profile,
        height_map: Option<&HeightMap>,
        params: &Params,
        precision: MapPrecision,
    ) -> Option<Self> {
        let maps = RenderMaps::bake(profile, height_map, params, precision)?;
        Some(Self {
            maps,
            exact: true,
            band: 0.0,
            changed: DirtyRect::EMPTY,
            baker: ShapeBaker::default(),
            crop: ShapeMap { domain: MapDomain::default(), texels: Vec::new() },
        })
    }

    /// The maps as they are now.
    pub fn maps(&self) -> &RenderMaps {
        &self.maps
    }

    /// Whether the maps hold the exact unclamped field (no patch since the full bake).
    pub fn is_exact(&self) -> bool {
        self.exact
    }

    /// Re-bakes what an edit of `changed` (profile pixels) can affect, the distance clamped to
    /// the band, and returns the patch it wrote (to send to other copies of the maps). `None`
    /// when only a full bake will do: RGBA8 maps, an empty profile, a padding change, or a
    /// window larger than [`MAX_PATCH_FRACTION`] of the map.
    pub fn patch(&mut self, profile: &Profile, changed: DirtyRect, params: &Params) -> Option<ShapePatch> {
        if !self.maps.is_float() {
            return None;
        }
        let extent = SolidExtent::of(profile)?;
        let wanted = extent.pad_texels(params, profile.height_units());
        if wanted != self.maps.pad_wanted || self.maps.pad_texels != self.maps.pad_wanted {
            return None;
        }
        let domain = self.maps.shape_domain;
        let needed = band_texels(params, &extent);
        if changed.is_empty() {
            self.maps.extent = extent.clone();
            let band_texels = if self.exact { needed } else { self.band };
            let changed = if self.exact { DirtyRect::EMPTY } else { self.changed };
            let patch =
                ShapePatch { rect: DirtyRect::EMPTY, texels: Vec::new(), extent, band_texels, changed };
            if !self.exact {
                self.maps.apply_patch(&patch);
            }
            return Some(patch);
        }
        if !self.exact && needed > self.band {
            return None; // the surface now reaches past the band the map is clamped to
        }
        let band = if self.exact { needed } else { self.band };
        let pad = self.maps.pad_texels;
        let grow = |rect: DirtyRect, by: u32| DirtyRect {
            x0: rect.x0.saturating_sub(by),
            y0: rect.y0.saturating_sub(by),
            x1: (rect.x1 + by).min(domain.width),
            y1: (rect.y1 + by).min(domain.height),
        };
        let in_domain = DirtyRect { y0: changed.y0 + pad, y1: changed.y1 + pad, ..changed };
        let reach = SITE_REACH_TEXELS + band.ceil() as u32;
        let window = grow(in_domain, reach);
        let crop = grow(window, reach);
        let texels = domain.width as f64 * domain.height as f64;
        if (crop.width() as f64 * crop.height() as f64) > MAX_PATCH_FRACTION * texels {
            return None;
        }
        // Changed sites lie in D ⊕ m; their segments reach up to a texel or so beyond their
        // pixels: two texels to spare.
        let sites = grow(in_domain, SITE_REACH_TEXELS + 2);
        self.changed = if self.exact { sites } else { self.changed.union(sites) };
        self.exact = false;
        self.band = band;

        // The crop as a profile of its own (its column 0 mirrors onto itself, which adds no edge;
        // its other borders add edges at least `reach` from the window, beyond the band).
        let crop_profile = Profile::from_fn(crop.width(), crop.height(), |i, j| {
            let (x, y) = (crop.x0 + i, (crop.y0 + j) as i64 - pad as i64);
            if y < 0 || y >= profile.height() as i64 || x >= profile.width() {
                0.0
            } else {
                profile.coverage_at(x, y as u32)
            }
        })
        .ok()?;
        self.baker.bake_into(&crop_profile, ShapeBakeOptions { pad_texels: 0 }, &mut self.crop);

        // The crop's unit is its own width: its distances scale to the map's. Within the band
        // they are exact; beyond it they may exceed the new field, but are read as ±band.
        let to_map_units = crop.width() as f32 / domain.texels_per_unit;
        let mut out = Vec::with_capacity((window.width() * window.height()) as usize);
        for row in window.y0..window.y1 {
            let start = (row - crop.y0) as usize * crop.width() as usize + (window.x0 - crop.x0) as usize;
            out.extend(
                self.crop.texels[start..start + window.width() as usize]
                    .iter()
                    .map(|&[gr, gy, d, shape]| [gr, gy, d * to_map_units, shape]),
            );
        }
        let patch =
            ShapePatch { rect: window, texels: out, extent, band_texels: band, changed: self.changed };
        self.maps.apply_patch(&patch);
        Some(patch)
    }
}

/// A texel with d given in texels, clamped to ±`clamp` texels, back in object units.
fn clamped([gr, gy, d_texels, shape]: [f32; 4], clamp: f32, texels_per_unit: f32) -> [f32; 4] {
    if d_texels.abs() >= clamp {
        [0.0, 0.0, clamp.copysign(d_texels) / texels_per_unit, shape]
    } else {
        [gr, gy, d_texels / texels_per_unit, shape]
    }
}

/// The shape map of `maps` as the renderer reads it while live with `band` and `changed`
/// ([`RenderMaps::texel_clamp`]), for comparing a patched map with a full bake.
pub fn clamped_shape(maps: &RenderMaps, band: f32, changed: DirtyRect) -> Vec<[f32; 4]> {
    let texels_per_unit = maps.shape_domain.texels_per_unit;
    let width = maps.shape_domain.width as usize;
    let band_units = band / texels_per_unit;
    match &maps.shape {
        ShapeTexels::Float(texels) => texels
            .iter()
            .enumerate()
            .map(|(k, &[gr, gy, d, shape])| {
                let centre = [(k % width) as f32 + 0.5, (k / width) as f32 + 0.5];
                let clamp = live_clamp(band_units, changed, texels_per_unit, centre, 0.0) * texels_per_unit;
                clamped([gr, gy, d * texels_per_unit, shape], clamp, texels_per_unit)
            })
            .collect(),
        ShapeTexels::Rgba8(_) | ShapeTexels::Half(_) => Vec::new(),
    }
}

impl LiveMaps {
    /// The rectangle of texels holding every site changed since the last exact bake (empty
    /// while exact).
    pub fn changed(&self) -> DirtyRect {
        if self.exact { DirtyRect::EMPTY } else { self.changed }
    }
}
