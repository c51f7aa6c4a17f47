//! Reading a timeline: text → [`RawTimeline`] (syntax and type errors, with
//! the JSON path) → [`Scene`] (semantic errors, see `validate.rs`).

use super::error::TimelineError;
use super::raw::RawTimeline;
use super::{Scene, validate, variants};
use crate::input::{self, ReadError};
use serde_json::Value;
use std::path::Path;

/// Read, parse and validate the timeline at `path`.
pub fn load(path: &Path) -> Result<Scene, TimelineError> {
    let json =
        input::read_text(path, input::TIMELINE_LIMIT, "a timeline").map_err(|e| match e {
            ReadError::Io { path, source } => TimelineError::Io { path, source },
            refused => TimelineError::Refused(refused),
        })?;
    let origin = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let dir = path.parent().unwrap_or(Path::new(""));
    Ok(parse(&json, &origin)?.with_base_dir(dir))
}

/// Parse and validate a timeline; `origin` (a file name) prefixes the
/// messages. Its variants are merged into it and validated each in turn.
pub fn parse(json: &str, origin: &str) -> Result<Scene, TimelineError> {
    let raw = parse_raw(json, origin)?;
    let scene = validate::validate(&raw, origin)?;
    variants::expand(json, &raw, scene, origin)
}

/// Parse a timeline without validating it.
pub fn parse_raw(json: &str, origin: &str) -> Result<RawTimeline, TimelineError> {
    let mut deserializer = serde_json::Deserializer::from_str(json);
    let raw: RawTimeline = serde_path_to_error::deserialize(&mut deserializer)
        .map_err(|e| convert(e, json, origin))?;
    deserializer
        .end()
        .map_err(|e| syntax_error(&e, json, origin))?;
    let value: Value = serde_json::from_str(json).map_err(|e| syntax_error(&e, json, origin))?;
    if let Some(path) = first_null(&value, "") {
        return Err(TimelineError::Invalid {
            origin: origin.to_owned(),
            path,
            message: "`null` is not a value: leave the key out for its default".into(),
        });
    }
    Ok(raw)
}

/// The path of the first `null` in `value` (at `path`). A timeline gives a
/// key or leaves it out, so that `"fps": null` cannot silently mean the
/// default; only a variant's `override`, a merge patch (RFC 7386), uses
/// `null`, to remove a key.
fn first_null(value: &Value, path: &str) -> Option<String> {
    let join = |key: &str| match path {
        "" => key.to_owned(),
        _ => format!("{path}.{key}"),
    };
    match value {
        Value::Null => Some(path.to_owned()),
        Value::Array(items) => (items.iter().enumerate())
            .find_map(|(index, item)| first_null(item, &format!("{path}[{index}]"))),
        Value::Object(map) => (map.iter())
            .filter(|(key, _)| !(key.as_str() == "override" && path.starts_with("variants[")))
            .find_map(|(key, item)| first_null(item, &join(key))),
        _ => None,
    }
}

/// A serde error as a syntax error (with line and column) or as a type error
/// (with the JSON path).
fn convert(
    error: serde_path_to_error::Error<serde_json::Error>,
    json: &str,
    origin: &str,
) -> TimelineError {
    let path = error.path().to_string();
    let inner = error.into_inner();
    if !inner.is_data() {
        return syntax_error(&inner, json, origin);
    }
    let (path, message) = explain(&path, message_of(&inner));
    TimelineError::Invalid {
        origin: origin.to_owned(),
        path,
        message,
    }
}

fn syntax_error(error: &serde_json::Error, json: &str, origin: &str) -> TimelineError {
    let line = error.line();
    TimelineError::Syntax {
        origin: origin.to_owned(),
        line,
        column: error.column(),
        message: message_of(error),
        line_text: json
            .lines()
            .nth(line.saturating_sub(1))
            .unwrap_or("")
            .to_owned(),
    }
}

/// serde_json's message without its " at line L column C" suffix.
fn message_of(error: &serde_json::Error) -> String {
    let text = error.to_string();
    let suffix = format!(" at line {} column {}", error.line(), error.column());
    text.strip_suffix(&suffix).unwrap_or(&text).to_owned()
}

/// The words between backticks in serde's messages.
fn quoted(message: &str) -> Vec<&str> {
    message.split('`').skip(1).step_by(2).collect()
}

/// Missing and unknown keys: the key joins the path (serde_path_to_error
/// already ends an unknown key's path with it), and an unknown key gets the
/// nearest valid key as a hint.
fn explain(path: &str, message: String) -> (String, String) {
    let join = |key: &str| match path {
        "." | "" => key.to_owned(),
        _ if path == key || path.ends_with(&format!(".{key}")) => path.to_owned(),
        _ => format!("{path}.{key}"),
    };
    let words = quoted(&message);
    match words.split_first() {
        Some((key, _)) if message.starts_with("missing field") => {
            (join(key), format!("missing key `{key}`: it is required"))
        }
        Some((key, _)) if message.starts_with("duplicate field") => {
            (join(key), format!("`{key}` is given twice"))
        }
        Some((key, valid)) if message.starts_with("unknown field") => {
            let hint = nearest(key, valid)
                .map(|near| format!("; did you mean `{near}`?"))
                .unwrap_or_default();
            let list = valid.join(", ");
            (
                join(key),
                format!("unknown key `{key}`{hint} (valid keys: {list})"),
            )
        }
        _ => (path.to_owned(), message),
    }
}

/// The candidate within a few edits of `word`, if one is.
pub(crate) fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1) + 1;
    candidates
        .iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), *c))
        .filter(|(distance, _)| *distance <= limit)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_finds_close_names_only() {
        let keys = ["frame", "azimuth", "elevation", "direction"];
        assert_eq!(nearest("azimut", &keys), Some("azimuth"));
        assert_eq!(nearest("elevaton", &keys), Some("elevation"));
        assert_eq!(nearest("color", &keys), None);
    }

    #[test]
    fn explain_joins_missing_and_unknown_keys_to_the_path() {
        let (path, message) = explain(".", "missing field `frames`".into());
        assert_eq!(
            (path.as_str(), message.as_str()),
            ("frames", "missing key `frames`: it is required")
        );
        let unknown = "unknown field `raduis`, expected one of `type`, `radius`".to_owned();
        let (path, message) = explain("objects[0].raduis", unknown);
        assert_eq!(path, "objects[0].raduis");
        assert!(message.contains("did you mean `radius`?"), "{message}");
    }

    #[test]
    fn trailing_text_is_a_syntax_error() {
        let json = r#"{"name": "t", "frames": 1, "objects": [], "lights": []} x"#;
        let error = parse_raw(json, "t.json").unwrap_err();
        assert!(
            matches!(error, TimelineError::Syntax { line: 1, .. }),
            "{error}"
        );
    }
}
