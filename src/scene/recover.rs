//! Reading a timeline on past its structural errors, so that one run reports
//! every unknown key, type error and missing key.
//!
//! serde stops at the first of them. The timeline is therefore read from its
//! JSON value, and each error is recorded and repaired in the value before
//! reading it again, until it reads: an unknown key is removed, a value of
//! the wrong type is removed (or, in an array, replaced by a placeholder),
//! and a missing key is given a placeholder. The placeholders are tried in
//! turn until one has the type the key wants; errors at or below a repaired
//! value are its consequences and are not reported again.
//!
//! Removing an unknown key changes nothing the timeline means, so the
//! semantic checks may then judge the rest. A removed or invented value
//! would be judged in their stead, so a timeline that needed one is
//! [`Recovered::trusted`] `false`.

use super::raw::RawTimeline;
use serde_json::{Value, json};
use serde_path_to_error::Segment;

/// The most structural errors one read reports.
const MAX_ERRORS: usize = 100;
/// The most times the value is read (each read repairs one thing).
const MAX_READS: usize = 1000;

/// One step of a JSON path.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// A structural error: the JSON path as serde_path_to_error writes it (`.`
/// for the root) and serde's message.
#[derive(Debug, PartialEq)]
pub(super) struct Found {
    pub path: String,
    pub message: String,
}

/// What reading on past the errors found.
pub(super) struct Recovered {
    /// The errors, in the order they were met.
    pub errors: Vec<Found>,
    /// The timeline, when it could be read with only unknown keys and
    /// `null`s of optional keys removed (its other values are as written).
    pub trusted: Option<RawTimeline>,
}

/// The placeholders a missing or mistyped value is replaced by, tried in
/// turn: one of them has each type of the raw structs (a number, a string, a
/// bool, a list, an object, a vector, a resolution, a pair of labels).
fn placeholder(index: usize) -> Option<Value> {
    let all = [
        json!(0),
        json!(""),
        json!(false),
        json!([]),
        json!({}),
        json!([0, 0, 0]),
        json!([0, 0]),
        json!(["", ""]),
    ];
    all.into_iter().nth(index)
}

/// Read `value` as a timeline, recording and repairing every structural error.
pub(super) fn recover(mut value: Value) -> Recovered {
    // serde reads a struct from an array too, element by element, which
    // would report `[0]` of what is simply not a timeline.
    if !value.is_object() {
        let found = Found {
            path: ".".into(),
            message: "a timeline is a JSON object: `{\"name\": ..., \"frames\": ..., ...}`".into(),
        };
        return Recovered {
            errors: vec![found],
            trusted: None,
        };
    }
    let mut errors = Vec::new();
    // Values already reported or invented: errors at or below them are
    // their consequences.
    let mut quiet: Vec<Vec<Step>> = Vec::new();
    // Each placeholder's path and the index of the one it holds.
    let mut placeholders: Vec<(Vec<Step>, usize)> = Vec::new();
    let mut repaired = false;
    for _ in 0..MAX_READS {
        let error = match serde_path_to_error::deserialize::<_, RawTimeline>(&value) {
            Ok(timeline) => {
                errors.extend(
                    nulls(&value, &mut Vec::new())
                        .into_iter()
                        .map(|path| Found {
                            path: display(&path),
                            message: "`null` is not a value: leave the key out for its default"
                                .into(),
                        }),
                );
                let trusted = (!repaired).then_some(timeline);
                return Recovered { errors, trusted };
            }
            Err(error) => error,
        };
        if errors.len() >= MAX_ERRORS {
            // Said, so that the list is not taken for every error there is.
            errors.push(Found {
                path: ".".into(),
                message: format!(
                    "and more: a check lists the first {MAX_ERRORS} unknown keys, types \
                     and missing keys; fix these and check again"
                ),
            });
            break;
        }
        let path_text = error.path().to_string();
        let Some(mut path) = steps(error.path()) else {
            errors.push(found(path_text, error.inner()));
            break;
        };
        let message = error.inner().to_string();
        let quoted = message.split('`').nth(1).unwrap_or_default().to_owned();
        let is_quiet =
            |path: &[Step], quiet: &[Vec<Step>]| quiet.iter().any(|q| path.starts_with(q));
        if message.starts_with("unknown field") {
            if path.last() != Some(&Step::Key(quoted.clone())) {
                path.push(Step::Key(quoted));
            }
            if !is_quiet(&path, &quiet) {
                errors.push(found(path_text, error.inner()));
            }
            remove(&mut value, &path);
        } else if message.starts_with("missing field") {
            path.push(Step::Key(quoted));
            if !is_quiet(&path, &quiet) {
                errors.push(found(path_text, error.inner()));
                quiet.push(path.clone());
            }
            repaired = true;
            if !fill(&mut value, &mut placeholders, path, 0) {
                break;
            }
        } else {
            repaired = true;
            if let Some(held) = placeholders
                .iter()
                .find(|(p, _)| *p == path)
                .map(|(_, i)| *i)
            {
                // The placeholder has the wrong type: try the next one.
                if !fill(&mut value, &mut placeholders, path, held + 1) {
                    break;
                }
                continue;
            }
            if !is_quiet(&path, &quiet) {
                errors.push(found(path_text, error.inner()));
                quiet.push(path.clone());
            }
            if !remove(&mut value, &path) && !fill(&mut value, &mut placeholders, path, 0) {
                break;
            }
        }
    }
    Recovered {
        errors,
        trusted: None,
    }
}

fn found(path: String, error: &serde_json::Error) -> Found {
    Found {
        path,
        message: error.to_string(),
    }
}

/// The path's steps, or None if one of them is not a key or an index.
fn steps(path: &serde_path_to_error::Path) -> Option<Vec<Step>> {
    path.iter()
        .map(|segment| match segment {
            Segment::Map { key } => Some(Step::Key(key.clone())),
            Segment::Seq { index } => Some(Step::Index(*index)),
            _ => None,
        })
        .collect()
}

/// A path as serde_path_to_error writes it: `.` for the root, else
/// `objects[0].material`.
fn display(path: &[Step]) -> String {
    let mut text = String::new();
    for step in path {
        match step {
            Step::Key(key) if text.is_empty() => text.push_str(key),
            Step::Key(key) => text.push_str(&format!(".{key}")),
            Step::Index(index) => text.push_str(&format!("[{index}]")),
        }
    }
    if text.is_empty() { ".".into() } else { text }
}

/// The value at `path`.
fn at<'v>(value: &'v mut Value, path: &[Step]) -> Option<&'v mut Value> {
    path.iter().try_fold(value, |value, step| match step {
        Step::Key(key) => value.get_mut(key.as_str()),
        Step::Index(index) => value.get_mut(*index),
    })
}

/// Remove the key at `path` from its object; false if `path` is not a key
/// of an object.
fn remove(value: &mut Value, path: &[Step]) -> bool {
    let Some((Step::Key(key), parent)) = path.split_last() else {
        return false;
    };
    at(value, parent)
        .and_then(Value::as_object_mut)
        .is_some_and(|object| object.remove(key).is_some())
}

/// Put placeholder `index` at `path` (a key of an object, whether there or
/// not, an element of an array, or the root), forgetting the placeholders
/// below it; false once every placeholder was tried or the path is gone.
fn fill(
    value: &mut Value,
    placeholders: &mut Vec<(Vec<Step>, usize)>,
    path: Vec<Step>,
    index: usize,
) -> bool {
    let Some(new) = placeholder(index) else {
        return false;
    };
    let slot = match path.split_last() {
        None => Some(value),
        Some((Step::Key(key), parent)) => at(value, parent)
            .and_then(Value::as_object_mut)
            .map(|object| object.entry(key.clone()).or_insert(Value::Null)),
        Some((Step::Index(_), _)) => at(value, &path),
    };
    let Some(slot) = slot else {
        return false;
    };
    *slot = new;
    placeholders.retain(|(p, _)| !p.starts_with(&path));
    placeholders.push((path, index));
    true
}

/// The paths of the `null`s in `value` (at `path`). A timeline gives a key
/// or leaves it out, so that `"fps": null` cannot silently mean the
/// default; only a variant's `override`, a merge patch (RFC 7386), uses
/// `null`, to remove a key.
fn nulls(value: &Value, path: &mut Vec<Step>) -> Vec<Vec<Step>> {
    let mut found = Vec::new();
    let mut visit = |step: Step, item: &Value, path: &mut Vec<Step>| {
        path.push(step);
        found.extend(nulls(item, path));
        path.pop();
    };
    match value {
        Value::Null => return vec![path.clone()],
        Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                visit(Step::Index(index), item, path);
            }
        }
        Value::Object(map) => {
            let in_variant =
                matches!(path.as_slice(), [Step::Key(k), Step::Index(_)] if k == "variants");
            for (key, item) in map
                .iter()
                .filter(|(key, _)| !(in_variant && *key == "override"))
            {
                visit(Step::Key(key.clone()), item, path);
            }
        }
        _ => {}
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paths(json: &str) -> (Vec<String>, bool) {
        let recovered = recover(serde_json::from_str(json).unwrap());
        let paths = recovered.errors.into_iter().map(|f| f.path).collect();
        (paths, recovered.trusted.is_some())
    }

    const LIGHTS: &str = r#""lights": [{"keys": [{"frame": 1, "azimuth": 0}]}]"#;

    /// 150 unknown keys listed 100 and said nothing of the other 50.
    #[test]
    fn past_the_most_errors_a_check_says_there_are_more() {
        let object = r#""objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}]"#;
        let timeline = |keys: &[String]| {
            format!(
                r#"{{"name": "t", "frames": 1, {LIGHTS}, {object}, {}}}"#,
                keys.join(", ")
            )
        };
        let keys: Vec<String> = (0..150).map(|i| format!(r#""junk{i}": 1"#)).collect();
        let recovered = recover(serde_json::from_str(&timeline(&keys)).unwrap());
        assert_eq!(recovered.errors.len(), MAX_ERRORS + 1);
        let last = recovered.errors.last().unwrap();
        assert!(last.message.starts_with("and more"), "{}", last.message);
        let (found, _) = paths(&timeline(&keys[..MAX_ERRORS]));
        assert_eq!(
            found.len(),
            MAX_ERRORS,
            "exactly the most: all, and no more said"
        );
    }

    #[test]
    fn unknown_keys_are_all_found_and_the_rest_is_trusted() {
        let json = format!(
            r#"{{"name": "t", "frames": 1, "resoluton": [8, 8], {LIGHTS},
               "objects": [{{"type": "sphere", "centre": [0, 0, 0], "radius": 1, "matrial": "mgo"}}]}}"#
        );
        let (mut found, trusted) = paths(&json);
        found.sort();
        assert_eq!(
            found,
            ["objects[0].centre", "objects[0].matrial", "resoluton"]
        );
        assert!(trusted);
    }

    #[test]
    fn type_errors_and_missing_keys_are_all_found_once() {
        let json = r#"{"name": "t", "frames": "ten", "fps": "fast",
            "lights": [{"keys": [{"azimuth": 0}, {"frame": 2, "direction": [0, "up", 1]}]}],
            "objects": [{"type": "sphere", "radius": [1], "transform": {"scale": "big"}}]}"#;
        let (mut found, trusted) = paths(json);
        found.sort();
        assert_eq!(
            found,
            [
                "fps",
                "frames",
                "lights[0].keys[0]",
                "lights[0].keys[1].direction[1]",
                "objects[0].radius",
                "objects[0].transform.scale"
            ]
        );
        assert!(!trusted);
    }

    #[test]
    fn a_timeline_that_is_not_an_object_is_one_error() {
        let (found, trusted) = paths("[1, 2]");
        assert_eq!((found, trusted), (vec![".".to_owned()], false));
    }

    #[test]
    fn nulls_are_found_except_in_a_variants_override() {
        let json = format!(
            r#"{{"name": "t", "frames": 1, "fps": null, {LIGHTS}, "seed": null,
               "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
               "variants": [{{"name": "v", "override": {{"ambient": null}}}}]}}"#
        );
        let (mut found, trusted) = paths(&json);
        found.sort();
        assert_eq!((found, trusted), (vec!["fps".into(), "seed".into()], true));
    }
}
