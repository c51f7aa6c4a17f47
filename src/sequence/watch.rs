//! What a finished render leaves to watch besides its movies: the viewer
//! page `DIR/index.html`, the models' differences per frame as
//! `DIR/metrics.csv` and as the plot `DIR/NAME-differences.png`. Made from
//! the files on disk and the manifests (each frame's entry lists its
//! differences), so that they come out the same however the frames were
//! spread over runs and shards.

use super::metadata::FrameDifferences;
use super::parts::Part;
use super::relative;
use super::resume::listed_frames;
use crate::error::{Error, Result};
use crate::output::layout::{Layout, VIEWER_FOLDER};
use crate::output::viewer::{self, CellPair, Metrics, Page, PagePart, Series};
use crate::output::{self, differences_plot, metrics};
use crate::plan::SequencePlan;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// Write the page, `metrics.csv` and the plot of `scene`'s render in `top`
/// (its parts `parts`, shown at `exposure` stops, with `movies` linked).
/// Returns the files written.
pub(super) fn write(
    scene: &Scene,
    parts: &[Part<'_>],
    top: &Layout,
    exposure: f32,
    movies: &[PathBuf],
) -> Result<Vec<PathBuf>> {
    let page_parts = (parts.iter())
        .map(|part| page_part(part, top))
        .collect::<Result<Vec<_>>>()?;
    let reference = scene.reference_model();
    let metrics = Metrics {
        reference: scene
            .models
            .get(reference)
            .map(|m| m.label())
            .unwrap_or_default(),
        series: series(scene, parts, reference),
    };
    let difference = scene.compare.and_then(|c| c.difference);
    let models = scene.models.len();
    let page = Page {
        name: scene.name.clone(),
        frames: scene.frames,
        fps: scene.fps,
        width: scene.width,
        height: scene.height,
        exposure,
        curve: scene.output.tonemap.name().to_owned(),
        filmic_knee: crate::film::FILMIC_KNEE,
        difference: difference.map(|d| CellPair { a: d.a, b: d.b }),
        difference_scale: difference.map_or(1.0, |d| d.scale),
        parts: page_parts,
        metrics,
        movies: movies.iter().map(|m| relative(m, top.dir())).collect(),
        inferno: (0..=255)
            .map(|i| crate::compare::false_colour(i as f32 / 255.0, 1.0))
            .collect(),
    };
    if !scene.output.viewer {
        return Ok(Vec::new());
    }
    let mut written = Vec::new();
    let index = top.page();
    viewer::write(&index, &page).map_err(|source| io_error(&index, source))?;
    written.push(index);
    if models > 1 {
        written.extend(write_differences(scene, top, &page)?);
    }
    Ok(written)
}

/// `metrics.csv` and the plot.
fn write_differences(scene: &Scene, top: &Layout, page: &Page) -> Result<Vec<PathBuf>> {
    let slugs: Vec<(String, &PagePart)> = (scene.variants.iter().map(|v| v.slug()))
        .chain(std::iter::repeat(String::new()))
        .zip(&page.parts)
        .collect();
    let text = metrics::csv(
        scene.frames,
        &slugs,
        &page.metrics.series,
        scene.output.flip,
    );
    let csv = top.metrics();
    output::write_atomically(&csv, |temporary| std::fs::write(temporary, &text))
        .map_err(|source| io_error(&csv, source))?;
    let plot = top.beside("differences", "png");
    let Some(first) = page.parts.first() else {
        return Ok(vec![csv]);
    };
    let image = differences_plot::render(
        &scene.name,
        &page.metrics.reference,
        first,
        &page.metrics.series,
    )
    .map_err(|e| Error::Input(format!("{}: {e:#}", plot.display())))?;
    super::grid::write_png(&plot, &image)?;
    Ok(vec![csv, plot])
}

/// The page's view of `part`: where its scripts are, its lights per frame.
fn page_part(part: &Part<'_>, top: &Layout) -> Result<PagePart> {
    let scene = part.scene;
    let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let lights = (1..=scene.frames)
        .map(|frame| {
            let plan = plan.frame(scene, frame);
            let first = plan.lights.first();
            first.map_or([f32::NAN; 2], |l| {
                [l.azimuth.to_degrees(), l.elevation.to_degrees()]
            })
        })
        .collect();
    let (prefix, digits) = part.layout.viewer_prefix();
    let folder = relative(&part.layout.dir().join(VIEWER_FOLDER), top.dir());
    Ok(PagePart {
        name: part.name.clone(),
        folder: format!("{folder}/"),
        prefix,
        digits,
        models: part.labels.clone(),
        lights,
    })
}

/// One series per model but the reference, per part, from the frames'
/// entries in the parts' manifests.
fn series(scene: &Scene, parts: &[Part<'_>], reference: usize) -> Vec<Series> {
    let mut all = Vec::new();
    for part in parts {
        let listed = listed_frames(part.layout.dir(), &part.hash, true).unwrap_or_default();
        let frames: Vec<Option<FrameDifferences>> = (1..=scene.frames)
            .map(|f| FrameDifferences::from_entry(listed.entries.get(&f), &part.labels))
            .collect();
        for (model, label) in part.labels.iter().enumerate() {
            if model == reference {
                continue;
            }
            let pick = |measure: fn(&crate::film::ModelDifference) -> f64| -> Vec<Option<f64>> {
                (frames.iter())
                    .map(|d| d.as_ref().and_then(|d| d.models.get(model)).map(measure))
                    .collect()
            };
            let (name, column) = match part.name.as_str() {
                "" => (label.clone(), label.clone()),
                name => (
                    format!("{name} · {label}"),
                    format!("{}/{label}", part.slug),
                ),
            };
            all.push(Series {
                name,
                column,
                mean_abs: pick(|d| d.mean_abs),
                max_abs: pick(|d| d.max_abs),
                flip_mean: match scene.output.flip {
                    true => pick(|d| d.flip_mean),
                    false => vec![None; scene.frames as usize],
                },
            });
        }
    }
    all
}

fn io_error(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}
