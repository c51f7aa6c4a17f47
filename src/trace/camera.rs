//! Camera rays.

use super::ray::Ray;
use crate::scene::{Basis, Camera, Projection};
use glam::Vec3;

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
