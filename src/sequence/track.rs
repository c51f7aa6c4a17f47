//! One part of a render ready to render ([`Track`]), and the one function
//! that renders a frame of it and writes the frame's files: its EXR, its
//! PNGs and its viewer script. A plain timeline is one part; a comparison
//! timeline's variants are one part each (see [`super::parts`]).

use super::geometry::Geometries;
use super::metadata::{self, FrameDifferences, FrameLights, FrameRecord};
use super::parts::Part;
use super::resume::{self, Survey};
use super::{relative, with_path};
use crate::error::{Error, Result};
use crate::film::{self, Encoder, Framebuffers, Pool, ToneMap};
use crate::output;
use crate::output::exr::FrameEncoder;
use crate::plan::{FramePlan, SequencePlan};
use crate::scene::{ExrPrecision, Scene};
use crate::trace::Renderer;
use std::path::PathBuf;
use std::time::Instant;

/// A part with its renderer, and what every frame of it shares.
pub(super) struct Track<'a, 's> {
    pub part: &'a Part<'s>,
    pub renderer: Renderer<'s>,
    /// The part's index on the viewer page.
    pub index: usize,
    /// The model the others are measured against ([`Scene::reference_model`]
    /// of the timeline, whose variants share its models).
    pub reference: usize,
    /// The display images' tone map (the timeline's, or its chosen
    /// exposure with `exposure: "auto"`) as a table, built once for every
    /// frame.
    pub encoder: Encoder,
    /// The RGB8 images of frames written, for later frames.
    pub images: Pool<Vec<Vec<u8>>>,
}

/// The parts of `scene`, ready to render, each distinct geometry built once.
pub(super) fn tracks<'a, 's>(
    scene: &Scene,
    parts: &'a [Part<'s>],
    tone: ToneMap,
    geometries: &Geometries,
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
                renderer: Renderer::new(part.scene, &geometries.of(part.scene)?, plan),
                part,
                index,
                reference: scene.reference_model(),
                encoder: tone.encoder(),
                images: Pool::default(),
            })
        })
        .collect()
}

/// A part's frame, rendered and written.
pub(super) struct Rendered {
    pub record: FrameRecord,
    /// Its display images, a model each, in the part's tone map ([`Track::encoder`]);
    /// none when it writes no PNG and measures no ꟻLIP. Give them back to
    /// [`Track::images`] when done with them.
    pub images: Vec<Vec<u8>>,
}

/// What writing a frame left.
struct Written {
    files: Vec<PathBuf>,
    images: Vec<Vec<u8>>,
    /// Half-float samples clamped.
    saturated: usize,
    /// Colour values clamped to finite ones ([`film::clamp_to_finite`]).
    clamped: usize,
    /// Each model against the reference.
    differences: Option<FrameDifferences>,
}

impl Track<'_, '_> {
    /// Render `frame` over `film` and write its files.
    pub fn render_frame(&self, frame: u32, film: &mut Framebuffers) -> Result<Rendered> {
        let started = Instant::now();
        let plan = self.renderer.plan().frame(self.part.scene, frame);
        film.render(&self.renderer, &plan);
        let rendered = Instant::now();
        let written = self.write_frame(&plan, film)?;
        let record = FrameRecord {
            frame,
            lights: FrameLights::One(metadata::lights(&plan)),
            files: (written.files.iter())
                .map(|f| relative(f, self.part.layout.dir()))
                .collect(),
            render_ms: (rendered - started).as_secs_f64() * 1e3,
            write_ms: rendered.elapsed().as_secs_f64() * 1e3,
            saturated: written.saturated,
            clamped: written.clamped,
            differences: written.differences,
            resumed: false,
        };
        Ok(Rendered {
            record,
            images: written.images,
        })
    }

    /// The records of the frames `survey` found done earlier and not
    /// rendered now (`rendered`).
    pub fn kept_records(&self, survey: &Survey, rendered: &[FrameRecord]) -> Vec<FrameRecord> {
        let (scene, layout, labels) = (self.part.scene, &self.part.layout, &self.part.labels);
        (survey.done.keys())
            .filter(|frame| !rendered.iter().any(|r| r.frame == **frame))
            .map(|&frame| {
                let plan = self.renderer.plan().frame(scene, frame);
                let listed = survey.done.get(&frame).cloned().flatten();
                let files = resume::frame_files(scene, labels, layout, frame);
                FrameRecord {
                    frame,
                    lights: FrameLights::One(metadata::lights(&plan)),
                    files: files.iter().map(|f| relative(f, layout.dir())).collect(),
                    render_ms: 0.0,
                    write_ms: 0.0,
                    saturated: 0,
                    clamped: 0,
                    differences: FrameDifferences::from_entry(listed.as_ref(), labels),
                    resumed: true,
                }
            })
            .collect()
    }

    /// Clamp `film` to finite values, then write it, frame `frame` of this
    /// part: its EXR, its PNGs and its viewer script; measure its models'
    /// differences. The clamp, the tone map and the EXR's blocks are one
    /// pass over the frame's rows ([`output::frame`]).
    fn write_frame(&self, frame: &FramePlan, film: &mut Framebuffers) -> Result<Written> {
        let (scene, layout) = (self.part.scene, &self.part.layout);
        let plan = self.renderer.plan();
        let mut files = Vec::new();
        let mut saturated = 0;
        let exr = scene.output.exr.map(|precision| {
            let attributes = [metadata::exr_attribute(scene, plan, frame, &self.part.hash)];
            let compression = output::exr::DEFAULT_COMPRESSION;
            FrameEncoder::new(film, &plan.labels, precision, compression, &attributes)
        });
        let measured = plan.labels.len() > 1 && scene.output.viewer;
        let tone = (scene.output.png || (measured && scene.output.flip)).then_some(&self.encoder);
        let exr_error = |source| Error::Exr {
            path: layout.exr(frame.frame),
            source,
        };
        let images = self.images.take().unwrap_or_default();
        let encoded = output::frame::encode(film, exr.as_ref(), tone, images).map_err(exr_error)?;
        if let Some(exr) = exr {
            let path = layout.exr(frame.frame);
            output::write_atomically(&path, |temporary| {
                let report = exr
                    .finish(encoded.exr_blocks, temporary)
                    .map_err(exr_error)?;
                saturated = report.saturated;
                Ok::<(), Error>(())
            })
            .map_err(|e| with_path(e, &path))?;
            files.push(path);
        }
        let images = encoded.images;
        let differences = measured.then(|| FrameDifferences {
            reference: self.reference,
            models: match scene.output.flip {
                true => film::differences(film, self.reference, &images),
                false => film::differences(film, self.reference, &[]),
            },
        });
        if scene.output.png {
            for (label, rgb) in plan.labels.iter().zip(&images) {
                let path = layout.png(label, frame.frame);
                output::write_atomically(&path, |temporary| {
                    output::png::write_rgb8(temporary, film.width, film.height, rgb).map_err(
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
        if scene.output.viewer {
            let path = layout.viewer(frame.frame);
            let precision = scene.output.exr.unwrap_or(ExrPrecision::Half);
            let script = output::viewer::frame::script(film, self.index, frame.frame, precision);
            output::write_atomically(&path, |temporary| std::fs::write(temporary, &script))
                .map_err(|source| Error::Io {
                    path: path.clone(),
                    source,
                })?;
            files.push(path);
        }
        Ok(Written {
            files,
            images,
            saturated,
            clamped: encoded.clamped,
            differences,
        })
    }
}
