//! `hilight verify DIR`: is a rendered (or sharded) sequence complete?
//! Every frame of the timeline present with all its files, each file
//! decoding in full with the timeline's size (and, for an EXR, its layers
//! and the timeline hash in its header), and no other file among the frames.
//! What is missing, damaged or made from another timeline is listed as a
//! `--frames` list to render again.
//!
//! A PNG carries no hash; it is checked for being readable and of the right
//! size, and for being vouched for: by its frame's EXR, when the timeline
//! writes one, else by a manifest of the timeline listing its frame (the
//! rule `--resume` follows too).
//!
//! The input files the timeline names (OBJ, BPT, texture images) are
//! hashed again and compared with those the manifest records: a changed one
//! is named (`changed: PATH`), and the frames made from it are to render
//! again; one that cannot be read here is named as not checked, and the
//! frames are taken as made from the content recorded. The timeline and the
//! files are found where the manifest says, from any working directory.
//!
//! A comparison timeline's directory is checked part by part: every
//! variant's sequence in `variants/SLUG/` against the variant's own hash,
//! and the grid frames `png/compare/NAME.####.png` (of the grid's size,
//! listed by a manifest of the comparison timeline); frames of any other
//! folder under `variants/` are extra.

use crate::compare::ComparePlan;
use crate::error::Result;
use crate::output::{self, layout::Layout};
use crate::scene::{self, Scene};
use crate::sequence::finish;
use crate::sequence::frames::FrameRanges;
use crate::sequence::inputs::{Inputs, named_files};
use crate::sequence::parts::{Part, parts, variant_folders};
use crate::sequence::resume::{
    ExpectedExr, ExrCheck, check_exr, complete_png, frame_files, listed_frames,
};
use crate::sequence::shard::recorded_manifest;
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

/// What is wrong with one expected file.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// Not there.
    Missing,
    /// There, but it does not decode or has the wrong size or layers.
    Damaged(String),
    /// Made from another timeline (or another version of hilight).
    Stale,
    /// A PNG of a frame that no EXR or manifest of the timeline vouches for
    /// (a PNG carries no hash): made by a render killed before it wrote its
    /// manifest, or by another timeline.
    Unrecorded,
}

/// What is wrong with an input file the frames were made from.
#[derive(Clone, Debug, PartialEq)]
pub enum InputProblem {
    /// Its content is not the one the manifest records: the frames made
    /// from it are another version of the timeline's.
    Changed,
    /// It cannot be read now (not on this machine, say): not checked.
    Unreadable,
    /// The manifest is of schema 1, which records no input files: not
    /// checked.
    Unrecorded,
}

/// The result of a verification.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The directory.
    pub dir: PathBuf,
    /// The timeline's frame count.
    pub frames: u32,
    /// Files per frame.
    pub files_per_frame: usize,
    /// The timeline hash the frames must carry.
    pub hash: String,
    /// Every expected file with a problem, sorted.
    pub problems: Vec<(PathBuf, Problem)>,
    /// Files among the frames' folders that belong to no frame (leftover
    /// temporary files, frames past the end, other models), sorted.
    pub extra: Vec<PathBuf>,
    /// The frames to render again.
    pub rerender: FrameRanges,
    /// Whether another timeline's frames or manifests are among them (an
    /// earlier version of this one): rendering over them needs `--force`.
    pub other_timeline: bool,
    /// The movies and the contact sheet that are damaged, or missing though
    /// every frame is there (`hilight movie DIR` makes them again).
    pub finished: Vec<(PathBuf, Problem)>,
    /// The input files changed since the render, or not checked, sorted.
    pub inputs: Vec<(PathBuf, InputProblem)>,
}

impl Report {
    /// Whether the sequence is complete and nothing else is there.
    pub fn is_complete(&self) -> bool {
        self.problems.is_empty()
            && self.extra.is_empty()
            && self.finished.is_empty()
            && !(self.inputs.iter()).any(|(_, problem)| *problem == InputProblem::Changed)
    }

    /// What to do about an incomplete sequence of the timeline at
    /// `timeline`: the render command that makes the frames again (with
    /// `--force` over another timeline's files, which a render refuses to
    /// replace otherwise), or the files to remove, or the movies to make.
    pub fn advice(&self, timeline: &str) -> String {
        if !self.rerender.is_empty() {
            return format!(
                "render the frames again with `hilight render {timeline} --out {} --frames {}{}`",
                self.dir.display(),
                self.rerender,
                if self.other_timeline { " --force" } else { "" }
            );
        }
        if !self.finished.is_empty() {
            return format!(
                "make the movies again with `hilight movie {}`",
                self.dir.display()
            );
        }
        "remove the extra files listed".to_owned()
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let short = &self.hash[..self.hash.len().min(12)];
        for (path, problem) in &self.inputs {
            let path = path.display();
            match problem {
                InputProblem::Changed => writeln!(
                    f,
                    "changed: {path}: not the content the frames were made from (the manifest \
                     records its SHA-256)"
                )?,
                InputProblem::Unreadable => {
                    writeln!(f, "unchecked: {path}: cannot be read here")?;
                }
                InputProblem::Unrecorded => writeln!(
                    f,
                    "unchecked: {path}: the manifest is of schema 1 (an older hilight), which \
                     records no input files"
                )?,
            }
        }
        if self.is_complete() {
            return writeln!(
                f,
                "{}: complete: {} frames × {} files, timeline {short}",
                self.dir.display(),
                self.frames,
                self.files_per_frame
            );
        }
        for (path, problem) in self.problems.iter().take(LISTED) {
            match problem {
                Problem::Missing => writeln!(f, "missing: {}", path.display())?,
                Problem::Damaged(why) => writeln!(f, "damaged: {}: {why}", path.display())?,
                Problem::Stale => writeln!(
                    f,
                    "stale: {}: made from another timeline (not {short})",
                    path.display()
                )?,
                Problem::Unrecorded => writeln!(
                    f,
                    "unrecorded: {}: no manifest of timeline {short} lists its frame",
                    path.display()
                )?,
            }
        }
        more(f, self.problems.len())?;
        let dir = self.dir.display();
        for (path, problem) in &self.finished {
            match problem {
                Problem::Damaged(why) => writeln!(
                    f,
                    "damaged: {}: {why} (make it again with `hilight movie {dir}`)",
                    path.display()
                )?,
                _ => writeln!(
                    f,
                    "missing: {} (make it with `hilight movie {dir}`)",
                    path.display()
                )?,
            }
        }
        for path in self.extra.iter().take(LISTED) {
            writeln!(f, "extra: {}", path.display())?;
        }
        more(f, self.extra.len())?;
        if !self.rerender.is_empty() {
            writeln!(f, "render again: --frames {}", self.rerender)?;
        }
        Ok(())
    }
}

/// The most files of each list printed: a report fits on one screen.
const LISTED: usize = 20;

fn more(f: &mut fmt::Formatter<'_>, count: usize) -> fmt::Result {
    match count.checked_sub(LISTED) {
        Some(rest) if rest > 0 => writeln!(f, "… and {rest} more"),
        _ => Ok(()),
    }
}

/// The timeline recorded in `dir`'s manifest (`manifest.json`, else a shard
/// manifest), with the hash the manifest gives it; its relative files are
/// in the directory the manifest records (schema 2), wherever verify runs.
/// The errors are those of `sequence::shard::recorded_manifest`.
pub fn recorded_timeline(dir: &Path) -> Result<(Scene, String)> {
    let (path, manifest) = recorded_manifest(dir)?;
    let origin = path.display().to_string();
    let mut scene = scene::parse(&manifest.timeline.to_string(), &origin)?;
    if let Some(base_dir) = &manifest.base_dir {
        scene = scene.with_base_dir(base_dir);
    }
    Ok((scene, manifest.timeline_hash))
}

/// The input files of `scene` to hash its parts with, and what is wrong
/// with them, against what `dir`'s manifest records: the files as they are
/// now (one that cannot be read now as recorded, unchecked); with no
/// manifest, as they are now; with a manifest of schema 1, which records
/// none, not at all (its hashes do not cover them).
fn checked_inputs(dir: &Path, scene: &Scene) -> (Option<Inputs>, Vec<(PathBuf, InputProblem)>) {
    let now = Inputs::read(scene);
    let recorded = recorded_manifest(dir).ok().map(|(_, m)| m.inputs);
    match recorded {
        None => (Some(now), Vec::new()),
        Some(None) => {
            let unrecorded = (named_files(scene).into_iter())
                .map(|file| (file, InputProblem::Unrecorded))
                .collect();
            (None, unrecorded)
        }
        Some(Some(entries)) => {
            let then = Inputs::recorded(&entries);
            let problems = (now.changed_since(&then).into_iter())
                .map(|entry| match entry.sha256 {
                    Some(_) => (entry.path.clone(), InputProblem::Changed),
                    None => (entry.path.clone(), InputProblem::Unreadable),
                })
                .collect();
            (Some(Inputs::read_or(scene, &then)), problems)
        }
    }
}

/// Verify the sequence of `scene` (frames carrying `hash`) in `dir`: for a
/// comparison timeline (variants or a grid) every variant's sequence,
/// each carrying its own hash, and the grid frames (see
/// `sequence/parts.rs`).
pub fn verify(dir: &Path, scene: &Scene, hash: &str) -> Report {
    let layout = Layout::new(dir, &scene.name, scene.frames);
    let (hashed, inputs) = checked_inputs(dir, scene);
    let parts = parts(scene, dir, hashed.as_ref());
    // Without variants, the one part is the timeline's own sequence in `dir`.
    let mut expected: Vec<Expected> = parts.iter().flat_map(sequence_files).collect();
    let mut folders = vec![dir.to_path_buf()];
    let grid = ComparePlan::new(scene);
    if let Some(grid) = &grid {
        expected.extend(grid_files(scene, grid, &layout, hash));
        // Every variant folder, this timeline's or not: frames of a variant
        // no longer in the timeline are extra.
        folders.extend(variant_folders(dir));
    }
    let mut problems: Vec<(u32, PathBuf, Problem)> = expected
        .par_iter()
        .filter_map(|e| check(e).map(|problem| (e.frame, e.path.clone(), problem)))
        .collect();
    problems.sort_by(|a, b| a.1.cmp(&b.1));
    let finished = finished_problems(scene, grid.is_some(), &parts, &layout, problems.is_empty());
    // Another timeline's manifest in the comparison's folder or a part's.
    let foreign_manifest = std::iter::once((dir, hash))
        .chain(parts.iter().map(|p| (p.layout.dir(), p.hash.as_str())))
        .any(|(folder, hash)| listed_frames(folder, hash, false).is_err());
    let other_timeline =
        foreign_manifest || (problems.iter()).any(|(_, _, problem)| *problem == Problem::Stale);
    let rerender: Vec<u32> = problems.iter().map(|(frame, _, _)| *frame).collect();
    let files_per_frame = expected.len() / scene.frames.max(1) as usize;
    let expected: BTreeSet<PathBuf> = expected.into_iter().map(|e| e.path).collect();
    Report {
        dir: dir.to_path_buf(),
        frames: scene.frames,
        files_per_frame,
        hash: hash.to_owned(),
        problems: problems.into_iter().map(|(_, p, why)| (p, why)).collect(),
        extra: extra_files(&folders, &expected),
        rerender: FrameRanges::covering(&rerender),
        other_timeline,
        finished,
        inputs,
    }
}

/// The movies of `scene` (see [`crate::sequence::finish::movies`]) and its
/// contact sheet in `top`: each damaged one (an MP4's frames counted by
/// ffprobe where it is on PATH, a GIF's decoded), and when the frames are
/// `complete` (the render that completes them makes these), each missing:
/// an MP4, or a GIF where ffmpeg is not on PATH.
fn finished_problems(
    scene: &Scene,
    has_grid: bool,
    parts: &[Part<'_>],
    top: &Layout,
    complete: bool,
) -> Vec<(PathBuf, Problem)> {
    let mut problems = Vec::new();
    let ffprobe = output::movie::find_program("ffprobe");
    // A missing movie is named as `hilight movie` would make it here.
    let made_as_mp4 = output::movie::find_program("ffmpeg").is_some();
    for movie in finish::movies(scene, has_grid, parts, top) {
        let gif = movie.mp4.with_extension("gif");
        let counted = match (movie.mp4.is_file(), gif.is_file(), &ffprobe) {
            (true, _, Some(ffprobe)) => {
                Some((output::movie::count_frames(ffprobe, &movie.mp4), movie.mp4))
            }
            (true, _, None) => None,
            (false, true, _) => Some((output::movie::count_gif_frames(&gif), gif)),
            (false, false, _) => {
                if complete {
                    let missing = if made_as_mp4 { movie.mp4 } else { gif };
                    problems.push((missing, Problem::Missing));
                }
                None
            }
        };
        match counted {
            Some((Ok(count), _)) if count == u64::from(scene.frames) => {}
            Some((Ok(count), path)) => problems.push((
                path,
                Problem::Damaged(format!("{count} frames, not {}", scene.frames)),
            )),
            Some((Err(error), path)) => problems.push((path, Problem::Damaged(error.to_string()))),
            None => {}
        }
    }
    let sheet = top.beside("contact", "png");
    if has_grid && finish::has_contact_sheet(scene) {
        if !sheet.is_file() {
            if complete {
                problems.push((sheet, Problem::Missing));
            }
        } else if let Err(error) = output::png::read_size(&sheet) {
            problems.push((sheet, Problem::Damaged(error.to_string())));
        } else if !complete_png(&sheet) {
            let why = "bytes follow its end (the IEND chunk)".to_owned();
            problems.push((sheet, Problem::Damaged(why)));
        }
    }
    problems
}

/// One file a complete sequence has, and what it must be.
struct Expected {
    frame: u32,
    path: PathBuf,
    size: (usize, usize),
    kind: Kind,
}

enum Kind {
    /// An EXR with the layers of these labels, carrying this timeline hash.
    Exr { labels: Vec<String>, hash: String },
    /// A PNG; `recorded` when its timeline is known: its frame's EXR carries
    /// the hash, or a manifest of the timeline lists the frame.
    Png { recorded: bool },
    /// The viewer's script of this frame (see [`output::viewer`]).
    Viewer { frame: u32 },
}

/// The files of every frame of `part`'s sequence.
fn sequence_files(part: &Part<'_>) -> Vec<Expected> {
    let (scene, layout) = (part.scene, &part.layout);
    let listed = listed(layout.dir(), &part.hash);
    let size = (scene.width as usize, scene.height as usize);
    (1..=scene.frames)
        .flat_map(|frame| {
            let recorded = scene.output.exr.is_some() || listed.contains(&frame);
            let files = frame_files(scene, &part.labels, layout, frame);
            files.into_iter().map(move |path| {
                let kind = match path.extension().and_then(|e| e.to_str()) {
                    Some("exr") => Kind::Exr {
                        labels: part.labels.clone(),
                        hash: part.hash.clone(),
                    },
                    Some("js") => Kind::Viewer { frame },
                    _ => Kind::Png { recorded },
                };
                Expected {
                    frame,
                    path,
                    size,
                    kind,
                }
            })
        })
        .collect()
}

/// The grid frames of the comparison timeline `scene` (hash `hash`) in
/// `top`: of the grid's size, and listed by a manifest of the timeline.
fn grid_files(scene: &Scene, grid: &ComparePlan, top: &Layout, hash: &str) -> Vec<Expected> {
    let listed = listed(top.dir(), hash);
    let (width, height) = grid.layout(scene.width, scene.height).size();
    (1..=scene.frames)
        .map(|frame| Expected {
            frame,
            path: top.compare_png(frame),
            size: (width as usize, height as usize),
            kind: Kind::Png {
                recorded: listed.contains(&frame),
            },
        })
        .collect()
}

/// The frames that manifests of timeline `hash` in `dir` list.
fn listed(dir: &Path, hash: &str) -> BTreeSet<u32> {
    // With `force`, another timeline's manifest is passed over, not an error.
    listed_frames(dir, hash, true)
        .map(|listed| listed.entries.into_keys().collect())
        .unwrap_or_default()
}

/// The problem with the expected file, if any.
fn check(expected: &Expected) -> Option<Problem> {
    let (path, size) = (&expected.path, expected.size);
    if !path.is_file() {
        return Some(Problem::Missing);
    }
    let (labels, hash) = match &expected.kind {
        Kind::Viewer { frame } => {
            return match output::viewer::read_frame_number(path) {
                Ok(found) if found == *frame => None,
                Ok(found) => Some(Problem::Damaged(format!("holds frame {found}"))),
                Err(error) => Some(Problem::Damaged(error)),
            };
        }
        Kind::Png { recorded } => {
            return match output::png::read_size(path) {
                Err(error) => Some(Problem::Damaged(error.to_string())),
                Ok((w, h)) if (w as usize, h as usize) != size => Some(Problem::Damaged(format!(
                    "{w}×{h}, not {}×{}",
                    size.0, size.1
                ))),
                Ok(_) if !complete_png(path) => Some(Problem::Damaged(
                    "bytes follow its end (the IEND chunk)".into(),
                )),
                Ok(_) => (!recorded).then_some(Problem::Unrecorded),
            };
        }
        Kind::Exr { labels, hash } => (labels, hash),
    };
    let exr = ExpectedExr {
        size,
        labels,
        frame: expected.frame,
        hash,
    };
    match check_exr(path, &exr) {
        ExrCheck::Damaged(why) => return Some(Problem::Damaged(why)),
        ExrCheck::OtherTimeline => return Some(Problem::Stale),
        ExrCheck::Frame => {}
    }
    // The header and block table are right: are the pixels?
    output::exr::read_whole(path, "hilight")
        .err()
        .map(|error| Problem::Damaged(error.to_string()))
}

/// Files in `DIR/exr` and `DIR/png/*` of each folder that are not
/// `expected`, and temporary files in `DIR` itself (a movie, contact sheet
/// or manifest whose writing was killed).
fn extra_files(folders: &[PathBuf], expected: &BTreeSet<PathBuf>) -> Vec<PathBuf> {
    let list = |folder: &Path| -> Vec<PathBuf> {
        std::fs::read_dir(folder)
            .map(|entries| entries.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default()
    };
    let files = folders.iter().flat_map(|dir| {
        let models = list(&dir.join("png"));
        let pngs = models.into_iter().flat_map(|model| match model.is_dir() {
            true => list(&model),
            false => vec![model],
        });
        let temporaries = list(dir).into_iter().filter(|file| {
            (file.file_name().and_then(|n| n.to_str()))
                .is_some_and(|n| output::temporary_target(n).is_some())
        });
        list(&dir.join("exr"))
            .into_iter()
            .chain(pngs)
            .chain(temporaries)
    });
    let mut extra: Vec<PathBuf> = files.filter(|f| !expected.contains(f)).collect();
    extra.sort();
    extra
}
