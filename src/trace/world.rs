//! The objects of a scene as a list to intersect: nearest hits and shadow
//! queries. (Scenes here have a handful of quadrics; a list is faster than
//! any hierarchy at that size.)

use super::ray::{Hit, Ray};
use super::shapes::Shape;

/// The nearest hit and the index of the object hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldHit {
    /// The hit.
    pub hit: Hit,
    /// Index of the object in the scene.
    pub object: usize,
}

/// The shapes of a scene.
#[derive(Clone, Debug)]
pub struct World {
    shapes: Vec<Shape>,
}

impl World {
    /// A world of these shapes (object indices are positions in the list).
    pub fn new(shapes: Vec<Shape>) -> World {
        World { shapes }
    }

    /// The shape of object `object`.
    #[inline]
    pub fn shape(&self, object: usize) -> &Shape {
        &self.shapes[object]
    }

    /// The nearest hit with t in (t_min, ∞).
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_min: f32) -> Option<WorldHit> {
        let mut nearest: Option<WorldHit> = None;
        for (object, shape) in self.shapes.iter().enumerate() {
            let t_max = nearest.map_or(f32::INFINITY, |n| n.hit.t);
            if let Some(hit) = shape.intersect(ray, t_min, t_max) {
                nearest = Some(WorldHit { hit, object });
            }
        }
        nearest
    }

    /// Whether anything lies on the ray with t in (t_min, t_max).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.shapes
            .iter()
            .any(|shape| shape.occludes(ray, t_min, t_max))
    }
}
