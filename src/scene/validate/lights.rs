//! Lights and their direction keys.

use super::super::raw::{RawKey, RawLight};
use super::super::track::key_vector;
use super::super::{Basis, DirectionKey, DirectionTrack, Interpolation, Light, LightKind};
use super::checker::Checker;
use glam::Vec3;

/// The light types.
pub(crate) const LIGHT_TYPES: [&str; 2] = ["directional", "point"];
/// The interpolation names.
pub(crate) const INTERPOLATIONS: [&str; 3] = ["linear", "smooth", "slerp"];

/// Every light; key frames must lie in 1..=`frames`.
pub(super) fn lights(c: &mut Checker, raw: &[RawLight], frames: u32, basis: &Basis) -> Vec<Light> {
    if raw.is_empty() {
        c.fail("lights", "needs at least one light");
    }
    let light = |(index, raw): (usize, &RawLight)| {
        light(c, &format!("lights[{index}]"), raw, frames, basis)
    };
    raw.iter().enumerate().map(light).collect()
}

fn light(c: &mut Checker, path: &str, raw: &RawLight, frames: u32, basis: &Basis) -> Light {
    let at = |key: &str| format!("{path}.{key}");
    let name = raw.kind.as_deref().unwrap_or("directional");
    let kind = c.one_of(&at("type"), name, "light type", &LIGHT_TYPES);
    let kind = match kind {
        Some("point") => LightKind::Point {
            distance: c.number(&at("distance"), raw.distance, 10.0, |v| v > 0.0, "> 0"),
        },
        _ => {
            let own = ["type", "intensity", "color", "keys", "interpolate"];
            c.foreign_keys(
                path,
                "a directional light",
                &[("distance", raw.distance.is_some())],
                &own,
            );
            LightKind::Directional
        }
    };
    let intensity = c.number(
        &at("intensity"),
        raw.intensity,
        1.0,
        super::coefficient,
        super::COEFFICIENT_RANGE,
    );
    let color = c.colour(&at("color"), raw.color);
    Light {
        kind,
        intensity,
        color,
        track: track(c, path, raw, frames, basis),
    }
}

fn track(
    c: &mut Checker,
    path: &str,
    raw: &RawLight,
    frames: u32,
    basis: &Basis,
) -> DirectionTrack {
    if raw.keys.is_empty() {
        c.fail(&format!("{path}.keys"), "needs at least one key");
    }
    let keys: Vec<(f32, DirectionKey)> = (raw.keys.iter().enumerate())
        .map(|(index, key)| self::key(c, &format!("{path}.keys[{index}]"), key, frames))
        .collect();
    check_order(c, path, &raw.keys);
    let track = DirectionTrack {
        interpolation: interpolation(c, path, raw),
        keys,
    };
    if track.interpolation == Interpolation::Slerp {
        check_not_opposite(c, path, &track, basis);
    }
    track
}

/// Frames strictly increasing, and all keys of one kind.
fn check_order(c: &mut Checker, path: &str, keys: &[RawKey]) {
    for (index, pair) in keys.windows(2).enumerate() {
        let (before, after) = (&pair[0], &pair[1]);
        let at = format!("{path}.keys[{}]", index + 1);
        if after.frame <= before.frame {
            let (previous, frame) = (before.frame, after.frame);
            c.fail(
                &format!("{at}.frame"),
                format!("frame {frame} is not after the previous key's frame {previous}: key frames must strictly increase"),
            );
        }
        if is_vector(after) != is_vector(&keys[0]) {
            c.fail(
                &at,
                "mixes angle and direction keys: all keys of a light must be of one kind",
            );
        }
    }
}

fn is_vector(key: &RawKey) -> bool {
    key.direction.is_some() && key.azimuth.is_none()
}

fn interpolation(c: &mut Checker, path: &str, raw: &RawLight) -> Interpolation {
    let vectors = raw.keys.first().is_some_and(is_vector);
    let at = format!("{path}.interpolate");
    let parse = |name: &str| match name {
        "linear" => Some(Interpolation::Linear),
        "smooth" => Some(Interpolation::Smooth),
        "slerp" => Some(Interpolation::Slerp),
        _ => None,
    };
    let default = if vectors {
        Interpolation::Slerp
    } else {
        Interpolation::Linear
    };
    let Some(name) = &raw.interpolate else {
        return default;
    };
    let chosen = c.named(&at, name, "interpolation", &INTERPOLATIONS, parse);
    if vectors && chosen.is_some_and(|i| i != Interpolation::Slerp) {
        c.fail(&at, format!("`{name}` interpolates angles, but these keys are `direction` vectors: use `slerp` (the default for them)"));
    }
    chosen.unwrap_or(default)
}

fn key(c: &mut Checker, path: &str, raw: &RawKey, frames: u32) -> (f32, DirectionKey) {
    let at = |key: &str| format!("{path}.{key}");
    let last = frames as f32;
    let frame = c.number(
        &at("frame"),
        Some(raw.frame),
        1.0,
        |f| (1.0..=last).contains(&f),
        &format!("within the frames 1..={frames}"),
    );
    (frame, direction(c, path, raw))
}

/// The key's angles (degrees → radians) or its unit vector.
fn direction(c: &mut Checker, path: &str, raw: &RawKey) -> DirectionKey {
    let at = |key: &str| format!("{path}.{key}");
    let placeholder = DirectionKey::Angles {
        azimuth: 0.0,
        elevation: 0.0,
    };
    match (raw.azimuth, raw.direction) {
        (Some(azimuth), None) => {
            let azimuth = c.number(&at("azimuth"), Some(azimuth), 0.0, |_| true, "finite");
            let in_range = |e: f32| (-90.0..=90.0).contains(&e);
            let elevation = c.number(
                &at("elevation"),
                raw.elevation,
                0.0,
                in_range,
                "in [−90, 90] degrees",
            );
            DirectionKey::Angles {
                azimuth: azimuth.to_radians(),
                elevation: elevation.to_radians(),
            }
        }
        (None, Some(direction)) => {
            if raw.elevation.is_some() {
                let message = "`elevation` goes with `azimuth`, not with `direction`";
                c.fail(&at("elevation"), message);
            }
            DirectionKey::Vector(c.direction(&at("direction"), Some(direction), Vec3::Z))
        }
        (Some(_), Some(_)) => {
            let message = "give either `azimuth` (and `elevation`) or `direction`, not both";
            c.fail(&at("direction"), message);
            placeholder
        }
        (None, None) => {
            let message = "a key needs `azimuth` (and optionally `elevation`) or `direction`";
            c.fail(path, message);
            placeholder
        }
    }
}

/// Slerp between opposite directions has no one great circle.
fn check_not_opposite(c: &mut Checker, path: &str, track: &DirectionTrack, basis: &Basis) {
    for (index, pair) in track.keys.windows(2).enumerate() {
        let before = key_vector(pair[0].1, basis);
        let after = key_vector(pair[1].1, basis);
        if before.dot(after) < -1.0 + 1e-6 {
            c.fail(
                &format!("{path}.keys[{}]", index + 1),
                "is opposite to the previous key: slerp between opposite directions is ambiguous; add a key between them",
            );
        }
    }
}
