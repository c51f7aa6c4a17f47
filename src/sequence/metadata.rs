//! What a render records about itself: the EXR header's `hilight` attribute
//! and the manifest, as JSON.

use crate::brdf::{Facets, Fresnel, Shader, SpecularLobe};
use crate::film::ModelDifference;
use crate::plan::{FramePlan, SequencePlan};
use crate::scene::Scene;
use crate::scene::resolved::{number, vector};
use serde_json::{Value, json};

/// The lights of a frame: angles relative to the camera and direction.
pub fn lights(plan: &FramePlan) -> Value {
    plan.lights
        .iter()
        .map(|light| {
            json!({
                "azimuth_deg": number(light.azimuth.to_degrees()),
                "elevation_deg": number(light.elevation.to_degrees()),
                "direction": vector(light.direction),
            })
        })
        .collect()
}

/// The resolved parameters of one model on one material.
fn shader(label: &str, shader: &Shader) -> Value {
    let m = &shader.material;
    let mut value = json!({
        "model": label, "pa": number(m.pa), "pd": number(m.pd), "ps": number(m.ps), "ior": number(m.ior),
    });
    let lobe = match shader.lobe {
        SpecularLobe::None => json!({}),
        SpecularLobe::Phong { c1 } | SpecularLobe::BlinnPhong { c1 } => json!({"c1": number(c1)}),
        SpecularLobe::TorranceSparrow { facets, fresnel } => {
            let (name, c) = match facets {
                Facets::D1 { c1 } => ("c1", c1),
                Facets::D2 { c2 } => ("c2", c2),
                Facets::D3 { c3 } | Facets::D3Textured { c_min: c3, .. } => ("c3", c3),
            };
            let fresnel = match fresnel {
                Fresnel::Exact { .. } => "exact",
                Fresnel::Schlick { .. } => "schlick",
                Fresnel::One => "one",
            };
            json!({"distribution": facets.distribution().name(), name: number(c), "fresnel": fresnel})
        }
    };
    if let (Some(value), Value::Object(lobe)) = (value.as_object_mut(), lobe) {
        value.extend(lobe);
    }
    value
}

/// `parameters[object][model]`: every model's parameters on every object.
pub fn parameters(plan: &SequencePlan) -> Value {
    plan.shaders
        .iter()
        .map(|models| {
            models
                .iter()
                .zip(&plan.labels)
                .map(|(s, label)| shader(label, s))
                .collect::<Value>()
        })
        .collect()
}

/// The EXR header attribute `hilight`: one JSON text, so that the header's
/// bytes are the same on every run (the exr crate writes separate custom
/// attributes in hash order). `timeline_hash` identifies the timeline the
/// frame was made from (see `resume.rs`).
pub fn exr_attribute(
    scene: &Scene,
    plan: &SequencePlan,
    frame: &FramePlan,
    timeline_hash: &str,
) -> (String, String) {
    let value = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "timeline_hash": timeline_hash,
        "timeline": scene.name,
        "frame": frame.frame,
        "time_s": number((frame.frame - 1) as f32 / scene.fps),
        "samples": scene.samples,
        "seed": frame.seed,
        "models": plan.labels,
        "lights": lights(frame),
        "parameters": parameters(plan),
    });
    ("hilight".to_string(), value.to_string())
}

/// One rendered frame, as the manifest lists it.
#[derive(Clone, Debug)]
pub struct FrameRecord {
    /// Frame number.
    pub frame: u32,
    /// The frame's lights, from [`lights`].
    pub lights: Value,
    /// Files written, relative to the output directory.
    pub files: Vec<String>,
    /// Tracing and shading time, milliseconds.
    pub render_ms: f64,
    /// Encoding and writing time, milliseconds.
    pub write_ms: f64,
    /// Half-float samples clamped.
    pub saturated: usize,
    /// Each model against the reference model (None for one model, or when
    /// an earlier run did not record them).
    pub differences: Option<FrameDifferences>,
    /// Done by an earlier run and kept (`--resume`): no timings.
    pub resumed: bool,
}

/// The manifest: the resolved timeline, the models and their parameters,
/// every frame written (sorted) with its lights and files, and timings.
pub fn manifest(scene: &Scene, plan: &SequencePlan, records: &[FrameRecord], wall_s: f64) -> Value {
    let mut records: Vec<&FrameRecord> = records.iter().collect();
    records.sort_by_key(|r| r.frame);
    let frames: Vec<Value> = records
        .iter()
        .map(|r| {
            let mut entry = json!({
                "frame": r.frame,
                "time_s": number((r.frame - 1) as f32 / scene.fps),
                "lights": r.lights,
                "files": r.files,
                "render_ms": r.render_ms,
                "write_ms": r.write_ms,
            });
            if let Some(differences) = &r.differences {
                entry["differences"] = differences.to_json(&plan.labels);
            }
            if r.resumed {
                entry["render_ms"] = Value::Null;
                entry["write_ms"] = Value::Null;
                entry["resumed"] = true.into();
            }
            entry
        })
        .collect();
    json!({
        "hilight_version": env!("CARGO_PKG_VERSION"),
        "timeline": scene.resolved_json(),
        "models": plan.labels,
        "parameters": parameters(plan),
        "shadow_rays": plan.casts_shadows,
        "frames": frames,
        // How it ran: the frames' bytes depend on neither the threads nor the
        // SIMD level (crate::math::simd), their times do; a merge keeps each shard's.
        "timings": {
            "wall_s": wall_s,
            "threads": rayon::current_num_threads(),
            "simd": crate::math::simd::Level::current().name(),
        },
    })
}

/// One frame's differences between its models.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameDifferences {
    /// The model measured against.
    pub reference: usize,
    /// Every model against it, in model order (the reference's are zeros).
    pub models: Vec<ModelDifference>,
}

impl FrameDifferences {
    /// As the manifest lists them: `{"reference": MODEL, "models": {MODEL:
    /// {mean_abs, max_abs, flip_mean}}}` for every model but the reference.
    fn to_json(&self, labels: &[String]) -> Value {
        let models: serde_json::Map<String, Value> = (labels.iter().zip(&self.models).enumerate())
            .filter(|(model, _)| *model != self.reference)
            .map(|(_, (label, d))| (label.clone(), json!(d)))
            .collect();
        json!({"reference": labels.get(self.reference), "models": models})
    }

    /// The differences of a manifest `entry` of a frame with models
    /// `labels`, if it has them.
    pub fn from_entry(entry: Option<&Value>, labels: &[String]) -> Option<FrameDifferences> {
        let listed = entry?.get("differences")?;
        let reference = listed["reference"].as_str()?;
        let reference = labels.iter().position(|l| l == reference)?;
        let models = (labels.iter())
            .map(|label| {
                (listed["models"].get(label).cloned())
                    .and_then(|v| serde_json::from_value(v).ok())
                    .unwrap_or_default()
            })
            .collect();
        Some(FrameDifferences { reference, models })
    }
}
