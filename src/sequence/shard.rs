//! Frame shards: `--shard K/N` gives process K of N a deterministic, disjoint
//! part of the frames, so that N processes on N machines render the whole
//! sequence between them; `hilight manifest merge` joins their manifests.
//!
//! The partition is of the frames selected (all, or `--frames`), in order:
//! *interleaved* (the default) gives shard K the K-th, (K+N)-th, ... frames,
//! so every shard's frames spread over the whole movie and the shards finish
//! together even when some parts of the movie are slower to render;
//! *blocked* gives shard K one contiguous run (the frames at positions
//! ⌊(K−1)·M/N⌋ to ⌊K·M/N⌋ − 1 of the M selected), for tools that want
//! contiguous chunks. Either way each frame belongs to exactly one shard.

use super::metadata::{FrameEntry, Manifest, MergedTimings, SCHEMA, ShardEntry, Timings};
use crate::error::{Error, Result};
use crate::scene::MAX_FRAMES;
use crate::{input, output};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// How frames are dealt out to the shards.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShardMode {
    /// Shard K renders the K-th, (K+N)-th, (K+2N)-th ... selected frames.
    #[default]
    Interleaved,
    /// Shard K renders the K-th of N contiguous runs of the selected frames.
    Blocked,
}

/// Shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, 1..=count.
    pub index: u32,
    /// How many shards.
    pub count: u32,
    /// How the frames are dealt out.
    pub mode: ShardMode,
}

impl Shard {
    /// This shard's part of `frames` (which are in order).
    pub fn select(&self, frames: &[u32]) -> Vec<u32> {
        let (k, n) = (self.index as usize - 1, self.count as usize);
        match self.mode {
            ShardMode::Interleaved => frames.iter().skip(k).step_by(n).copied().collect(),
            ShardMode::Blocked => {
                let m = frames.len();
                frames[k * m / n..(k + 1) * m / n].to_vec()
            }
        }
    }

    /// The shard's manifest file name: `manifest.shard-K-of-N.json`.
    pub fn manifest_name(&self) -> String {
        format!("manifest.shard-{}-of-{}.json", self.index, self.count)
    }

    /// What the manifest records about the shard.
    pub fn entry(self) -> ShardEntry {
        ShardEntry {
            index: self.index,
            count: self.count,
            mode: self.mode,
        }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N` with 1 ≤ K ≤ N ≤ [`MAX_FRAMES`] (the mode is interleaved):
    /// more shards than a timeline can have frames would only be empty.
    fn from_str(text: &str) -> std::result::Result<Shard, String> {
        let parse = |part: &str| part.trim().parse::<u32>().ok();
        match text.split_once('/').map(|(k, n)| (parse(k), parse(n))) {
            Some((Some(index), Some(count)))
                if index >= 1 && index <= count && count <= MAX_FRAMES =>
            {
                Ok(Shard {
                    index,
                    count,
                    mode: ShardMode::Interleaved,
                })
            }
            _ => Err(format!(
                "`{text}` is not a shard K/N with 1 ≤ K ≤ N ≤ {MAX_FRAMES} (shard K of N, \
                 counted from 1)"
            )),
        }
    }
}

/// Whether `name` is a shard's manifest file name.
pub fn is_shard_manifest(name: &str) -> bool {
    shard_of_manifest(name).is_some()
}

/// The shard (K, N) whose manifest file name is `name`, if it is one.
fn shard_of_manifest(name: &str) -> Option<(u32, u32)> {
    let (k, n) = name
        .strip_prefix("manifest.shard-")?
        .strip_suffix(".json")?
        .split_once("-of-")?;
    Some((k.parse().ok()?, n.parse().ok()?))
}

/// The shard manifests in `dir`, sorted by name.
pub fn shard_manifests(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(std::result::Result::ok)
        .map(|entry| entry.path())
        .filter(|path| {
            path.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(is_shard_manifest)
        })
        .collect();
    paths.sort();
    Ok(paths)
}

/// Read the manifest at `path`. One that is not a manifest (not JSON, cut
/// short, a field missing or of another type) is damaged
/// ([`Error::Incomplete`]: a render was cut short, the output is to be
/// made again); one written by a newer hilight, not a regular file, or too
/// large is bad input.
pub fn read_manifest(path: &Path) -> Result<Manifest> {
    let text =
        input::read_text(path, input::MANIFEST_LIMIT, "a manifest").map_err(|e| match e {
            input::ReadError::Io { path, source } => Error::Io { path, source },
            refused => Error::Input(refused.to_string()),
        })?;
    /// The schema alone, read first: a newer layout is not damage.
    #[derive(Deserialize)]
    struct Schema {
        schema: u32,
    }
    if let Ok(Schema { schema }) = serde_json::from_str(&text)
        && schema > SCHEMA
    {
        return Err(Error::Input(format!(
            "{} was written by a newer hilight (manifest schema {schema}; this one reads \
             schema {SCHEMA}): use that version, or render into another directory",
            path.display()
        )));
    }
    serde_json::from_str(&text).map_err(|e| {
        Error::Incomplete(format!(
            "{} is damaged (it is not a manifest: {e})",
            path.display()
        ))
    })
}

/// The manifest recorded in `dir` and its path: `manifest.json`, else its
/// first shard manifest.
///
/// A directory that is not there is bad input ([`Error::Input`], exit 2);
/// one without a manifest, or with a damaged one, holds the output of a
/// render cut short (killed, or on a full disk): [`Error::Incomplete`]
/// (exit 3), to be finished with `render --resume`.
pub fn recorded_manifest(dir: &Path) -> Result<(PathBuf, Manifest)> {
    if !dir.is_dir() {
        return Err(Error::Input(format!(
            "{} is not a directory: give the output directory of a render",
            dir.display()
        )));
    }
    let merged = dir.join("manifest.json");
    let path = match merged.exists() {
        true => merged,
        false => shard_manifests(dir)?.into_iter().next().ok_or_else(|| {
            Error::Incomplete(format!(
                "{} holds no manifest: the render was cut short before writing it (finish it \
                 with `hilight render TIMELINE --out {} --resume`), or pass the timeline with \
                 --timeline FILE",
                dir.display(),
                dir.display()
            ))
        })?,
    };
    let manifest = read_manifest(&path).map_err(|error| match error {
        Error::Incomplete(why) => Error::Incomplete(format!(
            "{why}: pass the timeline with --timeline FILE, or rebuild the manifest with \
             `hilight render TIMELINE --out {} --resume`",
            dir.display()
        )),
        other => other,
    })?;
    Ok((path, manifest))
}

/// The shard manifests `paths` must be every shard of one shard count:
/// manifests of two counts (a stray one of an earlier render), or a shard
/// missing, make a merged manifest that lies ([`Error::Incomplete`]).
fn check_complete_shards(dir: &Path, paths: &[PathBuf]) -> Result<()> {
    let shards: Vec<(u32, u32)> = (paths.iter())
        .filter_map(|p| shard_of_manifest(p.file_name()?.to_str()?))
        .collect();
    let counts: std::collections::BTreeSet<u32> = shards.iter().map(|s| s.1).collect();
    if counts.len() > 1 {
        let names: Vec<String> = (paths.iter())
            .filter_map(|p| Some(p.file_name()?.to_string_lossy().into_owned()))
            .collect();
        return Err(Error::Incomplete(format!(
            "{} holds shard manifests of {} different shard counts ({}): remove those of \
             the other render, then merge",
            dir.display(),
            counts.len(),
            names.join(", ")
        )));
    }
    let Some(&count) = counts.first() else {
        return Ok(());
    };
    // Counted from the manifests present and named up to a few, so that a
    // file name claiming billions of shards is not a billion names.
    let present: std::collections::BTreeSet<u32> = (shards.iter())
        .filter(|&&(k, _)| (1..=count).contains(&k))
        .map(|&(k, _)| k)
        .collect();
    let missing = count as usize - present.len();
    if missing == 0 {
        return Ok(());
    }
    let mut named: Vec<String> = ((1..=count).filter(|k| !present.contains(k)))
        .take(MISSING_NAMED)
        .map(|k| format!("manifest.shard-{k}-of-{count}.json"))
        .collect();
    if missing > MISSING_NAMED {
        named.push(format!("and {} more", missing - MISSING_NAMED));
    }
    Err(Error::Incomplete(format!(
        "{} lacks {missing} of its {count} shard manifests ({}): render those shards (with \
         --resume), then merge",
        dir.display(),
        named.join(", ")
    )))
}

/// The missing shard manifests a merge's error names, at most.
const MISSING_NAMED: usize = 10;

/// What a merge did.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeReport {
    /// The merged manifest.
    pub path: PathBuf,
    /// The manifests read.
    pub inputs: usize,
    /// Frames listed in the merged manifest.
    pub frames: usize,
    /// The variants' directories of a comparison timeline merged too.
    pub variants: Vec<MergeReport>,
}

/// Join the shard manifests of `dir` (and its `manifest.json`, if made from
/// the same timeline) into `dir/manifest.json`: every frame once, sorted;
/// the shards' timings kept in a list. Manifests of different timelines are
/// an error naming both files. The shard manifests of a comparison
/// timeline's variants (`dir/variants/*/`) are merged likewise, each in its
/// own directory.
pub fn merge_manifests(dir: &Path) -> Result<MergeReport> {
    let mut report = merge_directory(dir)?;
    report.variants = (super::parts::variant_folders(dir).iter())
        .filter(|folder| shard_manifests(folder).is_ok_and(|m| !m.is_empty()))
        .map(|folder| merge_directory(folder))
        .collect::<Result<_>>()?;
    Ok(report)
}

/// That the shard manifest at `path` records the shard (K, N) its name
/// `named`, dealt out the same way as the shards before it (`mode`, the
/// first one's): a manifest under another shard's name would leave that
/// shard's frames out of the merge, and shards of two modes overlap.
fn check_recorded_shard(
    path: &Path,
    (k, n): (u32, u32),
    recorded: Option<&ShardEntry>,
    mode: &mut Option<ShardMode>,
) -> Result<()> {
    let Some(entry) = recorded.filter(|e| (e.index, e.count) == (k, n)) else {
        let what = recorded.map_or_else(
            || "no shard".to_owned(),
            |e| format!("shard {}/{}", e.index, e.count),
        );
        return Err(Error::Input(format!(
            "{} records {what}, not the shard {k}/{n} its name says: keep each shard's \
             manifest under its own name, or render shard {k}/{n} again",
            path.display()
        )));
    };
    let name = |mode: ShardMode| match mode {
        ShardMode::Interleaved => "interleaved",
        ShardMode::Blocked => "blocked",
    };
    match *mode {
        Some(first) if first != entry.mode => Err(Error::Input(format!(
            "{} dealt the frames out {} and the shards before it {}: render every shard \
             with one --shard-mode",
            path.display(),
            name(entry.mode),
            name(first)
        ))),
        _ => {
            *mode = Some(entry.mode);
            Ok(())
        }
    }
}

/// [`merge_manifests`] in one directory.
fn merge_directory(dir: &Path) -> Result<MergeReport> {
    let target = dir.join("manifest.json");
    let mut inputs = shard_manifests(dir)?;
    if inputs.is_empty() {
        return Err(Error::Input(format!(
            "{} holds no shard manifests (manifest.shard-K-of-N.json) to merge",
            dir.display()
        )));
    }
    check_complete_shards(dir, &inputs)?;
    if target.is_file() {
        inputs.insert(0, target.clone());
    }
    let manifests = inputs
        .iter()
        .map(|path| read_manifest(path).map(|m| (path, m)))
        .collect::<Result<Vec<_>>>()?;
    let (first_path, first) = &manifests[0];
    let mut frames: BTreeMap<u32, FrameEntry> = BTreeMap::new();
    let mut timings = Vec::new();
    let mut mode = None;
    for (path, manifest) in &manifests {
        if manifest.timeline_hash != first.timeline_hash {
            return Err(Error::Input(format!(
                "{} and {} were made from different timelines (timeline_hash differs): \
                 merge only the shards of one render",
                first_path.display(),
                path.display()
            )));
        }
        let named = path
            .file_name()
            .and_then(|n| shard_of_manifest(n.to_str()?));
        if let Some(named) = named {
            check_recorded_shard(path, named, manifest.shard.as_ref(), &mut mode)?;
        }
        for entry in &manifest.frames {
            // The render that made a frame has its timings; one that kept
            // it (`--resume`) has none, and does not replace them.
            let keep = frames
                .get(&entry.frame)
                .is_some_and(|e| !e.resumed && entry.resumed);
            if !keep {
                frames.insert(entry.frame, entry.clone());
            }
        }
        timings.push(MergedTimings {
            manifest: (path.file_name()).map_or_else(String::new, |n| n.to_string_lossy().into()),
            timings: manifest.timings.clone(),
        });
    }
    let count = frames.len();
    let merged = Manifest {
        shard: None,
        frames: frames.into_values().collect(),
        timings: Timings::Merged { merged: timings },
        ..first.clone()
    };
    // A struct of strings, numbers and JSON values always serializes.
    let text = serde_json::to_string_pretty(&merged).unwrap_or_default();
    output::write_atomically(&target, |temporary| std::fs::write(temporary, &text)).map_err(
        |source| Error::Io {
            path: target.clone(),
            source,
        },
    )?;
    Ok(MergeReport {
        path: target,
        inputs: manifests.len(),
        frames: count,
        variants: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shard(index: u32, count: u32, mode: ShardMode) -> Shard {
        Shard { index, count, mode }
    }

    #[test]
    fn shards_partition_the_frames() {
        let frames: Vec<u32> = (3..=12).collect();
        for mode in [ShardMode::Interleaved, ShardMode::Blocked] {
            for count in [1, 2, 3, 7, 10, 13] {
                let mut union: Vec<u32> = (1..=count)
                    .flat_map(|k| shard(k, count, mode).select(&frames))
                    .collect();
                union.sort_unstable();
                assert_eq!(union, frames, "{mode:?} {count}");
            }
        }
        assert_eq!(
            shard(2, 3, ShardMode::Interleaved).select(&frames),
            [4, 7, 10]
        );
        assert_eq!(shard(2, 3, ShardMode::Blocked).select(&frames), [6, 7, 8]);
        assert_eq!(
            shard(3, 3, ShardMode::Blocked).select(&frames),
            [9, 10, 11, 12]
        );
    }

    #[test]
    fn shards_parse() {
        let parsed: Shard = "2/5".parse().unwrap();
        assert_eq!(parsed, shard(2, 5, ShardMode::Interleaved));
        assert_eq!(parsed.manifest_name(), "manifest.shard-2-of-5.json");
        assert!(is_shard_manifest(&parsed.manifest_name()));
        assert!(!is_shard_manifest("manifest.json"));
        for bad in [
            "0/3",
            "4/3",
            "1",
            "a/b",
            "1/0",
            "/",
            "-1/2",
            "1/100001",
            "2/4294967295",
        ] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert!("100000/100000".parse::<Shard>().is_ok());
    }

    /// Shard manifests whose names claim 2³² − 1 shards: the merge's error
    /// counts the missing ones and names ten (it listed every one, which
    /// took hours and hundreds of GB).
    #[test]
    fn a_merge_names_a_few_of_the_missing_shards() {
        let paths: Vec<PathBuf> = [
            "manifest.shard-1-of-4294967295.json",
            "manifest.shard-2-of-4294967295.json",
        ]
        .iter()
        .map(PathBuf::from)
        .collect();
        let error = check_complete_shards(Path::new("d"), &paths)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("lacks 4294967293 of its 4294967295"),
            "{error}"
        );
        assert!(
            error.contains("manifest.shard-3-of-4294967295.json"),
            "{error}"
        );
        assert!(
            error.contains("manifest.shard-12-of-4294967295.json"),
            "{error}"
        );
        assert!(!error.contains("manifest.shard-13-of"), "{error}");
        assert!(error.contains("and 4294967283 more"), "{error}");
        let four: Vec<PathBuf> = [1, 2, 4]
            .iter()
            .map(|k| PathBuf::from(format!("manifest.shard-{k}-of-4.json")))
            .collect();
        let error = check_complete_shards(Path::new("d"), &four)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("lacks 1 of its 4 shard manifests (manifest.shard-3-of-4.json)"),
            "{error}"
        );
        assert!(check_complete_shards(Path::new("d"), &four[..2]).is_err());
    }
}
