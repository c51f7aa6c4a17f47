//! Reading a timeline: text → [`RawTimeline`] (syntax and type errors, with
//! the JSON path) → [`Scene`] (semantic errors, see `validate.rs`).

use super::error::TimelineError;
use super::raw::RawTimeline;
use super::{Scene, recover, validate, variants};
use crate::input::{self, ReadError};
use serde_json::Value;
use std::path::Path;

/// Read, parse and validate the timeline at `path` (`-`: the standard input).
pub fn load(path: &Path) -> Result<Scene, TimelineError> {
    let json = input::read_text_or_stdin(path, input::TIMELINE_LIMIT, "a timeline").map_err(
        |e| match e {
            ReadError::Io { path, source } => TimelineError::Io { path, source },
            refused => TimelineError::Refused(refused),
        },
    )?;
    let origin = match path.file_name() {
        _ if input::is_stdin(path) => "the standard input".to_owned(),
        Some(name) => name.to_string_lossy().into_owned(),
        None => path.display().to_string(),
    };
    // Files the timeline names are relative to its directory; to the
    // working directory for the standard input.
    let dir = match path.parent() {
        _ if input::is_stdin(path) => Path::new(""),
        Some(dir) => dir,
        None => Path::new(""),
    };
    Ok(parse(&json, &origin)?.with_base_dir(dir))
}

/// Parse and validate a timeline; `origin` (a file name) prefixes the
/// messages. Its variants are merged into it and validated each in turn.
///
/// Every structural error (unknown key, type error, missing key) is
/// reported at once, and with them the semantic errors when the structural
/// ones were only unknown keys (see `recover.rs`).
pub fn parse(json: &str, origin: &str) -> Result<Scene, TimelineError> {
    let json = without_bom(json);
    let (raw, mut errors) = read(json, origin)?;
    match validate::validate(&raw, origin) {
        Ok(scene) => match TimelineError::from_list(errors) {
            None => variants::expand(json, &raw, scene, origin),
            Some(error) => Err(error),
        },
        Err(semantic) if errors.is_empty() => Err(semantic),
        Err(semantic) => {
            errors.extend(semantic.into_errors());
            Err(TimelineError::Many(errors))
        }
    }
}

/// Parse a timeline without validating it.
pub fn parse_raw(json: &str, origin: &str) -> Result<RawTimeline, TimelineError> {
    let (raw, errors) = read(without_bom(json), origin)?;
    TimelineError::from_list(errors).map_or(Ok(raw), Err)
}

/// The raw timeline, with the structural errors it was read past (only
/// unknown keys and `null`s of optional keys, which leave the rest as
/// written); any other structural error is returned, with all the others, as
/// the error.
fn read(json: &str, origin: &str) -> Result<(RawTimeline, Vec<TimelineError>), TimelineError> {
    // The direct read is the fast path, and the only one that sees a key
    // given twice (a JSON value keeps the last).
    let mut deserializer = serde_json::Deserializer::from_str(json);
    let direct: Result<RawTimeline, _> = serde_path_to_error::deserialize(&mut deserializer);
    let first = match direct {
        Ok(raw) => {
            deserializer
                .end()
                .map_err(|e| syntax_error(&e, json, origin))?;
            Ok(raw)
        }
        Err(error) if !error.inner().is_data() => {
            return Err(syntax_error(error.inner(), json, origin));
        }
        Err(error) => Err(convert(error, origin)),
    };
    let value: Value = match serde_json::from_str(json) {
        Ok(value) => value,
        // Nested past serde_json's depth limit, where the direct read
        // already found the first error.
        Err(_) if first.is_err() => return first.map(|raw| (raw, Vec::new())),
        Err(error) => return Err(syntax_error(&error, json, origin)),
    };
    let first = match first {
        Ok(raw) if !has_null(&value) => return Ok((raw, Vec::new())),
        other => other,
    };
    let duplicate = first
        .err()
        .filter(|e| matches!(e, TimelineError::Invalid { message, .. } if message.ends_with("is given twice")));
    let recovered = recover::recover(value);
    let errors: Vec<TimelineError> = (duplicate.into_iter())
        .chain(recovered.errors.into_iter().map(|found| {
            let (path, message) = explain(&found.path, found.message);
            TimelineError::Invalid {
                origin: origin.to_owned(),
                path,
                message,
            }
        }))
        .collect();
    match recovered.trusted {
        Some(raw) => Ok((raw, errors)),
        None => Err(
            TimelineError::from_list(errors).unwrap_or_else(|| TimelineError::Invalid {
                origin: origin.to_owned(),
                path: ".".into(),
                message: "cannot be read as a timeline".into(),
            }),
        ),
    }
}

/// `json` without a UTF-8 byte order mark, which some Windows editors
/// write at the start of a file.
fn without_bom(json: &str) -> &str {
    json.strip_prefix('\u{feff}').unwrap_or(json)
}

/// Whether `value` holds a `null` anywhere.
fn has_null(value: &Value) -> bool {
    match value {
        Value::Null => true,
        Value::Array(items) => items.iter().any(has_null),
        Value::Object(map) => map.values().any(has_null),
        _ => false,
    }
}

/// A serde data error as a type error (with the JSON path).
fn convert(error: serde_path_to_error::Error<serde_json::Error>, origin: &str) -> TimelineError {
    let path = error.path().to_string();
    let (path, message) = explain(&path, message_of(&error.into_inner()));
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
