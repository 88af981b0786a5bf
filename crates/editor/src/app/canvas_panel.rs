//! The profile canvas: painting tools, zoom and pan, a pixel grid at high zoom, overlays of the
//! baked distance field and gradient, and a cursor showing what the tool will touch.
//!
//! Canvas coordinates are texels of the profile, x to the right from the axis (column 0) and
//! y down (image rows), as in [`profile_painter::paint`].

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2, pos2, vec2};
use profile_painter::{Brush, Canvas, DirtyRect, PaintMode, PaintOp, PathMode};
use serde::{Deserialize, Serialize};

use super::pen_tool::PenTool;
pub use super::rulers::Ruler;
use super::rulers::draw_rulers;

/// A painting tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Tool {
    /// Round brush strokes that add coverage.
    #[default]
    Brush,
    /// Round brush strokes that remove coverage.
    Eraser,
    /// A straight stroke of the brush between two points.
    Line,
    /// A filled axis-aligned rectangle.
    Rectangle,
    /// A filled ellipse inside the dragged box.
    Ellipse,
    /// Flood fill of the clicked region.
    Fill,
    /// Vector paths of Bézier curves ([`super::pen_tool`]).
    Pen,
}

impl Tool {
    /// Every tool with its label and keyboard shortcut.
    pub const ALL: [(Tool, &'static str, egui::Key); 7] = [
        (Tool::Brush, "Brush (B)", egui::Key::B),
        (Tool::Eraser, "Eraser (E)", egui::Key::E),
        (Tool::Line, "Line (L)", egui::Key::L),
        (Tool::Rectangle, "Rectangle (R)", egui::Key::R),
        (Tool::Ellipse, "Ellipse (O)", egui::Key::O),
        (Tool::Fill, "Fill (F)", egui::Key::F),
        (Tool::Pen, "Pen (P)", egui::Key::P),
    ];

    fn uses_brush(self) -> bool {
        matches!(self, Tool::Brush | Tool::Eraser | Tool::Line)
    }
}

/// What is drawn over the profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Overlay {
    /// The profile alone.
    #[default]
    None,
    /// The baked signed distance, banded (1/32 of the profile width apart; blue inside, orange
    /// outside).
    Distance,
    /// The baked unit gradient as a colour wheel (hue = direction).
    Gradient,
}

/// Smallest zoom (screen points per texel) at which the pixel grid is drawn.
const GRID_ZOOM: f32 = 8.0;

/// The canvas panel's state.
pub struct CanvasPanel {
    /// The active tool.
    pub tool: Tool,
    /// The brush of the brush, eraser and line tools.
    pub brush: Brush,
    /// Whether the shape and fill tools erase instead of paint (Alt inverts while held).
    pub shapes_erase: bool,
    /// The overlay shown.
    pub overlay: Overlay,
    /// The pen tool's path being drawn and selection.
    pub pen: PenTool,
    /// Whether a primary drag moves the reference image instead of using the tool.
    pub moving_reference: bool,
    /// Screen points per texel; `None` fits the profile to the panel.
    zoom: Option<f32>,
    /// The texel at the panel's centre when zoomed.
    center: Vec2,
    drag_from: Option<[f32; 2]>,
    /// Where the open brush stroke last reached, texels.
    stroke_at: Option<[f32; 2]>,
    rect: Option<Rect>,
}

impl Default for CanvasPanel {
    fn default() -> Self {
        Self {
            tool: Tool::Brush,
            brush: Brush::default(),
            shapes_erase: false,
            overlay: Overlay::None,
            pen: PenTool::default(),
            moving_reference: false,
            zoom: None,
            center: Vec2::ZERO,
            drag_from: None,
            stroke_at: None,
            rect: None,
        }
    }
}

/// What the canvas draws, bottom to top: white, the reference image, the profile's ink, the
/// overlay; the rulers along the edges.
pub(super) struct CanvasLayers {
    /// The profile as ink with coverage alpha.
    pub(super) profile: egui::TextureHandle,
    /// The chosen overlay, when one has been baked.
    pub(super) overlay: Option<egui::TextureHandle>,
    /// The reference image, when the project has one.
    pub(super) reference: Option<super::reference::ReferenceLayer>,
    /// The real size, when the project has one.
    pub(super) ruler: Option<Ruler>,
}

/// What the canvas did this frame.
#[derive(Default)]
pub struct CanvasEdit {
    /// The pixels an edit may have changed (empty when nothing was painted).
    pub changed: DirtyRect,
    /// Whether a brush stroke is still open (the bake should follow it live).
    pub stroking: bool,
    /// How far a drag moved the reference image this frame, texels (while moving it).
    pub reference_moved: Option<Vec2>,
}

/// Where the profile lies on screen.
#[derive(Clone, Copy)]
pub(super) struct View {
    /// Screen position of texel (0, 0).
    pub(super) origin: Pos2,
    /// Screen points per texel.
    pub(super) zoom: f32,
}

impl View {
    /// The texel coordinates of a screen position.
    pub(super) fn to_texel(self, pos: Pos2) -> [f32; 2] {
        [(pos.x - self.origin.x) / self.zoom, (pos.y - self.origin.y) / self.zoom]
    }

    /// The screen position of texel coordinates.
    pub(super) fn to_screen(self, texel: [f32; 2]) -> Pos2 {
        pos2(self.origin.x + texel[0] * self.zoom, self.origin.y + texel[1] * self.zoom)
    }
}

impl CanvasPanel {
    /// Where the whole profile was last drawn (points): texel (0, 0) at its top-left corner.
    pub fn profile_rect(&self) -> Option<Rect> {
        self.rect
    }

    /// Fits the profile to the panel again.
    pub fn fit(&mut self) {
        self.zoom = None;
    }

    /// The current zoom, screen points per texel (`None` while fitted).
    pub fn zoom(&self) -> Option<f32> {
        self.zoom
    }

    /// Draws the canvas and applies the pointer to `canvas`.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, canvas: &mut Canvas, layers: &CanvasLayers) -> CanvasEdit {
        let (panel, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        let size = vec2(canvas.profile().width() as f32, canvas.profile().height() as f32);
        let fit = (panel.width() / size.x).min(panel.height() / size.y);
        let view = self.view(ui, &response, panel, size, fit);
        let profile_rect = Rect::from_min_size(view.origin, size * view.zoom);
        self.rect = Some(profile_rect);

        let painter = ui.painter_at(panel);
        painter.rect_filled(panel, 0.0, Color32::from_gray(60));
        painter.rect_filled(profile_rect, 0.0, Color32::WHITE);
        let uv = Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0));
        if let Some(reference) = &layers.reference {
            let [a, b] = reference.texels.map(|t| view.to_screen(t));
            let tint = Color32::from_white_alpha((reference.opacity.clamp(0.0, 1.0) * 255.0).round() as u8);
            painter.image(reference.texture.id(), Rect::from_two_pos(a, b), uv, tint);
        }
        // Over a reference the ink is see-through, so the picture stays visible to trace.
        let ink = if layers.reference.is_some() { Color32::from_white_alpha(150) } else { Color32::WHITE };
        painter.image(layers.profile.id(), profile_rect, uv, ink);
        if let Some(overlay) = layers.overlay.as_ref().filter(|_| self.overlay != Overlay::None) {
            painter.image(overlay.id(), profile_rect, uv, Color32::from_white_alpha(170));
        }
        if view.zoom >= GRID_ZOOM {
            draw_grid(&painter, panel, profile_rect, view);
        }
        // The axis of revolution is the profile's left edge.
        painter.line_segment(
            [profile_rect.left_top(), profile_rect.left_bottom()],
            Stroke::new(1.5, Color32::from_rgb(90, 160, 255)),
        );

        if let Some(ruler) = layers.ruler {
            draw_rulers(&painter, panel, view, ruler);
        }
        let edit = if self.moving_reference && layers.reference.is_some() {
            let moved =
                response.dragged_by(egui::PointerButton::Primary).then(|| response.drag_delta() / view.zoom);
            CanvasEdit { reference_moved: moved.filter(|d| *d != Vec2::ZERO), ..CanvasEdit::default() }
        } else {
            self.apply_pointer(ui, &response, canvas, view)
        };
        let pointer = response.hover_pos();
        self.pen.draw(&painter, canvas.paths(), view, f64::from(canvas.profile().width()), pointer);
        self.draw_cursor(ui, &painter, &response, view);
        edit
    }

    /// Zoom (scroll, about the pointer) and pan (middle drag, or secondary drag).
    fn view(&mut self, ui: &egui::Ui, response: &egui::Response, panel: Rect, size: Vec2, fit: f32) -> View {
        let mut zoom = self.zoom.unwrap_or(fit);
        if self.zoom.is_none() {
            self.center = size / 2.0;
        }
        let origin_of = |zoom: f32, center: Vec2| panel.center() - center * zoom;
        if response.hovered() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = (scroll * 0.002).exp() * pinch;
            if factor != 1.0
                && let Some(pointer) = response.hover_pos()
            {
                let before = View { origin: origin_of(zoom, self.center), zoom }.to_texel(pointer);
                zoom = (zoom * factor).clamp(fit.min(1.0) * 0.25, 64.0);
                // Keep the texel under the pointer where it is.
                self.center = vec2(before[0], before[1]) - (pointer - panel.center()) / zoom;
                self.zoom = Some(zoom);
            }
        }
        if response.dragged_by(egui::PointerButton::Middle)
            || response.dragged_by(egui::PointerButton::Secondary)
        {
            self.center -= response.drag_delta() / zoom;
            self.zoom = Some(zoom);
        }
        View { origin: origin_of(zoom, self.center), zoom }
    }

    fn mode(&self, ui: &egui::Ui) -> PaintMode {
        let erase = match self.tool {
            Tool::Brush => false,
            Tool::Eraser => true,
            _ => self.shapes_erase,
        };
        if erase != ui.input(|i| i.modifiers.alt) { PaintMode::Erase } else { PaintMode::Paint }
    }

    fn apply_pointer(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        canvas: &mut Canvas,
        view: View,
    ) -> CanvasEdit {
        let mut edit = CanvasEdit::default();
        let primary = response.dragged_by(egui::PointerButton::Primary)
            || response.drag_started_by(egui::PointerButton::Primary)
            || response.clicked();
        let mode = self.mode(ui);
        let at = response.interact_pointer_pos().map(|pos| view.to_texel(pos));
        let press_origin = ui.input(|i| i.pointer.press_origin()).map(|pos| view.to_texel(pos));
        match self.tool {
            Tool::Brush | Tool::Eraser => {
                if let Some(at) = at.filter(|_| primary) {
                    if !canvas.stroke_in_progress() {
                        // The stroke starts where the button went down, not where the drag
                        // was recognised.
                        let origin = press_origin.unwrap_or(at);
                        edit.changed = canvas.begin_stroke(self.brush, mode, origin);
                        self.stroke_at = Some(origin);
                    }
                    // A pointer held still adds nothing (and asks for no bake).
                    if self.stroke_at != Some(at) {
                        edit.changed = edit.changed.union(canvas.stroke_to(at));
                        self.stroke_at = Some(at);
                    }
                }
                let released = response.drag_stopped() || response.clicked();
                if released && canvas.stroke_in_progress() {
                    canvas.end_stroke();
                }
                edit.stroking = canvas.stroke_in_progress();
            }
            Tool::Fill => {
                if let Some(at) = at.filter(|_| response.clicked())
                    && at[0] >= 0.0
                    && at[1] >= 0.0
                {
                    let seed = [at[0] as u32, at[1] as u32];
                    edit.changed = canvas.apply(&PaintOp::FloodFill { seed, mode });
                }
            }
            Tool::Pen => {
                let path_mode = if mode == PaintMode::Erase { PathMode::Cut } else { PathMode::Add };
                edit.changed = self.pen.apply(ui, response, canvas, view, path_mode);
                edit.stroking = canvas.path_edit_in_progress();
            }
            Tool::Line | Tool::Rectangle | Tool::Ellipse => {
                if response.drag_started_by(egui::PointerButton::Primary) {
                    self.drag_from = press_origin.or(at);
                }
                if response.drag_stopped()
                    && let (Some(from), Some(to)) = (self.drag_from.take(), at)
                {
                    edit.changed = canvas.apply(&self.shape_op(from, to, mode));
                }
            }
        }
        edit
    }

    /// The operation the line, rectangle or ellipse tool makes of a drag from `from` to `to`.
    fn shape_op(&self, from: [f32; 2], to: [f32; 2], mode: PaintMode) -> PaintOp {
        match self.tool {
            Tool::Rectangle => PaintOp::Rectangle { corner_a: from, corner_b: to, mode },
            Tool::Ellipse => PaintOp::Ellipse {
                center: [(from[0] + to[0]) / 2.0, (from[1] + to[1]) / 2.0],
                radii: [(to[0] - from[0]).abs() / 2.0, (to[1] - from[1]).abs() / 2.0],
                mode,
            },
            _ => PaintOp::Segment { from, to, brush: self.brush, mode },
        }
    }

    /// The brush footprint under the pointer, and the outline of a shape being dragged.
    fn draw_cursor(&self, ui: &egui::Ui, painter: &egui::Painter, response: &egui::Response, view: View) {
        let colour = match self.mode(ui) {
            PaintMode::Paint => Color32::from_rgb(255, 140, 0),
            PaintMode::Erase => Color32::from_rgb(80, 200, 255),
        };
        let stroke = Stroke::new(1.0, colour);
        let pointer = response.hover_pos().or(response.interact_pointer_pos());
        if let Some(pos) = pointer {
            if self.tool.uses_brush() {
                painter.circle_stroke(pos, self.brush.radius * view.zoom, stroke);
                if self.brush.hardness < 1.0 {
                    // The inner ring: where the soft falloff starts.
                    let inner = self.brush.radius * self.brush.hardness * view.zoom;
                    painter.circle_stroke(pos, inner, Stroke::new(1.0, colour.gamma_multiply(0.5)));
                }
            } else {
                painter.line_segment([pos - vec2(6.0, 0.0), pos + vec2(6.0, 0.0)], stroke);
                painter.line_segment([pos - vec2(0.0, 6.0), pos + vec2(0.0, 6.0)], stroke);
            }
        }
        if let (Some(from), Some(pos)) = (self.drag_from, pointer) {
            let to = view.to_texel(pos);
            let (a, b) = (view.to_screen(from), view.to_screen(to));
            match self.tool {
                Tool::Rectangle => {
                    painter.rect_stroke(Rect::from_two_pos(a, b), 0.0, stroke, egui::StrokeKind::Middle);
                }
                Tool::Ellipse => {
                    let rect = Rect::from_two_pos(a, b);
                    let points = (0..64)
                        .map(|k| {
                            let t = k as f32 / 64.0 * std::f32::consts::TAU;
                            rect.center() + vec2(t.cos() * rect.width(), t.sin() * rect.height()) / 2.0
                        })
                        .collect();
                    painter.add(egui::Shape::closed_line(points, stroke));
                }
                _ => {
                    let width = 2.0 * self.brush.radius * view.zoom;
                    painter.line_segment([a, b], Stroke::new(width, colour.gamma_multiply(0.4)));
                }
            }
        }
    }
}

/// Texel boundaries over the visible part of the profile.
fn draw_grid(painter: &egui::Painter, panel: Rect, profile_rect: Rect, view: View) {
    let visible = panel.intersect(profile_rect);
    if !visible.is_positive() {
        return;
    }
    let stroke = Stroke::new(1.0, Color32::from_black_alpha(60));
    let first = view.to_texel(visible.min).map(f32::floor);
    let last = view.to_texel(visible.max).map(f32::ceil);
    for column in first[0] as i64..=last[0] as i64 {
        let x = view.to_screen([column as f32, 0.0]).x;
        painter.line_segment([pos2(x, visible.top()), pos2(x, visible.bottom())], stroke);
    }
    for row in first[1] as i64..=last[1] as i64 {
        let y = view.to_screen([0.0, row as f32]).y;
        painter.line_segment([pos2(visible.left(), y), pos2(visible.right(), y)], stroke);
    }
}
