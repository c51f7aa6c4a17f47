//! Rendering a whole sequence: frames traced and written in parallel, a
//! progress bar, the manifest.
//!
//! There is one render path. A timeline's output has parts
//! (`parts.rs`): a plain timeline is one part, a comparison timeline one
//! part per variant (or the timeline's own, without variants) plus the
//! grid. [`render_sequence`] sets them up once (input files, geometry,
//! plans, exposure, the directory's survey for `--resume` and `--force`,
//! the shard's frames, the lock, the leftovers of a killed run), renders
//! each frame of every part with the one part render (`track.rs`), adds
//! the grid step for a comparison (`grid.rs`), then writes the manifests
//! (`manifests.rs`) and, once every frame is on disk, the movies
//! (`finish.rs`).
//!
//! `--resume`, `--frames`, `--shard` and `--force` work the same for every
//! timeline, a frame being every part's files and the grid frame: a frame
//! is rendered whole or skipped whole, so that its grid is made from its
//! parts' framebuffers as in one run. Each variant's directory gets its own
//! manifest (a shard's own, for a shard), and so does the render's
//! directory.

mod exposure;
pub(crate) mod finish;
pub(crate) mod frames;
mod geometry;
mod grid;
mod guard;
pub(crate) mod inputs;
mod interrupt;
mod manifests;
mod metadata;
pub(crate) mod parts;
mod progress;
mod render;
pub(crate) mod resume;
mod run;
pub(crate) mod shard;
mod summary;
mod track;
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
use crate::film::{Framebuffers, ToneMap};
use crate::output::layout::Layout;
use crate::scene::{Sampling, Scene};
use crate::words::significant;
use geometry::Geometries;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use inputs::Inputs;
use manifests::Manifests;
use metadata::FrameRecord;
use parts::{Part, PartsSurvey};
use render::Render;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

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
/// timeline complete on disk (of the shard's frames, for a shard).
pub fn render_sequence(scene: &Scene, options: &RenderOptions) -> Result<RenderSummary> {
    let start = Instant::now();
    let dir = output_dir(scene, options);
    let top = Layout::new(&dir, &scene.name, scene.frames);
    let inputs = Inputs::read(scene);
    let parts = parts::parts(scene, &dir, Some(&inputs));
    let geometries = Geometries::default();
    let exposure = exposure::resolve(scene, &parts, &geometries)?;
    let tone = ToneMap {
        exposure,
        ..ToneMap::of(&scene.output)
    };
    let grid = ComparePlan::new(scene).map(|grid| ComparePlan { tone, ..grid });
    let tracks = track::tracks(scene, &parts, tone, &geometries)?;
    // The build read every file; one gone since cannot be vouched for.
    if let Some(entry) = inputs.unreadable() {
        return Err(Error::Input(format!(
            "{} could not be read again to hash it: render once it is in place",
            entry.path.display()
        )));
    }
    let (selected, scope) = frame_list(scene, options)?;
    create_dir(&dir)?;
    let _claim = guard::lock(&manifest_path(&top, options.shard))?;
    let hash = resume::timeline_hash_with(scene, Some(&inputs));
    let replace = options.force || options.resume;
    let changed = inputs::changed_in(&manifest_path(&top, options.shard), &inputs);
    let survey = PartsSurvey::new(&parts, grid.is_some(), &top, &hash, &scope, replace)
        .map_err(|error| inputs::naming_changed(error, &changed))?;
    let todo: Vec<u32> = (selected.iter().copied())
        .filter(|&f| !(options.resume && survey.done(f)))
        .collect();
    remove_leftovers(scene, grid.is_some(), &parts, &top, &scope, options)?;
    let render = Render {
        scene,
        grid: grid.as_ref(),
        tracks: &tracks,
        top: &top,
    };
    let manifests = |wall| Manifests {
        hash: &hash,
        shard: options.shard,
        wall,
        exposure,
        inputs: &inputs,
        base_dir: inputs::absolute(&scene.base_dir),
    };
    let mut ran = run::run_frames(
        &todo,
        (options.progress, options.quiet),
        || {
            (tracks.iter())
                .map(|t| Framebuffers::for_renderer(&t.renderer))
                .collect()
        },
        |films: &mut Vec<Framebuffers>, frame| render.frame(frame, films),
        // Best effort: the last write, after every frame, reports a failure.
        |done| drop(render.write_manifests(&manifests(start.elapsed()), &survey, done)),
    );
    let wall = start.elapsed();
    let manifests = manifests(wall);
    let written = render.write_manifests(&manifests, &survey, &ran.done);
    ran.outcome(&dir, written)?;
    // A signal after the last frame started: the movies wait for --resume.
    if let Some(signal) = interrupt::requested() {
        return Err(Error::InterruptedFinishing { signal, dir });
    }
    let (movies, note) =
        finish::if_complete(scene, grid.as_ref(), &parts, &top, &hash, replace, exposure)?;
    let records: Vec<&FrameRecord> = ran.done.iter().map(|f| &f.top).collect();
    // Each part is traced once per sample, whatever its models.
    let traced = records.len() as f64 * f64::from(scene.width * scene.height) * tracks.len() as f64;
    let mut summary = RenderSummary {
        dir,
        frames: records.len(),
        skipped: selected.len() - todo.len(),
        replaced: todo.iter().filter(|&&f| survey.stale(f)).count(),
        variants: scene.variants.len(),
        models: scene.models.len(),
        wall,
        mpixels_per_s: traced / wall.as_secs_f64() / 1e6,
        refined: (scene.samples == Sampling::Adaptive && traced > 0.0).then(|| {
            let refined: u64 = tracks.iter().map(|t| t.renderer.refined_pixels()).sum();
            refined as f64 / traced
        }),
        refined_kept: tracks
            .iter()
            .map(|t| t.renderer.refined_pixels_kept())
            .sum(),
        saturated: records.iter().map(|r| r.saturated).sum(),
        clamped: records.iter().map(|r| r.clamped).sum(),
        exposure,
        movies,
        note,
        warnings: (survey.warnings().into_iter())
            .chain(changed.iter().map(|path| {
                format!(
                    "{} changed since the earlier render: the frames made from it are \
                     rendered again",
                    path.display()
                )
            }))
            .collect(),
    };
    summary.warn_of_clamping();
    Ok(summary)
}

/// Remove the temporary files a killed render left beside this render's
/// frames (every part's and, with a grid, the grid's), manifests, movies,
/// contact sheet and viewer page, once their folders are known to be real
/// ones. Every frame of the scope is this process's (a shard's scope is its
/// own part), so a temporary file beside any of them is a killed run's.
fn remove_leftovers(
    scene: &Scene,
    has_grid: bool,
    parts: &[Part<'_>],
    top: &Layout,
    scope: &[u32],
    options: &RenderOptions,
) -> Result<()> {
    let mut files: Vec<PathBuf> = match has_grid {
        true => scope.iter().map(|&f| top.compare_png(f)).collect(),
        false => Vec::new(),
    };
    files.push(manifest_path(top, options.shard));
    files.extend(finish::finished_files(scene, has_grid, parts, top));
    for part in parts {
        files.extend(
            (scope.iter())
                .flat_map(|&f| resume::frame_files(part.scene, &part.labels, &part.layout, f)),
        );
        files.push(manifest_path(&part.layout, options.shard));
    }
    guard::check_folders(top.dir(), &files)?;
    resume::remove_leftovers(&files);
    Ok(())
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
