//! Three-component vectors over any [`Real`], for the geometry of one
//! shading point or of a packet of them (one lane each).

use super::Real;
use glam::{DVec3, Vec3};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A vector (x, y, z) of [`Real`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector3<R> {
    /// x.
    pub x: R,
    /// y.
    pub y: R,
    /// z.
    pub z: R,
}

impl<R: Real> Vector3<R> {
    /// (x, y, z).
    #[inline(always)]
    pub fn new(x: R, y: R, z: R) -> Vector3<R> {
        Vector3 { x, y, z }
    }

    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: Vec3) -> Vector3<R> {
        Vector3::new(R::splat(v.x), R::splat(v.y), R::splat(v.z))
    }

    /// The dot product.
    #[inline(always)]
    pub fn dot(self, other: Vector3<R>) -> R {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// The cross product.
    #[inline(always)]
    pub fn cross(self, other: Vector3<R>) -> Vector3<R> {
        Vector3::new(
            self.y * other.z - other.y * self.z,
            self.z * other.x - other.z * self.x,
            self.x * other.y - other.x * self.y,
        )
    }

    /// |v|².
    #[inline(always)]
    pub fn length_squared(self) -> R {
        self.dot(self)
    }
}

impl<R: Real> Add for Vector3<R> {
    type Output = Vector3<R>;
    #[inline(always)]
    fn add(self, other: Vector3<R>) -> Vector3<R> {
        Vector3::new(self.x + other.x, self.y + other.y, self.z + other.z)
    }
}

impl<R: Real> Sub for Vector3<R> {
    type Output = Vector3<R>;
    #[inline(always)]
    fn sub(self, other: Vector3<R>) -> Vector3<R> {
        Vector3::new(self.x - other.x, self.y - other.y, self.z - other.z)
    }
}

impl<R: Real> Mul<R> for Vector3<R> {
    type Output = Vector3<R>;
    #[inline(always)]
    fn mul(self, k: R) -> Vector3<R> {
        Vector3::new(self.x * k, self.y * k, self.z * k)
    }
}

impl<R: Real> Div<R> for Vector3<R> {
    type Output = Vector3<R>;
    #[inline(always)]
    fn div(self, k: R) -> Vector3<R> {
        Vector3::new(self.x / k, self.y / k, self.z / k)
    }
}

impl<R: Real> Neg for Vector3<R> {
    type Output = Vector3<R>;
    #[inline(always)]
    fn neg(self) -> Vector3<R> {
        Vector3::new(-self.x, -self.y, -self.z)
    }
}

impl From<Vec3> for Vector3<f32> {
    #[inline(always)]
    fn from(v: Vec3) -> Vector3<f32> {
        Vector3::new(v.x, v.y, v.z)
    }
}

impl From<Vector3<f32>> for Vec3 {
    #[inline(always)]
    fn from(v: Vector3<f32>) -> Vec3 {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl From<DVec3> for Vector3<f64> {
    #[inline(always)]
    fn from(v: DVec3) -> Vector3<f64> {
        Vector3::new(v.x, v.y, v.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_match_glam() {
        let (a, b) = (Vec3::new(0.3, -1.2, 2.5), Vec3::new(-0.7, 0.4, 1.1));
        let (va, vb) = (Vector3::from(a), Vector3::from(b));
        assert_eq!(va.dot(vb), a.dot(b));
        assert_eq!(Vec3::from(va.cross(vb)), a.cross(b));
        assert_eq!(va.length_squared(), a.length_squared());
        assert_eq!(
            Vec3::from((va + vb) * 2.0 - vb / 4.0),
            (a + b) * 2.0 - b / 4.0
        );
    }
}
