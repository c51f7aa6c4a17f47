//! Property test of the loader and the planner on many thousands of bad and
//! odd timelines: the valid fixtures with values pushed to extremes, wrong
//! types swapped in, keys removed, deep nesting; the fixtures truncated at
//! every kind of byte offset; random text. Each must give either a valid
//! scene (which then plans, interpolates to finite lights, and round-trips
//! through its resolved form) or an error message, never a panic, and in
//! bounded time.

mod common;

use common::rng::Rng;
use hilight::plan::SequencePlan;
use hilight::scene::{Scene, parse};
use proptest::prelude::*;
use serde_json::{Value, json};
use std::path::Path;
use std::time::{Duration, Instant};

fn fixtures() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/valid");
    ["everything.json", "example.json", "minimal.json"]
        .iter()
        .map(|name| std::fs::read_to_string(dir.join(name)).unwrap())
        .collect()
}

fn extreme(rng: &mut Rng) -> Value {
    let values = [
        json!(0),
        json!(-0.0),
        json!(-1),
        json!(1),
        json!(1e-45),
        json!(-1e-45),
        json!(3.4e38),
        json!(-3.4e38),
        json!(1e39),
        json!(1e308),
        json!(-1e308),
        json!(u32::MAX),
        json!(u64::MAX),
        json!(i64::MIN),
        json!(0.5),
        json!(90),
        json!(-90),
        json!(89.999),
        json!(180),
        json!(100_000),
        json!(100_001),
        json!(8192),
        json!(1e-7),
    ];
    values[rng.below(values.len())].clone()
}

fn wrong_type(rng: &mut Rng) -> Value {
    let values = [
        json!(null),
        json!(true),
        json!("sphere"),
        json!(""),
        json!("torrance-sparrow"),
        json!([]),
        json!([1, 2]),
        json!([0, 0, 0]),
        json!({}),
        json!({"frame": 1}),
        json!("1"),
    ];
    values[rng.below(values.len())].clone()
}

fn nested(depth: usize) -> Value {
    (0..depth).fold(json!(1), |inner, _| json!([inner]))
}

/// Every node of `value`, as a list of steps from the root.
fn paths(value: &Value, prefix: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    out.push(prefix.clone());
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                prefix.push(PathStep::Key(key.clone()));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(items) => {
            for (index, child) in items.iter().enumerate() {
                prefix.push(PathStep::Index(index));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn node<'a>(value: &'a mut Value, path: &[PathStep]) -> &'a mut Value {
    path.iter().fold(value, |node, step| match step {
        PathStep::Key(key) => &mut node[key.as_str()],
        PathStep::Index(index) => &mut node[*index],
    })
}

/// One to three random mutations of the timeline `text`.
fn mutate(text: &str, seed: u64) -> String {
    let mut rng = Rng(seed);
    let mut value: Value = serde_json::from_str(text).unwrap();
    for _ in 0..1 + rng.below(3) {
        let mut all = Vec::new();
        paths(&value, &mut Vec::new(), &mut all);
        let path = all[rng.below(all.len())].clone();
        let target = node(&mut value, &path);
        match rng.below(6) {
            0 | 1 => *target = extreme(&mut rng),
            2 => *target = wrong_type(&mut rng),
            3 => *target = nested(1 + rng.below(300)),
            4 => {
                // Remove a key or an array element.
                if let (Some(last), Some(parent)) = (path.last(), path.split_last()) {
                    match (node(&mut value, parent.1), last) {
                        (Value::Object(map), PathStep::Key(key)) => {
                            map.remove(key);
                        }
                        (Value::Array(items), PathStep::Index(index)) => {
                            items.remove(*index);
                        }
                        _ => {}
                    }
                }
            }
            _ => {
                // Repeat an array's elements (many lights, keys, objects, models).
                if let Value::Array(items) = target {
                    let copies = items.clone();
                    for _ in 0..rng.below(8) {
                        items.extend(copies.iter().cloned());
                    }
                }
            }
        }
    }
    value.to_string()
}

/// The property: an error with a message, or a scene that plans, gives
/// finite lights at its first, middle and last frames, and round-trips.
fn check(text: &str) -> Result<(), TestCaseError> {
    let start = Instant::now();
    match parse(text, "fuzz.json") {
        Err(error) => prop_assert!(!error.to_string().is_empty()),
        Ok(scene) => check_scene(&scene)?,
    }
    let elapsed = start.elapsed();
    prop_assert!(elapsed < Duration::from_secs(1), "took {elapsed:?}");
    Ok(())
}

fn check_scene(scene: &Scene) -> Result<(), TestCaseError> {
    let Ok(plan) = SequencePlan::new(scene) else {
        // A material the models cannot use is an error, not a panic.
        return Ok(());
    };
    for frame in [1, scene.frames.div_ceil(2), scene.frames] {
        for light in plan.frame(scene, frame).lights {
            prop_assert!(light.direction.is_finite() && light.radiance.is_finite());
            prop_assert!(light.azimuth.is_finite() && light.elevation.is_finite());
        }
    }
    let resolved = scene.resolved_json().to_string();
    let back = parse(&resolved, "resolved.json");
    prop_assert!(back.as_ref().ok() == Some(scene), "{resolved}: {back:?}");
    Ok(())
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(6000))]

    #[test]
    fn mutated_timelines_load_or_fail_cleanly(which in 0usize..3, seed in any::<u64>()) {
        check(&mutate(&fixtures()[which], seed))?;
    }
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn truncated_timelines_fail_cleanly(which in 0usize..3, cut in 0.0f64..1.0) {
        let text = &fixtures()[which];
        let mut end = (text.len() as f64 * cut) as usize;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        check(&text[..end])?;
    }

    #[test]
    fn random_text_fails_cleanly(text in "[\\[\\]{}\":,0-9a-z.eE+\\- ]{0,200}") {
        check(&text)?;
    }
}
