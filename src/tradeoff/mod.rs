//! `hilight tradeoff`: speed against accuracy, for every model of the
//! scene, on one frame or over a run of frames.
//!
//! Each model of the scene gets its own reference: the model in its most
//! accurate form, [`REFERENCE_SAMPLES`] stratified samples per pixel shaded
//! in f64 with F per pixel (for Torrance-Sparrow D3 and the exact Fresnel
//! term); see [`configurations`]. Then each cheaper [`Configuration`] of
//! the model is rendered `runs` times a frame (the median time is kept) and
//! compared with the reference: its tone-mapped 8-bit image, what a PNG
//! frame would hold, by PSNR, maximum absolute error and mean ꟻLIP
//! ([`metrics`]); its linear values by the worst error as a fraction of
//! max(1, reference value), on the rim and elsewhere ([`relative_error`]); and,
//! over a run of frames, its frame-to-frame changes against the
//! reference's ([`flicker()`]). The speed-up is relative to the model's
//! default configuration: one sample, the kernel [`SequencePlan::new`]
//! chooses, shading in f32. Among the options is the same frame shaded in
//! f64 ([`Kernel::GeneralF64`]), which measures what f32 shading costs.
//!
//! [`SequencePlan::new`]: crate::plan::SequencePlan::new
//! [`Kernel::GeneralF64`]: crate::plan::Kernel::GeneralF64

mod configuration;
mod flicker;
mod frames;
mod front;
mod measure;
pub mod metrics;
pub mod plot;
mod progress;
mod relative;
mod table;

pub use configuration::{
    Configuration, KernelChoice, REFERENCE_SAMPLES, configurations, reference,
};
pub use flicker::{Flicker, FlickerSum, flicker};
pub use frames::{FrameRun, Frames};
pub use front::Judged;
pub use measure::{measure, render};
pub use relative::{RelativeError, relative_error};
pub use table::{csv, markdown};

use crate::brdf::ModelKind;
use crate::error::{Error, Result};
use crate::plan::Kernel;
use metrics::ImageError;
use std::path::Path;

/// What to measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The frames.
    pub frames: Frames,
    /// Renders of each configuration a frame (the median time is kept;
    /// the reference is rendered once).
    pub runs: usize,
    /// Report progress on stderr.
    pub progress: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            frames: Frames::Middle,
            runs: 5,
            progress: false,
        }
    }
}

/// One configuration of one model as measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was rendered (its `spec` names the model).
    pub configuration: Configuration,
    /// The kernel that rendered it.
    pub kernel: Kernel,
    /// Milliseconds a frame: the median over the frames of each frame's
    /// median run.
    pub ms: f64,
    /// The model's default configuration's time divided by this one's.
    pub speedup: f64,
    /// The error of the 8-bit image against the reference: over a run of
    /// frames, the worst frame's PSNR and max |Δ|, and the frames' mean
    /// ꟻLIP.
    pub error: ImageError,
    /// The worst linear error as a fraction of max(1, value) over the
    /// frames.
    pub relative: RelativeError,
    /// Over a run of frames, the frame-to-frame changes against the
    /// reference's; None for one frame.
    pub flicker: Option<Flicker>,
    /// On the model's Pareto front of time against the error it is judged
    /// on ([`Judged`]: ꟻLIP for a frame, flicker over a run): no other row
    /// of the model is at least as fast and at least as accurate, and
    /// better in one.
    pub pareto: bool,
}

/// The whole measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Tradeoff {
    /// The scene's name.
    pub scene: String,
    /// The frames measured (1-based, consecutive).
    pub frames: Vec<u32>,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Runs per configuration and frame.
    pub runs: usize,
    /// The models measured, in the timeline's order.
    pub models: Vec<ModelKind>,
    /// Each model's rows in turn, its reference first and its default
    /// second.
    pub rows: Vec<Row>,
}

impl Tradeoff {
    /// The rows of `kind`.
    pub fn rows_of(&self, kind: ModelKind) -> impl Iterator<Item = &Row> {
        (self.rows.iter()).filter(move |row| row.configuration.spec.kind == kind)
    }

    /// The error the rows are judged on: flicker over a run of frames.
    pub fn judged(&self) -> Judged {
        Judged::on(self.frames.len())
    }

    /// "frame 24" or "frames 1–24".
    pub fn frames_label(&self) -> String {
        match (self.frames.first(), self.frames.last()) {
            (Some(first), Some(last)) if first != last => format!("frames {first}–{last}"),
            (Some(frame), _) => format!("frame {frame}"),
            _ => "no frame".to_string(),
        }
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
