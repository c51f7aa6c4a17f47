//! `hilight tradeoff` on a tiny timeline: every configuration measured, the
//! table, CSV and plot written, every number finite; and the forced general
//! kernel agreeing with the specialised one.

use hilight::film::Framebuffers;
use hilight::plan::{Kernel, SequencePlan};
use hilight::trace::Renderer;
use hilight::trace::build;
use hilight::tradeoff::configurations;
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

#[test]
fn writes_a_row_of_finite_numbers_for_every_option() {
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
    let csv = std::fs::read_to_string(out.join("tradeoff.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let names: Vec<String> = configurations().into_iter().map(|c| c.name).collect();
    assert_eq!(rows.iter().map(|r| r[0]).collect::<Vec<_>>(), names);
    for name in &names {
        assert!(
            markdown.contains(&format!("| {name} |"))
                || markdown.contains(&format!("| **{name}** |"))
        );
    }
    for row in &rows {
        // ms, speed-up, PSNR, max |Δ|, ꟻLIP: finite, except the reference's PSNR.
        for (i, cell) in row[5..10].iter().enumerate() {
            if i == 2 && row[0] == "reference" {
                assert_eq!(*cell, "inf");
                continue;
            }
            let value: f64 = cell.parse().unwrap_or_else(|_| panic!("{cell} in {row:?}"));
            assert!(value.is_finite() && value >= 0.0, "{row:?}");
        }
        assert!(row[10] == "true" || row[10] == "false");
    }
    assert_eq!(
        rows[0][9], "0.0000",
        "the reference has no error against itself"
    );
    assert_eq!(
        rows[0][10], "true",
        "nothing is more accurate than the reference"
    );
    let plot = image::open(out.join("tradeoff.png")).unwrap();
    assert_eq!((plot.width(), plot.height()), hilight::tradeoff::plot::SIZE);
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
