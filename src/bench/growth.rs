//! Cost growth: the trace+shade core timed under overrides of the
//! timeline's resolution, samples per pixel and number of models, one row
//! per setting, each compared with the first.
//!
//! A model count above the timeline's extends its models with
//! [`MODEL_CYCLE`]'s that it lacks, in that order; below, it keeps the
//! first ones. Every model is shaded from the same hit, so a model more
//! should cost its shading and nothing else.

use super::{CoreSpeed, Tracing, core_speed_of};
use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use crate::error::{Error, Result};
use crate::scene::validate::{MAX_SAMPLES, MAX_SIDE};
use crate::scene::{Sampling, Scene};
use crate::words::significant;

/// The models `--models` adds, in order: the paper's four, Torrance-Sparrow
/// with D1 and with D2, then each distribution with Schlick's Fresnel.
pub const MODEL_CYCLE: [ModelSpec; 9] = [
    spec(ModelKind::Lambert, Distribution::D3, FresnelKind::Exact),
    spec(ModelKind::Phong, Distribution::D3, FresnelKind::Exact),
    spec(ModelKind::BlinnPhong, Distribution::D3, FresnelKind::Exact),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D3,
        FresnelKind::Exact,
    ),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D1,
        FresnelKind::Exact,
    ),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D2,
        FresnelKind::Exact,
    ),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D3,
        FresnelKind::Schlick,
    ),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D1,
        FresnelKind::Schlick,
    ),
    spec(
        ModelKind::TorranceSparrow,
        Distribution::D2,
        FresnelKind::Schlick,
    ),
];

const fn spec(kind: ModelKind, distribution: Distribution, fresnel: FresnelKind) -> ModelSpec {
    ModelSpec {
        kind,
        distribution,
        fresnel,
    }
}

/// One row's overrides; None keeps the timeline's value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Setting {
    /// Square resolution, pixels a side.
    pub size: Option<u32>,
    /// Samples per pixel.
    pub samples: Option<u32>,
    /// Number of models.
    pub models: Option<usize>,
}

/// Every combination of the listed values, sizes slowest; an empty list
/// keeps the timeline's value.
pub fn settings(sizes: &[u32], samples: &[u32], models: &[usize]) -> Vec<Setting> {
    fn or_none<T: Copy>(values: &[T]) -> Vec<Option<T>> {
        if values.is_empty() {
            vec![None]
        } else {
            values.iter().copied().map(Some).collect()
        }
    }
    let mut list = Vec::new();
    for size in or_none(sizes) {
        for samples in or_none(samples) {
            for models in or_none(models) {
                list.push(Setting {
                    size,
                    samples,
                    models,
                });
            }
        }
    }
    list
}

/// `count` models: the timeline's first ones, then [`MODEL_CYCLE`]'s that
/// are not among them (labels stay unique).
pub fn models(timeline: &[ModelSpec], count: usize) -> Result<Vec<ModelSpec>> {
    let mut list: Vec<ModelSpec> = timeline.iter().copied().take(count).collect();
    for spec in MODEL_CYCLE {
        if list.len() < count && !list.iter().any(|m| m.label() == spec.label()) {
            list.push(spec);
        }
    }
    if count == 0 || list.len() < count {
        let new = |m: &&ModelSpec| !timeline.iter().any(|t| t.label() == m.label());
        let most = timeline.len() + MODEL_CYCLE.iter().filter(new).count();
        return Err(Error::Input(format!(
            "--models {count}: give 1 to {most} (the timeline's models, then those of {})",
            MODEL_CYCLE.map(|m| m.label()).join(", ")
        )));
    }
    Ok(list)
}

/// `scene` with `setting`'s overrides, or the flag that is out of range.
pub fn apply(scene: &Scene, setting: &Setting) -> Result<Scene> {
    let mut scene = scene.clone();
    if let Some(size) = setting.size {
        if !(1..=MAX_SIDE).contains(&size) {
            return Err(Error::Input(format!(
                "--size {size}: a side is 1 to {MAX_SIDE} pixels"
            )));
        }
        (scene.width, scene.height) = (size, size);
    }
    if let Some(samples) = setting.samples {
        if !(1..=MAX_SAMPLES).contains(&samples) {
            return Err(Error::Input(format!(
                "--samples {samples}: give 1 to {MAX_SAMPLES} samples per pixel"
            )));
        }
        scene.samples = Sampling::Stratified(samples);
    }
    if let Some(count) = setting.models {
        scene.models = models(&scene.models, count)?;
    }
    Ok(scene)
}

/// `count` frames spread evenly over `1..=total`, first and last included
/// (all of them when `count` is None or not less than `total`).
pub fn frames(total: u32, count: Option<u32>) -> Result<Vec<u32>> {
    match count {
        Some(0) => Err(Error::Input("--frames 0: give at least 1 frame".into())),
        Some(1) => Ok(vec![1]),
        Some(n) if n < total => {
            let spread = |i: u32| 1 + (u64::from(i) * u64::from(total - 1) / u64::from(n - 1));
            // At most `total`, a u32: the quotient is at most total − 1.
            Ok((0..n).map(|i| spread(i) as u32).collect())
        }
        _ => Ok((1..=total).collect()),
    }
}

/// One row of the growth table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Pixels, width and height.
    pub size: (u32, u32),
    /// Samples per pixel.
    pub samples: u32,
    /// The models' labels.
    pub models: Vec<String>,
    /// The timing.
    pub speed: CoreSpeed,
    /// Milliseconds per frame over the first row's.
    pub ratio: f64,
}

/// The core timed (`runs` runs of `frames` frames, see [`frames`]) under
/// each of `settings`, in order, tracing as `tracing` says.
pub fn growth(
    scene: &Scene,
    settings: &[Setting],
    (frame_count, runs): (Option<u32>, usize),
    tracing: Tracing,
) -> Result<Vec<Row>> {
    let scenes: Vec<Scene> = (settings.iter())
        .map(|s| apply(scene, s))
        .collect::<Result<_>>()?;
    let list = frames(scene.frames, frame_count)?;
    let mut rows: Vec<Row> = Vec::with_capacity(scenes.len());
    for scene in &scenes {
        let speed = core_speed_of(scene, &list, runs, tracing)?;
        let first = rows
            .first()
            .map_or(speed.ms_per_frame(), |r| r.speed.ms_per_frame());
        rows.push(Row {
            size: (scene.width, scene.height),
            samples: scene.samples.per_pixel(),
            models: scene.models.iter().map(ModelSpec::label).collect(),
            ratio: speed.ms_per_frame() / first,
            speed,
        });
    }
    Ok(rows)
}

/// `rows` as a Markdown table, then the largest row's models in order.
pub fn table(rows: &[Row]) -> String {
    let mut text = String::from(
        "| size | samples | models | ms/frame | million model-shades/s | cost ratio |\n\
         |---|---|---|---|---|---|\n",
    );
    for row in rows {
        text += &format!(
            "| {}×{} | {} | {} | {} | {} | {} |\n",
            row.size.0,
            row.size.1,
            row.samples,
            row.models.len(),
            significant(row.speed.ms_per_frame(), 3),
            significant(row.speed.shades_per_s() / 1e6, 3),
            significant(row.ratio, 3)
        );
    }
    if let Some(most) = rows.iter().max_by_key(|r| r.models.len()) {
        text += &format!("\nmodels, in order: {}\n", most.models.join(", "));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn orbit() -> Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences/bench-orbit.json");
        crate::scene::load(&path).unwrap()
    }

    #[test]
    fn model_counts_cut_or_extend_the_timelines_models() {
        let timeline = orbit().models;
        let labels = |n| -> Vec<String> {
            models(&timeline, n)
                .unwrap()
                .iter()
                .map(ModelSpec::label)
                .collect()
        };
        assert_eq!(labels(1), ["lambert"]);
        assert_eq!(
            labels(4),
            ["lambert", "phong", "blinn-phong", "torrance-sparrow"]
        );
        assert_eq!(
            labels(6)[4..],
            ["torrance-sparrow-d1", "torrance-sparrow-d2"]
        );
        assert_eq!(labels(9)[8], "torrance-sparrow-d2-schlick");
        // A timeline of Torrance-Sparrow D2 alone is extended without repeating it.
        let d2 = [MODEL_CYCLE[5]];
        let extended: Vec<String> = models(&d2, 3)
            .unwrap()
            .iter()
            .map(ModelSpec::label)
            .collect();
        assert_eq!(extended, ["torrance-sparrow-d2", "lambert", "phong"]);
        for bad in [0, 10] {
            let error = models(&timeline, bad).unwrap_err().to_string();
            assert!(error.contains(&format!("--models {bad}")), "{error}");
        }
    }

    #[test]
    fn frames_spread_over_the_timeline() {
        assert_eq!(frames(48, Some(4)).unwrap(), [1, 16, 32, 48]);
        assert_eq!(frames(48, Some(1)).unwrap(), [1]);
        assert_eq!(frames(3, Some(8)).unwrap(), [1, 2, 3]);
        assert_eq!(frames(3, None).unwrap(), [1, 2, 3]);
        assert!(frames(3, Some(0)).is_err());
    }

    #[test]
    fn settings_are_every_combination_and_out_of_range_flags_are_named() {
        let list = settings(&[16, 32], &[], &[1, 2]);
        assert_eq!(list.len(), 4);
        assert_eq!(
            list[1],
            Setting {
                size: Some(16),
                samples: None,
                models: Some(2)
            }
        );
        assert_eq!(settings(&[], &[], &[]), [Setting::default()]);
        let scene = orbit();
        for (setting, flag) in [
            (
                Setting {
                    size: Some(0),
                    ..Setting::default()
                },
                "--size 0",
            ),
            (
                Setting {
                    size: Some(MAX_SIDE + 1),
                    ..Setting::default()
                },
                "--size",
            ),
            (
                Setting {
                    samples: Some(0),
                    ..Setting::default()
                },
                "--samples 0",
            ),
        ] {
            let error = apply(&scene, &setting).unwrap_err();
            assert!(error.to_string().contains(flag), "{error}");
            assert_eq!(error.exit_code(), 2);
        }
    }

    #[test]
    fn growth_rows_report_what_was_rendered() {
        // 24² and 4 samples: the unit sphere covers π/4·(2/2.2)² of the
        // view, so about 0.65 × 576 × 4 = 1500 hits a frame.
        let settings = settings(&[24], &[1, 4], &[1, 6]);
        let rows = growth(&orbit(), &settings, (Some(2), 1), Tracing::Planned).unwrap();
        assert_eq!(rows.len(), 4);
        assert_eq!(rows[0].ratio, 1.0);
        for row in &rows {
            assert_eq!(row.size, (24, 24));
            assert_eq!(row.speed.frames, 2);
            assert_eq!(row.speed.models, row.models.len());
            let per_frame = row.speed.hits / 2.0 / f64::from(row.samples);
            assert!((per_frame / 576.0 - 0.649).abs() < 0.05, "{per_frame}");
            assert!(row.speed.shades_per_s().is_finite() && row.speed.shades_per_s() > 0.0);
            assert!(row.ratio.is_finite() && row.ratio > 0.0);
        }
        assert_eq!((rows[1].models.len(), rows[2].samples), (6, 4));
        let text = table(&rows);
        assert_eq!(text.lines().filter(|l| l.starts_with("| 24×24")).count(), 4);
        assert!(text.contains("torrance-sparrow-d2"), "{text}");
    }
}
