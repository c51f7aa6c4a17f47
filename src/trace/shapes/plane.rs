//! The infinite plane, hit from either side.

use super::{Candidate, accept};
use crate::trace::ray::{Hit, Ray};
use glam::Vec3;

/// The plane hit in `(t_min, t_max)`, without uv.
pub(super) fn plane_candidate(
    point: Vec3,
    normal: Vec3,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Candidate> {
    let n = normal.as_dvec3();
    let denom = n.dot(ray.dir.as_dvec3());
    // A parallel ray never meets the plane (or lies in it, which has no single hit).
    if denom == 0.0 {
        return None;
    }
    let t = (point.as_dvec3() - ray.origin.as_dvec3()).dot(n) / denom;
    let (t, hit_point) = accept(ray, t, t_min, t_max)?;
    Some(Candidate {
        t,
        point: hit_point,
        normal: n,
    })
}

/// Hit of `ray` with the plane `(p − point)·normal = 0` from either side,
/// solving `(o + t d − point)·normal = 0`, i.e.
/// `t = (point − o)·normal / (d·normal)`; None when `d·normal = 0`. The
/// normal returned is `normal` itself; uv as documented on [`Shape::Plane`].
pub(super) fn intersect_plane(
    point: Vec3,
    normal: Vec3,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Hit> {
    let hit = plane_candidate(point, normal, ray, t_min, t_max)?;
    let (e1, e2) = hit.normal.try_normalize()?.any_orthonormal_pair();
    let local = hit.point - point.as_dvec3();
    let fract = |x: f64| x - x.floor();
    Some(hit.into_hit(fract(local.dot(e1)), fract(local.dot(e2))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::shapes::Shape;
    use crate::trace::shapes::testing::*;

    #[test]
    fn plane_rays_aimed_at_known_points_recover_point_normal_and_uv() {
        let mut rng = Rng(3);
        let mut worst = Worst::default();
        for i in 0..5000 {
            let (point, normal) = (rng.cube(10.0).as_vec3(), rng.unit_f32());
            let shape = Shape::Plane { point, normal };
            let (e1, e2) = normal.as_dvec3().normalize().any_orthonormal_pair();
            let (a, b) = (rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0));
            if [a, b].iter().any(|x| (x - x.round()).abs() < 1e-3) {
                continue; // too close to the uv seam to compare mod 1
            }
            let p = point.as_dvec3() + a * e1 + b * e2;
            let side = if i % 2 == 0 { 1.0 } else { -1.0 };
            let ray = incoming_ray(&mut rng, p, side * normal.as_dvec3(), 0.2);
            let hit = shape.intersect(&ray, 0.0, INF).expect("aimed ray hits");
            assert_valid(&hit, 0.0, INF);
            assert_eq!(
                hit.normal, normal,
                "the plane's own normal, from either side"
            );
            worst.record(&shape, &ray, &hit, p, [a - a.floor(), b - b.floor()]);
        }
        worst.check("plane aimed");
    }

    #[test]
    fn plane_misses_parallel_rays() {
        let shape = plane(Vec3::new(0.0, 1.0, 0.0), Vec3::Y);
        let parallel = ray_from(Vec3::ZERO, Vec3::X);
        assert_eq!(shape.intersect(&parallel, f32::NEG_INFINITY, INF), None);
        let in_plane = ray_from(Vec3::new(0.0, 1.0, 0.0), Vec3::Z);
        assert_eq!(shape.intersect(&in_plane, f32::NEG_INFINITY, INF), None);
        // A nearly parallel ray whose hit overflows f32 is a miss, not an infinity.
        let grazing = ray_from(Vec3::ZERO, Vec3::new(1.0, 1e-40, 0.0));
        assert_eq!(shape.intersect(&grazing, 0.0, INF), None);
    }

    #[test]
    fn plane_respects_t_min_and_t_max() {
        let shape = plane(Vec3::new(0.0, 1.0, 0.0), Vec3::Y);
        let up = ray_from(Vec3::new(0.25, 0.0, -0.5), Vec3::Y);
        let hit = shape.intersect(&up, 0.0, INF).expect("hits from below");
        assert_eq!((hit.t, hit.normal), (1.0, Vec3::Y));
        assert_eq!(shape.intersect(&up, 0.0, 1.0), None);
        assert_eq!(shape.intersect(&up, 1.0, 2.0), None);
        let down = ray_from(Vec3::new(0.0, 3.0, 0.0), -Vec3::Y);
        assert_eq!(shape.intersect(&down, 0.0, INF).map(|h| h.t), Some(2.0));
        let away = ray_from(down.origin, Vec3::Y);
        assert_eq!(shape.intersect(&away, 0.0, INF), None);
    }
}
