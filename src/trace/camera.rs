//! Camera rays.

use super::ray::Ray;
use crate::scene::{Basis, Camera, Projection};
use glam::{DVec2, Vec3};

/// Generates the primary ray through any point of the image.
#[derive(Clone, Copy, Debug)]
pub struct RayGenerator {
    origin: Vec3,
    basis: Basis,
    /// Half the view's extent along u at unit distance (perspective) or in
    /// world units (orthographic), and the aspect ratio w/h.
    half_height: f32,
    aspect: f32,
    orthographic: bool,
}

impl RayGenerator {
    /// The generator for `camera` and an image of `width`×`height`.
    pub fn new(camera: &Camera, width: u32, height: u32) -> RayGenerator {
        let (half_height, orthographic) = match camera.projection {
            Projection::Orthographic { height } => (0.5 * height, true),
            Projection::Perspective { fov_deg } => ((0.5 * fov_deg).to_radians().tan(), false),
        };
        RayGenerator {
            origin: camera.eye,
            basis: camera.basis(),
            half_height,
            aspect: width as f32 / height as f32,
            orthographic,
        }
    }

    /// The ray through image position (px, py) in pixels, y downwards: pixel
    /// (i, j) spans [i, i+1)×[j, j+1), its centre is (i + 0.5, j + 0.5), at
    /// the offsets x = ((i + 0.5)/w − 0.5)·height·w/h along r and
    /// y = (0.5 − (j + 0.5)/h)·height along u.
    #[inline]
    pub fn ray(&self, px: f32, py: f32, width: u32, height: u32) -> Ray {
        let x = (px / width as f32 - 0.5) * 2.0 * self.half_height * self.aspect;
        let y = (0.5 - py / height as f32) * 2.0 * self.half_height;
        let offset = x * self.basis.right + y * self.basis.up;
        if self.orthographic {
            Ray {
                origin: self.origin + offset,
                dir: self.basis.forward,
            }
        } else {
            Ray {
                origin: self.origin,
                dir: (self.basis.forward + offset).normalize(),
            }
        }
    }

    /// Where `point` appears in the image, in pixels (x rightwards, y
    /// downwards, as [`RayGenerator::ray`] takes them), in f64: the inverse
    /// of `ray`. None for a point a perspective camera does not see in
    /// front of it (at or behind the plane of its eye).
    pub fn image_position(&self, point: Vec3, width: u32, height: u32) -> Option<DVec2> {
        let v = point.as_dvec3() - self.origin.as_dvec3();
        let along = |axis: Vec3| v.dot(axis.as_dvec3());
        let (mut x, mut y) = (along(self.basis.right), along(self.basis.up));
        if !self.orthographic {
            let depth = along(self.basis.forward);
            // NaN (a point not finite) is not in front either.
            if depth.is_nan() || depth <= 0.0 {
                return None;
            }
            (x, y) = (x / depth, y / depth);
        }
        let half_height = f64::from(self.half_height);
        let half_width = half_height * f64::from(self.aspect);
        Some(DVec2::new(
            (x / (2.0 * half_width) + 0.5) * f64::from(width),
            (0.5 - y / (2.0 * half_height)) * f64::from(height),
        ))
    }

    /// How the ray through (px, py) changes per pixel along x and along y
    /// (its ray differentials, Igehy 1999): an orthographic ray's origin
    /// moves and its direction stays, a perspective ray's direction turns.
    #[inline]
    pub fn differentials(&self, px: f32, py: f32, width: u32, height: u32) -> RayDifferentials {
        let along_x = 2.0 * self.half_height * self.aspect / width as f32 * self.basis.right;
        let along_y = -2.0 * self.half_height / height as f32 * self.basis.up;
        if self.orthographic {
            return RayDifferentials {
                origin: [along_x, along_y],
                dir: [Vec3::ZERO; 2],
            };
        }
        // d = normalize(w), w = forward + offset: ∂d = (∂w − d(d·∂w))/|w|.
        let x = (px / width as f32 - 0.5) * 2.0 * self.half_height * self.aspect;
        let y = (0.5 - py / height as f32) * 2.0 * self.half_height;
        let w = self.basis.forward + x * self.basis.right + y * self.basis.up;
        let (length, d) = (w.length(), w.normalize());
        let turn = |dw: Vec3| (dw - d * d.dot(dw)) / length;
        RayDifferentials {
            origin: [Vec3::ZERO; 2],
            dir: [turn(along_x), turn(along_y)],
        }
    }
}

/// The change of a camera ray per pixel along x and along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayDifferentials {
    /// ∂origin/∂x and ∂origin/∂y.
    pub origin: [Vec3; 2],
    /// ∂dir/∂x and ∂dir/∂y.
    pub dir: [Vec3; 2],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene;

    /// The camera of a timeline with `camera` (JSON) at 64×48.
    fn generator(camera: &str) -> RayGenerator {
        let json = format!(
            r#"{{"name": "c", "frames": 1, "resolution": [64, 48], "camera": {camera},
            "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
            "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}]}}]}}"#
        );
        let scene = scene::parse(&json, "c.json").unwrap();
        RayGenerator::new(&scene.camera, 64, 48)
    }

    #[test]
    fn a_point_on_a_pixel_s_ray_appears_at_that_pixel() {
        for camera in [
            r#"{"type": "perspective", "eye": [1, 2, 5], "target": [0, 0, 0], "fov_deg": 40}"#,
            r#"{"type": "orthographic", "eye": [1, 2, 5], "target": [0, 0, 0], "height": 3}"#,
        ] {
            let rays = generator(camera);
            for (px, py) in [(0.0, 0.0), (31.5, 17.25), (64.0, 48.0), (3.0, 40.0)] {
                let ray = rays.ray(px, py, 64, 48);
                for t in [0.5, 4.0, 30.0] {
                    let at = rays
                        .image_position(ray.origin + t * ray.dir, 64, 48)
                        .unwrap();
                    let off = (at - DVec2::new(px.into(), py.into())).length();
                    assert!(
                        off < 1e-4,
                        "{camera}: ({px}, {py}) at t {t} appears at {at}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_perspective_camera_sees_nothing_behind_its_eye() {
        let rays = generator(r#"{"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0]}"#);
        assert!(
            rays.image_position(Vec3::new(0.0, 0.0, 6.0), 64, 48)
                .is_none()
        );
        assert!(
            rays.image_position(Vec3::new(3.0, 0.0, 5.0), 64, 48)
                .is_none()
        );
        let centre = rays.image_position(Vec3::ZERO, 64, 48).unwrap();
        assert_eq!(centre, DVec2::new(32.0, 24.0));
    }
}
