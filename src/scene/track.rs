//! A light's direction over the frames: keys and their interpolation. Pure.
//!
//! Angles are relative to the camera basis (f, r, u):
//! L = cos(el)·(cos(az)·(−f) + sin(az)·r) + sin(el)·u, so azimuth 0 is
//! from the viewer, 90° from the camera's right, 180° from behind.
//!
//! - `linear`: the angles are interpolated, so keys at azimuth 0 and 360 are a
//!   full orbit;
//! - `smooth`: the same with smoothstep easing t ↦ t²(3 − 2t) between each
//!   pair of keys (zero angular speed at every key);
//! - `slerp`: the key vectors (angle keys converted first) are interpolated
//!   along the great circle between them.
//!
//! Vector keys are always interpolated along great circles (a timeline
//! accepts only `slerp` for them); `smooth` with vector keys eases the slerp.
//! Before the first key the first key's direction holds, after the last the
//! last's; a track with no keys points at the viewer.

use super::{Basis, DirectionKey, DirectionTrack, Interpolation};
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// The unit vector towards the light at `azimuth`, `elevation` (radians).
pub fn angles_to_vector(azimuth: f32, elevation: f32, basis: &Basis) -> Vec3 {
    // L = cos(el)·(cos(az)·(−f) + sin(az)·r) + sin(el)·u
    let horizontal = azimuth.cos() * -basis.forward + azimuth.sin() * basis.right;
    elevation.cos() * horizontal + elevation.sin() * basis.up
}

/// (azimuth in (−π, π], elevation in [−π/2, π/2]) of the direction `light`.
pub fn vector_to_angles(light: Vec3, basis: &Basis) -> (f32, f32) {
    let light = light.normalize_or_zero();
    let azimuth = light.dot(basis.right).atan2(light.dot(-basis.forward));
    (azimuth, light.dot(basis.up).clamp(-1.0, 1.0).asin())
}

/// The key's unit vector.
pub fn key_vector(key: DirectionKey, basis: &Basis) -> Vec3 {
    match key {
        DirectionKey::Angles { azimuth, elevation } => angles_to_vector(azimuth, elevation, basis),
        DirectionKey::Vector(vector) => vector,
    }
}

/// An angle wrapped into (−π, π].
pub fn wrap_angle(angle: f32) -> f32 {
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

/// Smoothstep t²(3 − 2t), t clamped to [0, 1]: slope 0 at both ends.
pub fn smoothstep(t: f32) -> f32 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Spherical interpolation from unit `from` (t = 0) to unit `to` (t = 1),
/// at constant angular speed. Opposite vectors turn through an arbitrary
/// perpendicular (validation rejects them as keys).
pub fn slerp(from: Vec3, to: Vec3, t: f32) -> Vec3 {
    // The angle from atan2(|a×b|, a·b): accurate near 0 and near π.
    let angle = from.cross(to).length().atan2(from.dot(to));
    if angle < 1e-6 {
        return from.lerp(to, t).normalize();
    }
    let sin = angle.sin();
    let towards = if sin < 1e-6 {
        from.any_orthonormal_vector()
    } else {
        // The unit vector perpendicular to `from`, in the plane of both.
        ((to - from * angle.cos()) / sin).normalize()
    };
    let turned = angle * t;
    (from * turned.cos() + towards * turned.sin()).normalize()
}

/// Where a frame falls among the keys.
enum Span {
    /// Before the first key, at a key, or after the last: that key.
    Hold(DirectionKey),
    /// Between two keys, at the (eased) fraction t.
    Between(DirectionKey, DirectionKey, f32),
}

impl DirectionTrack {
    fn span(&self, frame: f32) -> Span {
        let fallback = DirectionKey::Angles {
            azimuth: 0.0,
            elevation: 0.0,
        };
        let (Some(&(first, first_key)), Some(&(last, last_key))) =
            (self.keys.first(), self.keys.last())
        else {
            return Span::Hold(fallback);
        };
        if frame <= first {
            return Span::Hold(first_key);
        }
        if frame >= last {
            return Span::Hold(last_key);
        }
        // The pair of keys around the frame: the first key after it, and the one before.
        let next = self
            .keys
            .partition_point(|(key_frame, _)| *key_frame <= frame);
        let ((start, from), (end, to)) = (self.keys[next - 1], self.keys[next]);
        let t = (frame - start) / (end - start);
        let t = if self.interpolation == Interpolation::Smooth {
            smoothstep(t)
        } else {
            t
        };
        Span::Between(from, to, t)
    }

    /// The unit vector towards the light at `frame` (1-based, fractional allowed).
    pub fn direction_at(&self, frame: f32, basis: &Basis) -> Vec3 {
        match self.interpolated(frame, basis) {
            Interpolated::Angles(azimuth, elevation) => angles_to_vector(azimuth, elevation, basis),
            Interpolated::Vector(vector) => vector,
        }
    }

    /// (azimuth, elevation) in radians at `frame`, azimuth wrapped into
    /// (−π, π]; for slerped or vector keys, computed from the vector.
    pub fn angles_at(&self, frame: f32, basis: &Basis) -> (f32, f32) {
        match self.interpolated(frame, basis) {
            Interpolated::Angles(azimuth, elevation) => (wrap_angle(azimuth), elevation),
            Interpolated::Vector(vector) => vector_to_angles(vector, basis),
        }
    }

    fn interpolated(&self, frame: f32, basis: &Basis) -> Interpolated {
        let angles = |key| match key {
            DirectionKey::Angles { azimuth, elevation } => Some((azimuth, elevation)),
            DirectionKey::Vector(_) => None,
        };
        match self.span(frame) {
            Span::Hold(key) => match angles(key) {
                Some((azimuth, elevation)) => Interpolated::Angles(azimuth, elevation),
                None => Interpolated::Vector(key_vector(key, basis)),
            },
            Span::Between(from, to, t) => match (angles(from), angles(to), self.interpolation) {
                (
                    Some((az0, el0)),
                    Some((az1, el1)),
                    Interpolation::Linear | Interpolation::Smooth,
                ) => Interpolated::Angles(az0 + (az1 - az0) * t, el0 + (el1 - el0) * t),
                _ => Interpolated::Vector(slerp(key_vector(from, basis), key_vector(to, basis), t)),
            },
        }
    }
}

/// A direction as angles (radians, unwrapped) or as a unit vector.
enum Interpolated {
    Angles(f32, f32),
    Vector(Vec3),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_keeps_pi_and_maps_minus_pi_to_pi() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-6);
        assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-6);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    #[test]
    fn smoothstep_ends_and_middle() {
        assert_eq!(
            (smoothstep(0.0), smoothstep(0.5), smoothstep(1.0)),
            (0.0, 0.5, 1.0)
        );
        assert_eq!((smoothstep(-1.0), smoothstep(2.0)), (0.0, 1.0));
    }

    #[test]
    fn slerp_is_total_and_unit() {
        let (a, b) = (Vec3::X, Vec3::Y);
        let mid = slerp(a, b, 0.5);
        assert!((mid - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
        assert_eq!(slerp(a, a, 0.3), a);
        // Opposite vectors: some great circle, still unit and perpendicular halfway.
        let half = slerp(a, -a, 0.5);
        assert!((half.length() - 1.0).abs() < 1e-6 && half.dot(a).abs() < 1e-6);
        assert!((slerp(a, -a, 1.0) + a).length() < 1e-6);
    }

    #[test]
    fn angles_and_vectors_invert_each_other() {
        let basis = Basis {
            forward: Vec3::NEG_Z,
            right: Vec3::X,
            up: Vec3::Y,
        };
        for (azimuth, elevation) in [(0.0, 0.0), (1.0, 0.5), (-2.5, -1.2), (PI, 0.3)] {
            let v = angles_to_vector(azimuth, elevation, &basis);
            let (az, el) = vector_to_angles(v, &basis);
            assert!(wrap_angle(az - azimuth).abs() < 1e-5 && (el - elevation).abs() < 1e-5);
        }
    }

    #[test]
    fn a_track_without_keys_points_at_the_viewer() {
        let basis = Basis {
            forward: Vec3::NEG_Z,
            right: Vec3::X,
            up: Vec3::Y,
        };
        let empty = DirectionTrack {
            keys: Vec::new(),
            interpolation: Interpolation::Linear,
        };
        assert_eq!(empty.direction_at(3.0, &basis), Vec3::Z);
    }
}
