//! The document: the project being edited, where it is saved, the paintable profile with its
//! undo history, and what changed since the last save.

use super::*;

/// What is being edited: the project, where it is saved, the paintable profile with its undo
/// history, and what changed since the last save.
pub(super) struct Document {
    pub(super) project: Project,
    pub(super) path: Option<PathBuf>,
    pub(super) canvas: Canvas,
    /// The base height map (painted or imported), under the project's relief generators.
    pub(super) height_map: Option<Arc<HeightMap>>,
    /// The height map the relief is baked from: the base plus the generators.
    pub(super) relief_map: Option<Arc<HeightMap>>,
    /// The base height map being painted (made when the height canvas is first shown).
    pub(super) height_canvas: Option<Canvas>,
    /// The parameters, light and quality as last saved.
    pub(super) saved_settings: (Params, Light, Quality, renderer::Material),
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
        let mut document = Self {
            canvas: Canvas::with_paths(project.profile.clone(), project.paths.clone()),
            height_map: project.height_map.clone().map(Arc::new),
            relief_map: None,
            height_canvas: None,
            saved_settings: (project.params, project.light, project.quality, project.material),
            saved_real_height_m: project.real_height_m,
            project,
            path,
            edits_since_save: 0,
            revision,
        };
        document.refresh_relief();
        document
    }

    /// Recomputes the relief map after the base height map or the generators changed.
    pub(super) fn refresh_relief(&mut self) {
        self.relief_map = if self.project.relief.is_empty() {
            self.height_map.clone()
        } else {
            profile_painter::relief::relief_height_map(self.height_map.as_deref(), &self.project.relief)
                .ok()
                .flatten()
                .map(Arc::new)
        };
    }
}
