//! The sequence driver as a new user meets it (issue 12, item 10; issue
//! 13, item 4): shards of a `--frames` list in one directory, `--resume`
//! after editing the timeline, verify's advice on an edited comparison,
//! the render summary's words and rate, the manifest's schema, and a
//! damaged manifest reported to the caller.

mod common;

use common::*;
use hilight::sequence::{RenderOptions, render_sequence};
use std::path::{Path, PathBuf};

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The frames `shard` K/N renders of `selected`, as docs/farm.md states the
/// partition.
fn shard_frames(selected: &[u64], k: usize, n: usize, blocked: bool) -> Vec<u64> {
    let m = selected.len();
    match blocked {
        false => selected.iter().skip(k - 1).step_by(n).copied().collect(),
        true => selected[(k - 1) * m / n..k * m / n].to_vec(),
    }
}

/// Every shard of `--frames 2-12`, one after another into one directory
/// (the issue's repro: shard 2 of 3 listed 2, 3, 5, 6, ... and rendered 3,
/// 6, 9, 12): each shard's manifest lists exactly the frames it rendered,
/// with their timings, and the merged manifest keeps every frame's.
#[test]
fn shards_of_a_frame_list_list_only_their_frames_and_merge_keeps_timings() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "s", 12, "");
    let selected: Vec<u64> = (2..=12).collect();
    for (mode, count) in [("interleaved", 3), ("blocked", 5)] {
        let out = work.path().join(mode);
        for k in 1..=count {
            let shard = format!("{k}/{count}");
            let args = ["--frames", "2-12", "--shard", &shard, "--shard-mode", mode];
            let output = render(&timeline, &out, &args);
            assert!(output.status.success(), "{}", stderr(&output));
            let manifest = out.join(format!("manifest.shard-{k}-of-{count}.json"));
            let (listed, resumed) = manifest_frames(&manifest);
            let expected = shard_frames(&selected, k, count, mode == "blocked");
            assert_eq!((&listed, resumed), (&expected, 0), "{mode} shard {shard}");
        }
        let merged = run(&["manifest", "merge", path(&out)]);
        assert!(merged.status.success(), "{}", stderr(&merged));
        let manifest = read_json(&out.join("manifest.json"));
        let frames = manifest["frames"].as_array().unwrap();
        let numbers: Vec<u64> = frames
            .iter()
            .map(|f| f["frame"].as_u64().unwrap())
            .collect();
        assert_eq!(numbers, selected, "{mode}");
        for frame in frames {
            assert!(frame["render_ms"].is_f64(), "{mode}: {frame}");
        }
    }
}

/// Replace `from` by `to` in the timeline file at `path`.
fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from));
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

/// `--resume` means "finish this": after the timeline was edited, the
/// frames made from the earlier version are rendered again and counted,
/// the frames already made from this version are kept.
#[test]
fn resume_after_an_edit_renders_the_stale_frames_again() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "e", 3, "");
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    edit(
        &timeline,
        r#""frames": 3"#,
        r#""frames": 3, "ambient": 0.3"#,
    );
    let first = render(&timeline, &out, &["--frames", "1", "--resume"]);
    assert!(first.status.success(), "{}", stderr(&first));
    let args = ["render", path(&timeline), "--out", path(&out), "--resume"];
    let rest = run(&args);
    let said = String::from_utf8_lossy(&rest.stdout);
    assert!(rest.status.success(), "{}", stderr(&rest));
    assert!(
        said.contains("1 frame was already done (--resume)"),
        "{said}"
    );
    assert!(
        said.contains(
            "2 frames were made from another version of the timeline and are rendered again"
        ),
        "{said}"
    );
    assert!(said.contains("2 frames × 4 models"), "{said}");
    let check = run(&["verify", path(&out), "--timeline", path(&timeline)]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    // Without --resume, another timeline's render is still refused.
    edit(&timeline, r#""ambient": 0.3"#, r#""ambient": 0.2"#);
    assert_eq!(render(&timeline, &out, &[]).status.code(), Some(2));
}

/// A comparison timeline of one model and two variants.
fn comparison(dir: &Path, name: &str) -> PathBuf {
    let extra = r#", "models": ["phong"], "variants": [{"name": "a", "override": {}},
        {"name": "b", "override": {"ambient": 0.2}}]"#;
    write_timeline(dir, name, 2, extra)
}

/// The command `verify --timeline NEW` advises, run as it says.
fn run_advice(verified: &std::process::Output) -> std::process::Output {
    let message = stderr(verified);
    let command = message
        .split('`')
        .find(|part| part.starts_with("hilight render "))
        .unwrap_or_else(|| panic!("no render command in: {message}"));
    let args: Vec<&str> = command.split_whitespace().skip(1).collect();
    run(&args)
}

/// `verify --timeline NEW.json` on a comparison's directory prints a
/// render command; run as printed, it finishes the sequence (whether the
/// edit changed a variant, or only the grid).
#[test]
fn verify_s_advice_on_an_edited_comparison_works() {
    let work = tempfile::tempdir().unwrap();
    for (edit_from, edit_to) in [
        (r#""ambient": 0.2"#, r#""ambient": 0.25"#),
        (
            r#""models""#,
            r#""compare": {"contact_frames": 2}, "models""#,
        ),
    ] {
        let timeline = comparison(work.path(), "c");
        let out = work.path().join(format!("out-{}", edit_to.len()));
        assert!(render(&timeline, &out, &[]).status.success());
        let new = work.path().join("new.json");
        std::fs::copy(&timeline, &new).unwrap();
        edit(&new, edit_from, edit_to);
        let verified = run(&["verify", path(&out), "--timeline", path(&new)]);
        assert_eq!(verified.status.code(), Some(3), "{}", stderr(&verified));
        let advised = run_advice(&verified);
        assert!(advised.status.success(), "{edit_to}: {}", stderr(&advised));
        let check = run(&["verify", path(&out), "--timeline", path(&new)]);
        assert!(
            check.status.success(),
            "{}",
            String::from_utf8_lossy(&check.stdout)
        );
    }
}

/// The summary counts in words that agree in number, names the variants
/// of a comparison, and its rate counts each frame's pixels once per
/// variant traced (not once per model).
#[test]
fn the_summary_counts_frames_variants_and_pixels() {
    let work = tempfile::tempdir().unwrap();
    let one = write_timeline(work.path(), "one", 1, "");
    let output = run(&[
        "render",
        path(&one),
        "--out",
        path(&work.path().join("one")),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let said = String::from_utf8_lossy(&output.stdout);
    assert!(said.contains("1 frame × 4 models in "), "{said}");
    let compare = comparison(work.path(), "c");
    let out = work.path().join("c");
    let output = run(&["render", path(&compare), "--out", path(&out)]);
    let said = String::from_utf8_lossy(&output.stdout);
    assert!(
        said.contains("2 frames × 2 variants × 1 model in "),
        "{said}"
    );
    for (timeline, variants) in [(one, 1.0), (compare, 2.0)] {
        let scene = hilight::scene::load(&timeline).unwrap();
        let options = RenderOptions {
            out: Some(work.path().join("in-process")),
            quiet: true,
            force: true,
            ..RenderOptions::default()
        };
        let summary = render_sequence(&scene, &options).unwrap();
        let pixels = summary.mpixels_per_s * 1e6 * summary.wall.as_secs_f64();
        let expected = f64::from(scene.frames) * 16.0 * 16.0 * variants;
        assert!(
            (pixels / expected - 1.0).abs() < 1e-9,
            "{pixels} pixels, not {expected}"
        );
    }
}

/// The EXR header says how the frame was sampled, as the timeline says it:
/// `"adaptive"` by default, the count for `samples: N` (not the centre's one
/// sample of an adaptive frame).
#[test]
fn the_exr_header_records_the_sampling() {
    let work = tempfile::tempdir().unwrap();
    for (extra, expected) in [
        ("", serde_json::json!("adaptive")),
        (r#", "samples": 4"#, serde_json::json!(4)),
    ] {
        let timeline = write_timeline(work.path(), "s", 1, extra);
        let out = work.path().join("out");
        let rendered = render(&timeline, &out, &["--force"]);
        assert!(rendered.status.success(), "{}", stderr(&rendered));
        let exr = common::exr::header_attribute(&out.join("exr/s.0001.exr"), "hilight");
        let header: serde_json::Value = serde_json::from_str(&exr).unwrap();
        assert_eq!(header["samples"], expected, "{header}");
    }
}

/// The manifest is typed, with a schema version. One that is JSON but not
/// a manifest (cut short at a value boundary, or with keys missing) is
/// damaged: `--resume` says so and rebuilds it, `verify` exits 3; it is
/// never "another timeline's render".
#[test]
fn a_manifest_with_keys_missing_is_damaged_and_rebuilt() {
    let work = tempfile::tempdir().unwrap();
    // One model: no grid frames, which carry no hash and need the manifest.
    let timeline = write_timeline(work.path(), "m", 2, r#", "models": ["phong"]"#);
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let manifest = out.join("manifest.json");
    let written = read_json(&manifest);
    assert_eq!(written["schema"], 2, "{written}");
    let exr = common::exr::header_attribute(&out.join("exr/m.0001.exr"), "hilight");
    let header: serde_json::Value = serde_json::from_str(&exr).unwrap();
    assert_eq!(header["schema"], 1, "{header}");
    let hash = written["timeline_hash"].clone();
    for damaged in [
        serde_json::json!({"frames": []}),
        serde_json::json!({"timeline_hash": hash, "frames": [{"frame": 1}]}),
        serde_json::json!({"timeline_hash": 7}),
    ] {
        std::fs::write(&manifest, damaged.to_string()).unwrap();
        let check = run(&["verify", path(&out)]);
        assert_eq!(
            check.status.code(),
            Some(3),
            "{damaged}: {}",
            stderr(&check)
        );
        assert!(stderr(&check).contains("damaged"), "{}", stderr(&check));
        let resumed = render(&timeline, &out, &["--resume"]);
        assert!(resumed.status.success(), "{damaged}: {}", stderr(&resumed));
        assert!(
            stderr(&resumed).contains("manifest.json is damaged"),
            "{}",
            stderr(&resumed)
        );
        assert_eq!(manifest_frames(&manifest), (vec![1, 2], 2));
    }
}

/// The library returns the damaged manifest's warning to its caller (the
/// binary prints it) rather than printing it itself.
#[test]
fn a_damaged_manifest_s_warning_is_returned() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "w", 2, r#", "models": ["phong"]"#);
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    std::fs::write(out.join("manifest.json"), "{\"frames\": [").unwrap();
    let scene = hilight::scene::load(&timeline).unwrap();
    let options = RenderOptions {
        out: Some(out.clone()),
        quiet: true,
        resume: true,
        ..RenderOptions::default()
    };
    let summary = render_sequence(&scene, &options).unwrap();
    assert_eq!(summary.skipped, 2);
    assert_eq!(summary.warnings.len(), 1, "{:?}", summary.warnings);
    assert!(
        summary.warnings[0].contains("manifest.json is damaged"),
        "{:?}",
        summary.warnings
    );
}
