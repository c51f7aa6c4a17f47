//! The angles between N, L, E and H at one shading point.

use super::{Real, Vector3};
use glam::Vec3;
use std::fmt;

/// Below this |L + E|², L and E are taken as opposite and H as undefined.
/// (|L + E|² = 2 + 2 L·E runs from 0 to 4 for unit vectors; 1e-12 is an angle
/// of 1e-6 rad from exactly opposite.)
const OPPOSITE_EPS: f32 = 1e-12;

/// The dot products of N, L, E and H that every model needs, with the
/// stable forms of the quantities that cancel near a highlight's peak: of
/// one shading point (`f32`, `f64`) or of a packet of them (`f32x8`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry<R: Real = f32> {
    /// N·L: cosine of the light's incidence. Negative when the light is behind the surface.
    pub n_dot_l: R,
    /// N·E: cosine of the eye's angle to the normal.
    pub n_dot_e: R,
    /// N·H = cos α, α the angle of the facet normal H off N.
    pub n_dot_h: R,
    /// E·H = L·H: cosine of the incidence on a facet oriented along H (the Fresnel angle).
    pub e_dot_h: R,
    /// sin²α = |N×H|² (docs/models.md (4b)), exact near α = 0 where 1 − (N·H)² cancels.
    pub sin2_alpha: R,
    /// R·E, R = 2(N·L)N − L the mirror direction of L (Phong 1975).
    pub r_dot_e: R,
    /// 1 − R·E = |R − E|²/2 (docs/models.md (4c)), exact near the mirror direction.
    pub one_minus_r_dot_e: R,
    /// L + E is (nearly) zero: H is undefined and no specular term exists.
    pub opposite: R::Mask,
}

/// Why a set of vectors has no geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GeometryError {
    /// The named vector has zero length, or a NaN or infinite component.
    Degenerate(&'static str),
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::Degenerate(name) => {
                write!(f, "the {name} vector must be finite and of non-zero length")
            }
        }
    }
}

impl std::error::Error for GeometryError {}

fn unit(v: Vec3, name: &'static str) -> Result<Vec3, GeometryError> {
    // |v|² overflows above |v| ≈ 1.8e19 and is subnormal (inexact) or 0 below
    // ≈ 1e-19, which rejected or skewed finite non-zero vectors: scale those
    // by their largest component first, so that any length works as documented.
    let largest = v.abs().max_element();
    let v = if (1e-18..=1e18).contains(&largest) {
        v
    } else {
        v / largest
    };
    let length = v.length();
    if v.is_finite() && length.is_finite() && length > 0.0 {
        Ok(v / length)
    } else {
        Err(GeometryError::Degenerate(name))
    }
}

/// H = normalize(L + E) and E·H (docs/models.md (4) and (4a)), which depend
/// on L and E only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfVector<R: Real = f32> {
    /// H (0 where `opposite`).
    pub h: Vector3<R>,
    /// E·H = L·H (0 where `opposite`).
    pub e_dot_h: R,
    /// L and E are (nearly) opposite and H is undefined. Then any N sees at
    /// most one of L and E above its surface (to within 1e-6 rad), so there
    /// is no highlight.
    pub opposite: R::Mask,
}

impl<R: Real> HalfVector<R> {
    /// H and E·H of unit L and E.
    #[inline(always)]
    pub fn new(l: Vector3<R>, e: Vector3<R>) -> HalfVector<R> {
        let l_plus_e = l + e;
        let length2 = l_plus_e.length_squared();
        let opposite = length2.lt(R::splat(OPPOSITE_EPS));
        let length = R::select(opposite, R::splat(1.0), length2.sqrt());
        let zero = R::splat(0.0);
        let h = l_plus_e / length;
        HalfVector {
            h: Vector3::new(
                R::select(opposite, zero, h.x),
                R::select(opposite, zero, h.y),
                R::select(opposite, zero, h.z),
            ),
            // E·H = E·(L + E)/|L + E| = (1 + L·E)/|L + E| = |L + E|/2.
            e_dot_h: R::select(opposite, zero, R::splat(0.5) * length),
            opposite,
        }
    }
}

impl Geometry {
    /// The geometry of N, L and E given in any length (they are normalised here).
    pub fn new(normal: Vec3, light: Vec3, eye: Vec3) -> Result<Geometry, GeometryError> {
        let n = unit(normal, "normal")?.into();
        let l = unit(light, "light")?.into();
        let e = unit(eye, "eye")?.into();
        Ok(Geometry::from_unit(n, l, e, &HalfVector::new(l, e)))
    }
}

impl<R: Real> Geometry<R> {
    /// The geometry of unit N, L and E, with H from [`HalfVector::new`] so that
    /// a renderer whose L and E are constant over a frame computes it once.
    #[inline(always)]
    pub fn from_unit(
        n: Vector3<R>,
        l: Vector3<R>,
        e: Vector3<R>,
        half: &HalfVector<R>,
    ) -> Geometry<R> {
        let n_dot_l = n.dot(l);
        // R = 2(N·L)N − L; 1 − R·E = |R − E|²/2 for unit R and E.
        let r = n * (R::splat(2.0) * n_dot_l) - l;
        let one_minus_r_dot_e = R::splat(0.5) * (r - e).length_squared();
        // The models return s = 0 where `opposite`; 0 and 1 are placeholders.
        let opposite = half.opposite;
        let n_dot_h = R::select(opposite, R::splat(0.0), n.dot(half.h));
        let sin2_alpha = R::select(
            opposite,
            R::splat(1.0),
            n.cross(half.h).length_squared().min(R::splat(1.0)),
        );
        Geometry {
            n_dot_l,
            n_dot_e: n.dot(e),
            n_dot_h,
            e_dot_h: half.e_dot_h,
            sin2_alpha,
            r_dot_e: R::splat(1.0) - one_minus_r_dot_e,
            one_minus_r_dot_e,
            opposite,
        }
    }

    /// Both the light and the eye are above the surface, so a highlight can exist.
    #[inline(always)]
    pub fn lit_and_seen(&self) -> R::Mask {
        let zero = R::splat(0.0);
        self.n_dot_l.gt(zero) & self.n_dot_e.gt(zero) & !self.opposite
    }

    /// Both the light and the eye are above the surface and R·E > 0: where
    /// Phong's highlight can exist.
    #[inline(always)]
    pub fn mirror_seen(&self) -> R::Mask {
        let zero = R::splat(0.0);
        self.n_dot_l.gt(zero) & self.n_dot_e.gt(zero) & self.r_dot_e.gt(zero)
    }
}

#[cfg(test)]
impl Geometry<super::F32x8> {
    /// The geometries of eight points as the lanes of one packet.
    pub(crate) fn lanes(points: &[Geometry; 8]) -> Self {
        use super::F32x8;
        let lane = |f: fn(&Geometry) -> f32| F32x8::new(points.map(|g| f(&g)));
        Geometry {
            n_dot_l: lane(|g| g.n_dot_l),
            n_dot_e: lane(|g| g.n_dot_e),
            n_dot_h: lane(|g| g.n_dot_h),
            e_dot_h: lane(|g| g.e_dot_h),
            sin2_alpha: lane(|g| g.sin2_alpha),
            r_dot_e: lane(|g| g.r_dot_e),
            one_minus_r_dot_e: lane(|g| g.one_minus_r_dot_e),
            opposite: lane(|g| f32::from(u8::from(g.opposite))).gt(F32x8::splat(0.5)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_has_h_along_n() {
        let g = Geometry::new(Vec3::Z, Vec3::Z, Vec3::Z).unwrap();
        assert_eq!(
            (g.n_dot_l, g.n_dot_e, g.n_dot_h, g.e_dot_h),
            (1.0, 1.0, 1.0, 1.0)
        );
        assert_eq!(g.sin2_alpha, 0.0);
        assert_eq!(g.one_minus_r_dot_e, 0.0);
    }

    #[test]
    fn hand_worked_45_degree_case() {
        // L at 60° from N in the xz plane, E along N: H is at 30°.
        let l = Vec3::new(60f32.to_radians().sin(), 0.0, 60f32.to_radians().cos());
        let g = Geometry::new(Vec3::Z, l, Vec3::Z).unwrap();
        assert!((g.n_dot_h - 30f32.to_radians().cos()).abs() < 1e-6);
        assert!((g.e_dot_h - 30f32.to_radians().cos()).abs() < 1e-6);
        assert!((g.sin2_alpha - 0.25).abs() < 1e-6);
        // R is at −60°, so R·E = cos 60° = 0.5.
        assert!((g.r_dot_e - 0.5).abs() < 1e-6);
    }

    #[test]
    fn lengths_do_not_matter() {
        let a = Geometry::new(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::Z * 7.0,
        );
        let b = Geometry::new(Vec3::Z, Vec3::new(1.0, 0.0, 1.0).normalize(), Vec3::Z);
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!((a.n_dot_h - b.n_dot_h).abs() < 1e-7 && (a.e_dot_h - b.e_dot_h).abs() < 1e-7);
    }

    #[test]
    fn zero_and_nan_vectors_are_errors() {
        assert_eq!(
            Geometry::new(Vec3::ZERO, Vec3::Z, Vec3::Z),
            Err(GeometryError::Degenerate("normal"))
        );
        assert_eq!(
            Geometry::new(Vec3::Z, Vec3::splat(f32::NAN), Vec3::Z),
            Err(GeometryError::Degenerate("light"))
        );
        assert_eq!(
            Geometry::new(Vec3::Z, Vec3::Z, Vec3::new(f32::INFINITY, 0.0, 0.0)),
            Err(GeometryError::Degenerate("eye"))
        );
    }

    #[test]
    fn opposite_light_and_eye_are_flagged() {
        let g = Geometry::new(Vec3::Z, Vec3::X, -Vec3::X).unwrap();
        assert!(g.opposite && !g.lit_and_seen());
        let near = Geometry::new(
            Vec3::Z,
            Vec3::new(1.0, 0.0, 1e-3),
            Vec3::new(-1.0, 0.0, 1e-3),
        )
        .unwrap();
        assert!(!near.opposite && near.lit_and_seen());
        assert!(near.n_dot_h > 0.999 && near.e_dot_h < 2e-3);
    }
}
