//! Rendering a timeline with a comparison grid: every variant traced once
//! per sample and shaded with every model (as any sequence), its own files
//! written, then the grid of each frame, the movies and the contact sheet.

use super::metadata::FrameRecord;
use super::{
    FrameContext, ManifestInfo, RenderOptions, RenderSummary, frame_list, progress_bar, relative,
    render_frame, with_path, write_manifest,
};
use crate::brdf::Shader;
use crate::compare::{CellSource, ComparePlan, frame_title, overlay_inset};
use crate::error::{Error, Result};
use crate::film::Framebuffers;
use crate::inspect::{lobe, plot};
use crate::output::layout::{COMPARE_FOLDER, Layout};
use crate::output::movie::{self, FrameSequence, NO_FFMPEG_NOTE};
use crate::output::{self};
use crate::plan::SequencePlan;
use crate::scene::Scene;
use crate::trace::render::Renderer;
use image::RgbImage;
use rayon::prelude::*;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One row source of the grid: a variant (or the scene itself) with its
/// renderer and file names.
struct Track<'s> {
    name: String,
    slug: String,
    scene: &'s Scene,
    renderer: Renderer<'s>,
    layout: Layout,
    /// The variant's timeline hash, for its EXR headers.
    hash: String,
}

/// What one frame of the grid left.
struct CompareFrame {
    top: FrameRecord,
    variants: Vec<FrameRecord>,
    contact: Option<(u32, Vec<Vec<RgbImage>>)>,
}

/// The variants (or the scene alone) ready to render into `dir`.
fn tracks<'s>(scene: &'s Scene, dir: &Path) -> Result<Vec<Track<'s>>> {
    let mut list: Vec<(String, String, &Scene, PathBuf)> = scene
        .variants
        .iter()
        .map(|v| {
            let slug = v.slug();
            let vdir = dir.join("variants").join(&slug);
            (v.name.clone(), slug, &v.scene, vdir)
        })
        .collect();
    if list.is_empty() {
        list.push((String::new(), String::new(), scene, dir.to_path_buf()));
    }
    list.into_iter()
        .map(|(name, slug, scene, vdir)| {
            let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
                context: if name.is_empty() {
                    scene.name.clone()
                } else {
                    format!("variant \"{name}\"")
                },
                source,
            })?;
            Ok(Track {
                layout: Layout::new(&vdir, &scene.name, scene.frames),
                hash: super::resume::timeline_hash(scene),
                renderer: Renderer::new(scene, plan),
                name,
                slug,
                scene,
            })
        })
        .collect()
}

/// `count` frames of `frames`, evenly spaced, first and last included.
pub(super) fn contact_frames(frames: &[u32], count: u32) -> Vec<u32> {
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

/// Render the variants of `scene`, their grids, movies and contact sheet.
pub(super) fn render_compare(
    scene: &Scene,
    grid: &ComparePlan,
    options: &RenderOptions,
) -> Result<RenderSummary> {
    let start = Instant::now();
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| scene.output.dir.clone());
    let top = Layout::new(&dir, &scene.name, scene.frames);
    let tracks = tracks(scene, &dir)?;
    let (frames, _) = frame_list(scene, options)?;
    let contact = contact_frames(&frames, scene.compare.map_or(0, |c| c.contact_frames));
    let progress = progress_bar(frames.len() as u64, options.quiet);
    let results: Vec<Result<CompareFrame>> = frames
        .par_iter()
        .map(|&frame| {
            let keep = contact.contains(&frame);
            let result = compare_frame(scene, &tracks, grid, &top, frame, keep);
            progress.inc(1);
            result
        })
        .collect();
    progress.finish_and_clear();
    let wall = start.elapsed();
    let (done, errors): (Vec<_>, Vec<_>) = results.into_iter().partition(Result::is_ok);
    let mut done: Vec<CompareFrame> = done.into_iter().filter_map(Result::ok).collect();
    done.sort_by_key(|f| f.top.frame);
    if !scene.variants.is_empty() {
        for (index, track) in tracks.iter().enumerate() {
            let records: Vec<FrameRecord> =
                done.iter().map(|f| f.variants[index].clone()).collect();
            let manifest = track.layout.manifest();
            let info = ManifestInfo {
                hash: &track.hash,
                shard: None,
                path: &manifest,
            };
            write_manifest(track.scene, track.renderer.plan(), &info, &records, wall)?;
        }
    }
    let records: Vec<FrameRecord> = done.iter().map(|f| f.top.clone()).collect();
    let plan = tracks.first().map(|t| t.renderer.plan());
    if let Some(plan) = plan {
        let (hash, manifest) = (super::resume::timeline_hash(scene), top.manifest());
        let info = ManifestInfo {
            hash: &hash,
            shard: None,
            path: &manifest,
        };
        write_manifest(scene, plan, &info, &records, wall)?;
    }
    if let Some(Err(error)) = errors.into_iter().next() {
        return Err(error);
    }
    // The movies cover every frame of the timeline: after a partial render
    // (--frames) they are made only when every grid frame is on disk.
    let all: Vec<u32> = (1..=scene.frames).collect();
    let complete = all.iter().all(|&f| top.compare_png(f).is_file());
    let (mut movies, note) = if complete {
        write_movies(scene, &tracks, &top, &all)?
    } else {
        let note = format!(
            "the movie needs every frame: render the rest, then `hilight movie {}`",
            dir.display()
        );
        (Vec::new(), Some(note))
    };
    let sheets: Vec<(u32, Vec<Vec<RgbImage>>)> =
        done.into_iter().filter_map(|f| f.contact).collect();
    if !sheets.is_empty() {
        let title = format!("{}   contact sheet", scene.name);
        let sheet = grid.contact_sheet(&sheets, &title);
        let path = top.beside("contact", "png");
        write_png(&path, &sheet)?;
        movies.push(path);
    }
    let shaded = records.len() as f64
        * f64::from(scene.width * scene.height)
        * (scene.models.len() * tracks.len()) as f64;
    Ok(RenderSummary {
        dir,
        frames: records.len(),
        models: scene.models.len(),
        wall,
        mpixels_per_s: shaded / wall.as_secs_f64() / 1e6,
        saturated: records.iter().map(|r| r.saturated).sum(),
        skipped: 0,
        movies,
        note,
    })
}

/// Make the movies of a comparison timeline again from the grid frames on
/// disk in `dir` alone (after frames were re-rendered with `--frames`, say):
/// every frame's `png/compare/NAME.####.png` must be there.
pub fn remake_movies(scene: &Scene, dir: &Path) -> Result<Vec<PathBuf>> {
    let top = Layout::new(dir, &scene.name, scene.frames);
    let frames: Vec<u32> = (1..=scene.frames).collect();
    let missing: Vec<u32> = frames
        .iter()
        .copied()
        .filter(|&f| !top.compare_png(f).is_file())
        .collect();
    if !missing.is_empty() {
        let list = super::frames::FrameRanges::covering(&missing);
        return Err(Error::Input(format!(
            "{}: {} comparison frames are missing; render them with --frames {list}",
            dir.display(),
            missing.len()
        )));
    }
    let tracks = tracks(scene, dir)?;
    Ok(write_movies(scene, &tracks, &top, &frames)?.0)
}

/// Render frame `frame` of every track, write its files and its grid.
fn compare_frame(
    scene: &Scene,
    tracks: &[Track<'_>],
    grid: &ComparePlan,
    top: &Layout,
    frame: u32,
    keep: bool,
) -> Result<CompareFrame> {
    let mut films: Vec<Framebuffers> = Vec::with_capacity(tracks.len());
    let mut variants = Vec::with_capacity(tracks.len());
    let mut lights = Vec::with_capacity(tracks.len());
    let mut files = Vec::new();
    let mut by_variant = Map::new();
    for track in tracks {
        let context = FrameContext {
            scene: track.scene,
            renderer: &track.renderer,
            layout: &track.layout,
            hash: &track.hash,
        };
        let mut film = track.renderer.framebuffers();
        let record = render_frame(&context, frame, &mut film)?;
        let plan = track.renderer.plan().frame(track.scene, frame);
        if let Some(light) = plan.lights.first() {
            let (azimuth, elevation) = (light.azimuth.to_degrees(), light.elevation.to_degrees());
            lights.push((track.name.clone(), azimuth, elevation));
        }
        let prefix = relative(track.layout.dir(), top.dir());
        files.extend(record.files.iter().map(|f| match prefix.as_str() {
            "" => f.clone(),
            prefix => format!("{prefix}/{f}"),
        }));
        by_variant.insert(track.slug.clone(), record.lights.clone());
        films.push(film);
        variants.push(record);
    }
    let rendered = Instant::now();
    let mut images = grid.cell_images(&films);
    if scene.compare.as_ref().is_some_and(|c| c.lobe_inset) {
        add_lobe_insets(tracks, grid, frame, &mut images)?;
    }
    let title = frame_title(&scene.name, frame, scene.frames, &lights);
    let composed = grid.compose(&images, &title);
    let path = top.compare_png(frame);
    write_png(&path, &composed)?;
    files.push(relative(&path, top.dir()));
    let lights = match (scene.variants.is_empty(), variants.first()) {
        (true, Some(record)) => record.lights.clone(),
        _ => Value::Object(by_variant),
    };
    let top_record = FrameRecord {
        frame,
        lights,
        files,
        render_ms: variants.iter().map(|r| r.render_ms).sum(),
        write_ms: variants.iter().map(|r| r.write_ms).sum::<f64>()
            + rendered.elapsed().as_secs_f64() * 1e3,
        saturated: variants.iter().map(|r| r.saturated).sum(),
        resumed: false,
    };
    Ok(CompareFrame {
        top: top_record,
        variants,
        contact: keep.then_some((frame, images)),
    })
}

/// Lay the lobe of each row's variant over the row's first cell: the
/// reflected light in the plane of incidence (Figures 5 and 6) of the grid's
/// models on the first object, at the first light's highlight point, where
/// N = H and the incidence is half the angle between L and E. (The point
/// facing the camera would be unlit by an edge-on light, whose lobe is the
/// one the movie is for.)
fn add_lobe_insets(
    tracks: &[Track<'_>],
    grid: &ComparePlan,
    frame: u32,
    images: &mut [Vec<RgbImage>],
) -> Result<()> {
    let exits = lobe::exit_angles(1.0).map_err(|e| Error::Input(e.to_string()))?;
    for (row, cells) in grid.cells.iter().zip(images.iter_mut()) {
        let (Some(first), Some(image)) = (row.first(), cells.first_mut()) else {
            continue;
        };
        let (CellSource::Model { variant, .. } | CellSource::Difference { variant }) = first.source;
        let track = &tracks[variant];
        let plan = track.renderer.plan();
        let Some(light) = plan
            .frame(track.scene, frame)
            .lights
            .first()
            .map(|l| l.direction)
        else {
            continue;
        };
        let incidence = 0.5
            * light
                .dot(-plan.basis.forward)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees();
        let shaders: Vec<(String, Shader)> = plan
            .labels
            .iter()
            .cloned()
            .zip(plan.shaders[0].iter().copied())
            .collect();
        let lobe = lobe::sample_lobe(&shaders, incidence, &exits);
        let inset =
            plot::render(&[lobe], &track.name).map_err(|e| Error::Input(format!("{e:#}")))?;
        overlay_inset(image, &inset);
    }
    Ok(())
}

fn write_png(path: &Path, image: &RgbImage) -> Result<()> {
    output::write_atomically(path, |temporary| {
        output::png::write_rgb8(temporary, image.width(), image.height(), image.as_raw()).map_err(
            |source| Error::Image {
                path: path.to_path_buf(),
                source,
            },
        )
    })
    .map_err(|e| with_path(e, path))
}

/// The comparison movie (and one per model and variant on request): MP4
/// through ffmpeg, or GIF with a note when ffmpeg is not on PATH.
fn write_movies(
    scene: &Scene,
    tracks: &[Track<'_>],
    top: &Layout,
    frames: &[u32],
) -> Result<(Vec<PathBuf>, Option<String>)> {
    let (Some(&first), Some(&last)) = (frames.first(), frames.last()) else {
        return Ok((Vec::new(), None));
    };
    if !scene.output.movie {
        return Ok((Vec::new(), None));
    }
    let ffmpeg = movie::find_program("ffmpeg");
    let sequence = |pattern: PathBuf| FrameSequence {
        pattern,
        first,
        last,
        fps: scene.fps,
    };
    let mut jobs = vec![(
        top.png_pattern(COMPARE_FOLDER),
        top.beside("compare", "mp4"),
    )];
    if scene.output.movie_per_model && scene.output.png {
        for track in tracks {
            for label in &track.renderer.plan().labels {
                let suffix = match track.slug.as_str() {
                    "" => label.clone(),
                    slug => format!("{slug}-{label}"),
                };
                jobs.push((track.layout.png_pattern(label), top.beside(&suffix, "mp4")));
            }
        }
    }
    let written = jobs
        .into_iter()
        .map(|(pattern, stem)| {
            movie::encode(&sequence(pattern), ffmpeg.as_deref(), &stem)
                .map_err(|source| Error::Io { path: stem, source })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((written, ffmpeg.is_none().then(|| NO_FFMPEG_NOTE.to_owned())))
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
