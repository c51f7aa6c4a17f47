//! The faults that fault injection found (issue 13, items 4 and 5), each
//! reproduced: special and oversized input files, parameters that overflow
//! f32, timelines `check` accepted and `render` could not finish, damaged
//! frames that `verify` and `--resume` missed, exit codes after a crash,
//! incomplete shard sets, two renders into one directory, a movie left by
//! a kill, loosely read BPT files and `null` keys, the memory of many
//! variants, and writes outside the output directory.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

/// A timeline with one object of `object` (a JSON object).
fn timeline_with(dir: &Path, object: &str) -> PathBuf {
    let json = format!(
        r#"{{"name": "t", "frames": 1, "resolution": [16, 16], "objects": [{object}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}]}}]}}"#
    );
    let path = dir.join("t.json");
    std::fs::write(&path, json).unwrap();
    path
}

/// Run `hilight ARGS`, killed after 60 s: a run that blocks (on a FIFO)
/// fails the test instead of hanging it.
fn run_bounded(args: &[&str]) -> Output {
    let mut child = hilight(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("hilight {args:?} did not finish in 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// The run exited with `code`, and its standard error contains `words`.
fn assert_fails(output: &Output, code: i32, words: &[&str]) {
    let message = stderr(output);
    assert_eq!(output.status.code(), Some(code), "{message}");
    for word in words {
        assert!(message.contains(word), "`{word}` not in: {message}");
    }
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(status.success());
}

/// Every special file in place of each input file: refused at once with
/// exit 2, naming it.
#[test]
fn special_files_are_refused_naming_them() {
    let work = tempfile::tempdir().unwrap();
    let fifo = work.path().join("fifo");
    mkfifo(&fifo);
    for special in [Path::new("/dev/zero"), Path::new("/dev/urandom"), &fifo] {
        let name = path(special);
        let objects = [
            format!(r#"{{"type": "mesh", "file": "{name}", "material": "mgo"}}"#),
            format!(r#"{{"type": "bezier", "file": "{name}", "material": "mgo"}}"#),
            format!(
                r#"{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material":
                 {{"roughness_texture": {{"pattern": "image", "file": "{name}"}}}}}}"#
            ),
        ];
        for object in &objects {
            let timeline = timeline_with(work.path(), object);
            let output = run_bounded(&["check", path(&timeline)]);
            assert_fails(&output, 2, &[name, "not a regular file"]);
        }
        let output = run_bounded(&["check", name]);
        assert_fails(&output, 2, &[name, "not a regular file"]);
        // A shard manifest that is a special file.
        let out = work.path().join("merge");
        std::fs::create_dir_all(&out).unwrap();
        let manifest = out.join("manifest.shard-1-of-1.json");
        let _ = std::fs::remove_file(&manifest);
        std::os::unix::fs::symlink(special, &manifest).unwrap();
        let output = run_bounded(&["manifest", "merge", path(&out)]);
        assert_fails(
            &output,
            2,
            &["manifest.shard-1-of-1.json", "not a regular file"],
        );
    }
}

/// A timeline file past its 16 MiB limit (sparse: no disk used).
#[test]
fn oversized_timelines_are_refused() {
    let work = tempfile::tempdir().unwrap();
    let big = work.path().join("big.json");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(hilight::input::TIMELINE_LIMIT + 1).unwrap();
    let output = run_bounded(&["check", path(&big)]);
    assert_fails(&output, 2, &["big.json", "larger than the limit of 16 MiB"]);
}

/// A small file can claim a huge picture: the decoded size is bounded.
#[test]
fn texture_images_past_the_side_limit_are_refused() {
    let work = tempfile::tempdir().unwrap();
    let wide = work.path().join("wide.png");
    let side = hilight::input::IMAGE_SIDE_LIMIT + 1;
    image::GrayImage::new(side, 1).save(&wide).unwrap();
    let object = format!(
        r#"{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material":
         {{"roughness_texture": {{"pattern": "image", "file": "{}"}}}}}}"#,
        path(&wide)
    );
    let timeline = timeline_with(work.path(), &object);
    let output = run_bounded(&["check", path(&timeline)]);
    assert_fails(&output, 2, &["wide.png", "8192"]);
}

/// pd = 1e38 at 4 samples summed to +Inf in a float EXR.
#[test]
fn coefficients_that_overflow_f32_are_refused() {
    let work = tempfile::tempdir().unwrap();
    let object =
        r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"pd": 1e38}}"#;
    let timeline = timeline_with(work.path(), object);
    let output = run(&["check", path(&timeline)]);
    assert_fails(&output, 2, &["objects[0].material.pd", "1e6"]);
    for (key, extra) in [
        ("ambient", r#", "ambient": 1e37"#),
        ("lights[0].intensity", ""),
    ] {
        let json = std::fs::read_to_string(timeline_with(
            work.path(),
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}"#,
        ))
        .unwrap();
        let json = match key {
            "ambient" => json.replacen(r#""frames": 1"#, &format!(r#""frames": 1{extra}"#), 1),
            _ => json.replacen(r#""keys""#, r#""intensity": 1e37, "keys""#, 1),
        };
        let path_ = work.path().join("overflow.json");
        std::fs::write(&path_, json).unwrap();
        let output = run(&["check", path(&path_)]);
        assert_fails(&output, 2, &[key]);
    }
}

/// What `check` accepted and `render` could not finish: a name too long for
/// the temporary file names, and frame rates ffmpeg refuses.
#[test]
fn timelines_render_cannot_finish_are_refused_by_check() {
    let work = tempfile::tempdir().unwrap();
    let long = "n".repeat(236);
    let timeline = write_timeline(work.path(), &long, 1, "");
    assert_fails(
        &run(&["check", path(&timeline)]),
        2,
        &["name", "at most 100"],
    );
    let variant = "v".repeat(250);
    let extra = format!(r#", "variants": [{{"name": "{variant}", "override": {{}}}}]"#);
    let timeline = write_timeline(work.path(), "t", 1, &extra);
    assert_fails(
        &run(&["check", path(&timeline)]),
        2,
        &["variants[0].name", "at most 100"],
    );
    for fps in ["1e-38", "1e30"] {
        let timeline = write_timeline(work.path(), "t", 1, &format!(r#", "fps": {fps}"#));
        assert_fails(&run(&["check", path(&timeline)]), 2, &["fps", "ffmpeg"]);
    }
}

/// Four frames and the files verify and --resume must see as damaged.
fn damage(out: &Path) {
    let exr = |frame: u32| out.join(format!("exr/d.{frame:04}.exr"));
    // A renamed channel: torrance-sparrow.R → .Q (same length, still sorted).
    let mut bytes = std::fs::read(exr(1)).unwrap();
    let at = (bytes.windows(18))
        .position(|w| w == b"torrance-sparrow.R")
        .unwrap();
    bytes[at + 17] = b'Q';
    std::fs::write(exr(1), bytes).unwrap();
    // Swapped frames: each header names the other frame.
    let swap = out.join("swap.exr");
    std::fs::rename(exr(2), &swap).unwrap();
    std::fs::rename(exr(3), exr(2)).unwrap();
    std::fs::rename(&swap, exr(3)).unwrap();
    // Bytes after a complete EXR and a complete PNG.
    let append = |file: PathBuf| {
        let mut bytes = std::fs::read(&file).unwrap();
        bytes.extend_from_slice(b"appended");
        std::fs::write(&file, bytes).unwrap();
    };
    append(exr(4));
    append(out.join("png/phong/d.0005.png"));
}

#[test]
fn verify_and_resume_find_damaged_frames() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "d", 6, "");
    let reference = work.path().join("reference");
    assert!(render(&timeline, &reference, &[]).status.success());
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    damage(&out);
    let check = run(&["verify", path(&out)]);
    let report = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{report}");
    for frame in [
        "d.0001.exr",
        "d.0002.exr",
        "d.0003.exr",
        "d.0004.exr",
        "d.0005.png",
    ] {
        assert!(
            report
                .lines()
                .any(|l| l.starts_with("damaged:") && l.contains(frame)),
            "{frame} not damaged in: {report}"
        );
    }
    assert!(report.contains("--frames 1-5"), "{report}");
    let resumed = render(&timeline, &out, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_same_files(&output_files(&out), &output_files(&reference));
    assert_verified(&out);
}

/// After a kill (no manifest) or a full disk (a manifest cut short),
/// `verify` says incomplete (3), not bad input (2), and `--resume` rebuilds
/// a damaged manifest.
#[test]
fn a_render_cut_short_is_incomplete_and_its_manifest_rebuilt() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "m", 3, "");
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let manifest = out.join("manifest.json");
    let text = std::fs::read(&manifest).unwrap();
    std::fs::write(&manifest, &text[..text.len() / 2]).unwrap();
    let damaged = run(&["verify", path(&out)]);
    assert_fails(&damaged, 3, &["manifest.json", "damaged"]);
    let resumed = render(&timeline, &out, &["--resume"]);
    assert_fails(&resumed, 0, &["manifest.json is damaged"]);
    assert_verified(&out);
    std::fs::remove_file(&manifest).unwrap();
    assert_fails(&run(&["verify", path(&out)]), 3, &["holds no manifest"]);
    let nowhere = work.path().join("nowhere");
    assert_fails(&run(&["verify", path(&nowhere)]), 2, &["not a directory"]);
}

#[test]
fn merge_refuses_a_missing_shard_and_stray_shard_counts() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "s", 4, "");
    let out = work.path().join("out");
    for shard in ["1/3", "3/3"] {
        let output = render(&timeline, &out, &["--shard", shard]);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let merged = run(&["manifest", "merge", path(&out)]);
    assert_fails(&merged, 3, &["manifest.shard-2-of-3.json"]);
    assert!(!out.join("manifest.json").exists());
    for shard in ["2/3", "1/2"] {
        assert!(
            render(&timeline, &out, &["--shard", shard])
                .status
                .success()
        );
    }
    let merged = run(&["manifest", "merge", path(&out)]);
    assert_fails(
        &merged,
        3,
        &["manifest.shard-1-of-2.json", "manifest.shard-1-of-3.json"],
    );
    std::fs::remove_file(out.join("manifest.shard-1-of-2.json")).unwrap();
    let merged = run(&["manifest", "merge", path(&out)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    assert_verified(&out);
}

/// Found by fault injection: a shard manifest under another shard's name
/// (shard 2's copied over shard 1's) merged into a manifest that lacked
/// shard 1's frames, and shards that dealt the frames out in different
/// ways merged as one render.
#[test]
fn merge_refuses_a_shard_manifest_under_another_name_or_mode() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "s", 4, "");
    let out = work.path().join("out");
    for shard in ["1/2", "2/2"] {
        let output = render(&timeline, &out, &["--shard", shard]);
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let (one, two) = (
        out.join("manifest.shard-1-of-2.json"),
        out.join("manifest.shard-2-of-2.json"),
    );
    let kept = std::fs::read(&one).unwrap();
    std::fs::copy(&two, &one).unwrap();
    let merged = run(&["manifest", "merge", path(&out)]);
    assert_fails(
        &merged,
        2,
        &["manifest.shard-1-of-2.json", "records shard 2/2"],
    );
    assert!(!out.join("manifest.json").exists());
    std::fs::write(&one, kept).unwrap();
    let blocked = ["--shard", "2/2", "--shard-mode", "blocked"];
    assert!(render(&timeline, &out, &blocked).status.success());
    let merged = run(&["manifest", "merge", path(&out)]);
    assert_fails(&merged, 2, &["interleaved", "blocked"]);
    assert!(!out.join("manifest.json").exists());
    assert!(
        render(&timeline, &out, &["--shard", "2/2"])
            .status
            .success()
    );
    let merged = run(&["manifest", "merge", path(&out)]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    assert_verified(&out);
}

/// A render finds the directory's manifest locked by another: it stops at
/// once with exit 1 and says why, writing nothing; shards, with their own
/// manifests, still render side by side.
#[test]
fn a_second_render_into_a_locked_directory_stops() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "l", 2, "");
    let out = work.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let held = hilight::sequence::lock(&out.join("manifest.json")).unwrap();
    let second = render(&timeline, &out, &[]);
    assert_fails(&second, 1, &["another hilight process"]);
    assert!(!out.join("exr").exists());
    let shard = render(&timeline, &out, &["--shard", "1/2"]);
    assert!(shard.status.success(), "{}", stderr(&shard));
    drop(held);
    assert!(render(&timeline, &out, &[]).status.success());
    assert_verified(&out);
}

/// Two comparison variants of one model, and their grid.
fn comparison(dir: &Path) -> PathBuf {
    let extra = r#", "models": ["phong"], "variants": [{"name": "a", "override": {}},
        {"name": "b", "override": {"ambient": 0.2}}]"#;
    write_timeline(dir, "c", 2, extra)
}

/// A grid frame with bytes appended: verify finds it damaged, and
/// --resume renders it again.
#[test]
fn a_damaged_grid_frame_is_found_and_rendered_again() {
    let work = tempfile::tempdir().unwrap();
    let timeline = comparison(work.path());
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let grid = out.join("png/compare/c.0001.png");
    let whole = std::fs::read(&grid).unwrap();
    let mut bytes = whole.clone();
    bytes.extend_from_slice(b"appended");
    std::fs::write(&grid, bytes).unwrap();
    let check = run(&["verify", path(&out)]);
    let report = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{report}");
    assert!(
        report.contains("damaged: ") && report.contains("c.0001.png"),
        "{report}"
    );
    assert!(render(&timeline, &out, &["--resume"]).status.success());
    assert!(
        std::fs::read(&grid).unwrap() == whole,
        "--resume kept the damaged grid frame"
    );
    assert_verified(&out);
}

/// A kill during the movie step leaves the movie's temporary file: verify
/// reports it, and --resume removes it.
#[test]
fn a_movie_left_by_a_kill_is_reported_and_removed() {
    let work = tempfile::tempdir().unwrap();
    let timeline = comparison(work.path());
    let out = work.path().join("out");
    let output = render(&timeline, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let leftover = out.join(".c-compare.mp4.4242.tmp");
    std::fs::write(&leftover, b"half a movie").unwrap();
    let check = run(&["verify", path(&out)]);
    let report = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{report}");
    assert!(report.contains(".c-compare.mp4.4242.tmp"), "{report}");
    assert!(render(&timeline, &out, &["--resume"]).status.success());
    assert!(!leftover.exists());
    assert_verified(&out);
    // A movie cut short under its final name, and a contact sheet with
    // bytes appended, are damaged.
    let movie = out.join("c-compare.mp4");
    if movie.exists() && hilight::output::movie::find_program("ffprobe").is_some() {
        let bytes = std::fs::read(&movie).unwrap();
        std::fs::write(&movie, &bytes[..bytes.len() / 2]).unwrap();
        let check = run(&["verify", path(&out)]);
        let report = String::from_utf8_lossy(&check.stdout);
        assert_eq!(check.status.code(), Some(3), "{report}");
        assert!(
            report.contains("damaged: ") && report.contains("c-compare.mp4"),
            "{report}"
        );
        assert!(run(&["movie", path(&out)]).status.success());
    } else {
        assert!(
            std::env::var("CI").is_err(),
            "CI must have ffmpeg and ffprobe"
        );
        eprintln!("skipping the movie check: no ffmpeg or ffprobe on PATH");
    }
    let sheet = out.join("c-contact.png");
    let mut bytes = std::fs::read(&sheet).unwrap();
    bytes.extend_from_slice(b"appended");
    std::fs::write(&sheet, bytes).unwrap();
    let check = run(&["verify", path(&out)]);
    assert_eq!(check.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&check.stdout).contains("c-contact.png"));
}

#[test]
fn bpt_files_must_hold_exactly_the_patches_they_declare() {
    let work = tempfile::tempdir().unwrap();
    let patch = "3 3\n".to_owned() + &"0 0 0\n".repeat(16);
    for (name, text) in [
        ("more.bpt", format!("1\n{patch}{patch}")),
        ("trailing.bpt", format!("1\n{patch}end\n")),
    ] {
        let file = work.path().join(name);
        std::fs::write(&file, text).unwrap();
        let object = format!(
            r#"{{"type": "bezier", "file": "{}", "material": "mgo"}}"#,
            path(&file)
        );
        let timeline = timeline_with(work.path(), &object);
        assert_fails(&run(&["check", path(&timeline)]), 2, &[name, "declares"]);
    }
}

/// `null` is not a value: it does not silently mean the default. In a
/// variant's override (a merge patch) it removes a key, as RFC 7386 says.
#[test]
fn null_keys_are_refused_except_in_merge_patches() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "t", 1, r#", "fps": null"#);
    assert_fails(&run(&["check", path(&timeline)]), 2, &["fps", "null"]);
    let nested = timeline_with(
        work.path(),
        r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"pd": null}}"#,
    );
    let output = run(&["check", path(&nested)]);
    assert_fails(&output, 2, &["objects[0].material.pd", "null"]);
    let patch = r#", "ambient": 0.1, "variants": [{"name": "a", "override": {"ambient": null}}]"#;
    let timeline = write_timeline(work.path(), "t", 1, patch);
    let output = run(&["check", path(&timeline)]);
    assert!(output.status.success(), "{}", stderr(&output));
}

/// The framebuffers of all variants of a frame count: 8192² of one model
/// is 1 GiB, 20 variants of it 20 GiB.
#[test]
fn memory_is_bounded_counting_variants() {
    let work = tempfile::tempdir().unwrap();
    let variants: Vec<String> = (0..20)
        .map(|i| format!(r#"{{"name": "v{i}", "override": {{}}}}"#))
        .collect();
    let extra = format!(
        r#", "models": ["lambert"], "variants": [{}]"#,
        variants.join(", ")
    );
    let timeline = write_timeline(work.path(), "big", 1, &extra);
    let json = std::fs::read_to_string(&timeline)
        .unwrap()
        .replace("[16, 16]", "[8000, 8000]");
    std::fs::write(&timeline, json).unwrap();
    let output = run(&["check", path(&timeline)]);
    assert_fails(&output, 2, &["resolution", "20 variants", "at most 1 GiB"]);
}

/// Names, variant names and symlinked folders cannot put a file outside
/// the output directory.
#[test]
fn writes_stay_inside_the_output_directory() {
    let work = tempfile::tempdir().unwrap();
    for name in ["../escape", "a/b", "..", "/tmp/x"] {
        let json = std::fs::read_to_string(write_timeline(work.path(), "t", 1, ""))
            .unwrap()
            .replacen(r#""name": "t""#, &format!(r#""name": "{name}""#), 1);
        let file = work.path().join("named.json");
        std::fs::write(&file, json).unwrap();
        assert_fails(&run(&["check", path(&file)]), 2, &["name"]);
    }
    let inside = work.path().join("inside");
    let sandbox = inside.join("out");
    let extra = r#", "models": ["phong"], "variants": [{"name": "../../escaped", "override": {}},
        {"name": "/tmp/abs", "override": {}}]"#;
    let timeline = write_timeline(&inside_dir(&inside), "v", 1, extra);
    let output = render(&timeline, &sandbox, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut outside: Vec<_> = std::fs::read_dir(&inside)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    outside.sort();
    assert_eq!(
        outside,
        ["out", "v.json"],
        "files written beside the output"
    );
    assert!(sandbox.join("variants/escaped").is_dir());
    assert!(sandbox.join("variants/tmp-abs").is_dir());
    // A folder of the output that is a link to elsewhere is refused.
    let elsewhere = work.path().join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let linked = work.path().join("linked");
    std::fs::create_dir_all(&linked).unwrap();
    std::os::unix::fs::symlink(&elsewhere, linked.join("exr")).unwrap();
    let plain = write_timeline(work.path(), "p", 1, "");
    let output = render(&plain, &linked, &[]);
    assert_fails(&output, 2, &["symbolic link", "exr"]);
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 0);
}

fn inside_dir(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    dir.to_path_buf()
}

/// A point light on the surface it lights: at the lit point itself the
/// inverse-square falloff is 1/0 and the direction 0/0 (one sample at the
/// pixel's centre hits it). A light 10⁴ from the camera target and 10⁻³
/// above a surface: the falloff there is 10¹⁴, and with colours and
/// coefficients at their bound of 1e6 four samples sum past f32's range.
/// Every value a float EXR holds is finite and at most `MAX_RADIANCE` all
/// the same, and the render warns how many it clamped, as the half-float
/// path does.
#[test]
fn a_point_light_on_the_surface_writes_only_finite_values() {
    let work = tempfile::tempdir().unwrap();
    let material = r#"{"pd": 1e6, "ps": 1e6, "color": [1e6, 0, 1e6]}"#;
    let on_the_surface = (1, r#"[0, 0, 5]"#, r#"[0, 0, 0]"#, 1);
    let far_and_near = (4, r#"[0, 0, 20000]"#, r#"[0, 0, 9998.999]"#, 10000);
    for (samples, eye, center, distance) in [on_the_surface, far_and_near] {
        let json = format!(
            r#"{{"name": "p", "frames": 1, "resolution": [17, 17], "samples": {samples},
 "camera": {{"eye": {eye}, "target": [0, 0, 0]}},
 "objects": [{{"type": "sphere", "center": {center}, "radius": 1, "material": {material}}}],
 "lights": [{{"type": "point", "distance": {distance}, "intensity": 1e6,
              "color": [1e6, 1e6, 1e6], "keys": [{{"frame": 1, "azimuth": 0}}]}}],
 "output": {{"exr": "float"}}}}"#
        );
        let timeline = work.path().join(format!("p{samples}.json"));
        std::fs::write(&timeline, json).unwrap();
        let out = work.path().join(format!("out{samples}"));
        let output = render(&timeline, &out, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        let (channels, _) = common::exr::channels(&out.join("exr/p.0001.exr"));
        for (name, values) in &channels {
            let bad = (values.iter())
                .filter(|v| !v.is_finite() || v.abs() > hilight::film::MAX_RADIANCE)
                .count();
            assert_eq!(
                bad, 0,
                "{samples} samples: {bad} non-finite or huge values in {name}"
            );
        }
        assert!(
            stderr(&output).contains("were clamped"),
            "{samples} samples: no warning: {}",
            stderr(&output)
        );
        assert_verified(&out);
    }
}

/// A point light 10²⁰ from the target lights a unit sphere as the
/// directional light of its azimuth and elevation does: the distance's
/// square overflowed f32, which made the light's direction 0 and every
/// frame black.
#[test]
fn a_point_light_past_f32_squares_lights_as_from_infinity() {
    let work = tempfile::tempdir().unwrap();
    let mut frames = Vec::new();
    for light in [
        r#""type": "point", "distance": 1e20"#,
        r#""type": "directional""#,
    ] {
        let json = format!(
            r#"{{"name": "p", "frames": 1, "resolution": [24, 24], "samples": 1,
 "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5}},
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}}],
 "lights": [{{{light}, "keys": [{{"frame": 1, "azimuth": 30, "elevation": 20}}]}}],
 "models": ["lambert", "torrance-sparrow"], "output": {{"exr": "float", "png": false}}}}"#
        );
        let timeline = work.path().join("p.json");
        std::fs::write(&timeline, json).unwrap();
        let out = work.path().join(format!("out{}", frames.len()));
        let output = render(&timeline, &out, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        frames.push(common::exr::channels(&out.join("exr/p.0001.exr")).0);
    }
    let (point, directional) = (&frames[0], &frames[1]);
    for ((name, point), (_, directional)) in point.iter().zip(directional) {
        let lit = directional.iter().filter(|&&v| v > 0.05).count();
        assert!(lit > 20, "{name}: {lit} lit pixels");
        for (p, d) in point.iter().zip(directional) {
            assert!(
                (p - d).abs() <= 1e-5 * d.max(1.0),
                "{name}: {p} against {d}"
            );
        }
    }
}

/// A kill during the movie step of a plain timeline leaves a per-model
/// movie's temporary file (and a comparison's with `movie_per_model`, a
/// variant's): `verify` reports them, and `--resume` removes them.
#[test]
fn per_model_movie_leftovers_are_reported_and_removed() {
    let work = tempfile::tempdir().unwrap();
    let plain = write_timeline(work.path(), "d", 2, r#", "models": ["phong"]"#);
    let extra = r#", "models": ["phong"], "variants": [{"name": "a", "override": {}}],
        "output": {"movie_per_model": true}"#;
    let compare = write_timeline(work.path(), "c", 2, extra);
    for (timeline, leftover) in [
        (plain, ".d-phong.mp4.4242.tmp"),
        (compare, ".c-a-phong.gif.4242.tmp"),
    ] {
        let out = work.path().join(leftover);
        let output = render(&timeline, &out, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        let leftover = out.join(leftover);
        std::fs::write(&leftover, b"half a movie").unwrap();
        let check = run(&["verify", path(&out)]);
        let report = String::from_utf8_lossy(&check.stdout);
        assert_eq!(check.status.code(), Some(3), "{report}");
        assert!(
            report.contains(&format!("extra: {}", leftover.display())),
            "{report}"
        );
        let resumed = render(&timeline, &out, &["--resume"]);
        assert!(resumed.status.success(), "{}", stderr(&resumed));
        assert!(!leftover.exists(), "--resume left {}", leftover.display());
        assert_verified(&out);
        // `hilight movie`, the way to remake movies, removes them too (a
        // killed `hilight movie` leaves one): it left them to `verify`.
        std::fs::write(&leftover, b"half a movie").unwrap();
        let remade = run(&["movie", path(&out)]);
        assert!(remade.status.success(), "{}", stderr(&remade));
        assert!(!leftover.exists(), "`movie` left {}", leftover.display());
        assert_verified(&out);
    }
}

/// `hilight movie DIR` writes the movies of the sequence a render may be
/// writing: it takes the directory's lock, and stops (exit 1) while a
/// render (or a shard) holds it.
#[test]
fn movie_stops_while_a_render_holds_the_directory() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "l", 2, r#", "models": ["phong"]"#);
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    for manifest in ["manifest.json", "manifest.shard-1-of-2.json"] {
        let held = hilight::sequence::lock(&out.join(manifest)).unwrap();
        let movie = run(&["movie", path(&out)]);
        assert_fails(&movie, 1, &["another hilight process"]);
        drop(held);
    }
    let movie = run(&["movie", path(&out)]);
    assert!(movie.status.success(), "{}", stderr(&movie));
}

/// The movie of `stem` in `out` (MP4, or GIF without ffmpeg).
fn movie_of(out: &Path, stem: &str) -> PathBuf {
    let mp4 = out.join(format!("{stem}.mp4"));
    match mp4.exists() {
        true => mp4,
        false => out.join(format!("{stem}.gif")),
    }
}

/// `verify` checks every movie a complete sequence has (each model's, the
/// comparison's) and the contact sheet: missing, or cut short.
#[test]
fn verify_checks_every_movie_and_the_contact_sheet() {
    let work = tempfile::tempdir().unwrap();
    let extra = r#", "models": ["phong", "lambert"], "output": {"movie_per_model": true}"#;
    let timeline = write_timeline(work.path(), "d", 3, extra);
    let out = work.path().join("plain");
    assert!(render(&timeline, &out, &[]).status.success());
    let gone = movie_of(&out, "d-phong");
    let cut = movie_of(&out, "d-lambert");
    std::fs::remove_file(&gone).unwrap();
    let bytes = std::fs::read(&cut).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let check = run(&["verify", path(&out)]);
    let report = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{report}");
    assert!(
        report.contains(&format!("missing: {}", gone.display())),
        "{report}"
    );
    assert!(
        report.contains(&format!("damaged: {}", cut.display())),
        "{report}"
    );
    // Without ffmpeg, the missing movie is the GIF `hilight movie` would make.
    let blind = hilight(&["verify", path(&out)])
        .env("PATH", "")
        .output()
        .unwrap();
    let report = String::from_utf8_lossy(&blind.stdout);
    assert_eq!(blind.status.code(), Some(3), "{report}");
    let gif = gone.with_extension("gif");
    assert!(
        report.contains(&format!("missing: {}", gif.display())),
        "{report}"
    );
    assert!(run(&["movie", path(&out)]).status.success());
    assert_verified(&out);

    let compare = comparison(work.path());
    let out = work.path().join("compare");
    assert!(render(&compare, &out, &[]).status.success());
    let sheet = out.join("c-contact.png");
    std::fs::remove_file(&sheet).unwrap();
    let check = run(&["verify", path(&out)]);
    let report = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "{report}");
    assert!(
        report.contains(&format!("missing: {}", sheet.display())),
        "{report}"
    );
    assert!(run(&["movie", path(&out)]).status.success());
    assert_verified(&out);
}
