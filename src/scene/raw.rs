//! The timeline as written: serde structs that mirror the JSON exactly.
//!
//! Nothing here checks a value or fills a default (`validate.rs` does); every
//! struct rejects keys it does not know. Keys that depend on a `type` (a
//! sphere's `radius`, a plane's `normal`) are all optional here, so that
//! validation can say which key belongs to which type.
//!
//! # The timeline format
//!
//! A timeline is one JSON object. Angles are in degrees, frames are numbered
//! from 1, vectors are `[x, y, z]` arrays and colours `[r, g, b]` (linear).
//! A key is given or left out: `null` is refused, not read as the default
//! (only a variant's `override`, a merge patch, uses `null`, to remove a
//! key). Files named here must be regular files within the size limits of
//! `docs/limits.md`.
//!
//! ```json
//! {
//!   "name": "orbit", "frames": 48, "fps": 24, "resolution": [512, 512],
//!   "samples": 1, "ambient": 0.05,
//!   "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5},
//!   "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}],
//!   "lights": [{"type": "directional",
//!               "keys": [{"frame": 1, "azimuth": 0}, {"frame": 48, "azimuth": 360}]}],
//!   "models": ["lambert", "phong", "blinn-phong",
//!              {"model": "torrance-sparrow", "distribution": "d3", "fresnel": "exact"}],
//!   "output": {"dir": "out/orbit", "exr": "half", "png": true}
//! }
//! ```
//!
//! ## Top level
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `name` | string | the sequence's name, used in file names | letters, digits, `-`, `_`, `.`; not starting with `.`; at most 100 | required |
//! | `frames` | integer | number of frames, numbered 1..=frames | 1..=100000 | required |
//! | `fps` | number | frames per second of the movies | 0.01..=1000 | 24 |
//! | `resolution` | [w, h] | image size in pixels | each 1..=8192 | [512, 512] |
//! | `samples` | integer or `"adaptive"` | samples per pixel: N stratified in every pixel (1 = pixel centre), or `"adaptive"`: the centre, then 16 stratified where a pixel's centre disagrees with a neighbour's about what it hit or its shading varies fast (docs/sampling.md) | 1..=1024 or `"adaptive"` | `"adaptive"` |
//! | `specular_filter` | string | `"none"`, or `"footprint"`: widen every specular lobe by the variance of the normal over each sample's share of the pixel, from the camera's ray differentials (Kaplanyan et al. 2016, Tokuyoshi and Kaplanyan 2019): fewer sparkles and a steadier highlight for a bias, measured in docs/sampling.md | `"none"`, `"footprint"` | `"none"` |
//! | `seed` | integer | seed of the sample positions | 0..=2⁶⁴−1 | 0 |
//! | `seed_per_frame` | bool | change the seed every frame (moving noise) | | false |
//! | `ambient` | number | the `pa` of every material that does not set its own | 0..=1e6 | 0 |
//! | `camera` | object | see Camera | | orthographic, eye [0, 0, 5] |
//! | `objects` | array | see Objects | at least 1 | required |
//! | `lights` | array | see Lights | at least 1 | required |
//! | `models` | array | see Models; labels must be unique | at least 1 | the four models |
//! | `output` | object | see Output | | see Output |
//! | `variants` | array | see Variants | at least 1 | none |
//! | `compare` | object | see Compare | | rows = variants, when `variants` is given |
//!
//! ## Camera
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `type` | string | `orthographic` (the paper's eye at infinity) or `perspective` | | `orthographic` |
//! | `eye` | vector | the eye position | ≠ `target`, farther from it than 10⁻⁶ of its distance from the origin | [0, 0, 5] |
//! | `target` | vector | the point looked at | | [0, 0, 0] |
//! | `up` | vector | the up direction | not parallel to `target − eye` | [0, 1, 0] |
//! | `height` | number | orthographic only: height of the view, world units | > 0 | 2.5 |
//! | `fov_deg` | number | perspective only: vertical field of view, degrees | (0, 180) | 40 |
//!
//! An orthographic eye may be as far as f32 goes (the paper's eye at
//! infinity, say at [0, 0, 1e30]): where f32 could not place rays started
//! at it to a thousandth of a pixel, they start on its line of sight just
//! before the scene, which shows the same view. (Where a plane nearly along
//! the line of sight reaches behind the eye within the view, they start at
//! the eye.)
//!
//! ## Objects
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `type` | string | `sphere`, `plane`, `torus`, `mesh` or `bezier` | | required |
//! | `center` | vector | sphere, torus: the centre | | required |
//! | `radius` | number | sphere: the radius | > 0 | required |
//! | `point` | vector | plane: a point on the plane | | required |
//! | `normal` | vector | plane: the normal (normalised here) | non-zero | required |
//! | `axis` | vector | torus: the axis of revolution (normalised here) | non-zero | required |
//! | `major_radius` | number | torus: centre to tube centre | > 0 | required |
//! | `minor_radius` | number | torus: tube radius | > 0 | required |
//! | `file` | string | mesh: an OBJ file; bezier: a BPT patch file (a relative path is relative to the timeline file's directory) | | mesh: required |
//! | `builtin` | string | bezier: `teapot` (Newell's 32 patches, z up), instead of `file` | | |
//! | `transform` | object | see Transform | | none |
//! | `material` | string or object | a preset name (`aluminum`, `mgo`) or a Material object | | required |
//!
//! A mesh is shaded with its file's smooth normals (computed, area-weighted,
//! when it has none) and uvs (or each triangle's barycentrics). Its faces
//! give normals, and uvs, at every corner or at none, all faces alike: a
//! file that mixes them is refused, naming the line. A bezier
//! object by its exact patches (point, normal and uv of the surface itself).
//! Both are seen from either side.
//!
//! ## Transform
//!
//! Scale, then rotate, then translate. A sphere or torus needs a uniform
//! scale (its parameters are transformed: it stays exact).
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `translate` | vector | added last | | [0, 0, 0] |
//! | `rotate` | vector | degrees about the world x, then y, then z axis | | [0, 0, 0] |
//! | `axis` | vector | rotation axis, instead of `rotate` (with `angle`) | non-zero | |
//! | `angle` | number | degrees about `axis` (right-handed) | | required with `axis` |
//! | `scale` | number or vector | per-axis factors | non-zero | 1 |
//!
//! ## Material (object form)
//!
//! Without `preset`, the keys not given are those of a plain white dielectric:
//! pd 1, ps 0, ior 1.5, beta 10°.
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `preset` | string | start from `aluminum` or `mgo` (Blinn 1977, Figure 7) | | none |
//! | `pa` | number | ambient proportion | ≥ 0, at most 1e6 | the timeline's `ambient` |
//! | `pd` | number | diffuse proportion | ≥ 0, at most 1e6 | preset's, or 1 |
//! | `ps` | number | specular proportion | ≥ 0, at most 1e6 | preset's, or 0 |
//! | `ior` | number | index of refraction n | 1..=1e6 | preset's, or 1.5 |
//! | `c1` | number | shininess as the exponent of D1 and Blinn-Phong's (N·H)^c1 (half falloff β); Phong's (R·E) exponent is the one of half falloff 2β (c1 10 gives Phong 2.31) | (0, 1e9] | |
//! | `c2` | number | shininess as the D2 Gaussian's c2, per radian | (0, 1e9] | |
//! | `c3` | number | shininess as the D3 eccentricity | [1e-4, 1] | |
//! | `beta` | number | shininess as the half-falloff angle, degrees | (0, 90) | preset's, or 10 |
//! | `color` | colour | scales the ambient and diffuse parts | each 0..=1e6 | [1, 1, 1] |
//! | `specular_color` | colour | scales the specular part | each 0..=1e6 | [1, 1, 1] |
//! | `roughness_texture` | object | see Roughness texture | | none |
//!
//! At most one of `c1`, `c2`, `c3`, `beta` may be given. Every model of the
//! timeline must be able to use the shininess: c3 ≥ 0.841 has no half-falloff
//! angle, so only Lambert and Torrance-Sparrow with D3 accept it, and Phong
//! needs beta < 45°.
//!
//! ## Roughness texture
//!
//! Texture-mapped shininess (Blinn 1977, Figure 8): a pattern t(u, v) in
//! [0, 1] sets c3 = c_min + (1 − c_min)·t at every point, with c_min the
//! material's c3 (its shininess as c3), and
//! D3 = (c_min² / (cos²α·(c3² − 1) + 1))², whose normalisation stays
//! constant over the object. c3 is kept at least 1e-4. The texture drives Torrance-Sparrow with `d3` only; the other
//! models use the material's shininess unchanged.
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `pattern` | string | `checker`, `stripes` (along u), `rings` (about uv (0.5, 0.5)), `noise` (value noise) or `image` | | required |
//! | `scale` | number | repeats per unit of u and v | > 0 | 8 (`image`: 1) |
//! | `file` | string | image only: a picture whose luminance is t, wrapped, filtered bilinearly (relative to the timeline file's directory) | at most 8192 pixels a side | required for `image` |
//!
//! ## Lights
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `type` | string | `directional` (at infinity) or `point` | | `directional` |
//! | `distance` | number | point only: distance from the camera target | > 0 | 10 |
//! | `intensity` | number | scales the diffuse and specular parts | 0..=1e6 | 1 |
//! | `color` | colour | the light's colour | each 0..=1e6 | [1, 1, 1] |
//! | `keys` | array | the direction towards the light at some frames; see Keys | at least 1 | required |
//! | `interpolate` | string | `linear` or `smooth` (in the angles) or `slerp` (of the vectors) | | `linear` for angle keys, `slerp` for direction keys |
//!
//! ## Keys
//!
//! Either angles relative to the camera (azimuth 0 = from the viewer, 90 = from
//! the camera's right, 180 = from behind the object; elevation up from the
//! camera's horizontal plane), or a world-space `direction`; all keys of a
//! light are of one kind. Before the first key the light holds the first
//! key's direction, after the last the last's. Angle keys are interpolated in
//! the angles, so azimuth 0 to 360 is a full orbit. Direction keys are
//! interpolated with `slerp` only. With `slerp`, consecutive keys must not be
//! opposite directions.
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `frame` | number | the frame of this key | 1..=frames, strictly increasing | required |
//! | `azimuth` | number | degrees, around the camera's up axis | any | required for angle keys |
//! | `elevation` | number | degrees | −90..=90 | 0 |
//! | `direction` | vector | towards the light (normalised here) | non-zero | |
//!
//! ## Models
//!
//! Each entry is a model's label or an object. A label is a model name
//! (`lambert`, `phong`, `blinn-phong`, `torrance-sparrow`), for
//! torrance-sparrow optionally followed by its distribution and Fresnel term
//! (`torrance-sparrow-d1-schlick`), as `hilight lobe --models` reads it and
//! the EXR layers are named:
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `model` | string | the model's name | | required |
//! | `distribution` | string | torrance-sparrow only: `d1`, `d2` or `d3` | | `d3` |
//! | `fresnel` | string | torrance-sparrow only: `exact`, `schlick` or `one` | | `exact` |
//!
//! ## Output
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `dir` | string | the output directory | | `out/NAME` |
//! | `exr` | string or bool | EXR frames: `"half"`, `"float"`, or `false` for none (`true` = `"half"`) | | `"half"` |
//! | `png` | bool | PNG frames | not `false` together with `exr: false` | true |
//! | `exposure` | number or `"auto"` | exposure of the PNG frames, movies and viewer, stops; `"auto"`: one exposure for every frame and model, that puts the 99th percentile of the lit pixels' values at 1 (from a pass at 1/8 of the size, printed and recorded) | −32..=32 | 0 |
//! | `tonemap` | string | `clip` (to [0, 1]) or `filmic` (unchanged up to 0.6, then a shoulder that keeps highlights above 1 apart) | | `filmic` |
//! | `movie` | bool | encode the comparison frames as `DIR/NAME-compare.mp4` (GIF without ffmpeg) | | true |
//! | `movie_per_model` | bool | also one movie per model (and variant): `DIR/NAME[-VARIANT]-MODEL.mp4` | | false |
//! | `viewer` | bool | write the viewer page `DIR/index.html` and each frame's data for it, `DIR/viewer/NAME.####.js`, and measure the models' differences per frame into `DIR/metrics.csv`, the manifest and the plot `DIR/NAME-differences.png` | | true |
//! | `flip` | bool | also measure each model's ꟻLIP mean against the reference model on every frame, for `metrics.csv` and the viewer (about 60 ms of CPU per model and 512² frame) | | false |
//!
//! ## Variants
//!
//! Each entry is `{"name": "edge lit", "override": {...}}`: the override is
//! merged into the timeline as a JSON merge patch (RFC 7386: objects merge
//! key by key, any other value, arrays included, replaces; `null` removes a
//! key), and the result is validated as a whole; its errors name the
//! variant. Each variant is rendered with every model into
//! `DIR/variants/VARIANT/` (the name in lower case, other characters than
//! letters and digits as `-`), and the variants together make the
//! comparison frames. An override may not change `name`, `frames`, `fps`,
//! `resolution`, `models` or `output`, which the variants share.
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `name` | string | the variant's label | not empty; unique in lower case; its folder name at most 100 | required |
//! | `override` | object | the merge patch | | required |
//!
//! ## Compare
//!
//! With `compare` or `variants`, each frame is also written as a labelled
//! grid, `DIR/png/compare/NAME.####.png`, with a title bar (name, frame,
//! light angles), and a movie of them; with `contact_frames`, a contact sheet
//! `DIR/NAME-contact.png`. A timeline with neither but several models (and
//! `output.movie` not false) gets the grid of its models side by side, as
//! if it said `"compare": {"contact_frames": 0}`.
//!
//! | key | type | meaning | range | default |
//! |---|---|---|---|---|
//! | `rows` | string | `variants` or `models` (the columns are the other) | | `variants` |
//! | `difference` | [a, b] | two model labels: adds \|a − b\| (the largest of R, G, B) in false colour, with a scale bar | two different labels of `models` | none |
//! | `difference_scale` | number | the linear difference shown at the top of the colour map | > 0 | 1 |
//! | `contact_frames` | integer | frames, evenly spaced, in a row per variant and model of the contact sheet; 0 for none | 0..=64 | 6 |
//! | `lobe_inset` | bool | lay over each row's first cell the lobe (Figures 5 and 6) of the grid's models on the first object, at the first light's highlight point (N = H: the incidence is half the angle between the light and the view direction) | | false |

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// A vector or colour as written: `[x, y, z]`.
pub type RawVec3 = [f32; 3];

/// The whole timeline.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTimeline {
    /// `name`.
    pub name: String,
    /// `frames`.
    pub frames: u32,
    /// `fps`.
    pub fps: Option<f32>,
    /// `resolution`: [width, height].
    pub resolution: Option<[u32; 2]>,
    /// `samples`.
    pub samples: Option<RawSamples>,
    /// `specular_filter`.
    pub specular_filter: Option<String>,
    /// `seed`.
    pub seed: Option<u64>,
    /// `seed_per_frame`.
    pub seed_per_frame: Option<bool>,
    /// `ambient`.
    pub ambient: Option<f32>,
    /// `camera`.
    pub camera: Option<RawCamera>,
    /// `objects`.
    pub objects: Vec<RawObject>,
    /// `lights`.
    pub lights: Vec<RawLight>,
    /// `models`.
    pub models: Option<Vec<NameOr<RawModel>>>,
    /// `output`.
    pub output: Option<RawOutput>,
    /// `variants`.
    pub variants: Option<Vec<RawVariant>>,
    /// `compare`.
    pub compare: Option<RawCompare>,
}

/// An entry of `variants`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariant {
    /// `name`.
    pub name: String,
    /// `override`: a JSON merge patch of the timeline.
    #[serde(rename = "override")]
    pub patch: serde_json::Value,
}

/// `compare`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCompare {
    /// `rows`.
    pub rows: Option<String>,
    /// `difference`: two model labels.
    pub difference: Option<[String; 2]>,
    /// `difference_scale`.
    pub difference_scale: Option<f32>,
    /// `contact_frames`.
    pub contact_frames: Option<u32>,
    /// `lobe_inset`.
    pub lobe_inset: Option<bool>,
}

/// `camera`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCamera {
    /// `type`.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// `eye`.
    pub eye: Option<RawVec3>,
    /// `target`.
    pub target: Option<RawVec3>,
    /// `up`.
    pub up: Option<RawVec3>,
    /// `height` (orthographic).
    pub height: Option<f32>,
    /// `fov_deg` (perspective).
    pub fov_deg: Option<f32>,
}

/// An entry of `objects`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObject {
    /// `type`.
    #[serde(rename = "type")]
    pub kind: String,
    /// `center` (sphere, torus).
    pub center: Option<RawVec3>,
    /// `radius` (sphere).
    pub radius: Option<f32>,
    /// `point` (plane).
    pub point: Option<RawVec3>,
    /// `normal` (plane).
    pub normal: Option<RawVec3>,
    /// `axis` (torus).
    pub axis: Option<RawVec3>,
    /// `major_radius` (torus).
    pub major_radius: Option<f32>,
    /// `minor_radius` (torus).
    pub minor_radius: Option<f32>,
    /// `file` (mesh, bezier).
    pub file: Option<String>,
    /// `builtin` (bezier).
    pub builtin: Option<String>,
    /// `transform`.
    pub transform: Option<RawTransform>,
    /// `material`.
    pub material: Option<NameOr<RawMaterial>>,
}

/// The object form of a material.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMaterial {
    /// `preset`.
    pub preset: Option<String>,
    /// `pa`.
    pub pa: Option<f32>,
    /// `pd`.
    pub pd: Option<f32>,
    /// `ps`.
    pub ps: Option<f32>,
    /// `ior`.
    pub ior: Option<f32>,
    /// `c1`.
    pub c1: Option<f32>,
    /// `c2`.
    pub c2: Option<f32>,
    /// `c3`.
    pub c3: Option<f32>,
    /// `beta`, degrees.
    pub beta: Option<f32>,
    /// `color`.
    pub color: Option<RawVec3>,
    /// `specular_color`.
    pub specular_color: Option<RawVec3>,
    /// `roughness_texture`.
    pub roughness_texture: Option<RawTexture>,
}

/// An object's `transform`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTransform {
    /// `translate`.
    pub translate: Option<RawVec3>,
    /// `rotate`, Euler degrees (x, then y, then z).
    pub rotate: Option<RawVec3>,
    /// `axis`.
    pub axis: Option<RawVec3>,
    /// `angle`, degrees.
    pub angle: Option<f32>,
    /// `scale`.
    pub scale: Option<RawScale>,
}

/// `scale`: one factor or one per axis.
#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "expected a number or [x, y, z]")]
pub enum RawScale {
    /// The same on every axis.
    Uniform(f32),
    /// x, y, z.
    PerAxis(RawVec3),
}

/// A material's `roughness_texture`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTexture {
    /// `pattern`.
    pub pattern: String,
    /// `scale`.
    pub scale: Option<f32>,
    /// `file` (image).
    pub file: Option<String>,
}

/// An entry of `lights`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLight {
    /// `type`.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// `distance` (point).
    pub distance: Option<f32>,
    /// `intensity`.
    pub intensity: Option<f32>,
    /// `color`.
    pub color: Option<RawVec3>,
    /// `keys`.
    pub keys: Vec<RawKey>,
    /// `interpolate`.
    pub interpolate: Option<String>,
}

/// An entry of a light's `keys`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawKey {
    /// `frame`.
    pub frame: f32,
    /// `azimuth`, degrees.
    pub azimuth: Option<f32>,
    /// `elevation`, degrees.
    pub elevation: Option<f32>,
    /// `direction`.
    pub direction: Option<RawVec3>,
}

/// The object form of a `models` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawModel {
    /// `model`.
    pub model: String,
    /// `distribution`.
    pub distribution: Option<String>,
    /// `fresnel`.
    pub fresnel: Option<String>,
}

/// `output`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// `dir`.
    pub dir: Option<String>,
    /// `exr`.
    pub exr: Option<RawExr>,
    /// `png`.
    pub png: Option<bool>,
    /// `exposure`, stops or `"auto"`.
    pub exposure: Option<RawExposure>,
    /// `tonemap`.
    pub tonemap: Option<String>,
    /// `movie`.
    pub movie: Option<bool>,
    /// `movie_per_model`.
    pub movie_per_model: Option<bool>,
    /// `viewer`.
    pub viewer: Option<bool>,
    /// `flip`.
    pub flip: Option<bool>,
}

/// `exposure`: stops or a name (`"auto"`).
#[derive(Debug, PartialEq)]
pub enum RawExposure {
    /// A number of stops.
    Stops(f64),
    /// A string.
    Name(String),
}

/// `samples`: a count or a name (`"adaptive"`).
#[derive(Debug, PartialEq)]
pub enum RawSamples {
    /// A number of samples (negative kept, so that validation names it).
    Count(i64),
    /// A string.
    Name(String),
}

/// `exr`: a precision name or a boolean.
#[derive(Debug, PartialEq)]
pub enum RawExr {
    /// `"half"`, `"float"` or another string.
    Precision(String),
    /// `true` or `false`.
    Flag(bool),
}

/// A value written either as a name (a string) or as an object `T`.
#[derive(Debug)]
pub enum NameOr<T> {
    /// The string form.
    Name(String),
    /// The object form.
    Fields(T),
}

/// Visits a string or a map; the map is handed on as it is, so that the
/// path of an error inside it is still tracked.
struct NameOrVisitor<T>(PhantomData<T>);

impl<'de, T: Deserialize<'de>> Visitor<'de> for NameOrVisitor<T> {
    type Value = NameOr<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a name (string) or an object")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        Ok(NameOr::Name(name.to_owned()))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        T::deserialize(de::value::MapAccessDeserializer::new(map)).map(NameOr::Fields)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for NameOr<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(NameOrVisitor(PhantomData))
    }
}

/// Visits a string or a boolean.
struct ExrVisitor;

impl Visitor<'_> for ExrVisitor {
    type Value = RawExr;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("\"half\", \"float\" or false")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        Ok(RawExr::Precision(name.to_owned()))
    }

    fn visit_bool<E: de::Error>(self, flag: bool) -> Result<Self::Value, E> {
        Ok(RawExr::Flag(flag))
    }
}

impl<'de> Deserialize<'de> for RawExr {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ExrVisitor)
    }
}

/// Visits a number or a string.
struct ExposureVisitor;

impl Visitor<'_> for ExposureVisitor {
    type Value = RawExposure;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number of stops or \"auto\"")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        Ok(RawExposure::Name(name.to_owned()))
    }

    fn visit_f64<E: de::Error>(self, stops: f64) -> Result<Self::Value, E> {
        Ok(RawExposure::Stops(stops))
    }

    fn visit_i64<E: de::Error>(self, stops: i64) -> Result<Self::Value, E> {
        Ok(RawExposure::Stops(stops as f64))
    }

    fn visit_u64<E: de::Error>(self, stops: u64) -> Result<Self::Value, E> {
        Ok(RawExposure::Stops(stops as f64))
    }
}

impl<'de> Deserialize<'de> for RawExposure {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ExposureVisitor)
    }
}

/// Visits an integer or a string.
struct SamplesVisitor;

impl Visitor<'_> for SamplesVisitor {
    type Value = RawSamples;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number of samples or \"adaptive\"")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Self::Value, E> {
        Ok(RawSamples::Name(name.to_owned()))
    }

    fn visit_i64<E: de::Error>(self, count: i64) -> Result<Self::Value, E> {
        Ok(RawSamples::Count(count))
    }

    fn visit_u64<E: de::Error>(self, count: u64) -> Result<Self::Value, E> {
        Ok(RawSamples::Count(i64::try_from(count).unwrap_or(i64::MAX)))
    }
}

impl<'de> Deserialize<'de> for RawSamples {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(SamplesVisitor)
    }
}
