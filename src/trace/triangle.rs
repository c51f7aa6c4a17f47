//! Triangles in a BVH: the nearest ray hit with its barycentric coordinates,
//! for meshes and for the tessellation of patches.

use super::bvh::{Aabb, Bvh};
use super::ray::{Ray, Segment};
use glam::Vec3;

/// How far outside a triangle (in barycentric units) a hit still counts.
/// Neighbouring triangles then overlap by a sliver instead of leaving
/// rounding gaps along their shared edge: rays aimed exactly at an edge
/// cannot fall through (the nearest of the two hits is kept).
pub const EDGE_SLACK: f32 = 1e-5;

/// A hit on triangle `id` (its index as given) at `origin + t·dir`, with
/// barycentrics: the point is `(1 − b1 − b2)·a + b1·b + b2·c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// The triangle's index in the list it was built from.
    pub id: u32,
    /// Ray parameter.
    pub t: f32,
    /// Weight of the second corner.
    pub b1: f32,
    /// Weight of the third corner.
    pub b2: f32,
}

/// Corner a and edges b − a, c − a, stored for Möller–Trumbore.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stored {
    a: Vec3,
    ab: Vec3,
    ac: Vec3,
}

/// Triangles stored in BVH leaf order.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangles {
    stored: Vec<Stored>,
    bvh: Bvh,
}

impl Triangles {
    /// The triangles with these corners, indexed by position.
    pub fn new(corners: &[[Vec3; 3]]) -> Triangles {
        let boxes: Vec<Aabb> = corners.iter().map(|c| Aabb::of(c)).collect();
        let bvh = Bvh::build(&boxes);
        let stored = (bvh.order.iter())
            .map(|&i| {
                let [a, b, c] = corners[i as usize];
                Stored {
                    a,
                    ab: b - a,
                    ac: c - a,
                }
            })
            .collect();
        Triangles { stored, bvh }
    }

    /// How many triangles.
    pub fn len(&self) -> usize {
        self.stored.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.stored.is_empty()
    }

    /// The box around every triangle.
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// Walk the triangles the ray hits within (t_min, t_max), nearest
    /// boxes first: `accept(hit, t_max)` turns a triangle hit into the t of
    /// an accepted hit below `t_max` (a patch refines it; a mesh keeps it),
    /// or rejects it. With `any`, stops at the first accepted hit. Returns
    /// whether any hit was accepted.
    #[inline]
    pub fn walk(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        any: bool,
        mut accept: impl FnMut(TriangleHit, f32) -> Option<f32>,
    ) -> bool {
        self.bvh
            .traverse(ray, t_min, t_max, any, |position, t_max| {
                let hit = intersect(&self.stored[position as usize], ray, t_min, t_max)?;
                let id = self.bvh.order[position as usize];
                accept(TriangleHit { id, ..hit }, t_max)
            })
    }

    /// [`Triangles::walk`] with `any` for each of `segments` (at most
    /// sixteen, a packet) whose bit is set in `open`, the rays walking together:
    /// `accept(k, hit, t_max)` for segment k's hits; returns the mask of
    /// the segments with an accepted hit.
    #[inline(always)]
    pub fn any_packet(
        &self,
        segments: &[Segment],
        open: u32,
        mut accept: impl FnMut(usize, TriangleHit, f32) -> bool,
    ) -> u32 {
        self.bvh.traverse_any_packet(segments, open, |k, position| {
            let Segment { ray, t_min, t_max } = &segments[k];
            intersect(&self.stored[position as usize], ray, *t_min, *t_max).is_some_and(|hit| {
                let id = self.bvh.order[position as usize];
                accept(k, TriangleHit { id, ..hit }, *t_max)
            })
        })
    }

    /// The nearest triangle hit within (t_min, t_max).
    pub fn nearest(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<TriangleHit> {
        let mut nearest = None;
        self.walk(ray, t_min, t_max, false, |hit, _| {
            nearest = Some(hit);
            Some(hit.t)
        });
        nearest
    }
}

/// Möller–Trumbore (1997), with [`EDGE_SLACK`]; `id` is left 0.
#[inline]
fn intersect(tri: &Stored, ray: &Ray, t_min: f32, t_max: f32) -> Option<TriangleHit> {
    let p = ray.dir.cross(tri.ac);
    let det = tri.ab.dot(p);
    if det.abs() < f32::MIN_POSITIVE {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - tri.a;
    let b1 = s.dot(p) * inv;
    if !(-EDGE_SLACK..=1.0 + EDGE_SLACK).contains(&b1) {
        return None;
    }
    let q = s.cross(tri.ab);
    let b2 = ray.dir.dot(q) * inv;
    if b2 < -EDGE_SLACK || b1 + b2 > 1.0 + EDGE_SLACK {
        return None;
    }
    let t = tri.ac.dot(q) * inv;
    (t > t_min && t < t_max).then_some(TriangleHit { id: 0, t, b1, b2 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (tests need no rand crate).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn vec(&mut self) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0
        }
    }

    fn brute_force(corners: &[[Vec3; 3]], ray: &Ray) -> Option<TriangleHit> {
        let mut best: Option<TriangleHit> = None;
        for (id, [a, b, c]) in corners.iter().enumerate() {
            let stored = Stored {
                a: *a,
                ab: *b - *a,
                ac: *c - *a,
            };
            let t_max = best.map_or(f32::INFINITY, |h| h.t);
            if let Some(hit) = intersect(&stored, ray, 0.0, t_max) {
                best = Some(TriangleHit {
                    id: id as u32,
                    ..hit
                });
            }
        }
        best
    }

    #[test]
    fn bvh_finds_the_same_nearest_hits_as_brute_force() {
        let mut rng = Lcg(7);
        // A soup of 3000 random small and large triangles in [−1, 1]³.
        let corners: Vec<[Vec3; 3]> = (0..3000)
            .map(|i| {
                let a = rng.vec();
                let size = if i % 10 == 0 { 0.8 } else { 0.08 };
                [a, a + size * rng.vec(), a + size * rng.vec()]
            })
            .collect();
        let triangles = Triangles::new(&corners);
        let mut hits = 0;
        for _ in 0..2000 {
            let origin = 3.0 * rng.vec();
            let ray = Ray {
                origin,
                dir: (0.5 * rng.vec() - origin).normalize(),
            };
            let expected = brute_force(&corners, &ray);
            let found = triangles.nearest(&ray, 0.0, f32::INFINITY);
            assert_eq!(found, expected, "ray {ray:?}");
            hits += usize::from(found.is_some());
        }
        assert!(
            hits > 500,
            "only {hits} rays hit: the test would prove little"
        );
    }

    /// Any-hit walks (on the 4-wide tree) answer as brute force does, in
    /// and out of a bounded interval.
    #[test]
    fn any_hit_walks_agree_with_brute_force() {
        let mut rng = Lcg(9);
        let corners: Vec<[Vec3; 3]> = (0..3000)
            .map(|_| {
                let a = rng.vec();
                [a, a + 0.1 * rng.vec(), a + 0.1 * rng.vec()]
            })
            .collect();
        let triangles = Triangles::new(&corners);
        let mut occluded = 0;
        for k in 0..3000 {
            let origin = 2.0 * rng.vec();
            let ray = Ray {
                origin,
                dir: (0.5 * rng.vec() - origin).normalize(),
            };
            let t_max = if k % 2 == 0 { f32::INFINITY } else { 1.5 };
            let expected = brute_force(&corners, &ray).is_some_and(|h| h.t < t_max);
            let found = triangles.walk(&ray, 0.0, t_max, true, |hit, _| Some(hit.t));
            assert_eq!(found, expected, "ray {ray:?}, t_max {t_max}");
            occluded += usize::from(found);
        }
        assert!(
            (500..2500).contains(&occluded),
            "{occluded} of 3000 rays blocked: the test would prove little"
        );
    }

    #[test]
    fn a_ray_through_a_shared_edge_hits() {
        let (a, b, c, d) = (Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0));
        let triangles = Triangles::new(&[[a, b, c], [b, d, c]]);
        for k in 1..100 {
            let s = k as f32 / 100.0;
            let on_edge = b + s * (c - b);
            let ray = Ray {
                origin: on_edge + Vec3::new(0.3, -0.2, 2.0),
                dir: Vec3::ZERO,
            };
            let ray = Ray {
                dir: (on_edge - ray.origin).normalize(),
                ..ray
            };
            assert!(
                triangles.nearest(&ray, 0.0, f32::INFINITY).is_some(),
                "s = {s}"
            );
        }
    }
}
