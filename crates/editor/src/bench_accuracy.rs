//! `revbump bench accuracy`: the speed–accuracy trade measured. Analytic profiles (whose exact
//! intersections `renderer::analytic` computes in f64) are rendered over sweeps of every quality
//! knob — march iterations, refinement steps, stepping, map precision, map size — and the four
//! variants; each configuration's error (hit-mask mismatch, hit-position error in texels of its
//! map, normal error in degrees) and cost (frame milliseconds on the active adapter at 800 × 600,
//! mean steps per pixel) go to a CSV file and a markdown report, and the quality presets are
//! picked from the measured front.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use renderer::analytic::{ExactCamera, ExactHit, ExactSolid, Shape, compare_hits, exact_hits};
use renderer::gpu::{GpuContext, OffscreenRenderer};
use renderer::{
    Backend, Camera, FrameSettings, FrameUniforms, Light, MapPrecision, Params, Quality, RenderMaps,
    Renderer, Stepping,
};

/// `revbump bench accuracy` arguments.
#[derive(Args, Debug)]
pub struct AccuracyArgs {
    /// A one-minute run: one shape, one camera, fewer points per sweep.
    #[arg(long)]
    quick: bool,
    /// Where to write `accuracy.md` and `accuracy.csv`.
    #[arg(long, value_name = "DIR", default_value = "docs")]
    out: PathBuf,
    /// Where full runs write the measured presets the editor embeds.
    #[arg(long, value_name = "FILE", default_value = "crates/renderer/src/quality_presets.json")]
    presets: PathBuf,
}

/// Image size of the error measurements.
const ERROR_IMAGE: [u32; 2] = [320, 240];
/// Image size of the cost measurements.
const COST_IMAGE: [u32; 2] = [800, 600];

/// One point of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Config {
    variant: (&'static str, Params),
    map_side: u32,
    quality: Quality,
}

/// What one configuration measured, over all scenes.
#[derive(Clone, Copy, Debug, Default)]
struct Measured {
    mismatch_percent: f64,
    position_median_texels: f64,
    position_p99_texels: f64,
    normal_median_degrees: f64,
    normal_p99_degrees: f64,
    steps_per_pixel: f64,
    frame_ms: f64,
}

fn variants() -> [(&'static str, Params); 4] {
    [
        ("revolution", Params::default()),
        ("extended", Params { extension: 0.06, ..Params::default() }),
        ("beveled", Params { bevel: 0.35, ..Params::default() }),
        ("chamfered", Params { bevel: 0.8, chamfer: Some(0.12), ..Params::default() }),
    ]
}

fn base() -> Config {
    Config { variant: variants()[0], map_side: 512, quality: Quality::default() }
}

/// A shape seen by one camera.
struct Scene {
    shape: Shape,
    camera: Camera,
}

/// Scene, map side, precision and variant name of a bake.
type MapsKey = (usize, u32, MapPrecision, &'static str);
/// Scene, map side and variant name of an exact reference.
type ExactKey = (usize, u32, &'static str);

/// Caches: rasterized profiles, maps, exact hits.
struct Bench {
    scenes: Vec<Scene>,
    gpu: Option<(GpuContext, OffscreenRenderer)>,
    cpu: Renderer,
    // Shared, not copied: a 4096² float map is 268 MB, and every configuration reads them.
    profiles: Vec<((usize, u32), Arc<profile_painter::Profile>)>,
    maps: Vec<(MapsKey, Arc<RenderMaps>)>,
    exact: Vec<(ExactKey, Arc<Vec<Option<ExactHit>>>)>,
}

impl Bench {
    fn profile(&mut self, scene: usize, side: u32) -> Arc<profile_painter::Profile> {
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

    fn maps(&mut self, scene: usize, config: &Config) -> anyhow::Result<Arc<RenderMaps>> {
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

    fn exact(&mut self, scene: usize, config: &Config) -> anyhow::Result<Arc<Vec<Option<ExactHit>>>> {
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

    fn settings(&self, scene: usize, config: &Config, size: [u32; 2], write_misses: bool) -> FrameSettings {
        FrameSettings {
            params: config.variant.1,
            camera: self.scenes[scene].camera,
            light: Light::default(),
            quality: config.quality,
            size,
            write_misses,
        }
    }

    fn render_aov(&mut self, maps: &RenderMaps, settings: &FrameSettings) -> anyhow::Result<Vec<[f32; 8]>> {
        if let Some((context, renderer)) = &self.gpu {
            let shape_box = maps.shape_box(&settings.params);
            let frame = FrameUniforms::new(maps, &shape_box, settings);
            return Ok(renderer.render(context, maps, &frame, &shape_box)?.aov);
        }
        Ok(self.cpu.render(maps, settings, Backend::Cpu).image.aov)
    }

    fn frame_ms(&mut self, maps: &RenderMaps, settings: &FrameSettings) -> anyhow::Result<f64> {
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

    fn measure(&mut self, config: &Config) -> anyhow::Result<Measured> {
        let mut measured = Measured::default();
        let (mut mismatches, mut object, mut steps, mut covered) = (0usize, 0usize, 0.0f64, 0usize);
        for scene in 0..self.scenes.len() {
            let maps = self.maps(scene, config)?;
            let exact = self.exact(scene, config)?;
            let aov = self.render_aov(&maps, &self.settings(scene, config, ERROR_IMAGE, true))?;
            let agreement = compare_hits(&aov, &exact, 1.0 / config.map_side as f64);
            mismatches += agreement.mask_mismatches;
            object += agreement.object_pixels;
            for a in aov.iter().filter(|a| a[7] >= 1.0) {
                steps += a[7] as f64;
                covered += 1;
            }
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

/// The sweeps: name and configurations.
fn sweeps(quick: bool) -> Vec<(&'static str, Vec<Config>)> {
    let base = base();
    let with = |quality: Quality| Config { quality, ..base };
    let iterations: &[u32] = if quick { &[8, 32, 128] } else { &[4, 8, 16, 32, 64, 128, 256] };
    let refinements: &[u32] = if quick { &[0, 8] } else { &[0, 1, 2, 4, 8, 16] };
    let sides: &[u32] = if quick { &[128, 512] } else { &[128, 256, 512, 1024, 2048, 4096] };
    let mut list = Vec::new();
    // Stepping matters where the bevel makes |∇f| exceed 1: swept on the chamfered variant.
    let chamfered = Config { variant: variants()[3], ..base };
    let mut stepping = Vec::new();
    for s in [Stepping::Safe, Stepping::Paper] {
        for &n in iterations {
            stepping.push(Config {
                quality: Quality { iterations: n, stepping: s, ..base.quality },
                ..chamfered
            });
        }
    }
    // The paper's fixed budget: 20 march steps and 10 bisection steps.
    let paper = Quality { iterations: 20, refinement: 10, stepping: Stepping::Paper, ..base.quality };
    stepping.push(Config { quality: paper, ..chamfered });
    for &m in refinements {
        stepping
            .push(Config { quality: Quality { iterations: 32, refinement: m, ..base.quality }, ..chamfered });
    }
    list.push(("iterations × stepping (chamfered b = 0.8, c = 0.12)", stepping));
    list.push((
        "refinement steps",
        refinements.iter().map(|&m| with(Quality { refinement: m, ..base.quality })).collect(),
    ));
    list.push((
        "map precision",
        [MapPrecision::Rgba8, MapPrecision::Half, MapPrecision::Float]
            .iter()
            .map(|&p| with(Quality { precision: p, ..base.quality }))
            .collect(),
    ));
    list.push(("map size", sides.iter().map(|&side| Config { map_side: side, ..base }).collect()));
    list.push(("variant", variants().into_iter().map(|variant| Config { variant, ..base }).collect()));
    let grid_iterations: &[u32] = if quick { &[16, 64] } else { &[8, 16, 32, 64, 128] };
    let grid_refinements: &[u32] = if quick { &[2, 8] } else { &[0, 2, 4, 8, 16] };
    let mut grid = Vec::new();
    for &n in grid_iterations {
        for &m in grid_refinements {
            grid.push(with(Quality { iterations: n, refinement: m, ..base.quality }));
        }
    }
    list.push(("preset grid (safe, float, 512²)", grid));
    list
}

fn stepping_name(stepping: Stepping) -> &'static str {
    match stepping {
        Stepping::Safe => "safe",
        Stepping::Paper => "paper",
    }
}

fn precision_name(precision: MapPrecision) -> &'static str {
    match precision {
        MapPrecision::Rgba8 => "rgba8",
        MapPrecision::Float => "float",
        MapPrecision::Half => "half",
    }
}

/// The Balanced bar of the issue: mismatch < 0.5 %, position median < 0.1 and p99 < 1 texel,
/// normal median < 1°.
fn meets_balanced(m: &Measured) -> bool {
    m.mismatch_percent < 0.5
        && m.position_median_texels < 0.1
        && m.position_p99_texels < 1.0
        && m.normal_median_degrees < 1.0
}

/// Draft, for a fast preview: mismatch < 5 %, position median < 0.5 texel.
fn meets_draft(m: &Measured) -> bool {
    m.mismatch_percent < 5.0 && m.position_median_texels < 0.5
}

/// Runs `revbump bench accuracy`.
pub fn bench_accuracy(args: &AccuracyArgs) -> anyhow::Result<()> {
    let shapes = Shape::all(1.0);
    let chosen: Vec<(&str, Shape)> =
        if args.quick { vec![shapes[0]] } else { vec![shapes[0], shapes[2], shapes[3]] };
    // Cameras framed on the 512² bake of each shape, the same for every map size.
    let mut scenes = Vec::new();
    for (_, shape) in &chosen {
        let profile = shape.rasterize(512, 512, 16);
        let maps =
            RenderMaps::bake(&profile, None, &Params::default(), MapPrecision::Float).context("empty")?;
        let shape_box = maps.shape_box(&Params::default());
        let (y_min, y_max) = (shape_box.min.y, shape_box.max.y);
        scenes.push(Scene { shape: *shape, camera: Camera::framing(shape_box.max.x, y_min, y_max) });
        if !args.quick {
            let radius = shape_box.cell_radius;
            let distance = 3.5 * radius.max(y_max - y_min);
            let camera = Camera {
                eye: [0.3 * radius, y_max, distance],
                target: [0.0, y_max, 0.0],
                fovy_degrees: 35.0,
            };
            scenes.push(Scene { shape: *shape, camera });
        }
    }
    let gpu = match GpuContext::new() {
        Ok(context) => {
            let renderer = OffscreenRenderer::new(&context)?;
            Some((context, renderer))
        }
        Err(error) => {
            eprintln!("revbump: no GPU adapter ({error}); measuring on the CPU twin");
            None
        }
    };
    let adapter = gpu.as_ref().map_or("CPU twin (no adapter)".to_owned(), |(c, _)| c.describe());
    let mut bench =
        Bench { scenes, gpu, cpu: Renderer::new(), profiles: vec![], maps: vec![], exact: vec![] };

    let sweeps = sweeps(args.quick);
    let total: usize = sweeps.iter().map(|(_, configs)| configs.len()).sum();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} ({elapsed})").expect("a valid template"),
    );
    let started = Instant::now();
    let mut results: Vec<(&str, Config, Measured)> = Vec::new();
    for (sweep, configs) in &sweeps {
        for config in configs {
            bar.set_message(sweep.to_string());
            let measured = bench.measure(config)?;
            results.push((sweep, *config, measured));
            bar.inc(1);
        }
    }
    bar.finish_and_clear();

    std::fs::create_dir_all(args.out.join("images"))
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let charts = match &bench.gpu {
        Some((context, _)) => charts(context, &results)?,
        None => Vec::new(),
    };
    let csv = csv(&results);
    let chart_names: Vec<&str> = charts.iter().map(|(name, _)| *name).collect();
    let report =
        report(&results, &chosen, &adapter, args.quick, started.elapsed().as_secs_f64(), &chart_names);
    let csv_path = args.out.join("accuracy.csv");
    let md_path = args.out.join("accuracy.md");
    let chart_paths: Vec<PathBuf> =
        charts.iter().map(|(name, _)| args.out.join("images").join(name)).collect();
    let mut files: Vec<(&std::path::Path, &[u8])> =
        vec![(&csv_path, csv.as_bytes()), (&md_path, report.as_bytes())];
    for (path, (_, png)) in chart_paths.iter().zip(&charts) {
        files.push((path, png));
    }
    projects::write_files_atomically(&files)
        .with_context(|| format!("cannot write into {}", args.out.display()))?;
    if !args.quick {
        let json = presets_json(&pick_presets(&results));
        projects::write_files_atomically(&[(&args.presets, json.as_bytes())])
            .with_context(|| format!("cannot write {}", args.presets.display()))?;
        println!("wrote {}", args.presets.display());
    }
    println!("{report}");
    println!("wrote {} and {}", md_path.display(), csv_path.display());
    Ok(())
}

/// Draft, Balanced and Exact from the preset grid's measurements (those that exist).
fn pick_presets(results: &[(&str, Config, Measured)]) -> Vec<(&'static str, Config, Measured)> {
    let grid: Vec<&(&str, Config, Measured)> =
        results.iter().filter(|(s, _, _)| s.starts_with("preset grid")).collect();
    let cheapest = |ok: &dyn Fn(&Measured) -> bool| {
        // Cost is steps per pixel: it does not vary from run to run as frame times do here.
        grid.iter()
            .filter(|(_, _, m)| ok(m))
            .min_by(|a, b| a.2.steps_per_pixel.total_cmp(&b.2.steps_per_pixel))
            .copied()
    };
    // Exact: the lowest mismatch, then the lowest position p99, then median.
    let exact = grid.iter().copied().min_by(|a, b| {
        (a.2.mismatch_percent, a.2.position_p99_texels, a.2.position_median_texels)
            .partial_cmp(&(b.2.mismatch_percent, b.2.position_p99_texels, b.2.position_median_texels))
            .expect("finite")
    });
    [("Draft", cheapest(&meets_draft)), ("Balanced", cheapest(&meets_balanced)), ("Exact", exact)]
        .into_iter()
        .filter_map(|(name, pick)| pick.map(|(_, c, m)| (name, *c, *m)))
        .collect()
}

/// The presets as the JSON the renderer embeds (`renderer::presets`).
fn presets_json(presets: &[(&str, Config, Measured)]) -> String {
    let entries: Vec<serde_json::Value> = presets
        .iter()
        .map(|(name, c, m)| {
            serde_json::json!({
                "name": name,
                "quality": c.quality,
                "map_side": c.map_side,
                "mismatch_percent": m.mismatch_percent,
                "position_median_texels": m.position_median_texels,
                "position_p99_texels": m.position_p99_texels,
                "normal_median_degrees": m.normal_median_degrees,
                "steps_per_pixel": m.steps_per_pixel,
                "frame_ms": m.frame_ms,
            })
        })
        .collect();
    serde_json::to_string_pretty(&entries).expect("JSON") + "\n"
}

fn csv(results: &[(&str, Config, Measured)]) -> String {
    let mut out = String::from(
        "sweep,variant,map_side,precision,stepping,iterations,refinement,mismatch_percent,position_median_texels,position_p99_texels,normal_median_degrees,normal_p99_degrees,steps_per_pixel,frame_ms\n",
    );
    for (sweep, c, m) in results {
        let _ = writeln!(
            out,
            "{sweep},{},{},{},{},{},{},{:.4},{:.5},{:.4},{:.4},{:.3},{:.2},{:.3}",
            c.variant.0,
            c.map_side,
            precision_name(c.quality.precision),
            stepping_name(c.quality.stepping),
            c.quality.iterations,
            c.quality.refinement,
            m.mismatch_percent,
            m.position_median_texels,
            m.position_p99_texels,
            m.normal_median_degrees,
            m.normal_p99_degrees,
            m.steps_per_pixel,
            m.frame_ms
        );
    }
    out
}

fn row(c: &Config, m: &Measured) -> String {
    format!(
        "| {} | {}² | {} | {} | {} | {} | {:.3} % | {:.4} | {:.3} | {:.3} | {:.2} | {:.1} | {:.2} |",
        c.variant.0,
        c.map_side,
        precision_name(c.quality.precision),
        stepping_name(c.quality.stepping),
        c.quality.iterations,
        c.quality.refinement,
        m.mismatch_percent,
        m.position_median_texels,
        m.position_p99_texels,
        m.normal_median_degrees,
        m.normal_p99_degrees,
        m.steps_per_pixel,
        m.frame_ms
    )
}

const HEADER: &str = "| variant | map | precision | stepping | iterations | refinement | mismatch | pos median (texel) | pos p99 (texel) | normal median (°) | normal p99 (°) | steps/px | frame ms |\n|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|";

/// The charts: (file name, PNG bytes).
fn charts(
    context: &GpuContext,
    results: &[(&str, Config, Measured)],
) -> anyhow::Result<Vec<(&'static str, Vec<u8>)>> {
    use egui_plot::{Legend, Line, Plot, Points, Text};
    let size = [760, 420];
    let palette = [
        egui::Color32::from_rgb(31, 119, 180),
        egui::Color32::from_rgb(255, 127, 14),
        egui::Color32::from_rgb(44, 160, 44),
        egui::Color32::from_rgb(214, 39, 40),
        egui::Color32::from_rgb(148, 103, 189),
    ];
    let in_sweep = |prefix: &str| -> Vec<(Config, Measured)> {
        results.iter().filter(|(s, _, _)| s.starts_with(prefix)).map(|(_, c, m)| (*c, *m)).collect()
    };
    let grid = in_sweep("preset grid");
    let presets = pick_presets(results);
    let front = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label("Preset grid (revolution, float, 512²): mismatch against steps per pixel, one line per refinement count, points = 8 … 128 iterations");
        Plot::new("front")
            .legend(Legend::default())
            .x_axis_label("mean steps per pixel")
            .y_axis_label("hit-mask mismatch, % (log10)")
            .show(ui, |plot| {
                let mut refinements: Vec<u32> = grid.iter().map(|(c, _)| c.quality.refinement).collect();
                refinements.sort();
                refinements.dedup();
                for (k, m) in refinements.into_iter().enumerate() {
                    let colour = palette[k % palette.len()];
                    let points: Vec<[f64; 2]> = grid
                        .iter()
                        .filter(|(c, _)| c.quality.refinement == m)
                        .map(|(_, r)| [r.steps_per_pixel, r.mismatch_percent.max(1e-3).log10()])
                        .collect();
                    plot.line(Line::new(format!("{m} refinement steps"), points.clone()).color(colour));
                    plot.points(
                        Points::new(format!("{m} refinement steps"), points).radius(3.0).color(colour),
                    );
                }
                for (name, _, r) in &presets {
                    let at = [r.steps_per_pixel, r.mismatch_percent.max(1e-3).log10()];
                    plot.text(
                        Text::new("", at.into(), format!("  {name}")).anchor(egui::Align2::LEFT_BOTTOM),
                    );
                }
            });
    })?;
    let stepping = in_sweep("iterations × stepping");
    let steps = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label("Chamfered (b = 0.8, c = 0.12), 8 refinement steps: mismatch against march iterations, safe and paper stepping");
        Plot::new("stepping")
            .legend(Legend::default())
            .x_axis_label("log2 iterations")
            .y_axis_label("hit-mask mismatch, %")
            .show(ui, |plot| {
                for (k, stepping_kind) in [Stepping::Safe, Stepping::Paper].into_iter().enumerate() {
                    let colour = palette[k];
                    let points: Vec<[f64; 2]> = stepping
                        .iter()
                        .filter(|(c, _)| c.quality.stepping == stepping_kind && c.quality.refinement == 8)
                        .map(|(c, r)| [(c.quality.iterations as f64).log2(), r.mismatch_percent])
                        .collect();
                    let name = format!("{} stepping", stepping_name(stepping_kind));
                    plot.line(Line::new(name.clone(), points.clone()).color(colour));
                    plot.points(Points::new(name, points).radius(3.0).color(colour));
                }
            });
    })?;
    let sizes = in_sweep("map size");
    let map = crate::chart_png::ui_to_png(context, size, |ui| {
        ui.label(
            "Map size (revolution, float, 128 + 8 steps): hit-position error in 1/1000 of the profile width",
        );
        Plot::new("map size")
            .legend(Legend::default())
            .x_axis_label("log2 map side")
            .y_axis_label("position error, 1/1000 width")
            .show(ui, |plot| {
                let to_units = |texels: f64, side: u32| 1000.0 * texels / side as f64;
                let median: Vec<[f64; 2]> = sizes
                    .iter()
                    .map(|(c, r)| {
                        [(c.map_side as f64).log2(), to_units(r.position_median_texels, c.map_side)]
                    })
                    .collect();
                let p99: Vec<[f64; 2]> = sizes
                    .iter()
                    .map(|(c, r)| [(c.map_side as f64).log2(), to_units(r.position_p99_texels, c.map_side)])
                    .collect();
                plot.line(Line::new("median", median.clone()).color(palette[0]));
                plot.points(Points::new("median", median).radius(3.0).color(palette[0]));
                plot.line(Line::new("99th percentile", p99.clone()).color(palette[1]));
                plot.points(Points::new("99th percentile", p99).radius(3.0).color(palette[1]));
            });
    })?;
    Ok(vec![("accuracy_front.png", front), ("accuracy_stepping.png", steps), ("accuracy_map_size.png", map)])
}

fn report(
    results: &[(&str, Config, Measured)],
    shapes: &[(&str, Shape)],
    adapter: &str,
    quick: bool,
    seconds: f64,
    charts: &[&str],
) -> String {
    let mut out = String::new();
    let names: Vec<&str> = shapes.iter().map(|(n, _)| *n).collect();
    let _ = writeln!(out, "# Accuracy and cost of the quality settings\n");
    let _ = writeln!(
        out,
        "Regenerate with `cargo run --release -p editor -- bench accuracy`{}. Measured against exact\n\
         intersections (`renderer::analytic`, f64) of the analytic profiles {} rasterized at each map\n\
         size, seen by {} camera(s) per shape at {}×{}; errors are the worst over those scenes (mismatch:\n\
         all mismatching pixels over all object pixels), positions in texels of the map used. Cost: median\n\
         frame time at {}×{} on {adapter}, steps per pixel over the pixels the shape box covers. Run took\n\
         {seconds:.0} s.\n",
        if quick { " (this was a `--quick` run)" } else { "" },
        names.join(", "),
        if quick { 1 } else { 2 },
        ERROR_IMAGE[0],
        ERROR_IMAGE[1],
        COST_IMAGE[0],
        COST_IMAGE[1],
    );
    if charts.is_empty() {
        let _ = writeln!(out, "(No charts: they are drawn on the GPU adapter, and this run had none.)\n");
    }
    for chart in charts {
        let _ = writeln!(out, "![{chart}](images/{chart})\n");
    }
    let mut sweep_names: Vec<&str> = results.iter().map(|(s, _, _)| *s).collect();
    sweep_names.dedup();
    for sweep in &sweep_names {
        let _ = writeln!(out, "## {sweep}\n");
        if *sweep == "map size" {
            let _ = writeln!(
                out,
                "The test profiles are rasterized with (8192 / side)² anti-aliasing samples per texel, 2 to 16 a side: at 2048² and 4096² only 4 and 2, so part of the larger errors there (in those maps' smaller texels) is the input's coarser anti-aliasing; the two causes are not separated yet.\n"
            );
        }
        let _ = writeln!(out, "{HEADER}");
        for (_, c, m) in results.iter().filter(|(s, _, _)| s == sweep) {
            let _ = writeln!(out, "{}", row(c, m));
        }
        out.push('\n');
    }

    let (columns, rule) = HEADER.split_once('\n').expect("two lines");
    let _ = writeln!(
        out,
        "## Presets\n\nChosen from the preset grid, cost measured in steps per pixel (frame times on this shared machine vary by ±30 % between runs): *Draft* is the cheapest point with mismatch < 5 % and position median < 0.5 texel; *Balanced* the cheapest meeting mismatch < 0.5 %, position median < 0.1 and p99 < 1 texel, normal median < 1°; *Exact* the point with the lowest mismatch, then the lowest position p99, then median.\n\n| preset {columns}\n|---{rule}"
    );
    let presets = pick_presets(results);
    for name in ["Draft", "Balanced", "Exact"] {
        match presets.iter().find(|(n, _, _)| *n == name) {
            Some((_, c, m)) => {
                let _ = writeln!(out, "| **{name}** {}", row(c, m));
            }
            None => {
                let _ = writeln!(out, "| **{name}** | no point of the grid qualifies |");
            }
        }
    }

    let _ = writeln!(
        out,
        "\nThe editor shows these presets with their measured error and cost (`crates/renderer/src/quality_presets.json`, written by full runs of this command)."
    );

    // Safe stepping against the paper's fixed 20 + 10.
    let paper = results.iter().find(|(_, c, _)| {
        c.quality.stepping == Stepping::Paper && c.quality.iterations == 20 && c.quality.refinement == 10
    });
    if let Some((_, _, paper)) = paper {
        // Equal or lower error: no more mismatch, and position and normal medians within 10 %
        // (or 0.002 texel, 0.02°) of the paper's — the medians move by that much between
        // budgets that hit the same pixels.
        let no_worse = |m: &Measured| {
            m.mismatch_percent <= paper.mismatch_percent
                && m.position_median_texels
                    <= (paper.position_median_texels * 1.1).max(paper.position_median_texels + 0.002)
                && m.normal_median_degrees
                    <= (paper.normal_median_degrees * 1.1).max(paper.normal_median_degrees + 0.02)
        };
        let safe = results
            .iter()
            .filter(|(_, c, m)| {
                c.quality.stepping == Stepping::Safe && c.variant.0 == "chamfered" && no_worse(m)
            })
            .min_by(|a, b| a.2.steps_per_pixel.total_cmp(&b.2.steps_per_pixel));
        let _ =
            writeln!(out, "\n## Safe stepping against the paper's fixed 20 + 10 steps (chamfered variant)\n");
        match safe {
            Some((_, c, m)) => {
                let fixed = 30.0;
                let _ = writeln!(
                    out,
                    "The paper marches a fixed 20 steps and bisects 10 times: {fixed:.0} steps per pixel. Its stepping with that budget (here with an early exit once converged, which changes no result) errs by: mismatch {:.3} %, position median {:.4} texel, {:.1} steps/px spent. The cheapest safe-stepping point with equal or lower error: {} iterations + {} refinement steps, mismatch {:.3} %, position median {:.4} texel, **{:.1} steps/px = {:.2} × the paper's fixed {fixed:.0}** (goal ≤ 0.5: {}); against the early-exit count of the paper's stepping it is {:.2} ×.",
                    paper.mismatch_percent,
                    paper.position_median_texels,
                    paper.steps_per_pixel,
                    c.quality.iterations,
                    c.quality.refinement,
                    m.mismatch_percent,
                    m.position_median_texels,
                    m.steps_per_pixel,
                    m.steps_per_pixel / fixed,
                    if m.steps_per_pixel <= 0.5 * fixed { "met" } else { "not met" },
                    m.steps_per_pixel / paper.steps_per_pixel
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "No safe-stepping point measured here has equal or lower error than the paper's 20 + 10 on all three measures."
                );
            }
        }
    }
    out
}
