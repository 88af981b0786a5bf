//! `revbump render` (CONTRACT §3): a project to a PNG and, optionally, its AOVs as `.npy`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use renderer::{
    Backend, Camera, FrameSettings, Params, Quality, RenderImage, RenderMaps, RenderOutcome, Renderer,
};

/// `revbump render` arguments.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The project file (.revbump).
    #[arg(value_name = "PROJECT")]
    project: PathBuf,
    /// The PNG to write (RGBA, sRGB).
    #[arg(long, value_name = "IMG.png")]
    out: PathBuf,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "800x600", value_parser = parse_size)]
    size: [u32; 2],
    /// Camera: eye, target (object space) and vertical field of view in degrees.
    #[arg(long, value_name = "ex,ey,ez,tx,ty,tz,fovy", value_parser = parse_camera, allow_hyphen_values = true)]
    camera: Option<Camera>,
    /// Also write the AOVs: .npy, float32, shape (height, width, 8): hit, x, y, z, nx, ny, nz,
    /// steps.
    #[arg(long, value_name = "HITS.npy")]
    aov: Option<PathBuf>,
    /// Where to render; `gpu` falls back to the CPU (saying so on stderr) without an adapter.
    #[arg(long, value_enum, default_value_t = BackendArg::Gpu)]
    backend: BackendArg,
    /// Extension e (object units, ≥ 0).
    #[arg(long = "e", value_name = "E", allow_hyphen_values = true)]
    extension: Option<f32>,
    /// Bevel slope b (≥ 0).
    #[arg(long = "b", value_name = "B", allow_hyphen_values = true)]
    bevel: Option<f32>,
    /// Chamfer depth c (object units, ≥ 0; `inf` for no chamfer limit).
    #[arg(long = "c", value_name = "C", allow_hyphen_values = true)]
    chamfer: Option<f32>,
    /// Bump scale a (object units of relief at H = 1; 0 = none).
    #[arg(long = "a", value_name = "A", allow_hyphen_values = true)]
    bump: Option<f32>,
    /// Copies along X and Z.
    #[arg(long, value_name = "NX,NZ", value_parser = parse_repeat)]
    repeat: Option<[u32; 2]>,
    /// Ray-march iterations per pixel, at most.
    #[arg(long, value_name = "N")]
    iterations: Option<u32>,
    /// Bisection refinement steps after the march.
    #[arg(long, value_name = "M")]
    refine: Option<u32>,
    /// Aim and move the camera (its direction and field of view kept) so that the whole solid
    /// fills the picture, whatever e, b and the repetition do; prints the camera used.
    #[arg(long)]
    fit: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BackendArg {
    Gpu,
    Cpu,
}

/// Largest rendered side, pixels.
pub const MAX_IMAGE_SIDE: u32 = 16_384;

fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("{text:?} is not WxH, e.g. 800x600"))?;
    let parse = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("{text:?} is not WxH, e.g. 800x600"));
    let size = [parse(w)?, parse(h)?];
    if size.iter().any(|&s| s == 0 || s > MAX_IMAGE_SIDE) {
        return Err(format!("each side must be 1 to {MAX_IMAGE_SIDE} pixels, got {text}"));
    }
    Ok(size)
}

fn parse_numbers<const N: usize>(text: &str, what: &str) -> Result<[f32; N], String> {
    let values: Vec<f32> = text
        .split(',')
        .map(|s| s.trim().parse::<f32>().map_err(|_| format!("{s:?} in {what} is not a number")))
        .collect::<Result<_, _>>()?;
    values.try_into().map_err(|values: Vec<f32>| format!("{what} needs {N} numbers, got {}", values.len()))
}

fn parse_camera(text: &str) -> Result<Camera, String> {
    let [ex, ey, ez, tx, ty, tz, fovy] = parse_numbers::<7>(text, "--camera")?;
    let camera = Camera { eye: [ex, ey, ez], target: [tx, ty, tz], fovy_degrees: fovy };
    camera.validate().map_err(|e| e.to_string())?;
    Ok(camera)
}

fn parse_repeat(text: &str) -> Result<[u32; 2], String> {
    let (x, z) = text.split_once(',').ok_or_else(|| format!("{text:?} is not NX,NZ, e.g. 3,2"))?;
    let parse = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("{text:?} is not NX,NZ, e.g. 3,2"));
    Ok([parse(x)?, parse(z)?])
}

fn encode_png(width: u32, height: u32, rgba: &[u8]) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .context("cannot encode the PNG")?;
    Ok(bytes)
}

use image::ImageEncoder as _;

/// The shape and depth maps `revbump render` bakes of `project` for `params` and `quality`,
/// and the bake's milliseconds.
fn bake_maps(
    project: &projects::Project,
    params: &Params,
    quality: &Quality,
) -> anyhow::Result<(RenderMaps, f64)> {
    let started = Instant::now();
    let maps = RenderMaps::bake(
        &project.solid_profile(),
        project.solid_height_map().as_deref(),
        params,
        quality.precision,
    )
    .context("the project's profile has no solid pixel, so there is nothing to render")?;
    Ok((maps, started.elapsed().as_secs_f64() * 1e3))
}

/// One frame of `maps` as `revbump render` makes it (misses written, the project's light), and
/// its milliseconds.
fn render_frame(
    maps: &RenderMaps,
    project: &projects::Project,
    (params, quality): (Params, Quality),
    camera: Camera,
    size: [u32; 2],
    backend: Backend,
) -> (RenderOutcome, f64) {
    let settings = FrameSettings {
        params,
        camera,
        light: project.light,
        material: project.material,
        quality,
        size,
        write_misses: true,
    };
    let started = Instant::now();
    let outcome = Renderer::new().render(maps, &settings, backend);
    (outcome, started.elapsed().as_secs_f64() * 1e3)
}

/// Writes the colour PNG to `out` and, if asked, the AOVs to `aov`, atomically together.
fn write_outputs(image: &RenderImage, out: &Path, aov: Option<&Path>) -> anyhow::Result<()> {
    let png = encode_png(image.width, image.height, image.colour.as_flattened())?;
    let npy = aov.map(|_| image.aov_npy_bytes());
    let mut files: Vec<(&Path, &[u8])> = vec![(out, &png)];
    if let (Some(path), Some(bytes)) = (aov, &npy) {
        files.push((path, bytes));
    }
    projects::write_files_atomically(&files).context("cannot write the output files")
}

/// Renders `project` through `camera` at `size` into the PNG `path` as `revbump render` does
/// with no flags but `--camera` and `--size` (the editor's File → Render image…); returns a
/// one-line summary.
pub fn render_to_png(
    project: &projects::Project,
    camera: Camera,
    size: [u32; 2],
    path: &Path,
) -> anyhow::Result<String> {
    if size.iter().any(|&side| side == 0 || side > MAX_IMAGE_SIDE) {
        anyhow::bail!("each side must be 1 to {MAX_IMAGE_SIDE} pixels, got {} × {}", size[0], size[1]);
    }
    camera.validate().context("invalid camera")?;
    let (maps, _) = bake_maps(project, &project.params, &project.quality)?;
    let variant = (project.params, project.quality);
    let (outcome, _) = render_frame(&maps, project, variant, camera, size, Backend::Gpu);
    write_outputs(&outcome.image, path, None)?;
    Ok(match outcome.adapter {
        Some(adapter) => format!("{} × {} on {adapter}", size[0], size[1]),
        None => format!("{} × {} on the CPU", size[0], size[1]),
    })
}

/// Runs `revbump render`.
pub fn render(args: &RenderArgs) -> anyhow::Result<()> {
    let project = projects::load(&args.project)
        .with_context(|| format!("cannot open the project {}", args.project.display()))?;
    let mut params = project.params;
    let mut quality = project.quality;
    if let Some(e) = args.extension {
        params.extension = e;
    }
    if let Some(b) = args.bevel {
        params.bevel = b;
    }
    if let Some(c) = args.chamfer {
        params.chamfer = if c == f32::INFINITY { None } else { Some(c) };
    }
    if let Some(a) = args.bump {
        params.bump = a;
    }
    if let Some(repeat) = args.repeat {
        params.repeat = repeat;
    }
    if let Some(iterations) = args.iterations {
        quality.iterations = iterations;
    }
    if let Some(refine) = args.refine {
        quality.refinement = refine;
    }
    params.validate().context("invalid parameters")?;
    quality.validate().context("invalid quality settings")?;
    let camera = args.camera.unwrap_or(project.camera);
    check_outputs(&args.out, args.aov.as_deref())?;

    let (maps, bake_ms) = bake_maps(&project, &params, &quality)?;
    if maps.pad_texels < maps.pad_wanted {
        eprintln!(
            "revbump: warning: the solid reaches {} texels beyond the profile but the shape map is capped at {}; beyond it the surface is approximate",
            maps.pad_wanted, maps.pad_texels
        );
    }
    let camera = if args.fit {
        let fitted = camera.fitted(&maps.shape_box(&params), args.size[0] as f32 / args.size[1] as f32);
        let [e, t] = [fitted.eye, fitted.target];
        println!(
            "camera fitted: --camera {},{},{},{},{},{},{}",
            e[0], e[1], e[2], t[0], t[1], t[2], fitted.fovy_degrees
        );
        fitted
    } else {
        camera
    };
    let backend = match args.backend {
        BackendArg::Gpu => Backend::Gpu,
        BackendArg::Cpu => Backend::Cpu,
    };
    let (outcome, render_ms) = render_frame(&maps, &project, (params, quality), camera, args.size, backend);
    if let Some(reason) = &outcome.fallback_reason {
        eprintln!("revbump: the GPU backend is unavailable ({reason}); rendering on the CPU instead");
    }
    let image = &outcome.image;
    write_outputs(image, &args.out, args.aov.as_deref())?;
    let device = match (&outcome.backend, &outcome.adapter) {
        (Backend::Gpu, Some(adapter)) => format!("GPU {adapter}"),
        _ => "CPU".to_owned(),
    };
    println!(
        "rendered {} × {} on the {device}: bake {bake_ms:.0} ms, render {render_ms:.0} ms, {} of {} pixels hit",
        image.width,
        image.height,
        image.hit_count(),
        image.width as usize * image.height as usize
    );
    Ok(())
}

/// Fails before any work when an output cannot be written where asked.
fn check_outputs(out: &Path, aov: Option<&Path>) -> anyhow::Result<()> {
    for path in std::iter::once(out).chain(aov) {
        let directory = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        if !directory.is_dir() {
            anyhow::bail!(
                "cannot write {}: the folder {} does not exist",
                path.display(),
                directory.display()
            );
        }
        if path.is_dir() {
            anyhow::bail!("cannot write {}: it is a folder", path.display());
        }
    }
    if aov == Some(out) {
        anyhow::bail!("--out and --aov name the same file {}", out.display());
    }
    Ok(())
}
