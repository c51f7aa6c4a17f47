//! The timeline as resolved: every default filled in, materials written out
//! in full, angles back in degrees. It parses back to an equal [`Scene`].

use super::{
    Camera, Compare, DirectionKey, Interpolation, Light, LightKind, Object, Output, PatchSource,
    Pattern, Projection, Sampling, Scene, Shape, SpecularFilter, Texture, variants,
};
use crate::brdf::{Material, ModelKind, ModelSpec, Shininess};
use crate::math::transform::{Rotation, Transform};
use glam::Vec3;
use serde_json::{Value, json};

impl Scene {
    /// The timeline with every default filled in, for the manifest: every
    /// material written out in full (its `pa` included, so `ambient` is 0),
    /// every model as an object, angles in degrees. Numbers are written so
    /// that they read back to the same f32: the result parses back to an
    /// equal [`Scene`].
    pub fn resolved_json(&self) -> Value {
        let mut value = self.resolved_base();
        let Value::Object(map) = &mut value else {
            return value;
        };
        if !self.variants.is_empty() {
            let variants = self.variants.iter().map(|v| {
                let patch = variants::diff(&self.resolved_base(), &v.scene.resolved_base());
                json!({"name": v.name, "override": patch})
            });
            map.insert("variants".into(), variants.collect());
        }
        if let Some(compare) = &self.compare {
            map.insert("compare".into(), self.compare_json(compare));
        }
        value
    }

    /// The `compare` object, the difference's models by label.
    fn compare_json(&self, compare: &Compare) -> Value {
        let mut value = json!({
            "rows": compare.rows.name(),
            "contact_frames": compare.contact_frames,
            "lobe_inset": compare.lobe_inset,
        });
        if let (Some(d), Value::Object(map)) = (compare.difference, &mut value) {
            let label = |i: usize| self.models.get(i).map(ModelSpec::label);
            map.insert("difference".into(), json!([label(d.a), label(d.b)]));
            map.insert("difference_scale".into(), number(d.scale));
        }
        value
    }

    /// Everything but the variants and the grid.
    fn resolved_base(&self) -> Value {
        let mut value = json!({
            "name": self.name,
            "frames": self.frames,
            "fps": number(self.fps),
            "resolution": [self.width, self.height],
            "samples": match self.samples {
                Sampling::Stratified(n) => json!(n),
                Sampling::Adaptive => json!("adaptive"),
            },
            "seed": self.seed,
            "seed_per_frame": self.seed_per_frame,
            "ambient": 0,
            "camera": camera(&self.camera),
            "objects": self.objects.iter().map(object).collect::<Vec<_>>(),
            "lights": self.lights.iter().map(light).collect::<Vec<_>>(),
            "models": self.models.iter().map(model).collect::<Vec<_>>(),
            "output": output(&self.output),
        });
        // Only where given, so that a timeline without the filter keeps its hash.
        if let (SpecularFilter::Footprint, Value::Object(map)) = (self.specular_filter, &mut value)
        {
            map.insert("specular_filter".into(), json!(self.specular_filter.name()));
        }
        value
    }
}

/// An f32 as a JSON number: its shortest decimal (0.05, not 0.05000000074505806), unless
/// that decimal would not read back to the same f32.
pub fn number(value: f32) -> Value {
    let shortest = value.to_string().parse::<f64>().unwrap_or(f64::from(value));
    let exact = if shortest as f32 == value {
        shortest
    } else {
        f64::from(value)
    };
    json!(exact)
}

/// A vector as a JSON array of [`number`]s.
pub fn vector(v: Vec3) -> Value {
    Value::Array(v.to_array().into_iter().map(number).collect())
}

/// The degrees whose `to_radians` (as validation computes it) is exactly
/// `radians`: `to_degrees` itself, or one of its close neighbours.
fn degrees(radians: f32) -> Value {
    let estimate = radians.to_degrees();
    let (mut up, mut down) = (estimate, estimate);
    for _ in 0..8 {
        for candidate in [up, down] {
            if candidate.to_radians() == radians {
                return number(candidate);
            }
        }
        (up, down) = (up.next_up(), down.next_down());
    }
    number(estimate)
}

fn camera(camera: &Camera) -> Value {
    let mut value = json!({
        "eye": vector(camera.eye),
        "target": vector(camera.target),
        "up": vector(camera.up),
    });
    match camera.projection {
        Projection::Orthographic { height } => {
            value["type"] = json!("orthographic");
            value["height"] = number(height);
        }
        Projection::Perspective { fov_deg } => {
            value["type"] = json!("perspective");
            value["fov_deg"] = number(fov_deg);
        }
    }
    value
}

fn object(object: &Object) -> Value {
    let mut value = match object.shape {
        Shape::Sphere { center, radius } => {
            json!({"type": "sphere", "center": vector(center), "radius": number(radius)})
        }
        Shape::Plane { point, normal } => {
            json!({"type": "plane", "point": vector(point), "normal": vector(normal)})
        }
        Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => json!({
            "type": "torus", "center": vector(center), "axis": vector(axis),
            "major_radius": number(major_radius), "minor_radius": number(minor_radius),
        }),
        Shape::Mesh {
            ref file,
            ref transform,
            ..
        } => json!({
            "type": "mesh", "file": file.to_string_lossy(), "transform": transform_json(transform),
        }),
        Shape::Bezier {
            ref source,
            ref transform,
            ..
        } => {
            let mut value = json!({"type": "bezier", "transform": transform_json(transform)});
            match source {
                PatchSource::Teapot => value["builtin"] = json!("teapot"),
                PatchSource::File(file) => value["file"] = json!(file.to_string_lossy()),
            }
            value
        }
    };
    value["material"] = material(&object.material);
    if let Some(texture) = &object.roughness_texture {
        value["material"]["roughness_texture"] = texture_json(texture);
    }
    value
}

/// A transform as written (quadrics have theirs baked in and write none).
fn transform_json(transform: &Transform) -> Value {
    let mut value = json!({
        "translate": vector(transform.translate), "scale": vector(transform.scale),
    });
    match transform.rotate {
        Rotation::Euler(degrees) => value["rotate"] = vector(degrees),
        Rotation::AxisAngle { axis, angle_deg } => {
            value["axis"] = vector(axis);
            value["angle"] = number(angle_deg);
        }
    }
    value
}

fn texture_json(texture: &Texture) -> Value {
    let mut value = json!({"pattern": texture.pattern.name(), "scale": number(texture.scale)});
    if let Pattern::Image { file, .. } = &texture.pattern {
        value["file"] = json!(file.to_string_lossy());
    }
    value
}

fn material(m: &Material) -> Value {
    let mut value = json!({
        "pa": number(m.pa), "pd": number(m.pd), "ps": number(m.ps), "ior": number(m.ior),
        "color": vector(m.color), "specular_color": vector(m.specular_color),
    });
    let (key, shininess) = match m.shininess {
        Shininess::C1(c1) => ("c1", number(c1)),
        Shininess::C2(c2) => ("c2", number(c2)),
        Shininess::C3(c3) => ("c3", number(c3)),
        Shininess::Beta(beta) => ("beta", degrees(beta)),
    };
    value[key] = shininess;
    value
}

fn light(light: &Light) -> Value {
    let keys: Vec<Value> = (light.track.keys.iter())
        .map(|&(frame, key)| match key {
            DirectionKey::Angles { azimuth, elevation } => json!({
                "frame": number(frame), "azimuth": degrees(azimuth), "elevation": degrees(elevation),
            }),
            DirectionKey::Vector(direction) => {
                json!({"frame": number(frame), "direction": vector(direction)})
            }
        })
        .collect();
    let interpolate = match light.track.interpolation {
        Interpolation::Linear => "linear",
        Interpolation::Smooth => "smooth",
        Interpolation::Slerp => "slerp",
    };
    let mut value = json!({
        "type": "directional", "intensity": number(light.intensity), "color": vector(light.color),
        "keys": keys, "interpolate": interpolate,
    });
    if let LightKind::Point { distance } = light.kind {
        value["type"] = json!("point");
        value["distance"] = number(distance);
    }
    value
}

/// A model object; the distribution and Fresnel term only for Torrance-Sparrow.
fn model(spec: &ModelSpec) -> Value {
    if spec.kind != ModelKind::TorranceSparrow {
        return json!({"model": spec.kind.name()});
    }
    json!({
        "model": spec.kind.name(),
        "distribution": spec.distribution.name(),
        "fresnel": spec.fresnel.name(),
    })
}

fn output(output: &Output) -> Value {
    let exr = match output.exr {
        Some(precision) => json!(precision.name()),
        None => json!(false),
    };
    json!({
        "dir": output.dir.to_string_lossy(),
        "exr": exr,
        "png": output.png,
        "exposure": match output.auto_exposure {
            true => json!("auto"),
            false => number(output.exposure),
        },
        "tonemap": output.tonemap.name(),
        "movie": output.movie,
        "movie_per_model": output.movie_per_model,
        "viewer": output.viewer,
        "flip": output.flip,
    })
}
