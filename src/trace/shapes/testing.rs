//! What the shapes' tests share: a seeded generator, constructors, and
//! reference geometry (signed distances, normals and hits in f64) to check
//! hits against.

use super::Shape;
use crate::trace::ray::{Hit, Ray};
use glam::{DVec3, Vec2, Vec3};

/// SplitMix64, so every randomized test is deterministic and reproducible.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        crate::math::mix(self.0)
    }

    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub(crate) fn cube(&mut self, half: f64) -> DVec3 {
        DVec3::new(
            self.uniform(-half, half),
            self.uniform(-half, half),
            self.uniform(-half, half),
        )
    }

    pub(crate) fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.cube(1.0);
            let l2 = v.length_squared();
            if l2 > 1e-2 && l2 <= 1.0 {
                return v / l2.sqrt();
            }
        }
    }

    /// A unit f32 vector (normalized in f32, as a caller would pass it).
    pub(crate) fn unit_f32(&mut self) -> Vec3 {
        self.unit().as_vec3().normalize()
    }
}

pub(crate) const INF: f32 = f32::INFINITY;

pub(crate) fn ray_from(origin: Vec3, dir: Vec3) -> Ray {
    Ray { origin, dir }
}

pub(crate) fn sphere(center: Vec3, radius: f32) -> Shape {
    Shape::Sphere { center, radius }
}

pub(crate) fn plane(point: Vec3, normal: Vec3) -> Shape {
    Shape::Plane { point, normal }
}

pub(crate) fn torus(center: Vec3, axis: Vec3, major_radius: f32, minor_radius: f32) -> Shape {
    Shape::Torus {
        center,
        axis,
        major_radius,
        minor_radius,
    }
}

// ------------------------------------------------ reference geometry ----

/// The vector from the nearest core-circle point to `p`, in world space,
/// computed without the code under test's frame.
pub(crate) fn torus_offset(center: Vec3, axis: Vec3, major: f32, p: DVec3) -> DVec3 {
    let w = p - center.as_dvec3();
    let a = axis.as_dvec3().normalize();
    let radial = w - w.dot(a) * a;
    w - radial * (f64::from(major) / radial.length())
}

/// Signed distance from `p` to the surface (for a plane: signed distance
/// along its normal).
pub(crate) fn sdf(shape: &Shape, p: DVec3) -> f64 {
    match *shape {
        Shape::Sphere { center, radius } => (p - center.as_dvec3()).length() - f64::from(radius),
        Shape::Plane { point, normal } => (p - point.as_dvec3()).dot(normal.as_dvec3().normalize()),
        Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => torus_offset(center, axis, major_radius, p).length() - f64::from(minor_radius),
        Shape::Mesh { .. } | Shape::Bezier { .. } => unreachable!("quadrics only"),
    }
}

/// The analytic outward unit normal at (or nearest to) `p`.
pub(crate) fn analytic_normal(shape: &Shape, p: DVec3) -> DVec3 {
    match *shape {
        Shape::Sphere { center, .. } => (p - center.as_dvec3()).normalize(),
        Shape::Plane { normal, .. } => normal.as_dvec3().normalize(),
        Shape::Torus {
            center,
            axis,
            major_radius,
            ..
        } => torus_offset(center, axis, major_radius, p).normalize(),
        Shape::Mesh { .. } | Shape::Bezier { .. } => unreachable!("quadrics only"),
    }
}

/// The exact intersection of the (f32) ray near parameter `t0`, by Newton
/// on the signed distance in f64: an independent reference for where the
/// ray, as actually represented, meets the surface.
pub(crate) fn reference_t(shape: &Shape, ray: &Ray, t0: f64) -> f64 {
    let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    let mut t = t0;
    for _ in 0..30 {
        let p = o + t * d;
        t -= sdf(shape, p) / analytic_normal(shape, p).dot(d);
    }
    t
}

/// Angle between two vectors, accurate for small angles.
pub(crate) fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// A ray arriving at `p` from the outside of a surface with normal `n`,
/// at incidence cosine ≥ `min_cos`, from 5 to 100 units away.
pub(crate) fn incoming_ray(rng: &mut Rng, p: DVec3, n: DVec3, min_cos: f64) -> Ray {
    let d = loop {
        let d = rng.unit();
        if d.dot(n) <= -min_cos {
            break d;
        }
    };
    let distance = rng.uniform(5.0, 100.0);
    ray_from((p - distance * d).as_vec3(), d.as_vec3().normalize())
}

/// Worst errors seen over a test.
#[derive(Default, Debug)]
pub(crate) struct Worst {
    /// |hit − aimed point| / (|origin| + distance): includes the f32
    /// rounding of the ray itself, which misses the aimed point slightly.
    pub(crate) point_aimed_rel: f64,
    /// |hit − exact hit of the f32 ray| / max(|point|, 1).
    pub(crate) point_rel: f64,
    /// Signed-distance residual of the returned f32 point / max(|point|, 1).
    pub(crate) residual_rel: f64,
    /// Angle (rad) between the normal and the analytic one at the exact hit.
    pub(crate) normal: f64,
    /// Angle (rad) between the normal and the analytic one at the aimed point.
    pub(crate) normal_aimed: f64,
    /// Largest uv difference from the aimed angles (mod 1).
    pub(crate) uv_aimed: f64,
    pub(crate) count: usize,
}

impl Worst {
    pub(crate) fn record(
        &mut self,
        shape: &Shape,
        ray: &Ray,
        hit: &Hit,
        aimed: DVec3,
        uv: [f64; 2],
    ) {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let exact = o + reference_t(shape, ray, (aimed - o).dot(d) / d.length_squared()) * d;
        let point = hit.point.as_dvec3();
        let scale = point.length().max(1.0);
        let reach = o.length() + (aimed - o).length();
        let normal = hit.normal.as_dvec3();
        let uv_err = |got: f32, want: f64| {
            let e = (f64::from(got) - want).abs();
            e.min(1.0 - e)
        };
        self.point_aimed_rel = self.point_aimed_rel.max((point - aimed).length() / reach);
        self.point_rel = self.point_rel.max((point - exact).length() / scale);
        self.residual_rel = self.residual_rel.max(sdf(shape, point).abs() / scale);
        self.normal = self
            .normal
            .max(angle(normal, analytic_normal(shape, exact)));
        self.normal_aimed = self
            .normal_aimed
            .max(angle(normal, analytic_normal(shape, aimed)));
        let uv_e = uv_err(hit.uv.x, uv[0]).max(uv_err(hit.uv.y, uv[1]));
        self.uv_aimed = self.uv_aimed.max(uv_e);
        self.count += 1;
    }

    /// Prints the figures (visible with `--nocapture`) and checks them.
    pub(crate) fn check(&self, name: &str) {
        eprintln!("{name}: {self:?}");
        assert!(self.count > 100, "{name}: too few hits recorded");
        assert!(self.point_aimed_rel < 2e-6, "{name}: {self:?}");
        assert!(self.point_rel < 1e-6, "{name}: {self:?}");
        assert!(self.residual_rel < 5e-7, "{name}: {self:?}");
        assert!(self.normal < 1e-6, "{name}: {self:?}");
        assert!(self.normal_aimed < 1e-4, "{name}: {self:?}");
        assert!(self.uv_aimed < 1e-4, "{name}: {self:?}");
    }
}

/// Basic sanity every hit must satisfy.
pub(crate) fn assert_valid(hit: &Hit, t_min: f32, t_max: f32) {
    assert!(
        hit.t > t_min && hit.t < t_max,
        "t {} outside ({t_min}, {t_max})",
        hit.t
    );
    assert!(
        hit.point.is_finite() && hit.normal.is_finite() && hit.uv.is_finite(),
        "{hit:?}"
    );
    assert!(
        (hit.normal.as_dvec3().length() - 1.0).abs() < 1e-6,
        "{hit:?}"
    );
    assert!(
        hit.uv.cmpge(Vec2::ZERO).all() && hit.uv.cmple(Vec2::ONE).all(),
        "{hit:?}"
    );
}

/// A random torus (horn if `horn`), with its frame as documented.
pub(crate) fn random_torus(rng: &mut Rng, horn: bool) -> (Shape, [DVec3; 3]) {
    let center = rng.cube(10.0).as_vec3();
    let axis = rng.unit_f32();
    let major = rng.uniform(0.5, 2.0) as f32;
    let minor = if horn {
        major
    } else {
        (f64::from(major) * rng.uniform(0.1, 0.9)) as f32
    };
    let a = axis.as_dvec3().normalize();
    let (e1, e2) = a.any_orthonormal_pair();
    let shape = Shape::Torus {
        center,
        axis,
        major_radius: major,
        minor_radius: minor,
    };
    (shape, [e1, e2, a])
}

pub(crate) fn unit_torus(major: f32, minor: f32) -> Shape {
    torus(Vec3::ZERO, Vec3::Z, major, minor)
}
