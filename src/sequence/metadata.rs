//! What a render records about itself, as typed serde structs: the
//! manifest ([`Manifest`], `manifest.json` or a shard's own) and the EXR
//! header's `hilight` attribute ([`ExrHeader`]). Each carries its layout's
//! version ([`SCHEMA`], [`EXR_SCHEMA`]);
//! docs/output.md describes every field.
//!
//! Readers deserialize the whole struct: a file that is JSON but lacks a
//! field, or gives one the wrong type (a manifest cut short and closed by
//! hand, an editor's accident), is damaged, never taken for another
//! timeline's.

use crate::brdf::{Facets, Fresnel, Shader, SpecularLobe};
use crate::film::ModelDifference;
use crate::plan::{FramePlan, SequencePlan};
use crate::scene::{Sampling, Scene};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The version of the manifest's layout. A reader refuses a higher one (a
/// newer hilight wrote it), and reads schema 1, whose manifests record no
/// input files (and whose timeline hashes do not cover their contents).
pub const SCHEMA: u32 = 2;

/// The version of the EXR header attribute's layout, which schema 2 of the
/// manifest left as it was (its `timeline_hash` is the manifest's).
pub const EXR_SCHEMA: u32 = 1;

/// One input file the timeline names, as the manifest records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputEntry {
    /// The file as the timeline names it.
    pub file: PathBuf,
    /// As resolved: in the timeline's directory, absolute.
    pub path: PathBuf,
    /// SHA-256 of its content, lower-case hex (None only while a file
    /// cannot be read; a manifest always has it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

/// One light of a frame: its angles relative to the camera, and the
/// direction towards it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LightRecord {
    /// Degrees around the camera's up axis.
    pub azimuth_deg: f32,
    /// Degrees up from the camera's horizontal plane.
    pub elevation_deg: f32,
    /// The unit vector towards the light, world space.
    pub direction: [f32; 3],
}

/// The lights of a frame: a list, or with variants one list per variant's
/// folder name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum FrameLights {
    /// The timeline's lights.
    One(Vec<LightRecord>),
    /// Each variant's lights, by its folder name.
    ByVariant(BTreeMap<String, Vec<LightRecord>>),
}

/// The lights of a frame.
pub fn lights(plan: &FramePlan) -> Vec<LightRecord> {
    (plan.lights.iter())
        .map(|light| LightRecord {
            azimuth_deg: light.azimuth.to_degrees(),
            elevation_deg: light.elevation.to_degrees(),
            direction: light.direction.to_array(),
        })
        .collect()
}

/// The resolved parameters of one model on one material; the specular
/// lobe's keys are there for the models that have them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShaderRecord {
    /// The model's label.
    pub model: String,
    /// Ambient proportion.
    pub pa: f32,
    /// Diffuse proportion.
    pub pd: f32,
    /// Specular proportion.
    pub ps: f32,
    /// Index of refraction.
    pub ior: f32,
    /// Phong's, Blinn-Phong's or D1's exponent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c1: Option<f32>,
    /// D2's c2, per radian.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c2: Option<f32>,
    /// D3's eccentricity (the least, with a roughness texture).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c3: Option<f32>,
    /// Torrance-Sparrow's distribution: `d1`, `d2` or `d3`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution: Option<String>,
    /// Torrance-Sparrow's Fresnel term: `exact`, `schlick` or `one`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fresnel: Option<String>,
}

impl ShaderRecord {
    fn new(label: &str, shader: &Shader) -> ShaderRecord {
        let m = &shader.material;
        let mut record = ShaderRecord {
            model: label.to_owned(),
            pa: m.pa,
            pd: m.pd,
            ps: m.ps,
            ior: m.ior,
            c1: None,
            c2: None,
            c3: None,
            distribution: None,
            fresnel: None,
        };
        match shader.lobe {
            SpecularLobe::None => {}
            SpecularLobe::Phong { c1 } | SpecularLobe::BlinnPhong { c1 } => record.c1 = Some(c1),
            SpecularLobe::TorranceSparrow { facets, fresnel } => {
                match facets {
                    Facets::D1 { c1 } => record.c1 = Some(c1),
                    Facets::D2 { c2 } => record.c2 = Some(c2),
                    Facets::D3 { c3 } | Facets::D3Textured { c_min: c3, .. } => {
                        record.c3 = Some(c3);
                    }
                }
                record.distribution = Some(facets.distribution().name().to_owned());
                record.fresnel = Some(
                    match fresnel {
                        Fresnel::Exact { .. } => "exact",
                        Fresnel::Schlick { .. } => "schlick",
                        Fresnel::One => "one",
                    }
                    .to_owned(),
                );
            }
        }
        record
    }
}

/// `parameters[object][model]`: every model's parameters on every object.
pub fn parameters(plan: &SequencePlan) -> Vec<Vec<ShaderRecord>> {
    (plan.shaders.iter())
        .map(|models| {
            (models.iter().zip(&plan.labels))
                .map(|(s, label)| ShaderRecord::new(label, s))
                .collect()
        })
        .collect()
}

/// The sampling a frame was rendered with, as the timeline wrote it: a
/// count (the same JSON number as before adaptive sampling existed) or a
/// mode's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SamplesRecord {
    /// `samples: N`, stratified.
    PerPixel(u32),
    /// A named mode.
    Mode(SamplingMode),
}

/// The named sampling modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SamplingMode {
    /// `samples: "adaptive"` (docs/sampling.md).
    Adaptive,
}

/// The EXR header attribute `hilight`: one JSON text, so that the header's
/// bytes are the same on every run (the exr crate writes separate custom
/// attributes in hash order).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExrHeader {
    /// [`EXR_SCHEMA`] when written.
    pub schema: u32,
    /// The hilight version that rendered the frame.
    pub version: String,
    /// The timeline the frame was made from (see `resume.rs`).
    pub timeline_hash: String,
    /// The timeline's `name`.
    pub timeline: String,
    /// The frame number.
    pub frame: u32,
    /// The frame's time, seconds: (frame − 1) / fps.
    pub time_s: f32,
    /// The timeline's `samples`: a count per pixel, or `"adaptive"`.
    pub samples: SamplesRecord,
    /// The frame's sample seed.
    pub seed: u64,
    /// The model labels, in layer order.
    pub models: Vec<String>,
    /// The frame's lights.
    pub lights: Vec<LightRecord>,
    /// `parameters[object][model]`.
    pub parameters: Vec<Vec<ShaderRecord>>,
}

/// The `hilight` attribute of frame `frame` of `scene` (hash `timeline_hash`).
pub fn exr_attribute(
    scene: &Scene,
    plan: &SequencePlan,
    frame: &FramePlan,
    timeline_hash: &str,
) -> (String, String) {
    let header = ExrHeader {
        schema: EXR_SCHEMA,
        version: env!("CARGO_PKG_VERSION").to_owned(),
        timeline_hash: timeline_hash.to_owned(),
        timeline: scene.name.clone(),
        frame: frame.frame,
        time_s: time_s(scene, frame.frame),
        samples: match scene.samples {
            Sampling::Stratified(n) => SamplesRecord::PerPixel(n),
            Sampling::Adaptive => SamplesRecord::Mode(SamplingMode::Adaptive),
        },
        seed: frame.seed,
        models: plan.labels.clone(),
        lights: lights(frame),
        parameters: parameters(plan),
    };
    // A struct of strings and numbers always serializes.
    let text = serde_json::to_string(&header).unwrap_or_default();
    ("hilight".to_string(), text)
}

fn time_s(scene: &Scene, frame: u32) -> f32 {
    (frame - 1) as f32 / scene.fps
}

/// One rendered frame, as a render keeps it until it writes the manifest.
#[derive(Clone, Debug)]
pub struct FrameRecord {
    /// Frame number.
    pub frame: u32,
    /// The frame's lights.
    pub lights: FrameLights,
    /// Files written, relative to the output directory.
    pub files: Vec<String>,
    /// Tracing and shading time, milliseconds.
    pub render_ms: f64,
    /// Encoding and writing time, milliseconds.
    pub write_ms: f64,
    /// Half-float samples clamped.
    pub saturated: usize,
    /// Non-finite or huge values clamped in the framebuffers
    /// ([`crate::film::clamp_to_finite`]).
    pub clamped: usize,
    /// Each model against the reference model (None for one model, or when
    /// an earlier run did not record them).
    pub differences: Option<FrameDifferences>,
    /// Done by an earlier run and kept (`--resume`): no timings.
    pub resumed: bool,
}

/// One frame as the manifest lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameEntry {
    /// Frame number.
    pub frame: u32,
    /// (frame − 1) / fps, seconds.
    pub time_s: f32,
    /// The frame's lights.
    pub lights: FrameLights,
    /// Its files, relative to the manifest's directory.
    pub files: Vec<String>,
    /// Tracing and shading time, ms; null for a frame kept by `--resume`.
    pub render_ms: Option<f64>,
    /// Encoding and writing time, ms; null for a frame kept by `--resume`.
    pub write_ms: Option<f64>,
    /// Done by an earlier run and kept by `--resume`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub resumed: bool,
    /// Each model against the reference model, when measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub differences: Option<DifferencesEntry>,
}

/// A frame's differences as the manifest lists them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DifferencesEntry {
    /// The model measured against.
    pub reference: String,
    /// Every other model against it, by label.
    pub models: BTreeMap<String, ModelDifference>,
}

/// The display images' exposure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExposureEntry {
    /// Stops.
    pub stops: f32,
    /// Whether it was chosen (`exposure: "auto"`).
    pub auto: bool,
}

/// A shard's manifest's shard.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardEntry {
    /// K of K/N.
    pub index: u32,
    /// N of K/N.
    pub count: u32,
    /// `interleaved` or `blocked`.
    pub mode: super::shard::ShardMode,
}

/// How a render ran (its frames' bytes depend on neither the threads nor
/// the SIMD level, their times do), or a merge's shards' runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Timings {
    /// One process.
    Run {
        /// Wall time, seconds.
        wall_s: f64,
        /// Rayon threads.
        threads: usize,
        /// The SIMD level (see `crate::math::simd`).
        simd: String,
    },
    /// `hilight manifest merge`: each manifest merged with its timings.
    Merged {
        /// In the order merged.
        merged: Vec<MergedTimings>,
    },
}

/// One merged manifest's timings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MergedTimings {
    /// Its file name.
    pub manifest: String,
    /// Its timings.
    pub timings: Timings,
}

/// The manifest: the resolved timeline, the models and their parameters,
/// every frame written (sorted) with its lights and files, and timings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`SCHEMA`] when written.
    pub schema: u32,
    /// The hilight version that wrote it.
    pub hilight_version: String,
    /// The timeline hash (see `resume.rs`).
    pub timeline_hash: String,
    /// The resolved timeline, every default filled in (docs/timeline.md).
    pub timeline: serde_json::Value,
    /// The directory the timeline's relative files are read from, absolute
    /// (schema 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_dir: Option<PathBuf>,
    /// Each input file the timeline names, sorted (schema 2; None in a
    /// manifest of schema 1, which records none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Vec<InputEntry>>,
    /// The model labels.
    pub models: Vec<String>,
    /// `parameters[object][model]`.
    pub parameters: Vec<Vec<ShaderRecord>>,
    /// Whether shadow rays are cast.
    pub shadow_rays: bool,
    /// The display images' exposure.
    pub exposure: ExposureEntry,
    /// A shard's manifest's shard.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardEntry>,
    /// Every frame complete on disk, sorted.
    pub frames: Vec<FrameEntry>,
    /// How it ran.
    pub timings: Timings,
}

/// What identifies a manifest besides its timeline and frames.
pub struct ManifestHead {
    /// The timeline hash.
    pub hash: String,
    /// The directory the timeline's relative files are read from, absolute.
    pub base_dir: PathBuf,
    /// The input files the timeline names.
    pub inputs: Vec<InputEntry>,
    /// The display images' exposure.
    pub exposure: ExposureEntry,
    /// The shard, for a shard's manifest.
    pub shard: Option<ShardEntry>,
    /// Wall time, seconds.
    pub wall_s: f64,
}

impl Manifest {
    /// The manifest of `records` (any order) of `scene`.
    pub fn new(
        scene: &Scene,
        plan: &SequencePlan,
        head: ManifestHead,
        records: &[FrameRecord],
    ) -> Manifest {
        let mut frames: Vec<FrameEntry> = (records.iter())
            .map(|r| FrameEntry {
                frame: r.frame,
                time_s: time_s(scene, r.frame),
                lights: r.lights.clone(),
                files: r.files.clone(),
                render_ms: (!r.resumed).then_some(r.render_ms),
                write_ms: (!r.resumed).then_some(r.write_ms),
                resumed: r.resumed,
                differences: (r.differences.as_ref()).map(|d| d.to_entry(&plan.labels)),
            })
            .collect();
        frames.sort_by_key(|f| f.frame);
        Manifest {
            schema: SCHEMA,
            hilight_version: env!("CARGO_PKG_VERSION").to_owned(),
            timeline_hash: head.hash,
            timeline: scene.resolved_json(),
            base_dir: Some(head.base_dir),
            inputs: Some(head.inputs),
            models: plan.labels.clone(),
            parameters: parameters(plan),
            shadow_rays: plan.shadows.is_some(),
            exposure: head.exposure,
            shard: head.shard,
            frames,
            timings: Timings::Run {
                wall_s: head.wall_s,
                threads: rayon::current_num_threads(),
                simd: crate::math::simd::Level::current().name().to_owned(),
            },
        }
    }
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
    /// As the manifest lists them: every model but the reference, by label.
    fn to_entry(&self, labels: &[String]) -> DifferencesEntry {
        let models = (labels.iter().zip(&self.models).enumerate())
            .filter(|(model, _)| *model != self.reference)
            .map(|(_, (label, d))| (label.clone(), *d))
            .collect();
        DifferencesEntry {
            reference: labels.get(self.reference).cloned().unwrap_or_default(),
            models,
        }
    }

    /// The differences of a manifest `entry` of a frame with models
    /// `labels`, if it has them.
    pub fn from_entry(entry: Option<&FrameEntry>, labels: &[String]) -> Option<FrameDifferences> {
        let listed = entry?.differences.as_ref()?;
        let reference = labels.iter().position(|l| *l == listed.reference)?;
        let models = (labels.iter())
            .map(|label| listed.models.get(label).copied().unwrap_or_default())
            .collect();
        Some(FrameDifferences { reference, models })
    }
}
