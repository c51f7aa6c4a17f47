//! The binary under real signals and on several processes: a render killed
//! by SIGINT or SIGKILL leaves only complete files under final names, and
//! `--resume` finishes it to the same bytes as an uninterrupted run; three
//! shards run as separate processes give the same bytes as one run; bad
//! directories and files get one clear message and the documented exit code.

use hilight::scene;
use hilight::verify::{Problem, verify};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const FRAMES: u32 = 30;

/// 30 frames of about 25 ms each on this machine: long enough to be
/// interrupted, short enough for the suite.
fn timeline(dir: &Path) -> PathBuf {
    let json = format!(
        r#"{{"name": "probe", "frames": {FRAMES}, "resolution": [96, 96], "samples": 16,
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}},
             {{"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "mgo"}}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}, {{"frame": {FRAMES}, "azimuth": 300}}]}}],
 "output": {{"dir": "unused"}}}}"#
    );
    let path = dir.join("probe.json");
    std::fs::write(&path, json).unwrap();
    path
}

fn hilight(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_hilight"));
    command.args(args).stdin(Stdio::null());
    command
}

fn run(args: &[&str]) -> Output {
    hilight(args).output().unwrap()
}

fn render(timeline: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["render", path(timeline), "--out", path(out), "--quiet"];
    args.extend_from_slice(extra);
    run(&args)
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Every frame file (EXR and PNG) under `dir`, relative path → bytes.
fn frame_files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "exr" || e == "png") {
                let relative = path.strip_prefix(dir).unwrap().to_path_buf();
                files.insert(relative, std::fs::read(&path).unwrap());
            }
        }
    }
    files
}

/// An uninterrupted single-process render, the reference.
fn reference(work: &Path, timeline: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let out = work.join("reference");
    let output = render(timeline, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let files = frame_files(&out);
    assert_eq!(
        files.len(),
        FRAMES as usize * 5,
        "one EXR and four PNGs a frame"
    );
    files
}

/// Wait until `dir/exr` holds at least `count` finished frames.
fn wait_for_frames(child: &mut Child, dir: &Path, count: usize) {
    let start = Instant::now();
    loop {
        let done = std::fs::read_dir(dir.join("exr"))
            .map(|entries| {
                let names = entries.filter_map(|e| e.ok()?.file_name().into_string().ok());
                names
                    .filter(|n| n.ends_with(".exr") && !n.starts_with('.'))
                    .count()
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

/// Every file under a final name decodes in full, and some frames are missing.
fn assert_only_complete_files(timeline: &Path, dir: &Path) {
    let scene = scene::load(timeline).unwrap();
    let hash = hilight::sequence::resume::timeline_hash(&scene);
    let report = verify(dir, &scene, &hash);
    for (file, problem) in &report.problems {
        assert_eq!(problem, &Problem::Missing, "{}", file.display());
    }
    assert!(
        !report.problems.is_empty(),
        "the render was not interrupted"
    );
}

fn interrupt_then_resume(signal: &str) {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path());
    let expected = reference(work.path(), &timeline);
    let out = work.path().join(signal);
    let mut child = hilight(&["render", path(&timeline), "--out", path(&out), "--quiet"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_frames(&mut child, &out, 3);
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    if signal == "INT" {
        assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
        let message = stderr(&output);
        assert!(message.contains("--resume"), "{message}");
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
        let listed = manifest["frames"].as_array().unwrap().len();
        assert!(
            listed >= 3 && listed < FRAMES as usize,
            "{listed} frames listed"
        );
    } else {
        assert_eq!(output.status.code(), None, "killed by a signal");
        // A temporary file a killed write would leave, for the resume to remove.
        std::fs::write(out.join("exr/.probe.0002.exr.4242.tmp"), b"partial").unwrap();
    }
    assert_only_complete_files(&timeline, &out);
    let resumed = render(&timeline, &out, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let files = frame_files(&out);
    assert_eq!(files.len(), expected.len());
    for (name, bytes) in &expected {
        assert!(&files[name] == bytes, "{} differs", name.display());
    }
    assert_verified(&out);
}

/// `hilight verify` finds the sequence in `out` complete.
fn assert_verified(out: &Path) {
    let check = run(&["verify", path(out)]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
}

#[test]
fn sigint_then_resume_gives_the_uninterrupted_bytes() {
    interrupt_then_resume("INT");
}

#[test]
fn sigkill_then_resume_gives_the_uninterrupted_bytes() {
    interrupt_then_resume("KILL");
}

#[test]
fn three_shard_processes_give_one_run_s_bytes() {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path());
    let expected = reference(work.path(), &timeline);
    let out = work.path().join("shards");
    let children: Vec<Child> = ["1/3", "2/3", "3/3"]
        .iter()
        .map(|shard| {
            let args = [
                "render",
                path(&timeline),
                "--out",
                path(&out),
                "--quiet",
                "--shard",
                shard,
            ];
            hilight(&args).stderr(Stdio::piped()).spawn().unwrap()
        })
        .collect();
    for child in children {
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
    }
    for k in 1..=3 {
        assert!(out.join(format!("manifest.shard-{k}-of-3.json")).is_file());
    }
    assert!(
        frame_files(&out) == expected,
        "the shards' union differs from one run"
    );
    let merged = run(&["manifest", "merge", path(&out)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    let frames: Vec<u64> = (manifest["frames"].as_array().unwrap().iter())
        .map(|f| f["frame"].as_u64().unwrap())
        .collect();
    assert_eq!(frames, (1..=u64::from(FRAMES)).collect::<Vec<_>>());
    let check = run(&["verify", path(&out), "--timeline", path(&timeline)]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
}

/// Small and quick: for the tests of messages.
fn tiny(dir: &Path, samples: u32) -> PathBuf {
    let json = format!(
        r#"{{"name": "tiny", "frames": 6, "resolution": [16, 16], "samples": {samples},
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 30}}]}}]}}"#
    );
    let path = dir.join(format!("tiny-{samples}.json"));
    std::fs::write(&path, json).unwrap();
    path
}

#[test]
fn a_missing_timeline_is_bad_input() {
    let output = run(&["check", "no-such-timeline.json"]);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        stderr(&output),
        "error: cannot read no-such-timeline.json: No such file or directory (os error 2)\n"
    );
}

#[test]
fn an_unwritable_directory_is_one_message_and_exit_1() {
    let work = tempfile::tempdir().unwrap();
    let timeline = tiny(work.path(), 1);
    // Under a regular file (ENOTDIR): fails even for root, who ignores permissions.
    let out = timeline.join("out");
    let output = render(&timeline, &out, &[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_eq!(
        stderr(&output),
        format!("error: {}: Not a directory (os error 20)\n", out.display())
    );
    let proc_dir = Path::new("/proc/self/hilight-out");
    let output = render(&timeline, proc_dir, &[]);
    match output.status.code() {
        Some(1) => assert!(
            stderr(&output).contains("/proc/self/hilight-out"),
            "{}",
            stderr(&output)
        ),
        other => eprintln!("skipped: /proc is writable here ({other:?})"),
    }
}

#[test]
fn another_timeline_s_directory_is_refused_without_force() {
    let work = tempfile::tempdir().unwrap();
    let out = work.path().join("out");
    assert!(render(&tiny(work.path(), 1), &out, &[]).status.success());
    let other = tiny(work.path(), 2);
    let refused = render(&other, &out, &[]);
    assert_eq!(refused.status.code(), Some(2));
    let message = stderr(&refused);
    assert!(
        message.contains(&format!(
            "{} holds another timeline's render",
            out.display()
        )) && message.contains("--force")
            && message.contains("--out DIR"),
        "{message}"
    );
    let forced = render(&other, &out, &["--force"]);
    assert!(forced.status.success(), "{}", stderr(&forced));
    assert_verified(&out);
}

#[test]
fn verify_lists_damaged_missing_and_extra_files() {
    let work = tempfile::tempdir().unwrap();
    let out = work.path().join("out");
    let timeline = tiny(work.path(), 1);
    assert!(render(&timeline, &out, &[]).status.success());
    let exr = out.join("exr/tiny.0002.exr");
    let bytes = std::fs::read(&exr).unwrap();
    std::fs::write(&exr, &bytes[..bytes.len() / 2]).unwrap();
    std::fs::remove_file(out.join("png/phong/tiny.0005.png")).unwrap();
    std::fs::remove_file(out.join("png/lambert/tiny.0006.png")).unwrap();
    std::fs::write(out.join("exr/tiny.0007.exr"), b"stray").unwrap();
    let output = run(&["verify", path(&out)]);
    assert_eq!(output.status.code(), Some(3));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains(&format!("damaged: {}", exr.display())),
        "{text}"
    );
    assert!(
        text.contains("missing: ") && text.contains("phong/tiny.0005.png"),
        "{text}"
    );
    assert!(
        text.contains("extra: ") && text.contains("tiny.0007.exr"),
        "{text}"
    );
    assert!(text.contains("render again: --frames 2,5-6\n"), "{text}");
    assert!(
        stderr(&output).contains("--out ") && stderr(&output).contains(" --frames 2,5-6`"),
        "{}",
        stderr(&output)
    );
    let redo = render(&timeline, &out, &["--frames", "2,5-6"]);
    assert!(redo.status.success(), "{}", stderr(&redo));
    std::fs::remove_file(out.join("exr/tiny.0007.exr")).unwrap();
    assert!(run(&["verify", path(&out)]).status.success());
}
