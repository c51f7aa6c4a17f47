//! Rays and the intersection records shapes return for them.

use glam::{Vec2, Vec3};

/// A ray: origin and unit direction.
///
/// Points along the ray are `origin + t * dir`; intersection routines report
/// `t` in that parameterisation, so it is a distance only when `dir` is unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts (`t = 0`).
    pub origin: Vec3,
    /// Direction of travel; expected to be unit length.
    pub dir: Vec3,
}

/// The part of a ray with t in (t_min, t_max): what a shadow query asks
/// about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// The ray.
    pub ray: Ray,
    /// The interval's open ends.
    pub t_min: f32,
    /// See `t_min`.
    pub t_max: f32,
}

/// The nearest intersection of a ray with a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit: `point ≈ origin + t * dir`.
    pub t: f32,
    /// The hit point, computed in f64 and rounded, so it lies on the surface
    /// to f32 precision (it may differ from `origin + t * dir` evaluated in
    /// f32 by an ulp or so).
    pub point: Vec3,
    /// Unit, outward-facing geometric normal at `point` (for a plane: the
    /// plane's own normal, whichever side the ray came from).
    pub normal: Vec3,
    /// Surface parameters in `[0, 1]^2`; each shape documents its mapping.
    pub uv: Vec2,
}
