//! Rendering one configuration over every scene and measuring it against the exact hits.

use super::*;

/// A shape seen by one camera.
pub(super) struct Scene {
    pub(super) shape: Shape,
    pub(super) camera: Camera,
}

/// Scene, map side, precision and variant name of a bake.
type MapsKey = (usize, u32, MapPrecision, &'static str);
/// Scene, map side and variant name of an exact reference.
type ExactKey = (usize, u32, &'static str);

/// Caches: rasterized profiles, maps, exact hits.
pub(super) struct Bench {
    pub(super) scenes: Vec<Scene>,
    pub(super) gpu: Option<(GpuContext, OffscreenRenderer)>,
    pub(super) cpu: Renderer,
    // Shared, not copied: a 4096² float map is 268 MB, and every configuration reads them.
    pub(super) profiles: Vec<((usize, u32), Arc<profile_painter::Profile>)>,
    pub(super) maps: Vec<(MapsKey, Arc<RenderMaps>)>,
    pub(super) exact: Vec<(ExactKey, Arc<Vec<Option<ExactHit>>>)>,
}

impl Bench {
    pub(super) fn profile(&mut self, scene: usize, side: u32) -> Arc<profile_painter::Profile> {
        let shape = self.scenes[scene].shape;
        if let Some((_, p)) = self.profiles.iter().find(|(k, _)| *k == (scene, side)) {
            return p.clone();
        }
        // Anti-aliasing samples per texel side: enough for exact area coverage at small maps,
        // fewer where texels are tiny.
        let samples = (8192 / side).clamp(2, 16);
        let profile = Arc::new(shape.rasterize(side, side, samples));
        self.profiles.push(((scene, side), profile.clone()));
        profile
    }

    pub(super) fn maps(&mut self, scene: usize, config: &Config) -> anyhow::Result<Arc<RenderMaps>> {
        let key = (scene, config.map_side, config.quality.precision, config.variant.0);
        if let Some((_, maps)) = self.maps.iter().find(|(k, _)| *k == key) {
            return Ok(maps.clone());
        }
        let profile = self.profile(scene, config.map_side);
        let maps = Arc::new(
            RenderMaps::bake(&profile, None, &config.variant.1, config.quality.precision)
                .context("an analytic profile baked empty")?,
        );
        self.maps.push((key, maps.clone()));
        Ok(maps)
    }

    pub(super) fn exact(
        &mut self,
        scene: usize,
        config: &Config,
    ) -> anyhow::Result<Arc<Vec<Option<ExactHit>>>> {
        let key = (scene, config.map_side, config.variant.0);
        if let Some((_, hits)) = self.exact.iter().find(|(k, _)| *k == key) {
            return Ok(hits.clone());
        }
        let profile = self.profile(scene, config.map_side);
        let Scene { shape, camera } = &self.scenes[scene];
        let solid = ExactSolid::new(*shape, &config.variant.1, &profile).context("an empty profile")?;
        let exact_camera = ExactCamera::new(
            camera.eye.map(f64::from),
            camera.target.map(f64::from),
            camera.fovy_degrees as f64,
            ERROR_IMAGE,
        );
        let hits = Arc::new(exact_hits(&exact_camera, &solid, 100.0));
        self.exact.push((key, hits.clone()));
        Ok(hits)
    }

    pub(super) fn settings(
        &self,
        scene: usize,
        config: &Config,
        size: [u32; 2],
        write_misses: bool,
    ) -> FrameSettings {
        FrameSettings {
            params: config.variant.1,
            camera: self.scenes[scene].camera,
            light: Light::default(),
            material: Default::default(),
            quality: config.quality,
            size,
            write_misses,
        }
    }

    pub(super) fn render_aov(
        &mut self,
        maps: &RenderMaps,
        settings: &FrameSettings,
    ) -> anyhow::Result<Vec<[f32; 8]>> {
        if let Some((context, renderer)) = &self.gpu {
            let shape_box = maps.shape_box(&settings.params);
            let frame = FrameUniforms::new(maps, &shape_box, settings);
            return Ok(renderer.render(context, maps, &frame, &shape_box)?.aov);
        }
        Ok(self.cpu.render(maps, settings, Backend::Cpu).image.aov)
    }

    pub(super) fn frame_ms(&mut self, maps: &RenderMaps, settings: &FrameSettings) -> anyhow::Result<f64> {
        let mut times = match &self.gpu {
            Some((context, renderer)) => {
                let shape_box = maps.shape_box(&settings.params);
                let frame = FrameUniforms::new(maps, &shape_box, settings);
                renderer.time_frames(context, maps, &frame, &shape_box, 5)?
            }
            None => (0..3)
                .map(|_| {
                    let started = Instant::now();
                    self.cpu.render(maps, settings, Backend::Cpu);
                    started.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        };
        times.sort_by(f64::total_cmp);
        Ok(times[times.len() / 2])
    }

    pub(super) fn measure(&mut self, config: &Config) -> anyhow::Result<Measured> {
        let mut measured = Measured::default();
        let (mut mismatches, mut object, mut steps, mut covered) = (0usize, 0usize, 0.0f64, 0usize);
        for scene in 0..self.scenes.len() {
            let maps = self.maps(scene, config)?;
            let exact = self.exact(scene, config)?;
            let settings = self.settings(scene, config, ERROR_IMAGE, true);
            let aov = self.render_aov(&maps, &settings)?;
            let agreement = compare_hits(&aov, &exact, 1.0 / config.map_side as f64);
            mismatches += agreement.mask_mismatches;
            object += agreement.object_pixels;
            steps += aov.iter().map(|a| a[7] as f64).sum::<f64>();
            covered += box_pixels(&maps, &settings);
            measured.position_median_texels =
                measured.position_median_texels.max(agreement.position_median_texels);
            measured.position_p99_texels = measured.position_p99_texels.max(agreement.position_p99_texels);
            measured.normal_median_degrees =
                measured.normal_median_degrees.max(agreement.normal_median_degrees);
            measured.normal_p99_degrees = measured.normal_p99_degrees.max(agreement.normal_p99_degrees);
        }
        measured.mismatch_percent = 100.0 * mismatches as f64 / object.max(1) as f64;
        measured.steps_per_pixel = steps / covered.max(1) as f64;
        let maps = self.maps(0, config)?;
        measured.frame_ms = self.frame_ms(&maps, &self.settings(0, config, COST_IMAGE, false))?;
        Ok(measured)
    }
}

/// The pixels the shape box covers in a frame of `settings`: the denominator of steps per
/// pixel, whichever proxy the renderer draws (the hull's culled pixels count as zero steps).
fn box_pixels(maps: &RenderMaps, settings: &FrameSettings) -> usize {
    let shape_box = maps.shape_box(&settings.params).with_box_proxy();
    let frame = FrameUniforms::new(maps, &shape_box, settings);
    renderer::cpu::proxy_pixel_count(&frame, maps, &shape_box)
}
