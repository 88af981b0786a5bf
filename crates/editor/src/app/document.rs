//! The document: the project being edited, where it is saved, the paintable profile with its
//! undo history, and what changed since the last save.

use super::*;

/// What is being edited: the project, where it is saved, the paintable profile with its undo
/// history, and what changed since the last save.
pub(super) struct Document {
    pub(super) project: Project,
    pub(super) path: Option<PathBuf>,
    pub(super) canvas: Canvas,
    pub(super) height_map: Option<Arc<HeightMap>>,
    /// The parameters, light and quality as last saved.
    pub(super) saved_settings: (Params, Light, Quality),
    /// The real height as last saved.
    pub(super) saved_real_height_m: Option<f32>,
    /// Profile or height-map edits since the last save (undo counts as an edit).
    pub(super) edits_since_save: u64,
    /// Increases with every edit and parameter change (what an autosave has written).
    pub(super) revision: u64,
}

impl Document {
    /// A document opened on `project`, saved at `path` if given, unmodified; `revision` goes
    /// on from the document it replaces (autosaves compare revisions).
    pub(super) fn open(project: Project, path: Option<PathBuf>, revision: u64) -> Self {
        Self {
            canvas: Canvas::with_paths(project.profile.clone(), project.paths.clone()),
            height_map: project.height_map.clone().map(Arc::new),
            saved_settings: (project.params, project.light, project.quality),
            saved_real_height_m: project.real_height_m,
            project,
            path,
            edits_since_save: 0,
            revision,
        }
    }
}
