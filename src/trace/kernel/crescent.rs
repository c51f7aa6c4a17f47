//! The lit crescent of the orthographic sphere lit from behind: where a
//! light is so near the back that the lit part of the disc is thinner than
//! a pixel, a refined pixel integrates that light along the crescent
//! itself rather than over its square.
//!
//! With a = −L·E > 0 (the light behind the sphere), the disc point p of
//! the normal (p, √(1 − |p|²)) faces the light where ℓ·p > a·√(1 − |p|²),
//! ℓ the light's direction in the image plane, |ℓ| = √(1 − a²). Squared,
//! that is p₁² > a²(1 − p₂²) along e1 = ℓ/|ℓ| and e2 across it: the lit
//! points lie between the terminator's ellipse (semi-axes a along e1, 1
//! along e2) and the silhouette, on the light's side. Written
//!
//!   p = t·√(1 − w²)·e1 + w·e2,  w ∈ (−1, 1),  t ∈ (a, 1),
//!   dA = √(1 − w²) dw dt,
//!
//! the crescent is a rectangle in (w, t), and for each w its points are a
//! segment along e1, which a pixel's square clips exactly. A pixel's
//! integral then takes the midpoints of [`CRESCENT_STEPS`] steps: across
//! the pixel's extent in w, split where the segments' clipped length
//! changes its course, and along each clipped segment by the angle from
//! the rim, acos t, in which the normal turns evenly from the rim towards
//! the terminator. The
//! square's 16 or 36 stratified samples would hit a crescent a fraction
//! of their spacing wide by chance, each hit counting for 1/16 or 1/36 of
//! the pixel: a rim of a few pixels too bright with black gaps between.

use super::coverage::Disc;
use crate::plan::{CRESCENT_STEPS, THIN_CRESCENT_PIXELS};
use glam::Vec3;

/// One light's lit crescent on the disc, where it is thin enough to be
/// integrated along itself.
#[derive(Clone, Copy, Debug)]
pub(super) struct Crescent {
    /// The light's index in the frame.
    light: usize,
    /// −L·E: the terminator's semi-axis along the light, in disc units.
    a: f64,
    /// The light's direction in the image plane (u right, v up), unit.
    e1: (f64, f64),
}

impl Crescent {
    /// The crescent of frame light `light`, towards `direction`, on `disc`,
    /// where it is at most [`THIN_CRESCENT_PIXELS`] wide (1 − a of the
    /// radius, at its middle); None where the light is not behind the
    /// sphere or its crescent is wider, and the square's samples resolve
    /// it.
    pub fn of(disc: &Disc, light: usize, direction: Vec3) -> Option<Crescent> {
        let [lu, lv, le] = disc.components(direction);
        let a = -le;
        if !(a > 0.0 && (1.0 - a) * disc.radius() <= THIN_CRESCENT_PIXELS) {
            return None;
        }
        let across = lu.hypot(lv);
        // Straight behind, the crescent is empty, and any e1 will do.
        let e1 = if across > 0.0 {
            (lu / across, lv / across)
        } else {
            (1.0, 0.0)
        };
        Some(Crescent { light, a, e1 })
    }

    /// The light's index in the frame.
    pub fn light(&self) -> usize {
        self.light
    }

    /// The crescent's axes in the image plane: e1 towards the light, e2
    /// across it (e1 turned a quarter anticlockwise).
    fn axes(&self) -> ((f64, f64), (f64, f64)) {
        (self.e1, (-self.e1.1, self.e1.0))
    }

    /// The samples of pixel (x, y)'s integral along the crescent, each a
    /// unit normal and its weight, appended to `out`: Σ weight·f(normal)
    /// is the mean of f over the pixel's square, f taken as 0 off the
    /// crescent. None where the crescent misses the square.
    pub fn samples(&self, disc: &Disc, (x, y): (u32, u32), out: &mut Vec<(Vec3, f32)>) {
        let square = disc.square(x, y);
        let (e1, e2) = self.axes();
        let mut breaks = Breaks::default();
        self.breaks(square, &mut breaks);
        let breaks = breaks.sorted();
        let [lo, .., hi] = breaks else {
            return;
        };
        let (steps_w, steps_t) = CRESCENT_STEPS;
        let total = hi - lo;
        let r2 = disc.radius() * disc.radius();
        for piece in breaks.windows(2) {
            let (start, length) = (piece[0], piece[1] - piece[0]);
            if length.is_nan() || length <= 0.0 {
                continue;
            }
            // Every piece at least one step, the rest by length.
            let steps = (f64::from(steps_w) * length / total).round().max(1.0);
            let dw = length / steps;
            for i in 0..steps as u32 {
                let w = start + dw * (f64::from(i) + 0.5);
                let c = (1.0 - w * w).sqrt();
                let Some((t0, t1)) = self.clipped(c, w, square) else {
                    continue;
                };
                // Across the width, by the angle ψ = acos t from the rim:
                // N·E = c·sin ψ and N·L = c·sin(ψₐ − ψ), both smooth in ψ,
                // where in t they are square roots, steep at the rim.
                let (psi0, psi1) = (angle_from_rim(t1), angle_from_rim(t0));
                let d_psi = (psi1 - psi0) / f64::from(steps_t);
                for j in 0..steps_t {
                    let psi = psi0 + d_psi * (f64::from(j) + 0.5);
                    let (sin, t) = psi.sin_cos();
                    let along = t * c;
                    let (u, v) = (along * e1.0 + w * e2.0, along * e1.1 + w * e2.1);
                    // dA = c dw dt, dt = sin ψ dψ, in pixels.
                    let weight = (r2 * dw * c * sin * d_psi) as f32;
                    out.push((disc.world(u, v, c * sin), weight));
                }
            }
        }
    }

    /// The values of w where the clipped length of the crescent's segments
    /// in `square` may change its course, into `breaks`: where an edge of
    /// the square meets the silhouette (p1² + p2² = 1) or the terminator's
    /// ellipse (p1²/a² + p2² = 1) on the light's side, the corners inside
    /// the crescent, and the horns (w = ±1) inside the square. Between two
    /// of them the length is smooth. The least and the greatest are the
    /// range of w over the crescent's part in the square, exactly: a linear
    /// function over a region bounded by segments and conic arcs is least
    /// and greatest at a corner, where an edge meets an arc, or where it is
    /// extreme along an arc, which w is only at the horns.
    ///
    /// The square's edges cut a thin crescent across its width, and the
    /// length then rises from 0 to the crescent's whole width within a
    /// small fraction of the square's range of w: steps of the range that
    /// ignore those breaks miss or double the rise, a bias of a few per
    /// cent a pixel.
    fn breaks(&self, [u0, u1, v0, v1]: [f64; 4], breaks: &mut Breaks) {
        let (e1, e2) = self.axes();
        // The square's corners in (p1, p2), in order round it.
        let corners = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]
            .map(|(u, v)| (u * e1.0 + v * e1.1, u * e2.0 + v * e2.1));
        let a = self.a;
        let inside = |(p1, p2): (f64, f64)| {
            p1 >= 0.0 && p1 * p1 + p2 * p2 <= 1.0 && p1 * p1 >= a * a * (1.0 - p2 * p2)
        };
        for (i, &corner) in corners.iter().enumerate() {
            if inside(corner) {
                breaks.push(corner.1);
            }
            let next = corners[(i + 1) % 4];
            let d = (next.0 - corner.0, next.1 - corner.1);
            for scale in [1.0, a] {
                // |(p1/scale, p2)|² = 1 along corner + s·d: a quadratic in s.
                let (q1, d1) = (corner.0 / scale, d.0 / scale);
                let qa = d1 * d1 + d.1 * d.1;
                let qb = 2.0 * (q1 * d1 + corner.1 * d.1);
                let qc = q1 * q1 + corner.1 * corner.1 - 1.0;
                for s in roots(qa, qb, qc) {
                    let point = (corner.0 + s * d.0, corner.1 + s * d.1);
                    if (0.0..=1.0).contains(&s) && point.0 >= 0.0 {
                        breaks.push(point.1);
                    }
                }
            }
        }
        for horn in [-1.0, 1.0] {
            let (u, v) = (horn * e2.0, horn * e2.1);
            if (u0..=u1).contains(&u) && (v0..=v1).contains(&v) {
                breaks.push(horn);
            }
        }
    }

    /// The part (t0, t1) of (a, 1) where the crescent's segment at w, the
    /// points t·c·e1 + w·e2 (c = √(1 − w²)), lies in the square
    /// [u0, u1]×[v0, v1]; None where it is empty.
    fn clipped(&self, c: f64, w: f64, [u0, u1, v0, v1]: [f64; 4]) -> Option<(f64, f64)> {
        let (e1, e2) = self.axes();
        let (mut t0, mut t1) = (self.a, 1f64);
        for (lo, hi, along, offset) in [(u0, u1, c * e1.0, w * e2.0), (v0, v1, c * e1.1, w * e2.1)]
        {
            if along == 0.0 {
                // The segment runs along this edge's direction: wholly in
                // or wholly out.
                if !(lo..=hi).contains(&offset) {
                    return None;
                }
                continue;
            }
            let (ta, tb) = ((lo - offset) / along, (hi - offset) / along);
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
        }
        (t1 > t0).then_some((t0, t1))
    }
}

/// The breaks of one pixel's integral ([`Crescent::breaks`]): at most 4
/// corners, 16 meetings of an edge and a conic and 2 horns.
#[derive(Default)]
struct Breaks {
    values: [f64; 22],
    len: usize,
}

impl Breaks {
    fn push(&mut self, w: f64) {
        self.values[self.len] = w.clamp(-1.0, 1.0);
        self.len += 1;
    }

    /// The breaks in increasing order.
    fn sorted(&mut self) -> &[f64] {
        let values = &mut self.values[..self.len];
        values.sort_unstable_by(f64::total_cmp);
        values
    }
}

/// acos t for t in [0, 1], as 2·asin √((1 − t)/2), which keeps its
/// digits near t = 1, the rim.
fn angle_from_rim(t: f64) -> f64 {
    2.0 * (0.5 * (1.0 - t)).sqrt().asin()
}

/// The real roots of a·s² + b·s + c (a > 0), by the form that keeps
/// their digits; none where they are complex.
fn roots(a: f64, b: f64, c: f64) -> impl Iterator<Item = f64> {
    let discriminant = b * b - 4.0 * a * c;
    let pair = (discriminant >= 0.0 && a > 0.0).then(|| {
        let q = -0.5 * (b + b.signum() * discriminant.sqrt());
        if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) }
    });
    pair.into_iter().flat_map(|(s0, s1)| [s0, s1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Camera, Projection};

    /// A unit sphere's disc of `radius` pixels centred in a frame of
    /// `size`², seen from +z.
    fn disc(size: u32, radius: f32) -> Disc {
        let camera = Camera {
            projection: Projection::Orthographic { height: 2.0 },
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
        };
        let height = size as f32 / radius;
        let rays = crate::trace::camera::RayGenerator::new(&camera, size, size, &[]);
        Disc::new(&rays, height, (size, size), Vec3::ZERO, 1.0)
    }

    /// The direction of azimuth and elevation in degrees, azimuth 0
    /// towards the eye (+z), 90 to the right.
    fn light(azimuth: f64, elevation: f64) -> Vec3 {
        let (a, e) = (azimuth.to_radians(), elevation.to_radians());
        Vec3::new(
            (e.cos() * a.sin()) as f32,
            e.sin() as f32,
            (e.cos() * a.cos()) as f32,
        )
    }

    #[test]
    fn only_a_thin_crescent_behind_is_integrated_along_itself() {
        let d = disc(128, 50.0);
        // (1 − cos θ)·50 ≤ 2 for θ up to 16.3° from the back.
        assert!(Crescent::of(&d, 0, light(180.0, 0.0)).is_some());
        assert!(Crescent::of(&d, 0, light(165.0, 0.0)).is_some());
        assert!(Crescent::of(&d, 0, light(160.0, 0.0)).is_none());
        assert!(Crescent::of(&d, 0, light(90.0, 0.0)).is_none());
        assert!(Crescent::of(&d, 0, light(0.0, 0.0)).is_none());
        // 11.2° from the back: 0.95 pixels wide; 17.9°: 2.4.
        assert!(Crescent::of(&d, 0, light(175.0, 10.0)).is_some());
        assert!(Crescent::of(&d, 0, light(170.0, 15.0)).is_none());
        assert_eq!(Crescent::of(&d, 3, light(178.0, 0.0)).unwrap().light(), 3);
    }

    /// Σ weight over pixel (x, y)'s samples: the crescent's area in it.
    fn area(c: &Crescent, d: &Disc, x: u32, y: u32) -> f64 {
        let mut samples = Vec::new();
        c.samples(d, (x, y), &mut samples);
        samples.iter().map(|(_, w)| f64::from(*w)).sum()
    }

    #[test]
    fn the_weights_of_the_frame_sum_to_the_crescents_area() {
        // Half the disc less half the ellipse: (π/2)(1 − a)·r² pixels.
        for (azimuth, elevation) in [(176.0, 0.0), (178.0, 1.5), (172.0, -3.0), (179.9, 0.0)] {
            let d = disc(128, 50.0);
            let l = light(azimuth, elevation);
            let c = Crescent::of(&d, 0, l).unwrap();
            let total: f64 = (0..128)
                .flat_map(|y| (0..128).map(move |x| (x, y)))
                .map(|(x, y)| area(&c, &d, x, y))
                .sum();
            let a = -f64::from(l.z);
            let expected = std::f64::consts::FRAC_PI_2 * (1.0 - a) * 2500.0;
            assert!(
                (total - expected).abs() < 2e-3 * expected,
                "{azimuth} {elevation}: {total} against {expected}"
            );
        }
    }

    #[test]
    fn each_pixels_weights_are_its_share_of_the_crescent() {
        // Counted on a fine grid of each pixel near the rim: the points
        // inside the disc that face the light.
        let d = disc(64, 24.0);
        let l = light(174.0, 2.0);
        let c = Crescent::of(&d, 0, l).unwrap();
        let n = 600;
        let mut crossed = 0;
        for (x, y) in (0..64).flat_map(|y| (0..64).map(move |x| (x, y))) {
            let [u0, u1, v0, v1] = d.square(x, y);
            let far = u0.abs().max(u1.abs()).hypot(v0.abs().max(v1.abs()));
            let near = (0f64.clamp(u0, u1)).hypot(0f64.clamp(v0, v1));
            if far < 0.99 || near > 1.0 {
                assert_eq!(area(&c, &d, x, y), 0.0, "({x}, {y}) is off the crescent");
                continue;
            }
            let lit = (0..n * n)
                .filter(|i| {
                    let u = u0 + (u1 - u0) * (f64::from(i % n) + 0.5) / f64::from(n);
                    let v = v0 + (v1 - v0) * (f64::from(i / n) + 0.5) / f64::from(n);
                    let r2 = u * u + v * v;
                    r2 < 1.0 && d.world(u, v, (1.0 - r2).sqrt()).dot(l) > 0.0
                })
                .count() as f64
                / f64::from(n * n);
            let weights = area(&c, &d, x, y);
            crossed += usize::from(lit > 0.0);
            assert!(
                (weights - lit).abs() < 2e-4 + 0.005 * lit,
                "({x}, {y}): weights {weights}, counted {lit}"
            );
        }
        assert!(crossed > 60, "{crossed} pixels cross the crescent");
    }

    #[test]
    fn its_normals_face_the_light_and_the_eye() {
        let d = disc(96, 40.0);
        let l = light(177.0, -1.0);
        let c = Crescent::of(&d, 0, l).unwrap();
        let mut samples = Vec::new();
        for y in 0..96 {
            for x in 0..96 {
                c.samples(&d, (x, y), &mut samples);
            }
        }
        assert!(samples.len() > 1000);
        for (n, w) in samples {
            assert!((n.length() - 1.0).abs() < 1e-5 && n.z >= 0.0, "{n}");
            assert!(n.dot(l) > -1e-6, "{n} faces away");
            assert!(w.is_finite() && w >= 0.0);
        }
    }

    #[test]
    fn straight_behind_there_is_nothing_lit() {
        let d = disc(64, 25.0);
        let c = Crescent::of(&d, 0, Vec3::new(0.0, 0.0, -1.0)).unwrap();
        let mut samples = Vec::new();
        for y in 0..64 {
            for x in 0..64 {
                c.samples(&d, (x, y), &mut samples);
            }
        }
        assert!(samples.is_empty());
    }
}
