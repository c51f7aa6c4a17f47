//! The measurement: every model's reference rendered first, then each of
//! its configurations frame by frame against it.

use super::configuration::{Configuration, KernelChoice, configurations};
use super::flicker::FlickerSum;
use super::front::{Judged, mark_pareto};
use super::metrics::{self, ImageError};
use super::progress::Progress;
use super::relative::{RelativeError, relative_error};
use super::{Options, Row, Tradeoff};
use crate::brdf::ModelKind;
use crate::error::{Error, Result};
use crate::film::{self, Framebuffers, ToneMap};
use crate::output::png::model_rgb8;
use crate::plan::{Kernel, SequencePlan};
use crate::scene::Scene;
use crate::trace::Renderer;
use crate::trace::build::build;
use crate::words::significant;
use std::time::Instant;

/// Measure every configuration of every model of `scene` on the frames
/// `options` names. Each model's reference is rendered once a frame and
/// kept for its configurations (one model's at a time); every other
/// configuration is rendered `runs` times a frame, the median time kept.
pub fn measure(scene: &Scene, options: &Options) -> Result<Tradeoff> {
    let frames = options.frames.resolve(scene.frames)?;
    let runs = options.runs.max(1);
    let models = models(scene);
    let renders: usize = models.iter().map(|&k| configurations(k).len()).sum();
    let progress = Progress::new(options.progress, (renders * frames.len()) as u64);
    let mut rows = Vec::new();
    for &kind in &models {
        rows.extend(measure_model(scene, kind, &frames, runs, &progress)?);
    }
    progress.finish();
    Ok(Tradeoff {
        scene: scene.name.clone(),
        frames,
        size: (scene.width, scene.height),
        runs,
        models,
        rows,
    })
}

/// The scene's models, each kind once, in the timeline's order (a
/// `torrance-sparrow-d1` stands for Torrance-Sparrow, whose options include
/// D1).
fn models(scene: &Scene) -> Vec<ModelKind> {
    let mut kinds = Vec::new();
    for spec in &scene.models {
        if !kinds.contains(&spec.kind) {
            kinds.push(spec.kind);
        }
    }
    kinds
}

/// The rows of one model, its reference first, the Pareto front marked.
fn measure_model(
    scene: &Scene,
    kind: ModelKind,
    frames: &[u32],
    runs: usize,
    progress: &Progress,
) -> Result<Vec<Row>> {
    let mut configurations = configurations(kind).into_iter();
    let mut rows = Vec::new();
    let mut reference = Vec::new();
    if let Some(configuration) = configurations.next() {
        let kernel = render_frames(scene, &configuration, frames, 1, progress, |_, frame| {
            reference.push(frame);
        })?;
        let mut totals = Totals::default();
        for (index, frame) in reference.iter().enumerate() {
            let previous = index.checked_sub(1).map(|i| reference[i].image.as_slice());
            totals.add(&reference, index, frame, previous);
        }
        rows.push(totals.row(configuration, kernel, progress));
    }
    for configuration in configurations {
        let mut totals = Totals::default();
        let mut previous: Option<Vec<u8>> = None;
        let kernel = render_frames(scene, &configuration, frames, runs, progress, |i, frame| {
            totals.add(&reference, i, &frame, previous.as_deref());
            previous = Some(frame.image);
        })?;
        rows.push(totals.row(configuration, kernel, progress));
    }
    let default_ms = rows.get(1).map_or(f64::NAN, |row| row.ms);
    for row in &mut rows {
        row.speedup = default_ms / row.ms;
    }
    mark_pareto(&mut rows, Judged::on(frames.len()));
    Ok(rows)
}

/// One frame as a configuration rendered it.
struct Frame {
    /// The tone-mapped 8-bit image, what its PNG frame would hold.
    image: Vec<u8>,
    /// The linear values (one model) and the coverage.
    film: Framebuffers,
    /// The median of its runs, milliseconds.
    ms: f64,
}

/// A configuration's measures over the frames so far.
#[derive(Default)]
struct Totals {
    times: Vec<f64>,
    /// The worst frame's PSNR and max |Δ|, and the sum of the frames' ꟻLIP.
    image: Option<ImageError>,
    flip_sum: f64,
    relative: RelativeError,
    flicker: FlickerSum,
}

impl Totals {
    /// Add frame `index` of the run, `test`, against `reference[index]`;
    /// `previous` is the test's image of the frame before, if any.
    fn add(&mut self, reference: &[Frame], index: usize, test: &Frame, previous: Option<&[u8]>) {
        let expected = &reference[index];
        let (width, height) = (test.film.width, test.film.height);
        let error = metrics::measure(&expected.image, &test.image, width, height);
        self.flip_sum += error.flip;
        self.image = Some(match self.image {
            None => error,
            Some(worst) => ImageError {
                psnr_db: worst.psnr_db.min(error.psnr_db),
                max_abs: worst.max_abs.max(error.max_abs),
                flip: 0.0,
            },
        });
        let relative = relative_error(
            (&expected.film.color, &expected.film.alpha),
            (&test.film.color, &test.film.alpha),
        );
        self.relative = self.relative.max(relative);
        if let (Some(before), Some(previous)) = (index.checked_sub(1), previous) {
            self.flicker.add(
                (&reference[before].image, &expected.image),
                (previous, &test.image),
            );
        }
        self.times.push(test.ms);
    }

    /// The row of `configuration`, reported to `progress`.
    fn row(mut self, configuration: Configuration, kernel: Kernel, progress: &Progress) -> Row {
        self.times.sort_by(f64::total_cmp);
        let frames = self.times.len().max(1) as f64;
        let ms = self.times.get(self.times.len() / 2).copied().unwrap_or(0.0);
        let error = ImageError {
            flip: self.flip_sum / frames,
            ..self.image.unwrap_or(ImageError {
                psnr_db: f64::INFINITY,
                max_abs: 0,
                flip: 0.0,
            })
        };
        progress.measured(&format!(
            "{} {}: {} ms/frame, ꟻLIP {:.4}, worst relative error {:.3}",
            configuration.spec.kind.name(),
            configuration.name,
            significant(ms, 3),
            error.flip,
            self.relative.worst()
        ));
        Row {
            configuration,
            kernel,
            ms,
            speedup: 1.0,
            error,
            relative: self.relative,
            flicker: self.flicker.flicker(),
            pareto: false,
        }
    }
}

/// `scene` as `configuration` renders it: its sampling and its one model.
fn configured(scene: &Scene, configuration: &Configuration) -> Scene {
    Scene {
        samples: configuration.sampling,
        specular_filter: configuration.specular_filter,
        models: vec![configuration.spec],
        ..scene.clone()
    }
}

/// Render `frames` of `scene` as `configuration` says, each `runs` times,
/// handing each frame to `each` in order (with its index); the kernel that
/// rendered them.
fn render_frames(
    scene: &Scene,
    configuration: &Configuration,
    frames: &[u32],
    runs: usize,
    progress: &Progress,
    mut each: impl FnMut(usize, Frame),
) -> Result<Kernel> {
    let scene = configured(scene, configuration);
    let plan = match configuration.kernel {
        KernelChoice::Planned => SequencePlan::new(&scene),
        KernelChoice::General => SequencePlan::general(&scene),
        KernelChoice::GeneralF64 => SequencePlan::general_f64(&scene),
    }
    .map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let kernel = plan.kernel;
    let renderer = Renderer::new(&scene, &build(&scene)?, plan);
    let encoder = ToneMap::of(&scene.output).encoder();
    for (index, &frame) in frames.iter().enumerate() {
        let frame_plan = renderer.plan().frame(&scene, frame);
        let mut film = Framebuffers::for_renderer(&renderer);
        let mut times: Vec<f64> = (0..runs.max(1))
            .map(|_| {
                let start = Instant::now();
                film.render(&renderer, &frame_plan);
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        film::clamp_to_finite(&mut film);
        progress.rendered(&format!(
            "{} {}, frame {frame}",
            configuration.spec.kind.name(),
            configuration.name
        ));
        let image = model_rgb8(&film, 0, &encoder);
        let ms = times[times.len() / 2];
        each(index, Frame { image, film, ms });
    }
    Ok(kernel)
}

/// Frame `frame` of `scene` as `configuration` renders it (finite values,
/// as a sequence writes them): one model's linear values and the coverage.
pub fn render(scene: &Scene, configuration: &Configuration, frame: u32) -> Result<Framebuffers> {
    let mut film = None;
    let progress = Progress::new(false, 1);
    render_frames(scene, configuration, &[frame], 1, &progress, |_, f| {
        film = Some(f.film);
    })?;
    film.ok_or_else(|| Error::Internal("a frame rendered no film".into()))
}
