//! Objects: their shapes, and their materials (presets and overrides),
//! checked against every model of the timeline.

use super::super::raw::{NameOr, RawMaterial, RawObject, RawVec3};
use super::super::{Object, Shape};
use super::MAX_COEFFICIENT;
use super::checker::Checker;
use super::surfaces;
use crate::brdf::{Material, ModelSpec, PRESETS, ParameterError, Shininess};
use glam::Vec3;

/// The object types.
pub(crate) const OBJECT_TYPES: [&str; 5] = ["sphere", "plane", "torus", "mesh", "bezier"];

/// The material of a material object without `preset`: a plain white
/// dielectric, pd 1, ps 0, n 1.5, β 10°.
pub(crate) fn base_material(ambient: f32) -> Material {
    Material {
        pa: ambient,
        pd: 1.0,
        ps: 0.0,
        ior: 1.5,
        shininess: Shininess::Beta(10f32.to_radians()),
        color: Vec3::ONE,
        specular_color: Vec3::ONE,
    }
}

/// Every object, with its material's `pa` defaulting to `ambient`.
pub(super) fn objects(
    c: &mut Checker,
    raw: &[RawObject],
    ambient: f32,
    models: &[ModelSpec],
) -> Vec<Object> {
    if raw.is_empty() {
        c.fail("objects", "needs at least one object");
    }
    let object = |(index, raw): (usize, &RawObject)| {
        let path = format!("objects[{index}]");
        let shape = shape(c, &path, raw);
        let material_path = format!("{path}.material");
        let material = material(c, &material_path, raw.material.as_ref(), ambient, models);
        let roughness_texture = match &raw.material {
            Some(NameOr::Fields(RawMaterial {
                roughness_texture: Some(texture),
                ..
            })) => surfaces::texture(c, &material_path, texture),
            _ => None,
        };
        Object {
            shape,
            material,
            roughness_texture,
        }
    };
    raw.iter().enumerate().map(object).collect()
}

/// Each object type's keys.
const OBJECT_KEYS: [(&str, &[&str]); 5] = [
    (
        "sphere",
        &["type", "center", "radius", "transform", "material"],
    ),
    (
        "plane",
        &["type", "point", "normal", "transform", "material"],
    ),
    (
        "torus",
        &[
            "type",
            "center",
            "axis",
            "major_radius",
            "minor_radius",
            "transform",
            "material",
        ],
    ),
    ("mesh", &["type", "file", "transform", "material"]),
    (
        "bezier",
        &["type", "builtin", "file", "transform", "material"],
    ),
];

fn shape(c: &mut Checker, path: &str, raw: &RawObject) -> Shape {
    let given = [
        ("center", raw.center.is_some()),
        ("radius", raw.radius.is_some()),
        ("point", raw.point.is_some()),
        ("normal", raw.normal.is_some()),
        ("axis", raw.axis.is_some()),
        ("major_radius", raw.major_radius.is_some()),
        ("minor_radius", raw.minor_radius.is_some()),
        ("file", raw.file.is_some()),
        ("builtin", raw.builtin.is_some()),
    ];
    let type_path = format!("{path}.type");
    let Some(kind) = c.one_of(&type_path, &raw.kind, "object type", &OBJECT_TYPES) else {
        return Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
    };
    if let Some((_, own)) = OBJECT_KEYS.iter().find(|(name, _)| *name == kind) {
        c.foreign_keys(path, &format!("a {kind}"), &given, own);
    }
    let transform = surfaces::transform(c, path, raw.transform.as_ref());
    let placeholder = || Shape::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    match kind {
        "mesh" => surfaces::mesh(c, path, raw, transform).unwrap_or_else(placeholder),
        "bezier" => surfaces::bezier(c, path, raw, transform).unwrap_or_else(placeholder),
        _ => {
            let shape = build_shape(c, path, kind, raw);
            surfaces::bake(c, path, shape, &transform)
        }
    }
}

/// The shape of type `kind` from its keys.
fn build_shape(c: &mut Checker, path: &str, kind: &str, raw: &RawObject) -> Shape {
    let at = |key: &str| format!("{path}.{key}");
    let needs = |key: &str| format!("a {kind} needs `{key}`");
    match kind {
        "plane" => Shape::Plane {
            point: required_vector(c, &at("point"), raw.point, &needs("point")),
            normal: required_direction(c, &at("normal"), raw.normal, &needs("normal")),
        },
        "torus" => Shape::Torus {
            center: required_vector(c, &at("center"), raw.center, &needs("center")),
            axis: required_direction(c, &at("axis"), raw.axis, &needs("axis")),
            major_radius: length(
                c,
                &at("major_radius"),
                raw.major_radius,
                &needs("major_radius"),
            ),
            minor_radius: length(
                c,
                &at("minor_radius"),
                raw.minor_radius,
                &needs("minor_radius"),
            ),
        },
        _ => Shape::Sphere {
            center: required_vector(c, &at("center"), raw.center, &needs("center")),
            radius: length(c, &at("radius"), raw.radius, &needs("radius")),
        },
    }
}

fn required_vector(c: &mut Checker, path: &str, value: Option<RawVec3>, what: &str) -> Vec3 {
    let value = c.required(path, value, what);
    c.vector(path, value, Vec3::ZERO)
}

fn required_direction(c: &mut Checker, path: &str, value: Option<RawVec3>, what: &str) -> Vec3 {
    match c.required(path, value, what) {
        Some(value) => c.direction(path, Some(value), Vec3::Y),
        None => Vec3::Y,
    }
}

/// A required length > 0.
fn length(c: &mut Checker, path: &str, value: Option<f32>, what: &str) -> f32 {
    let value = c.required(path, value, what);
    c.number(path, value, 1.0, |v| v > 0.0, "> 0")
}

/// A preset name or a material object, then checked on its own and with
/// every model (a shininess some model cannot convert is an error here,
/// not at render time).
fn material(
    c: &mut Checker,
    path: &str,
    raw: Option<&NameOr<RawMaterial>>,
    ambient: f32,
    models: &[ModelSpec],
) -> Material {
    let what = "every object needs a `material`: a preset name (aluminum, mgo) or an object";
    let (material, shininess_key) = match c.required(path, raw, what) {
        None => return base_material(ambient),
        Some(NameOr::Name(name)) => (preset(c, path, name, ambient), None),
        Some(NameOr::Fields(fields)) => overrides(c, path, fields, ambient),
    };
    if let Err(error) = material.validate() {
        c.fail(
            &format!("{path}.{}", parameter_of(&error)),
            error.to_string(),
        );
        return material;
    }
    let lobe_path = shininess_key.map_or_else(|| path.to_owned(), |key| format!("{path}.{key}"));
    check_models(c, &lobe_path, &material, models);
    material
}

fn parameter_of(error: &ParameterError) -> &'static str {
    match error {
        ParameterError::OutOfRange { parameter, .. } => parameter,
        ParameterError::NoHalfFalloff { .. } => "c3",
        ParameterError::TooDullForPhong { .. } => "beta",
    }
}

fn preset(c: &mut Checker, path: &str, name: &str, ambient: f32) -> Material {
    c.named(path, name, "material preset", &PRESETS, Material::preset)
        .map_or_else(|| base_material(ambient), |m| Material { pa: ambient, ..m })
}

/// The material object: a preset (or the base material) with the keys given
/// replacing its values. Returns the shininess key given, if any.
fn overrides(
    c: &mut Checker,
    path: &str,
    raw: &RawMaterial,
    ambient: f32,
) -> (Material, Option<&'static str>) {
    let mut m = match &raw.preset {
        Some(name) => preset(c, &format!("{path}.preset"), name, ambient),
        None => base_material(ambient),
    };
    let at = |key: &str| format!("{path}.{key}");
    let bounded = |c: &mut Checker, key: &str, value: Option<f32>, default: f32| {
        let range = "at most 1e6 in size (sums of samples must stay finite)";
        c.number(
            &at(key),
            value,
            default,
            |v| v.abs() <= MAX_COEFFICIENT,
            range,
        )
    };
    m.pa = bounded(c, "pa", raw.pa, m.pa);
    m.pd = bounded(c, "pd", raw.pd, m.pd);
    m.ps = bounded(c, "ps", raw.ps, m.ps);
    m.ior = c.number(&at("ior"), raw.ior, m.ior, |_| true, "finite");
    if raw.color.is_some() {
        m.color = c.colour(&at("color"), raw.color);
    }
    if raw.specular_color.is_some() {
        m.specular_color = c.colour(&at("specular_color"), raw.specular_color);
    }
    let shininess = shininess(c, path, raw);
    if let Some((_, shininess)) = shininess {
        m.shininess = shininess;
    }
    (m, shininess.map(|(key, _)| key))
}

/// The shininess key given, and its value (beta in radians); two keys are an
/// error naming both.
fn shininess(c: &mut Checker, path: &str, raw: &RawMaterial) -> Option<(&'static str, Shininess)> {
    let given = [
        ("c1", raw.c1.map(Shininess::C1)),
        ("c2", raw.c2.map(Shininess::C2)),
        ("c3", raw.c3.map(Shininess::C3)),
        (
            "beta",
            raw.beta.map(|deg| Shininess::Beta(deg.to_radians())),
        ),
    ];
    let mut keys = given.iter().filter_map(|(key, s)| s.map(|s| (*key, s)));
    let (key, shininess) = keys.next()?;
    if let Some((second, _)) = keys.next() {
        let message = format!(
            "`{key}` and `{second}` both give the shininess: give only one of c1, c2, c3, beta"
        );
        c.fail(&format!("{path}.{second}"), message);
    }
    let value = shininess_value(shininess);
    if !value.is_finite() {
        c.fail(
            &format!("{path}.{key}"),
            format!("{value} is not a finite number (too large for f32?)"),
        );
        return None;
    }
    Some((key, shininess))
}

fn shininess_value(shininess: Shininess) -> f32 {
    match shininess {
        Shininess::C1(v) | Shininess::C2(v) | Shininess::C3(v) | Shininess::Beta(v) => v,
    }
}

/// Each model's lobe for `material`; failures with the same message are
/// reported once, naming the models.
fn check_models(c: &mut Checker, path: &str, material: &Material, models: &[ModelSpec]) {
    let mut failures: Vec<(String, Vec<String>)> = Vec::new();
    for spec in models {
        if let Err(error) = spec.lobe(material) {
            let message = error.to_string();
            match failures.iter_mut().find(|(m, _)| *m == message) {
                Some((_, labels)) => labels.push(spec.label()),
                None => failures.push((message, vec![spec.label()])),
            }
        }
    }
    for (message, labels) in failures {
        c.fail(path, format!("for model {}: {message}", labels.join(", ")));
    }
}
