//! What the test crates share: the binary as a child process and the files
//! it leaves (the robustness, farm and CLI tests), and the one test random
//! number generator ([`rng`]).
// Each test crate uses some of these.
#![allow(dead_code)]

pub mod exr;
pub mod farm;
pub mod rng;

use hilight::scene;
use hilight::verify::{Problem, verify};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `hilight ARGS` with no standard input.
pub fn hilight(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_hilight"));
    command.args(args).stdin(Stdio::null());
    command
}

/// Run `hilight ARGS` to the end.
pub fn run(args: &[&str]) -> Output {
    hilight(args).output().unwrap()
}

/// `hilight render TIMELINE --out OUT --quiet EXTRA...` to the end.
pub fn render(timeline: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["render", path(timeline), "--out", path(out), "--quiet"];
    args.extend_from_slice(extra);
    run(&args)
}

/// The path as a command-line argument.
pub fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The standard error of a run, as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Every file under `dir` but the manifests (whose timings differ from run
/// to run) and their empty lock files (one per shard), relative path →
/// bytes: frames, movies, contact sheets, and any temporary file left
/// behind.
pub fn output_files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_none_or(|e| e != "json" && e != "lock") {
                let relative = path.strip_prefix(dir).unwrap().to_path_buf();
                files.insert(relative, std::fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// `actual` holds exactly the files of `expected`, byte for byte.
pub fn assert_same_files(
    actual: &BTreeMap<PathBuf, Vec<u8>>,
    expected: &BTreeMap<PathBuf, Vec<u8>>,
) {
    let names = |files: &BTreeMap<PathBuf, Vec<u8>>| files.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(actual), names(expected));
    for (name, bytes) in expected {
        assert!(&actual[name] == bytes, "{} differs", name.display());
    }
}

/// Render `timeline` into `out` as `count` shards, each its own process,
/// all at once; each must succeed.
pub fn render_shards(timeline: &Path, out: &Path, count: u32) {
    let children: Vec<Child> = (1..=count)
        .map(|k| {
            let shard = format!("{k}/{count}");
            let args = ["--shard", shard.as_str()];
            let mut command = hilight(&["render", path(timeline), "--out", path(out), "--quiet"]);
            command.args(args).stderr(Stdio::piped()).spawn().unwrap()
        })
        .collect();
    for child in children {
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
    }
}

/// Wait until `folder` holds at least `count` finished files (not
/// temporary ones), while `child` runs.
pub fn wait_for_files(child: &mut Child, folder: &Path, count: usize) {
    let start = Instant::now();
    loop {
        let done = std::fs::read_dir(folder)
            .map(|entries| {
                let names = entries.filter_map(|e| e.ok()?.file_name().into_string().ok());
                names.filter(|n| !n.starts_with('.')).count()
            })
            .unwrap_or(0);
        if done >= count {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the render ended before the signal"
        );
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no frame appeared"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Send `signal` (INT, TERM, KILL) to `child` with kill(1).
pub fn signal(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// Every file of `timeline`'s sequence under a final name in `dir` is
/// complete (decodes in full); some frames are not there.
pub fn assert_only_complete_files(timeline: &Path, dir: &Path) {
    let scene = scene::load(timeline).unwrap();
    let hash = hilight::sequence::timeline_hash(&scene);
    let report = verify(dir, &scene, &hash);
    for (file, problem) in &report.problems {
        // A grid frame written after the last manifest carries no hash.
        let allowed = [Problem::Missing, Problem::Unrecorded];
        assert!(allowed.contains(problem), "{}: {problem:?}", file.display());
    }
    assert!(
        !report.problems.is_empty(),
        "the render was not interrupted"
    );
}

/// `hilight verify` finds the sequence in `out` complete.
pub fn assert_verified(out: &Path) {
    let check = run(&["verify", path(out)]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
}

/// The frame numbers a manifest lists, and how many of them were resumed.
pub fn manifest_frames(path: &Path) -> (Vec<u64>, usize) {
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    let frames = manifest["frames"].as_array().unwrap();
    let numbers = frames
        .iter()
        .map(|f| f["frame"].as_u64().unwrap())
        .collect();
    let resumed = frames.iter().filter(|f| f["resumed"] == true).count();
    (numbers, resumed)
}

/// A test's external tool or service is missing: in CI (`CI=true`) the test
/// fails, naming it; elsewhere it says why and passes as skipped.
pub fn unavailable(reason: &str) {
    let in_ci = std::env::var("CI").is_ok_and(|value| value == "true");
    assert!(!in_ci, "CI=true and {reason}");
    eprintln!("skipped: {reason}");
}

/// A timeline `DIR/NAME.json` of `frames` 16×16 frames of the four models
/// (an aluminum sphere, the light from azimuth 0 to 90), with `extra`
/// top-level keys (a JSON fragment starting with a comma, or empty).
pub fn write_timeline(dir: &Path, name: &str, frames: u32, extra: &str) -> PathBuf {
    let last = match frames {
        1 => String::new(),
        _ => format!(r#", {{"frame": {frames}, "azimuth": 90}}"#),
    };
    let json = format!(
        r#"{{"name": "{name}", "frames": {frames}, "resolution": [16, 16],
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}{last}]}}]{extra}}}"#
    );
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, json).unwrap();
    path
}
