//! Undo/redo for painting, one step per operation (a whole stroke is one step), memory-bounded:
//! a step keeps only the 64 × 64 tiles it changed, never whole images.

use std::collections::VecDeque;

use crate::paint::{Brush, PaintMode, PaintOp};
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

/// The tiles one step changed.
#[derive(Clone, Default)]
struct Step {
    tiles: Vec<TileRecord>,
}

impl Step {
    fn bytes(&self) -> usize {
        self.tiles.iter().map(|t| t.texels.len() * 2).sum()
    }

    /// Exchanges the stored tiles with the profile's: undo turns a step into its redo and back.
    fn swap_into(&mut self, profile: &mut Profile) -> DirtyRect {
        let mut rect = DirtyRect::EMPTY;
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
        (!self.step.tiles.is_empty()).then_some(self.step)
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

/// A profile being painted, with its undo history.
pub struct Canvas {
    profile: Profile,
    history: History,
    open: Option<OpenStep>,
    stroke: Option<(Brush, PaintMode, [f32; 2])>,
}

impl Canvas {
    /// A canvas over `profile` with the default history budget.
    pub fn new(profile: Profile) -> Self {
        Self::with_history_budget(profile, DEFAULT_HISTORY_BYTES)
    }

    /// A canvas whose undo history holds at most about `budget_bytes` of tiles (the newest step
    /// is kept even when it alone is larger).
    pub fn with_history_budget(profile: Profile, budget_bytes: usize) -> Self {
        Self {
            profile,
            history: History { undo: VecDeque::new(), redo: Vec::new(), budget_bytes, bytes: 0 },
            open: None,
            stroke: None,
        }
    }

    /// The current profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Takes the profile out, dropping the history.
    pub fn into_profile(self) -> Profile {
        self.profile
    }

    /// Applies one operation as one undo step; returns the rectangle it may have changed.
    /// An unfinished stroke is finished first.
    pub fn apply(&mut self, op: &PaintOp) -> DirtyRect {
        self.end_stroke();
        let mut open = OpenStep::new(&self.profile);
        let rect = op.apply(&mut self.profile, &mut |profile, rect| open.snapshot(profile, rect));
        if let Some(step) = open.finish(&self.profile) {
            self.history.push(step);
        }
        rect
    }

    /// Replaces the whole profile (an import, a resample). With the same size it is one undo
    /// step; a new size starts a new history, since tiles of another size cannot be restored.
    pub fn replace(&mut self, profile: Profile) -> DirtyRect {
        self.end_stroke();
        let rect = DirtyRect::full(profile.width(), profile.height());
        if profile.width() != self.profile.width() || profile.height() != self.profile.height() {
            let budget = self.history.budget_bytes;
            *self = Self::with_history_budget(profile, budget);
            return rect;
        }
        let mut open = OpenStep::new(&self.profile);
        open.snapshot(&self.profile, rect);
        self.profile = profile;
        if let Some(step) = open.finish(&self.profile) {
            self.history.push(step);
        }
        rect
    }

    /// Starts a brush stroke with a dab at `at` (texels); the stroke is one undo step.
    pub fn begin_stroke(&mut self, brush: Brush, mode: PaintMode, at: [f32; 2]) -> DirtyRect {
        self.end_stroke();
        self.open = Some(OpenStep::new(&self.profile));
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
            && let Some(step) = open.finish(&self.profile)
        {
            self.history.push(step);
        }
    }

    fn paint_segment(&mut self, from: [f32; 2], to: [f32; 2]) -> DirtyRect {
        let (Some((brush, mode, _)), Some(open)) = (self.stroke, self.open.as_mut()) else {
            return DirtyRect::EMPTY;
        };
        let op = PaintOp::Segment { from, to, brush, mode };
        op.apply(&mut self.profile, &mut |profile, rect| open.snapshot(profile, rect))
    }

    /// Undoes the newest step; returns the rectangle that changed, `None` if there is none.
    pub fn undo(&mut self) -> Option<DirtyRect> {
        self.end_stroke();
        let mut step = self.history.undo.pop_back()?;
        let rect = step.swap_into(&mut self.profile);
        self.history.redo.push(step);
        Some(rect)
    }

    /// Redoes the newest undone step; returns the rectangle that changed.
    pub fn redo(&mut self) -> Option<DirtyRect> {
        self.end_stroke();
        let mut step = self.history.redo.pop()?;
        let rect = step.swap_into(&mut self.profile);
        self.history.undo.push_back(step);
        Some(rect)
    }

    /// Number of steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.history.undo.len()
    }

    /// Number of steps that can be redone.
    pub fn redo_len(&self) -> usize {
        self.history.redo.len()
    }

    /// Bytes of tile data the history holds now.
    pub fn history_bytes(&self) -> usize {
        self.history.bytes
    }
}
