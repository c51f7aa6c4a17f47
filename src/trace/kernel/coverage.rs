//! The exact coverage of a pixel by the orthographic sphere: its silhouette
//! is a disc in the image plane, and the disc's area inside a pixel's square
//! is closed form. An adaptive render takes it as the pixel's alpha, so that
//! a silhouette pixel needs samples only for its shading, not its coverage.

use crate::scene::Basis;
use crate::trace::camera::RayGenerator;
use glam::Vec3;

/// The sphere's silhouette in pixel units: pixel (i, j) is the square
/// [i, i+1]×[j, j+1], y downwards, as [`crate::trace::camera`] places rays.
#[derive(Clone, Copy, Debug)]
pub(super) struct Disc {
    cx: f64,
    cy: f64,
    radius: f64,
    /// The camera's, to turn a point of the disc into the sphere's normal.
    basis: Basis,
}

impl Disc {
    /// The silhouette of the sphere at `center` of `radius` seen by the
    /// orthographic camera of `rays`, `view_height` world units, in an
    /// image of `width`×`height` pixels.
    pub fn new(
        rays: &RayGenerator,
        view_height: f32,
        (width, height): (u32, u32),
        center: Vec3,
        radius: f32,
    ) -> Disc {
        let basis = rays.basis();
        let pixel = f64::from(view_height) / f64::from(height);
        // From where the rays start, which for an eye far away is not the
        // eye: the rays' own image plane.
        let offset = center - rays.origin();
        Disc {
            cx: 0.5 * f64::from(width) + f64::from(offset.dot(basis.right)) / pixel,
            cy: 0.5 * f64::from(height) - f64::from(offset.dot(basis.up)) / pixel,
            radius: f64::from(radius) / pixel,
            basis,
        }
    }

    /// The sphere's normal seen at pixel (x, y)'s centre, or, for a centre
    /// off the disc, at the nearest point of its rim (unit up to rounding).
    pub fn normal(&self, x: u32, y: u32) -> Vec3 {
        self.normal_of(self.column(x), self.row(y))
    }

    /// The disc coordinate u of column `x`'s pixel centres (1 at the rim
    /// to the right), which [`Disc::normal_of`] takes: a row of normals
    /// divides by the radius once a column, not once a pixel.
    pub fn column(&self, x: u32) -> f64 {
        (f64::from(x) + 0.5 - self.cx) / self.radius
    }

    /// The disc coordinate v of row `y`'s pixel centres (1 at the top).
    pub fn row(&self, y: u32) -> f64 {
        (self.cy - (f64::from(y) + 0.5)) / self.radius
    }

    /// The normals at pixel (x, y)'s centre and its four corners, each
    /// taken as [`Disc::normal`] takes the centre's. Where a light faces
    /// none of them it faces none of the pixel's part of the disc, as far
    /// as a partly covered pixel goes: that part is a sliver between the
    /// rim and the corners inside it. The rim point alone is not enough:
    /// with the light near the eye the rim is the terminator, so its normal
    /// can face away while the rest of the sliver, turned towards the eye,
    /// is lit.
    pub fn normals_across(&self, x: u32, y: u32) -> [Vec3; 5] {
        let (x, y) = (f64::from(x), f64::from(y));
        [(0.5, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
            .map(|(dx, dy)| self.normal_at(x + dx, y + dy))
    }

    /// One normal of pixel (x, y)'s part of the disc, for a sliver no
    /// sample hit: the mean of [`Disc::normals_across`], which lie on the
    /// sliver's rim and at its corners inside the disc.
    pub fn sliver_normal(&self, x: u32, y: u32) -> Vec3 {
        let sum: Vec3 = self.normals_across(x, y).into_iter().sum();
        sum.normalize_or(self.normal(x, y))
    }

    /// The normal seen at the image point (px, py), in pixels, or at the
    /// nearest point of the rim for a point off the disc.
    fn normal_at(&self, px: f64, py: f64) -> Vec3 {
        self.normal_of((px - self.cx) / self.radius, (self.cy - py) / self.radius)
    }

    /// The normal seen at the disc coordinates (u, v), or at the nearest
    /// point of the rim where u² + v² > 1.
    pub fn normal_of(&self, u: f64, v: f64) -> Vec3 {
        let squared = u * u + v * v;
        if squared > 1.0 {
            let scale = squared.sqrt().recip();
            self.world(u * scale, v * scale, 0.0)
        } else {
            self.world(u, v, (1.0 - squared).sqrt())
        }
    }

    /// The unit vector of components (u, v, w) along the camera's right,
    /// up and towards the eye: the normal at disc point (u, v), whose w is
    /// √(1 − u² − v²).
    pub fn world(&self, u: f64, v: f64, w: f64) -> Vec3 {
        let b = &self.basis;
        u as f32 * b.right + v as f32 * b.up - w as f32 * b.forward
    }

    /// The disc's radius in pixels.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Pixel (x, y)'s square in disc coordinates: u from `u0` to `u1`, v
    /// from `v0` to `v1` (v up, so `v0` is the square's lower edge).
    pub fn square(&self, x: u32, y: u32) -> [f64; 4] {
        let (x, y) = (f64::from(x), f64::from(y));
        let u = |px: f64| (px - self.cx) / self.radius;
        let v = |py: f64| (self.cy - py) / self.radius;
        [u(x), u(x + 1.0), v(y + 1.0), v(y)]
    }

    /// `direction` in the camera's right, up and towards-the-eye components.
    pub fn components(&self, direction: Vec3) -> [f64; 3] {
        let b = &self.basis;
        [b.right, b.up, -b.forward].map(|axis| f64::from(direction.dot(axis)))
    }

    /// The fraction of pixel (x, y)'s square inside the disc, in [0, 1].
    pub fn coverage(&self, x: u32, y: u32) -> f32 {
        let (x0, x1) = (f64::from(x) - self.cx, f64::from(x) + 1.0 - self.cx);
        let (y0, y1) = (f64::from(y) - self.cy, f64::from(y) + 1.0 - self.cy);
        let r2 = self.radius * self.radius;
        // The square's nearest and farthest points from the disc's centre
        // settle every pixel away from the silhouette without a square root.
        let nearest = |lo: f64, hi: f64| 0f64.clamp(lo, hi);
        if nearest(x0, x1).powi(2) + nearest(y0, y1).powi(2) >= r2 {
            return 0.0;
        }
        let farthest = |lo: f64, hi: f64| lo.abs().max(hi.abs());
        if farthest(x0, x1).powi(2) + farthest(y0, y1).powi(2) <= r2 {
            return 1.0;
        }
        let area = self.clamped_integral(x0, x1, y1) - self.clamped_integral(x0, x1, y0);
        area.clamp(0.0, 1.0) as f32
    }

    /// Pixel (x, y)'s exact coverage where an adaptive render's first pass
    /// flags it partial: where that is neither 0 nor 1, or disagrees with
    /// whether its centre's ray hit (`centre`); None where the centre's
    /// coverage, 0 or 1, is exact.
    pub fn partial(&self, x: u32, y: u32, centre: bool) -> Option<f32> {
        let exact = self.coverage(x, y);
        let agrees = if centre { exact == 1.0 } else { exact == 0.0 };
        (!agrees).then_some(exact)
    }

    /// ∫ₐᵇ clamp(y, −h(X), h(X)) dX with h(X) = √(r² − X²) the disc's half
    /// chord (0 outside it): the disc's area inside [a, b]×(−∞, y] minus
    /// half its area inside [a, b], so that the area inside [a, b]×[y0, y1]
    /// is the difference of two of them.
    fn clamped_integral(&self, a: f64, b: f64, y: f64) -> f64 {
        let r = self.radius;
        // Where |X| < w the chord reaches past y, and the clamp is y.
        let w = (r * r - y * y).max(0.0).sqrt();
        let (lo, hi) = (a.max(-w), b.min(w));
        let inside = (hi - lo).max(0.0);
        let chord = self.half_chord_integral(a, b)
            - if inside > 0.0 {
                self.half_chord_integral(lo, hi)
            } else {
                0.0
            };
        y * inside + y.signum() * chord
    }

    /// ∫ₐᵇ h(X) dX: ½(X·h(X) + r²·asin(X/r)) between the limits, each
    /// clamped to the disc.
    fn half_chord_integral(&self, a: f64, b: f64) -> f64 {
        let r = self.radius;
        let primitive = |x: f64| {
            let x = x.clamp(-r, r);
            0.5 * (x * (r * r - x * x).max(0.0).sqrt() + r * r * (x / r).clamp(-1.0, 1.0).asin())
        };
        primitive(b) - primitive(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(cx: f64, cy: f64, radius: f64) -> Disc {
        let camera = crate::scene::Camera {
            projection: crate::scene::Projection::Orthographic { height: 2.0 },
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
        };
        Disc {
            cx,
            cy,
            radius,
            basis: camera.basis(),
        }
    }

    #[test]
    fn the_normal_faces_the_eye_at_the_centre_and_is_sideways_at_the_rim() {
        let d = disc(10.5, 10.5, 5.0);
        assert!((d.normal(10, 10) - Vec3::Z).length() < 1e-6);
        assert!((d.normal(30, 10) - Vec3::X).length() < 1e-6);
        assert!((d.normal(10, 0) - Vec3::Y).length() < 1e-3);
    }

    /// A row's normals from its column and row coordinates, as the
    /// adaptive first pass takes them, are the pixel centres' to the bit,
    /// on the disc and off it.
    #[test]
    fn normals_from_columns_and_rows_are_the_centres_to_the_bit() {
        let d = disc(16.2, 15.9, 9.37);
        for y in 0..32 {
            for x in 0..32 {
                let centre = d.normals_across(x, y)[0];
                let of = d.normal_of(d.column(x), d.row(y));
                assert_eq!(
                    of.to_array().map(f32::to_bits),
                    centre.to_array().map(f32::to_bits)
                );
                assert!(
                    of.is_finite() && (of.length() - 1.0).abs() < 1e-5,
                    "{x} {y}"
                );
            }
        }
    }

    #[test]
    fn a_sliver_whose_rim_faces_away_from_a_front_light_faces_it_inside() {
        // A disc of radius 64 px centred in a 160² frame, and a pixel at
        // its upper left whose lower-right corner it covers: the pixel's
        // centre is 0.49 px off the rim, that corner 0.22 px inside, where
        // the normal leans 4.7° towards the eye.
        let d = disc(80.0, 80.0, 64.0);
        let light = Vec3::new(0.226_907, 0.169_974, 0.958_969);
        let rim = d.normal(37, 31);
        assert!(rim.z.abs() < 1e-6 && rim.dot(light) < 0.0, "{rim}");
        let across = d.normals_across(37, 31);
        assert_eq!(across[0], rim);
        let inner = across[4];
        assert!(inner.z > 0.08 && inner.dot(light) > 0.05, "{inner}");
        // Inside the disc every point is the centre's own.
        assert!(d.normals_across(80, 80).iter().all(|n| n.z > 0.99));
    }

    /// The fraction of an n×n grid of points in pixel (x, y) inside the disc.
    fn counted(d: &Disc, x: u32, y: u32, n: u32) -> f64 {
        let inside = (0..n * n)
            .filter(|i| {
                let px = f64::from(x) + (f64::from(i % n) + 0.5) / f64::from(n);
                let py = f64::from(y) + (f64::from(i / n) + 0.5) / f64::from(n);
                (px - d.cx).powi(2) + (py - d.cy).powi(2) < d.radius * d.radius
            })
            .count();
        inside as f64 / f64::from(n * n)
    }

    #[test]
    fn coverage_matches_a_fine_grid_count() {
        // A large disc, one smaller than a pixel, one a pixel across, one
        // centred on a pixel corner.
        for d in [
            disc(20.3, 17.8, 12.6),
            disc(5.4, 5.7, 0.3),
            disc(4.5, 6.1, 0.5),
            disc(8.0, 8.0, 3.0),
        ] {
            for y in 0..40 {
                for x in 0..40 {
                    let exact = f64::from(d.coverage(x, y));
                    let count = counted(&d, x, y, 400);
                    assert!(
                        (exact - count).abs() < 4e-3,
                        "{d:?} at ({x}, {y}): exact {exact}, counted {count}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_disc_inside_one_pixel_covers_its_area() {
        let d = disc(3.5, 2.5, 0.2);
        let area = std::f64::consts::PI * 0.04;
        assert!((f64::from(d.coverage(3, 2)) - area).abs() < 1e-6);
        assert_eq!(d.coverage(2, 2), 0.0);
    }

    #[test]
    fn the_coverage_of_the_whole_frame_is_the_disc_area() {
        let d = disc(16.2, 15.9, 9.37);
        let total: f64 = (0..32)
            .flat_map(|y| (0..32).map(move |x| (x, y)))
            .map(|(x, y)| f64::from(d.coverage(x, y)))
            .sum();
        let area = std::f64::consts::PI * 9.37 * 9.37;
        assert!((total - area).abs() < 1e-3 * area, "{total} vs {area}");
    }

    #[test]
    fn a_disc_larger_than_the_frame_covers_it() {
        let d = disc(8.0, 8.0, 1e4);
        assert_eq!(d.coverage(0, 0), 1.0);
        assert_eq!(d.coverage(15, 15), 1.0);
    }
}
