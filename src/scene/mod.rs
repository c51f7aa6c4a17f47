//! The validated, immutable scene: what a timeline describes, with every
//! default filled in and every value checked.
//!
//! The timeline format itself (the JSON keys) is documented in `raw.rs` and
//! in docs/timeline.md, generated from it; `validate.rs` turns the raw form into these types, with
//! errors that name the JSON path of the offending value ([`TimelineError`]).
//!
//! ```no_run
//! let scene = hilight::scene::load(std::path::Path::new("sequences/default.json"))?;
//! println!("{}", scene.summary());
//! # Ok::<(), hilight::scene::TimelineError>(())
//! ```

mod error;
mod load;
pub(crate) mod raw;
mod recover;
pub(crate) mod resolved;
mod shape;
mod summary;
mod texture;
mod tone_curve;
pub(crate) mod track;
pub(crate) mod validate;
pub(crate) mod variants;

pub use error::TimelineError;
pub use load::{load, parse, parse_raw};
pub use shape::{PatchSource, Shape};
pub use summary::{EDGE_LIT_DEG, FRONT_LIT_DEG};
pub use texture::{Pattern, Texture};
pub use tone_curve::Curve;
pub use track::{angles_to_vector, key_vector, smoothstep, vector_to_angles};
pub use validate::{FPS_RANGE, MAX_EXPOSURE_STOPS, MAX_FRAMES};
pub use variants::{Compare, CompareRows, Difference, Variant};

/// The default sequence, built into the binary: `hilight` with no arguments
/// renders it.
pub const DEFAULT_TIMELINE: &str = include_str!("../../sequences/default.json");

use crate::brdf::{Material, ModelSpec};
use crate::math::normalize_any_length;
use glam::Vec3;
use std::path::{Path, PathBuf};

/// A whole timeline, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The sequence's name, used in file names.
    pub name: String,
    /// Number of frames; frames are numbered 1..=frames.
    pub frames: u32,
    /// Frames per second of the movies.
    pub fps: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// How many samples each pixel gets, and where.
    pub samples: Sampling,
    /// Whether the specular lobes are widened over each sample's footprint.
    pub specular_filter: SpecularFilter,
    /// Seed of the sample positions.
    pub seed: u64,
    /// Whether the seed changes every frame (moving noise) or not (static noise).
    pub seed_per_frame: bool,
    /// The camera.
    pub camera: Camera,
    /// The objects.
    pub objects: Vec<Object>,
    /// The lights.
    pub lights: Vec<Light>,
    /// The models to render, in order; their labels are unique.
    pub models: Vec<ModelSpec>,
    /// Where and how frames are written.
    pub output: Output,
    /// Named variants of this scene (empty: the scene itself is rendered);
    /// each variant's scene has no variants and no `compare` of its own.
    pub variants: Vec<Variant>,
    /// The comparison grid, when the timeline asks for one or has variants.
    pub compare: Option<Compare>,
    /// The directory the relative paths of the timeline's files (OBJ, BPT,
    /// texture images) are relative to: the timeline file's, as in pbrt
    /// and Mitsuba; empty (the working directory) for a timeline given as
    /// text. Not part of the resolved timeline, so it does not change the
    /// timeline's hash.
    pub base_dir: PathBuf,
}

/// How a pixel's samples are chosen (the timeline's `samples`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// `n` stratified samples in every pixel (1 = the pixel centre):
    /// brute force, the same count everywhere.
    Stratified(u32),
    /// The pixel centre everywhere, then a fixed stratified set in the
    /// pixels whose centre disagrees with a neighbour's about what it hit
    /// or whose shading varies fast (docs/sampling.md).
    Adaptive,
}

impl Sampling {
    /// The samples every pixel gets in the first pass: the whole count
    /// when stratified, the centre when adaptive.
    pub fn per_pixel(self) -> u32 {
        match self {
            Sampling::Stratified(n) => n,
            Sampling::Adaptive => 1,
        }
    }
}

/// How the specular lobes are filtered over a pixel (the timeline's
/// `specular_filter`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpecularFilter {
    /// Each sample shades the lobe as the model gives it.
    #[default]
    None,
    /// Each sample shades the lobe widened by the variance of the normal
    /// over its share of the pixel (`brdf::filtered_specular`): biased,
    /// measured by `hilight tradeoff`.
    Footprint,
}

impl SpecularFilter {
    /// Both filters, in the order the timeline's documentation lists them.
    pub const ALL: [SpecularFilter; 2] = [SpecularFilter::None, SpecularFilter::Footprint];

    /// The name used in timelines.
    pub fn name(self) -> &'static str {
        match self {
            SpecularFilter::None => "none",
            SpecularFilter::Footprint => "footprint",
        }
    }

    /// The filter of a name.
    pub fn from_name(name: &str) -> Option<SpecularFilter> {
        SpecularFilter::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// The camera's projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// The paper's eye at infinity: parallel rays, the same E for every pixel.
    Orthographic {
        /// Height of the view in world units.
        height: f32,
    },
    /// A pinhole camera.
    Perspective {
        /// Vertical field of view in degrees.
        fov_deg: f32,
    },
}

/// A camera looking from `eye` at `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Orthographic or perspective.
    pub projection: Projection,
    /// The eye position.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The up direction (not parallel to the view).
    pub up: Vec3,
}

/// The camera basis: forward f, right r and up u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Basis {
    /// f = normalize(target − eye).
    pub forward: Vec3,
    /// r = normalize(f × up).
    pub right: Vec3,
    /// u = r × f.
    pub up: Vec3,
}

impl Camera {
    /// f = normalize(target − eye), r = normalize(f × up), u = r × f, at
    /// any length of `up` (a timeline may write it at any scale).
    pub fn basis(&self) -> Basis {
        let forward = normalize_any_length(self.target - self.eye);
        let right = normalize_any_length(forward.cross(self.up));
        Basis {
            forward,
            right,
            up: right.cross(forward),
        }
    }
}

/// An object: a shape with a material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub shape: Shape,
    /// The surface; its `pa` is the timeline's `ambient` unless it set its own.
    pub material: Material,
    /// Texture-mapped shininess: t(u, v) drives the material's D3 (Figure 8).
    pub roughness_texture: Option<Texture>,
}

/// How a light is placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// At infinity (the paper's case): L is the same at every point.
    Directional,
    /// At `distance` from the camera's target along the keyed direction, with
    /// an inverse-square falloff normalised to `intensity` at the target.
    Point {
        /// Distance from the camera target, world units.
        distance: f32,
    },
}

/// A light whose direction is keyed over the frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// Directional or point.
    pub kind: LightKind,
    /// Scales the diffuse and specular parts.
    pub intensity: f32,
    /// Colour, multiplied by `intensity`.
    pub color: Vec3,
    /// The keyed direction towards the light.
    pub track: DirectionTrack,
}

/// A key of a light's direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DirectionKey {
    /// Angles in radians relative to the camera: azimuth 0 from the viewer,
    /// π/2 from the camera's right; elevation up from the horizontal plane.
    Angles {
        /// Azimuth, radians.
        azimuth: f32,
        /// Elevation, radians.
        elevation: f32,
    },
    /// A unit world-space vector towards the light.
    Vector(Vec3),
}

/// How values between keys are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight lines (in the angles, for angle keys).
    Linear,
    /// Ease in and out (smoothstep), in the angles.
    Smooth,
    /// Spherical linear interpolation of the direction vectors.
    Slerp,
}

/// Keys at frames (1-based, strictly increasing), all of one kind, and how
/// to interpolate between them.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionTrack {
    /// (frame, key), frames strictly increasing.
    pub keys: Vec<(f32, DirectionKey)>,
    /// The interpolation.
    pub interpolation: Interpolation,
}

/// EXR sample precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExrPrecision {
    /// 16-bit half floats (saturate at 65504).
    Half,
    /// 32-bit floats.
    Float,
}

impl Scene {
    /// A file the timeline names, where it is read from: `file` if it is
    /// absolute, else `file` in [`Scene::base_dir`].
    pub fn resolve(&self, file: &Path) -> PathBuf {
        self.base_dir.join(file)
    }

    /// This scene and its variants' with relative files in `dir`.
    pub(crate) fn with_base_dir(mut self, dir: &Path) -> Scene {
        self.base_dir = dir.to_path_buf();
        for variant in &mut self.variants {
            variant.scene.base_dir = dir.to_path_buf();
        }
        self
    }

    /// The model the others are measured against in a frame's differences:
    /// the second of `compare.difference`, else the last model.
    pub fn reference_model(&self) -> usize {
        match self.compare.and_then(|c| c.difference) {
            Some(difference) => difference.b,
            None => self.models.len().saturating_sub(1),
        }
    }
}

impl ExrPrecision {
    /// The timeline's name of the precision (`output.exr`).
    pub fn name(self) -> &'static str {
        match self {
            ExrPrecision::Half => "half",
            ExrPrecision::Float => "float",
        }
    }
}

/// Where and how frames are written.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// The output directory.
    pub dir: PathBuf,
    /// EXR frames, and their precision, or none.
    pub exr: Option<ExrPrecision>,
    /// PNG frames.
    pub png: bool,
    /// Exposure in stops applied to PNG frames and movies (with
    /// `auto_exposure`, the render chooses it instead).
    pub exposure: f32,
    /// `exposure: "auto"`: one exposure chosen from the linear values.
    pub auto_exposure: bool,
    /// The tone curve of PNG frames and movies.
    pub tonemap: Curve,
    /// Encode the comparison frames as a movie.
    pub movie: bool,
    /// Also encode one movie per model (and variant).
    pub movie_per_model: bool,
    /// Write the viewer page and each frame's data for it.
    pub viewer: bool,
    /// Measure the models' ꟻLIP differences on every frame.
    pub flip: bool,
}
