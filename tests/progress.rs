//! `hilight render --progress json|bar|none` (issue 13): one JSON line a
//! finished frame on stderr, parseable by a render farm's manager.

mod common;

use common::{hilight, path, stderr};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

const TIMELINE: &str = r#"{
  "name": "progress", "frames": 6, "resolution": [24, 16],
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2.2},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}],
  "lights": [{"type": "directional", "keys": [{"frame": 1, "azimuth": 0, "elevation": 10}, {"frame": 6, "azimuth": 90, "elevation": 10}]}],
  "models": ["lambert", "phong"],
  "output": {"dir": "out/progress", "exr": "half", "png": false}
}"#;

/// `hilight render TIMELINE --out OUT EXTRA...`: its stderr, which must
/// be its only output there.
fn render(timeline: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["render", path(timeline), "--out", path(out)];
    args.extend_from_slice(extra);
    let output = hilight(&args).output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    stderr(&output)
}

/// The JSON lines of `stderr`, checked: every line one object with the five
/// keys, `done` counting 1, 2, … up to `total`, the time left ending at 0;
/// the frames reported.
fn frames_reported(stderr: &str, total: u64) -> BTreeSet<u64> {
    let mut frames = BTreeSet::new();
    let mut elapsed = 0.0;
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len() as u64, total, "{stderr}");
    for (k, line) in lines.iter().enumerate() {
        let value: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{line}: {e}"));
        let object = value.as_object().unwrap();
        let keys: Vec<&str> = object.keys().map(String::as_str).collect();
        assert_eq!(keys.len(), 5, "{line}");
        for key in ["frame", "done", "total", "elapsed", "eta"] {
            assert!(object.contains_key(key), "{line}: no {key}");
        }
        assert_eq!(value["done"].as_u64(), Some(k as u64 + 1), "{line}");
        assert_eq!(value["total"].as_u64(), Some(total), "{line}");
        let now = value["elapsed"].as_f64().unwrap();
        assert!(now >= elapsed, "{line}: elapsed went back from {elapsed}");
        elapsed = now;
        assert!(value["eta"].as_f64().unwrap() >= 0.0, "{line}");
        assert!(
            frames.insert(value["frame"].as_u64().unwrap()),
            "{line}: twice"
        );
    }
    let last: Value = serde_json::from_str(lines[lines.len() - 1]).unwrap();
    assert_eq!(last["eta"].as_f64(), Some(0.0));
    frames
}

#[test]
fn json_progress_reports_every_frame_once_in_order_of_finishing() {
    let dir = tempfile::tempdir().unwrap();
    let timeline = dir.path().join("progress.json");
    std::fs::write(&timeline, TIMELINE).unwrap();
    let out = dir.path().join("out");
    let lines = render(&timeline, &out, &["--progress", "json", "--quiet"]);
    assert_eq!(frames_reported(&lines, 6), (1..=6).collect());

    // A resumed render reports the frames it renders, out of those.
    std::fs::remove_file(out.join("exr/progress.0002.exr")).unwrap();
    std::fs::remove_file(out.join("exr/progress.0005.exr")).unwrap();
    let lines = render(&timeline, &out, &["--progress", "json", "--resume"]);
    assert_eq!(frames_reported(&lines, 2), BTreeSet::from([2, 5]));
}

#[test]
fn bar_off_a_terminal_and_none_write_nothing_to_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let timeline = dir.path().join("progress.json");
    std::fs::write(&timeline, TIMELINE).unwrap();
    for how in ["bar", "none"] {
        let out = dir.path().join(how);
        assert_eq!(render(&timeline, &out, &["--progress", how]), "", "{how}");
    }
    let output = hilight(&["render", path(&timeline), "--progress", "percent"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
}
