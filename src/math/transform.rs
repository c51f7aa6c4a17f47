//! Object transforms: scale, then rotate, then translate.
//!
//! A transform is kept as it was written (degrees, an Euler triple or an
//! axis and an angle) so that the resolved timeline writes it back exactly;
//! [`Transform::matrix`] builds the f64 affine map that shapes bake into
//! their parameters, vertices or control points.

use glam::{DAffine3, DMat3, DQuat, DVec3, Vec3};

/// How an object is rotated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rotation {
    /// Degrees about the world x, then y, then z axis (R = Rz·Ry·Rx).
    Euler(Vec3),
    /// `angle_deg` degrees about the unit `axis` (right-handed).
    AxisAngle {
        /// Unit axis.
        axis: Vec3,
        /// Degrees.
        angle_deg: f32,
    },
}

/// p ↦ translate + R·(scale ⊙ p).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Added last.
    pub translate: Vec3,
    /// Applied after the scale.
    pub rotate: Rotation,
    /// Per-axis scale, applied first; no component is zero.
    pub scale: Vec3,
}

impl Default for Transform {
    /// The identity.
    fn default() -> Transform {
        Transform {
            translate: Vec3::ZERO,
            rotate: Rotation::Euler(Vec3::ZERO),
            scale: Vec3::ONE,
        }
    }
}

impl Transform {
    /// The rotation alone, in f64.
    pub fn rotation(&self) -> DQuat {
        match self.rotate {
            Rotation::Euler(deg) => {
                let r = deg.as_dvec3() * (std::f64::consts::PI / 180.0);
                DQuat::from_rotation_z(r.z)
                    * DQuat::from_rotation_y(r.y)
                    * DQuat::from_rotation_x(r.x)
            }
            Rotation::AxisAngle { axis, angle_deg } => DQuat::from_axis_angle(
                axis.as_dvec3().normalize(),
                f64::from(angle_deg).to_radians(),
            ),
        }
    }

    /// The affine map p ↦ translate + R·(scale ⊙ p), in f64.
    pub fn matrix(&self) -> DAffine3 {
        DAffine3::from_scale_rotation_translation(
            self.scale.as_dvec3(),
            self.rotation(),
            self.translate.as_dvec3(),
        )
    }

    /// Whether the scale is the same along every axis (up to sign and 1e-6
    /// relative): what a sphere or torus needs to stay one.
    pub fn is_uniform(&self) -> bool {
        let s = self.scale.abs();
        let (lo, hi) = (s.min_element(), s.max_element());
        hi - lo <= 1e-6 * hi
    }
}

/// Maps normals with the inverse transpose of a transform's linear part.
#[derive(Clone, Copy, Debug)]
pub struct NormalMap(DMat3);

impl NormalMap {
    /// The normal map of `matrix` (whose linear part is invertible).
    pub fn new(matrix: &DAffine3) -> NormalMap {
        NormalMap(matrix.matrix3.inverse().transpose())
    }

    /// The transformed normal, unit length (zero stays zero).
    pub fn apply(&self, normal: DVec3) -> DVec3 {
        (self.0 * normal).normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_is_x_then_y_then_z() {
        let t = Transform {
            rotate: Rotation::Euler(Vec3::new(90.0, 90.0, 0.0)),
            ..Transform::default()
        };
        // x by 90°: y → z; then y by 90°: z → x.
        let p = t.matrix().transform_point3(DVec3::Y);
        assert!((p - DVec3::X).length() < 1e-12, "{p}");
    }

    #[test]
    fn scale_rotate_translate_in_that_order() {
        let t = Transform {
            translate: Vec3::new(1.0, 0.0, 0.0),
            rotate: Rotation::AxisAngle {
                axis: Vec3::Z,
                angle_deg: 90.0,
            },
            scale: Vec3::new(2.0, 1.0, 1.0),
        };
        let p = t.matrix().transform_point3(DVec3::X);
        assert!((p - DVec3::new(1.0, 2.0, 0.0)).length() < 1e-12, "{p}");
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform {
            scale: Vec3::new(3.0, 1.0, 1.0),
            ..Transform::default()
        };
        let m = t.matrix();
        // The plane x + y = 0 has normal (1, 1, 0) and contains (1, −1, 0).
        let n = NormalMap::new(&m).apply(DVec3::new(1.0, 1.0, 0.0));
        let along = m.transform_vector3(DVec3::new(1.0, -1.0, 0.0));
        assert!(n.dot(along).abs() < 1e-12);
        assert!(!t.is_uniform() && Transform::default().is_uniform());
    }
}
