//! The pixels of objects whose image is narrower than the spacing of an
//! adaptive render's first-pass centres. Such an object can fall between
//! the centres altogether: no centre sees it, so no neighbour differs from
//! another, and the decision, which sees only the centres, would leave it
//! out of the frame. Its pixels are refined whatever their centres see,
//! and their samples cast every shadow ray (the neighbours' centres, which
//! saw something else, answer nothing about it).
//!
//! An object is told by the box around it ([`Shape::bounds`]), projected:
//! a box narrower than [`NARROW_PIXELS`] along x or along y. A thin object
//! laid diagonally, or a thin part of a larger one, is not told: its box is
//! wide both ways (docs/limits.md).

use crate::plan::NARROW_PIXELS;
use crate::trace::bvh::Aabb;
use crate::trace::camera::RayGenerator;
use crate::trace::shapes::Shape;
use glam::DVec2;

/// For each row of a `width` × `height` frame, in order, the pixels that
/// an object among `shapes` with a narrow image may cover.
pub(super) fn narrow_object_pixels(
    shapes: &[Shape],
    rays: &RayGenerator,
    (width, height): (u32, u32),
) -> Vec<Vec<u32>> {
    let mut rows = vec![Vec::new(); height as usize];
    for bounds in shapes.iter().filter_map(Shape::bounds) {
        let Some((min, max)) = image_box(&bounds, rays, (width, height)) else {
            continue;
        };
        if (max - min).min_element() >= NARROW_PIXELS {
            continue;
        }
        // The pixels the box touches, within the frame.
        let pixels = |lo: f64, hi: f64, size: u32| {
            let last = f64::from(size) - 1.0;
            (hi >= 0.0 && lo < f64::from(size))
                .then(|| (lo.floor().max(0.0) as u32, hi.floor().min(last) as u32))
        };
        let (Some(xs), Some(ys)) = (pixels(min.x, max.x, width), pixels(min.y, max.y, height))
        else {
            continue;
        };
        for row in &mut rows[ys.0 as usize..=ys.1 as usize] {
            row.extend(xs.0..=xs.1);
        }
    }
    for row in &mut rows {
        row.sort_unstable();
        row.dedup();
    }
    rows
}

/// The least and greatest image positions of the corners of `bounds`, or
/// None where the camera does not see every corner in front of it (then
/// the object reaches past the eye, and its image is not narrow).
fn image_box(
    bounds: &Aabb,
    rays: &RayGenerator,
    (width, height): (u32, u32),
) -> Option<(DVec2, DVec2)> {
    bounds.corners().into_iter().try_fold(
        (DVec2::INFINITY, DVec2::NEG_INFINITY),
        |(min, max), corner| {
            let at = rays.image_position(corner, width, height)?;
            Some((min.min(at), max.max(at)))
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene;
    use glam::Vec3;

    /// The rays of a perspective camera 5 from the origin, 32×32.
    fn rays() -> RayGenerator {
        let json = r#"{"name": "n", "frames": 1, "resolution": [32, 32],
            "camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "fov_deg": 40},
            "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}],
            "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}]}"#;
        let scene = scene::parse(json, "n.json").unwrap();
        RayGenerator::new(&scene.camera, 32, 32, &[])
    }

    fn sphere(center: Vec3, radius: f32) -> Shape {
        Shape::Sphere { center, radius }
    }

    #[test]
    fn a_small_object_s_pixels_and_no_others() {
        // 0.114 a pixel at the origin: a box 0.14 across spans pixels 15
        // and 16 of the rows and columns either side of the centre.
        let rows = narrow_object_pixels(&[sphere(Vec3::ZERO, 0.07)], &rays(), (32, 32));
        for (y, row) in rows.iter().enumerate() {
            let expected: &[u32] = if (15..=16).contains(&y) {
                &[15, 16]
            } else {
                &[]
            };
            assert_eq!(row, expected, "row {y}");
        }
        // Large, planes, behind the eye, or out of the frame: none.
        for shape in [
            sphere(Vec3::ZERO, 1.0),
            Shape::Plane {
                point: Vec3::ZERO,
                normal: Vec3::Z,
            },
            sphere(Vec3::new(0.0, 0.0, 9.0), 0.01),
            sphere(Vec3::new(9.0, 0.0, 0.0), 0.01),
        ] {
            let rows = narrow_object_pixels(std::slice::from_ref(&shape), &rays(), (32, 32));
            assert!(rows.iter().all(Vec::is_empty), "{shape:?}");
        }
    }

    #[test]
    fn a_long_thin_object_is_narrow_along_one_axis() {
        // A torus seen edge on: 2 units wide, 0.04 tall.
        let torus = Shape::Torus {
            center: Vec3::ZERO,
            axis: Vec3::Y,
            major_radius: 0.98,
            minor_radius: 0.02,
        };
        let rows = narrow_object_pixels(&[torus], &rays(), (32, 32));
        let marked: Vec<usize> = (0..32).filter(|&y| !rows[y].is_empty()).collect();
        assert!(!marked.is_empty() && marked.len() <= 2, "rows {marked:?}");
        assert!(rows[marked[0]].len() > 10, "{:?}", rows[marked[0]]);
    }
}
