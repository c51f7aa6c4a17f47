//! `hilight bench`: the speed of the trace+shade core, output off.
//!
//! Renders every frame of a timeline as `hilight render` does (frames in
//! parallel, bands of rows in parallel within a frame) but writes nothing,
//! several times, and reports the median. A model-shade is one model
//! evaluated at one sample that hit an object. The one-time setup (the
//! world's build and, where the plan caches it, the trace of the primary
//! visibility) is timed apart from the frames. [`growth`] times the same
//! core under overrides of the resolution, the samples and the models.

pub mod growth;

use crate::error::{Error, Result};
use crate::film::{Framebuffers, Pool};
use crate::plan::{SequencePlan, Visibility};
use crate::scene::Scene;
use crate::trace::Renderer;
use crate::trace::build::build;
use crate::words::{count, significant};
use rayon::prelude::*;
use std::time::Instant;

/// The core's measured speed.
#[derive(Clone, Debug, PartialEq)]
pub struct CoreSpeed {
    /// Frames per run.
    pub frames: u32,
    /// Models per frame.
    pub models: usize,
    /// Median wall time of one run over all frames, seconds.
    pub median_s: f64,
    /// Every run's wall time, seconds.
    pub runs_s: Vec<f64>,
    /// Samples that hit an object, per run.
    pub hits: f64,
    /// The one-time setup before the first frame, seconds: the world built
    /// and, where the plan caches it, the primary visibility traced.
    pub setup_s: f64,
    /// Whether the frames shaded a visibility traced once.
    pub traced_once: bool,
}

/// How the timed frames trace their primary visibility.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tracing {
    /// As the plan decides (once per sequence where it can).
    Planned,
    /// Every frame ([`SequencePlan::traced_per_frame`]).
    PerFrame,
}

impl CoreSpeed {
    /// Model-shades per second at the median.
    pub fn shades_per_s(&self) -> f64 {
        self.hits * self.models as f64 / self.median_s
    }

    /// Milliseconds per frame at the median.
    pub fn ms_per_frame(&self) -> f64 {
        self.median_s * 1e3 / f64::from(self.frames)
    }

    /// The line `hilight bench` prints for `name` on `threads` threads.
    pub fn report(&self, name: &str, threads: usize) -> String {
        let runs: Vec<String> = self.runs_s.iter().map(|s| significant(*s, 3)).collect();
        format!(
            "{name}: {} × {}, output off, {threads} threads: median {} s ({} ms/frame), \
             {} million model-shades/s; runs [{}] s; setup {} s ({})",
            count(u64::from(self.frames), "frame"),
            count(self.models as u64, "model"),
            significant(self.median_s, 3),
            significant(self.ms_per_frame(), 3),
            significant(self.shades_per_s() / 1e6, 3),
            runs.join(", "),
            significant(self.setup_s, 3),
            if self.traced_once {
                "world built, visibility traced once"
            } else {
                "world built; visibility traced every frame"
            }
        )
    }
}

/// The sum of a frame's coverage, the bench's own work inside the timed
/// runs: in eight running sums, so that each add does not wait for the one
/// before (one add at a time, it was 5 % of a cached sphere frame).
fn total(coverage: &[f32]) -> f64 {
    let mut sums = [0.0; 8];
    let chunks = coverage.chunks_exact(sums.len());
    let rest: f64 = chunks.remainder().iter().map(|&a| f64::from(a)).sum();
    for chunk in chunks {
        for (sum, &a) in sums.iter_mut().zip(chunk) {
            *sum += f64::from(a);
        }
    }
    sums.iter().sum::<f64>() + rest
}

/// Time `runs` renders of every frame of `scene`, writing nothing.
pub fn core_speed(scene: &Scene, runs: usize) -> Result<CoreSpeed> {
    let frames: Vec<u32> = (1..=scene.frames).collect();
    core_speed_of(scene, &frames, runs, Tracing::Planned)
}

/// Time `runs` renders of `frames` of `scene`, writing nothing, tracing as
/// `tracing` says.
pub fn core_speed_of(
    scene: &Scene,
    frames: &[u32],
    runs: usize,
    tracing: Tracing,
) -> Result<CoreSpeed> {
    let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let plan = match tracing {
        Tracing::Planned => plan,
        Tracing::PerFrame => plan.traced_per_frame(),
    };
    let traced_once = matches!(plan.visibility, Visibility::Cached { .. });
    let setup = Instant::now();
    let renderer = Renderer::new(scene, &build(scene)?, plan);
    let setup_s = setup.elapsed().as_secs_f64();
    let mut runs_s = Vec::with_capacity(runs);
    let pool = Pool::default();
    let mut hits = 0.0;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let coverage: f64 = frames
            .par_iter()
            .map(|&frame| {
                // As a sequence renders: framebuffers reused from frame to frame.
                let mut film =
                    (pool.take()).unwrap_or_else(|| Framebuffers::for_renderer(&renderer));
                film.render(&renderer, &renderer.plan().frame(scene, frame));
                let coverage = total(&film.alpha);
                pool.give(film);
                coverage
            })
            .sum();
        runs_s.push(start.elapsed().as_secs_f64());
        hits = coverage * f64::from(scene.samples.per_pixel());
    }
    let mut sorted = runs_s.clone();
    sorted.sort_by(f64::total_cmp);
    Ok(CoreSpeed {
        frames: frames.len() as u32,
        models: scene.models.len(),
        median_s: sorted[sorted.len() / 2],
        runs_s,
        hits,
        setup_s,
        traced_once,
    })
}
