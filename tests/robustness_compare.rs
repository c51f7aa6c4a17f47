//! Comparison timelines (variants and a grid) under real signals and on
//! several processes: a render stopped by SIGTERM resumes to the bytes of
//! an uninterrupted run, movie and contact sheet included; three shards run
//! as separate processes give the same bytes as one run, and `hilight
//! manifest merge` joins the comparison's and every variant's manifests;
//! `hilight verify` checks every variant and the grid frames.

mod common;

use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;

const FRAMES: u32 = 12;

/// Two variants of two models and their difference, 12 frames of about
/// 40 ms each on this machine: long enough to be interrupted, short
/// enough for the suite. (At 64×48 and 8 samples the trace-once cache
/// made them about 10 ms, and in 1 CI run the frames still to render were
/// all in flight when the SIGTERM came: the render finished them, rightly,
/// and exited 0.)
fn timeline(dir: &Path, frames: u32) -> PathBuf {
    let json = format!(
        r#"{{"name": "duo", "frames": {frames}, "fps": 12, "resolution": [256, 192], "samples": 64,
 "ambient": 0.05,
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 150}}, {{"frame": {frames}, "azimuth": 170}}]}}],
 "models": ["blinn-phong", "torrance-sparrow"],
 "variants": [
   {{"name": "edge lit", "override": {{}}}},
   {{"name": "front lit", "override": {{"lights": [{{"keys": [{{"frame": 1, "azimuth": 10}}]}}]}}}}
 ],
 "compare": {{"difference": ["blinn-phong", "torrance-sparrow"], "contact_frames": 3}},
 "output": {{"dir": "unused"}}}}"#
    );
    let path = dir.join(format!("duo-{frames}.json"));
    std::fs::write(&path, json).unwrap();
    path
}

/// Per frame: each variant's EXR, two PNGs and viewer script, and the grid.
const FILES_PER_FRAME: usize = 2 * 4 + 1;

/// An uninterrupted single-process render, the reference: its frames, its
/// movie and its contact sheet.
fn reference(work: &Path, timeline: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let out = work.join("reference");
    let output = render(timeline, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let files = output_files(&out);
    let movies = ["duo-contact.png", "duo-compare.mp4", "duo-compare.gif"]
        .iter()
        .filter(|name| files.contains_key(Path::new(name)))
        .count();
    assert_eq!(movies, 2, "the contact sheet and one movie");
    // And the viewer page, metrics.csv and the differences plot.
    assert_eq!(files.len(), FRAMES as usize * FILES_PER_FRAME + movies + 3);
    files
}

/// The manifests of a comparison render: the comparison's and each
/// variant's (`NAME` is `manifest.json` or a shard's).
fn manifests(out: &Path, name: &str) -> Vec<PathBuf> {
    ["", "variants/edge-lit/", "variants/front-lit/"]
        .iter()
        .map(|folder| out.join(format!("{folder}{name}")))
        .collect()
}

#[test]
fn a_comparison_stopped_by_sigterm_resumes_to_the_uninterrupted_bytes() {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path(), FRAMES);
    let expected = reference(work.path(), &timeline);
    let out = work.path().join("stopped");
    let mut child = hilight(&["render", path(&timeline), "--out", path(&out), "--quiet"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_files(&mut child, &out.join("png/compare"), 3);
    signal(&child, "TERM");
    let output = child.wait_with_output().unwrap();
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(143), "{message}");
    assert!(
        message.contains("SIGTERM") && message.contains("--resume"),
        "{message}"
    );
    assert_only_complete_files(&timeline, &out);
    // No movie or contact sheet of an incomplete sequence.
    let partial = output_files(&out);
    assert!(partial.keys().all(|name| expected.contains_key(name)));
    assert!(!out.join("duo-contact.png").exists());
    for manifest in manifests(&out, "manifest.json") {
        let (listed, _) = manifest_frames(&manifest);
        assert!(
            listed.len() >= 3 && listed.len() < FRAMES as usize,
            "{listed:?}"
        );
    }
    let resumed = render(&timeline, &out, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_same_files(&output_files(&out), &expected);
    let all: Vec<u64> = (1..=u64::from(FRAMES)).collect();
    for manifest in manifests(&out, "manifest.json") {
        let (listed, resumed) = manifest_frames(&manifest);
        assert_eq!(listed, all, "{}", manifest.display());
        assert!(
            resumed >= 3,
            "{resumed} frames kept in {}",
            manifest.display()
        );
    }
    assert_verified(&out);
}

#[test]
fn three_comparison_shards_give_one_run_s_bytes() {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path(), FRAMES);
    let expected = reference(work.path(), &timeline);
    let out = work.path().join("shards");
    render_shards(&timeline, &out, 3);
    // The shard that found every frame on disk made the movie and the sheet.
    assert_same_files(&output_files(&out), &expected);
    for k in 1..=3u32 {
        for manifest in manifests(&out, &format!("manifest.shard-{k}-of-3.json")) {
            let (listed, _) = manifest_frames(&manifest);
            let own: Vec<u64> = (u64::from(k)..=u64::from(FRAMES)).step_by(3).collect();
            assert_eq!(listed, own, "{}", manifest.display());
        }
    }
    let merged = run(&["manifest", "merge", path(&out)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let printed = String::from_utf8_lossy(&merged.stdout);
    assert_eq!(printed.lines().count(), 3, "{printed}");
    let all: Vec<u64> = (1..=u64::from(FRAMES)).collect();
    for manifest in manifests(&out, "manifest.json") {
        assert_eq!(manifest_frames(&manifest).0, all, "{}", manifest.display());
    }
    assert_verified(&out);
}

#[test]
fn verify_checks_every_variant_and_the_grid() {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path(), 4);
    let out = work.path().join("out");
    let output = render(&timeline, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_verified(&out);
    let variant = out.join("variants/front-lit/png/torrance-sparrow/duo.0002.png");
    std::fs::remove_file(&variant).unwrap();
    let grid = out.join("png/compare/duo.0004.png");
    std::fs::remove_file(&grid).unwrap();
    let stray = out.join("variants/edge-lit/exr/duo.0005.exr");
    std::fs::write(&stray, b"stray").unwrap();
    let gone = out.join("variants/old-variant/png/phong/duo.0001.png");
    std::fs::create_dir_all(gone.parent().unwrap()).unwrap();
    std::fs::write(&gone, b"old").unwrap();
    let check = run(&["verify", path(&out)]);
    assert_eq!(check.status.code(), Some(3));
    let text = String::from_utf8_lossy(&check.stdout);
    for line in [
        format!("missing: {}\n", variant.display()),
        format!("missing: {}\n", grid.display()),
        format!("extra: {}\n", stray.display()),
        format!("extra: {}\n", gone.display()),
        "render again: --frames 2,4\n".to_string(),
    ] {
        assert!(text.contains(&line), "{line}\nnot in\n{text}");
    }
    let redo = render(&timeline, &out, &["--frames", "2,4"]);
    assert!(redo.status.success(), "{}", stderr(&redo));
    std::fs::remove_file(&stray).unwrap();
    std::fs::remove_dir_all(out.join("variants/old-variant")).unwrap();
    let check = run(&["verify", path(&out)]);
    let text = String::from_utf8_lossy(&check.stdout);
    assert!(check.status.success(), "{text}");
    assert!(
        text.contains(&format!("complete: 4 frames × {FILES_PER_FRAME} files")),
        "{text}"
    );
}
