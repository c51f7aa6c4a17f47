//! Raw timeline → [`Scene`]: defaults filled in, ranges checked, degrees
//! turned into radians, materials resolved and checked against every model.
//!
//! Every error is recorded with its JSON path and validation goes on, so
//! that one run reports all of a timeline's semantic errors.

pub(super) mod checker;
mod lights;
mod objects;
mod surfaces;

use super::Curve;
use super::error::TimelineError;
use super::raw::{
    NameOr, RawCamera, RawExposure, RawExr, RawModel, RawOutput, RawSamples, RawTimeline,
};
use super::{Camera, ExrPrecision, Output, Projection, Sampling, Scene, SpecularFilter, variants};
use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use crate::math::{length_any_size, normalize_any_length};
use checker::Checker;
use glam::Vec3;
use std::path::PathBuf;

/// The most frames a timeline may have.
pub const MAX_FRAMES: u32 = 100_000;
/// The largest image side in pixels.
pub const MAX_SIDE: u32 = 8192;
/// The most samples per pixel.
pub const MAX_SAMPLES: u32 = 1024;
/// The most memory one frame's framebuffers may take: 1 GiB (8192² pixels
/// for one model, 4096² for four). Frames render in parallel, one per
/// thread, and encoding needs about as much again.
pub const MAX_FRAME_BYTES: u64 = 1 << 30;

/// The largest reflection coefficient (`pa`, `pd`, `ps`, `ambient`), light
/// `intensity` and colour component: 1e6. Physical values are at most 1;
/// the bound keeps every sum of samples finite in f32 (at 1e38 four samples
/// summed to +Inf).
pub const MAX_COEFFICIENT: f32 = 1e6;
/// The slowest and fastest frame rates: what ffmpeg encodes (it refuses
/// 1e-38 and 1e30).
pub const FPS_RANGE: (f32, f32) = (0.01, 1000.0);
/// The longest `name`: 100 bytes. With a variant's folder name (also at
/// most 100) and a model label, the longest file name a render makes, a
/// movie's temporary `.NAME-VARIANT-MODEL.mp4.PID.tmp`, stays within the
/// 255 bytes file systems allow.
pub const MAX_NAME_BYTES: usize = 100;

/// The largest `output.exposure` either way: 32 stops, a factor of about
/// 4e9, which takes the faintest light a timeline can describe to white or
/// the brightest to black (1e9 stops was accepted and made every frame white).
pub const MAX_EXPOSURE_STOPS: f32 = 32.0;

/// Check `raw` and build the [`Scene`] it describes; `origin` names the file
/// in the messages.
pub fn validate(raw: &RawTimeline, origin: &str) -> Result<Scene, TimelineError> {
    let mut c = Checker::new(origin);
    check_name(&mut c, &raw.name);
    let frames = count(&mut c, "frames", Some(raw.frames), 1, 1..=MAX_FRAMES);
    let (slowest, fastest) = FPS_RANGE;
    let fps = c.number(
        "fps",
        raw.fps,
        24.0,
        |v| (slowest..=fastest).contains(&v),
        &format!("in {slowest}..={fastest} (what ffmpeg encodes)"),
    );
    let [width, height] = raw.resolution.unwrap_or([512, 512]);
    let width = count(&mut c, "resolution[0]", Some(width), 512, 1..=MAX_SIDE);
    let height = count(&mut c, "resolution[1]", Some(height), 512, 1..=MAX_SIDE);
    let samples = sampling(&mut c, raw.samples.as_ref());
    let specular_filter = (raw.specular_filter.as_deref())
        .and_then(|name| {
            let valid = SpecularFilter::ALL.map(SpecularFilter::name);
            c.named(
                "specular_filter",
                name,
                "specular filter",
                &valid,
                SpecularFilter::from_name,
            )
        })
        .unwrap_or_default();
    let ambient = c.number("ambient", raw.ambient, 0.0, coefficient, COEFFICIENT_RANGE);
    let camera = camera(&mut c, raw.camera.as_ref());
    let models = models(&mut c, raw.models.as_deref());
    let variants = raw.variants.as_ref().map_or(1, |v| v.len().max(1));
    check_memory(&mut c, width, height, models.len(), variants);
    let objects = objects::objects(&mut c, &raw.objects, ambient, &models);
    let lights = lights::lights(&mut c, &raw.lights, frames, &camera.basis());
    let scene = Scene {
        name: raw.name.clone(),
        frames,
        fps,
        width,
        height,
        samples,
        specular_filter,
        seed: raw.seed.unwrap_or(0),
        seed_per_frame: raw.seed_per_frame.unwrap_or(false),
        camera,
        objects,
        lights,
        models,
        output: output(&mut c, raw.output.as_ref(), &raw.name),
        // Filled in by `variants::expand`, which needs the timeline's JSON.
        variants: Vec::new(),
        compare: None,
        // Set by `load`, which knows the timeline's directory.
        base_dir: PathBuf::new(),
    };
    let compare = variants::compare(&mut c, raw, &scene.models);
    c.finish(Scene { compare, ..scene })
}

/// Whether `value` is a valid `ambient`, light `intensity` or colour
/// component: in [0, [`MAX_COEFFICIENT`]].
pub(crate) fn coefficient(value: f32) -> bool {
    (0.0..=MAX_COEFFICIENT).contains(&value)
}

/// The range [`coefficient`] accepts, for messages.
pub(crate) const COEFFICIENT_RANGE: &str = "in 0..=1e6 (sums of samples must stay finite)";

/// `samples`: a stratified count in 1..=[`MAX_SAMPLES`] or `"adaptive"`,
/// the default.
fn sampling(c: &mut Checker, raw: Option<&RawSamples>) -> Sampling {
    match raw {
        None => Sampling::Adaptive,
        Some(RawSamples::Count(n)) => match u32::try_from(*n) {
            Ok(n) if (1..=MAX_SAMPLES).contains(&n) => Sampling::Stratified(n),
            _ => {
                c.fail(
                    "samples",
                    format!("{n} is out of range: it must be in 1..={MAX_SAMPLES} or \"adaptive\""),
                );
                Sampling::Stratified(1)
            }
        },
        Some(RawSamples::Name(name)) => {
            let adaptive = |n: &str| (n == "adaptive").then_some(Sampling::Adaptive);
            (c.named("samples", name, "sampling", &["adaptive"], adaptive))
                .unwrap_or(Sampling::Stratified(1))
        }
    }
}

/// An integer in `range` (`default` when absent or out of range).
fn count(
    c: &mut Checker,
    path: &str,
    value: Option<u32>,
    default: u32,
    range: std::ops::RangeInclusive<u32>,
) -> u32 {
    match value {
        None => default,
        Some(value) if range.contains(&value) => value,
        Some(value) => {
            let (low, high) = (range.start(), range.end());
            c.fail(
                path,
                format!("{value} is out of range: it must be in {low}..={high}"),
            );
            value.clamp(*low, *high)
        }
    }
}

/// The framebuffers of one frame (RGB f32 per model and one f32 alpha per
/// pixel, as `film::Framebuffers` stores them), for every variant (a
/// comparison frame holds all its variants' at once), must fit in
/// [`MAX_FRAME_BYTES`].
fn check_memory(c: &mut Checker, width: u32, height: u32, models: usize, variants: usize) {
    let per_variant = u64::from(width) * u64::from(height) * (12 * models as u64 + 4);
    let bytes = per_variant * variants as u64;
    if bytes > MAX_FRAME_BYTES {
        let gib = |b: u64| b as f64 / f64::from(1u32 << 30);
        let times = match variants {
            1 => String::new(),
            n => format!(" × {n} variants"),
        };
        c.fail(
            "resolution",
            format!(
                "{width}×{height} pixels × {models} models{times} need {:.2} GiB of \
                 framebuffers per frame (at most {:.0} GiB; a render holds one frame per \
                 thread): lower the resolution or render fewer models or variants",
                gib(bytes),
                gib(MAX_FRAME_BYTES)
            ),
        );
    }
}

/// The name becomes file names: letters, digits, `-`, `_` and `.` only.
fn check_name(c: &mut Checker, name: &str) {
    let allowed = |ch: char| ch.is_ascii_alphanumeric() || "-_.".contains(ch);
    if name.is_empty() {
        c.fail("name", "must not be empty");
    } else if let Some(bad) = name.chars().find(|ch| !allowed(*ch)) {
        c.fail(
            "name",
            format!("`{name}` contains {bad:?}: only letters, digits, `-`, `_` and `.` (it becomes file names)"),
        );
    } else if name.starts_with('.') {
        c.fail("name", format!("`{name}` must not start with `.`"));
    } else if name.len() > MAX_NAME_BYTES {
        c.fail(
            "name",
            format!(
                "is {} characters long, at most {MAX_NAME_BYTES} (it becomes file names, \
                 which may have 255 bytes)",
                name.len()
            ),
        );
    }
}

/// The camera, or the default camera (orthographic, eye [0, 0, 5]).
fn camera(c: &mut Checker, raw: Option<&RawCamera>) -> Camera {
    let fallback = RawCamera::default();
    let raw = raw.unwrap_or(&fallback);
    let own: &[&str] = match raw.kind.as_deref().unwrap_or("orthographic") {
        "perspective" => &["type", "eye", "target", "up", "fov_deg"],
        _ => &["type", "eye", "target", "up", "height"],
    };
    let projection = projection(c, raw);
    let given = [
        ("height", raw.height.is_some()),
        ("fov_deg", raw.fov_deg.is_some()),
    ];
    c.foreign_keys("camera", "this camera", &given, own);
    let camera = Camera {
        projection,
        eye: c.vector("camera.eye", raw.eye, Vec3::new(0.0, 0.0, 5.0)),
        target: c.vector("camera.target", raw.target, Vec3::ZERO),
        up: c.vector("camera.up", raw.up, Vec3::Y),
    };
    if view_is_defined(c, &camera) {
        camera
    } else {
        Camera {
            projection,
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
        }
    }
}

/// Whether `eye` differs from `target` and `up` is not along the view.
fn view_is_defined(c: &mut Checker, camera: &Camera) -> bool {
    let view = camera.target - camera.eye;
    if view == Vec3::ZERO {
        let message = "`eye` equals `target`: the camera has no view direction";
        c.fail("camera.eye", message);
        return false;
    }
    if !view.is_finite() {
        let message = "`eye` is too far from `target`: their distance overflows f32";
        c.fail("camera.eye", message);
        return false;
    }
    // f32 holds a point 10⁷ from the origin to about 1: closer than 10⁻⁶
    // of that, eye and target are one point give or take rounding.
    // Lengths past about 1.8e19 overflow as squares: an eye 1e20 away was
    // refused as "inf from `target`".
    let distance = length_any_size(camera.eye).max(1.0);
    let apart = length_any_size(view);
    if apart <= 1e-6 * distance {
        let message = format!(
            "`eye` is {apart} from `target` and {distance} from the origin: \
             closer than 10⁻⁶ of that distance, below f32's precision there"
        );
        c.fail("camera.eye", message);
        return false;
    }
    let sine = normalize_any_length(view)
        .cross(normalize_any_length(camera.up))
        .length();
    if sine < 1e-4 {
        let message = "`up` is zero or parallel to the view direction (target − eye)";
        c.fail("camera.up", message);
        return false;
    }
    true
}

fn projection(c: &mut Checker, raw: &RawCamera) -> Projection {
    let name = raw.kind.as_deref().unwrap_or("orthographic");
    let valid = ["orthographic", "perspective"];
    match c.one_of("camera.type", name, "camera type", &valid) {
        Some("perspective") => Projection::Perspective {
            fov_deg: c.number(
                "camera.fov_deg",
                raw.fov_deg,
                40.0,
                |v| v > 0.0 && v < 180.0,
                "in (0, 180)",
            ),
        },
        _ => Projection::Orthographic {
            height: c.number("camera.height", raw.height, 2.5, |v| v > 0.0, "> 0"),
        },
    }
}

/// The models, in order, with unique labels (the four models when absent).
fn models(c: &mut Checker, raw: Option<&[NameOr<RawModel>]>) -> Vec<ModelSpec> {
    let Some(raw) = raw else {
        return ModelKind::ALL.map(ModelSpec::new).to_vec();
    };
    if raw.is_empty() {
        c.fail(
            "models",
            "must list at least one model (or be left out for all four)",
        );
    }
    let mut specs: Vec<(usize, ModelSpec)> = Vec::new();
    for (index, entry) in raw.iter().enumerate() {
        let path = format!("models[{index}]");
        let Some(spec) = model(c, &path, entry) else {
            continue;
        };
        let label = spec.label();
        match specs.iter().find(|(_, s)| s.label() == label) {
            Some((first, _)) => c.fail(
                &path,
                format!(
                    "duplicates models[{first}] (label `{label}`): each model is rendered once"
                ),
            ),
            None => specs.push((index, spec)),
        }
    }
    specs.into_iter().map(|(_, spec)| spec).collect()
}

fn model(c: &mut Checker, path: &str, raw: &NameOr<RawModel>) -> Option<ModelSpec> {
    let names = ModelKind::ALL.map(ModelKind::name);
    let fields = match raw {
        NameOr::Name(label) => {
            let (d, f) = (Distribution::D3, FresnelKind::Exact);
            let parse = |label: &str| ModelSpec::from_label(label, d, f);
            return c.named(path, label, "model", &names, parse);
        }
        NameOr::Fields(fields) => fields,
    };
    let at = format!("{path}.model");
    let kind = c.named(&at, &fields.model, "model", &names, ModelKind::from_name)?;
    let mut spec = ModelSpec::new(kind);
    if kind != ModelKind::TorranceSparrow {
        let given = [
            ("distribution", fields.distribution.is_some()),
            ("fresnel", fields.fresnel.is_some()),
        ];
        c.foreign_keys(path, kind.name(), &given, &["model"]);
    }
    if let Some(name) = &fields.distribution {
        let valid = Distribution::ALL.map(Distribution::name);
        let at = format!("{path}.distribution");
        spec.distribution = c.named(&at, name, "distribution", &valid, Distribution::from_name)?;
    }
    if let Some(name) = &fields.fresnel {
        let valid = FresnelKind::ALL.map(FresnelKind::name);
        let at = format!("{path}.fresnel");
        spec.fresnel = c.named(&at, name, "fresnel term", &valid, FresnelKind::from_name)?;
    }
    Some(spec)
}

/// Where and how to write (`out/NAME`, EXR half and PNG when absent).
fn output(c: &mut Checker, raw: Option<&RawOutput>, name: &str) -> Output {
    let fallback = RawOutput::default();
    let raw = raw.unwrap_or(&fallback);
    let exr = match &raw.exr {
        None | Some(RawExr::Flag(true)) => Some(ExrPrecision::Half),
        Some(RawExr::Flag(false)) => None,
        Some(RawExr::Precision(precision)) => {
            let valid = ["half", "float"];
            let parse = |n: &str| match n {
                "half" => Some(ExrPrecision::Half),
                "float" => Some(ExrPrecision::Float),
                _ => None,
            };
            c.named("output.exr", precision, "EXR precision", &valid, parse)
        }
    };
    let png = raw.png.unwrap_or(true);
    if exr.is_none() && !png && raw.exr == Some(RawExr::Flag(false)) {
        c.fail(
            "output",
            "nothing to write: `exr` is false and `png` is false",
        );
    }
    let dir = raw.dir.clone().unwrap_or_else(|| format!("out/{name}"));
    if dir.is_empty() {
        c.fail("output.dir", "must not be empty");
    } else if dir.contains('\0') {
        c.fail(
            "output.dir",
            "holds a NUL character, which no file name can",
        );
    }
    Output {
        dir: PathBuf::from(dir),
        exr,
        png,
        exposure: match &raw.exposure {
            Some(RawExposure::Stops(stops)) => {
                let stops = Some(*stops as f32);
                let ok = |v: f32| v.abs() <= MAX_EXPOSURE_STOPS;
                let range = format!("in −{MAX_EXPOSURE_STOPS}..={MAX_EXPOSURE_STOPS} stops");
                c.number("output.exposure", stops, 0.0, ok, &range)
            }
            _ => 0.0,
        },
        auto_exposure: match &raw.exposure {
            Some(RawExposure::Name(name)) => {
                let auto = |n: &str| (n == "auto").then_some(true);
                c.named("output.exposure", name, "exposure", &["auto"], auto)
                    .unwrap_or(false)
            }
            _ => false,
        },
        tonemap: match &raw.tonemap {
            None => Curve::Filmic,
            Some(name) => {
                let valid = Curve::ALL.map(Curve::name);
                c.named(
                    "output.tonemap",
                    name,
                    "tone curve",
                    &valid,
                    Curve::from_name,
                )
                .unwrap_or(Curve::Filmic)
            }
        },
        movie: raw.movie.unwrap_or(true),
        movie_per_model: raw.movie_per_model.unwrap_or(false),
        viewer: raw.viewer.unwrap_or(true),
        flip: raw.flip.unwrap_or(false),
    }
}
