//! Rendering a whole sequence: frames traced and written in parallel, a
//! progress bar, the manifest.

mod compare;
mod metadata;

use crate::compare::ComparePlan;
use crate::error::{Error, Result};
use crate::film::Framebuffers;
use crate::output::{self, layout::Layout};
use crate::plan::{FramePlan, SequencePlan};
use crate::scene::Scene;
use crate::trace::render::Renderer;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use metadata::FrameRecord;
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to render a sequence (what the command line can change).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Replaces the timeline's `output.dir`.
    pub out: Option<PathBuf>,
    /// Only these frames (inclusive, 1-based).
    pub frames: Option<(u32, u32)>,
    /// No progress bar and no summary.
    pub quiet: bool,
}

/// What a render did.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSummary {
    /// The output directory.
    pub dir: PathBuf,
    /// Frames written.
    pub frames: usize,
    /// Models per frame.
    pub models: usize,
    /// Wall time.
    pub wall: Duration,
    /// Shaded pixels (all models) per second, in millions.
    pub mpixels_per_s: f64,
    /// Half-float samples clamped at 65504.
    pub saturated: usize,
    /// Movies and contact sheets written.
    pub movies: Vec<PathBuf>,
    /// Something the user should know (a GIF written for want of ffmpeg).
    pub note: Option<String>,
}

/// Render every frame (or `options.frames`) of `scene` and write its files.
/// Frames already written stay on disk if a later one fails; the manifest
/// lists what was written.
pub fn render_sequence(scene: &Scene, options: &RenderOptions) -> Result<RenderSummary> {
    if let Some(grid) = ComparePlan::new(scene) {
        return compare::render_compare(scene, &grid, options);
    }
    let start = Instant::now();
    let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let renderer = Renderer::new(scene, plan);
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| scene.output.dir.clone());
    let layout = Layout::new(&dir, &scene.name, scene.frames);
    let frames = frame_list(scene, options.frames)?;
    let progress = progress_bar(frames.len() as u64, options.quiet);
    let results: Vec<Result<FrameRecord>> = frames
        .par_iter()
        .map(|&frame| {
            let record = render_frame(scene, &renderer, &layout, frame);
            progress.inc(1);
            record.map(|(record, _)| record)
        })
        .collect();
    progress.finish_and_clear();
    let wall = start.elapsed();
    let (records, errors): (Vec<_>, Vec<_>) = results.into_iter().partition(Result::is_ok);
    let records: Vec<FrameRecord> = records.into_iter().filter_map(Result::ok).collect();
    write_manifest(scene, renderer.plan(), &layout, &records, wall)?;
    if let Some(Err(error)) = errors.into_iter().next() {
        return Err(error);
    }
    let shaded =
        records.len() as f64 * f64::from(scene.width * scene.height) * scene.models.len() as f64;
    Ok(RenderSummary {
        dir,
        frames: records.len(),
        models: scene.models.len(),
        wall,
        mpixels_per_s: shaded / wall.as_secs_f64() / 1e6,
        saturated: records.iter().map(|r| r.saturated).sum(),
        movies: Vec::new(),
        note: None,
    })
}

/// The frames to render: all, or a checked inclusive range.
fn frame_list(scene: &Scene, range: Option<(u32, u32)>) -> Result<Vec<u32>> {
    let (first, last) = range.unwrap_or((1, scene.frames));
    if first < 1 || first > last || last > scene.frames {
        return Err(Error::Input(format!(
            "--frames {first}-{last} is outside the timeline's frames 1-{}",
            scene.frames
        )));
    }
    Ok((first..=last).collect())
}

fn progress_bar(frames: u64, quiet: bool) -> ProgressBar {
    // Quiet when asked, or when either stream goes to a file or a pipe (a log
    // must not fill with bar redraws).
    if quiet || !std::io::stdout().is_terminal() || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(frames), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(frames);
    let style = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} frames  {per_sec}  {elapsed} elapsed, {eta} left",
    );
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar
}

fn render_frame(
    scene: &Scene,
    renderer: &Renderer,
    layout: &Layout,
    frame: u32,
) -> Result<(FrameRecord, Framebuffers)> {
    let started = Instant::now();
    let plan = renderer.plan().frame(scene, frame);
    let film = renderer.render(&plan);
    let rendered = Instant::now();
    let (files, saturated) = write_frame(scene, renderer.plan(), layout, &plan, &film)?;
    let record = FrameRecord {
        frame,
        lights: metadata::lights(&plan),
        files: files.iter().map(|f| relative(f, layout.dir())).collect(),
        render_ms: (rendered - started).as_secs_f64() * 1e3,
        write_ms: rendered.elapsed().as_secs_f64() * 1e3,
        saturated,
    };
    Ok((record, film))
}

fn write_frame(
    scene: &Scene,
    plan: &SequencePlan,
    layout: &Layout,
    frame: &FramePlan,
    film: &Framebuffers,
) -> Result<(Vec<PathBuf>, usize)> {
    let mut files = Vec::new();
    let mut saturated = 0;
    if let Some(precision) = scene.output.exr {
        let path = layout.exr(frame.frame);
        let attributes = [metadata::exr_attribute(scene, plan, frame)];
        output::write_atomically(&path, |temporary| {
            let report = output::exr::write(temporary, film, &plan.labels, precision, &attributes)
                .map_err(|source| Error::Exr {
                    path: path.clone(),
                    source,
                })?;
            saturated = report.saturated;
            Ok::<(), Error>(())
        })
        .map_err(|e| with_path(e, &path))?;
        files.push(path);
    }
    if scene.output.png {
        let tone = scene.output.tone_map();
        for (model, label) in plan.labels.iter().enumerate() {
            let path = layout.png(label, frame.frame);
            let rgb = output::png::model_rgb8(film, model, tone);
            output::write_atomically(&path, |temporary| {
                output::png::write_rgb8(temporary, film.width, film.height, &rgb).map_err(
                    |source| Error::Image {
                        path: path.clone(),
                        source,
                    },
                )
            })
            .map_err(|e| with_path(e, &path))?;
            files.push(path);
        }
    }
    Ok((files, saturated))
}

/// An I/O error from creating a directory or renaming names the final file.
fn with_path(error: Error, path: &Path) -> Error {
    match error {
        Error::Io { source, .. } => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        other => other,
    }
}

impl From<std::io::Error> for Error {
    fn from(source: std::io::Error) -> Error {
        Error::Io {
            path: PathBuf::new(),
            source,
        }
    }
}

fn relative(path: &Path, dir: &Path) -> String {
    path.strip_prefix(dir)
        .unwrap_or(path)
        .to_string_lossy()
        .into_owned()
}

fn write_manifest(
    scene: &Scene,
    plan: &SequencePlan,
    layout: &Layout,
    records: &[FrameRecord],
    wall: Duration,
) -> Result<()> {
    let manifest = metadata::manifest(scene, plan, records, wall.as_secs_f64());
    let path = layout.manifest();
    let text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    output::write_atomically(&path, |temporary| std::fs::write(temporary, &text)).map_err(
        |source| Error::Io {
            path: path.clone(),
            source,
        },
    )
}
