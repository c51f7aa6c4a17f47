//! Collects semantic errors with their JSON paths, and the checks every part
//! of a timeline shares (finite numbers, ranges, names from a list).

use super::super::error::TimelineError;
use super::super::load::nearest;
use super::super::raw::RawVec3;
use crate::math::normalize_any_length;
use glam::Vec3;

/// The errors found so far; each check records its error and returns a
/// placeholder, so that validation goes on and reports every error at once.
pub(crate) struct Checker<'a> {
    origin: &'a str,
    errors: Vec<TimelineError>,
}

impl<'a> Checker<'a> {
    /// No errors yet, for the timeline read from `origin`.
    pub(crate) fn new(origin: &'a str) -> Checker<'a> {
        Checker {
            origin,
            errors: Vec::new(),
        }
    }

    /// Record an error at `path`.
    pub(crate) fn fail(&mut self, path: &str, message: impl Into<String>) {
        self.errors.push(TimelineError::Invalid {
            origin: self.origin.to_owned(),
            path: path.to_owned(),
            message: message.into(),
        });
    }

    /// `value` if no error was recorded, else every error.
    pub(crate) fn finish<T>(self, value: T) -> Result<T, TimelineError> {
        TimelineError::from_list(self.errors).map_or(Ok(value), Err)
    }

    /// `value` (or `default` when absent), checked to be finite and `ok`;
    /// `range` describes `ok` in the message.
    pub(crate) fn number(
        &mut self,
        path: &str,
        value: Option<f32>,
        default: f32,
        ok: impl Fn(f32) -> bool,
        range: &str,
    ) -> f32 {
        let Some(value) = value else {
            return default;
        };
        if !value.is_finite() {
            self.fail(
                path,
                format!("{value} is not a finite number (too large for f32?)"),
            );
            default
        } else if !ok(value) {
            self.fail(path, format!("{value} is out of range: it must be {range}"));
            default
        } else {
            value
        }
    }

    /// A required value: its absence is an error at `path`.
    pub(crate) fn required<T: Copy>(
        &mut self,
        path: &str,
        value: Option<T>,
        what: &str,
    ) -> Option<T> {
        if value.is_none() {
            self.fail(path, format!("missing key: {what}"));
        }
        value
    }

    /// A vector of finite components (`default` when absent).
    pub(crate) fn vector(&mut self, path: &str, value: Option<RawVec3>, default: Vec3) -> Vec3 {
        let Some(value) = value else {
            return default;
        };
        if let Some(index) = value.iter().position(|c| !c.is_finite()) {
            let bad = value[index];
            self.fail(
                &format!("{path}[{index}]"),
                format!("{bad} is not a finite number"),
            );
            return default;
        }
        Vec3::from_array(value)
    }

    /// A non-zero vector made unit length, whatever its length; a vector
    /// already of unit length (within 1e-6) is kept as it is, so that
    /// normalising twice changes nothing.
    pub(crate) fn direction(&mut self, path: &str, value: Option<RawVec3>, default: Vec3) -> Vec3 {
        let vector = self.vector(path, value, default);
        let length = vector.length();
        if (length - 1.0).abs() <= 1e-6 {
            vector
        } else if length > 1e-12 && length.is_finite() {
            vector / length
        } else if vector != Vec3::ZERO {
            normalize_any_length(vector)
        } else {
            self.fail(path, "must be a non-zero vector");
            default
        }
    }

    /// A colour: finite, non-negative components, white when absent.
    pub(crate) fn colour(&mut self, path: &str, value: Option<RawVec3>) -> Vec3 {
        let colour = self.vector(path, value, Vec3::ONE);
        if let Some(index) = (colour.to_array().iter()).position(|c| !super::coefficient(*c)) {
            let message = format!("colour components must be {}", super::COEFFICIENT_RANGE);
            self.fail(&format!("{path}[{index}]"), message);
            return Vec3::ONE;
        }
        colour
    }

    /// `name` looked up with `parse`; an unknown name is an error listing
    /// the `valid` names, with the nearest as a hint.
    pub(crate) fn named<T>(
        &mut self,
        path: &str,
        name: &str,
        what: &str,
        valid: &[&str],
        parse: impl Fn(&str) -> Option<T>,
    ) -> Option<T> {
        let found = parse(name);
        if found.is_none() {
            let hint = nearest(name, valid)
                .map(|near| format!("; did you mean `{near}`?"))
                .unwrap_or_default();
            let list = valid.join(", ");
            self.fail(
                path,
                format!("unknown {what} `{name}`{hint} (valid: {list})"),
            );
        }
        found
    }

    /// `name` if it is one of `valid`, as [`Checker::named`].
    pub(crate) fn one_of(
        &mut self,
        path: &str,
        name: &str,
        what: &str,
        valid: &[&'static str],
    ) -> Option<&'static str> {
        self.named(path, name, what, valid, |n| {
            valid.iter().copied().find(|v| *v == n)
        })
    }

    /// Keys given that do not belong to `owner` (like a sphere's `normal`).
    pub(crate) fn foreign_keys(
        &mut self,
        path: &str,
        owner: &str,
        given: &[(&str, bool)],
        own: &[&str],
    ) {
        for (key, _) in given
            .iter()
            .filter(|(key, is_given)| *is_given && !own.contains(key))
        {
            let list = own.join(", ");
            self.fail(
                &format!("{path}.{key}"),
                format!("`{key}` does not apply to {owner} (its keys: {list})"),
            );
        }
    }
}
