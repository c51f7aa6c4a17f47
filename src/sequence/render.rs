//! One frame of a render: every part's frame ([`Track::render_frame`]),
//! then, for a comparison timeline, the grid step ([`super::grid`]); and
//! the record of the frame the render's own manifest lists.

use super::grid;
use super::metadata::{FrameLights, FrameRecord};
use super::relative;
use super::track::Track;
use crate::compare::ComparePlan;
use crate::error::Result;
use crate::film::Framebuffers;
use crate::output::layout::Layout;
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::time::Instant;

/// What every frame of one render shares.
pub(super) struct Render<'a, 's> {
    pub scene: &'s Scene,
    /// The comparison grid, for a comparison timeline.
    pub grid: Option<&'a ComparePlan>,
    pub tracks: &'a [Track<'a, 's>],
    /// The render's own files (its manifest, the grid frames).
    pub top: &'a Layout,
}

/// What one frame left: the render's record of it and each part's.
pub(super) struct Frame {
    pub top: FrameRecord,
    pub parts: Vec<FrameRecord>,
}

impl Render<'_, '_> {
    /// Render frame `frame` of every part over `films` and write its files,
    /// then its grid.
    pub fn frame(&self, frame: u32, films: &mut [Framebuffers]) -> Result<Frame> {
        let rendered = (self.tracks.iter().zip(films.iter_mut()))
            .map(|(track, film)| track.render_frame(frame, film))
            .collect::<Result<Vec<_>>>()?;
        let (parts, images): (Vec<_>, Vec<_>) =
            rendered.into_iter().map(|r| (r.record, r.images)).unzip();
        let grid_ms = match self.grid {
            None => 0.0,
            Some(plan) => {
                let started = Instant::now();
                let (tracks, top) = (self.tracks, self.top);
                grid::write_frame(self.scene, plan, tracks, top, frame, films, &images)?;
                started.elapsed().as_secs_f64() * 1e3
            }
        };
        for (track, images) in self.tracks.iter().zip(images) {
            track.images.give(images);
        }
        Ok(Frame {
            top: self.top_record(frame, &parts, grid_ms),
            parts,
        })
    }

    /// The render's record of frame `frame`: every part's files and the
    /// grid's, the lights (per variant, when there are variants), the
    /// parts' timings and `grid_ms` for the grid.
    pub fn top_record(&self, frame: u32, parts: &[FrameRecord], grid_ms: f64) -> FrameRecord {
        let mut files = Vec::new();
        let mut by_variant = BTreeMap::new();
        for (track, record) in self.tracks.iter().zip(parts) {
            let prefix = relative(track.part.layout.dir(), self.top.dir());
            files.extend(record.files.iter().map(|f| match prefix.as_str() {
                "" => f.clone(),
                prefix => format!("{prefix}/{f}"),
            }));
            if let FrameLights::One(lights) = &record.lights {
                by_variant.insert(track.part.slug.clone(), lights.clone());
            }
        }
        if self.grid.is_some() {
            files.push(relative(&self.top.compare_png(frame), self.top.dir()));
        }
        let lights = match (self.scene.variants.is_empty(), parts.first()) {
            (true, Some(record)) => record.lights.clone(),
            _ => FrameLights::ByVariant(by_variant),
        };
        FrameRecord {
            frame,
            lights,
            files,
            render_ms: parts.iter().map(|r| r.render_ms).sum(),
            write_ms: parts.iter().map(|r| r.write_ms).sum::<f64>() + grid_ms,
            saturated: parts.iter().map(|r| r.saturated).sum(),
            clamped: parts.iter().map(|r| r.clamped).sum(),
            // Without variants the render's manifest is the timeline's own;
            // with them, each variant's lists its differences.
            differences: match self.scene.variants.is_empty() {
                true => parts.first().and_then(|r| r.differences.clone()),
                false => None,
            },
            resumed: parts.iter().all(|r| r.resumed),
        }
    }
}
