//! Ray/shape intersection for the primitives scenes are built from: spheres
//! (`sphere.rs`), planes (`plane.rs`) and tori (`torus.rs`), and (delegated to
//! their own modules) triangle meshes and Bézier patch sets.
//!
//! Every routine works in f64 and rounds to f32 only when it builds the
//! [`Hit`]: the renderer shades very narrow specular highlights from these
//! normals, so they must be accurate well beyond what f32 arithmetic on a ray
//! 100 units long could give.

use std::f64::consts::TAU;

use std::sync::Arc;

use glam::{DVec3, Vec2, Vec3};

mod plane;
mod sphere;
#[cfg(test)]
mod testing;
mod torus;

use plane::{intersect_plane, plane_candidate};
use sphere::intersect_sphere;
pub use sphere::{sphere_candidate, sphere_roots};
use torus::{TorusFrame, intersect_torus, torus_candidate};

use super::bezier::PatchSurface;
use super::bvh::Aabb;
use super::mesh::Mesh;
use super::ray::{Hit, Ray, Segment};

/// A surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// The sphere `|p − center| = radius`.
    ///
    /// uv, from the unit normal `n`: `u = 0.5 + atan2(n.z, n.x) / 2π` is
    /// longitude about the world y-axis (the seam u = 0 ≡ 1 is on the −x
    /// side), `v = acos(n.y) / π` is colatitude (v = 0 at the +y pole).
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius; must be positive (a sphere with radius ≤ 0 is never hit).
        radius: f32,
    },
    /// The infinite plane through `point` with normal `normal`, hit from
    /// either side.
    ///
    /// uv: `u = fract((p − point)·e1)`, `v = fract((p − point)·e2)`, where
    /// `(e1, e2) = normal.normalize().any_orthonormal_pair()` (glam's
    /// Duff et al. 2017 basis, in f64) and `fract(x) = x − floor(x)`, so the
    /// parameterisation repeats every world unit.
    Plane {
        /// A point on the plane; the origin of its uv.
        point: Vec3,
        /// Unit normal; returned unchanged in every [`Hit`], whichever side
        /// the ray comes from.
        normal: Vec3,
    },
    /// The surface at distance `minor_radius` from the circle of radius
    /// `major_radius` about `axis` through `center` (the boundary of the solid
    /// torus; for a spindle torus, `major_radius < minor_radius`, the inner
    /// "lemon" is not part of it).
    ///
    /// uv: in the local frame `(e1, e2, axis)`, `(e1, e2) =
    /// axis.normalize().any_orthonormal_pair()` in f64, with local point
    /// `(x, y, z)` and `ρ = √(x² + y²)`: `u = 0.5 + atan2(y, x) / 2π` is the
    /// angle about the axis, `v = 0.5 + atan2(z, ρ − major_radius) / 2π` the
    /// angle around the tube (v = 0.5 on the outer equator, 0.75 on the top
    /// circle towards +axis, 0 ≡ 1 on the inner equator).
    ///
    /// Where the surface has no normal (the centre of a horn torus,
    /// `major_radius == minor_radius`, and the tips of a spindle torus) the
    /// ray is treated as missing that point.
    Torus {
        /// Centre of the core circle.
        center: Vec3,
        /// Unit axis of symmetry.
        axis: Vec3,
        /// Radius of the core circle (≥ 0).
        major_radius: f32,
        /// Radius of the tube (> 0).
        minor_radius: f32,
    },
    /// A triangle mesh read from an OBJ file ([`super::Mesh`]), shaded from
    /// both sides. uv: the file's texture coordinates.
    Mesh {
        /// The transformed geometry and its BVH.
        mesh: Arc<Mesh>,
    },
    /// Bicubic Bézier patches ([`super::bezier`]), shaded from both sides.
    /// uv: each patch's own parameters.
    Bezier {
        /// The transformed patches and their tessellation.
        surface: Arc<PatchSurface>,
    },
}

impl Shape {
    /// The box around the shape, or None for the plane, which has none.
    pub fn bounds(&self) -> Option<Aabb> {
        let around = |center: Vec3, half: Vec3| Aabb {
            min: center - half,
            max: center + half,
        };
        match *self {
            Shape::Sphere { center, radius } => Some(around(center, Vec3::splat(radius))),
            Shape::Plane { .. } => None,
            // The core circle reaches √(1 − aᵢ²) of its radius along axis
            // i, and the tube its radius further every way.
            Shape::Torus {
                center,
                axis,
                major_radius,
                minor_radius,
            } => {
                let reach = (Vec3::ONE - axis * axis).max(Vec3::ZERO).powf(0.5);
                Some(around(
                    center,
                    major_radius * reach + Vec3::splat(minor_radius),
                ))
            }
            Shape::Mesh { ref mesh } => Some(mesh.bounds()),
            Shape::Bezier { ref surface } => Some(surface.bounds()),
        }
    }

    /// Nearest hit with t in (t_min, t_max), or None.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        match *self {
            Shape::Sphere { center, radius } => intersect_sphere(center, radius, ray, t_min, t_max),
            Shape::Plane { point, normal } => intersect_plane(point, normal, ray, t_min, t_max),
            Shape::Torus {
                center,
                axis,
                major_radius,
                minor_radius,
            } => {
                let torus = TorusFrame::new(center, axis, major_radius, minor_radius)?;
                intersect_torus(&torus, ray, t_min, t_max)
            }
            Shape::Mesh { ref mesh, .. } => mesh.intersect(ray, t_min, t_max),
            Shape::Bezier { ref surface, .. } => surface.intersect(ray, t_min, t_max),
        }
    }

    /// Whether any hit exists with t in (t_min, t_max) (shadow rays; may be
    /// cheaper than intersect).
    ///
    /// Always equal to `self.intersect(ray, t_min, t_max).is_some()`: both run
    /// the same root finding and validation, this one skips the uv.
    pub fn occludes(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        match *self {
            Shape::Sphere { center, radius } => {
                sphere_candidate(center, radius, ray, t_min, t_max).is_some()
            }
            Shape::Plane { point, normal } => {
                plane_candidate(point, normal, ray, t_min, t_max).is_some()
            }
            Shape::Torus {
                center,
                axis,
                major_radius,
                minor_radius,
            } => TorusFrame::new(center, axis, major_radius, minor_radius)
                .and_then(|torus| torus_candidate(&torus, ray, t_min, t_max))
                .is_some(),
            Shape::Mesh { ref mesh, .. } => mesh.occludes(ray, t_min, t_max),
            Shape::Bezier { ref surface, .. } => surface.occludes(ray, t_min, t_max),
        }
    }

    /// [`Shape::occludes`] for each of `segments` (at most sixteen, a packet)
    /// whose bit is set in `open`: the mask of those blocked. Meshes and
    /// patches walk their tree with the rays together; other shapes take
    /// them one by one.
    #[inline(always)]
    pub fn occludes_packet(&self, segments: &[Segment], open: u32) -> u32 {
        match *self {
            Shape::Mesh { ref mesh, .. } => mesh.occludes_packet(segments, open),
            Shape::Bezier { ref surface, .. } => surface.occludes_packet(segments, open),
            _ => (segments.iter().enumerate())
                .filter(|&(k, s)| open & (1 << k) != 0 && self.occludes(&s.ray, s.t_min, s.t_max))
                .fold(0, |blocked, (k, _)| blocked | 1 << k),
        }
    }
}

/// A validated hit before its uv, the only part shadow rays (and shading
/// without textures) do not need.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    /// The ray parameter, strictly inside the interval asked for.
    pub t: f32,
    /// The hit point, in f64.
    pub point: DVec3,
    /// The unit outward normal, in f64.
    pub normal: DVec3,
}

impl Candidate {
    fn into_hit(self, u: f64, v: f64) -> Hit {
        Hit {
            t: self.t,
            point: self.point.as_vec3(),
            normal: self.normal.as_vec3(),
            // Rounding to f32 cannot leave [0, 1]; the clamp only documents it.
            uv: Vec2::new(u as f32, v as f32).clamp(Vec2::ZERO, Vec2::ONE),
        }
    }
}

/// The f32 ray parameter and the f64 hit point for root `t`, if the *rounded*
/// parameter lies strictly inside `(t_min, t_max)` (testing the rounded value
/// is what guarantees callers never see a `t` outside the interval) and the
/// point is finite in f32.
fn accept(ray: &Ray, t: f64, t_min: f32, t_max: f32) -> Option<(f32, DVec3)> {
    let t32 = t as f32;
    if !(t32 > t_min && t32 < t_max) {
        return None;
    }
    let point = ray.origin.as_dvec3() + t * ray.dir.as_dvec3();
    point.as_vec3().is_finite().then_some((t32, point))
}

/// Angle `atan2(y, x)` mapped from [−π, π] to [0, 1].
fn turns(y: f64, x: f64) -> f64 {
    0.5 + y.atan2(x) / TAU
}

#[cfg(test)]
mod tests {
    use super::testing::*;
    use super::*;
    // proptest's prelude has an `Rng` too.
    use super::testing::Rng;
    use proptest::prelude::*;

    fn random_shape(rng: &mut Rng, i: usize) -> Shape {
        match i % 4 {
            0 => sphere(rng.cube(10.0).as_vec3(), rng.uniform(0.1, 5.0) as f32),
            1 => plane(rng.cube(10.0).as_vec3(), rng.unit_f32()),
            2 => random_torus(rng, false).0,
            _ => random_torus(rng, true).0,
        }
    }

    #[test]
    fn random_ray_hits_lie_on_the_surface_with_analytic_normals() {
        let mut rng = Rng(7);
        let mut worst = [0.0f64; 2];
        let mut hits = 0;
        for i in 0..40000 {
            let shape = random_shape(&mut rng, i);
            let origin = rng.cube(100.0);
            let target = rng.cube(12.0);
            let ray = ray_from(origin.as_vec3(), (target - origin).normalize().as_vec3());
            let (t_min, t_max) = (
                rng.uniform(-5.0, 5.0) as f32,
                rng.uniform(0.0, 300.0) as f32,
            );
            let Some(hit) = shape.intersect(&ray, t_min, t_max) else {
                continue;
            };
            assert_valid(&hit, t_min, t_max);
            let p = hit.point.as_dvec3();
            let scale = p.length().max(1.0);
            worst[0] = worst[0].max(sdf(&shape, p).abs() / scale);
            // The f32 rounding of the point alone moves the analytic normal by
            // up to ~|p| 6e-8 / r; the Plane's normal is exact.
            worst[1] = worst[1].max(angle(hit.normal.as_dvec3(), analytic_normal(&shape, p)));
            hits += 1;
        }
        eprintln!(
            "random rays: {hits} hits, residual/|p| {:.2e}, normal {:.2e} rad",
            worst[0], worst[1]
        );
        assert!(hits > 5000, "{hits} hits");
        assert!(worst[0] < 5e-7 && worst[1] < 1e-5, "{worst:?}");
    }

    #[test]
    fn degenerate_shapes_are_never_hit() {
        let shapes = [
            sphere(Vec3::ZERO, 0.0),
            sphere(Vec3::ZERO, -1.0),
            plane(Vec3::ZERO, Vec3::ZERO),
            plane(Vec3::ZERO, Vec3::splat(f32::NAN)),
            torus(Vec3::ZERO, Vec3::ZERO, 1.0, 0.5),
            unit_torus(1.0, 0.0),
            unit_torus(-1.0, 0.5),
            unit_torus(f32::NAN, 0.5),
            unit_torus(f32::INFINITY, 0.5),
        ];
        for shape in shapes {
            let ray = ray_from(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
            assert_eq!(shape.intersect(&ray, 0.0, INF), None, "{shape:?}");
            assert!(!shape.occludes(&ray, 0.0, INF), "{shape:?}");
        }
    }

    #[test]
    fn degenerate_rays_and_intervals_give_none_not_nan() {
        let shapes = [
            sphere(Vec3::ZERO, 1.0),
            plane(Vec3::ZERO, Vec3::Z),
            unit_torus(1.0, 0.5),
        ];
        let from = Vec3::new(0.9, 0.1, -5.0);
        let rays = [
            ray_from(from, Vec3::ZERO),
            ray_from(from, Vec3::splat(f32::NAN)),
            ray_from(Vec3::splat(f32::NAN), Vec3::Z),
            ray_from(Vec3::splat(f32::INFINITY), Vec3::Z),
        ];
        for shape in shapes {
            for ray in rays {
                assert_eq!(shape.intersect(&ray, 0.0, INF), None, "{shape:?} {ray:?}");
            }
            let good = ray_from(from, Vec3::Z);
            assert!(shape.intersect(&good, 0.0, INF).is_some(), "{shape:?}");
            assert_eq!(shape.intersect(&good, f32::NAN, INF), None);
            assert_eq!(shape.intersect(&good, 0.0, f32::NAN), None);
            assert_eq!(shape.intersect(&good, 10.0, 1.0), None);
        }
    }

    fn vec3_in(half: f32) -> impl Strategy<Value = Vec3> {
        (-half..half, -half..half, -half..half).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn unit_vec3() -> impl Strategy<Value = Vec3> {
        vec3_in(1.0)
            .prop_filter("nonzero", |v| v.length() > 0.1)
            .prop_map(Vec3::normalize)
    }

    fn shape_strategy() -> impl Strategy<Value = Shape> {
        prop_oneof![
            (vec3_in(5.0), 0.1f32..3.0)
                .prop_map(|(center, radius)| Shape::Sphere { center, radius }),
            (vec3_in(5.0), unit_vec3()).prop_map(|(point, normal)| Shape::Plane { point, normal }),
            (vec3_in(5.0), unit_vec3(), 0.1f32..2.0, 0.05f32..1.0).prop_map(
                |(center, axis, major, k)| Shape::Torus {
                    center,
                    axis,
                    major_radius: major,
                    minor_radius: major * k,
                }
            ),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        #[test]
        fn occludes_agrees_with_intersect(
            shape in shape_strategy(),
            origin in vec3_in(100.0),
            target in vec3_in(6.0),
            t_min in -5.0f32..50.0,
            length in 0.0f32..200.0,
        ) {
            let ray = Ray { origin, dir: (target - origin).normalize_or(Vec3::X) };
            let t_max = t_min + length;
            let hit = shape.intersect(&ray, t_min, t_max);
            prop_assert_eq!(shape.occludes(&ray, t_min, t_max), hit.is_some());
            if let Some(hit) = hit {
                prop_assert!(hit.t > t_min && hit.t < t_max);
                prop_assert!(hit.normal.is_finite() && hit.uv.is_finite());
            }
        }
    }
}
