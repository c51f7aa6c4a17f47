//! `hilight tradeoff` on a tiny timeline: every configuration of every
//! model measured against the model's own reference, the table, CSV and
//! plot written, every number finite; a run of frames with its flicker and
//! progress on stderr; bad frames refused; and the forced general kernel
//! agreeing with the specialised one.

use hilight::brdf::{ModelKind, ModelSpec};
use hilight::film::{Framebuffers, ToneMap};
use hilight::output::png::model_rgb8;
use hilight::plan::{Kernel, SequencePlan};
use hilight::scene::Scene;
use hilight::trace::Renderer;
use hilight::trace::build;
use hilight::tradeoff::{
    Configuration, Frames, Options, configurations, flicker, metrics, relative_error,
};
use std::path::Path;
use std::process::Command;

const TIMELINE: &str = r#"{
  "name": "tiny", "frames": 3, "fps": 24, "resolution": [40, 40], "samples": 1,
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}],
  "lights": [{"type": "directional", "keys": [{"frame": 1, "azimuth": 30, "elevation": 10},
                                              {"frame": 3, "azimuth": 160, "elevation": 0}]}]
}"#;

fn tradeoff(dir: &Path, extra: &[&str]) -> std::process::Output {
    let timeline = dir.join("tiny.json");
    std::fs::write(&timeline, TIMELINE).unwrap();
    Command::new(env!("CARGO_BIN_EXE_hilight"))
        .arg("tradeoff")
        .arg(&timeline)
        .args(["--runs", "2", "--out"])
        .arg(dir.join("out"))
        .args(extra)
        .output()
        .unwrap()
}

/// The CSV's rows, split into cells.
fn csv_rows(out: &Path) -> Vec<Vec<String>> {
    let csv = std::fs::read_to_string(out.join("tradeoff.csv")).unwrap();
    let lines = csv.lines().skip(1);
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// Every configuration of every model of the tiny timeline (the four), in
/// order, as (model, option).
fn every_option() -> Vec<(String, String)> {
    ModelKind::ALL
        .into_iter()
        .flat_map(|kind| {
            configurations(kind)
                .into_iter()
                .map(move |c| (kind.name().to_string(), c.name))
        })
        .collect()
}

#[test]
fn writes_a_row_of_finite_numbers_for_every_model_and_option() {
    let dir = tempfile::tempdir().unwrap();
    let output = tradeoff(dir.path(), &["--frame", "3"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let out = dir.path().join("out");
    let markdown = std::fs::read_to_string(out.join("tradeoff.md")).unwrap();
    assert!(
        markdown.contains("tiny frame 3 (40×40), median of 2 runs"),
        "{markdown}"
    );
    assert!(!markdown.contains("flicker"), "one frame has no flicker");
    let rows = csv_rows(&out);
    let names: Vec<(String, String)> = rows.iter().map(|r| (r[0].clone(), r[1].clone())).collect();
    assert_eq!(names, every_option());
    for kind in ModelKind::ALL {
        assert!(
            markdown.contains(&format!("**{}**", kind.name())),
            "{markdown}"
        );
    }
    for (_, name) in every_option() {
        assert!(
            markdown.contains(&format!("| {name} |"))
                || markdown.contains(&format!("| **{name}** |"))
        );
    }
    for row in &rows {
        // ms, speed-up, PSNR, max |Δ|, ꟻLIP, relative rim and interior:
        // finite, except the reference's PSNR.
        for (i, cell) in row[6..13].iter().enumerate() {
            // An image identical to the reference (max |Δ| 0) has an
            // infinite PSNR.
            if i == 2 && (row[1] == "reference" || row[9] == "0") {
                assert_eq!(cell, "inf");
                continue;
            }
            let value: f64 = cell.parse().unwrap_or_else(|_| panic!("{cell} in {row:?}"));
            assert!(value.is_finite() && value >= 0.0, "{row:?}");
        }
        assert_eq!(row[13..15], ["", ""], "no flicker on one frame: {row:?}");
        assert!(row[15] == "true" || row[15] == "false");
        if row[1] == "reference" {
            assert_eq!(row[10..13], ["0.0000", "0.000", "0.000"], "{row:?}");
            // Nothing is more accurate than the reference: it is on the
            // front, unless a faster row ties it exactly (the footprint
            // filter at the reference's samples, whose bias rounds away in
            // 8 bits on this small frame).
            let ms = |r: &Vec<String>| r[6].parse::<f64>().unwrap();
            let tied_faster = (rows.iter()).any(|r| r[10] == "0.0000" && ms(r) < ms(row));
            assert!(
                row[15] == "true" || tied_faster,
                "nothing is more accurate than the reference: {rows:?}"
            );
        }
    }
    // One sample misses the rim: every model's default errs most there.
    for row in rows.iter().filter(|r| r[1] == "default (1 spp)") {
        let (rim, interior): (f64, f64) = (row[11].parse().unwrap(), row[12].parse().unwrap());
        assert!(rim > 0.0 && rim >= interior, "{row:?}");
    }
    let plot = image::open(out.join("tradeoff.png")).unwrap();
    assert_eq!((plot.width(), plot.height()), hilight::tradeoff::plot::SIZE);
}

#[test]
fn a_run_of_frames_measures_flicker_with_progress_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let output = tradeoff(dir.path(), &["--frames", "1-3"]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr),
    );
    assert!(output.status.success(), "{stderr}");
    // stdout is the table and the files written, nothing else.
    let markdown = std::fs::read_to_string(dir.path().join("out/tradeoff.md")).unwrap();
    assert!(
        markdown.starts_with("tiny frames 1–3 (40×40)"),
        "{markdown}"
    );
    assert!(markdown.contains("flicker mean"), "{markdown}");
    assert!(stdout.starts_with(&markdown), "{stdout}");
    assert_eq!(
        stdout[markdown.len()..].trim(),
        format!(
            "wrote {}/tradeoff.{{md,csv,png}}",
            dir.path().join("out").display()
        )
    );
    // stderr is the progress (plain lines: it is not a terminal), at least
    // one a configuration, and no table.
    let lines: Vec<&str> = stderr.lines().collect();
    assert!(lines.len() >= every_option().len(), "{stderr}");
    assert!(
        lines.iter().all(|l| l.starts_with("tradeoff: ")),
        "{stderr}"
    );
    assert!(
        lines[0].starts_with("tradeoff: lambert reference:"),
        "{stderr}"
    );
    let renders = every_option().len() * 3;
    let last = format!("({renders} of {renders} renders,");
    assert!(lines.last().unwrap().contains(&last), "{stderr}");
    assert!(!stderr.contains("| option |"));
    for row in csv_rows(&dir.path().join("out")) {
        let mean: f64 = row[13].parse().unwrap_or_else(|_| panic!("{row:?}"));
        let max: u16 = row[14].parse().unwrap_or_else(|_| panic!("{row:?}"));
        assert!(mean.is_finite() && mean <= f64::from(max), "{row:?}");
        if row[1] == "reference" {
            assert_eq!((mean, max), (0.0, 0), "the reference against itself");
        }
    }
}

#[test]
fn a_frame_outside_the_timeline_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let output = tradeoff(dir.path(), &["--frame", "4"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--frame 4") && stderr.contains("1 to 3"),
        "{stderr}"
    );
    assert!(!dir.path().join("out").exists());
}

#[test]
fn bad_frames_exit_2_naming_the_flag() {
    for (frames, says) in [
        ("0-3", "`0-3` is not a run of frames A-B with 1 ≤ A < B"),
        ("3-2", "`3-2` is not a run"),
        ("2-2", "`2-2` is not a run"),
        ("two", "`two` is not a run"),
        ("1-4", "--frames 1-4: the timeline has frames 1 to 3"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let output = tradeoff(dir.path(), &["--frames", frames]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{frames}: {stderr}");
        assert!(
            stderr.contains("--frames") && stderr.contains(says),
            "{frames}: {stderr}"
        );
        assert!(output.stdout.is_empty());
        assert!(!dir.path().join("out").exists());
    }
    let dir = tempfile::tempdir().unwrap();
    let output = tradeoff(dir.path(), &["--frame", "2", "--frames", "1-3"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--frames"));
}

/// Frame 3 of `scene` as `configuration` renders it, tone-mapped.
fn image(scene: &Scene, configuration: &Configuration) -> (Vec<u8>, Framebuffers) {
    let film = hilight::tradeoff::render(scene, configuration, 3).unwrap();
    let encoder = ToneMap::of(&scene.output).encoder();
    (model_rgb8(&film, 0, &encoder), film)
}

#[test]
fn each_model_is_measured_against_its_own_reference() {
    let scene = hilight::scene::parse(TIMELINE, "tiny.json").unwrap();
    let options = Options {
        frames: Frames::One(3),
        runs: 1,
        progress: false,
    };
    let measured = hilight::tradeoff::measure(&scene, &options).unwrap();
    assert_eq!(measured.models, ModelKind::ALL);
    let mut references = Vec::new();
    for kind in ModelKind::ALL {
        let rows: Vec<_> = measured.rows_of(kind).collect();
        let (reference, rest) = rows.split_first().unwrap();
        assert_eq!(reference.configuration, hilight::tradeoff::reference(kind));
        // The model at 256 samples in f64, rendered again, against its
        // reference: no error at all.
        let (expected, expected_film) = image(&scene, &reference.configuration);
        let (again, again_film) = image(&scene, &reference.configuration);
        let (w, h) = (scene.width, scene.height);
        assert_eq!(metrics::measure(&expected, &again, w, h).max_abs, 0);
        let none = relative_error(
            (&expected_film.color, &expected_film.alpha),
            (&again_film.color, &again_film.alpha),
        );
        assert_eq!(none.worst(), 0.0, "{kind:?}");
        // Every other row's error is against this model's reference.
        for row in rest {
            let (test, test_film) = image(&scene, &row.configuration);
            let error = metrics::measure(&expected, &test, w, h);
            assert_eq!(
                (row.error.psnr_db, row.error.max_abs),
                (error.psnr_db, error.max_abs)
            );
            assert!(
                (row.error.flip - error.flip).abs() < 1e-12,
                "{kind:?} {}",
                row.configuration.name
            );
            let relative = relative_error(
                (&expected_film.color, &expected_film.alpha),
                (&test_film.color, &test_film.alpha),
            );
            assert_eq!(
                row.relative, relative,
                "{kind:?} {}",
                row.configuration.name
            );
        }
        references.push(expected);
    }
    // The references differ from model to model (so the check above could fail).
    for (i, a) in references.iter().enumerate() {
        for b in &references[i + 1..] {
            assert!(metrics::measure(a, b, scene.width, scene.height).max_abs > 0);
        }
    }
}

#[test]
fn the_forced_general_kernel_renders_the_same_pixels() {
    let scene = hilight::scene::parse(TIMELINE, "tiny.json").unwrap();
    let special = SequencePlan::new(&scene).unwrap();
    let general = SequencePlan::general(&scene).unwrap();
    assert!(matches!(special.kernel, Kernel::OrthographicSphere { .. }));
    assert_eq!(general.kernel, Kernel::General);
    let frame = special.frame(&scene, 3);
    let a = Framebuffers::rendered(
        &Renderer::new(&scene, &build(&scene).unwrap(), special),
        &frame,
    );
    let b = Framebuffers::rendered(
        &Renderer::new(&scene, &build(&scene).unwrap(), general),
        &frame,
    );
    assert_eq!(a.alpha, b.alpha);
    for (a, b) in a.color.iter().zip(&b.color) {
        assert!(
            (*a - *b).abs().max_element() <= 1e-6 * a.abs().max_element().max(1.0),
            "{a} {b}"
        );
    }
}

#[test]
fn f64_shading_agrees_with_f32_to_f32_precision() {
    let scene = hilight::scene::parse(TIMELINE, "tiny.json").unwrap();
    let f64_plan = SequencePlan::general_f64(&scene).unwrap();
    assert_eq!(f64_plan.kernel, Kernel::GeneralF64);
    let f32_plan = SequencePlan::new(&scene).unwrap();
    for frame in 1..=3 {
        let a = Framebuffers::rendered(
            &Renderer::new(&scene, &build(&scene).unwrap(), f64_plan.clone()),
            &f64_plan.frame(&scene, frame),
        );
        let b = Framebuffers::rendered(
            &Renderer::new(&scene, &build(&scene).unwrap(), f32_plan.clone()),
            &f32_plan.frame(&scene, frame),
        );
        assert_eq!(a.alpha, b.alpha);
        let mut differ = 0;
        for (a, b) in a.color.iter().zip(&b.color) {
            assert!(a.is_finite());
            // f32 shading carries a few ulps per term; MgO at grazing light
            // (frame 3) has the steepest terms.
            let scale = a.abs().max_element().max(1e-3);
            assert!((*a - *b).abs().max_element() <= 1e-5 * scale, "{a} {b}");
            differ += usize::from(a != b);
        }
        // Not the same code path run twice: f64 rounds differently.
        assert!(differ > 0, "frame {frame}: f64 gave the f32 pixels");
    }
}

#[test]
fn a_run_of_frames_takes_the_worst_frame_the_mean_flip_and_the_flicker_of_the_images() {
    let scene = Scene {
        models: vec![ModelSpec::new(ModelKind::Phong)],
        ..hilight::scene::parse(TIMELINE, "tiny.json").unwrap()
    };
    let options = Options {
        frames: Frames::Run("1-3".parse().unwrap()),
        runs: 1,
        progress: false,
    };
    let measured = hilight::tradeoff::measure(&scene, &options).unwrap();
    assert_eq!(measured.frames, [1, 2, 3]);
    let (w, h) = (scene.width, scene.height);
    let encoder = ToneMap::of(&scene.output).encoder();
    let sequence = |configuration: &Configuration| -> Vec<(Vec<u8>, Framebuffers)> {
        (1..=3)
            .map(|frame| {
                let film = hilight::tradeoff::render(&scene, configuration, frame).unwrap();
                (model_rgb8(&film, 0, &encoder), film)
            })
            .collect()
    };
    let reference = sequence(&hilight::tradeoff::reference(ModelKind::Phong));
    let reference_images: Vec<Vec<u8>> = reference.iter().map(|(i, _)| i.clone()).collect();
    for row in measured.rows_of(ModelKind::Phong).skip(1) {
        let test = sequence(&row.configuration);
        let errors: Vec<_> = (reference.iter().zip(&test))
            .map(|((r, _), (t, _))| metrics::measure(r, t, w, h))
            .collect();
        let worst_psnr = errors
            .iter()
            .map(|e| e.psnr_db)
            .fold(f64::INFINITY, f64::min);
        let mean_flip = errors.iter().map(|e| e.flip).sum::<f64>() / 3.0;
        assert_eq!(row.error.psnr_db, worst_psnr);
        assert_eq!(
            row.error.max_abs,
            errors.iter().map(|e| e.max_abs).max().unwrap()
        );
        assert!((row.error.flip - mean_flip).abs() < 1e-12);
        let relative = (reference.iter().zip(&test))
            .map(|((_, r), (_, t))| relative_error((&r.color, &r.alpha), (&t.color, &t.alpha)))
            .fold(Default::default(), hilight::tradeoff::RelativeError::max);
        assert_eq!(row.relative, relative);
        let test_images: Vec<Vec<u8>> = test.into_iter().map(|(i, _)| i).collect();
        assert_eq!(
            row.flicker,
            flicker(&reference_images, &test_images),
            "{}",
            row.configuration.name
        );
        assert!(row.flicker.is_some());
    }
}
