//! Rendering a timeline with a comparison grid: every variant traced once
//! per sample and shaded with every model (as any sequence), its own files
//! written, then the grid of each frame; the movies and the contact sheet
//! once every frame is on disk ([`super::finish`]).
//!
//! `--resume`, `--frames`, `--shard` and `--force` work as for any
//! timeline, a frame being every variant's files and the grid frame (see
//! [`super::parts`]): a frame is rendered whole or skipped whole, so that
//! its grid is made from its variants' framebuffers as in one run. Each
//! variant's directory gets its own manifest (a shard's own, for a shard),
//! and so does the comparison's directory.

use super::metadata::{FrameLights, FrameRecord};
use super::parts::{CompareSurvey, Part, parts};
use super::shard::Shard;
use super::{
    FrameContext, ManifestInfo, RenderOptions, RenderSummary, create_dir, frame_list, kept_records,
    manifest_path, output_dir, relative, render_frame, resume, run, with_path, write_manifest,
};
use crate::brdf::Shader;
use crate::brdf::lobe;
use crate::compare::{CellSource, ComparePlan, frame_title, overlay_inset};
use crate::error::{Error, Result};
use crate::film::{Framebuffers, ToneMap};
use crate::output::lobe_plot;
use crate::output::{self, layout::Layout};
use crate::plan::SequencePlan;
use crate::scene::Scene;
use crate::trace::Renderer;
use crate::trace::build::build;
use image::RgbImage;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A part with its renderer.
struct Track<'a, 's> {
    part: &'a Part<'s>,
    renderer: Renderer<'s>,
    /// The part's index.
    index: usize,
    /// The timeline's reference model, which its variants share.
    reference: usize,
    /// The display images' tone map.
    tone: ToneMap,
}

impl Track<'_, '_> {
    fn context(&self) -> FrameContext<'_> {
        FrameContext {
            scene: self.part.scene,
            renderer: &self.renderer,
            layout: &self.part.layout,
            hash: &self.part.hash,
            part: self.index,
            reference: self.reference,
            tone: self.tone,
        }
    }
}

/// What every frame of one comparison render shares.
struct Comparison<'a, 's> {
    scene: &'s Scene,
    grid: &'a ComparePlan,
    tracks: &'a [Track<'a, 's>],
    top: &'a Layout,
}

/// What one frame of the grid left: the comparison's record of it and
/// each variant's.
struct CompareFrame {
    top: FrameRecord,
    variants: Vec<FrameRecord>,
}

/// The parts, ready to render.
fn tracks<'a, 's>(
    scene: &Scene,
    parts: &'a [Part<'s>],
    tone: ToneMap,
) -> Result<Vec<Track<'a, 's>>> {
    (parts.iter().enumerate())
        .map(|(index, part)| {
            let plan = SequencePlan::new(part.scene).map_err(|source| Error::Parameter {
                context: match part.name.as_str() {
                    "" => part.scene.name.clone(),
                    name => format!("variant \"{name}\""),
                },
                source,
            })?;
            Ok(Track {
                renderer: Renderer::new(part.scene, &build(part.scene)?, plan),
                part,
                index,
                reference: scene.reference_model(),
                tone,
            })
        })
        .collect()
}

/// Render the variants of `scene` and their grids (the frames of
/// `options`), write the manifests, and make the movies and the contact
/// sheet if every frame is then on disk.
pub(super) fn render_compare(
    scene: &Scene,
    grid: &ComparePlan,
    options: &RenderOptions,
) -> Result<RenderSummary> {
    let start = Instant::now();
    let dir = output_dir(scene, options);
    let top = Layout::new(&dir, &scene.name, scene.frames);
    let parts = parts(scene, &dir);
    let exposure = super::exposure::resolve(scene, &parts)?;
    let tone = ToneMap {
        exposure,
        ..ToneMap::of(&scene.output)
    };
    let grid = &ComparePlan {
        tone,
        ..grid.clone()
    };
    let tracks = tracks(scene, &parts, tone)?;
    let (selected, scope) = frame_list(scene, options)?;
    create_dir(&dir)?;
    let _claim = super::guard::lock(&manifest_path(&top, options.shard))?;
    let hash = resume::timeline_hash(scene);
    let replace = options.force || options.resume;
    let survey = CompareSurvey::new(&parts, &top, &hash, &scope, replace)?;
    let todo: Vec<u32> = (selected.iter().copied())
        .filter(|&f| !(options.resume && survey.done(f)))
        .collect();
    remove_leftovers(scene, &parts, &top, &scope, options)?;
    let comparison = Comparison {
        scene,
        grid,
        tracks: &tracks,
        top: &top,
    };
    let mut ran = run::run_frames(
        &todo,
        (options.progress, options.quiet),
        || {
            tracks
                .iter()
                .map(|t| Framebuffers::for_renderer(&t.renderer))
                .collect()
        },
        |films: &mut Vec<Framebuffers>, frame| comparison.frame(frame, films),
    );
    let wall = start.elapsed();
    let manifests = Manifests {
        hash: &hash,
        shard: options.shard,
        wall,
        exposure,
    };
    let written = comparison.write_manifests(&manifests, &survey, &ran.done);
    ran.outcome(&dir, written)?;
    let (movies, note) =
        super::finish::if_complete(scene, Some(grid), &parts, &top, replace, exposure)?;
    let records: Vec<&FrameRecord> = ran.done.iter().map(|f| &f.top).collect();
    // Each variant is traced once per sample, whatever its models.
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
        refined: None,
        saturated: records.iter().map(|r| r.saturated).sum(),
        clamped: records.iter().map(|r| r.clamped).sum(),
        exposure,
        movies,
        note,
        warnings: survey.warnings(),
    };
    summary.warn_of_clamping();
    Ok(summary)
}

/// Remove the temporary files a killed render left beside this render's
/// frames (every variant's and the grid's), manifests, movies, contact
/// sheet and viewer page, once their folders are known to be real ones.
fn remove_leftovers(
    scene: &Scene,
    parts: &[Part<'_>],
    top: &Layout,
    scope: &[u32],
    options: &RenderOptions,
) -> Result<()> {
    let mut files: Vec<PathBuf> = scope.iter().map(|&f| top.compare_png(f)).collect();
    files.push(manifest_path(top, options.shard));
    files.extend(super::finish::finished_files(scene, true, parts, top));
    for part in parts {
        files.extend(
            (scope.iter())
                .flat_map(|&f| resume::frame_files(part.scene, &part.labels, &part.layout, f)),
        );
        files.push(manifest_path(&part.layout, options.shard));
    }
    super::guard::check_folders(top.dir(), &files)?;
    resume::remove_leftovers(&files);
    Ok(())
}

/// What the manifests of one render record besides its frames.
struct Manifests<'a> {
    /// The comparison timeline's hash.
    hash: &'a str,
    shard: Option<Shard>,
    wall: Duration,
    /// The display images' exposure, stops.
    exposure: f32,
}

impl Comparison<'_, '_> {
    /// Write each variant's manifest (without variants the comparison's is
    /// the timeline's own) and the comparison's: the frames rendered now
    /// (`done`) and the frames of the scope complete on disk before.
    fn write_manifests(
        &self,
        manifests: &Manifests,
        survey: &CompareSurvey,
        done: &[CompareFrame],
    ) -> Result<()> {
        let mut kept_by_track = Vec::with_capacity(self.tracks.len());
        for (index, (track, part_survey)) in self.tracks.iter().zip(&survey.parts).enumerate() {
            let rendered: Vec<FrameRecord> =
                done.iter().map(|f| f.variants[index].clone()).collect();
            let kept = kept_records(&track.context(), part_survey, &rendered);
            if !self.scene.variants.is_empty() {
                let path = manifest_path(&track.part.layout, manifests.shard);
                let info = ManifestInfo {
                    hash: &track.part.hash,
                    shard: manifests.shard,
                    path: &path,
                    exposure: manifests.exposure,
                };
                let all: Vec<FrameRecord> = rendered.iter().chain(&kept).cloned().collect();
                let plan = track.renderer.plan();
                write_manifest(track.part.scene, plan, &info, &all, manifests.wall)?;
            }
            kept_by_track.push(kept);
        }
        // The frames complete before and not rendered now, whole.
        let kept = (survey.grids.iter().copied())
            .filter(|&f| survey.done(f) && !done.iter().any(|d| d.top.frame == f))
            .filter_map(|frame| {
                let variants = (kept_by_track.iter())
                    .map(|kept| kept.iter().find(|r| r.frame == frame).cloned())
                    .collect::<Option<Vec<_>>>()?;
                Some(self.top_record(frame, &variants, 0.0))
            });
        let all: Vec<FrameRecord> = done.iter().map(|f| f.top.clone()).chain(kept).collect();
        let Some(plan) = self.tracks.first().map(|t| t.renderer.plan()) else {
            return Ok(());
        };
        let path = manifest_path(self.top, manifests.shard);
        let info = ManifestInfo {
            hash: manifests.hash,
            shard: manifests.shard,
            path: &path,
            exposure: manifests.exposure,
        };
        write_manifest(self.scene, plan, &info, &all, manifests.wall)
    }

    /// The comparison's record of frame `frame`: every variant's files and
    /// the grid's, the lights (per variant, when there are variants), the
    /// variants' timings and `grid_ms` for the grid.
    fn top_record(&self, frame: u32, variants: &[FrameRecord], grid_ms: f64) -> FrameRecord {
        let mut files = Vec::new();
        let mut by_variant = BTreeMap::new();
        for (track, record) in self.tracks.iter().zip(variants) {
            let prefix = relative(track.part.layout.dir(), self.top.dir());
            files.extend(record.files.iter().map(|f| match prefix.as_str() {
                "" => f.clone(),
                prefix => format!("{prefix}/{f}"),
            }));
            if let FrameLights::One(lights) = &record.lights {
                by_variant.insert(track.part.slug.clone(), lights.clone());
            }
        }
        files.push(relative(&self.top.compare_png(frame), self.top.dir()));
        let lights = match (self.scene.variants.is_empty(), variants.first()) {
            (true, Some(record)) => record.lights.clone(),
            _ => FrameLights::ByVariant(by_variant),
        };
        FrameRecord {
            frame,
            lights,
            files,
            render_ms: variants.iter().map(|r| r.render_ms).sum(),
            write_ms: variants.iter().map(|r| r.write_ms).sum::<f64>() + grid_ms,
            saturated: variants.iter().map(|r| r.saturated).sum(),
            clamped: variants.iter().map(|r| r.clamped).sum(),
            // Without variants the comparison's manifest is the timeline's
            // own; with them, each variant's lists its differences.
            differences: match self.scene.variants.is_empty() {
                true => variants.first().and_then(|r| r.differences.clone()),
                false => None,
            },
            resumed: variants.iter().all(|r| r.resumed),
        }
    }

    /// Render frame `frame` of every track over `films`, write its files
    /// and its grid.
    fn frame(&self, frame: u32, films: &mut [Framebuffers]) -> Result<CompareFrame> {
        let mut variants = Vec::with_capacity(self.tracks.len());
        let mut lights = Vec::with_capacity(self.tracks.len());
        for (track, film) in self.tracks.iter().zip(films.iter_mut()) {
            let record = render_frame(&track.context(), frame, film)?;
            let plan = track.renderer.plan().frame(track.part.scene, frame);
            if let Some(light) = plan.lights.first() {
                let degrees = (light.azimuth.to_degrees(), light.elevation.to_degrees());
                lights.push((track.part.name.clone(), degrees.0, degrees.1));
            }
            variants.push(record);
        }
        let started = Instant::now();
        let mut images = self.grid.cell_images(films);
        if self.scene.compare.as_ref().is_some_and(|c| c.lobe_inset) {
            add_lobe_insets(self.tracks, self.grid, frame, &mut images)?;
        }
        let title = frame_title(&self.scene.name, frame, self.scene.frames, &lights);
        write_png(
            &self.top.compare_png(frame),
            &self.grid.compose(&images, &title),
        )?;
        let grid_ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(CompareFrame {
            top: self.top_record(frame, &variants, grid_ms),
            variants,
        })
    }
}

/// Lay the lobe of each row's variant over the row's first cell: the
/// reflected light in the plane of incidence (Figures 5 and 6) of the grid's
/// models on the first object, at the first light's highlight point, where
/// N = H and the incidence is half the angle between L and E. (The point
/// facing the camera would be unlit by an edge-on light, whose lobe is the
/// one the movie is for.)
fn add_lobe_insets(
    tracks: &[Track<'_, '_>],
    grid: &ComparePlan,
    frame: u32,
    images: &mut [Vec<RgbImage>],
) -> Result<()> {
    let exits = lobe::exit_angles(1.0).map_err(Error::Input)?;
    for (row, cells) in grid.cells.iter().zip(images.iter_mut()) {
        let (Some(first), Some(image)) = (row.first(), cells.first_mut()) else {
            continue;
        };
        let (CellSource::Model { variant, .. } | CellSource::Difference { variant }) = first.source;
        let track = &tracks[variant];
        let plan = track.renderer.plan();
        let Some(light) = plan
            .frame(track.part.scene, frame)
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
        let inset = lobe_plot::render(&[lobe], &track.part.name)?;
        overlay_inset(image, &inset);
    }
    Ok(())
}

/// Write `image` as a PNG at `path`, atomically.
pub(super) fn write_png(path: &Path, image: &RgbImage) -> Result<()> {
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
