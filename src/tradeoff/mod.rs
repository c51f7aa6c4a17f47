//! `hilight tradeoff`: speed against accuracy, measured on one frame.
//!
//! A reference is rendered first: [`REFERENCE_SAMPLES`] stratified samples
//! per pixel of the scene's Torrance-Sparrow model in its most accurate form
//! (D3, exact Fresnel, shaded in f64 with F per pixel). Then each cheaper [`Configuration`] is rendered
//! `runs` times (the median time is kept) and its tone-mapped 8-bit image,
//! what a PNG frame would hold, is compared with the reference's by PSNR,
//! maximum absolute error and mean ꟻLIP ([`metrics`]). The speed-up is
//! relative to the default configuration: one sample, D3, exact Fresnel,
//! the kernel [`SequencePlan::new`] chooses, shading in f32. Among the
//! options is the same frame shaded in f64 ([`Kernel::GeneralF64`]), which
//! measures what f32 shading costs in accuracy.

pub mod metrics;
pub mod plot;
mod table;

pub use table::{csv, markdown};

use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use crate::error::{Error, Result};
use crate::film::{Framebuffers, ToneMap};
use crate::output::png::model_rgb8;
use crate::plan::{Kernel, SequencePlan};
use crate::scene::{Sampling, Scene};
use crate::trace::Renderer;
use crate::trace::build::build;
use metrics::ImageError;
use std::path::Path;
use std::time::Instant;

/// Samples per pixel of the reference image.
pub const REFERENCE_SAMPLES: u32 = 256;

/// One way of rendering the frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// A short name for tables and the plot.
    pub name: String,
    /// Samples per pixel.
    pub samples: u32,
    /// The model with its distribution and Fresnel term.
    pub spec: ModelSpec,
    /// The kernel: the plan's choice, or one forced.
    pub kernel: KernelChoice,
}

/// Which kernel a [`Configuration`] renders with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelChoice {
    /// What [`SequencePlan::new`] chooses for the scene.
    Planned,
    /// The general kernel, even where a specialised one applies.
    General,
    /// The general kernel shading in f64.
    GeneralF64,
}

/// One configuration as measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was rendered.
    pub configuration: Configuration,
    /// The kernel that rendered it.
    pub kernel: Kernel,
    /// Median milliseconds for the frame.
    pub ms: f64,
    /// The default configuration's time divided by this one's.
    pub speedup: f64,
    /// The error against the reference.
    pub error: ImageError,
    /// On the Pareto front of time against ꟻLIP error: no other row is at
    /// least as fast and at least as accurate, and better in one.
    pub pareto: bool,
}

/// The whole measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Tradeoff {
    /// The scene's name.
    pub scene: String,
    /// The frame measured (1-based).
    pub frame: u32,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Runs per configuration.
    pub runs: usize,
    /// The reference first, then the default, then the cheaper options.
    pub rows: Vec<Row>,
}

/// The configurations measured, the reference first and the default second,
/// all of Torrance-Sparrow: the only model with a choice of D and F.
pub fn configurations() -> Vec<Configuration> {
    let exact = ModelSpec::new(ModelKind::TorranceSparrow);
    let with = |name: &str, samples, spec, kernel| Configuration {
        name: name.to_string(),
        samples,
        spec,
        kernel,
    };
    let distribution = |distribution| ModelSpec {
        distribution,
        ..exact
    };
    let schlick = ModelSpec {
        fresnel: FresnelKind::Schlick,
        ..exact
    };
    use KernelChoice::{General, GeneralF64, Planned};
    vec![
        with("reference", REFERENCE_SAMPLES, exact, GeneralF64),
        with("default (1 spp)", 1, exact, Planned),
        with("4 spp", 4, exact, Planned),
        with("16 spp", 16, exact, Planned),
        with("Schlick F", 1, schlick, Planned),
        with("D1", 1, distribution(Distribution::D1), Planned),
        with("D2", 1, distribution(Distribution::D2), Planned),
        with("general kernel", 1, exact, General),
        with("f64 shading", 1, exact, GeneralF64),
    ]
}

/// Measure every [`configurations`] entry on `frame` of `scene` (the
/// middle frame when None), `runs` times each (the reference once).
pub fn measure(scene: &Scene, frame: Option<u32>, runs: usize) -> Result<Tradeoff> {
    let frame = frame.unwrap_or(scene.frames.div_ceil(2));
    if !(1..=scene.frames).contains(&frame) {
        return Err(Error::Input(format!(
            "--frame {frame}: the timeline has frames 1 to {}",
            scene.frames
        )));
    }
    let runs = runs.max(1);
    let mut measured = configurations()
        .into_iter()
        .enumerate()
        .map(|(i, configuration)| {
            let runs = if i == 0 { 1 } else { runs };
            render(scene, &configuration, frame, runs).map(|r| (configuration, r))
        })
        .collect::<Result<Vec<_>>>()?;
    let reference = measured[0].1.image.clone();
    let default_ms = measured[1].1.ms;
    let (width, height) = (scene.width, scene.height);
    let mut rows: Vec<Row> = measured
        .drain(..)
        .map(|(configuration, rendered)| Row {
            configuration,
            kernel: rendered.kernel,
            ms: rendered.ms,
            speedup: default_ms / rendered.ms,
            error: metrics::measure(&reference, &rendered.image, width, height),
            pareto: false,
        })
        .collect();
    mark_pareto(&mut rows);
    Ok(Tradeoff {
        scene: scene.name.clone(),
        frame,
        size: (width, height),
        runs,
        rows,
    })
}

/// A configuration's tone-mapped image, its kernel and median time.
struct Rendered {
    image: Vec<u8>,
    kernel: Kernel,
    ms: f64,
}

/// Render `frame` of `scene` as `configuration` says, `runs` times.
fn render(
    scene: &Scene,
    configuration: &Configuration,
    frame: u32,
    runs: usize,
) -> Result<Rendered> {
    let scene = Scene {
        samples: Sampling::Stratified(configuration.samples),
        models: vec![configuration.spec],
        ..scene.clone()
    };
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
    let frame_plan = renderer.plan().frame(&scene, frame);
    let time = || {
        let start = Instant::now();
        let film = Framebuffers::rendered(&renderer, &frame_plan);
        (film, start.elapsed().as_secs_f64() * 1e3)
    };
    let (film, first) = time();
    let mut times: Vec<f64> = std::iter::once(first)
        .chain((1..runs).map(|_| time().1))
        .collect();
    times.sort_by(f64::total_cmp);
    Ok(Rendered {
        image: model_rgb8(&film, 0, &ToneMap::of(&scene.output).encoder()),
        kernel,
        ms: times[times.len() / 2],
    })
}

/// Set `pareto` on the rows no other row dominates in (time, ꟻLIP).
fn mark_pareto(rows: &mut [Row]) {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.ms, r.error.flip)).collect();
    for (row, &(ms, flip)) in rows.iter_mut().zip(&points) {
        row.pareto = !points
            .iter()
            .any(|&(m, f)| m <= ms && f <= flip && (m < ms || f < flip));
    }
}

/// Write `DIR/tradeoff.md`, `DIR/tradeoff.csv` and `DIR/tradeoff.png`.
pub fn write(tradeoff: &Tradeoff, dir: &Path) -> Result<()> {
    for (name, text) in [
        ("tradeoff.md", markdown(tradeoff)),
        ("tradeoff.csv", csv(tradeoff)),
    ] {
        let path = dir.join(name);
        crate::output::write_atomically(&path, |temporary| std::fs::write(temporary, &text))
            .map_err(|source| Error::Io { path, source })?;
    }
    let path = dir.join("tradeoff.png");
    let image = plot::render(tradeoff)?;
    crate::output::write_atomically(&path, |temporary| {
        image.save_with_format(temporary, image::ImageFormat::Png)
    })
    .map_err(|source| Error::Image { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(ms: f64, flip: f64) -> Row {
        Row {
            configuration: configurations().remove(0),
            kernel: Kernel::General,
            ms,
            speedup: 1.0,
            error: ImageError {
                psnr_db: 0.0,
                max_abs: 0,
                flip,
            },
            pareto: false,
        }
    }

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let mut rows = vec![row(10.0, 0.0), row(1.0, 0.2), row(2.0, 0.1), row(3.0, 0.15)];
        rows.push(row(1.0, 0.2)); // a tie dominates neither copy
        mark_pareto(&mut rows);
        let front: Vec<bool> = rows.iter().map(|r| r.pareto).collect();
        assert_eq!(front, [true, true, true, false, true]);
    }

    #[test]
    fn reference_first_and_default_second() {
        let all = configurations();
        assert_eq!(all[0].samples, REFERENCE_SAMPLES);
        assert_eq!(
            (all[1].samples, all[1].spec),
            (1, ModelSpec::new(ModelKind::TorranceSparrow))
        );
        let forced = |k| all.iter().filter(|c| c.kernel == k).count();
        assert_eq!(forced(KernelChoice::General), 1);
        assert_eq!(
            forced(KernelChoice::GeneralF64),
            2,
            "the reference and the f64 row"
        );
    }
}
