//! The variance of the normal over a sample's footprint, which specular
//! footprint filtering adds to each lobe's roughness
//! ([`crate::brdf::filtered_specular`], timeline `specular_filter`).
//!
//! A sample's footprint is its share of the pixel: with n stratified samples
//! a cell 1/√n pixels wide, the whole pixel at one sample. Over a cell
//! δ = (δx, δy) uniform in it, the normal moves by ∂N/∂x·δx + ∂N/∂y·δy, whose
//! variance (each δ of variance 1/(12·n)) is
//!
//!   σ² = (|∂N/∂x|² + |∂N/∂y|²) / (12·n).
//!
//! A tilt of the normal by a small angle tilts the half vector off it by the
//! same slope, and a slope-space roughness α² is twice the variance of the
//! slope along each axis (Beckmann), so σ² adds to α² as it is (Kaplanyan et
//! al. 2016, Tokuyoshi and Kaplanyan 2019, who use a wider Gaussian pixel
//! filter; here the filter is the box the reference averages over).
//!
//! ∂N/∂x is the shape's derivative of the normal along the surface (its
//! Weingarten map) applied to ∂P/∂x, the hit point's change from the
//! camera's ray differentials carried to the tangent plane (Igehy 1999):
//! ∂P = ∂O + t·∂D − D·((∂O + t·∂D)·N)/(D·N). The maps are in closed form:
//! the sphere ∂N = ∂P/r, the plane 0, the torus below; on meshes and Bézier
//! patches ∂N comes from the normals of two more rays one cell to the side
//! (their interpolated vertex normals, their patch normals). Only N's change
//! is counted: with the light and the eye at infinity (the paper's case) H
//! is constant, while under a perspective eye E's own change over a pixel is
//! left out. At the grazing rim D·N → 0 and ∂P grows without bound: D·N is
//! kept at least [`MIN_COSINE`], and the widening clamps σ²
//! ([`crate::brdf::KERNEL_ROUGHNESS_MAX`]).

use super::camera::{RayDifferentials, RayGenerator};
use super::ray::Ray;
use super::shapes::Shape;
use super::world::{World, WorldHit};
use crate::brdf::{Real, Vector3};
use glam::Vec3;

/// The variance of a box of one pixel along each axis, 1/12.
pub const PIXEL_VARIANCE: f32 = 1.0 / 12.0;

/// The least |D·N| the footprint's transfer divides by: at the rim the
/// footprint stretches without bound, and this keeps it finite in f32.
pub const MIN_COSINE: f32 = 1e-6;

/// `dp` carried along the ray direction `d` onto the tangent plane of the
/// unit normal `n` (Igehy 1999): dp − d·(dp·n)/(d·n), with |d·n| at least
/// [`MIN_COSINE`].
#[inline(always)]
pub fn to_tangent_plane<R: Real>(dp: Vector3<R>, d: Vector3<R>, n: Vector3<R>) -> Vector3<R> {
    let d_dot_n = d.dot(n);
    let least = R::splat(MIN_COSINE);
    // The sign does not matter (dp·n / d·n keeps it); only the magnitude is bounded.
    let d_dot_n = R::select(d_dot_n.max(-d_dot_n).lt(least), least, d_dot_n);
    dp - d * (dp.dot(n) / d_dot_n)
}

/// The factor of a sphere's σ²: [`PIXEL_VARIANCE`]/(cells·r²), with `cells`
/// the samples that share the pixel.
#[inline]
pub fn sphere_variance_scale(radius: f32, cells: u32) -> f32 {
    PIXEL_VARIANCE / (cells as f32 * radius * radius)
}

/// σ² of a sphere's normal `n` hit along `d`, the hit point's changes per
/// pixel `dp` before their transfer, `scale` from [`sphere_variance_scale`]:
/// the sphere's ∂N = ∂P/r, so σ² = (|∂P/∂x|² + |∂P/∂y|²)·scale. Both kernels
/// call this, so that they agree to the bit.
#[inline(always)]
pub fn sphere_normal_variance<R: Real>(
    n: Vector3<R>,
    d: Vector3<R>,
    dp: [Vector3<R>; 2],
    scale: R,
) -> R {
    let [dx, dy] = dp.map(|dp| to_tangent_plane(dp, d, n));
    (dx.length_squared() + dy.length_squared()) * scale
}

/// The change of a torus's unit outward normal `n` at `point` along the
/// tangent `t`: N = (P − K)/r with K = C + R·ŵ the nearest point of the core
/// circle, ŵ the unit direction of P − C off the axis a at distance ρ, so
/// ∂N = (t − (R/ρ)·(t_w − (ŵ·t)·ŵ))/r with t_w = t − (a·t)·a. 0 where
/// ρ = 0 (a horn torus's centre, which is never hit).
pub fn torus_normal_derivative<R: Real>(
    (center, axis): (Vector3<R>, Vector3<R>),
    (major, minor): (R, R),
    point: Vector3<R>,
    t: Vector3<R>,
) -> Vector3<R> {
    let q = point - center;
    let w = q - axis * q.dot(axis);
    let rho = w.length_squared().sqrt();
    let zero = R::splat(0.0);
    let off_axis = rho.gt(zero);
    let safe_rho = R::select(off_axis, rho, R::splat(1.0));
    let w_hat = w / safe_rho;
    let t_w = t - axis * t.dot(axis);
    let core = (t_w - w_hat * w_hat.dot(t)) * R::select(off_axis, major / safe_rho, zero);
    (t - core) / minor
}

/// σ² of the sample at image position `at` (pixels) with `cells` samples
/// sharing its pixel, which `ray` found at `hit`; `rays` the camera's,
/// `size` the image's.
pub fn normal_variance(
    (world, rays, size): (&World, &RayGenerator, (u32, u32)),
    hit: &WorldHit,
    ray: &Ray,
    at: (f32, f32),
    cells: u32,
) -> f32 {
    let n = hit.hit.normal;
    let (width, height) = size;
    let differentials = rays.differentials(at.0, at.1, width, height);
    let dp = hit_point_changes(&differentials, hit.hit.t);
    let shape = world.shape(hit.object);
    let (d, nv) = (Vector3::splat(ray.dir), Vector3::splat(n));
    let dn = match *shape {
        Shape::Sphere { radius, .. } => {
            let dp = dp.map(Vector3::splat);
            let scale = sphere_variance_scale(radius, cells);
            return sphere_normal_variance(nv, d, dp, scale);
        }
        Shape::Plane { .. } => return 0.0,
        Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => {
            let frame = (Vector3::splat(center), Vector3::splat(axis.normalize()));
            let radii = (major_radius, minor_radius);
            let point = Vector3::splat(hit.hit.point);
            dp.map(|dp| {
                let t = to_tangent_plane(Vector3::splat(dp), d, nv);
                Vec3::from(torus_normal_derivative(frame, radii, point, t))
            })
        }
        Shape::Mesh { .. } | Shape::Bezier { .. } => {
            traced_normal_changes((world, rays, size), hit, at, cells)
        }
    };
    let sum = dn[0].length_squared() + dn[1].length_squared();
    // An infinite or NaN σ² is the widening's to clamp.
    sum * PIXEL_VARIANCE / cells as f32
}

/// The hit point's change per pixel before its transfer to the tangent
/// plane: ∂O + t·∂D.
/// (An orthographic ray's ∂D is 0: its ∂O is kept as it is, which the
/// orthographic-sphere kernel's lanes use too.)
fn hit_point_changes(differentials: &RayDifferentials, t: f32) -> [Vec3; 2] {
    let RayDifferentials { origin, dir } = differentials;
    [0, 1].map(|i| {
        if dir[i] == Vec3::ZERO {
            origin[i]
        } else {
            origin[i] + t * dir[i]
        }
    })
}

/// ∂N/∂x and ∂N/∂y from the normals of the rays one cell (1/√cells pixels)
/// to the right and below the sample (to the left and above where those
/// leave the object), 0 along an axis where neither side hits it.
fn traced_normal_changes(
    (world, rays, (width, height)): (&World, &RayGenerator, (u32, u32)),
    hit: &WorldHit,
    (px, py): (f32, f32),
    cells: u32,
) -> [Vec3; 2] {
    let step = 1.0 / (cells as f32).sqrt();
    let n = hit.hit.normal;
    let normal_at = |x: f32, y: f32| {
        let ray = rays.ray(x, y, width, height);
        let other = world.nearest(&ray, 0.0)?;
        // A two-sided surface's normal keeps the side of the sample's.
        (other.object == hit.object).then(|| {
            let m = other.hit.normal;
            if m.dot(n) < 0.0 { -m } else { m }
        })
    };
    let change = |(ax, ay): (f32, f32)| {
        let ahead = normal_at(px + ax * step, py + ay * step).map(|m| (m - n) / step);
        let behind = || normal_at(px - ax * step, py - ay * step).map(|m| (n - m) / step);
        ahead.or_else(behind).unwrap_or(Vec3::ZERO)
    };
    [change((1.0, 0.0)), change((0.0, 1.0))]
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn unit(v: DVec3) -> Vector3<f64> {
        Vector3::from(v.normalize())
    }

    fn close(a: Vector3<f64>, b: Vector3<f64>, tolerance: f64) -> bool {
        (a - b).length_squared().sqrt() <= tolerance * (1.0 + b.length_squared().sqrt())
    }

    /// A torus's outward normal at any point (the gradient of its distance).
    fn torus_normal(c: DVec3, a: DVec3, big: f64, small: f64, p: DVec3) -> DVec3 {
        let q = p - c;
        let w = q - a * q.dot(a);
        ((p - (c + big * w.normalize())) / small).normalize()
    }

    /// The closed form against central differences of the normal along
    /// three tangents, on a ring, a nearly horn and a spindle torus. A point
    /// C + R·radial + r·N(u, v) lies on the tube the renderer hits (the
    /// points at distance r from the nearest point of the core circle, the
    /// quartic's outer factor) only where it stays on radial's side of the
    /// axis, R + r·cos v > 0. On the spindle (R < r), where that fails, the
    /// point is on the lemon inside it (at distance r from the core's far
    /// point), which the renderer never hits (`torus_normal` in
    /// shapes/torus.rs refuses it), so the cases keep R + r·cos v > 0; the
    /// spindle's v = ±2 come within 0.05 of the axis, where the core's term
    /// R/ρ is 6.
    #[test]
    fn torus_derivative_matches_finite_differences_in_f64() {
        let (c, a) = (
            DVec3::new(0.3, -0.2, 1.0),
            DVec3::new(0.2, 1.0, 0.4).normalize(),
        );
        let ring_angles = [(0.3f64, 0.1f64), (2.0, 1.2), (4.0, 2.9), (5.5, -1.4)];
        let spindle_angles = [(0.3, 0.1), (2.0, 1.2), (4.0, 2.0), (5.5, -1.4), (1.0, -2.0)];
        let tori = [
            (1.0, 0.3, &ring_angles[..]),
            (0.5, 0.45, &ring_angles[..]),
            (0.3, 0.6, &spindle_angles[..]),
        ];
        for (big, small, angles) in tori {
            for &(u, v) in angles {
                let rho = big + small * v.cos();
                assert!(rho > 0.0, "{big} {small} {v}: the case is on the tube");
                let (e1, e2) = a.any_orthonormal_pair();
                let radial = e1 * u.cos() + e2 * u.sin();
                let n = radial * v.cos() + a * v.sin();
                let p = c + radial * big + n * small;
                assert!((torus_normal(c, a, big, small, p) - n).length() < 1e-12);
                for t in [
                    radial.cross(a),
                    n.cross(radial.cross(a)),
                    (e1 + 0.3 * e2).cross(n),
                ] {
                    let h = 1e-6;
                    let fd = (torus_normal(c, a, big, small, p + h * t)
                        - torus_normal(c, a, big, small, p - h * t))
                        / (2.0 * h);
                    let frame = (Vector3::from(c), Vector3::from(a));
                    let got = torus_normal_derivative(frame, (big, small), p.into(), t.into());
                    assert!(close(got, fd.into(), 1e-6), "{big} {small} {u} {v}");
                }
            }
        }
    }

    #[test]
    fn sphere_variance_matches_finite_differences_of_the_normal_in_f64() {
        // An orthographic ray along d hits the unit sphere at p; a ray moved by
        // dp hits it at p', whose normal's change per unit of dp is ∂N.
        let (center, r) = (DVec3::new(0.1, 0.2, -0.3), 1.7);
        let d = DVec3::new(0.1, -0.2, -1.0).normalize();
        let hit = |origin: DVec3| {
            let f = origin - center;
            let b = f.dot(d);
            let t = -b - (b * b - (f.length_squared() - r * r)).sqrt();
            origin + t * d
        };
        let (e1, e2) = d.any_orthonormal_pair();
        for (a, b) in [(0.0, 0.0), (0.5, 0.3), (-1.2, 0.9), (1.6, 0.2)] {
            let origin = center - 5.0 * d + a * e1 + b * e2;
            let n = (hit(origin) - center) / r;
            let dps = [e1 * 0.01, (e1 + e2) * 0.004];
            let h = 1e-6;
            let fd = dps.map(|dp| {
                let ahead = (hit(origin + h * dp) - center) / r;
                let behind = (hit(origin - h * dp) - center) / r;
                (ahead - behind) / (2.0 * h)
            });
            let expected = (fd[0].length_squared() + fd[1].length_squared()) / 12.0;
            let got = sphere_normal_variance(
                unit(n),
                Vector3::from(d),
                dps.map(Vector3::from),
                f64::from(PIXEL_VARIANCE) / (r * r),
            );
            assert!(
                (got - expected).abs() <= 1e-6 * expected,
                "{a} {b}: {got} {expected}"
            );
        }
    }

    #[test]
    fn grazing_transfer_is_finite() {
        let d = Vector3::<f32>::splat(Vec3::new(0.0, 0.0, -1.0));
        let dp = Vector3::splat(Vec3::new(0.01, 0.0, 0.0));
        for n in [Vec3::X, Vec3::new(1.0, 0.0, 1e-9).normalize(), Vec3::ZERO] {
            let s = sphere_normal_variance(Vector3::splat(n), d, [dp, dp], 1.0);
            assert!(s.is_finite(), "{n}: {s}");
        }
    }
}
