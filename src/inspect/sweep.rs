//! `hilight lobe --sweep A-B`: the polar lobe plot (Figures 5 and 6) at
//! every whole degree of incidence from A to B, one frame per degree,
//! encoded as a movie like the comparison movies.
//!
//! Each frame is scaled to its own curves: Torrance-Sparrow's grazing peak
//! grows a hundredfold from 0° to 89°, so one scale for the sweep would
//! leave most frames a dot; the extent changes continuously with the
//! incidence, so the zoom is smooth, and the axes' ticks give the values.

use super::lobe::{self, LobeRequest};
use crate::error::{Error, Result};
use crate::output::lobe_plot;
use crate::output::movie::{self, FrameSequence};
use crate::output::{layout::Layout, write_atomically};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// What a sweep wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// The movie (MP4, or GIF without ffmpeg).
    pub movie: PathBuf,
    /// Frames written.
    pub frames: usize,
    /// Whether ffmpeg was found.
    pub ffmpeg: bool,
}

/// Render the sweep of `request`'s models and material over incidences
/// `first..=last` degrees into `DIR/png/lobe/lobe.####.png` (frame 1 at
/// `first` degrees) and
/// `DIR/lobe-sweep.mp4` (`.gif` without ffmpeg), at `fps`.
pub fn run(
    request: &LobeRequest,
    (first, last): (u32, u32),
    dir: &Path,
    fps: f32,
) -> Result<SweepReport> {
    let spec = lobe::LobeSpec {
        incidences_deg: (first..=last).map(|d| d as f32).collect(),
        ..request.spec.clone()
    };
    let lobes = lobe::sample(&spec)?;
    let layout = Layout::new(dir, "lobe", lobes.len() as u32);
    lobes.par_iter().enumerate().try_for_each(|(index, lobe)| {
        let image = lobe_plot::render(std::slice::from_ref(lobe), &request.title)?;
        let path = layout.png("lobe", index as u32 + 1);
        write_atomically(&path, |temporary| {
            image
                .save_with_format(temporary, image::ImageFormat::Png)
                .map_err(std::io::Error::other)
        })
        .map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })
    })?;
    let ffmpeg = movie::find_program("ffmpeg");
    let frames = FrameSequence {
        pattern: layout.png_pattern("lobe"),
        first: 1,
        last: lobes.len() as u32,
        fps,
    };
    let stem = layout.beside("sweep", "mp4");
    let movie = movie::encode(&frames, ffmpeg.as_deref(), &stem).map_err(|source| Error::Io {
        path: stem.clone(),
        source,
    })?;
    Ok(SweepReport {
        movie,
        frames: lobes.len(),
        ffmpeg: ffmpeg.is_some(),
    })
}
