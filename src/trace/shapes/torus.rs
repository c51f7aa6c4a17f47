//! The torus: the quartic solved in f64 in its local frame, scaled to its
//! bounding sphere, and its hits polished on the tube's signed distance.

use super::{Candidate, accept, turns};
use crate::math::roots::{Segmented, derivative, horner, poly_roots, roots_between};
use crate::trace::ray::{Hit, Ray};
use glam::{DVec3, Vec3};

/// A torus with its local frame: `axis` is local z.
#[derive(Clone, Copy, Debug)]
pub(super) struct TorusFrame {
    center: DVec3,
    e1: DVec3,
    e2: DVec3,
    axis: DVec3,
    major: f64,
    minor: f64,
}

impl TorusFrame {
    /// None for degenerate tori (zero axis, minor radius ≤ 0, negative or
    /// non-finite radii), which are never hit.
    pub(super) fn new(center: Vec3, axis: Vec3, major: f32, minor: f32) -> Option<Self> {
        let (major, minor) = (f64::from(major), f64::from(minor));
        if !(minor > 0.0 && major >= 0.0 && (major + minor).is_finite()) {
            return None;
        }
        let axis = axis.as_dvec3().try_normalize()?;
        let (e1, e2) = axis.any_orthonormal_pair();
        Some(Self {
            center: center.as_dvec3(),
            e1,
            e2,
            axis,
            major,
            minor,
        })
    }

    fn local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.e1), v.dot(self.e2), v.dot(self.axis))
    }

    fn world(&self, v: DVec3) -> DVec3 {
        v.x * self.e1 + v.y * self.e2 + v.z * self.axis
    }
}

/// Slack on the bounding sphere, so that rays touching the outer equator
/// (which touch the bounding sphere too) are not clipped away by rounding.
const BOUND_SLACK: f64 = 1.0 + 1e-9;

/// Interval of s where the unit-speed ray `o + s d` is inside the (slightly
/// inflated) unit sphere, clipped to `[s_min, s_max]`.
fn unit_sphere_span(o: DVec3, d: DVec3, s_min: f64, s_max: f64) -> Option<(f64, f64)> {
    let b = o.dot(d);
    let disc = BOUND_SLACK * BOUND_SLACK - (o - b * d).length_squared();
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let h = disc.sqrt();
    // f64::max/min ignore a NaN bound; `accept` then rejects every root.
    let (lo, hi) = ((-b - h).max(s_min), (-b + h).min(s_max));
    (lo <= hi).then_some((lo, hi))
}

/// The torus problem in scaled local coordinates: lengths divided by
/// `major + minor`, so the torus fills the unit sphere and the quartic's
/// coefficients are O(1), and the ray restarted where it enters that sphere
/// (or at `t_min`, if later), which keeps the coefficients' range small
/// however far away the ray starts.
#[derive(Clone, Copy, Debug)]
struct ScaledTorus {
    /// Ray start (s = 0), on or inside the unit sphere.
    start: DVec3,
    /// Unit direction.
    dir: DVec3,
    major: f64,
    minor: f64,
    /// Length of the ray inside the unit sphere (and `[t_min, t_max]`).
    span: f64,
    /// World ray parameter at s = 0.
    t_start: f64,
    /// World ray parameter per unit of s.
    t_per_s: f64,
}

impl ScaledTorus {
    /// None if the ray misses the bounding sphere within `[t_min, t_max]` or
    /// has no direction.
    fn new(frame: &TorusFrame, ray: &Ray, t_min: f32, t_max: f32) -> Option<Self> {
        let scale = frame.major + frame.minor;
        let origin = frame.local(ray.origin.as_dvec3() - frame.center) / scale;
        let dir = frame.local(ray.dir.as_dvec3());
        let speed = dir.length();
        if !(speed > 0.0 && speed.is_finite()) {
            return None;
        }
        let (dir, t_per_s) = (dir / speed, scale / speed);
        let (s_min, s_max) = (f64::from(t_min) / t_per_s, f64::from(t_max) / t_per_s);
        let (lo, hi) = unit_sphere_span(origin, dir, s_min, s_max)?;
        Some(Self {
            start: origin + lo * dir,
            dir,
            major: frame.major / scale,
            minor: frame.minor / scale,
            span: hi - lo,
            t_start: lo * t_per_s,
            t_per_s,
        })
    }

    /// `start + s dir`.
    fn at(&self, s: f64) -> DVec3 {
        self.start + s * self.dir
    }

    /// Coefficients, highest power first, of the monic quartic in s
    /// `(|p|² + R² − r²)² − 4R²(x² + y²)` for `p = start + s dir`.
    fn quartic(&self) -> [f64; 5] {
        let (o, d, big, small) = (self.start, self.dir, self.major, self.minor);
        let k = o.length_squared() + big * big - small * small;
        let b = o.dot(d);
        let four_r2 = 4.0 * big * big;
        let c2 = 4.0 * b * b + 2.0 * k - four_r2 * (d.x * d.x + d.y * d.y);
        let c1 = 4.0 * b * k - 2.0 * four_r2 * (o.x * d.x + o.y * d.y);
        // The constant term is the quartic at the start point, so it is the one
        // that cancels when the ray starts near the surface: use the factored form.
        let c0 = torus_factors(o, big, small).0;
        [1.0, 4.0 * b, c2, c1, c0]
    }
}

/// The torus quartic at `p` as `outer · inner` with `outer = (ρ − R)² + z² − r²`
/// (zero on the tube) and `inner = (ρ + R)² + z² − r²`, plus a bound on the
/// rounding error of the product. Each factor is formed as a product of
/// differences, so the value stays accurate relative to its size even where
/// both factors are tiny (near a horn torus's centre), unlike the expanded
/// quartic. Returns `(value, error bound, outer, inner)`.
fn torus_factors(p: DVec3, big: f64, small: f64) -> (f64, f64, f64, f64) {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    let z2 = p.z * p.z;
    let outer = (rho - big - small) * (rho - big + small) + z2;
    let inner = (rho + big - small) * (rho + big + small) + z2;
    let scale = p.length() + big + small;
    let factor_err = 8.0 * f64::EPSILON * scale * scale;
    (
        outer * inner,
        factor_err * (outer.abs() + inner.abs()),
        outer,
        inner,
    )
}

/// Distance from the axis (in scaled units) below which a point counts as on
/// it. There the nearest core-circle point is a whole circle: only the horn
/// centre and spindle tips lie there, and they have no normal. The margin
/// covers rounding in the frame change (a ray along the axis has local
/// x, y of order 1e-17 rather than 0).
const SINGULAR_RHO: f64 = 1e-12;

/// Vector from the nearest point of the core circle to `p` (the direction of
/// the quartic's gradient on the tube), or None on the axis, where that
/// point is not unique.
fn tube_offset(p: DVec3, big: f64) -> Option<DVec3> {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    if rho.is_nan() || rho <= SINGULAR_RHO {
        return None;
    }
    let k = (rho - big) / rho;
    Some(DVec3::new(p.x * k, p.y * k, p.z))
}

/// Outward unit normal at scaled local point `p`, or None if `p` is a point
/// without one or a root of the quartic's inner factor (a spindle's lemon).
///
/// On the tube the quartic's gradient is `(outer + inner)`-weighted
/// `p − C(p)`, with `C(p)` the nearest core-circle point; computing
/// `p − C(p)` directly avoids the cancellation between the two terms of
/// the expanded gradient `4(|p|² + R² − r²) p − 8R²(x, y, 0)`.
fn torus_normal(p: DVec3, big: f64, small: f64) -> Option<DVec3> {
    let (_, _, outer, inner) = torus_factors(p, big, small);
    if inner.abs() < outer.abs() {
        return None;
    }
    tube_offset(p, big)?.try_normalize()
}

/// Largest Newton correction [`polish`] accepts: the quartic's roots are
/// already far closer than this, so a larger step means Newton is unreliable
/// (a ray tangent to the tube).
const POLISH_MAX_STEP: f64 = 1e-6;

/// Up to two Newton steps on the tube's signed distance
/// `g(s) = |p(s) − C(p(s))| − r`. Unlike the quartic, g has a unit gradient,
/// so its root is as well conditioned as the geometry allows; a step is kept
/// only if it is small and reduces `|g|`.
fn polish(torus: &ScaledTorus, s0: f64) -> f64 {
    let residual = |s: f64| {
        let q = tube_offset(torus.at(s), torus.major)?;
        Some((q, q.length() - torus.minor))
    };
    let Some((mut q, mut g)) = residual(s0) else {
        return s0;
    };
    let mut s = s0;
    for _ in 0..2 {
        let step = g / (q.dot(torus.dir) / q.length());
        if step.is_nan() || step.abs() > POLISH_MAX_STEP {
            break;
        }
        match residual(s - step) {
            Some((qn, gn)) if gn.abs() < g.abs() => (s, q, g) = (s - step, qn, gn),
            _ => break,
        }
    }
    s
}

/// The quartic along the scaled ray, for the root finder: values from the
/// factored form, slopes from the expanded derivative.
struct TorusQuartic<'a> {
    torus: &'a ScaledTorus,
    derivative: [f64; 4],
}

impl Segmented for TorusQuartic<'_> {
    fn value(&self, s: f64) -> (f64, f64) {
        let (value, err, _, _) =
            torus_factors(self.torus.at(s), self.torus.major, self.torus.minor);
        (value, err)
    }

    fn slope(&self, s: f64) -> f64 {
        horner(&self.derivative, s)
    }
}

/// The nearest valid torus hit in `(t_min, t_max)`, without uv.
pub(super) fn torus_candidate(
    frame: &TorusFrame,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Candidate> {
    let torus = ScaledTorus::new(frame, ray, t_min, t_max)?;
    let slope = derivative(&torus.quartic());
    let crit = poly_roots(&slope, 0.0, torus.span);
    let f = TorusQuartic {
        torus: &torus,
        derivative: slope,
    };
    let roots = roots_between(&f, &crit, 0.0, torus.span);
    roots.as_slice().iter().find_map(|&s| {
        let s = polish(&torus, s);
        let local_normal = torus_normal(torus.at(s), torus.major, torus.minor)?;
        let (t, point) = accept(ray, torus.t_start + s * torus.t_per_s, t_min, t_max)?;
        let normal = frame.world(local_normal).try_normalize()?;
        Some(Candidate { t, point, normal })
    })
}

/// Nearest hit of `ray` with the torus, solving the quartic
/// `(|p|² + R² − r²)² − 4R²(x² + y²) = 0` for `p = o + t d` in the torus's
/// local frame (axis = z, R major, r minor radius). In f64: the ray is first
/// moved to where it enters the bounding sphere of radius `R + r` and lengths
/// are scaled by `1 / (R + r)`; real roots are isolated between the
/// quartic's critical points (found recursively from its derivatives),
/// refined by safeguarded Newton–bisection on the factored quartic, and
/// polished by Newton on the tube's signed distance. uv as documented on
/// [`Shape::Torus`].
pub(super) fn intersect_torus(
    frame: &TorusFrame,
    ray: &Ray,
    t_min: f32,
    t_max: f32,
) -> Option<Hit> {
    let hit = torus_candidate(frame, ray, t_min, t_max)?;
    let p = frame.local(hit.point - frame.center);
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    Some(hit.into_hit(turns(p.y, p.x), turns(p.z, rho - frame.major)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::shapes::Shape;
    use crate::trace::shapes::testing::*;
    use std::f64::consts::{PI, TAU};

    /// Centre, major and minor radius of a torus shape.
    fn torus_params(shape: &Shape) -> (DVec3, f64, f64) {
        let Shape::Torus {
            center,
            major_radius,
            minor_radius,
            ..
        } = *shape
        else {
            panic!("not a torus: {shape:?}")
        };
        let (big, small) = (f64::from(major_radius), f64::from(minor_radius));
        (center.as_dvec3(), big, small)
    }

    /// The point and normal at angles (phi about the axis, theta around the tube).
    fn torus_point(shape: &Shape, frame: [DVec3; 3], phi: f64, theta: f64) -> (DVec3, DVec3) {
        let (center, big, small) = torus_params(shape);
        let [e1, e2, a] = frame;
        let radial = phi.cos() * e1 + phi.sin() * e2;
        let n = theta.cos() * radial + theta.sin() * a;
        (center + big * radial + small * n, n)
    }

    /// An oblique ray aimed at `p`. The aimed point need not be its first
    /// hit, so it is looked for only in a window around it, narrower than any
    /// chord through p; the first hit must not lie beyond it.
    fn check_oblique(
        rng: &mut Rng,
        worst: &mut Worst,
        shape: &Shape,
        aim: [DVec3; 2],
        uv: [f64; 2],
    ) {
        let [p, n] = aim;
        let ray = incoming_ray(rng, p, n, 0.2);
        let t = (p - ray.origin.as_dvec3()).length();
        let (_, _, small) = torus_params(shape);
        // Chords at incidence cosine ≥ 0.2 are ≥ 0.4 / (largest curvature),
        // which is ≥ 0.076 R even 0.8π round a horn torus's tube.
        let w = 0.01 * small;
        let (t_min, t_max) = ((t - w) as f32, (t + w) as f32);
        let hit = shape.intersect(&ray, t_min, t_max).expect("aimed ray hits");
        assert_valid(&hit, t_min, t_max);
        worst.record(shape, &ray, &hit, p, uv);
        let first = shape.intersect(&ray, 0.0, INF).expect("hits something");
        assert!(
            first.t <= hit.t,
            "first hit {first:?} beyond a known hit {hit:?}"
        );
    }

    fn torus_aimed(seed: u64, horn: bool) -> Worst {
        let mut rng = Rng(seed);
        let mut worst = Worst::default();
        // Horn tori curve without bound near their centre: keep away from it.
        let theta_max = if horn { 0.8 * PI } else { PI - 0.05 };
        for _ in 0..5000 {
            let (shape, frame) = random_torus(&mut rng, horn);
            let phi = rng.uniform(-PI + 0.05, PI - 0.05);
            let theta = rng.uniform(-theta_max, theta_max);
            let (p, n) = torus_point(&shape, frame, phi, theta);
            let uv = [0.5 + phi / TAU, 0.5 + theta / TAU];
            check_oblique(&mut rng, &mut worst, &shape, [p, n], uv);
            // On the outer half the outward normal line meets the torus only at
            // p, so there it is the first hit from any distance.
            if theta.cos() >= 0.0 {
                let distance = rng.uniform(5.0, 100.0);
                let ray = ray_from((p + distance * n).as_vec3(), (-n).as_vec3().normalize());
                let hit = shape.intersect(&ray, 0.0, INF).expect("normal ray hits");
                assert_valid(&hit, 0.0, INF);
                worst.record(&shape, &ray, &hit, p, uv);
            }
        }
        worst
    }

    #[test]
    fn ring_torus_rays_aimed_at_known_points_recover_point_normal_and_uv() {
        torus_aimed(4, false).check("ring torus aimed");
    }

    #[test]
    fn horn_torus_rays_aimed_at_known_points_recover_point_normal_and_uv() {
        torus_aimed(5, true).check("horn torus aimed");
    }

    #[test]
    fn torus_hole_and_outside_rays_miss() {
        let ring = unit_torus(1.0, 0.25);
        for dir in [Vec3::Z, -Vec3::Z] {
            let ray = Ray {
                origin: -50.0 * dir,
                dir,
            };
            assert_eq!(ring.intersect(&ray, 0.0, INF), None);
            // Parallel to the axis, anywhere inside the hole.
            for offset in [0.1, 0.5, 0.74] {
                let ray = Ray {
                    origin: Vec3::new(0.8 * offset, 0.6 * offset, 0.0) - 50.0 * dir,
                    dir,
                };
                assert_eq!(ring.intersect(&ray, 0.0, INF), None, "{ray:?}");
            }
        }
        // Outside the bounding sphere.
        let outside = ray_from(Vec3::new(-50.0, 1.26, 0.0), Vec3::X);
        assert_eq!(ring.intersect(&outside, 0.0, INF), None);
        let above = ray_from(Vec3::new(-50.0, 1.0, 0.26), Vec3::X);
        assert_eq!(ring.intersect(&above, 0.0, INF), None);
        // The hole of a horn torus is a single point without a normal: a miss.
        let horn = unit_torus(1.0, 1.0);
        let axial = ray_from(Vec3::new(0.0, 0.0, 30.0), -Vec3::Z);
        assert_eq!(horn.intersect(&axial, 0.0, INF), None);
        assert!(!horn.occludes(&axial, 0.0, INF));
    }

    #[test]
    fn torus_rays_near_a_horn_centre_hit_accurately() {
        let horn = unit_torus(1.0, 1.0);
        for offset in [1e-2f32, 1e-4, 1e-6, 1e-8] {
            let ray = ray_from(Vec3::new(offset, 0.0, 30.0), -Vec3::Z);
            let hit = horn.intersect(&ray, 0.0, INF).expect("near-axis ray hits");
            assert_valid(&hit, 0.0, INF);
            // (ρ − 1)² + z² = 1 at ρ = offset; the normal is then nearly −x.
            let rho = f64::from(offset);
            let z_expected = (rho * (2.0 - rho)).sqrt();
            let z_err = (f64::from(hit.point.z) - z_expected).abs() / z_expected;
            let exact = DVec3::new(f64::from(offset), 0.0, f64::from(hit.point.z));
            let normal_err = angle(hit.normal.as_dvec3(), analytic_normal(&horn, exact));
            eprintln!(
                "horn centre offset {offset:e}: z rel err {z_err:.1e}, normal {normal_err:.1e}"
            );
            assert!(z_err < 1e-3 && normal_err < 1e-5, "{offset}: {hit:?}");
        }
    }

    #[test]
    fn torus_tangent_and_grazing_rays() {
        let torus = unit_torus(1.0, 0.25);
        // Along lines touching the outer equator and the top circle; one
        // micro-unit further out misses, one in hits near the touching point.
        let cases = [
            (Vec3::new(-20.0, 1.25, 0.0), Vec3::Y),
            (Vec3::new(-20.0, 1.0, 0.25), Vec3::Z),
        ];
        for (origin, normal) in cases {
            let miss = ray_from(origin + 1e-6 * normal, Vec3::X);
            assert_eq!(torus.intersect(&miss, 0.0, INF), None, "{miss:?}");
            for ray in [
                Ray {
                    origin,
                    dir: Vec3::X,
                },
                ray_from(origin - 1e-6 * normal, Vec3::X),
            ] {
                let hit = torus.intersect(&ray, 0.0, INF);
                assert_eq!(hit.is_some(), torus.occludes(&ray, 0.0, INF));
                // Exact tangency may round either way; a hit must be sound.
                if let Some(hit) = hit {
                    assert_valid(&hit, 0.0, INF);
                    assert!(sdf(&torus, hit.point.as_dvec3()).abs() < 1e-6, "{hit:?}");
                    assert!(
                        angle(hit.normal.as_dvec3(), normal.as_dvec3()) < 1e-2,
                        "{hit:?}"
                    );
                } else {
                    assert_eq!(ray.origin, origin, "rays inside the silhouette must hit");
                }
            }
        }
    }

    #[test]
    fn torus_respects_t_min_and_t_max_through_all_four_crossings() {
        for (major, minor) in [(1.0, 0.25), (1.0, 1.0)] {
            let torus = unit_torus(major, minor);
            let ray = ray_from(Vec3::new(-40.0, 0.0, 0.0), Vec3::X);
            let expected = [-major - minor, minor - major, major - minor, major + minor];
            let mut t_min = 0.0;
            let mut seen = Vec::new();
            while let Some(hit) = torus.intersect(&ray, t_min, INF) {
                assert_valid(&hit, t_min, INF);
                seen.push(hit.point.x);
                t_min = hit.t;
            }
            // The horn torus's two middle crossings are its singular centre.
            let expected: Vec<f32> = expected
                .into_iter()
                .filter(|x| major != minor || *x != 0.0)
                .collect();
            assert_eq!(seen, expected, "R {major} r {minor}");
            let first = torus.intersect(&ray, 0.0, INF).map(|h| h.t);
            assert_eq!(first, Some(40.0 - major - minor));
            assert_eq!(torus.intersect(&ray, 0.0, 40.0 - major - minor), None);
        }
    }

    #[test]
    fn torus_ray_from_inside_the_tube_hits_the_exit() {
        let torus = unit_torus(1.0, 0.25);
        let inside = ray_from(Vec3::new(1.0, 0.0, 0.0), Vec3::Z);
        let exit = torus.intersect(&inside, 0.0, INF).expect("exits the tube");
        assert_eq!(
            (exit.point, exit.normal),
            (Vec3::new(1.0, 0.0, 0.25), Vec3::Z)
        );
        assert_eq!(exit.uv.y, 0.75);
    }

    /// Minimum of the signed distance along `ray` over `[lo, hi]` (where it is
    /// unimodal), by golden-section search in f64.
    fn min_distance_along(shape: &Shape, ray: &Ray, mut lo: f64, mut hi: f64) -> f64 {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let g = |t: f64| sdf(shape, o + t * d);
        let k = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let (a, b) = (hi - k * (hi - lo), lo + k * (hi - lo));
            if g(a) < g(b) { hi = b } else { lo = a }
        }
        g(0.5 * (lo + hi))
    }

    /// A ray along a tangent of a random point of the torus's outer half (where
    /// the surface is convex, so a tangent line leaves it on both sides of the
    /// tangent point), moved `offset` along the normal; with the normal and the
    /// distance to the tangent point.
    fn grazing_ray(rng: &mut Rng, torus: (Shape, [DVec3; 3]), offset: f64) -> (Ray, DVec3, f64) {
        let theta = rng.uniform(-PI / 2.0 + 0.1, PI / 2.0 - 0.1);
        let (p, n) = torus_point(&torus.0, torus.1, rng.uniform(-PI, PI), theta);
        let (t1, t2) = n.any_orthonormal_pair();
        let alpha = rng.uniform(0.0, TAU);
        let d = alpha.cos() * t1 + alpha.sin() * t2;
        let distance = rng.uniform(2.0, 10.0);
        let origin = p + offset * n - distance * d;
        (
            ray_from(origin.as_vec3(), d.as_vec3().normalize()),
            n,
            distance,
        )
    }

    #[test]
    fn torus_grazing_rays_hit_exactly_inside_the_silhouette() {
        let mut rng = Rng(8);
        let (mut hits, mut misses) = (0, 0);
        for i in 0..6000 {
            let shape = random_torus(&mut rng, i % 3 == 0);
            let r = torus_params(&shape.0).2;
            let offset = [1e-5, -1e-5, 1e-6, -1e-6, 1e-7, -1e-7][i % 6] * r;
            let (ray, n, distance) = grazing_ray(&mut rng, shape.clone(), offset);
            let shape = shape.0;
            let (lo, hi) = (distance - 0.3 * r, distance + 0.3 * r);
            // The truth for the f32 ray, whose rounding moves it by ~1e-6.
            let closest = min_distance_along(&shape, &ray, lo, hi);
            let hit = shape.intersect(&ray, lo as f32, hi as f32);
            assert_eq!(hit.is_some(), shape.occludes(&ray, lo as f32, hi as f32));
            if closest < -1e-9 * r {
                let hit =
                    hit.unwrap_or_else(|| panic!("missed, closest {closest:e}: {ray:?} {shape:?}"));
                assert_valid(&hit, lo as f32, hi as f32);
                assert!(
                    sdf(&shape, hit.point.as_dvec3()).abs() < 1e-6 * r.max(1.0),
                    "{hit:?}"
                );
                assert!(angle(hit.normal.as_dvec3(), n) < 1e-2, "{hit:?} vs {n}");
                hits += 1;
            } else if closest > 1e-9 * r {
                assert_eq!(hit, None, "closest approach {closest:e}: {ray:?} {shape:?}");
                misses += 1;
            }
        }
        assert!(hits > 2000 && misses > 2000, "{hits} hits, {misses} misses");
    }

    /// Finds the first sign change of the signed distance along the ray by
    /// dense sampling: an independent check that no root is skipped.
    fn sampled_first_crossing(shape: &Shape, ray: &Ray, t_end: f64, step: f64) -> Option<f64> {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let outside = sdf(shape, o) > 0.0;
        let steps = (t_end / step).ceil() as usize;
        (1..=steps)
            .map(|i| i as f64 * step)
            .find(|&t| (sdf(shape, o + t * d) > 0.0) != outside)
    }

    #[test]
    fn torus_first_hit_agrees_with_dense_sampling() {
        let mut rng = Rng(6);
        let (mut hits, mut misses) = (0, 0);
        for i in 0..1500 {
            let (shape, _) = random_torus(&mut rng, i % 3 == 0);
            let (center, big, small) = torus_params(&shape);
            let target = center + rng.cube(1.2 * (big + small));
            let origin = center + rng.unit() * rng.uniform(3.0, 20.0) * (big + small);
            let ray = ray_from(origin.as_vec3(), (target - origin).normalize().as_vec3());
            let step = 2e-3 * small;
            let t_end = (origin - center).length() + big + small;
            let sampled = sampled_first_crossing(&shape, &ray, t_end, step);
            let hit = shape.intersect(&ray, 0.0, INF);
            match (hit, sampled) {
                (Some(hit), Some(t)) => {
                    assert!(
                        (f64::from(hit.t) - t).abs() <= step * 1.01,
                        "{hit:?} vs {t}"
                    );
                    hits += 1;
                }
                // Sampling can step over a thin grazing chord; the solver may not skip a crossing.
                (Some(hit), None) => assert!(sdf(&shape, hit.point.as_dvec3()).abs() < 1e-6),
                (None, Some(t)) => panic!("missed a crossing at t = {t}: {ray:?} {shape:?}"),
                (None, None) => misses += 1,
            }
        }
        assert!(hits > 300 && misses > 100, "{hits} hits, {misses} misses");
    }
}
