//! `revbump export PROJECT... --out DIR`: maps, shape box, shaders and manifest for engines
//! (see `projects::export`). One project goes into DIR itself; several go into DIR/<name>/ each.
//! Every project is loaded and checked before anything is written.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use projects::export::{STAGES, export_project};

/// `revbump export` arguments.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The project files to export.
    #[arg(value_name = "PROJECT", required = true)]
    projects: Vec<PathBuf>,
    /// The folder to write into (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| "project".into(), |s| s.to_string_lossy().into_owned())
}

/// Runs `revbump export`.
pub fn export(args: &ExportArgs) -> anyhow::Result<()> {
    let mut loaded = Vec::with_capacity(args.projects.len());
    for path in &args.projects {
        let project =
            projects::load(path).with_context(|| format!("cannot open the project {}", path.display()))?;
        loaded.push((path, project));
    }
    let mut names: Vec<String> = loaded.iter().map(|(path, _)| stem(path)).collect();
    names.sort();
    names.dedup();
    if loaded.len() > 1 && names.len() < loaded.len() {
        anyhow::bail!(
            "two of the projects have the same name; each is exported into a folder named after it"
        );
    }
    let bar = ProgressBar::new((loaded.len() * STAGES.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}").expect("a valid progress template"),
    );
    for (path, project) in &loaded {
        let directory = if loaded.len() == 1 { args.out.clone() } else { args.out.join(stem(path)) };
        let name = path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let files = export_project(project, &name, &directory, &mut |stage| {
            bar.set_message(format!("{name}: {stage}"));
            bar.inc(1);
        })
        .with_context(|| format!("cannot export {}", path.display()))?;
        bar.println(format!(
            "exported {} into {}: {} files, {} bytes",
            path.display(),
            directory.display(),
            files.len(),
            files.iter().map(|f| f.bytes).sum::<usize>()
        ));
    }
    bar.finish_and_clear();
    Ok(())
}
