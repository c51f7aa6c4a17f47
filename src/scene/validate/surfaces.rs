//! The keys the paper's objects added: transforms (baked into quadrics'
//! parameters, applied to meshes' vertices and patches' control points),
//! meshes and patch sets read from files, and roughness textures.

use super::super::raw::{RawObject, RawScale, RawTexture, RawTransform};
use super::checker::Checker;
use crate::math::transform::{NormalMap, Rotation, Transform};
use crate::scene::{PatchSource, Pattern, Shape, Texture};
use glam::Vec3;
use std::path::PathBuf;

/// `transform`, or the identity.
pub(super) fn transform(c: &mut Checker, path: &str, raw: Option<&RawTransform>) -> Transform {
    let Some(raw) = raw else {
        return Transform::default();
    };
    let at = |key: &str| format!("{path}.transform.{key}");
    let rotate = match (raw.rotate, raw.axis, raw.angle) {
        (Some(_), Some(_), _) => {
            c.fail(
                &at("axis"),
                "give either `rotate` (Euler degrees) or `axis` and `angle`, not both",
            );
            Rotation::Euler(Vec3::ZERO)
        }
        (None, Some(axis), angle) => Rotation::AxisAngle {
            axis: c.direction(&at("axis"), Some(axis), Vec3::Z),
            angle_deg: {
                let angle = c.required(&at("angle"), angle, "`axis` needs an `angle` in degrees");
                c.number(&at("angle"), angle, 0.0, |_| true, "finite")
            },
        },
        (None, None, Some(_)) => {
            c.fail(&at("angle"), "`angle` needs an `axis` to turn about");
            Rotation::Euler(Vec3::ZERO)
        }
        (rotate, None, _) => Rotation::Euler(c.vector(&at("rotate"), rotate, Vec3::ZERO)),
    };
    let scale = match raw.scale {
        None => Vec3::ONE,
        Some(RawScale::Uniform(s)) => {
            Vec3::splat(c.number(&at("scale"), Some(s), 1.0, |_| true, "finite"))
        }
        Some(RawScale::PerAxis(s)) => c.vector(&at("scale"), Some(s), Vec3::ONE),
    };
    if scale.to_array().contains(&0.0) {
        c.fail(&at("scale"), "scale factors must be non-zero");
    }
    Transform {
        translate: c.vector(&at("translate"), raw.translate, Vec3::ZERO),
        rotate,
        scale: if scale.to_array().contains(&0.0) {
            Vec3::ONE
        } else {
            scale
        },
    }
}

/// A quadric with `transform` baked into its parameters; spheres and tori
/// need a uniform scale.
pub(super) fn bake(c: &mut Checker, path: &str, shape: Shape, transform: &Transform) -> Shape {
    if *transform == Transform::default() {
        return shape;
    }
    let m = transform.matrix();
    let point = |p: Vec3| m.transform_point3(p.as_dvec3()).as_vec3();
    let normals = NormalMap::new(&m);
    let direction = |n: Vec3| normals.apply(n.as_dvec3()).as_vec3();
    let factor = transform.scale.abs().max_element();
    let uniform = |c: &mut Checker, kind: &str| {
        if !transform.is_uniform() {
            c.fail(
                &format!("{path}.transform.scale"),
                format!("a {kind} needs the same scale on every axis (it stays a {kind})"),
            );
        }
    };
    let baked = match shape.clone() {
        Shape::Sphere { center, radius } => {
            uniform(c, "sphere");
            Shape::Sphere {
                center: point(center),
                radius: radius * factor,
            }
        }
        Shape::Plane { point: p, normal } => Shape::Plane {
            point: point(p),
            normal: direction(normal),
        },
        Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => {
            uniform(c, "torus");
            Shape::Torus {
                center: point(center),
                axis: direction(axis),
                major_radius: major_radius * factor,
                minor_radius: minor_radius * factor,
            }
        }
        other => other,
    };
    // A sum or product past f32's range is ∞ (and the kernels' NaN), a
    // radius below it 0: the render could not finish, so `check` says so.
    if !within_f32(&baked) {
        c.fail(
            &format!("{path}.transform"),
            "carries the object out of the range of 32-bit floats \
             (a coordinate past ±3.4e38, or a radius that rounds to 0)",
        );
        return shape;
    }
    baked
}

/// Whether a quadric's points and directions are finite and its radii
/// finite and positive.
fn within_f32(shape: &Shape) -> bool {
    let length = |r: f32| r.is_finite() && r > 0.0;
    match *shape {
        Shape::Sphere { center, radius } => center.is_finite() && length(radius),
        Shape::Plane { point, normal } => point.is_finite() && normal.is_finite(),
        Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => center.is_finite() && axis.is_finite() && length(major_radius) && length(minor_radius),
        _ => true,
    }
}

/// A mesh named by its OBJ `file` (read by the trace's build step).
pub(super) fn mesh(
    c: &mut Checker,
    path: &str,
    raw: &RawObject,
    transform: Transform,
) -> Option<Shape> {
    let at = format!("{path}.file");
    let file = c.required(&at, raw.file.as_deref(), "a mesh needs `file`, an OBJ file")?;
    Some(Shape::Mesh {
        file: PathBuf::from(file),
        transform,
    })
}

/// A patch set: `builtin: "teapot"` or a BPT `file`.
pub(super) fn bezier(
    c: &mut Checker,
    path: &str,
    raw: &RawObject,
    transform: Transform,
) -> Option<Shape> {
    let source = match (&raw.builtin, &raw.file) {
        (Some(_), Some(_)) => {
            c.fail(
                &format!("{path}.file"),
                "give either `builtin` or `file`, not both",
            );
            return None;
        }
        (Some(name), None) => {
            c.one_of(
                &format!("{path}.builtin"),
                name,
                "built-in patch set",
                &["teapot"],
            )?;
            PatchSource::Teapot
        }
        (None, Some(file)) => PatchSource::File(PathBuf::from(file)),
        (None, None) => {
            c.fail(
                path,
                "missing key: a bezier object needs `builtin` (\"teapot\") or `file` (BPT)",
            );
            return None;
        }
    };
    Some(Shape::Bezier { source, transform })
}

/// A material's `roughness_texture`.
pub(super) fn texture(c: &mut Checker, path: &str, raw: &RawTexture) -> Option<Texture> {
    let at = |key: &str| format!("{path}.roughness_texture.{key}");
    let name = c.one_of(
        &at("pattern"),
        &raw.pattern,
        "texture pattern",
        &Pattern::NAMES,
    )?;
    let default_scale = if name == "image" { 1.0 } else { 8.0 };
    let scale = c.number(&at("scale"), raw.scale, default_scale, |s| s > 0.0, "> 0");
    if name != "image" && raw.file.is_some() {
        c.fail(
            &at("file"),
            format!("`file` is for the `image` pattern, not `{name}`"),
        );
    }
    let pattern = match name {
        "checker" => Pattern::Checker,
        "stripes" => Pattern::Stripes,
        "rings" => Pattern::Rings,
        "noise" => Pattern::Noise,
        _ => {
            let file = c.required(
                &at("file"),
                raw.file.as_deref(),
                "the `image` pattern needs `file`",
            )?;
            Pattern::Image {
                file: PathBuf::from(file),
            }
        }
    };
    Some(Texture { pattern, scale })
}
