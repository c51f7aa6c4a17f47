//! Variants of a timeline and the comparison grid (see the `Variants` and
//! `Compare` sections of the format in [`super::raw`]).
//!
//! A variant is a JSON merge patch (RFC 7386) of the timeline: it is merged
//! into the timeline's JSON (without its `variants` and `compare`) and the
//! result is validated as a whole, so an override is checked exactly like
//! the key it replaces, and its errors carry the JSON path in the merged
//! timeline and the variant's name in their origin.

use super::error::TimelineError;
use super::raw::{RawTimeline, RawVariant};
use super::validate::checker::Checker;
use super::{Scene, load};
use crate::brdf::ModelSpec;
use serde_json::{Map, Value};

/// The keys every variant shares with the timeline: a variant may not
/// override them (the grid needs one size, one frame count and one set of
/// models; the files go to one place).
pub const SHARED_KEYS: [&str; 8] = [
    "name",
    "frames",
    "fps",
    "resolution",
    "models",
    "output",
    "variants",
    "compare",
];

/// The most frames a contact sheet row may have.
pub const MAX_CONTACT_FRAMES: u32 = 64;

/// A named variant of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// The label, as written.
    pub name: String,
    /// The scene with the override merged in (no variants of its own).
    pub scene: Scene,
}

impl Variant {
    /// The variant's folder name: its name made safe for a path (`slug`).
    pub fn slug(&self) -> String {
        slug(&self.name)
    }
}

/// What the rows of the comparison grid are (the columns are the other).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CompareRows {
    /// One row per variant, one column per model.
    #[default]
    Variants,
    /// One row per model, one column per variant.
    Models,
}

impl CompareRows {
    /// The timeline's name (`compare.rows`).
    pub fn name(self) -> &'static str {
        match self {
            CompareRows::Variants => "variants",
            CompareRows::Models => "models",
        }
    }
}

/// The difference |a − b| of two models, shown in false colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Index of model a in the scene's models.
    pub a: usize,
    /// Index of model b.
    pub b: usize,
    /// The linear difference at the top of the colour map.
    pub scale: f32,
}

/// The comparison grid.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Compare {
    /// What the rows are.
    pub rows: CompareRows,
    /// The difference column (or row), if any.
    pub difference: Option<Difference>,
    /// Frames per row of the contact sheet (0: no contact sheet).
    pub contact_frames: u32,
    /// Draw the lobe of the current incidence as an inset.
    pub lobe_inset: bool,
}

/// A variant's name as a folder name: lower case ASCII letters and digits,
/// every other run of characters one `-`, none at either end.
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    for ch in name.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_owned()
}

/// RFC 7386 merge patch: `patch` merged into `target`.
pub fn merge_patch(target: &mut Value, patch: &Value) {
    let Value::Object(patch) = patch else {
        *target = patch.clone();
        return;
    };
    if !target.is_object() {
        *target = Value::Object(Map::new());
    }
    if let Value::Object(target) = target {
        for (key, value) in patch {
            if value.is_null() {
                target.remove(key);
            } else {
                merge_patch(target.entry(key.clone()).or_insert(Value::Null), value);
            }
        }
    }
}

/// The merge patch that turns `base` into `target` (for objects; any other
/// pair of values, the target itself): `merge_patch(base, diff(base, target))`
/// is `target` whenever `target` has no `null` values.
pub fn diff(base: &Value, target: &Value) -> Value {
    let (Value::Object(base), Value::Object(target)) = (base, target) else {
        return target.clone();
    };
    let mut patch = Map::new();
    for (key, value) in target {
        match base.get(key) {
            Some(old) if old == value => {}
            Some(old) => {
                patch.insert(key.clone(), diff(old, value));
            }
            None => {
                patch.insert(key.clone(), value.clone());
            }
        }
    }
    for key in base.keys().filter(|k| !target.contains_key(*k)) {
        patch.insert(key.clone(), Value::Null);
    }
    Value::Object(patch)
}

/// The `compare` object validated against the models (None when the
/// timeline has neither `compare` nor `variants`).
pub(super) fn compare(c: &mut Checker, raw: &RawTimeline, models: &[ModelSpec]) -> Option<Compare> {
    if raw.compare.is_none() && raw.variants.is_none() {
        return None;
    }
    let fallback = Default::default();
    let spec = raw.compare.as_ref().unwrap_or(&fallback);
    let rows = match spec.rows.as_deref() {
        None => CompareRows::Variants,
        Some(name) => {
            let valid = [CompareRows::Variants, CompareRows::Models];
            let names = valid.map(CompareRows::name);
            let parse = |n: &str| valid.into_iter().find(|r| r.name() == n);
            c.named("compare.rows", name, "grid axis", &names, parse)
                .unwrap_or_default()
        }
    };
    let scale = c.number(
        "compare.difference_scale",
        spec.difference_scale,
        1.0,
        |v| v > 0.0,
        "> 0",
    );
    let labels: Vec<String> = models.iter().map(ModelSpec::label).collect();
    let names: Vec<&str> = labels.iter().map(String::as_str).collect();
    let difference = spec.difference.as_ref().and_then(|[a, b]| {
        let index = |label: &str| labels.iter().position(|l| l == label);
        let a = c.named("compare.difference[0]", a, "model label", &names, index);
        let b = c.named("compare.difference[1]", b, "model label", &names, index);
        match (a, b) {
            (Some(a), Some(b)) if a == b => {
                let message = "the two models are the same: their difference is 0 everywhere";
                c.fail("compare.difference", message);
                None
            }
            (Some(a), Some(b)) => Some(Difference { a, b, scale }),
            _ => None,
        }
    });
    let contact_frames = spec.contact_frames.unwrap_or(6);
    if contact_frames > MAX_CONTACT_FRAMES {
        c.fail(
            "compare.contact_frames",
            format!("{contact_frames} is out of range: it must be in 0..={MAX_CONTACT_FRAMES}"),
        );
    }
    Some(Compare {
        rows,
        difference,
        contact_frames: contact_frames.min(MAX_CONTACT_FRAMES),
        lobe_inset: spec.lobe_inset.unwrap_or(false),
    })
}

/// `scene` with the variants of `raw` (whose text is `json`) merged in and
/// validated; every variant's errors are reported, named by variant.
pub(super) fn expand(
    json: &str,
    raw: &RawTimeline,
    scene: Scene,
    origin: &str,
) -> Result<Scene, TimelineError> {
    let Some(entries) = &raw.variants else {
        return Ok(scene);
    };
    let mut base: Value = serde_json::from_str(json).map_err(|e| TimelineError::Invalid {
        origin: origin.to_owned(),
        path: String::new(),
        message: e.to_string(),
    })?;
    if let Value::Object(map) = &mut base {
        map.remove("variants");
        map.remove("compare");
    }
    let mut c = Checker::new(origin);
    if entries.is_empty() {
        c.fail(
            "variants",
            "must list at least one variant (or be left out)",
        );
    }
    let mut slugs: Vec<String> = Vec::new();
    let mut errors = Vec::new();
    let mut variants = Vec::new();
    for (index, entry) in entries.iter().enumerate() {
        let path = format!("variants[{index}]");
        let slug = slug(&entry.name);
        if slug.is_empty() {
            // "ß" or "漢" are letters, but folder names keep ASCII only.
            let message = format!(
                "`{}` has no ASCII letter or digit (a-z, 0-9) to name its folder",
                entry.name
            );
            c.fail(&format!("{path}.name"), message);
        } else if slug.len() > super::validate::MAX_NAME_BYTES {
            let message = format!(
                "its folder name is {} characters long, at most {} (it becomes file names)",
                slug.len(),
                super::validate::MAX_NAME_BYTES
            );
            c.fail(&format!("{path}.name"), message);
        } else if let Some(first) = slugs.iter().position(|s| *s == slug) {
            let message = format!(
                "`{}` names the same folder `{slug}` as variants[{first}]",
                entry.name
            );
            c.fail(&format!("{path}.name"), message);
        }
        slugs.push(slug);
        if !check_patch(&mut c, &path, &entry.patch) {
            continue;
        }
        let mut merged = base.clone();
        merge_patch(&mut merged, &entry.patch);
        let origin = format!("{origin}, variant \"{}\" ({path})", entry.name);
        match load::parse(&merged.to_string(), &origin) {
            Ok(scene) => variants.push(Variant {
                name: entry.name.clone(),
                scene,
            }),
            Err(error) => errors.push(error),
        }
    }
    if scene.output.movie_per_model {
        movie_names_differ(&mut c, entries, &variants);
    }
    if let Err(error) = c.finish(()) {
        errors.insert(0, error);
    }
    match TimelineError::from_list(errors) {
        Some(error) => Err(error),
        None => Ok(Scene { variants, ..scene }),
    }
}

/// With `movie_per_model`, each variant's model is a movie named
/// `NAME-SLUG-LABEL`: two pairs that join to one name (variant `x` with
/// `blinn-phong`, variant `x blinn` with `phong`) would write one file, and
/// the other movie would be lost. The later variant's name is the error.
fn movie_names_differ(c: &mut Checker, entries: &[RawVariant], variants: &[Variant]) {
    let mut names: Vec<(String, usize, String)> = Vec::new();
    for variant in variants {
        let Some(index) = entries.iter().position(|e| e.name == variant.name) else {
            continue;
        };
        for model in &variant.scene.models {
            let (label, name) = (
                model.label(),
                format!("{}-{}", variant.slug(), model.label()),
            );
            if let Some((_, first, other)) = names.iter().find(|(n, _, _)| *n == name) {
                let message = format!(
                    "its movie of `{label}` and variants[{first}]'s of `{other}` would both be \
                     `…-{name}.mp4` (`movie_per_model`): rename one of the variants"
                );
                c.fail(&format!("variants[{index}].name"), message);
                return;
            }
            names.push((name, index, label));
        }
    }
}

/// Whether a variant's override is an object that leaves the shared keys alone.
fn check_patch(c: &mut Checker, path: &str, patch: &Value) -> bool {
    let Value::Object(map) = patch else {
        c.fail(
            &format!("{path}.override"),
            "must be an object (a merge patch of the timeline)",
        );
        return false;
    };
    let mut ok = true;
    for key in SHARED_KEYS.iter().filter(|k| map.contains_key(**k)) {
        let message = format!("a variant cannot change `{key}`: every variant shares it");
        c.fail(&format!("{path}.override.{key}"), message);
        ok = false;
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn merge_patch_follows_rfc_7386() {
        // The examples of RFC 7386, section 3.
        let cases = [
            (json!({"a": "b"}), json!({"a": "c"}), json!({"a": "c"})),
            (
                json!({"a": "b"}),
                json!({"b": "c"}),
                json!({"a": "b", "b": "c"}),
            ),
            (json!({"a": "b"}), json!({"a": null}), json!({})),
            (json!({"a": ["b"]}), json!({"a": "c"}), json!({"a": "c"})),
            (json!({"a": "c"}), json!({"a": ["b"]}), json!({"a": ["b"]})),
            (
                json!({"a": {"b": "c"}}),
                json!({"a": {"b": "d", "c": null}}),
                json!({"a": {"b": "d"}}),
            ),
            (
                json!({"a": [{"b": "c"}]}),
                json!({"a": [1]}),
                json!({"a": [1]}),
            ),
            (json!(["a", "b"]), json!(["c", "d"]), json!(["c", "d"])),
            (json!({"a": "b"}), json!(["c"]), json!(["c"])),
            (
                json!({"e": null}),
                json!({"a": 1}),
                json!({"e": null, "a": 1}),
            ),
            (
                json!([1, 2]),
                json!({"a": "b", "c": null}),
                json!({"a": "b"}),
            ),
            (
                json!({}),
                json!({"a": {"bb": {"ccc": null}}}),
                json!({"a": {"bb": {}}}),
            ),
        ];
        for (target, patch, expected) in cases {
            let mut merged = target.clone();
            merge_patch(&mut merged, &patch);
            assert_eq!(merged, expected, "{target} + {patch}");
        }
    }

    #[test]
    fn diff_is_the_inverse_of_merge() {
        let base = json!({"a": 1, "b": {"c": [1, 2], "d": "x"}, "e": true});
        let target = json!({"a": 1, "b": {"c": [3], "d": "x", "f": 2}});
        let patch = diff(&base, &target);
        assert_eq!(patch, json!({"b": {"c": [3], "f": 2}, "e": null}));
        let mut merged = base.clone();
        merge_patch(&mut merged, &patch);
        assert_eq!(merged, target);
    }

    /// Variant `x` with `blinn-phong` and variant `x blinn` with `phong`
    /// both made `t-x-blinn-phong.mp4`, and one movie was lost.
    #[test]
    fn movies_per_model_that_share_a_name_are_refused() {
        let timeline = |per_model: bool| {
            format!(
                r#"{{"name": "t", "frames": 2, "models": ["phong", "blinn-phong"],
                "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
                "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}]}}],
                "variants": [{{"name": "x", "override": {{}}}}, {{"name": "x blinn", "override": {{"ambient": 0.5}}}}],
                "output": {{"movie_per_model": {per_model}}}}}"#
            )
        };
        let error = load::parse(&timeline(true), "t.json")
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("variants[1].name") && error.contains("x-blinn-phong"),
            "{error}"
        );
        assert!(load::parse(&timeline(false), "t.json").is_ok());
    }

    /// "漢字" was refused as having "no letter or digit", which it has.
    #[test]
    fn a_name_without_ascii_says_so() {
        let json = r#"{"name": "t", "frames": 1,
            "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}],
            "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}],
            "variants": [{"name": "漢字", "override": {}}]}"#;
        let error = load::parse(json, "t.json").unwrap_err().to_string();
        assert!(
            error.contains("variants[0].name") && error.contains("no ASCII letter"),
            "{error}"
        );
    }

    #[test]
    fn slugs_are_folder_names() {
        assert_eq!(slug("edge lit"), "edge-lit");
        assert_eq!(slug("  Front-Lit (10°) "), "front-lit-10");
        assert_eq!(slug("°°"), "");
    }
}
