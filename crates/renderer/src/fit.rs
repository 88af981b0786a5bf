//! Framing: a camera that shows the whole solid, whatever e, b and repetition do to it.
//!
//! The hull ([`crate::hull::ShapeHull`]) holds every copy of the solid, so a view that holds the
//! hull's corners holds the solid. [`Camera::fitted`] keeps the camera's direction and field of
//! view, and moves its target and distance so that every corner projects inside the picture
//! with a margin ([`FIT_MARGIN`] of the half-width and half-height left free).

use glam::Vec3;

use crate::frame::CameraBasis;
use crate::scene::Camera;
use crate::solid::ShapeBox;

/// The fraction of the picture's half-extent kept free around the solid.
pub const FIT_MARGIN: f32 = 0.08;

impl Camera {
    /// The camera looking the same way with the same field of view, aimed and moved so that
    /// `shape_box`'s hull fills a picture of `aspect` = width / height up to [`FIT_MARGIN`]
    /// on its tighter axis, centred on both.
    pub fn fitted(&self, shape_box: &ShapeBox, aspect: f32) -> Camera {
        let basis = CameraBasis::of(self);
        let corners = shape_box.hull.vertices();
        let tan_y = (0.5 * self.fovy_degrees.to_radians()).tan() * (1.0 - FIT_MARGIN);
        let tan_x = tan_y * aspect.max(1e-3);
        let low = corners.iter().copied().reduce(Vec3::min).unwrap_or(Vec3::ZERO);
        let high = corners.iter().copied().reduce(Vec3::max).unwrap_or(Vec3::ZERO);
        // The distance at which every corner lies inside the picture around `target`, in front
        // of the eye.
        let distance_around = |target: Vec3| {
            corners
                .iter()
                .map(|&corner| {
                    let offset = corner - target;
                    let across = offset.dot(basis.right).abs() / tan_x;
                    let along = offset.dot(basis.up).abs() / tan_y;
                    across.max(along).max(1e-3) - offset.dot(basis.forward)
                })
                .fold(0.0f32, f32::max)
        };
        // Then the target moves to the middle of what that view sees (an oblique view of a tall
        // solid is lopsided), a few times.
        let mut target = 0.5 * (low + high);
        for _ in 0..4 {
            let distance = distance_around(target);
            let eye = target - distance * basis.forward;
            let (mut x_range, mut y_range) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
            for &corner in &corners {
                let offset = corner - eye;
                let depth = offset.dot(basis.forward).max(1e-6);
                let (x, y) = (offset.dot(basis.right) / depth, offset.dot(basis.up) / depth);
                x_range = (x_range.0.min(x), x_range.1.max(x));
                y_range = (y_range.0.min(y), y_range.1.max(y));
            }
            target += distance
                * (0.5 * (x_range.0 + x_range.1) * basis.right + 0.5 * (y_range.0 + y_range.1) * basis.up);
        }
        let eye = target - distance_around(target) * basis.forward;
        Camera { eye: eye.to_array(), target: target.to_array(), fovy_degrees: self.fovy_degrees }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;
    use profile_painter::Profile;

    use super::*;
    use crate::frame::view_from_camera;
    use crate::scene::Params;
    use crate::solid::SolidExtent;

    fn vase() -> Profile {
        Profile::from_fn(64, 128, |i, j| {
            let (r, y) = ((i as f32 + 0.5) / 64.0, 2.0 - (j as f32 + 0.5) / 64.0);
            let radius = 0.25 + 0.15 * (3.0 * y).sin() + 0.1 * y;
            if y > 0.1 && y < 1.8 && r < radius { 1.0 } else { 0.0 }
        })
        .unwrap()
    }

    /// Each hull corner's normalized picture coordinates, both in [−1, 1] inside the picture.
    fn projected(camera: &Camera, shape_box: &ShapeBox, aspect: f32) -> Vec<(f32, f32)> {
        let tan_y = (0.5 * camera.fovy_degrees.to_radians()).tan();
        let view = view_from_camera(camera);
        shape_box
            .hull
            .vertices()
            .iter()
            .map(|v| {
                let p: Vec4 = view * v.extend(1.0);
                let depth = -p.z;
                assert!(depth > 0.0, "a corner behind the eye");
                (p.x / (depth * tan_y * aspect), p.y / (depth * tan_y))
            })
            .collect()
    }

    #[test]
    fn every_corner_of_the_hull_is_in_the_picture_and_the_picture_is_filled() {
        let extent = SolidExtent::of(&vase()).unwrap();
        let cameras = [
            Camera::default(),
            Camera { eye: [0.0, 6.0, 0.5], target: [0.0, 0.5, 0.0], fovy_degrees: 30.0 },
            Camera { eye: [40.0, -3.0, 2.0], target: [0.0, 0.0, 0.0], fovy_degrees: 70.0 },
            Camera { eye: [0.1, 1.0, 0.1], target: [0.0, 1.0, 0.0], fovy_degrees: 50.0 },
        ];
        for params in [
            Params::default(),
            Params { extension: 0.8, ..Params::default() },
            Params { bevel: 2.0, ..Params::default() },
            Params { repeat: [4, 2], ..Params::default() },
        ] {
            let shape_box = extent.shape_box(&params);
            for camera in cameras {
                for aspect in [0.5f32, 4.0 / 3.0, 2.5] {
                    let fitted = camera.fitted(&shape_box, aspect);
                    fitted.validate().unwrap();
                    let points = projected(&fitted, &shape_box, aspect);
                    let reach = points.iter().fold(0.0f32, |m, &(x, y)| m.max(x.abs()).max(y.abs()));
                    assert!(reach <= 1.0 - FIT_MARGIN + 1e-3, "{params:?} {camera:?}: a corner at {reach}");
                    assert!(reach >= 1.0 - FIT_MARGIN - 0.05, "{params:?} {camera:?}: loose, reach {reach}");
                    // The same direction and field of view.
                    let dir = |c: &Camera| (Vec3::from(c.target) - Vec3::from(c.eye)).normalize();
                    assert!(dir(&fitted).dot(dir(&camera)) > 0.9999);
                }
            }
        }
    }
}
