//! A comparison timeline's movies and contact sheet, made from the frames
//! on disk alone once every frame of the timeline is complete there (see
//! [`super::parts`]): by the render that completes the set (a whole run,
//! a `--resume`, a `--frames` run or the last shard to finish), or
//! afterwards by `hilight movie DIR`. Made from the files, they are the
//! same bytes however the frames were spread over runs and shards.

use super::frames::FrameRanges;
use super::grid::write_png;
use super::inputs::Inputs;
use super::parts::{Part, PartsSurvey, parts};
use super::resume::timeline_hash_with;
use crate::compare::ComparePlan;
use crate::error::{Error, Result};
use crate::output::layout::{COMPARE_FOLDER, Layout};
use crate::output::movie::{self, FrameSequence, NO_FFMPEG_NOTE};
use crate::scene::Scene;
use image::RgbImage;
use std::path::{Path, PathBuf};

/// The frames of the timeline (`parts`, `top`, `hash`, its grid `grid`)
/// not complete on disk.
fn missing(
    grid: Option<&ComparePlan>,
    parts: &[Part<'_>],
    top: &Layout,
    hash: &str,
    force: bool,
) -> Result<Vec<u32>> {
    let all: Vec<u32> = (1..=parts.first().map_or(0, |p| p.scene.frames)).collect();
    let survey = PartsSurvey::new(parts, grid.is_some(), top, hash, &all, force)?;
    Ok(all.into_iter().filter(|&f| !survey.done(f)).collect())
}

/// After a render of timeline hash `hash`: the movies, the contact sheet,
/// the viewer page and the differences if every frame is complete on disk,
/// else a note saying how they will be made.
pub(super) fn if_complete(
    scene: &Scene,
    grid: Option<&ComparePlan>,
    parts: &[Part<'_>],
    top: &Layout,
    hash: &str,
    force: bool,
    exposure: f32,
) -> Result<(Vec<PathBuf>, Option<String>)> {
    let missing = missing(grid, parts, top, hash, force)?;
    if missing.is_empty() {
        return write_all(scene, grid, parts, top, exposure);
    }
    let products = products(scene, grid.is_some(), parts, top);
    let note = (!products.is_empty()).then(|| {
        let (last, rest) = products.split_last().expect("not empty");
        let named = match rest {
            [] => (*last).to_owned(),
            _ => format!("{} and {last}", rest.join(", ")),
        };
        let plural = !rest.is_empty() || *last == MOVIES;
        format!(
            "{named} {} every frame, and frames {} are not on disk yet: \
             the render that completes them makes {}, or `hilight movie {}` once they are there",
            if plural { "need" } else { "needs" },
            FrameRanges::covering(&missing),
            if plural { "them" } else { "it" },
            top.dir().display()
        )
    });
    Ok((Vec::new(), note))
}

/// [`products`]' one plural word.
const MOVIES: &str = "the movies";

/// What the finishing step makes of `scene` once every frame is on disk,
/// as words for a note: the movie or movies, the contact sheet, the viewer
/// page (each only where the timeline asks for it).
fn products(scene: &Scene, has_grid: bool, parts: &[Part<'_>], top: &Layout) -> Vec<&'static str> {
    let movies = match movies(scene, has_grid, parts, top).len() {
        0 => None,
        1 => Some("the movie"),
        _ => Some(MOVIES),
    };
    let sheet = (has_grid && has_contact_sheet(scene)).then_some("the contact sheet");
    let page = scene.output.viewer.then_some("the viewer page");
    [movies, sheet, page].into_iter().flatten().collect()
}

/// Make the movies, the contact sheet and the viewer page of `scene` again
/// from the files on disk in `dir` alone (after frames were re-rendered
/// with `--frames`, or after shards): every frame must be complete there,
/// else the error lists the frames to render. The frames are taken as made
/// from the input files and at the exposure `dir`'s manifest records, so
/// that neither is read again (from any working directory, on a machine
/// without them). Returns the files written and a note (a GIF made for
/// want of ffmpeg).
pub fn remake_movies(scene: &Scene, dir: &Path) -> Result<(Vec<PathBuf>, Option<String>)> {
    // Not while a render (or a shard) writes into `dir`: its frames could
    // change under the encoder, its finishing step race this one.
    let _claims = super::guard::lock_all(dir)?;
    let grid = ComparePlan::new(scene);
    let top = Layout::new(dir, &scene.name, scene.frames);
    let (_, manifest) = super::shard::recorded_manifest(dir)?;
    let inputs = manifest.inputs.as_deref().map(Inputs::recorded);
    let parts = parts(scene, dir, inputs.as_ref());
    let hash = timeline_hash_with(scene, inputs.as_ref());
    // Another timeline's files count as missing frames, not as an error.
    let missing = missing(grid.as_ref(), &parts, &top, &hash, true)?;
    if !missing.is_empty() {
        return Err(Error::Input(format!(
            "{}: {} frames are missing; render them with --frames {} --resume",
            dir.display(),
            missing.len(),
            FrameRanges::covering(&missing)
        )));
    }
    // With the locks held, a temporary file beside a movie or the page is
    // a killed run's (this command's own, say), which `verify` would report.
    let finished = finished_files(scene, grid.is_some(), &parts, &top);
    super::guard::check_folders(top.dir(), &finished)?;
    super::resume::remove_leftovers(&finished);
    write_all(scene, grid.as_ref(), &parts, &top, manifest.exposure.stops)
}

/// The movies, the contact sheet, the viewer page and the differences,
/// from the frames on disk.
fn write_all(
    scene: &Scene,
    grid: Option<&ComparePlan>,
    parts: &[Part<'_>],
    top: &Layout,
    exposure: f32,
) -> Result<(Vec<PathBuf>, Option<String>)> {
    let (mut written, note) = write_movies(scene, grid.is_some(), parts, top)?;
    if let Some(grid) = grid {
        written.extend(write_contact_sheet(scene, grid, top)?);
    }
    let page = super::watch::write(scene, parts, top, exposure, &written)?;
    written.extend(page);
    Ok((written, note))
}

/// `count` frames of `frames`, evenly spaced, first and last included.
fn contact_frames(frames: &[u32], count: u32) -> Vec<u32> {
    let (n, k) = (frames.len(), count as usize);
    match (n, k) {
        (0, _) | (_, 0) => Vec::new(),
        _ if k >= n => frames.to_vec(),
        (_, 1) => vec![frames[0]],
        _ => (0..k)
            .map(|i| frames[(i * (n - 1) + (k - 1) / 2) / (k - 1)])
            .collect(),
    }
}

/// Whether the comparison timeline `scene` has a contact sheet (some
/// frames, and `compare.contact_frames` above 0).
pub(crate) fn has_contact_sheet(scene: &Scene) -> bool {
    scene.frames > 0 && scene.compare.is_some_and(|c| c.contact_frames > 0)
}

/// The contact sheet of `compare.contact_frames` frames, its cells cut out
/// of the grid frames on disk; None when it has none.
fn write_contact_sheet(scene: &Scene, grid: &ComparePlan, top: &Layout) -> Result<Option<PathBuf>> {
    if !has_contact_sheet(scene) {
        return Ok(None);
    }
    let all: Vec<u32> = (1..=scene.frames).collect();
    let frames = contact_frames(&all, scene.compare.map_or(0, |c| c.contact_frames));
    let sheets = (frames.iter())
        .map(|&frame| {
            let path = top.compare_png(frame);
            let image: RgbImage = image::open(&path)
                .map_err(|source| Error::Image { path, source })?
                .to_rgb8();
            Ok((frame, grid.cells_of(&image, scene.width, scene.height)))
        })
        .collect::<Result<Vec<_>>>()?;
    let title = format!("{}   contact sheet", scene.name);
    let path = top.beside("contact", "png");
    write_png(&path, &grid.contact_sheet(&sheets, &title))?;
    Ok(Some(path))
}

/// One movie of a sequence: the PNG frames it is made of, and its path as
/// an MP4 (as a GIF, without ffmpeg, `with_extension("gif")`).
pub(crate) struct Movie {
    /// The frames' pattern (see [`FrameSequence`]).
    pub frames: PathBuf,
    /// `DIR/NAME-SUFFIX.mp4`.
    pub mp4: PathBuf,
}

/// The movies of `scene` (a comparison with a grid when `has_grid`, of
/// parts `parts`): the comparison movie if there is a grid, and one per
/// model and variant on request or when there is no grid.
pub(crate) fn movies(
    scene: &Scene,
    has_grid: bool,
    parts: &[Part<'_>],
    top: &Layout,
) -> Vec<Movie> {
    if !scene.output.movie || scene.frames == 0 {
        return Vec::new();
    }
    let mut movies = Vec::new();
    if has_grid {
        movies.push(Movie {
            frames: top.png_pattern(COMPARE_FOLDER),
            mp4: top.beside("compare", "mp4"),
        });
    }
    if (scene.output.movie_per_model || !has_grid) && scene.output.png {
        for part in parts {
            for label in &part.labels {
                let suffix = match part.slug.as_str() {
                    "" => label.clone(),
                    slug => format!("{slug}-{label}"),
                };
                movies.push(Movie {
                    frames: part.layout.png_pattern(label),
                    mp4: top.beside(&suffix, "mp4"),
                });
            }
        }
    }
    movies
}

/// Every file the finishing step may write for `scene` (see [`movies`]):
/// each movie as MP4 and as GIF, the contact sheet, the viewer page,
/// metrics.csv and the differences plot.
pub(crate) fn finished_files(
    scene: &Scene,
    has_grid: bool,
    parts: &[Part<'_>],
    top: &Layout,
) -> Vec<PathBuf> {
    let movies = movies(scene, has_grid, parts, top).into_iter();
    let mut files: Vec<PathBuf> = movies
        .flat_map(|movie| [movie.mp4.with_extension("gif"), movie.mp4])
        .collect();
    files.extend([
        top.beside("contact", "png"),
        top.page(),
        top.metrics(),
        top.beside("differences", "png"),
    ]);
    files
}

/// The movies of [`movies`]: MP4 through ffmpeg, or GIF with a note when
/// ffmpeg is not on PATH.
fn write_movies(
    scene: &Scene,
    has_grid: bool,
    parts: &[Part<'_>],
    top: &Layout,
) -> Result<(Vec<PathBuf>, Option<String>)> {
    let ffmpeg = movie::find_program("ffmpeg");
    let written = (movies(scene, has_grid, parts, top).into_iter())
        .map(|movie| {
            // Between movies, each an ffmpeg run of its own: a batch
            // system's SIGTERM gives a grace period, not the whole step.
            if let Some(signal) = super::interrupt::requested() {
                let dir = top.dir().to_path_buf();
                return Err(Error::InterruptedFinishing { signal, dir });
            }
            let frames = FrameSequence {
                pattern: movie.frames,
                first: 1,
                last: scene.frames,
                fps: scene.fps,
            };
            movie::encode(&frames, ffmpeg.as_deref(), &movie.mp4).map_err(|source| Error::Io {
                path: movie.mp4,
                source,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let gif = ffmpeg.is_none() && !written.is_empty();
    Ok((written, gif.then(|| NO_FFMPEG_NOTE.to_owned())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_frames_are_evenly_spaced() {
        let frames: Vec<u32> = (1..=48).collect();
        assert_eq!(contact_frames(&frames, 6), vec![1, 10, 20, 29, 39, 48]);
        assert_eq!(contact_frames(&frames, 2), vec![1, 48]);
        assert_eq!(contact_frames(&frames, 1), vec![1]);
        assert_eq!(contact_frames(&frames, 0), Vec::<u32>::new());
        assert_eq!(contact_frames(&[3, 4], 6), vec![3, 4]);
        assert_eq!(contact_frames(&[], 6), Vec::<u32>::new());
    }
}
