//! `hilight bench`: the speed of the trace+shade core, output off.
//!
//! Renders every frame of a timeline as `hilight render` does (frames in
//! parallel, bands of rows in parallel within a frame) but writes nothing,
//! several times, and reports the median. A model-shade is one model
//! evaluated at one sample that hit an object. [`growth`] times the same
//! core under overrides of the resolution, the samples and the models.

pub mod growth;

use crate::error::{Error, Result};
use crate::film::Pool;
use crate::plan::SequencePlan;
use crate::scene::Scene;
use crate::trace::build::build;
use crate::trace::render::Renderer;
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
}

/// Time `runs` renders of every frame of `scene`, writing nothing.
pub fn core_speed(scene: &Scene, runs: usize) -> Result<CoreSpeed> {
    let frames: Vec<u32> = (1..=scene.frames).collect();
    core_speed_of(scene, &frames, runs)
}

/// Time `runs` renders of `frames` of `scene`, writing nothing.
pub fn core_speed_of(scene: &Scene, frames: &[u32], runs: usize) -> Result<CoreSpeed> {
    let plan = SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })?;
    let renderer = Renderer::new(scene, &build(scene)?, plan);
    let mut runs_s = Vec::with_capacity(runs);
    let pool = Pool::default();
    let mut hits = 0.0;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let coverage: f64 = frames
            .par_iter()
            .map(|&frame| {
                // As a sequence renders: framebuffers reused from frame to frame.
                let mut film = pool.take().unwrap_or_else(|| renderer.framebuffers());
                renderer.render_into(&renderer.plan().frame(scene, frame), &mut film);
                let coverage = film.alpha.iter().map(|&a| f64::from(a)).sum::<f64>();
                pool.give(film);
                coverage
            })
            .sum();
        runs_s.push(start.elapsed().as_secs_f64());
        hits = coverage * f64::from(scene.samples);
    }
    let mut sorted = runs_s.clone();
    sorted.sort_by(f64::total_cmp);
    Ok(CoreSpeed {
        frames: frames.len() as u32,
        models: scene.models.len(),
        median_s: sorted[sorted.len() / 2],
        runs_s,
        hits,
    })
}
