//! Rendering a whole sequence: frames traced and written in parallel, a
//! progress bar, the manifest.

mod compare;
mod exposure;
pub(crate) mod finish;
pub(crate) mod frames;
mod guard;
mod interrupt;
mod metadata;
pub(crate) mod parts;
mod progress;
pub(crate) mod resume;
mod run;
pub(crate) mod shard;
mod summary;
mod watch;

pub use finish::remake_movies;
pub use frames::FrameRanges;
pub use guard::{Claim, lock};
pub use interrupt::install as install_interrupt_handlers;
pub use progress::Progress;
pub use resume::timeline_hash;
pub use shard::{MergeReport, Shard, ShardMode, merge_manifests};
pub use summary::RenderSummary;

use crate::compare::ComparePlan;
use crate::error::{Error, Result};
use crate::film::{self, Framebuffers, ToneMap};
use crate::output::{self, layout::Layout};
use crate::plan::{FramePlan, SequencePlan};
use crate::scene::{ExrPrecision, Scene};
use crate::trace::Renderer;
use crate::trace::build::build;
use crate::words::significant;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use metadata::{ExposureEntry, FrameDifferences, FrameLights, FrameRecord, Manifest, ManifestHead};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to render a sequence (what the command line can change).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderOptions {
    /// Replaces the timeline's `output.dir`.
    pub out: Option<PathBuf>,
    /// Only these frames (1-based).
    pub frames: Option<frames::FrameRanges>,
    /// No progress bar and no summary.
    pub quiet: bool,
    /// How to report each finished frame ([`Progress`]).
    pub progress: progress::Progress,
    /// Only this shard's part of the frames ([`Shard`]).
    pub shard: Option<shard::Shard>,
    /// Skip the frames already complete on disk, and render again those
    /// another timeline (an earlier version of this one) made (see
    /// `resume.rs`).
    pub resume: bool,
    /// Render over another timeline's frames instead of refusing to.
    pub force: bool,
}

/// Render every frame (or `options.frames`, or a shard of them) of `scene`
/// and write its files. Frames already written stay on disk if a later one
/// fails or the render is interrupted ([`install_interrupt_handlers`]); after the first
/// failure no new frame is started. The manifest lists every frame of this
/// timeline complete on disk (of the shard's frames, for a shard). A
/// comparison timeline (variants or a grid) is rendered by
/// `compare.rs`, with the same options.
pub fn render_sequence(scene: &Scene, options: &RenderOptions) -> Result<RenderSummary> {
    if let Some(grid) = ComparePlan::new(scene) {
        return compare::render_compare(scene, &grid, options);
    }
    let start = Instant::now();
    let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let renderer = Renderer::new(scene, &build(scene)?, plan);
    let dir = output_dir(scene, options);
    let layout = Layout::new(&dir, &scene.name, scene.frames);
    let own = parts::parts(scene, &dir);
    let exposure = exposure::resolve(scene, &own)?;
    let (selected, scope) = frame_list(scene, options)?;
    create_dir(&dir)?;
    let manifest = manifest_path(&layout, options.shard);
    let _claim = guard::lock(&manifest)?;
    let hash = resume::timeline_hash(scene);
    let labels = &renderer.plan().labels;
    let replace = options.force || options.resume;
    let survey = resume::survey(scene, labels, &layout, &hash, &scope, replace)?;
    let todo: Vec<u32> = (selected.iter().copied())
        .filter(|f| !(options.resume && survey.done.contains_key(f)))
        .collect();
    // Every frame of the scope is this process's (a shard's scope is its own
    // part), so a temporary file beside any of them is a killed run's.
    let mut leftovers: Vec<PathBuf> = (scope.iter())
        .flat_map(|&f| resume::frame_files(scene, labels, &layout, f))
        .collect();
    leftovers.push(manifest.clone());
    leftovers.extend(finish::finished_files(scene, false, &own, &layout));
    guard::check_folders(&dir, &leftovers)?;
    resume::remove_leftovers(&leftovers);
    let context = FrameContext {
        scene,
        renderer: &renderer,
        layout: &layout,
        hash: &hash,
        part: 0,
        reference: scene.reference_model(),
        tone: ToneMap {
            exposure,
            ..ToneMap::of(&scene.output)
        },
    };
    let mut ran = run::run_frames(
        &todo,
        (options.progress, options.quiet),
        || Framebuffers::for_renderer(&renderer),
        |film, frame| render_frame(&context, frame, film),
    );
    let wall = start.elapsed();
    let kept = kept_records(&context, &survey, &ran.done);
    let all: Vec<FrameRecord> = ran.done.iter().chain(&kept).cloned().collect();
    let info = ManifestInfo {
        hash: &hash,
        shard: options.shard,
        path: &manifest,
        exposure,
    };
    let written = write_manifest(scene, renderer.plan(), &info, &all, wall);
    ran.outcome(&dir, written)?;
    let (movies, note) = finish::if_complete(scene, None, &own, &layout, replace, exposure)?;
    let records = ran.done;
    let traced = records.len() as f64 * f64::from(scene.width * scene.height);
    let mut summary = RenderSummary {
        dir,
        frames: records.len(),
        skipped: selected.len() - todo.len(),
        replaced: todo.iter().filter(|f| survey.stale.contains(f)).count(),
        variants: 0,
        models: scene.models.len(),
        wall,
        mpixels_per_s: traced / wall.as_secs_f64() / 1e6,
        saturated: records.iter().map(|r| r.saturated).sum(),
        clamped: records.iter().map(|r| r.clamped).sum(),
        exposure,
        movies,
        note,
        warnings: survey.warnings,
    };
    summary.warn_of_clamping();
    Ok(summary)
}

/// The frames to render (those of `--frames`, or all, then the shard's part
/// of them), and the frames the manifest covers: all, or for a shard the
/// frames it renders (its manifest lists no other shard's frames, even of
/// another selection rendered into the same directory).
fn frame_list(scene: &Scene, options: &RenderOptions) -> Result<(Vec<u32>, Vec<u32>)> {
    let all: Vec<u32> = (1..=scene.frames).collect();
    let selected = match &options.frames {
        None => all.clone(),
        Some(ranges) => ranges.frames(scene.frames).map_err(|(first, last)| {
            Error::Input(format!(
                "--frames {first}-{last} is outside the timeline's frames 1-{}",
                scene.frames
            ))
        })?,
    };
    Ok(match options.shard {
        None => (selected, all),
        Some(shard) => {
            let part = shard.select(&selected);
            (part.clone(), part)
        }
    })
}

/// The output directory: `--out`, else the timeline's `output.dir`.
fn output_dir(scene: &Scene, options: &RenderOptions) -> PathBuf {
    (options.out.clone()).unwrap_or_else(|| scene.output.dir.clone())
}

/// Create `dir` (and its parents) if missing.
fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// `manifest.json`, or the shard's own manifest.
fn manifest_path(layout: &Layout, shard: Option<shard::Shard>) -> PathBuf {
    match shard {
        None => layout.manifest(),
        Some(shard) => layout.dir().join(shard.manifest_name()),
    }
}

/// The records of the frames done earlier and not rendered now.
fn kept_records(
    context: &FrameContext,
    survey: &resume::Survey,
    rendered: &[FrameRecord],
) -> Vec<FrameRecord> {
    let labels = &context.renderer.plan().labels;
    (survey.done.keys())
        .filter(|frame| !rendered.iter().any(|r| r.frame == **frame))
        .map(|&frame| {
            let plan = context.renderer.plan().frame(context.scene, frame);
            let listed = survey.done.get(&frame).cloned().flatten();
            let differences = FrameDifferences::from_entry(listed.as_ref(), labels);
            let files = resume::frame_files(context.scene, labels, context.layout, frame);
            FrameRecord {
                frame,
                lights: FrameLights::One(metadata::lights(&plan)),
                files: files
                    .iter()
                    .map(|f| relative(f, context.layout.dir()))
                    .collect(),
                render_ms: 0.0,
                write_ms: 0.0,
                saturated: 0,
                clamped: 0,
                differences,
                resumed: true,
            }
        })
        .collect()
}

fn progress_bar(frames: u64, quiet: bool) -> ProgressBar {
    // Quiet when asked, or when either stream goes to a file or a pipe (a log
    // must not fill with bar redraws).
    if quiet || !std::io::stdout().is_terminal() || !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(frames), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(frames);
    // The rate to 3 significant digits ("2.31 frames/s"), not indicatif's
    // `{per_sec}` ("54.0787/s").
    let style = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} frames  {rate}  {elapsed} elapsed, {eta} left",
    )
    .map(|style| {
        style.with_key(
            "rate",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{} frames/s", significant(state.per_sec(), 3));
            },
        )
    });
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar
}

/// What every frame of one render shares.
struct FrameContext<'a> {
    scene: &'a Scene,
    renderer: &'a Renderer<'a>,
    layout: &'a Layout,
    hash: &'a str,
    /// This part's index on the viewer page.
    part: usize,
    /// The model the others are measured against ([`Scene::reference_model`]
    /// of the timeline, whose variants share its models).
    reference: usize,
    /// The display images' tone map (the timeline's, or its chosen
    /// exposure with `exposure: "auto"`).
    tone: ToneMap,
}

/// Render `frame` over `film` and write its files.
fn render_frame(
    context: &FrameContext,
    frame: u32,
    film: &mut Framebuffers,
) -> Result<FrameRecord> {
    let started = Instant::now();
    let plan = context.renderer.plan().frame(context.scene, frame);
    film.render(context.renderer, &plan);
    let clamped = film::clamp_to_finite(film);
    let rendered = Instant::now();
    let written = write_frame(context, &plan, film)?;
    let record = FrameRecord {
        frame,
        lights: FrameLights::One(metadata::lights(&plan)),
        files: (written.files.iter())
            .map(|f| relative(f, context.layout.dir()))
            .collect(),
        render_ms: (rendered - started).as_secs_f64() * 1e3,
        write_ms: rendered.elapsed().as_secs_f64() * 1e3,
        saturated: written.saturated,
        clamped,
        differences: written.differences,
        resumed: false,
    };
    Ok(record)
}

/// What writing a frame left.
struct Written {
    files: Vec<PathBuf>,
    /// Half-float samples clamped.
    saturated: usize,
    /// Each model against the reference.
    differences: Option<FrameDifferences>,
}

/// Write `film`, frame `frame` of `context`'s part: its EXR, its PNGs and
/// its viewer script; measure its models' differences.
fn write_frame(context: &FrameContext, frame: &FramePlan, film: &Framebuffers) -> Result<Written> {
    let FrameContext {
        scene,
        renderer,
        layout,
        hash,
        ..
    } = *context;
    let plan = renderer.plan();
    let mut files = Vec::new();
    let mut saturated = 0;
    if let Some(precision) = scene.output.exr {
        let path = layout.exr(frame.frame);
        let attributes = [metadata::exr_attribute(scene, plan, frame, hash)];
        output::write_atomically(&path, |temporary| {
            let report = output::exr::write(
                temporary,
                film,
                &plan.labels,
                precision,
                output::exr::DEFAULT_COMPRESSION,
                &attributes,
            )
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
    let measured = plan.labels.len() > 1 && scene.output.viewer;
    let images = match scene.output.png || (measured && scene.output.flip) {
        true => output::png::models_rgb8(film, &context.tone.encoder()),
        false => Vec::new(),
    };
    let differences = measured.then(|| FrameDifferences {
        reference: context.reference,
        models: match scene.output.flip {
            true => film::differences(film, context.reference, &images),
            false => film::differences(film, context.reference, &[]),
        },
    });
    if scene.output.png {
        for (label, rgb) in plan.labels.iter().zip(&images) {
            let path = layout.png(label, frame.frame);
            output::write_atomically(&path, |temporary| {
                output::png::write_rgb8(temporary, film.width, film.height, rgb).map_err(|source| {
                    Error::Image {
                        path: path.clone(),
                        source,
                    }
                })
            })
            .map_err(|e| with_path(e, &path))?;
            files.push(path);
        }
    }
    if scene.output.viewer {
        let path = layout.viewer(frame.frame);
        let precision = scene.output.exr.unwrap_or(ExrPrecision::Half);
        let script = output::viewer::frame::script(film, context.part, frame.frame, precision);
        output::write_atomically(&path, |temporary| std::fs::write(temporary, &script)).map_err(
            |source| Error::Io {
                path: path.clone(),
                source,
            },
        )?;
        files.push(path);
    }
    Ok(Written {
        files,
        saturated,
        differences,
    })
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

fn relative(path: &Path, dir: &Path) -> String {
    path.strip_prefix(dir)
        .unwrap_or(path)
        .to_string_lossy()
        .into_owned()
}

/// Where the manifest goes and what identifies the render.
struct ManifestInfo<'a> {
    hash: &'a str,
    shard: Option<shard::Shard>,
    path: &'a Path,
    /// The display images' exposure, stops (chosen, with `exposure: "auto"`).
    exposure: f32,
}

fn write_manifest(
    scene: &Scene,
    plan: &SequencePlan,
    info: &ManifestInfo,
    records: &[FrameRecord],
    wall: Duration,
) -> Result<()> {
    let head = ManifestHead {
        hash: info.hash.to_owned(),
        exposure: ExposureEntry {
            stops: info.exposure,
            auto: scene.output.auto_exposure,
        },
        shard: info.shard.map(shard::Shard::entry),
        wall_s: wall.as_secs_f64(),
    };
    let manifest = Manifest::new(scene, plan, head, records);
    let path = info.path.to_path_buf();
    // A struct of strings, numbers and JSON values always serializes.
    let text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    output::write_atomically(&path, |temporary| std::fs::write(temporary, &text)).map_err(
        |source| Error::Io {
            path: path.clone(),
            source,
        },
    )
}
