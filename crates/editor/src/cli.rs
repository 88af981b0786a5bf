//! Argument parsing and the subcommands.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::{Parser, Subcommand};

use crate::bench_cmd::BenchArgs;
use crate::export_cmd::ExportArgs;
use crate::render_cmd::RenderArgs;
use profile_painter::{HeightMap, Profile};
use projects::Project;

/// revbump — revolution-bump mapping: paint a profile, get a revolved solid.
#[derive(Parser, Debug)]
#[command(name = "revbump", version)]
struct Cli {
    /// With no subcommand the editor opens on the built-in example project.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Open the editor (on the built-in example project when no file is given).
    Edit {
        /// The project file to open (and save to with Ctrl+S).
        #[arg(value_name = "PROJECT")]
        project: Option<PathBuf>,
    },
    /// Create a project file from a profile PNG (black ink on white or transparent is solid).
    New {
        /// The base profile image (PNG); its width is one object unit, column 0 is the axis.
        #[arg(long, value_name = "P.png")]
        profile: PathBuf,
        /// Optional micro-relief height map (PNG, white = high), wrapped around the axis.
        #[arg(long, value_name = "H.png")]
        height_map: Option<PathBuf>,
        /// The project file to write (written atomically).
        #[arg(long, value_name = "X.revbump")]
        out: PathBuf,
    },
    /// Render a project to a PNG (and optionally its AOVs to .npy); flags override the
    /// project's stored values for this run only.
    Render(RenderArgs),
    /// Export maps (PNG, 16-bit PNG, EXR), the shape box (OBJ, glTF), shaders (WGSL, GLSL,
    /// HLSL) and a manifest for engines.
    Export(ExportArgs),
    /// Speed and accuracy measurements (`bench render`: frame cost against the fill-rate floor).
    Bench(BenchArgs),
}

/// Parses `args` and runs the subcommand.
pub fn run(args: impl IntoIterator<Item = OsString>) -> anyhow::Result<()> {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        // Help and version go to stdout with success; usage errors print clap's message.
        Err(error) => error.exit(),
    };
    match cli.command {
        None => crate::app::run(Project::example(), None),
        Some(Command::Edit { project: None }) => crate::app::run(Project::example(), None),
        Some(Command::Edit { project: Some(path) }) => {
            let project = projects::load(&path)
                .with_context(|| format!("cannot open the project {}", path.display()))?;
            crate::app::run(project, Some(path))
        }
        Some(Command::New { profile, height_map, out }) => new_project(&profile, height_map.as_deref(), &out),
        Some(Command::Render(args)) => crate::render_cmd::render(&args),
        Some(Command::Export(args)) => crate::export_cmd::export(&args),
        Some(Command::Bench(args)) => crate::bench_cmd::bench(&args),
    }
}

fn read(path: &Path) -> anyhow::Result<Vec<u8>> {
    std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))
}

fn new_project(profile_path: &Path, height_path: Option<&Path>, out: &Path) -> anyhow::Result<()> {
    let profile = Profile::from_image_bytes(&read(profile_path)?)
        .with_context(|| format!("cannot use {} as a profile", profile_path.display()))?;
    if profile.y_extent().is_none() {
        anyhow::bail!(
            "{} has no solid pixel (coverage = alpha × (1 − luma) must reach 0.5 somewhere)",
            profile_path.display()
        );
    }
    let height_map = height_path
        .map(|path| {
            HeightMap::from_image_bytes(&read(path)?)
                .with_context(|| format!("cannot use {} as a height map", path.display()))
        })
        .transpose()?;
    let project = Project::new(profile, height_map);
    projects::save(&project, out).with_context(|| format!("cannot save the project {}", out.display()))?;
    println!(
        "wrote {} ({} × {} profile{})",
        out.display(),
        project.profile.width(),
        project.profile.height(),
        project
            .height_map
            .as_ref()
            .map(|h| format!(", {} × {} height map", h.width(), h.height()))
            .unwrap_or_default()
    );
    Ok(())
}
