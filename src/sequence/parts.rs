//! The parts of a render's output, and which of its frames are complete
//! on disk.
//!
//! A timeline's output has *parts*: each variant's own sequence in
//! `DIR/variants/SLUG/` (EXR, PNGs, manifest; made from the variant's own
//! timeline hash) or, without variants, the timeline's own sequence in
//! `DIR`. A comparison timeline (one with `variants` or `compare`) adds the
//! grid frames `DIR/png/compare/NAME.####.png`. A frame is complete when
//! every part has it complete (see [`resume`]) and, with a grid, its grid
//! frame is on disk and listed by a manifest of the timeline in `DIR` (a
//! PNG carries no hash: the manifest says which timeline made it).

use super::inputs::Inputs;
use super::resume::{self, Survey};
use crate::error::Result;
use crate::output::layout::Layout;
use crate::scene::Scene;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The folder of the variants' sequences in a comparison's directory.
pub const VARIANTS_FOLDER: &str = "variants";

/// One part: a variant's sequence (or the timeline's own, without variants).
#[derive(Clone, Debug)]
pub struct Part<'s> {
    /// The variant's name, as written; empty for the timeline itself.
    pub name: String,
    /// The variant's folder name; empty for the timeline itself.
    pub slug: String,
    /// The variant's scene (or the timeline's).
    pub scene: &'s Scene,
    /// Where its files go.
    pub layout: Layout,
    /// Its timeline hash, which its EXR headers and manifest carry.
    pub hash: String,
    /// Its model labels.
    pub labels: Vec<String>,
}

/// The parts of `scene`'s output in `dir`: one per variant, in order, or
/// the scene itself when it has none; their hashes cover the input files'
/// hashes `inputs` (None: schema 1's hashes, without them).
pub fn parts<'s>(scene: &'s Scene, dir: &Path, inputs: Option<&Inputs>) -> Vec<Part<'s>> {
    let mut list: Vec<(String, String, &Scene, PathBuf)> = (scene.variants.iter())
        .map(|v| {
            let slug = v.slug();
            let folder = dir.join(VARIANTS_FOLDER).join(&slug);
            (v.name.clone(), slug, &v.scene, folder)
        })
        .collect();
    if list.is_empty() {
        list.push((String::new(), String::new(), scene, dir.to_path_buf()));
    }
    list.into_iter()
        .map(|(name, slug, scene, folder)| Part {
            layout: Layout::new(&folder, &scene.name, scene.frames),
            hash: resume::timeline_hash_with(scene, inputs),
            labels: scene.models.iter().map(|m| m.label()).collect(),
            name,
            slug,
            scene,
        })
        .collect()
}

/// Every folder under `DIR/variants/`, sorted: the timeline's variants and
/// any other (a variant since removed from the timeline).
pub fn variant_folders(dir: &Path) -> Vec<PathBuf> {
    let entries = std::fs::read_dir(dir.join(VARIANTS_FOLDER));
    let mut folders: Vec<PathBuf> = (entries.into_iter().flatten())
        .filter_map(|entry| Some(entry.ok()?.path()))
        .filter(|path| path.is_dir())
        .collect();
    folders.sort();
    folders
}

/// What a render's directory holds of one timeline: every part's survey
/// and, with a grid, the grid frames.
#[derive(Debug, Default)]
pub struct PartsSurvey {
    /// Each part's survey, in the order of the parts.
    pub parts: Vec<Survey>,
    /// The frames whose grid frame is on disk and listed by a manifest of
    /// the timeline; None without a grid.
    pub grids: Option<BTreeSet<u32>>,
    /// With a grid, the frames that manifests of another timeline (an
    /// earlier version of this one) list in `DIR`: their grid frames are
    /// that timeline's. (A part's own stale frames are in its survey.)
    pub other_grids: BTreeSet<u32>,
    /// The damaged manifests of `DIR` passed over.
    pub warnings: Vec<String>,
}

impl PartsSurvey {
    /// Survey the frames `scope` of a timeline (hash `hash`, parts `parts`,
    /// its own files `top`, a grid if `has_grid`). Another timeline's files
    /// or manifests are an error unless `replace`, as in [`resume::survey`].
    pub fn new(
        parts: &[Part<'_>],
        has_grid: bool,
        top: &Layout,
        hash: &str,
        scope: &[u32],
        replace: bool,
    ) -> Result<PartsSurvey> {
        let surveys = (parts.iter())
            .map(|p| resume::survey(p.scene, &p.labels, &p.layout, &p.hash, scope, replace))
            .collect::<Result<Vec<_>>>()?;
        let listed = resume::listed_frames(top.dir(), hash, replace)?;
        let grids = has_grid.then(|| {
            (scope.iter().copied())
                .filter(|f| {
                    listed.entries.contains_key(f) && resume::complete_png(&top.compare_png(*f))
                })
                .collect()
        });
        Ok(PartsSurvey {
            parts: surveys,
            grids,
            other_grids: match has_grid {
                true => listed.other,
                false => BTreeSet::new(),
            },
            warnings: listed.warnings,
        })
    }

    /// Whether another timeline made some of frame `frame`'s files.
    pub fn stale(&self, frame: u32) -> bool {
        self.other_grids.contains(&frame) || self.parts.iter().any(|s| s.stale.contains(&frame))
    }

    /// Every damaged manifest passed over, the render's own and the parts'.
    pub fn warnings(&self) -> Vec<String> {
        // Without variants the one part's directory is the comparison's.
        let mut all: Vec<String> = Vec::new();
        for warning in self
            .warnings
            .iter()
            .chain(self.parts.iter().flat_map(|s| &s.warnings))
        {
            if !all.contains(warning) {
                all.push(warning.clone());
            }
        }
        all
    }

    /// Whether frame `frame` is complete: every part's files and the grid.
    pub fn done(&self, frame: u32) -> bool {
        (self.grids.as_ref()).is_none_or(|grids| grids.contains(&frame))
            && self.parts.iter().all(|s| s.done.contains_key(&frame))
    }
}
