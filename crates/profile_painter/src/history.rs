//! Undo/redo for painting, one step per operation (a whole stroke is one step), memory-bounded:
//! a step keeps only the 64 × 64 tiles it changed, never whole images.
//!
//! The canvas has two layers: the painted **pixels** and the vector **paths** above them
//! ([`crate::path`]). What it shows and bakes, [`Canvas::profile`], is the pixels with the paths
//! composited exactly ([`crate::coverage::composite`]); painting changes the pixels, the pen tool
//! the paths, and one undo step may hold both (converting paths to pixels).

use std::collections::VecDeque;

use crate::coverage::{composite, flatten_paths, path_rect};
use crate::paint::{Brush, PaintMode, PaintOp};
use crate::path::ProfilePath;
use crate::profile::Profile;
use crate::rect::DirtyRect;

/// Side of an undo tile, in texels.
pub const TILE_SIDE: u32 = 64;

/// Default memory budget of the undo history: 256 MiB.
pub const DEFAULT_HISTORY_BYTES: usize = 256 << 20;

/// A tile's other version: before the step (on the undo stack) or after it (on the redo stack).
#[derive(Clone)]
struct TileRecord {
    tile_x: u32,
    tile_y: u32,
    texels: Box<[u16]>,
}

/// The tiles one step changed, and the path list before (or after) it if it changed the paths.
#[derive(Clone, Default)]
struct Step {
    tiles: Vec<TileRecord>,
    paths: Option<Vec<ProfilePath>>,
}

impl Step {
    fn bytes(&self) -> usize {
        let path_bytes = self.paths.iter().flatten().map(|p| p.nodes.len() * 48 + 32).sum::<usize>();
        self.tiles.iter().map(|t| t.texels.len() * 2).sum::<usize>() + path_bytes
    }

    /// Exchanges the stored tiles and paths with the canvas's: undo turns a step into its redo
    /// and back. Returns the texels whose composited value may have changed.
    fn swap_into(&mut self, profile: &mut Profile, paths: &mut Vec<ProfilePath>) -> DirtyRect {
        let mut rect = DirtyRect::EMPTY;
        if let Some(stored) = &mut self.paths {
            rect = changed_paths_rect(stored, paths, profile.width(), profile.height());
            std::mem::swap(stored, paths);
        }
        for tile in &mut self.tiles {
            let bounds = tile_bounds(profile, tile.tile_x, tile.tile_y);
            let mut offset = 0;
            for row in bounds.y0..bounds.y1 {
                let start = profile.index(bounds.x0, row);
                let line = &mut profile.coverage_mut()[start..start + bounds.width() as usize];
                line.swap_with_slice(&mut tile.texels[offset..offset + line.len()]);
                offset += bounds.width() as usize;
            }
            rect = rect.union(bounds);
        }
        rect
    }
}

/// The texels where two path lists may composite differently.
fn changed_paths_rect(a: &[ProfilePath], b: &[ProfilePath], width: u32, height: u32) -> DirtyRect {
    let mut rect = DirtyRect::EMPTY;
    for k in 0..a.len().max(b.len()) {
        if a.get(k) != b.get(k) {
            for path in [a.get(k), b.get(k)].into_iter().flatten() {
                rect = rect.union(path_rect(path, width, height));
            }
        }
    }
    rect
}

fn tile_bounds(profile: &Profile, tile_x: u32, tile_y: u32) -> DirtyRect {
    DirtyRect {
        x0: tile_x * TILE_SIDE,
        y0: tile_y * TILE_SIDE,
        x1: ((tile_x + 1) * TILE_SIDE).min(profile.width()),
        y1: ((tile_y + 1) * TILE_SIDE).min(profile.height()),
    }
}

fn copy_tile(profile: &Profile, tile_x: u32, tile_y: u32) -> TileRecord {
    let bounds = tile_bounds(profile, tile_x, tile_y);
    let mut texels = Vec::with_capacity((bounds.width() * bounds.height()) as usize);
    for row in bounds.y0..bounds.y1 {
        let start = profile.index(bounds.x0, row);
        texels.extend_from_slice(&profile.coverage()[start..start + bounds.width() as usize]);
    }
    TileRecord { tile_x, tile_y, texels: texels.into_boxed_slice() }
}

/// Whether the profile's tile holds exactly the record's texels (compared in place).
fn tile_equals(profile: &Profile, record: &TileRecord) -> bool {
    let bounds = tile_bounds(profile, record.tile_x, record.tile_y);
    let row_len = bounds.width() as usize;
    (bounds.y0..bounds.y1).zip(record.texels.chunks_exact(row_len)).all(|(row, stored)| {
        let start = profile.index(bounds.x0, row);
        &profile.coverage()[start..start + row_len] == stored
    })
}

/// A step being recorded: which tiles already have their "before" copy.
struct OpenStep {
    saved: Vec<bool>,
    tiles_x: u32,
    step: Step,
}

impl OpenStep {
    fn new(profile: &Profile) -> Self {
        let tiles_x = profile.width().div_ceil(TILE_SIDE);
        let tiles_y = profile.height().div_ceil(TILE_SIDE);
        Self { saved: vec![false; (tiles_x * tiles_y) as usize], tiles_x, step: Step::default() }
    }

    fn snapshot(&mut self, profile: &Profile, rect: DirtyRect) {
        if rect.is_empty() {
            return;
        }
        for tile_y in rect.y0 / TILE_SIDE..rect.y1.div_ceil(TILE_SIDE) {
            for tile_x in rect.x0 / TILE_SIDE..rect.x1.div_ceil(TILE_SIDE) {
                let saved = &mut self.saved[(tile_y * self.tiles_x + tile_x) as usize];
                if !*saved {
                    *saved = true;
                    self.step.tiles.push(copy_tile(profile, tile_x, tile_y));
                }
            }
        }
    }

    /// The finished step without the tiles that ended up unchanged; `None` if nothing changed.
    fn finish(mut self, profile: &Profile) -> Option<Step> {
        self.step.tiles.retain(|before| !tile_equals(profile, before));
        (!self.step.tiles.is_empty() || self.step.paths.is_some()).then_some(self.step)
    }
}

/// The undo and redo stacks with their memory budget.
struct History {
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    budget_bytes: usize,
    /// Tile bytes held by both stacks (undo and redo move steps between them, keeping it).
    bytes: usize,
}

impl History {
    fn push(&mut self, step: Step) {
        self.bytes -= self.redo.drain(..).map(|s| s.bytes()).sum::<usize>();
        self.bytes += step.bytes();
        self.undo.push_back(step);
        // Forget the oldest steps beyond the budget; the newest step is always kept.
        while self.undo.len() > 1 && self.bytes > self.budget_bytes {
            if let Some(oldest) = self.undo.pop_front() {
                self.bytes -= oldest.bytes();
            }
        }
    }
}

/// A profile being painted: pixels and paths, their composite, and the undo history.
pub struct Canvas {
    /// The painted pixel layer.
    pixels: Profile,
    paths: Vec<ProfilePath>,
    /// Each path flattened at the pixels' width.
    flattened: Vec<Vec<[f64; 2]>>,
    /// The pixels with the paths composited; `None` while there are no paths.
    composed: Option<Profile>,
    history: History,
    open: Option<OpenStep>,
    stroke: Option<(Brush, PaintMode, [f32; 2])>,
    /// The paths before the open path edit.
    path_edit: Option<Vec<ProfilePath>>,
}

impl Canvas {
    /// A canvas over `profile` with the default history budget.
    pub fn new(profile: Profile) -> Self {
        Self::with_history_budget(profile, DEFAULT_HISTORY_BYTES)
    }

    /// A canvas of painted `pixels` with `paths` above them.
    pub fn with_paths(pixels: Profile, paths: Vec<ProfilePath>) -> Self {
        let mut canvas = Self::new(pixels);
        canvas.flattened = flatten_paths(&paths, canvas.pixels.width());
        canvas.paths = paths;
        canvas.recomposite(DirtyRect::full(canvas.pixels.width(), canvas.pixels.height()));
        canvas
    }

    /// A canvas whose undo history holds at most about `budget_bytes` of tiles (the newest step
    /// is kept even when it alone is larger).
    pub fn with_history_budget(profile: Profile, budget_bytes: usize) -> Self {
        Self {
            pixels: profile,
            paths: Vec::new(),
            flattened: Vec::new(),
            composed: None,
            history: History { undo: VecDeque::new(), redo: Vec::new(), budget_bytes, bytes: 0 },
            open: None,
            stroke: None,
            path_edit: None,
        }
    }

    /// The current profile: the pixels with the paths composited (what is shown and baked).
    pub fn profile(&self) -> &Profile {
        self.composed.as_ref().unwrap_or(&self.pixels)
    }

    /// The painted pixel layer alone (what the project file stores beside the paths).
    pub fn pixels(&self) -> &Profile {
        &self.pixels
    }

    /// The vector paths, in compositing order.
    pub fn paths(&self) -> &[ProfilePath] {
        &self.paths
    }

    /// Takes the composited profile out, dropping the history.
    pub fn into_profile(self) -> Profile {
        self.composed.unwrap_or(self.pixels)
    }

    /// Brings the composite up to date over `rect` after the pixels or paths changed there.
    fn recomposite(&mut self, rect: DirtyRect) {
        if self.paths.is_empty() {
            self.composed = None;
            return;
        }
        let (rect, composed) = match self.composed.take() {
            Some(composed) => (rect, composed),
            None => (DirtyRect::full(self.pixels.width(), self.pixels.height()), self.pixels.clone()),
        };
        let mut composed = composed;
        composite(&self.pixels, &self.paths, &self.flattened, rect, &mut composed);
        self.composed = Some(composed);
    }

    /// Applies one operation as one undo step; returns the rectangle it may have changed.
    /// An unfinished stroke is finished first.
    pub fn apply(&mut self, op: &PaintOp) -> DirtyRect {
        self.end_stroke();
        let mut open = OpenStep::new(&self.pixels);
        let rect = op.apply(&mut self.pixels, &mut |profile, rect| open.snapshot(profile, rect));
        if let Some(step) = open.finish(&self.pixels) {
            self.history.push(step);
        }
        self.recomposite(rect);
        rect
    }

    /// Replaces the whole pixel layer (an import, a resample); the paths stay and are
    /// rasterized afresh at the new size. With the same size it is one undo step; a new size
    /// starts a new history, since tiles of another size cannot be restored.
    pub fn replace(&mut self, profile: Profile) -> DirtyRect {
        self.end_stroke();
        self.end_path_edit();
        let rect = DirtyRect::full(profile.width(), profile.height());
        if profile.width() != self.pixels.width() || profile.height() != self.pixels.height() {
            let budget = self.history.budget_bytes;
            let paths = std::mem::take(&mut self.paths);
            *self = Self::with_history_budget(profile, budget);
            self.flattened = flatten_paths(&paths, self.pixels.width());
            self.paths = paths;
            self.recomposite(rect);
            return rect;
        }
        let mut open = OpenStep::new(&self.pixels);
        open.snapshot(&self.pixels, rect);
        self.pixels = profile;
        if let Some(step) = open.finish(&self.pixels) {
            self.history.push(step);
        }
        self.recomposite(rect);
        rect
    }

    /// Starts a brush stroke with a dab at `at` (texels); the stroke is one undo step.
    pub fn begin_stroke(&mut self, brush: Brush, mode: PaintMode, at: [f32; 2]) -> DirtyRect {
        self.end_stroke();
        self.end_path_edit();
        self.open = Some(OpenStep::new(&self.pixels));
        self.stroke = Some((brush, mode, at));
        self.paint_segment(at, at)
    }

    /// Continues the stroke to `at`: the brush sweeps the whole segment from the previous
    /// sample, so fast pointer moves leave no gaps. Does nothing without an open stroke.
    pub fn stroke_to(&mut self, at: [f32; 2]) -> DirtyRect {
        let Some((_, _, last)) = self.stroke else {
            return DirtyRect::EMPTY;
        };
        let rect = self.paint_segment(last, at);
        if let Some(stroke) = &mut self.stroke {
            stroke.2 = at;
        }
        rect
    }

    /// Whether a stroke is in progress.
    pub fn stroke_in_progress(&self) -> bool {
        self.stroke.is_some()
    }

    /// Finishes the stroke, recording it as one undo step.
    pub fn end_stroke(&mut self) {
        self.stroke = None;
        if let Some(open) = self.open.take()
            && let Some(step) = open.finish(&self.pixels)
        {
            self.history.push(step);
        }
    }

    fn paint_segment(&mut self, from: [f32; 2], to: [f32; 2]) -> DirtyRect {
        let (Some((brush, mode, _)), Some(open)) = (self.stroke, self.open.as_mut()) else {
            return DirtyRect::EMPTY;
        };
        let op = PaintOp::Segment { from, to, brush, mode };
        let rect = op.apply(&mut self.pixels, &mut |profile, rect| open.snapshot(profile, rect));
        self.recomposite(rect);
        rect
    }

    /// Starts an edit of the paths (a drag of a node or handle) that [`Self::edit_paths`]
    /// follows live and [`Self::end_path_edit`] records as one undo step.
    pub fn begin_path_edit(&mut self) {
        self.end_stroke();
        if self.path_edit.is_none() {
            self.path_edit = Some(self.paths.clone());
        }
    }

    /// Sets the path list during an open path edit (or as a step of its own without one);
    /// returns the texels that may have changed.
    pub fn edit_paths(&mut self, paths: Vec<ProfilePath>) -> DirtyRect {
        if self.path_edit.is_none() {
            return self.set_paths(paths);
        }
        self.swap_paths(paths)
    }

    /// Ends the open path edit, recording it as one undo step if it changed anything.
    pub fn end_path_edit(&mut self) {
        if let Some(before) = self.path_edit.take()
            && before != self.paths
        {
            self.history.push(Step { tiles: Vec::new(), paths: Some(before) });
        }
    }

    /// Whether a path edit is open.
    pub fn path_edit_in_progress(&self) -> bool {
        self.path_edit.is_some()
    }

    /// Replaces the path list as one undo step; returns the texels that may have changed.
    pub fn set_paths(&mut self, paths: Vec<ProfilePath>) -> DirtyRect {
        self.end_stroke();
        self.end_path_edit();
        self.begin_path_edit();
        let rect = self.swap_paths(paths);
        self.end_path_edit();
        rect
    }

    fn swap_paths(&mut self, paths: Vec<ProfilePath>) -> DirtyRect {
        let (width, height) = (self.pixels.width(), self.pixels.height());
        let rect = changed_paths_rect(&self.paths, &paths, width, height);
        let flattened = paths
            .iter()
            .enumerate()
            .map(|(k, path)| match self.paths.get(k) {
                Some(old) if old == path => std::mem::take(&mut self.flattened[k]),
                _ => path.flatten(f64::from(width)),
            })
            .collect();
        self.paths = paths;
        self.flattened = flattened;
        self.recomposite(rect);
        rect
    }

    /// Paints every path into the pixel layer and removes them, as one undo step: the profile
    /// stays exactly as it was, and the pixels can be painted on. Returns the texels whose
    /// pixels changed.
    pub fn paths_to_pixels(&mut self) -> DirtyRect {
        self.end_stroke();
        self.end_path_edit();
        let Some(composed) = self.composed.take() else { return DirtyRect::EMPTY };
        let (width, height) = (self.pixels.width(), self.pixels.height());
        let rect = changed_paths_rect(&self.paths, &[], width, height);
        let mut open = OpenStep::new(&self.pixels);
        open.snapshot(&self.pixels, rect);
        self.pixels = composed;
        let mut step = open.finish(&self.pixels).unwrap_or_default();
        step.paths = Some(std::mem::take(&mut self.paths));
        self.flattened.clear();
        self.history.push(step);
        rect
    }

    /// Undoes the newest step; returns the rectangle that changed, `None` if there is none.
    pub fn undo(&mut self) -> Option<DirtyRect> {
        self.end_stroke();
        self.end_path_edit();
        let mut step = self.history.undo.pop_back()?;
        let rect = self.swap_step(&mut step);
        self.history.redo.push(step);
        Some(rect)
    }

    /// Redoes the newest undone step; returns the rectangle that changed.
    pub fn redo(&mut self) -> Option<DirtyRect> {
        self.end_stroke();
        self.end_path_edit();
        let mut step = self.history.redo.pop()?;
        let rect = self.swap_step(&mut step);
        self.history.undo.push_back(step);
        Some(rect)
    }

    fn swap_step(&mut self, step: &mut Step) -> DirtyRect {
        let rect = step.swap_into(&mut self.pixels, &mut self.paths);
        if step.paths.is_some() {
            self.flattened = flatten_paths(&self.paths, self.pixels.width());
        }
        self.recomposite(rect);
        rect
    }

    /// Number of steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.history.undo.len()
    }

    /// Number of steps that can be redone.
    pub fn redo_len(&self) -> usize {
        self.history.redo.len()
    }

    /// Bytes of tile and path data the history holds now.
    pub fn history_bytes(&self) -> usize {
        self.history.bytes
    }
}
