//! The sphere: its roots in f64 (or SIMD packets, over [`Real`]) without
//! cancellation, and its hits.

use super::{Candidate, accept, turns};
use crate::math::{Real, Vector3};
use crate::trace::ray::{Hit, Ray};
use glam::Vec3;
use std::f64::consts::PI;

/// Both ray parameters at which the ray's line meets the sphere, ascending.
///
/// Solves `|f + t d|² = r²` with `f = o − c`, i.e. `a t² + 2 b t + c = 0`
/// with `a = d·d`, `b = f·d`, `c = f·f − r²`. The quarter discriminant
/// `b² − a c` is computed as `a (r² − |f − (b/a) d|²)` (Ray Tracing Gems
/// ch. 7), which avoids the cancellation of `b² − a c` when the origin is far
/// away, and the roots as `q / a` and `c / q` with `q = −(b + sign(b) √disc)`,
/// which avoids the cancellation of `−b ± √disc`. Three divisions and a
/// square root: 1/a once, the rest multiplied by it.
///
/// Written over [`Real`] so that the packet kernel solves four rays at once
/// (`f64x4`) with the same arithmetic as one ray (`f64`): the roots, and a
/// mask of the rays that meet the sphere at all. Inlined into the packet
/// kernel's SIMD clones (see `crate::math::simd`).
#[inline(always)]
pub fn sphere_roots<R: Real>(
    center: Vector3<R>,
    radius: R,
    origin: Vector3<R>,
    dir: Vector3<R>,
) -> ([R; 2], R::Mask) {
    let zero = R::splat(0.0);
    let f = origin - center;
    let a = dir.length_squared();
    let inverse_a = R::splat(1.0) / a;
    let b = f.dot(dir);
    let perp = f - dir * (b * inverse_a);
    let quarter_disc = a * (radius * radius - perp.length_squared());
    // Comparisons are false for NaN, so degenerate input is rejected too.
    let meets = quarter_disc.ge(zero) & a.gt(zero) & radius.gt(zero);
    let q = -(b + b.signum() * quarter_disc.sqrt());
    let t0 = q * inverse_a;
    // q = 0 only for a tangent ray starting at its tangent point: a double root at 0.
    let t1 = R::select(q.eq(zero), t0, (f.length_squared() - radius * radius) / q);
    let ascending = t0.le(t1);
    (
        [R::select(ascending, t0, t1), R::select(ascending, t1, t0)],
        meets,
    )
}

/// The nearest valid sphere hit in `(t_min, t_max)`, without uv.
pub fn sphere_candidate(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Candidate> {
    let (center, radius) = (center.as_dvec3(), f64::from(radius));
    let (origin, dir) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    let (roots, meets) = sphere_roots(center.into(), radius, origin.into(), dir.into());
    if !meets {
        return None;
    }
    roots.into_iter().find_map(|t| {
        let (t, point) = accept(ray, t, t_min, t_max)?;
        // An f32 radius squared stays far inside f64's range: no need to
        // divide by it before normalising.
        let normal = (point - center).try_normalize()?;
        Some(Candidate { t, point, normal })
    })
}

/// Nearest hit of `ray` with the sphere `|p − center| = radius`, solving
/// `|o + t d − center|² = radius²` for t (see [`sphere_roots`]); uv as
/// documented on [`Shape::Sphere`].
pub(super) fn intersect_sphere(
    center: Vec3,
    radius: f32,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Hit> {
    let hit = sphere_candidate(center, radius, ray, t_min, t_max)?;
    let n = hit.normal;
    Some(hit.into_hit(turns(n.z, n.x), n.y.clamp(-1.0, 1.0).acos() / PI))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::shapes::Shape;
    use crate::trace::shapes::testing::*;
    use glam::{DVec3, Vec2};
    use std::f64::consts::{PI, TAU};

    #[test]
    fn sphere_rays_aimed_at_known_points_recover_point_normal_and_uv() {
        let mut rng = Rng(1);
        let mut worst = Worst::default();
        for _ in 0..5000 {
            let center = rng.cube(10.0).as_vec3();
            let radius = rng.uniform(0.5, 2.0) as f32;
            let shape = Shape::Sphere { center, radius };
            let theta = rng.uniform(0.05, PI - 0.05);
            let phi = rng.uniform(-PI + 0.05, PI - 0.05);
            let n = DVec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            let p = center.as_dvec3() + f64::from(radius) * n;
            let ray = incoming_ray(&mut rng, p, n, 0.2);
            let hit = shape.intersect(&ray, 0.0, INF).expect("aimed ray hits");
            assert_valid(&hit, 0.0, INF);
            worst.record(&shape, &ray, &hit, p, [0.5 + phi / TAU, theta / PI]);
        }
        worst.check("sphere aimed");
    }

    #[test]
    fn sphere_tangent_and_barely_missing_rays() {
        let shape = sphere(Vec3::ZERO, 1.0);
        // Exactly tangent (all values exact in f32): a hit with the tangent normal.
        let tangent = ray_from(Vec3::new(-10.0, 1.0, 0.0), Vec3::X);
        let hit = shape
            .intersect(&tangent, 0.0, INF)
            .expect("tangent ray hits");
        assert_valid(&hit, 0.0, INF);
        assert_eq!(hit.point, Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(hit.normal, Vec3::Y);
        // One f32 ulp further out misses.
        let above = ray_from(Vec3::new(-10.0, 1.0 + f32::EPSILON, 0.0), Vec3::X);
        assert_eq!(shape.intersect(&above, 0.0, INF), None);
        assert!(!shape.occludes(&above, 0.0, INF));
    }

    #[test]
    fn sphere_grazing_rays_give_unit_normals_nearly_perpendicular_to_the_ray() {
        let mut rng = Rng(2);
        let (mut hits, mut misses) = (0, 0);
        for i in 0..20000 {
            let center = rng.cube(10.0);
            let radius = rng.uniform(0.5, 2.0);
            let shape = sphere(center.as_vec3(), radius as f32);
            let (c, r) = (center.as_vec3().as_dvec3(), f64::from(radius as f32));
            let d = rng.unit();
            let side = d.any_orthonormal_pair().0;
            let offset = if i % 2 == 0 { 1.0 - 1e-6 } else { 1.0 + 1e-6 };
            let origin = c + side * r * offset - d * rng.uniform(5.0, 100.0);
            let ray = ray_from(origin.as_vec3(), d.as_vec3().normalize());
            // The f32 ray's true closest approach, which rounding moves by ~1e-6.
            let (o, dd) = (ray.origin.as_dvec3(), ray.dir.as_dvec3().normalize());
            let h = ((o - c) - (o - c).dot(dd) * dd).length() / r;
            let hit = shape.intersect(&ray, 0.0, INF);
            assert_eq!(hit.is_some(), shape.occludes(&ray, 0.0, INF));
            if h < 1.0 - 1e-9 {
                let hit = hit.expect("grazing ray inside the silhouette hits");
                assert_valid(&hit, 0.0, INF);
                let cos = hit.normal.as_dvec3().dot(dd).abs();
                let expected = (1.0 - h * h).sqrt();
                assert!(
                    (cos - expected).abs() < 1e-5,
                    "cos {cos} expected {expected}"
                );
                hits += 1;
            } else if h > 1.0 + 1e-9 {
                assert_eq!(hit, None, "ray passing {h} radii from the centre");
                misses += 1;
            }
        }
        assert!(hits > 5000 && misses > 5000, "{hits} hits, {misses} misses");
    }

    #[test]
    fn sphere_respects_t_min_and_t_max() {
        let shape = sphere(Vec3::new(0.0, 0.0, 10.0), 2.0);
        let ray = ray_from(Vec3::ZERO, Vec3::Z);
        let near = shape.intersect(&ray, 0.0, INF).expect("hits near side");
        assert_eq!((near.t, near.normal), (8.0, -Vec3::Z));
        // The interval is open at both ends.
        assert_eq!(shape.intersect(&ray, 0.0, near.t), None);
        let far = shape.intersect(&ray, near.t, INF).expect("hits far side");
        assert_eq!((far.t, far.normal), (12.0, Vec3::Z));
        assert_eq!(shape.intersect(&ray, far.t, INF), None);
        assert_eq!(shape.intersect(&ray, 0.0, 7.9), None);
        // From the centre, only the far side is ahead.
        let inside = ray_from(Vec3::new(0.0, 0.0, 10.0), Vec3::X);
        let exit = shape
            .intersect(&inside, 0.0, INF)
            .expect("hits from inside");
        assert_eq!((exit.t, exit.normal), (2.0, Vec3::X));
        assert_eq!(exit.uv, Vec2::new(0.5, 0.5));
        // A sphere wholly behind the ray is missed.
        let away = ray_from(Vec3::ZERO, -Vec3::Z);
        assert_eq!(shape.intersect(&away, 0.0, INF), None);
    }
}
