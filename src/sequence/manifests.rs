//! Writing a render's manifests: each variant's in its own folder (a
//! shard's own, for a shard), and the render's own in its directory, which
//! for a plain timeline, or a grid without variants, is the one part's.
//! Each lists the frames rendered now and the frames of its scope complete
//! on disk before.

use super::inputs::Inputs;
use super::manifest_path;
use super::metadata::{ExposureEntry, FrameRecord, Manifest, ManifestHead};
use super::parts::PartsSurvey;
use super::render::{Frame, Render};
use super::shard::{self, Shard};
use crate::error::{Error, Result};
use crate::output;
use crate::plan::SequencePlan;
use crate::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// What the manifests of one render record besides their frames.
pub(super) struct Manifests<'a> {
    /// The render's timeline hash.
    pub hash: &'a str,
    pub shard: Option<Shard>,
    pub wall: Duration,
    /// The display images' exposure, stops (chosen, with `exposure: "auto"`).
    pub exposure: f32,
    /// The timeline's input files, hashed.
    pub inputs: &'a Inputs,
    /// The directory the timeline's relative files are read from, absolute.
    pub base_dir: PathBuf,
}

impl Render<'_, '_> {
    /// Write each variant's manifest and the render's own: the frames
    /// rendered now (`done`) and those `survey` found complete before.
    pub fn write_manifests(
        &self,
        manifests: &Manifests,
        survey: &PartsSurvey,
        done: &[Frame],
    ) -> Result<()> {
        let mut kept_by_track = Vec::with_capacity(self.tracks.len());
        for (index, (track, part_survey)) in self.tracks.iter().zip(&survey.parts).enumerate() {
            let rendered: Vec<FrameRecord> = done.iter().map(|f| f.parts[index].clone()).collect();
            let kept = track.kept_records(part_survey, &rendered);
            // Without variants the one part's folder is the render's own.
            if !self.scene.variants.is_empty() {
                let path = manifest_path(&track.part.layout, manifests.shard);
                let all: Vec<FrameRecord> = rendered.iter().chain(&kept).cloned().collect();
                let plan = track.renderer.plan();
                let hash = &track.part.hash;
                write_manifest(track.part.scene, plan, manifests, hash, &path, &all)?;
            }
            kept_by_track.push(kept);
        }
        // The frames complete before and not rendered now, whole.
        let kept = (survey.parts.first().into_iter())
            .flat_map(|first| first.done.keys().copied())
            .filter(|&f| survey.done(f) && !done.iter().any(|d| d.top.frame == f))
            .filter_map(|frame| {
                let parts = (kept_by_track.iter())
                    .map(|kept| kept.iter().find(|r| r.frame == frame).cloned())
                    .collect::<Option<Vec<_>>>()?;
                Some(self.top_record(frame, &parts, 0.0))
            });
        let all: Vec<FrameRecord> = done.iter().map(|f| f.top.clone()).chain(kept).collect();
        let Some(plan) = self.tracks.first().map(|t| t.renderer.plan()) else {
            return Ok(());
        };
        let path = manifest_path(self.top, manifests.shard);
        write_manifest(self.scene, plan, manifests, manifests.hash, &path, &all)
    }
}

/// Write the manifest of `records` of `scene` (timeline hash `hash`) at
/// `path`.
fn write_manifest(
    scene: &Scene,
    plan: &SequencePlan,
    manifests: &Manifests,
    hash: &str,
    path: &Path,
    records: &[FrameRecord],
) -> Result<()> {
    let head = ManifestHead {
        hash: hash.to_owned(),
        base_dir: manifests.base_dir.clone(),
        inputs: manifests.inputs.of(scene),
        exposure: ExposureEntry {
            stops: manifests.exposure,
            auto: scene.output.auto_exposure,
        },
        shard: manifests.shard.map(shard::Shard::entry),
        wall_s: manifests.wall.as_secs_f64(),
    };
    let manifest = Manifest::new(scene, plan, head, records);
    // A struct of strings, numbers and JSON values always serializes.
    let text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    output::write_atomically(path, |temporary| std::fs::write(temporary, &text)).map_err(|source| {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}
