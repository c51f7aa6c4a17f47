//! The input files a timeline names (issue 12, item 7): the manifest
//! records each one as resolved with its content's SHA-256; `--resume`
//! renders again the frames made from another content of a file and counts
//! them; `verify` names the file that changed; `verify` and `movie` work
//! from any working directory; a manifest of schema 1 is still read.

mod common;

use common::*;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Output;

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

const TRIANGLE: &str = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";

/// A 3-frame timeline in `dir/scenes/` of a mesh (`tri.obj`, beside it)
/// with `extra` keys.
fn mesh_timeline(dir: &Path, extra: &str) -> PathBuf {
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::write(scenes.join("tri.obj"), TRIANGLE).unwrap();
    let json = format!(
        r#"{{"name": "m", "frames": 3, "resolution": [16, 16], "samples": 1,
  "objects": [{{"type": "mesh", "file": "tri.obj", "material": "mgo"}}],
  "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}, {{"frame": 3, "azimuth": 60}}]}}],
  "models": ["lambert", "phong"]{extra}}}"#
    );
    let path = scenes.join("m.json");
    std::fs::write(&path, json).unwrap();
    path
}

/// `hilight ARGS` run in the working directory `cwd`.
fn run_in(cwd: &Path, args: &[&str]) -> Output {
    hilight(args).current_dir(cwd).output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Every file the timeline names is listed once, as resolved (absolute,
/// in the timeline's directory) with its content's hash; each variant's
/// manifest lists its own files.
#[test]
fn the_manifest_records_each_input_as_resolved_with_its_hash() {
    let work = tempfile::tempdir().unwrap();
    let scenes = std::path::absolute(work.path().join("scenes")).unwrap();
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::write(scenes.join("tri.obj"), TRIANGLE).unwrap();
    let texture = image::GrayImage::from_raw(2, 2, vec![0, 255, 255, 0]).unwrap();
    texture.save(scenes.join("checker.png")).unwrap();
    std::fs::copy("assets/teapot.bpt", scenes.join("teapot.bpt")).unwrap();
    let json = r#"{"name": "m", "frames": 1, "resolution": [16, 16], "samples": 1,
  "objects": [
    {"type": "mesh", "file": "tri.obj", "material": {"preset": "mgo",
      "roughness_texture": {"pattern": "image", "file": "checker.png"}}},
    {"type": "mesh", "file": "tri.obj", "material": "aluminum"}],
  "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}],
  "models": ["lambert", "phong"],
  "variants": [{"name": "mesh", "override": {}},
    {"name": "teapot", "override": {"objects": [
      {"type": "bezier", "file": "teapot.bpt", "material": "mgo"}]}}]}"#;
    let timeline = scenes.join("m.json");
    std::fs::write(&timeline, json).unwrap();
    let out = work.path().join("out");
    let rendered = render(&timeline, &out, &[]);
    assert!(rendered.status.success(), "{}", stderr(&rendered));
    let manifest = read_json(&out.join("manifest.json"));
    assert_eq!(manifest["schema"], 2);
    let entry = |file: &str| {
        let bytes = std::fs::read(scenes.join(file)).unwrap();
        serde_json::json!({"file": file, "path": scenes.join(file), "sha256": sha256(&bytes)})
    };
    assert_eq!(
        manifest["inputs"],
        serde_json::json!([entry("checker.png"), entry("teapot.bpt"), entry("tri.obj")])
    );
    assert_eq!(manifest["base_dir"], serde_json::json!(scenes));
    let mesh = read_json(&out.join("variants/mesh/manifest.json"));
    assert_eq!(
        mesh["inputs"],
        serde_json::json!([entry("checker.png"), entry("tri.obj")])
    );
    let teapot = read_json(&out.join("variants/teapot/manifest.json"));
    assert_eq!(teapot["inputs"], serde_json::json!([entry("teapot.bpt")]));
}

/// After an input file changed, `--resume` renders again the frames made
/// from its earlier content, counts them as an edited timeline's, and
/// names the file; without `--resume` the render refuses, naming it. It
/// used to keep every frame ("3 frames were already done").
#[test]
fn resume_renders_again_the_frames_of_a_changed_input() {
    let work = tempfile::tempdir().unwrap();
    let timeline = mesh_timeline(work.path(), "");
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let obj = timeline.with_file_name("tri.obj");
    std::fs::write(&obj, TRIANGLE.replace("v 0 1 0", "v 0 0.5 0")).unwrap();
    let refused = render(&timeline, &out, &[]);
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    let absolute = std::path::absolute(&obj).unwrap();
    assert!(
        stderr(&refused).contains(&*absolute.to_string_lossy()),
        "{}",
        stderr(&refused)
    );
    let args = ["render", path(&timeline), "--out", path(&out), "--resume"];
    let resumed = run(&args);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let said = stdout(&resumed);
    assert!(
        said.contains("3 frames were made from another version of the timeline"),
        "{said}"
    );
    assert!(
        stderr(&resumed).contains(&format!("{} changed", absolute.display())),
        "{}",
        stderr(&resumed)
    );
    // Now the frames are the new content's: nothing is left to render.
    let again = run(&args);
    assert!(
        stdout(&again).contains("3 frames were already done"),
        "{}",
        stdout(&again)
    );
}

/// `verify` and `movie` read the timeline from the manifest and the input
/// files where the manifest says they were, so they work from any working
/// directory, even with `"exposure": "auto"` (movie used to run the
/// exposure pass again, reading `tri.obj` from the working directory: exit
/// 2). After the mesh changed, verify names it and the frames to render.
#[test]
fn verify_and_movie_work_anywhere_and_verify_names_a_changed_input() {
    let work = tempfile::tempdir().unwrap();
    let extra = r#", "output": {"exposure": "auto", "png": true}"#;
    let timeline = mesh_timeline(work.path(), extra);
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let elsewhere = tempfile::tempdir().unwrap();
    for command in ["verify", "movie"] {
        let output = run_in(elsewhere.path(), &[command, path(&out)]);
        assert!(
            output.status.success(),
            "{command}: {}{}",
            stdout(&output),
            stderr(&output)
        );
    }
    let obj = timeline.with_file_name("tri.obj");
    std::fs::write(&obj, TRIANGLE.replace("v 0 1 0", "v 0 0.5 0")).unwrap();
    let verified = run_in(elsewhere.path(), &["verify", path(&out)]);
    assert_eq!(verified.status.code(), Some(3), "{}", stdout(&verified));
    let absolute = std::path::absolute(&obj).unwrap();
    let said = stdout(&verified);
    assert!(
        said.contains(&format!("changed: {}", absolute.display())),
        "{said}"
    );
    assert!(said.contains("render again: --frames 1-3"), "{said}");
    // On a machine without the file, the frames are not condemned: the
    // file is named as not checked.
    std::fs::remove_file(&obj).unwrap();
    let verified = run_in(elsewhere.path(), &["verify", path(&out)]);
    assert!(verified.status.success(), "{}", stdout(&verified));
    assert!(
        stdout(&verified).contains(&format!("unchecked: {}", absolute.display())),
        "{}",
        stdout(&verified)
    );
}

/// A manifest of schema 1 (an earlier hilight's, which records no input
/// files) is still read: a farm's directory rendered before an upgrade
/// verifies, resumes and makes its movies. A timeline naming no file
/// hashes as it did in schema 1, so its frames are kept.
#[test]
fn a_schema_1_manifest_is_still_read() {
    let work = tempfile::tempdir().unwrap();
    let timeline = write_timeline(work.path(), "old", 3, r#", "output": {"png": true}"#);
    let out = work.path().join("out");
    assert!(render(&timeline, &out, &[]).status.success());
    let manifest_file = out.join("manifest.json");
    let mut manifest = read_json(&manifest_file);
    let object = manifest.as_object_mut().unwrap();
    object.insert("schema".into(), 1.into());
    object.remove("inputs");
    object.remove("base_dir");
    std::fs::write(
        &manifest_file,
        serde_json::to_string_pretty(&manifest).unwrap(),
    )
    .unwrap();
    assert_verified(&out);
    let args = ["render", path(&timeline), "--out", path(&out), "--resume"];
    let resumed = run(&args);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(
        stdout(&resumed).contains("3 frames were already done"),
        "{}",
        stdout(&resumed)
    );
    assert_eq!(read_json(&manifest_file)["schema"], 2);
    // Written again as schema 1 by a merge of schema-1 shards, say: the
    // movie is made from it.
    std::fs::write(
        &manifest_file,
        serde_json::to_string_pretty(&manifest).unwrap(),
    )
    .unwrap();
    let movie = run(&["movie", path(&out)]);
    assert!(movie.status.success(), "{}", stderr(&movie));
}
