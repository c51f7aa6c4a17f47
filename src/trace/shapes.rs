//! Ray/shape intersection for the primitives scenes are built from: spheres,
//! planes and tori, and (delegated to their own modules) triangle meshes and
//! Bézier patch sets.
//!
//! Every routine works in f64 and rounds to f32 only when it builds the
//! [`Hit`]: the renderer shades very narrow specular highlights from these
//! normals, so they must be accurate well beyond what f32 arithmetic on a ray
//! 100 units long could give.

use std::f64::consts::{PI, TAU};

use std::path::PathBuf;
use std::sync::Arc;

use glam::{DVec3, Vec2, Vec3};

use super::bezier::{PatchSource, PatchSurface};
use super::mesh::Mesh;
use super::ray::{Hit, Ray};
use super::transform::Transform;
use crate::brdf::{Real, Vector3};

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
    /// A triangle mesh read from an OBJ file ([`super::mesh`]), shaded from
    /// both sides. uv: the file's texture coordinates.
    Mesh {
        /// The OBJ file, as the timeline names it.
        file: PathBuf,
        /// Applied to the file's vertices and normals.
        transform: Transform,
        /// The transformed geometry and its BVH.
        mesh: Arc<Mesh>,
    },
    /// Bicubic Bézier patches ([`super::bezier`]), shaded from both sides.
    /// uv: each patch's own parameters.
    Bezier {
        /// The built-in teapot or a BPT file.
        source: PatchSource,
        /// Applied to the control points.
        transform: Transform,
        /// The transformed patches and their tessellation.
        surface: Arc<PatchSurface>,
    },
}

impl Shape {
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

    /// Whether the surface is seen from both sides (the renderer turns its
    /// normal towards the eye): planes, meshes and patch sets, which need
    /// not be closed nor consistently oriented.
    pub fn two_sided(&self) -> bool {
        matches!(
            self,
            Shape::Plane { .. } | Shape::Mesh { .. } | Shape::Bezier { .. }
        )
    }

    /// Whether the shape can shadow itself (a sphere or a plane cannot).
    pub fn self_shadowing(&self) -> bool {
        matches!(
            self,
            Shape::Torus { .. } | Shape::Mesh { .. } | Shape::Bezier { .. }
        )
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

// ---------------------------------------------------------------- sphere ----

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
/// kernel's SIMD clones (see `crate::simd`).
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
fn intersect_sphere(center: Vec3, radius: f32, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
    let hit = sphere_candidate(center, radius, ray, t_min, t_max)?;
    let n = hit.normal;
    Some(hit.into_hit(turns(n.z, n.x), n.y.clamp(-1.0, 1.0).acos() / PI))
}

// ----------------------------------------------------------------- plane ----

/// The plane hit in `(t_min, t_max)`, without uv.
fn plane_candidate(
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
fn intersect_plane(point: Vec3, normal: Vec3, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
    let hit = plane_candidate(point, normal, ray, t_min, t_max)?;
    let (e1, e2) = hit.normal.try_normalize()?.any_orthonormal_pair();
    let local = hit.point - point.as_dvec3();
    let fract = |x: f64| x - x.floor();
    Some(hit.into_hit(fract(local.dot(e1)), fract(local.dot(e2))))
}

// ----------------------------------------------------------------- torus ----

/// A torus with its local frame: `axis` is local z.
#[derive(Clone, Copy, Debug)]
struct TorusFrame {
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
    fn new(center: Vec3, axis: Vec3, major: f32, minor: f32) -> Option<Self> {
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
fn torus_candidate(frame: &TorusFrame, ray: &Ray, t_min: f32, t_max: f32) -> Option<Candidate> {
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
fn intersect_torus(frame: &TorusFrame, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
    let hit = torus_candidate(frame, ray, t_min, t_max)?;
    let p = frame.local(hit.point - frame.center);
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    Some(hit.into_hit(turns(p.y, p.x), turns(p.z, rho - frame.major)))
}

// ------------------------------------------------------- root isolation ----

/// Up to four real roots in ascending order.
#[derive(Clone, Copy, Debug, Default)]
struct Roots {
    values: [f64; 4],
    len: usize,
}

impl Roots {
    /// Appends `x` unless it repeats the last root or the buffer is full (which
    /// rounding can only cause for roots beyond the nearest four).
    fn push(&mut self, x: f64) {
        let repeat = self.len > 0 && self.values[self.len - 1] == x;
        if !repeat && self.len < self.values.len() {
            self.values[self.len] = x;
            self.len += 1;
        }
    }

    fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// A function the root finder can bracket.
trait Segmented {
    /// Value at x and a bound on its rounding error.
    fn value(&self, x: f64) -> (f64, f64);
    /// Derivative at x; it only steers Newton steps, so it need not be exact.
    fn slope(&self, x: f64) -> f64;
}

/// A polynomial, coefficients highest power first.
struct Poly<'a>(&'a [f64]);

impl Segmented for Poly<'_> {
    fn value(&self, x: f64) -> (f64, f64) {
        let magnitude = self.0.iter().fold(0.0, |acc, c| acc * x.abs() + c.abs());
        (
            horner(self.0, x),
            4.0 * self.0.len() as f64 * f64::EPSILON * magnitude,
        )
    }

    fn slope(&self, x: f64) -> f64 {
        self.0
            .iter()
            .fold((0.0, 0.0), |(p, dp), &c| (p * x + c, dp * x + p))
            .1
    }
}

/// Polynomial value by Horner's rule, coefficients highest power first.
fn horner(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().fold(0.0, |acc, &c| acc * x + c)
}

/// Derivative of a quartic, coefficients highest power first.
fn derivative(c: &[f64; 5]) -> [f64; 4] {
    [4.0 * c[0], 3.0 * c[1], 2.0 * c[2], c[3]]
}

/// Real roots in `[lo, hi]` of a polynomial of degree 1 to 3 (coefficients
/// highest power first, leading one nonzero), found between the roots of its
/// derivative, which are found the same way.
fn poly_roots(coeffs: &[f64], lo: f64, hi: f64) -> Roots {
    let n = coeffs.len().saturating_sub(1);
    if n < 2 {
        return linear_root(coeffs, lo, hi);
    }
    let mut d = [0.0; 3];
    for (i, (di, c)) in d.iter_mut().zip(coeffs).take(n).enumerate() {
        *di = c * (n - i) as f64;
    }
    let crit = poly_roots(&d[..n], lo, hi);
    roots_between(&Poly(coeffs), &crit, lo, hi)
}

/// The root in `[lo, hi]` of `a x + b` (`coeffs = [a, b]`), if any.
fn linear_root(coeffs: &[f64], lo: f64, hi: f64) -> Roots {
    let mut roots = Roots::default();
    if let [a, b] = *coeffs {
        let x = -b / a;
        if x >= lo && x <= hi {
            roots.push(x);
        }
    }
    roots
}

/// Real roots in `[lo, hi]` of a function monotone between its critical
/// points `crit` (ascending, inside `[lo, hi]`), ascending. Each piece with a
/// sign change holds exactly one root. A critical point whose value is
/// within rounding error of zero is itself reported as a (double) root, so
/// rays tangent to a surface hit it.
fn roots_between(f: &impl Segmented, crit: &Roots, lo: f64, hi: f64) -> Roots {
    let mut roots = Roots::default();
    let (mut a, mut fa) = (lo, f.value(lo).0);
    if fa == 0.0 {
        roots.push(a);
    }
    let ends = crit
        .as_slice()
        .iter()
        .map(|&c| (c, true))
        .chain([(hi, false)]);
    for (b, is_crit) in ends {
        let (mut fb, err) = f.value(b);
        if is_crit && fb.abs() <= err {
            fb = 0.0;
        }
        if fa != 0.0 && fb != 0.0 && (fa < 0.0) != (fb < 0.0) {
            roots.push(solve_bracketed(f, a, b, fa));
        }
        if fb == 0.0 {
            roots.push(b);
        }
        (a, fa) = (b, fb);
    }
    roots
}

/// The root of `f` in `(lo, hi)`, where `f(lo) = f_lo` and `f(hi)` differ in
/// sign: Newton steps while they stay in the bracket and at least halve
/// the step before last, bisection otherwise (Numerical Recipes' rtsafe).
fn solve_bracketed(f: &impl Segmented, mut lo: f64, mut hi: f64, f_lo: f64) -> f64 {
    let mut x = 0.5 * (lo + hi);
    let (mut step, mut step_before) = (hi - lo, hi - lo);
    for _ in 0..100 {
        let (fx, _) = f.value(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (f_lo < 0.0) {
            lo = x
        } else {
            hi = x
        }
        let newton = fx / f.slope(x);
        let use_newton =
            x - newton > lo && x - newton < hi && 2.0 * newton.abs() <= step_before.abs();
        let next = if use_newton {
            x - newton
        } else {
            0.5 * (lo + hi)
        };
        (step_before, step) = (step, next - x);
        // Steps this small only move x by an ulp or so (scaled lengths are O(1)).
        if step.abs() <= 2.0 * f64::EPSILON * x.abs().max(1.0) {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// SplitMix64, so every randomized test is deterministic and reproducible.
    struct Rng(u64);

    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            crate::trace::sampling::mix(self.0)
        }

        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        }

        fn cube(&mut self, half: f64) -> DVec3 {
            DVec3::new(
                self.uniform(-half, half),
                self.uniform(-half, half),
                self.uniform(-half, half),
            )
        }

        fn unit(&mut self) -> DVec3 {
            loop {
                let v = self.cube(1.0);
                let l2 = v.length_squared();
                if l2 > 1e-2 && l2 <= 1.0 {
                    return v / l2.sqrt();
                }
            }
        }

        /// A unit f32 vector (normalized in f32, as a caller would pass it).
        fn unit_f32(&mut self) -> Vec3 {
            self.unit().as_vec3().normalize()
        }
    }

    const INF: f32 = f32::INFINITY;

    fn ray_from(origin: Vec3, dir: Vec3) -> Ray {
        Ray { origin, dir }
    }

    fn sphere(center: Vec3, radius: f32) -> Shape {
        Shape::Sphere { center, radius }
    }

    fn plane(point: Vec3, normal: Vec3) -> Shape {
        Shape::Plane { point, normal }
    }

    fn torus(center: Vec3, axis: Vec3, major_radius: f32, minor_radius: f32) -> Shape {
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
    fn torus_offset(center: Vec3, axis: Vec3, major: f32, p: DVec3) -> DVec3 {
        let w = p - center.as_dvec3();
        let a = axis.as_dvec3().normalize();
        let radial = w - w.dot(a) * a;
        w - radial * (f64::from(major) / radial.length())
    }

    /// Signed distance from `p` to the surface (for a plane: signed distance
    /// along its normal).
    fn sdf(shape: &Shape, p: DVec3) -> f64 {
        match *shape {
            Shape::Sphere { center, radius } => {
                (p - center.as_dvec3()).length() - f64::from(radius)
            }
            Shape::Plane { point, normal } => {
                (p - point.as_dvec3()).dot(normal.as_dvec3().normalize())
            }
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
    fn analytic_normal(shape: &Shape, p: DVec3) -> DVec3 {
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
    fn reference_t(shape: &Shape, ray: &Ray, t0: f64) -> f64 {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        let mut t = t0;
        for _ in 0..30 {
            let p = o + t * d;
            t -= sdf(shape, p) / analytic_normal(shape, p).dot(d);
        }
        t
    }

    /// Angle between two vectors, accurate for small angles.
    fn angle(a: DVec3, b: DVec3) -> f64 {
        a.cross(b).length().atan2(a.dot(b))
    }

    /// A ray arriving at `p` from the outside of a surface with normal `n`,
    /// at incidence cosine ≥ `min_cos`, from 5 to 100 units away.
    fn incoming_ray(rng: &mut Rng, p: DVec3, n: DVec3, min_cos: f64) -> Ray {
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
    struct Worst {
        /// |hit − aimed point| / (|origin| + distance): includes the f32
        /// rounding of the ray itself, which misses the aimed point slightly.
        point_aimed_rel: f64,
        /// |hit − exact hit of the f32 ray| / max(|point|, 1).
        point_rel: f64,
        /// Signed-distance residual of the returned f32 point / max(|point|, 1).
        residual_rel: f64,
        /// Angle (rad) between the normal and the analytic one at the exact hit.
        normal: f64,
        /// Angle (rad) between the normal and the analytic one at the aimed point.
        normal_aimed: f64,
        /// Largest uv difference from the aimed angles (mod 1).
        uv_aimed: f64,
        count: usize,
    }

    impl Worst {
        fn record(&mut self, shape: &Shape, ray: &Ray, hit: &Hit, aimed: DVec3, uv: [f64; 2]) {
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
        fn check(&self, name: &str) {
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
    fn assert_valid(hit: &Hit, t_min: f32, t_max: f32) {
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

    // -------------------------------------------------------------- sphere ----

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

    // --------------------------------------------------------------- plane ----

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

    // --------------------------------------------------------------- torus ----

    /// A random torus (horn if `horn`), with its frame as documented.
    fn random_torus(rng: &mut Rng, horn: bool) -> (Shape, [DVec3; 3]) {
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

    fn unit_torus(major: f32, minor: f32) -> Shape {
        torus(Vec3::ZERO, Vec3::Z, major, minor)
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

    // ---------------------------------------------------------- all shapes ----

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
