//! What an output directory already holds: which frames of this timeline
//! are complete on disk (so `--resume` can skip them and the manifest can
//! list them), which hold another timeline's frames (which a render
//! refuses to overwrite unless `--resume` or `--force` asks it to replace
//! them), and the temporary files an earlier, killed render left behind.
//!
//! A timeline is identified by its *timeline hash*: SHA-256 of the hilight
//! version, the resolved timeline ([`Scene::resolved_json`]) without
//! `output.dir`, and each input file's name and content hash
//! ([`super::inputs`]; a timeline naming no file hashes as in schema 1).
//! The version is included because another version of the
//! renderer may shade the same timeline differently, and a sequence must not
//! mix the two; `output.dir` is left out because where the frames go does
//! not change them (`--out` overrides it anyway). The hash is written in the
//! manifest (`timeline_hash`) and in every EXR's `hilight` header attribute.
//!
//! A frame counts as done when every file it should have exists and it was
//! made from this timeline: its EXR's header says so, or (when the timeline
//! writes no EXR) a manifest of this timeline in the directory lists it.

use super::inputs::Inputs;
use super::metadata::{EXR_SCHEMA, ExrHeader, FrameEntry};
use crate::error::{Error, Result};
use crate::output::{self, layout::Layout};
use crate::scene::Scene;
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// The timeline hash of `scene` (lower-case hex), as described in the
/// module documentation, with its input files as they are now.
pub fn timeline_hash(scene: &Scene) -> String {
    timeline_hash_with(scene, Some(&Inputs::read(scene)))
}

/// The timeline hash of `scene` with its input files' hashes `inputs`;
/// None hashes as schema 1 did, without them.
pub fn timeline_hash_with(scene: &Scene, inputs: Option<&Inputs>) -> String {
    let mut resolved = scene.resolved_json();
    if let Some(output) = resolved.get_mut("output").and_then(Value::as_object_mut) {
        output.remove("dir");
    }
    let files = inputs.map(|i| i.hash_lines(scene)).unwrap_or_default();
    let text = format!("hilight {}\n{resolved}{files}", env!("CARGO_PKG_VERSION"));
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}

/// The files frame `frame` of `scene` is written to, EXR first, the
/// viewer's script last.
pub fn frame_files(scene: &Scene, labels: &[String], layout: &Layout, frame: u32) -> Vec<PathBuf> {
    let exr = scene.output.exr.map(|_| layout.exr(frame));
    let pngs = labels
        .iter()
        .filter(|_| scene.output.png)
        .map(|label| layout.png(label, frame));
    let viewer = scene.output.viewer.then(|| layout.viewer(frame));
    exr.into_iter().chain(pngs).chain(viewer).collect()
}

/// What an EXR must be to count as frame `frame` of a timeline.
pub struct ExpectedExr<'a> {
    /// Width and height in pixels.
    pub size: (usize, usize),
    /// The model labels, whose layers it holds.
    pub labels: &'a [String],
    /// The frame number its name says.
    pub frame: u32,
    /// The timeline hash its header must carry.
    pub hash: &'a str,
}

/// What the header of an EXR says it is.
#[derive(Clone, Debug, PartialEq)]
pub enum ExrCheck {
    /// The expected frame, whole (as far as the header and the block table
    /// tell: the pixels are not decoded).
    Frame,
    /// A frame made from another timeline (its header carries another hash).
    OtherTimeline,
    /// Not the expected frame: unreadable, cut short, bytes appended, other
    /// channels or size, or another frame's header (a file renamed).
    Damaged(String),
}

/// Check the EXR at `path` against `expected` from its header alone.
pub fn check_exr(path: &Path, expected: &ExpectedExr) -> ExrCheck {
    let header = match output::exr::read_header(path, "hilight") {
        Ok(header) => header,
        Err(error) => return ExrCheck::Damaged(error.to_string()),
    };
    let Some(text) = header.attribute.as_deref() else {
        return ExrCheck::Damaged("its header has no hilight attribute".into());
    };
    let frame: ExrHeader = match serde_json::from_str(text) {
        Ok(frame) => frame,
        Err(error) => {
            return ExrCheck::Damaged(format!("its hilight attribute is not a frame's: {error}"));
        }
    };
    // A newer hilight's frame carries another version, hence another hash.
    if frame.timeline_hash != expected.hash || frame.schema > EXR_SCHEMA {
        return ExrCheck::OtherTimeline;
    }
    let channels = output::exr::channel_names(expected.labels);
    let (w, h) = header.size;
    let (width, height) = expected.size;
    if header.size != expected.size || header.channels != channels {
        return ExrCheck::Damaged(format!(
            "{w}×{h} with channels {}, not {width}×{height} with {}",
            header.channels.join(" "),
            channels.join(" ")
        ));
    }
    if frame.frame != expected.frame {
        return ExrCheck::Damaged(format!(
            "its header says frame {}, not {}",
            frame.frame, expected.frame
        ));
    }
    if header.trailing > 0 {
        return ExrCheck::Damaged(format!("{} bytes follow its last block", header.trailing));
    }
    ExrCheck::Frame
}

/// Whether the PNG at `path` is there and ends as a PNG written whole does
/// (no bytes appended).
pub fn complete_png(path: &Path) -> bool {
    output::png::ends_cleanly(path).unwrap_or(false)
}

/// What a directory holds of one timeline.
#[derive(Debug, Default)]
pub struct Survey {
    /// Frames complete on disk and made from this timeline, with their entry
    /// in an earlier manifest of it when there is one.
    pub done: BTreeMap<u32, Option<FrameEntry>>,
    /// Frames whose files (or whose manifest entry, for a timeline without
    /// EXR) another timeline made: an earlier version of this one, to be
    /// rendered again.
    pub stale: BTreeSet<u32>,
    /// What the caller should tell the user: the damaged manifests passed
    /// over.
    pub warnings: Vec<String>,
}

/// Survey `layout`'s directory for the frames `scope` of `scene` (hash
/// `hash`). Another timeline's manifest or frame there is an error unless
/// `replace` (`--resume`, `--force`): then its frames are stale.
pub fn survey(
    scene: &Scene,
    labels: &[String],
    layout: &Layout,
    hash: &str,
    scope: &[u32],
    replace: bool,
) -> Result<Survey> {
    let listed = listed_frames(layout.dir(), hash, replace)?;
    let mut survey = Survey {
        warnings: listed.warnings,
        ..Survey::default()
    };
    for &frame in scope {
        let files = frame_files(scene, labels, layout, frame);
        let expected = ExpectedExr {
            size: (scene.width as usize, scene.height as usize),
            labels,
            frame,
            hash,
        };
        let made_here = match scene.output.exr {
            Some(_) => match files.first().filter(|p| p.is_file()) {
                Some(path) => match check_exr(path, &expected) {
                    ExrCheck::Frame => true,
                    ExrCheck::OtherTimeline if !replace => {
                        return Err(conflict(layout.dir(), path));
                    }
                    ExrCheck::OtherTimeline => {
                        survey.stale.insert(frame);
                        false
                    }
                    ExrCheck::Damaged(_) => false,
                },
                None => false,
            },
            None => {
                if listed.other.contains(&frame) && !listed.entries.contains_key(&frame) {
                    survey.stale.insert(frame);
                }
                listed.entries.contains_key(&frame)
            }
        };
        let pngs = files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "png"));
        if made_here && pngs.into_iter().all(|f| complete_png(f)) {
            survey
                .done
                .insert(frame, listed.entries.get(&frame).cloned());
        }
    }
    Ok(survey)
}

/// What the manifests of a directory list.
#[derive(Debug, Default)]
pub struct Listed {
    /// The frames listed by manifests of the timeline, with their entries.
    pub entries: BTreeMap<u32, FrameEntry>,
    /// The frames listed by manifests of another timeline (passed over).
    pub other: BTreeSet<u32>,
    /// The damaged manifests passed over, and what becomes of them.
    pub warnings: Vec<String>,
}

/// The frames listed by the manifests in `dir` (`manifest.json` and the
/// shards') made from timeline `hash`, with their entries; a manifest of
/// another timeline is an error unless `replace` (then it is passed over,
/// its frames listed as `other`). A damaged manifest is passed over with a
/// warning: its frames are found again from their files, and the render
/// writes it anew.
pub fn listed_frames(dir: &Path, hash: &str, replace: bool) -> Result<Listed> {
    let mut paths = super::shard::shard_manifests(dir).unwrap_or_default();
    paths.push(dir.join("manifest.json"));
    let mut listed = Listed::default();
    for path in paths.iter().filter(|p| p.exists()) {
        let manifest = match super::shard::read_manifest(path) {
            Ok(manifest) => manifest,
            Err(Error::Incomplete(why)) => {
                listed.warnings.push(format!(
                    "{why}: it is rebuilt from the frames on disk (their EXR headers say which \
                     timeline made them)"
                ));
                continue;
            }
            Err(error) => return Err(error),
        };
        let frames = manifest
            .frames
            .into_iter()
            .map(|entry| (entry.frame, entry));
        if manifest.timeline_hash == hash {
            listed.entries.extend(frames);
        } else if replace {
            listed.other.extend(frames.map(|(frame, _)| frame));
        } else {
            return Err(conflict(dir, path));
        }
    }
    Ok(listed)
}

fn conflict(dir: &Path, file: &Path) -> Error {
    Error::Input(format!(
        "{} holds another timeline's render ({} was not made from this timeline and its input \
         files, or by this version of hilight): render into another directory with --out DIR, pass --resume to \
         finish it as this timeline's (rendering its other frames again), or --force to \
         render over it",
        dir.display(),
        file.display()
    ))
}

/// Remove the temporary files (`.NAME.PID.tmp`) that a killed render left
/// beside `files`: only theirs, so that other processes rendering other
/// frames into the same directory (shards) are left alone. Returns how many
/// were removed.
pub fn remove_leftovers(files: &[PathBuf]) -> usize {
    let mut wanted: HashMap<&Path, BTreeSet<&str>> = HashMap::new();
    for file in files {
        if let (Some(parent), Some(name)) =
            (file.parent(), file.file_name().and_then(|n| n.to_str()))
        {
            wanted.entry(parent).or_default().insert(name);
        }
    }
    let mut removed = 0;
    for (dir, names) in wanted {
        let Ok(entries) = std::fs::read_dir(dir) else {
            continue;
        };
        for entry in entries.filter_map(std::result::Result::ok) {
            let name = entry.file_name();
            let target = name.to_str().and_then(output::temporary_target);
            // A leftover that cannot be removed is harmless: it is hidden and
            // no reader of the sequence picks it up.
            if target.is_some_and(|t| names.contains(t))
                && std::fs::remove_file(entry.path()).is_ok()
            {
                removed += 1;
            }
        }
    }
    removed
}
