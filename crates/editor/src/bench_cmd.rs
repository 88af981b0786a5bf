//! `revbump bench render`: frame cost of the ray march per variant and image size, through
//! the shape box and through the hull, side by side in the same run with the fill-rate floor
//! (the box, same targets, trivial fragment shader, same adapter), and the paper's stepping
//! against safe stepping (error and cost).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use clap::{Args, Subcommand};
use renderer::gpu::{GpuContext, OffscreenRenderer};
use renderer::{
    Backend, FrameSettings, FrameUniforms, Params, Quality, RenderImage, RenderMaps, Renderer, Stepping,
};

/// `revbump bench` arguments.
#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchWhat,
}

#[derive(Subcommand, Debug)]
enum BenchWhat {
    /// Ray-march frame time per variant at 800×600 and 1366×706 against the fill-rate floor,
    /// and paper vs safe stepping.
    Render {
        /// The project (default: the built-in example).
        #[arg(value_name = "PROJECT")]
        project: Option<PathBuf>,
        /// Timed frames per measurement (the median is reported).
        #[arg(long, default_value_t = 9)]
        frames: u32,
    },
    /// The ray-marched shape box against the equivalent lathe mesh at 1, 100 and 10 000 copies.
    Mesh {
        /// Timed frames per measurement (the median is reported).
        #[arg(long, default_value_t = 9)]
        frames: u32,
    },
    /// Error against exact intersections and cost of every quality setting, with presets;
    /// writes docs/accuracy.md and docs/accuracy.csv.
    Accuracy(crate::bench_accuracy::AccuracyArgs),
    /// Edit → preview latency: one brush-stroke step applied to the profile, the shape map
    /// patched (the editor's live path) or re-baked whole (the baseline), and the change
    /// uploaded to the GPU, at 512² to 4096².
    Edit {
        /// Stroke steps timed per size.
        #[arg(long, default_value_t = 40)]
        steps: u32,
    },
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// The four variant presets with the example's bump, named with their parameters.
fn variants() -> [(String, Params); 4] {
    let base = Params { bump: 0.01, ..Params::default() };
    renderer::presets::VARIANT_PRESETS.map(|preset| (preset.label(), preset.params(base)))
}

/// All the steps of a render's rays, and their mean over its hits.
fn step_totals(image: &RenderImage) -> (f64, f64) {
    let total = image.aov.iter().map(|a| a[7] as f64).sum();
    let (hit_sum, hits) = image
        .aov
        .iter()
        .filter(|a| a[0] != 0.0)
        .fold((0.0, 0usize), |(sum, n), a| (sum + a[7] as f64, n + 1));
    (total, hit_sum / hits.max(1) as f64)
}

/// Runs `revbump bench`.
pub fn bench(args: &BenchArgs) -> anyhow::Result<()> {
    match &args.what {
        BenchWhat::Render { project, frames } => bench_render(project.as_deref(), *frames),
        BenchWhat::Edit { steps } => bench_edit((*steps).max(2)),
        BenchWhat::Accuracy(args) => crate::bench_accuracy::bench_accuracy(args),
        BenchWhat::Mesh { frames } => crate::bench_mesh::bench_mesh((*frames).max(1)),
    }
}

fn percentile(sorted: &[f64], fraction: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * fraction).round() as usize]
}

/// One way of turning a stroke step into a preview.
#[derive(Clone, Copy, PartialEq)]
enum PreviewPath {
    /// The editor's: a band-clamped patch around the step, uploaded as a sub-rectangle.
    LivePatch,
    /// The baseline: the whole exact shape map re-baked and uploaded.
    FullBake,
}

/// Edit → preview latency, the editor's loop without the window: a stroke step on the canvas
/// (with undo tiles), the changed pixels sent to the editor's own bake thread
/// ([`BakeWorker`](crate::app::bake_worker::BakeWorker), which patches its live maps as it
/// does for the window), the patch applied to the UI's copy of the maps, and the changed
/// texels written into the GPU texture with the queue waited on. The baseline re-bakes the
/// whole map per step instead. Both paths run on the same stroke, side by side, in one run.
/// The editor's viewport panel at the default window size, pixels.
const VIEWPORT: [u32; 2] = [553, 734];

fn bench_edit(steps: u32) -> anyhow::Result<()> {
    use crate::app::bake_worker::{BakeJob, BakeWorker, Baked, ProfileUpdate};
    use crate::app::preview;
    use profile_painter::{Brush, Canvas, DirtyRect, PaintMode};
    use renderer::MapPrecision;
    use renderer::gpu::{FrameResources, ViewportPipeline};
    use renderer::gpu_preview::ScaledViewport;

    let context = GpuContext::new().context("the edit benchmark needs a GPU adapter")?;
    let pipeline = ViewportPipeline::new(&context.device, wgpu::TextureFormat::Rgba8Unorm);
    let mut target = ScaledViewport::new(&context.device, wgpu::TextureFormat::Rgba8Unorm);
    println!("adapter: {}", context.describe());
    println!(
        "one step = stroke segment + changed pixels to the bake thread + bake + texture upload (queue waited on), then the viewport's frame ({} × {} panel, the example's camera, default quality) at the editor's preview size and at full size; {steps} steps per size; revolution variant, float maps; the last column: the full frame on the exact map before the stroke (read unclamped: median of 3)\n",
        VIEWPORT[0], VIEWPORT[1]
    );
    println!(
        "| size | path | stroke ms (median) | bake ms (median) | upload ms (median) | GPU-free + upload p50 ms | p95 ms | first step ms | + preview frame p95 ms (size at the end) | + full frame p95 ms | full frame before the stroke ms |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    // The viewport's frame at `size`: uniforms for that size, marched into a texture, waited on.
    let render = |gpu: &FrameResources, maps: &RenderMaps, size: [u32; 2], target: &mut ScaledViewport| {
        let shape_box = maps.shape_box(&Params::default());
        let settings = FrameSettings {
            params: Params::default(),
            camera: projects::Project::example().camera,
            light: Default::default(),
            material: Default::default(),
            quality: Quality::default(),
            size,
            write_misses: false,
        };
        gpu.update(&context.queue, &FrameUniforms::new(maps, &shape_box, &settings), &shape_box);
        let started = Instant::now();
        let mut encoder = context.device.create_command_encoder(&Default::default());
        target.render(&context.device, &mut encoder, &pipeline, gpu, size);
        context.queue.submit([encoder.finish()]);
        context
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| anyhow::anyhow!("waiting for the GPU failed: {e}"))?;
        anyhow::Ok(started.elapsed().as_secs_f64() * 1e3)
    };
    let params = Params::default();
    for side in [512u32, 1024, 2048, 4096] {
        for path in [PreviewPath::LivePatch, PreviewPath::FullBake] {
            if path == PreviewPath::FullBake && side > 2048 {
                continue; // the baseline at 4096² takes seconds per step
            }
            let profile = profile_painter::demo::vase(side, side).context("the demo profile")?;
            let mut canvas = Canvas::new(profile);
            // The editor's bake thread, started on the whole profile as the editor starts it.
            let worker = BakeWorker::start(|| {}, None);
            let job = |generation, profile, changed, live| BakeJob {
                generation,
                profile,
                changed,
                live,
                height_map: None,
                params,
                precision: MapPrecision::Float,
                overlay: crate::app::Overlay::None,
            };
            worker.request(job(1, ProfileUpdate::Whole(canvas.profile().clone()), DirtyRect::EMPTY, false));
            let mut ui_maps = match worker.wait_for(1).map(|result| result.baked) {
                Some(Baked::Full { maps: Some(maps), .. }) => maps,
                _ => anyhow::bail!("the bake thread did not bake the demo profile"),
            };
            let mut worker_profile = Some(canvas.profile().clone());
            let shape_box = ui_maps.shape_box(&params);
            let settings = FrameSettings {
                params,
                camera: renderer::Camera::framing(1.0, 0.0, 1.0),
                light: Default::default(),
                material: Default::default(),
                quality: Quality::default(),
                size: [64, 64],
                write_misses: false,
            };
            let frame = FrameUniforms::new(&ui_maps, &shape_box, &settings);
            let mut gpu = FrameResources::new(&context, &pipeline.layout, &ui_maps, &frame, &shape_box)?;
            // The editor's preview scale: from a measured full frame as the frame meter gives
            // it, then following each step's time as the viewport follows its frames' times.
            let mut full_frame: Vec<f64> =
                (0..3).map(|_| render(&gpu, &ui_maps, VIEWPORT, &mut target)).collect::<Result<_, _>>()?;
            let exact_frame_ms = median(&mut full_frame);
            let mut preview_scale = preview::DynamicScale::start(VIEWPORT, Some((exact_frame_ms, VIEWPORT)));
            let mut preview_size = VIEWPORT;
            let brush = Brush { radius: side as f32 / 64.0, ..Brush::default() };
            let scale = side as f32;
            canvas.begin_stroke(brush, PaintMode::Paint, [0.55 * scale, 0.2 * scale]);
            let (mut stroke, mut bake, mut upload, mut total) = (vec![], vec![], vec![], vec![]);
            let (mut with_preview, mut with_full) = (vec![], vec![]);
            for step in 0..steps {
                let t = step as f32 / steps as f32;
                let started = Instant::now();
                let changed = canvas.stroke_to([(0.55 + 0.2 * t) * scale, (0.2 + 0.6 * t) * scale]);
                // What the UI sends the bake thread: the changed pixels only.
                let update = ProfileUpdate::region(canvas.profile(), changed);
                let stroked = Instant::now();
                let dirty = match path {
                    PreviewPath::LivePatch => {
                        let generation = 2 + step as u64;
                        worker.request(job(generation, update, changed, true));
                        let result = worker.wait_for(generation).context("the bake thread stopped")?;
                        // As the editor takes a result in (`EditorApp::receive`).
                        match result.baked {
                            Baked::Patch(patch) => {
                                std::sync::Arc::make_mut(&mut ui_maps).apply_patch(&patch);
                                Some(patch.rect)
                            }
                            Baked::Full { maps: Some(maps), .. } => {
                                ui_maps = maps;
                                None
                            }
                            _ => anyhow::bail!("the bake thread returned no maps"),
                        }
                    }
                    PreviewPath::FullBake => {
                        update.apply(&mut worker_profile);
                        let snapshot = worker_profile.as_ref().expect("set above");
                        ui_maps = std::sync::Arc::new(
                            RenderMaps::bake(snapshot, None, &params, MapPrecision::Float)
                                .context("the profile is empty")?,
                        );
                        None
                    }
                };
                let baked = Instant::now();
                match dirty {
                    Some(rect) => gpu.write_shape_region(&context.queue, &ui_maps, rect),
                    None => {
                        gpu = FrameResources::new(&context, &pipeline.layout, &ui_maps, &frame, &shape_box)?
                    }
                }
                context.queue.submit([]);
                context
                    .device
                    .poll(wgpu::PollType::wait_indefinitely())
                    .map_err(|e| anyhow::anyhow!("waiting for the GPU failed: {e}"))?;
                let done = Instant::now();
                stroke.push((stroked - started).as_secs_f64() * 1e3);
                bake.push((baked - stroked).as_secs_f64() * 1e3);
                upload.push((done - baked).as_secs_f64() * 1e3);
                let step_ms = (done - started).as_secs_f64() * 1e3;
                total.push(step_ms);
                if path == PreviewPath::LivePatch {
                    preview_size = preview::scaled(VIEWPORT, preview_scale.scale).unwrap_or(VIEWPORT);
                    let previewed = step_ms + render(&gpu, &ui_maps, preview_size, &mut target)?;
                    preview_scale = preview_scale.after_frame(previewed);
                    with_preview.push(previewed);
                    with_full.push(step_ms + render(&gpu, &ui_maps, VIEWPORT, &mut target)?);
                }
            }
            canvas.end_stroke();
            let first_step = total[0];
            total.sort_by(f64::total_cmp);
            with_preview.sort_by(f64::total_cmp);
            with_full.sort_by(f64::total_cmp);
            let frames = match path {
                PreviewPath::LivePatch => format!(
                    "{:.1} ({} × {}) | {:.1} | {exact_frame_ms:.1}",
                    percentile(&with_preview, 0.95),
                    preview_size[0],
                    preview_size[1],
                    percentile(&with_full, 0.95)
                ),
                PreviewPath::FullBake => format!("— | — | {exact_frame_ms:.1}"),
            };
            println!(
                "| {side}² | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {first_step:.1} | {frames} |",
                match path {
                    PreviewPath::LivePatch => "live patch (editor)",
                    PreviewPath::FullBake => "full re-bake (baseline)",
                },
                median(&mut stroke),
                median(&mut bake),
                median(&mut upload),
                percentile(&total, 0.5),
                percentile(&total, 0.95),
            );
        }
    }
    Ok(())
}

fn bench_render(project: Option<&std::path::Path>, frames: u32) -> anyhow::Result<()> {
    let project = match project {
        Some(path) => {
            projects::load(path).with_context(|| format!("cannot open the project {}", path.display()))?
        }
        None => projects::Project::example(),
    };
    let frames = frames.max(1);
    let context = GpuContext::new().context("the render benchmark needs a GPU adapter")?;
    let march = OffscreenRenderer::new(&context)?;
    let floor = OffscreenRenderer::fill_rate_floor(&context)?;
    println!("adapter: {}", context.describe());
    println!(
        "profile {} × {}, default quality ({} iterations, {} refinement steps, safe stepping), median of {frames} frames\n",
        project.profile.width(),
        project.profile.height(),
        Quality::default().iterations,
        Quality::default().refinement
    );
    println!(
        "| size | variant | proxy | fragments | march ms | box floor ms | ratio | steps/px (box fragments) | steps/px (hits) | CPU twin ms |"
    );
    println!("|---|---|---|---:|---:|---:|---:|---:|---:|---:|");
    let mut cpu = Renderer::new();
    for size in [[800u32, 600], [1366, 706]] {
        for (name, params) in variants() {
            let maps = RenderMaps::bake(
                &project.solid_profile(),
                project.solid_height_map().as_deref(),
                &params,
                Default::default(),
            )
            .context("the profile is empty")?;
            let settings = FrameSettings {
                params,
                camera: project.camera,
                light: project.light,
                material: project.material,
                quality: Quality::default(),
                size,
                write_misses: false,
            };
            let hull_box = maps.shape_box(&params);
            let plain_box = hull_box.with_box_proxy();
            let frame = FrameUniforms::new(&maps, &hull_box, &settings);
            let floor_ms = median(&mut floor.time_frames(&context, &maps, &frame, &plain_box, frames)?);
            // Steps are read from a frame that writes misses too (the timed one discards them),
            // without the studio ground, whose depth test would hide misses written at depth 0.
            let light = renderer::Light { ground: false, ..settings.light };
            let counted = FrameUniforms::new(
                &maps,
                &hull_box,
                &FrameSettings { write_misses: true, light, ..settings },
            );
            let box_fragments = renderer::cpu::proxy_pixel_count(&counted, &maps, &plain_box);
            for (proxy, shape_box) in [("box", plain_box), ("hull", hull_box)] {
                let march_ms = median(&mut march.time_frames(&context, &maps, &frame, &shape_box, frames)?);
                let image = march.render(&context, &maps, &counted, &shape_box)?;
                let (steps, hit_steps) = step_totals(&image);
                let fragments = renderer::cpu::proxy_pixel_count(&counted, &maps, &shape_box);
                let steps_over_box = steps / box_fragments.max(1) as f64;
                let started = Instant::now();
                cpu.render_frame(&maps, &frame, &shape_box, Backend::Cpu);
                let cpu_ms = started.elapsed().as_secs_f64() * 1e3;
                println!(
                    "| {}×{} | {name} | {proxy} | {fragments} | {march_ms:.2} | {floor_ms:.2} | {:.1} | {steps_over_box:.1} | {hit_steps:.1} | {cpu_ms:.0} |",
                    size[0],
                    size[1],
                    march_ms / floor_ms
                );
            }
        }
    }

    println!("\nPaper vs safe stepping at 800×600 (reference: safe, 4096 iterations, 32 refinement steps)\n");
    println!(
        "| variant | stepping | mask mismatch | position median (texel) | position max (texel) | march ms | steps/px (hull fragments) |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|");
    let texel = project.profile.texel_size() as f64;
    let [_, _, beveled, chamfered] = variants();
    for (name, params) in
        [beveled, chamfered, ("steep bevel (b = 2)".to_owned(), Params { bevel: 2.0, ..variants()[0].1 })]
    {
        let maps = RenderMaps::bake(
            &project.solid_profile(),
            project.solid_height_map().as_deref(),
            &params,
            Default::default(),
        )
        .context("the profile is empty")?;
        let settings = |quality| FrameSettings {
            params,
            camera: project.camera,
            light: project.light,
            material: project.material,
            quality,
            size: [800, 600],
            write_misses: true,
        };
        let shape_box = maps.shape_box(&params);
        let hull_fragments = renderer::cpu::proxy_pixel_count(
            &FrameUniforms::new(&maps, &shape_box, &settings(Quality::default())),
            &maps,
            &shape_box,
        );
        let reference_quality = Quality { iterations: 4096, refinement: 32, ..Quality::default() };
        let reference = cpu.render(&maps, &settings(reference_quality), Backend::Cpu).image;
        for stepping in [Stepping::Safe, Stepping::Paper] {
            let quality = Quality { stepping, ..Quality::default() };
            let frame = FrameUniforms::new(&maps, &shape_box, &settings(quality));
            let image = march.render(&context, &maps, &frame, &shape_box)?;
            let march_ms = median(&mut march.time_frames(&context, &maps, &frame, &shape_box, frames)?);
            let mut mismatches = 0usize;
            let mut errors = Vec::new();
            for (a, r) in image.aov.iter().zip(&reference.aov) {
                if (a[0] != 0.0) != (r[0] != 0.0) {
                    mismatches += 1;
                } else if a[0] != 0.0 {
                    let d: f64 = (1..4).map(|k| (a[k] as f64 - r[k] as f64).powi(2)).sum::<f64>().sqrt();
                    errors.push(d / texel);
                }
            }
            let max = errors.iter().cloned().fold(0.0, f64::max);
            let median_error = if errors.is_empty() { 0.0 } else { median(&mut errors) };
            println!(
                "| {name} | {stepping:?} | {:.3} % | {median_error:.4} | {max:.2} | {march_ms:.2} | {:.1} |",
                100.0 * mismatches as f64 / reference.hit_count().max(1) as f64,
                step_totals(&image).0 / hull_fragments.max(1) as f64
            );
        }
    }
    Ok(())
}
