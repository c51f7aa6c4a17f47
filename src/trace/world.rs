//! The objects of a scene as a list to intersect: nearest hits and shadow
//! queries. (Scenes here have a handful of quadrics; a list is faster than
//! any hierarchy at that size.)

use super::bvh::{Aabb, PACKET};
use super::ray::{Hit, Ray, Segment};
use super::shapes::Shape;
use crate::math::simd::Level;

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

    /// The length of the diagonal of a box around every shape but the
    /// planes (∞ where there are only planes): the size of the scene.
    pub fn size(&self) -> f32 {
        let bounds = (self.shapes.iter().filter_map(Shape::bounds)).reduce(Aabb::union);
        bounds.map_or(f32::INFINITY, |b| (b.max - b.min).length())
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

    /// Whether anything lies on each of `segments`, in order, appended to
    /// `answers`: [`World::occluded`]'s answers, with up to [`PACKET`]
    /// rays walking each shape's tree together, in the lanes of `level`.
    pub fn occluded_each(&self, level: Level, segments: &[Segment], answers: &mut Vec<bool>) {
        level.run(Packets {
            world: self,
            segments,
            answers,
        })
    }
}

/// [`World::occluded_each`]'s work, compiled for a SIMD level by
/// [`Level::run`]: a [`pulp::NullaryFnOnce`] rather than a closure, so that
/// its `call` is inlined into the level's clone, down to the lanes of the
/// packets' box tests.
struct Packets<'a> {
    world: &'a World,
    segments: &'a [Segment],
    answers: &'a mut Vec<bool>,
}

impl pulp::NullaryFnOnce for Packets<'_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        for packet in self.segments.chunks(PACKET) {
            let all = (1 << packet.len()) - 1;
            let mut blocked = 0;
            for shape in &self.world.shapes {
                if blocked == all {
                    break;
                }
                blocked |= shape.occludes_packet(packet, all & !blocked);
            }
            (self.answers).extend((0..packet.len()).map(|k| blocked & (1 << k) != 0));
        }
    }
}

impl World {
    /// Whether anything lies on the ray with t in (t_min, t_max).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.shapes
            .iter()
            .any(|shape| shape.occludes(ray, t_min, t_max))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::transform::Transform;
    use crate::trace::bezier::{PatchSurface, TEAPOT_BPT, parse_bpt};
    use crate::trace::mesh::Mesh;
    use glam::Vec3;
    use std::sync::Arc;

    /// A sphere, a plane, a mesh (a fan of triangles) and the teapot.
    fn world() -> World {
        let fan: Vec<Vec3> = (0..13)
            .map(|i| {
                let a = i as f32 * 0.5;
                Vec3::new(1.5 * a.cos(), 0.3 * (3.0 * a).sin(), 1.5 * a.sin() - 3.0)
            })
            .chain([Vec3::new(0.0, 0.2, -3.0)])
            .collect();
        let faces = (0..12).map(|i| [13, i, i + 1]).collect();
        let mesh = Mesh::new(fan, faces, None, None, &Transform::default()).unwrap();
        let teapot = PatchSurface::new(&parse_bpt(TEAPOT_BPT).unwrap(), &Transform::default());
        World::new(vec![
            Shape::Sphere {
                center: Vec3::new(2.5, 0.5, 0.0),
                radius: 0.7,
            },
            Shape::Plane {
                point: Vec3::new(0.0, -1.5, 0.0),
                normal: Vec3::Y,
            },
            Shape::Mesh {
                mesh: Arc::new(mesh),
            },
            Shape::Bezier {
                surface: Arc::new(teapot),
            },
        ])
    }

    /// Shadow rays as a frame casts them, from a grid of points towards
    /// one light, the grid's points on and around the objects; some
    /// bounded, some parallel to an axis.
    fn segments() -> Vec<Segment> {
        let mut segments = Vec::new();
        for (l, light) in [
            Vec3::new(0.3, 0.8, 0.5),
            Vec3::new(-0.7, 0.2, -0.1),
            Vec3::Y,
        ]
        .iter()
        .enumerate()
        {
            for i in 0..40 {
                for j in 0..40 {
                    let origin = Vec3::new(
                        i as f32 * 0.15 - 3.0,
                        -1.4 + (i * j % 7) as f32 * 0.3,
                        j as f32 * 0.15 - 4.0,
                    );
                    let t_max = if (i + j + l) % 5 == 0 {
                        1.5
                    } else {
                        f32::INFINITY
                    };
                    segments.push(Segment {
                        ray: Ray {
                            origin,
                            dir: light.normalize(),
                        },
                        t_min: 0.0,
                        t_max,
                    });
                }
            }
        }
        segments
    }

    #[test]
    fn rays_answered_together_are_answered_as_alone_at_every_level() {
        let (world, segments) = (world(), segments());
        let alone: Vec<bool> = (segments.iter())
            .map(|s| world.occluded(&s.ray, s.t_min, s.t_max))
            .collect();
        let blocked = alone.iter().filter(|&&b| b).count();
        assert!(
            blocked > 500 && blocked + 500 < alone.len(),
            "{blocked} of {}",
            alone.len()
        );
        for level in Level::available() {
            // Also a last packet of fewer than PACKET.
            for count in [segments.len(), segments.len() - 3] {
                let mut answers = vec![true];
                world.occluded_each(level, &segments[..count], &mut answers);
                assert!(answers[0], "answers are appended");
                assert_eq!(answers[1..], alone[..count], "{level:?}");
            }
        }
    }
}
