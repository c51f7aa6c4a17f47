//! Why a timeline could not be loaded.

use std::fmt;
use std::path::PathBuf;

/// A timeline that could not be read, parsed or validated.
#[derive(Debug)]
#[non_exhaustive]
pub enum TimelineError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a regular file, or is too large (see [`crate::input`]).
    Refused(crate::input::ReadError),
    /// The text is not JSON.
    Syntax {
        /// The file name (or what the text came from).
        origin: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error (0: before the line's first character).
        column: usize,
        /// What is wrong.
        message: String,
        /// The text of the offending line.
        line_text: String,
    },
    /// A value is missing, of the wrong type, out of range or in conflict.
    Invalid {
        /// The file name (or what the text came from).
        origin: String,
        /// The JSON path of the value, like `lights[0].keys[3].azimuth`.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// Several errors: the unknown keys, type errors and missing keys (each
    /// object's keys in alphabetical order), then the semantic errors in the
    /// order of the timeline.
    Many(Vec<TimelineError>),
}

impl TimelineError {
    /// The errors, flattened: one for a single error, each of [`TimelineError::Many`].
    pub fn errors(&self) -> Vec<&TimelineError> {
        match self {
            TimelineError::Many(errors) => errors.iter().flat_map(|e| e.errors()).collect(),
            single => vec![single],
        }
    }

    /// The errors, flattened and owned: one for a single error, each of
    /// [`TimelineError::Many`].
    pub fn into_errors(self) -> Vec<TimelineError> {
        match self {
            TimelineError::Many(errors) => errors
                .into_iter()
                .flat_map(TimelineError::into_errors)
                .collect(),
            single => vec![single],
        }
    }

    /// The JSON path of the first [`TimelineError::Invalid`] error, if any.
    pub fn path(&self) -> Option<&str> {
        self.errors().into_iter().find_map(|e| match e {
            TimelineError::Invalid { path, .. } => Some(path.as_str()),
            _ => None,
        })
    }

    /// One error from several: none, one as it is, or [`TimelineError::Many`].
    pub fn from_list(mut errors: Vec<TimelineError>) -> Option<TimelineError> {
        match errors.len() {
            0 => None,
            1 => errors.pop(),
            _ => Some(TimelineError::Many(errors)),
        }
    }
}

/// The offending line, and a caret under `column` (tabs kept so it lines up).
fn write_caret(f: &mut fmt::Formatter<'_>, line_text: &str, column: usize) -> fmt::Result {
    let pad: String = line_text
        .chars()
        .take(column.saturating_sub(1))
        .map(|c| if c == '\t' { '\t' } else { ' ' })
        .collect();
    write!(f, "\n{line_text}\n{pad}^")
}

impl fmt::Display for TimelineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimelineError::Io { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            TimelineError::Refused(error) => write!(f, "{error}"),
            TimelineError::Syntax {
                origin,
                line,
                column,
                message,
                line_text,
            } => {
                write!(f, "{origin}:{line}:{column}: {message}")?;
                if line_text.is_empty() {
                    return Ok(());
                }
                write_caret(f, line_text, *column)
            }
            TimelineError::Invalid {
                origin,
                path,
                message,
            } => write!(f, "{origin}: {path}: {message}"),
            TimelineError::Many(errors) => {
                write!(f, "{} errors:", errors.len())?;
                errors.iter().try_for_each(|e| write!(f, "\n{e}"))
            }
        }
    }
}

impl std::error::Error for TimelineError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TimelineError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_caret_keeps_tabs_and_sits_under_the_column() {
        let error = TimelineError::Syntax {
            origin: "t.json".into(),
            line: 3,
            column: 5,
            message: "expected value".into(),
            line_text: "\t\tab,".into(),
        };
        assert_eq!(
            error.to_string(),
            "t.json:3:5: expected value\n\t\tab,\n\t\t  ^"
        );
    }

    #[test]
    fn many_lists_each_error() {
        let invalid = |path: &str| TimelineError::Invalid {
            origin: "t.json".into(),
            path: path.into(),
            message: "bad".into(),
        };
        let many = TimelineError::from_list(vec![invalid("fps"), invalid("frames")]).unwrap();
        assert_eq!(
            many.to_string(),
            "2 errors:\nt.json: fps: bad\nt.json: frames: bad"
        );
        assert_eq!(many.path(), Some("fps"));
        assert!(TimelineError::from_list(Vec::new()).is_none());
    }
}
