//! Camera rays.

use super::bvh::Aabb;
use super::ray::Ray;
use super::shapes::Shape;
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
    /// The generator for `camera` and an image of `width`×`height`, of a
    /// scene of `shapes`.
    pub fn new(camera: &Camera, width: u32, height: u32, shapes: &[Shape]) -> RayGenerator {
        let basis = camera.basis();
        let aspect = width as f32 / height as f32;
        let (half_height, origin) = match camera.projection {
            Projection::Orthographic { height: view } => {
                let half = (0.5 * view * aspect, 0.5 * view);
                let start = near_start(camera, basis, (half, view / height as f32), shapes);
                (0.5 * view, start)
            }
            Projection::Perspective { fov_deg } => ((0.5 * fov_deg).to_radians().tan(), None),
        };
        RayGenerator {
            origin: origin.unwrap_or(camera.eye),
            basis,
            half_height,
            aspect,
            orthographic: matches!(camera.projection, Projection::Orthographic { .. }),
        }
    }

    /// Where the rays start (through the image's centre): the eye, or the
    /// point an orthographic camera's rays start from instead.
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// The camera's basis.
    pub fn basis(&self) -> Basis {
        self.basis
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

/// Where an orthographic camera's rays start instead of its eye, if they
/// must: where f32's step at the eye is more than a thousandth of a
/// `pixel`, rays started there are placed no closer than that (past about
/// 33 from the origin for a 512-pixel view 2 across; the frame changes
/// visibly past about 10⁷, and at 10¹⁹ every ray starts from one point).
/// They start then on the line of sight, just before the nearest point of
/// `shapes` within the view (whose half extents are `half`), which an
/// orthographic view may do without changing what it sees: its rays are
/// parallel, and nothing lies between there and the eye. None where the
/// eye is near enough, or no farther than that point, or where a plane
/// reaches behind the eye within the view.
fn near_start(
    camera: &Camera,
    basis: Basis,
    (half, pixel): ((f32, f32), f32),
    shapes: &[Shape],
) -> Option<Vec3> {
    let largest = camera.eye.abs().max_element();
    if largest.next_up() - largest <= 1e-3 * pixel {
        return None;
    }
    // Distances are taken along the line of sight back from the target
    // (the eye's is `eye`), in f64 and without the eye's own large
    // coordinates, which are what f32 cannot add a pixel to.
    let target = camera.target.as_dvec3();
    let [right, up, back] = [basis.right, basis.up, -basis.forward].map(Vec3::as_dvec3);
    let view = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
        .map(|(x, y)| (x * f64::from(half.0), y * f64::from(half.1)));
    let along = |shape: &Shape| -> f64 {
        if let Some(bounds) = shape.bounds() {
            return (bounds.corners().into_iter())
                .map(|c| (c.as_dvec3() - target).dot(back))
                .fold(f64::NEG_INFINITY, f64::max);
        }
        let &Shape::Plane { point, normal } = shape else {
            return f64::INFINITY;
        };
        // Where the ray through (x, y) meets the plane; along the view that
        // is linear in (x, y), so greatest at a corner. A plane along the
        // line of sight is met by no ray.
        let n = normal.as_dvec3();
        if back.dot(n) == 0.0 {
            return f64::NEG_INFINITY;
        }
        let height = (point.as_dvec3() - target).dot(n);
        let meets = |(x, y): (f64, f64)| (height - x * right.dot(n) - y * up.dot(n)) / back.dot(n);
        view.map(meets)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let nearest = shapes.iter().map(along).fold(f64::NEG_INFINITY, f64::max);
    let size = (shapes.iter().filter_map(Shape::bounds).reduce(Aabb::union))
        .map_or(0.0, |b| (b.max - b.min).as_dvec3().length());
    // A step back past the nearest point, a thousandth of the scene's size
    // or of the view's height, the greater.
    let start = nearest + 1e-3 * size.max(f64::from(2.0 * half.1));
    let eye = (camera.eye.as_dvec3() - target).dot(back);
    (start.is_finite() && start < eye).then(|| (target + back * start).as_vec3())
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

    /// The camera of a timeline with `camera` (JSON) at 64×48, of a scene
    /// without bounds.
    fn generator(camera: &str) -> RayGenerator {
        RayGenerator::new(&camera_of(camera), 64, 48, &[])
    }

    /// The camera of a timeline with `camera` (JSON).
    fn camera_of(camera: &str) -> Camera {
        let json = format!(
            r#"{{"name": "c", "frames": 1, "resolution": [64, 48], "camera": {camera},
            "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
            "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}]}}]}}"#
        );
        scene::parse(&json, "c.json").unwrap().camera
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
    fn a_far_orthographic_eye_s_rays_start_just_before_the_scene() {
        let unit = [Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        }];
        let camera = |z: f32| {
            let json = format!(
                r#"{{"type": "orthographic", "eye": [0, 0, {z}], "target": [0, 0, 0], "height": 2.5}}"#
            );
            let unbounded = generator(&json);
            (
                unbounded,
                RayGenerator::new(&camera_of(&json), 64, 48, &unit),
            )
        };
        // Near enough (every shipped timeline's camera), or no bounds: the eye.
        for z in [5.0, 50.0] {
            assert_eq!(camera(z).1.origin(), Vec3::new(0.0, 0.0, z));
        }
        assert_eq!(camera(1e15).0.origin(), Vec3::new(0.0, 0.0, 1e15));
        // A plane nearly along the line of sight reaches behind an eye
        // 10⁷ away at the view's bottom edge (10⁻⁷ of a turn away: met 1.25
        // · 10⁷ back from the target there): the eye, then.
        let tilted = Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::new(0.0, 1.0, 1e-7).normalize(),
        };
        let json =
            r#"{"type": "orthographic", "eye": [0, 0, 1e7], "target": [0, 0, 0], "height": 2.5}"#;
        let rays = RayGenerator::new(&camera_of(json), 64, 48, &[unit[0].clone(), tilted]);
        assert_eq!(rays.origin(), Vec3::new(0.0, 0.0, 1e7));
        // Far: a thousandth of the box's size before its nearest corner.
        for z in [1e7, 1e15, 1e30] {
            let start = camera(z).1.origin();
            assert!(
                (start - Vec3::new(0.0, 0.0, 1.0 + 2e-3 * 3f32.sqrt())).length() < 1e-6,
                "{z}: {start}"
            );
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
