//! `revbump bench accuracy`: the speed–accuracy trade measured. Analytic profiles (whose exact
//! intersections `renderer::analytic` computes in f64) are rendered over sweeps of every quality
//! knob — march iterations, refinement steps, stepping, map precision, map size — and the four
//! variants; each configuration's error (hit-mask mismatch, hit-position error in texels of its
//! map, normal error in degrees) and cost (frame milliseconds on the active adapter at 800 × 600,
//! mean steps per pixel) go to a CSV file and a markdown report, and the quality presets are
//! picked from the measured front.
//!
//! Files: `measure.rs` renders and compares one configuration (with caches of profiles, maps and
//! exact hits); `presets.rs` picks the presets from the measurements; `report.rs` writes the CSV
//! file and the markdown report from one column table; `charts.rs` draws the charts.

mod charts;
mod measure;
mod presets;
mod report;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use measure::{Bench, Scene};
use presets::{pick_presets, presets_json};
use renderer::analytic::{ExactCamera, ExactHit, ExactSolid, Shape, compare_hits, exact_hits};
use renderer::gpu::{GpuContext, OffscreenRenderer};
use renderer::{
    Backend, Camera, FrameSettings, FrameUniforms, Light, MapPrecision, Params, Quality, RenderMaps,
    Renderer, Stepping,
};
use report::csv;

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
    renderer::presets::VARIANT_PRESETS.map(|preset| (preset.name, preset.params(Params::default())))
}

fn base() -> Config {
    Config { variant: variants()[0], map_side: 512, quality: Quality::default() }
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
    // Sweep names live as long as the run (one string).
    let name = format!("iterations × stepping ({})", renderer::presets::VARIANT_PRESETS[3].label());
    list.push((&*name.leak(), stepping));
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
        Some((context, _)) => charts::charts(context, &results)?,
        None => Vec::new(),
    };
    let csv = csv(&results);
    let chart_names: Vec<&str> = charts.iter().map(|(name, _)| *name).collect();
    let report = report::report(
        &results,
        &chosen,
        &adapter,
        args.quick,
        started.elapsed().as_secs_f64(),
        &chart_names,
    );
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
