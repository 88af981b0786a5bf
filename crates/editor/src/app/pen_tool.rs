//! The pen tool: draws and edits the profile's vector paths ([`profile_painter::path`]).
//!
//! - Click to add a corner; press and drag to add a smooth node, the drag pulling its handles.
//!   A node placed or dragged within the grab radius of the axis lands on it (x = 0).
//! - Click the first node (or press Enter) to close the path: it then adds to the profile, or
//!   cuts from it when shapes erase (Alt inverts). Escape drops the path being drawn.
//! - With no path being drawn, drag a node to move it (its handles follow) or a handle to
//!   shape its segment; a smooth node's other handle turns with it. Each drag is one undo step.
//! - Click the selected path's outline to insert a node there (the outline keeps its shape);
//!   Alt+click a node to turn it into a corner or a smooth node.
//! - Delete (or Backspace) removes the selected node (a path keeps at least two), or the
//!   selected path; the toolbar converts every path to pixels.
//!
//! Pointer positions are canvas texels ([`super::canvas_panel`]); paths are kept in width units
//! (texels / profile width), so they are the same shape at every map size.

use egui::{Color32, Pos2, Stroke, vec2};
use profile_painter::path::cubic_at;
use profile_painter::{Canvas, DirtyRect, PathMode, PathNode, ProfilePath};

use super::canvas_panel::View;

/// How near (screen points) the pointer must be to grab a node or handle.
const GRAB_POINTS: f32 = 7.0;

/// What a held pointer moves.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Grab {
    /// The handles of the node just added to the path being drawn.
    NewNode,
    /// A node of a path (its handles move with it).
    Point { path: usize, node: usize },
    /// A node's incoming handle.
    HandleIn { path: usize, node: usize },
    /// A node's outgoing handle.
    HandleOut { path: usize, node: usize },
}

/// The pen tool's state.
#[derive(Default)]
pub struct PenTool {
    /// The open path being drawn, width units.
    drawing: Vec<PathNode>,
    grab: Option<Grab>,
    /// The path whose nodes and handles are shown and editable.
    pub selected: Option<usize>,
    /// The selected path's node last grabbed.
    selected_node: Option<usize>,
}

/// Whether two handles point in opposite directions (a smooth node).
fn is_smooth(node: &PathNode) -> bool {
    let [a, b] = [node.handle_in, node.handle_out];
    let (la, lb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
    la > 0.0 && lb > 0.0 && (a[0] * b[0] + a[1] * b[1]) / (la * lb) < -0.9998
}

impl PenTool {
    /// Whether a path is being drawn.
    pub fn is_drawing(&self) -> bool {
        !self.drawing.is_empty()
    }

    /// Whether a drag is moving a node or handle of a stored path.
    pub fn is_editing(&self) -> bool {
        matches!(self.grab, Some(g) if g != Grab::NewNode)
    }

    /// Applies this frame's pointer and keys to `canvas`; returns the texels that changed.
    pub fn apply(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        canvas: &mut Canvas,
        view: View,
        mode: PathMode,
    ) -> DirtyRect {
        let scale = canvas.profile().width() as f64;
        let to_units = |pos: Pos2| {
            let t = view.to_texel(pos);
            [t[0] as f64 / scale, t[1] as f64 / scale]
        };
        let (pressed, down, released, pointer, keys) = ui.input(|i| {
            (
                i.pointer.primary_pressed(),
                i.pointer.primary_down(),
                i.pointer.primary_released(),
                i.pointer.latest_pos(),
                (
                    i.key_pressed(egui::Key::Enter),
                    i.key_pressed(egui::Key::Escape),
                    i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace),
                ),
            )
        });
        // Alt as held, or as the press reports it.
        let alt = ui.input(|i| {
            i.modifiers.alt
                || i.events.iter().any(|e| {
                    matches!(e, egui::Event::PointerButton { pressed: true, modifiers, .. } if modifiers.alt)
                })
        });
        let mut changed = DirtyRect::EMPTY;
        let (enter, escape, delete) =
            if ui.ctx().egui_wants_keyboard_input() { (false, false, false) } else { keys };
        if escape {
            self.drawing.clear();
            self.grab = None;
        }
        if enter && self.drawing.len() >= 2 {
            changed = changed.union(self.close(canvas, mode));
        }
        if delete
            && !self.is_drawing()
            && let Some(index) = self.selected
            && index < canvas.paths().len()
        {
            let mut paths = canvas.paths().to_vec();
            match self.selected_node.take() {
                Some(node) if paths[index].nodes.len() > 2 && node < paths[index].nodes.len() => {
                    paths[index].nodes.remove(node);
                }
                _ => {
                    paths.remove(index);
                    self.selected = None;
                }
            }
            changed = changed.union(canvas.set_paths(paths));
        }

        // Nodes within the grab radius of the axis land on it: revolved outlines start and end there.
        let snapped = |at: [f64; 2]| {
            if ((at[0] * scale) as f32 * view.zoom).abs() <= GRAB_POINTS { [0.0, at[1]] } else { at }
        };
        let Some(pointer) = pointer else { return changed };
        if pressed && response.hovered() {
            let at = snapped(to_units(pointer));
            if self.is_drawing() {
                let first = view.to_screen(self.texel_point(self.drawing[0].point, scale));
                if self.drawing.len() >= 2 && first.distance(pointer) <= GRAB_POINTS {
                    changed = changed.union(self.close(canvas, mode));
                } else {
                    self.drawing.push(PathNode::corner(at));
                    self.grab = Some(Grab::NewNode);
                }
            } else if let Some(grab) = self.hit(canvas.paths(), view, scale, pointer) {
                if let (true, Grab::Point { path, node }) = (alt, grab) {
                    let mut paths = canvas.paths().to_vec();
                    paths[path].toggle_smooth(node);
                    changed = changed.union(canvas.set_paths(paths));
                } else {
                    canvas.begin_path_edit();
                    self.grab = Some(grab);
                }
            } else if let Some((path, segment, t)) = self.hit_outline(canvas.paths(), view, scale, pointer) {
                // The new node is grabbed at once: inserting and dragging it is one undo step.
                canvas.begin_path_edit();
                let mut paths = canvas.paths().to_vec();
                let node = paths[path].insert_node(segment, t);
                changed = changed.union(canvas.edit_paths(paths));
                self.selected_node = Some(node);
                self.grab = Some(Grab::Point { path, node });
            } else {
                self.selected = None;
                self.selected_node = None;
                self.drawing.push(PathNode::corner(at));
                self.grab = Some(Grab::NewNode);
            }
        }
        if down && let Some(grab) = self.grab {
            let at = to_units(pointer);
            let at = if matches!(grab, Grab::Point { .. }) { snapped(at) } else { at };
            if grab == Grab::NewNode {
                if let Some(node) = self.drawing.last_mut() {
                    let out = [at[0] - node.point[0], at[1] - node.point[1]];
                    // A drag shorter than half the grab radius (on screen, from the press) keeps a
                    // corner, also where the node snapped onto the axis.
                    let origin = ui.input(|i| i.pointer.press_origin()).unwrap_or(pointer);
                    let long_enough = origin.distance(pointer) > GRAB_POINTS * 0.5;
                    *node = if long_enough {
                        PathNode::smooth(node.point, out)
                    } else {
                        PathNode::corner(node.point)
                    };
                }
            } else {
                let mut paths = canvas.paths().to_vec();
                if move_grabbed(&mut paths, grab, at) {
                    changed = changed.union(canvas.edit_paths(paths));
                }
            }
        }
        if released {
            if self.is_editing() {
                canvas.end_path_edit();
            }
            self.grab = None;
        }
        changed
    }

    fn texel_point(&self, point: [f64; 2], scale: f64) -> [f32; 2] {
        [(point[0] * scale) as f32, (point[1] * scale) as f32]
    }

    /// Ends the path being drawn, adding it to the canvas's paths as one undo step.
    fn close(&mut self, canvas: &mut Canvas, mode: PathMode) -> DirtyRect {
        let nodes = std::mem::take(&mut self.drawing);
        self.grab = None;
        let path = ProfilePath { nodes, mode };
        if path.validate().is_err() {
            return DirtyRect::EMPTY;
        }
        let mut paths = canvas.paths().to_vec();
        paths.push(path);
        self.selected = Some(paths.len() - 1);
        canvas.set_paths(paths)
    }

    /// The node or handle under `pointer`: the selected path's handles first, then any node.
    fn hit(&mut self, paths: &[ProfilePath], view: View, scale: f64, pointer: Pos2) -> Option<Grab> {
        let near =
            |point: [f64; 2]| view.to_screen(self.texel_point(point, scale)).distance(pointer) <= GRAB_POINTS;
        if let Some(path) = self.selected.filter(|&p| p < paths.len()) {
            for (node, n) in paths[path].nodes.iter().enumerate() {
                let tip = |h: [f64; 2]| [n.point[0] + h[0], n.point[1] + h[1]];
                if n.handle_out != [0.0; 2] && near(tip(n.handle_out)) {
                    return Some(Grab::HandleOut { path, node });
                }
                if n.handle_in != [0.0; 2] && near(tip(n.handle_in)) {
                    return Some(Grab::HandleIn { path, node });
                }
            }
        }
        // The newest path wins where several overlap.
        for (path, p) in paths.iter().enumerate().rev() {
            if let Some(node) = p.nodes.iter().position(|n| near(n.point)) {
                self.selected = Some(path);
                self.selected_node = Some(node);
                return Some(Grab::Point { path, node });
            }
        }
        None
    }

    /// The point of the selected path's outline under `pointer`: (path, segment, parameter).
    fn hit_outline(
        &self,
        paths: &[ProfilePath],
        view: View,
        scale: f64,
        pointer: Pos2,
    ) -> Option<(usize, usize, f64)> {
        const SAMPLES: usize = 64;
        let path = self.selected.filter(|&p| p < paths.len())?;
        let mut best: Option<(f32, usize, f64)> = None;
        for (segment, control) in paths[path].segments().enumerate() {
            for k in 1..SAMPLES {
                let t = k as f64 / SAMPLES as f64;
                let distance =
                    view.to_screen(self.texel_point(cubic_at(control, t), scale)).distance(pointer);
                if distance <= GRAB_POINTS && best.is_none_or(|(d, _, _)| distance < d) {
                    best = Some((distance, segment, t));
                }
            }
        }
        best.map(|(_, segment, t)| (path, segment, t))
    }

    /// Draws every path, the selected one's nodes and handles, and the path being drawn.
    pub fn draw(
        &self,
        painter: &egui::Painter,
        paths: &[ProfilePath],
        view: View,
        scale: f64,
        pointer: Option<Pos2>,
    ) {
        let screen = |p: [f64; 2]| view.to_screen(self.texel_point(p, scale));
        for (index, path) in paths.iter().enumerate() {
            let colour = match path.mode {
                PathMode::Add => Color32::from_rgb(255, 170, 40),
                PathMode::Cut => Color32::from_rgb(90, 200, 255),
            };
            let selected = self.selected == Some(index);
            let points = outline_points(path.segments(), &screen);
            painter
                .add(egui::Shape::closed_line(points, Stroke::new(if selected { 2.0 } else { 1.2 }, colour)));
            if selected {
                draw_nodes(painter, &path.nodes, &screen, colour);
            }
        }
        if self.is_drawing() {
            let colour = Color32::from_rgb(255, 240, 120);
            let open = ProfilePath { nodes: self.drawing.clone(), mode: PathMode::Add };
            let count = open.nodes.len();
            let mut points = outline_points(open.segments().take(count.saturating_sub(1)), &screen);
            if points.is_empty() {
                points.push(screen(open.nodes[0].point));
            }
            if let Some(pointer) = pointer.filter(|_| self.grab.is_none()) {
                points.push(pointer);
            }
            painter.add(egui::Shape::line(points, Stroke::new(1.5, colour)));
            draw_nodes(painter, &self.drawing, &screen, colour);
        }
    }
}

/// The outline of `segments` as screen points (24 per segment: enough at any zoom for display).
fn outline_points(
    segments: impl Iterator<Item = [[f64; 2]; 4]>,
    screen: &impl Fn([f64; 2]) -> Pos2,
) -> Vec<Pos2> {
    let mut points = Vec::new();
    for control in segments {
        points.extend((0..24).map(|k| screen(cubic_at(control, k as f64 / 24.0))));
        points.push(screen(control[3]));
    }
    points
}

fn draw_nodes(
    painter: &egui::Painter,
    nodes: &[PathNode],
    screen: &impl Fn([f64; 2]) -> Pos2,
    colour: Color32,
) {
    for node in nodes {
        let at = screen(node.point);
        for handle in [node.handle_in, node.handle_out] {
            if handle != [0.0; 2] {
                let tip = screen([node.point[0] + handle[0], node.point[1] + handle[1]]);
                painter.line_segment([at, tip], Stroke::new(1.0, colour.gamma_multiply(0.7)));
                painter.circle_filled(tip, 3.5, colour);
            }
        }
        let square = egui::Rect::from_center_size(at, vec2(7.0, 7.0));
        painter.rect_filled(square, 0.0, Color32::from_gray(30));
        painter.rect_stroke(square, 0.0, Stroke::new(1.5, colour), egui::StrokeKind::Middle);
    }
}

/// Moves what `grab` holds to `at` (width units); returns whether anything moved.
fn move_grabbed(paths: &mut [ProfilePath], grab: Grab, at: [f64; 2]) -> bool {
    let (Grab::Point { path, node } | Grab::HandleIn { path, node } | Grab::HandleOut { path, node }) = grab
    else {
        return false;
    };
    let Some(n) = paths.get_mut(path).and_then(|p| p.nodes.get_mut(node)) else { return false };
    let before = *n;
    let offset = [at[0] - n.point[0], at[1] - n.point[1]];
    let smooth = is_smooth(n);
    let turn_other = |other: [f64; 2]| {
        // The other handle keeps its length and lies opposite the dragged one.
        let length = other[0].hypot(other[1]);
        let dragged = offset[0].hypot(offset[1]);
        if dragged > 0.0 { [-offset[0] / dragged * length, -offset[1] / dragged * length] } else { other }
    };
    match grab {
        Grab::Point { .. } => n.point = at,
        Grab::HandleIn { .. } => {
            if smooth {
                n.handle_out = turn_other(n.handle_out);
            }
            n.handle_in = offset;
        }
        Grab::HandleOut { .. } => {
            if smooth {
                n.handle_in = turn_other(n.handle_in);
            }
            n.handle_out = offset;
        }
        Grab::NewNode => {}
    }
    *n != before
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dragging_a_smooth_handle_turns_the_other_and_keeps_its_length() {
        let mut paths = vec![ProfilePath {
            nodes: vec![PathNode::smooth([0.5, 0.5], [0.1, 0.0]), PathNode::corner([0.2, 0.8])],
            mode: PathMode::Add,
        }];
        assert!(move_grabbed(&mut paths, Grab::HandleOut { path: 0, node: 0 }, [0.5, 0.7]));
        let node = paths[0].nodes[0];
        assert!((node.handle_out[1] - 0.2).abs() < 1e-12);
        assert!((node.handle_in[0]).abs() < 1e-12 && (node.handle_in[1] + 0.1).abs() < 1e-12);
        assert!(!move_grabbed(&mut paths, Grab::Point { path: 3, node: 0 }, [0.0, 0.0]));
    }

    #[test]
    fn a_corner_stays_a_corner_when_one_handle_is_pulled() {
        let mut node = PathNode::corner([0.0, 0.0]);
        node.handle_out = [0.1, 0.0];
        assert!(!is_smooth(&node));
        let mut paths =
            vec![ProfilePath { nodes: vec![node, PathNode::corner([1.0, 1.0])], mode: PathMode::Cut }];
        move_grabbed(&mut paths, Grab::HandleOut { path: 0, node: 0 }, [0.0, 0.3]);
        assert_eq!(paths[0].nodes[0].handle_in, [0.0, 0.0]);
    }
}
