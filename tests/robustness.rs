//! The binary under real signals and on several processes: a render killed
//! by SIGINT or SIGKILL leaves only complete files under final names, and
//! `--resume` finishes it to the same bytes as an uninterrupted run; three
//! shards run as separate processes give the same bytes as one run; bad
//! directories and files get one clear message and the documented exit code.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::Stdio;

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

/// An uninterrupted single-process render, the reference.
fn reference(work: &Path, timeline: &Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    let out = work.join("reference");
    let output = render(timeline, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let files = output_files(&out);
    assert_eq!(
        files.len(),
        FRAMES as usize * 7 + 4,
        "one EXR, four PNGs, the viewer's script and the grid a frame; the movie, the page, \
         metrics.csv and the differences plot"
    );
    files
}

fn interrupt_then_resume(signal_name: &str) {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path());
    let expected = reference(work.path(), &timeline);
    let out = work.path().join(signal_name);
    let mut child = hilight(&["render", path(&timeline), "--out", path(&out), "--quiet"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_files(&mut child, &out.join("exr"), 3);
    if exit_code(signal_name).is_none() {
        // What SIGKILL leaves is the render's last checkpoint of its manifest.
        wait_for_manifest(&mut child, &out.join("manifest.json"));
    }
    signal(&child, signal_name);
    let output = child.wait_with_output().unwrap();
    if let Some(code) = exit_code(signal_name) {
        assert_eq!(output.status.code(), Some(code), "{}", stderr(&output));
        let message = stderr(&output);
        assert!(
            message.contains("--resume") && message.contains(&format!("SIG{signal_name}")),
            "{message}"
        );
        let (listed, _) = manifest_frames(&out.join("manifest.json"));
        assert!(
            listed.len() >= 3 && listed.len() < FRAMES as usize,
            "{} frames listed",
            listed.len()
        );
    } else {
        assert_eq!(output.status.code(), None, "killed by a signal");
        // A temporary file a killed write would leave, for the resume to remove.
        std::fs::write(out.join("exr/.probe.0002.exr.4242.tmp"), b"partial").unwrap();
    }
    assert_only_complete_files(&timeline, &out);
    // The frames the manifest on disk lists are kept by the resume, their
    // files untouched. Killed outright, a render used to leave no manifest,
    // and `--resume` rendered every frame of a comparison grid again.
    let kept = listed_exrs(&out);
    assert!(
        !kept.is_empty(),
        "no manifest lists a frame after the {signal_name}"
    );
    let resumed = render(&timeline, &out, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let after = listed_exrs(&out);
    assert!(
        kept.iter().all(|exr| after.contains(exr)),
        "frames rewritten"
    );
    assert_same_files(&output_files(&out), &expected);
    assert_verified(&out);
}

/// Wait until the render `child` has written the manifest at `path`.
fn wait_for_manifest(child: &mut std::process::Child, path: &Path) {
    let start = std::time::Instant::now();
    while !path.is_file() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the render ended first"
        );
        assert!(start.elapsed().as_secs() < 30, "no manifest appeared");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

/// The EXR of each frame the manifest in `out` lists, with its inode.
fn listed_exrs(out: &Path) -> Vec<(PathBuf, u64)> {
    use std::os::unix::fs::MetadataExt;
    let manifest = out.join("manifest.json");
    if !manifest.is_file() {
        return Vec::new();
    }
    let (frames, _) = manifest_frames(&manifest);
    (frames.iter())
        .map(|frame| {
            let exr = out.join(format!("exr/probe.{frame:04}.exr"));
            let inode = std::fs::metadata(&exr).unwrap().ino();
            (exr, inode)
        })
        .collect()
}

/// The exit code the shell gives a command that a caught `signal` stopped
/// (128 + its number), None for SIGKILL, which cannot be caught.
fn exit_code(signal: &str) -> Option<i32> {
    match signal {
        "INT" => Some(130),
        "TERM" => Some(143),
        _ => None,
    }
}

#[test]
fn sigint_then_resume_gives_the_uninterrupted_bytes() {
    interrupt_then_resume("INT");
}

#[test]
fn sigterm_then_resume_gives_the_uninterrupted_bytes() {
    interrupt_then_resume("TERM");
}

#[test]
fn sigkill_then_resume_gives_the_uninterrupted_bytes() {
    interrupt_then_resume("KILL");
}

/// SIGTERM while the movies are made, every frame written: the render
/// stopped taking frames, made every movie all the same and exited 0. It
/// now stops before the next movie and exits 143, and `--resume` makes the
/// rest. ffmpeg is called through a script that first waits a second, so
/// that the signal falls inside the step.
#[cfg(unix)]
#[test]
fn sigterm_while_the_movies_are_made_exits_143() {
    use std::os::unix::fs::PermissionsExt;
    let Some(real) = hilight::output::movie::find_program("ffmpeg") else {
        return unavailable("ffmpeg, to make the movies");
    };
    let system_path = std::env::var("PATH").unwrap_or_default();
    let work = tempfile::tempdir().unwrap();
    let (bin, started) = (work.path().join("bin"), work.path().join("started"));
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::create_dir_all(&started).unwrap();
    let ffmpeg = bin.join("ffmpeg");
    let script = format!(
        "#!/bin/sh\ntouch '{}'/$$\nsleep 1\nexec '{}' \"$@\"\n",
        started.display(),
        real.display()
    );
    std::fs::write(&ffmpeg, script).unwrap();
    std::fs::set_permissions(&ffmpeg, std::fs::Permissions::from_mode(0o755)).unwrap();
    let timeline = write_timeline(
        work.path(),
        "m",
        3,
        r#", "output": {"movie_per_model": true}"#,
    );
    let out = work.path().join("out");
    let mut child = hilight(&["render", path(&timeline), "--out", path(&out), "--quiet"])
        .env("PATH", format!("{}:{system_path}", bin.display()))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_files(&mut child, &started, 1);
    signal(&child, "TERM");
    let output = child.wait_with_output().unwrap();
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(143), "{message}");
    assert!(
        message.contains("every frame was written") && message.contains("--resume"),
        "{message}"
    );
    let movies = |dir: &Path| {
        (std::fs::read_dir(dir).unwrap())
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".mp4")
            })
            .count()
    };
    // The grid's movie and one per model: the signal stopped the step after the first.
    assert_eq!(movies(&out), 1, "{message}");
    let resumed = hilight(&[
        "render",
        path(&timeline),
        "--out",
        path(&out),
        "--resume",
        "--quiet",
    ])
    .env("PATH", format!("{}:{system_path}", bin.display()))
    .output()
    .unwrap();
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_eq!(movies(&out), 5);
}

#[test]
fn three_shard_processes_give_one_run_s_bytes() {
    let work = tempfile::tempdir().unwrap();
    let timeline = timeline(work.path());
    let expected = reference(work.path(), &timeline);
    let out = work.path().join("shards");
    render_shards(&timeline, &out, 3);
    for k in 1..=3 {
        assert!(out.join(format!("manifest.shard-{k}-of-3.json")).is_file());
    }
    assert_same_files(&output_files(&out), &expected);
    let merged = run(&["manifest", "merge", path(&out)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let (frames, _) = manifest_frames(&out.join("manifest.json"));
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

/// Whether this machine lets a child mount a file system of its own (a
/// tmpfs in a private user and mount namespace): the reason if not.
fn cannot_mount_here(dir: &Path) -> Option<String> {
    let probe = std::process::Command::new("unshare")
        .args(["-rm", "mount", "-t", "tmpfs", "-o", "size=4k", "tmpfs"])
        .arg(dir)
        .output();
    match probe {
        Ok(output) if output.status.success() => None,
        Ok(output) => Some(stderr(&output).trim().to_owned()),
        Err(error) => Some(format!("unshare: {error}")),
    }
}

/// Render the probe onto a 384 KiB disk (a few frames of the 30) of its
/// own: the render's exit code and standard error, and a copy of what it
/// left on the disk; None (saying why) where no such disk can be mounted.
fn render_onto_a_full_disk(work: &Path) -> Option<(String, String, PathBuf)> {
    let timeline = timeline(work);
    let disk = work.join("disk");
    std::fs::create_dir(&disk).unwrap();
    if let Some(why) = cannot_mount_here(&disk) {
        eprintln!("skipped: cannot mount a small tmpfs to fill here ({why})");
        return None;
    }
    // The disk is in a mount namespace of the child alone: nothing outside
    // sees it, and it goes with the child, which copies what is on it.
    let saved = work.join("saved");
    let script = r#"mount -t tmpfs -o size=384k tmpfs "$1" || exit 99
"$2" render "$3" --out "$1/out" --quiet 2>"$4.stderr"
echo $? >"$4.code"
cp -a "$1/out" "$4""#;
    let status = std::process::Command::new("unshare")
        .args(["-rm", "sh", "-c", script, "sh", path(&disk)])
        .args([env!("CARGO_BIN_EXE_hilight"), path(&timeline), path(&saved)])
        .status()
        .unwrap();
    assert!(status.success(), "{status}");
    let read = |suffix: &str| std::fs::read_to_string(format!("{}.{suffix}", saved.display()));
    Some((read("code").unwrap(), read("stderr").unwrap(), saved))
}

#[test]
fn a_full_disk_is_one_message_naming_the_file_and_exit_1() {
    let work = tempfile::tempdir().unwrap();
    let Some((code, message, saved)) = render_onto_a_full_disk(work.path()) else {
        return;
    };
    assert_eq!(code.trim(), "1", "{message}");
    let prefix = format!("error: {}/out/", work.path().join("disk").display());
    assert!(
        message.starts_with(&prefix)
            && message.ends_with(": No space left on device (os error 28)\n")
            && message.lines().count() == 1,
        "{message}"
    );
    let files = output_files(&saved);
    let hidden: Vec<&PathBuf> = (files.keys())
        .filter(|f| f.file_name().unwrap().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "temporary files left: {hidden:?}");
    // Every EXR under a final name is complete.
    let scene = hilight::scene::load(&work.path().join("probe.json")).unwrap();
    let hash = hilight::sequence::timeline_hash(&scene);
    let report = hilight::verify::verify(&saved, &scene, &hash);
    let exrs = (report.problems.iter()).filter(|(f, _)| f.extension().unwrap() == "exr");
    for (file, problem) in exrs {
        assert_eq!(
            problem,
            &hilight::verify::Problem::Missing,
            "{}",
            file.display()
        );
    }
    assert!(
        files.keys().any(|f| f.extension().unwrap() == "exr"),
        "no frame fitted"
    );
}

#[test]
fn a_full_disk_leaves_every_file_complete() {
    let work = tempfile::tempdir().unwrap();
    if let Some((_, _, saved)) = render_onto_a_full_disk(work.path()) {
        assert_only_complete_files(&work.path().join("probe.json"), &saved);
    }
}
