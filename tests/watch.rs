//! What every render leaves to watch: its movie, the viewer page and its
//! data, the models' differences per frame (`metrics.csv`, checked against
//! values computed here from the EXR frames), and `exposure: "auto"`.

mod common;

use common::{path, run, stderr};
use hilight::film::ToneMap;
use hilight::scene::Curve;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A small orbit; `extra` is spliced into the timeline's object, `output`
/// replaces its output object.
fn timeline(dir: &Path, models: &str, output: &str) -> PathBuf {
    let text = format!(
        r#"{{"name": "w", "frames": 5, "fps": 12, "resolution": [40, 32], "samples": 2,
  "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5}},
  "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
  "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 0, "elevation": 10}},
                                              {{"frame": 5, "azimuth": 160, "elevation": 10}}]}}],
  "models": {models},
  "output": {output}}}"#
    );
    let file = dir.join("w.json");
    std::fs::write(&file, text).unwrap();
    file
}

fn render(timeline: &Path, out: &Path) -> String {
    let rendered = run(&["render", path(timeline), "--out", path(out)]);
    assert!(rendered.status.success(), "{}", stderr(&rendered));
    String::from_utf8(rendered.stdout).unwrap()
}

fn movie_of(dir: &Path, stem: &str) -> PathBuf {
    let mp4 = dir.join(format!("{stem}.mp4"));
    if mp4.is_file() {
        mp4
    } else {
        dir.join(format!("{stem}.gif"))
    }
}

#[test]
fn a_plain_timeline_of_several_models_ends_with_its_grid_movie_and_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let models = r#"["lambert", "phong", "torrance-sparrow"]"#;
    let file = timeline(dir.path(), models, r#"{"exr": "half"}"#);
    let out = dir.path().join("out");
    let printed = render(&file, &out);
    let movie = movie_of(&out, "w-compare");
    assert!(movie.is_file(), "{printed}");
    for frame in 1..=5 {
        assert!(out.join(format!("png/compare/w.{frame:04}.png")).is_file());
        assert!(out.join(format!("viewer/w.{frame:04}.js")).is_file());
    }
    let last = printed.lines().last().unwrap();
    assert!(
        last.starts_with("open ") && last.contains("index.html"),
        "{printed}"
    );
    assert!(
        printed.contains(&format!("movie: {}", movie.display())),
        "{printed}"
    );
    // The grid is the models side by side: one row of three cells.
    let grid = image::open(out.join("png/compare/w.0001.png")).unwrap();
    assert!(
        grid.width() > 3 * 40 && grid.height() < 2 * 32 + 80,
        "{}×{}",
        grid.width(),
        grid.height()
    );
    let verified = run(&["verify", path(&out)]);
    assert!(verified.status.success(), "{}", stderr(&verified));

    // `hilight movie` makes them again from the files, from any directory.
    std::fs::remove_file(&movie).unwrap();
    std::fs::remove_file(out.join("index.html")).unwrap();
    let remade = common::hilight(&["movie", path(&out)])
        .current_dir(dir.path().parent().unwrap())
        .output()
        .unwrap();
    assert!(remade.status.success(), "{}", stderr(&remade));
    assert!(movie.is_file() && out.join("index.html").is_file());
}

#[test]
fn a_single_model_gets_its_own_movie_and_no_movie_means_no_grid() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("one");
    render(&timeline(dir.path(), r#"["phong"]"#, "{}"), &out);
    assert!(movie_of(&out, "w-phong").is_file());
    assert!(out.join("index.html").is_file());
    assert!(!out.join("png/compare").exists() && !out.join("metrics.csv").exists());

    let out = dir.path().join("none");
    let models = r#"["phong", "blinn-phong"]"#;
    render(&timeline(dir.path(), models, r#"{"movie": false}"#), &out);
    assert!(!out.join("png/compare").exists());
    assert!(!movie_of(&out, "w-compare").exists());
    assert!(out.join("index.html").is_file() && out.join("metrics.csv").is_file());
}

/// Per frame, the mean and largest over covered pixels of the largest
/// |Δ| of R, G, B between `model` and `reference`, from the EXR.
fn from_exr(exr: &Path, model: &str, reference: &str) -> (f64, f64) {
    let (channels, _) = common::exr::channels(exr);
    let alpha = &channels[&format!("{reference}.A")];
    let (mut sum, mut max, mut count) = (0.0_f64, 0.0_f64, 0);
    for (p, a) in alpha.iter().enumerate() {
        if *a <= 0.0 {
            continue;
        }
        let delta = ["R", "G", "B"]
            .map(|c| {
                let value = |m: &str| channels[&format!("{m}.{c}")][p];
                f64::from((value(model) - value(reference)).abs())
            })
            .into_iter()
            .fold(0.0, f64::max);
        sum += delta;
        max = max.max(delta);
        count += 1;
    }
    (sum / f64::from(count.max(1)), max)
}

#[test]
fn metrics_csv_holds_what_the_exr_frames_say() {
    let dir = tempfile::tempdir().unwrap();
    let models = r#"["lambert", "blinn-phong", "torrance-sparrow"]"#;
    let file = timeline(dir.path(), models, r#"{"exr": "float", "flip": true}"#);
    let out = dir.path().join("out");
    render(&file, &out);
    let text = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "frame",
            "azimuth_deg",
            "elevation_deg",
            "lambert_mean_abs",
            "lambert_max_abs",
            "lambert_flip_mean",
            "blinn-phong_mean_abs",
            "blinn-phong_max_abs",
            "blinn-phong_flip_mean",
        ]
    );
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    for (f, line) in lines.enumerate() {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let frame = f + 1;
        assert_eq!(row[0], frame as f64);
        let azimuth = 160.0 * f as f64 / 4.0;
        assert!(
            (row[1] - azimuth).abs() < 0.01 && (row[2] - 10.0).abs() < 0.01,
            "{line}"
        );
        let exr = out.join(format!("exr/w.{frame:04}.exr"));
        for (i, model) in ["lambert", "blinn-phong"].into_iter().enumerate() {
            let (mean, max) = from_exr(&exr, model, "torrance-sparrow");
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs().max(1e-6);
            assert!(
                close(row[3 + 3 * i], mean),
                "frame {frame} {model} mean {} vs {mean}",
                row[3 + 3 * i]
            );
            assert!(
                close(row[4 + 3 * i], max),
                "frame {frame} {model} max {} vs {max}",
                row[4 + 3 * i]
            );
            let flip = row[5 + 3 * i];
            assert!(
                flip > 0.0 && flip < 1.0,
                "frame {frame} {model} ꟻLIP {flip}"
            );
            let listed = &manifest["frames"][f]["differences"];
            assert_eq!(listed["reference"], "torrance-sparrow");
            assert!(close(
                listed["models"][model]["mean_abs"].as_f64().unwrap(),
                mean
            ));
        }
    }
    let plot = image::open(out.join("w-differences.png")).unwrap();
    assert_eq!((plot.width(), plot.height()), (1000, 700));
}

#[test]
fn auto_exposure_is_one_for_every_frame_and_model_printed_and_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let models = r#"["blinn-phong", "torrance-sparrow"]"#;
    let file = timeline(
        dir.path(),
        models,
        r#"{"exr": "float", "exposure": "auto", "tonemap": "clip"}"#,
    );
    let out = dir.path().join("out");
    let printed = render(&file, &out);
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["exposure"]["auto"], true);
    let stops = manifest["exposure"]["stops"].as_f64().unwrap() as f32;
    assert!(stops != 0.0 && stops.abs() < 8.0, "{stops}");
    assert!(
        printed.contains(&format!("exposure: auto, {stops:+.2} stops")),
        "{printed}"
    );
    // Every PNG is the EXR's values at that exposure.
    let tone = ToneMap {
        exposure: stops,
        curve: Curve::Clip,
    };
    for frame in [1, 5] {
        let (channels, (width, _)) =
            common::exr::channels(&out.join(format!("exr/w.{frame:04}.exr")));
        for model in ["blinn-phong", "torrance-sparrow"] {
            let png = image::open(out.join(format!("png/{model}/w.{frame:04}.png")))
                .unwrap()
                .to_rgb8();
            for (i, pixel) in png.pixels().enumerate() {
                let value = |c: &str| channels[&format!("{model}.{c}")][i];
                let linear = glam::Vec3::new(value("R"), value("G"), value("B"));
                assert_eq!(
                    pixel.0,
                    tone.apply(linear),
                    "{model} frame {frame} pixel {}",
                    i % width
                );
            }
        }
    }
    // The same exposure on every run, and for a shard of the frames alone.
    let again = dir.path().join("again");
    let shard = run(&[
        "render",
        path(&file),
        "--out",
        path(&again),
        "--quiet",
        "--shard",
        "2/2",
    ]);
    assert!(shard.status.success(), "{}", stderr(&shard));
    let shard_manifest = std::fs::read_dir(&again)
        .unwrap()
        .filter_map(|e| e.ok())
        .find(|e| e.file_name().to_string_lossy().contains("shard"))
        .unwrap();
    let shard_manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(shard_manifest.path()).unwrap()).unwrap();
    assert_eq!(
        shard_manifest["exposure"]["stops"]
            .as_f64()
            .map(|s| s as f32),
        Some(stops)
    );
}

#[test]
fn the_viewer_data_is_no_larger_than_the_exr_frames() {
    let dir = tempfile::tempdir().unwrap();
    let models = r#"["lambert", "phong", "blinn-phong", "torrance-sparrow"]"#;
    let out = dir.path().join("out");
    render(&timeline(dir.path(), models, "{}"), &out);
    let size = |folder: &str| -> u64 {
        std::fs::read_dir(out.join(folder))
            .unwrap()
            .map(|e| e.unwrap().metadata().unwrap().len())
            .sum()
    };
    let (viewer, exr) = (size("viewer"), size("exr"));
    assert!(viewer <= exr, "viewer {viewer} bytes, EXR {exr}");
}

#[test]
fn the_readme_s_commands_for_one_exr_layer_work_as_written() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let block = readme.split("<!-- commands:exr-layers -->").nth(1).unwrap();
    let block = block
        .split("```sh\n")
        .nth(1)
        .unwrap()
        .split("```")
        .next()
        .unwrap();
    let tools = ["exrheader", "oiiotool"];
    if let Some(missing) = tools
        .iter()
        .find(|t| hilight::output::movie::find_program(t).is_none())
    {
        common::unavailable(&format!(
            "{missing} is not on PATH (apt-get install openexr openimageio-tools)"
        ));
        return;
    }
    // A small render under the README's own name and path, with a frame 22.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(timeline(
        dir.path(),
        r#"["phong", "torrance-sparrow"]"#,
        "{}",
    ))
    .unwrap();
    let text = text.replace(
        r#""name": "w", "frames": 5"#,
        r#""name": "default", "frames": 22"#,
    );
    std::fs::write(dir.path().join("default.json"), text).unwrap();
    let rendered = run(&[
        "render",
        path(&dir.path().join("default.json")),
        "--out",
        path(&dir.path().join("out/default")),
        "--quiet",
        "--frames",
        "22",
    ]);
    assert!(rendered.status.success(), "{}", stderr(&rendered));
    for line in block.lines().filter(|l| !l.trim().is_empty()) {
        let output = std::process::Command::new("sh")
            .arg("-c")
            .arg(line)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(output.status.success(), "{line}: {}", stderr(&output));
        if line.starts_with("exrheader") {
            let listed = String::from_utf8_lossy(&output.stdout);
            assert!(
                listed.contains("torrance-sparrow.R") && listed.contains("phong.A"),
                "{listed}"
            );
        }
    }
    // The layer as a plain RGB EXR holds the model's own values.
    let (layer, _) = common::exr::channels(&dir.path().join("torrance-sparrow.exr"));
    let (frame, _) = common::exr::channels(&dir.path().join("out/default/exr/default.0022.exr"));
    assert_eq!(layer["R"], frame["torrance-sparrow.R"]);
    let png = image::open(dir.path().join("torrance-sparrow.png")).unwrap();
    assert_eq!((png.width(), png.height()), (40, 32));
}

#[test]
fn a_partial_render_names_only_what_its_timeline_will_make_of_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    // The models' key is followed by a comparison with a contact sheet.
    let grid = r#"["lambert", "phong"], "compare": {"contact_frames": 3}"#;
    let cases = [
        (
            grid,
            r#"{"exr": false}"#,
            Some("the movie, the contact sheet and the viewer page need"),
        ),
        (
            r#"["lambert", "phong"]"#,
            r#"{"exr": false}"#,
            Some("the movie and the viewer page need"),
        ),
        (
            grid,
            r#"{"exr": false, "movie": false, "viewer": false}"#,
            Some("the contact sheet needs"),
        ),
        (
            r#"["phong"]"#,
            r#"{"exr": false, "viewer": false}"#,
            Some("the movie needs"),
        ),
        (
            r#"["lambert", "phong"]"#,
            r#"{"exr": false, "viewer": false, "movie_per_model": true}"#,
            Some("the movies need every frame"),
        ),
        (
            r#"["phong"]"#,
            r#"{"exr": false, "movie": false, "viewer": false}"#,
            None,
        ),
    ];
    for (i, (models, output, expected)) in cases.into_iter().enumerate() {
        let file = timeline(dir.path(), models, output);
        let out = dir.path().join(format!("out{i}"));
        let rendered = run(&["render", path(&file), "--out", path(&out), "--frames", "2"]);
        let printed = stderr(&rendered);
        assert!(rendered.status.success(), "{printed}");
        let note = printed.lines().find(|l| l.contains("every frame"));
        match expected {
            Some(words) => {
                let note = note.unwrap_or_else(|| panic!("{output}: no note in {printed}"));
                assert!(
                    note.contains(words) && note.contains("frames 1,3-5"),
                    "{output}: {note}"
                );
            }
            None => assert!(note.is_none(), "{output}: nothing is made, yet {printed}"),
        }
    }
}
