//! A readable account of a validated scene, for `hilight check`.

use super::{
    ExrPrecision, Light, LightKind, Object, PatchSource, Projection, Sampling, Scene, Shape,
};
use crate::brdf::{Material, PRESETS, Shininess};
use crate::words::count;
use glam::Vec3;
use std::fmt::Write;

/// Edge-lit: the light grazing from nearly behind, |azimuth| in [150°, 170°].
pub const EDGE_LIT_DEG: (f32, f32) = (150.0, 170.0);
/// Front-lit: |azimuth| below 30°.
pub const FRONT_LIT_DEG: f32 = 30.0;

impl Scene {
    /// The duration of the movie in seconds.
    pub fn duration(&self) -> f32 {
        self.frames as f32 / self.fps
    }

    /// Several lines describing the scene: frames, resolution, models,
    /// objects and each light's sweep (sampled at every frame).
    pub fn summary(&self) -> String {
        let mut text = format!(
            "{}: {} at {} fps ({:.2} s), {}×{}, {} per pixel\n",
            self.name,
            count(u64::from(self.frames), "frame"),
            self.fps,
            self.duration(),
            self.width,
            self.height,
            match self.samples {
                Sampling::Stratified(n) => count(u64::from(n), "sample"),
                Sampling::Adaptive => "adaptive samples".to_string(),
            },
        );
        let labels: Vec<String> = self.models.iter().map(|m| m.label()).collect();
        let _ = writeln!(text, "camera: {}", camera_text(self));
        let _ = writeln!(text, "models: {}", labels.join(", "));
        for (index, object) in self.objects.iter().enumerate() {
            let _ = writeln!(text, "objects[{index}]: {}", object_text(object));
        }
        for (index, light) in self.lights.iter().enumerate() {
            let _ = writeln!(text, "lights[{index}]: {}", self.light_text(light));
        }
        for variant in &self.variants {
            let lights: Vec<String> = (variant.scene.lights.iter())
                .map(|light| variant.scene.light_text(light))
                .collect();
            let _ = writeln!(
                text,
                "variant \"{}\": lights {}",
                variant.name,
                lights.join("; ")
            );
        }
        let _ = write!(text, "output: {}", output_text(self));
        text
    }

    /// The light's type, its azimuth and elevation extremes, and the first
    /// frames at which it is edge-lit and front-lit.
    fn light_text(&self, light: &Light) -> String {
        let basis = self.camera.basis();
        let angles: Vec<(u32, f32, f32)> = (1..=self.frames)
            .map(|frame| {
                let (azimuth, elevation) = light.track.angles_at(frame as f32, &basis);
                (frame, azimuth.to_degrees(), elevation.to_degrees())
            })
            .collect();
        let range = |pick: fn(&(u32, f32, f32)) -> f32| {
            let values = angles.iter().map(pick);
            let low = values.clone().fold(f32::INFINITY, f32::min);
            (low, values.fold(f32::NEG_INFINITY, f32::max))
        };
        let (az_low, az_high) = sweep(&angles);
        let (el_low, el_high) = range(|a| a.2);
        let first = |lit: &dyn Fn(f32) -> bool| {
            angles.iter().find(|a| lit(a.1.abs())).map_or_else(
                || "never".to_owned(),
                |(frame, azimuth, _)| format!("from frame {frame} (azimuth {azimuth:.1}°)"),
            )
        };
        let edge = first(&|az| (EDGE_LIT_DEG.0..=EDGE_LIT_DEG.1).contains(&az));
        let front = first(&|az| az < FRONT_LIT_DEG);
        let kind = match light.kind {
            LightKind::Directional => "directional".to_owned(),
            LightKind::Point { distance } => format!("point at distance {distance}"),
        };
        format!(
            "{kind}, intensity {}, {} keys; azimuth sweeps {az_low:.1}°..{az_high:.1}°, \
             elevation {el_low:.1}°..{el_high:.1}°; edge-lit {edge}; front-lit {front}",
            light.intensity,
            light.track.keys.len(),
        )
    }
}

/// The lowest and highest azimuth, unwrapped from frame to frame (so that
/// an orbit reads 0°..360°, not −180°..180°).
fn sweep(angles: &[(u32, f32, f32)]) -> (f32, f32) {
    let mut unwrapped: Vec<f32> = Vec::with_capacity(angles.len());
    for &(_, azimuth, _) in angles {
        let next = match unwrapped.last() {
            // The step to this frame's azimuth, taken the short way round.
            Some(&previous) => previous + ((azimuth - previous + 540.0).rem_euclid(360.0) - 180.0),
            None => azimuth,
        };
        unwrapped.push(next);
    }
    let low = unwrapped.iter().copied().fold(f32::INFINITY, f32::min);
    (
        low,
        unwrapped.iter().copied().fold(f32::NEG_INFINITY, f32::max),
    )
}

fn camera_text(scene: &Scene) -> String {
    let camera = &scene.camera;
    let projection = match camera.projection {
        Projection::Orthographic { height } => format!("orthographic, height {height}"),
        Projection::Perspective { fov_deg } => format!("perspective, fov {fov_deg}°"),
    };
    let (eye, target) = (vec_text(camera.eye), vec_text(camera.target));
    format!("{projection}, eye {eye} looking at {target}")
}

fn vec_text(v: Vec3) -> String {
    format!("[{}, {}, {}]", v.x, v.y, v.z)
}

fn object_text(object: &Object) -> String {
    let shape = match object.shape {
        Shape::Mesh { ref file, .. } => format!("mesh {}", file.display()),
        Shape::Bezier { ref source, .. } => match source {
            PatchSource::Teapot => "the Utah teapot".to_string(),
            PatchSource::File(file) => format!("patches {}", file.display()),
        },
        Shape::Sphere { center, radius } => {
            format!("sphere at {}, radius {radius}", vec_text(center))
        }
        Shape::Plane { point, normal } => {
            format!(
                "plane through {}, normal {}",
                vec_text(point),
                vec_text(normal)
            )
        }
        Shape::Torus {
            center,
            major_radius,
            minor_radius,
            ..
        } => format!(
            "torus at {}, radii {major_radius}/{minor_radius}",
            vec_text(center)
        ),
    };
    format!("{shape}; material {}", material_text(&object.material))
}

/// The preset it is made from (when its pd, ps, ior and shininess are a
/// preset's) with pa and the colours, else all its parameters.
fn material_text(m: &Material) -> String {
    let same = |p: &Material| (p.pd, p.ps, p.ior, p.shininess) == (m.pd, m.ps, m.ior, m.shininess);
    let preset = PRESETS
        .iter()
        .find(|name| Material::preset(name).is_some_and(|p| same(&p)));
    let mut text = match preset {
        Some(name) => format!("{name}, pa {}", m.pa),
        None => {
            let shininess = match m.shininess {
                Shininess::C1(c1) => format!("c1 {c1}"),
                Shininess::C2(c2) => format!("c2 {c2}"),
                Shininess::C3(c3) => format!("c3 {c3}"),
                Shininess::Beta(beta) => format!("beta {:.2}°", beta.to_degrees()),
            };
            format!(
                "pa {}, pd {}, ps {}, ior {}, {shininess}",
                m.pa, m.pd, m.ps, m.ior
            )
        }
    };
    for (key, colour) in [("color", m.color), ("specular_color", m.specular_color)] {
        if colour != Vec3::ONE {
            text += &format!(", {key} {}", vec_text(colour));
        }
    }
    text
}

fn output_text(scene: &Scene) -> String {
    let output = &scene.output;
    let mut formats = Vec::new();
    match output.exr {
        Some(ExrPrecision::Half) => formats.push("EXR (half)"),
        Some(ExrPrecision::Float) => formats.push("EXR (float)"),
        None => {}
    }
    if output.png {
        formats.push("PNG");
    }
    let exposure = match output.auto_exposure {
        true => "auto".to_owned(),
        false => format!("{} stops", output.exposure),
    };
    format!(
        "{} ({}), exposure {exposure}, tone curve {}",
        output.dir.display(),
        formats.join(" + "),
        output.tonemap.name()
    )
}
