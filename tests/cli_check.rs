//! `hilight check` and the other commands that read a timeline, run as a
//! binary: the standard input, a byte order mark, every error of a
//! timeline in one run, values and flags with no effect, and `--explain`.

mod common;

use common::{path, run, stderr};
use std::io::Write;
use std::process::{Output, Stdio};

const SPHERE: &str = r#"{"name": "probe", "frames": 1, "resolution": [8, 8],
  "lights": [{"keys": [{"frame": 1, "azimuth": 30}]}],
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}]}"#;

/// `hilight ARGS` with `input` on its standard input.
fn with_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = common::hilight(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn check_reads_the_standard_input_for_a_dash() {
    let out = with_stdin(&["check", "-"], SPHERE.as_bytes());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).starts_with("probe: "), "{}", stdout(&out));
    let bad = SPHERE.replace("\"mgo\"", "\"gold\"");
    let out = with_stdin(&["check", "-"], bad.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .contains("the standard input: objects[0].material: unknown material preset `gold`"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_byte_order_mark_is_read_past() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bom.json");
    std::fs::write(&file, format!("\u{feff}{SPHERE}")).unwrap();
    let out = run(&["check", path(&file)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = with_stdin(&["check", "-"], format!("\u{feff}{SPHERE}").as_bytes());
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn every_key_error_is_reported_in_one_run() {
    // Issue 12's example took three runs: one for each error.
    let three = SPHERE
        .replace("\"resolution\"", "\"resoluton\"")
        .replace("\"center\"", "\"centre\"")
        .replace("\"mgo\"", "\"aluminium\"");
    let out = with_stdin(&["check", "-"], three.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert!(message.starts_with("error: 4 errors:"), "{message}");
    for phrase in [
        "resoluton: unknown key `resoluton`; did you mean `resolution`?",
        "objects[0].centre: unknown key `centre`; did you mean `center`?",
        "objects[0].center: missing key",
        "objects[0].material: unknown material preset `aluminium`; did you mean `aluminum`?",
    ] {
        assert!(message.contains(phrase), "{phrase}: {message}");
    }
}

#[test]
fn an_exposure_out_of_range_exits_2_naming_the_key() {
    for stops in ["1e9", "-33"] {
        let timeline = SPHERE.replace(
            "\"resolution\"",
            &format!("\"output\": {{\"exposure\": {stops}}}, \"resolution\""),
        );
        let out = with_stdin(&["check", "-"], timeline.as_bytes());
        assert_eq!(out.status.code(), Some(2), "{stops}");
        assert!(
            stderr(&out).contains("output.exposure: ") && stderr(&out).contains("−32..=32"),
            "{}",
            stderr(&out)
        );
    }
    let fine = SPHERE.replace(
        "\"resolution\"",
        "\"output\": {\"exposure\": -32}, \"resolution\"",
    );
    assert!(
        with_stdin(&["check", "-"], fine.as_bytes())
            .status
            .success()
    );
}

#[test]
fn bench_runs_zero_exits_2_naming_the_flag() {
    let out = run(&["bench", "-", "--runs", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--runs"), "{}", stderr(&out));
}

/// The `shadow rays:` line `render --explain` prints for `objects`.
fn shadow_reason(objects: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let timeline = dir.path().join("t.json");
    let json = format!(
        r#"{{"name": "t", "frames": 1, "resolution": [8, 8], "models": ["lambert"],
            "lights": [{{"keys": [{{"frame": 1, "azimuth": 30}}]}}],
            "output": {{"exr": false, "movie": false, "viewer": false}},
            "objects": [{objects}]}}"#
    );
    std::fs::write(&timeline, json).unwrap();
    let out_dir = dir.path().join("out");
    let args = [
        "render",
        path(&timeline),
        "--explain",
        "--out",
        path(&out_dir),
    ];
    let out = run(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let line = text.lines().find(|l| l.starts_with("shadow rays:"));
    line.unwrap_or_else(|| panic!("{text}")).to_owned()
}

#[test]
fn explain_gives_the_reason_for_shadow_rays() {
    let teapot = r#"{"type": "bezier", "builtin": "teapot", "material": "mgo"}"#;
    let reason = shadow_reason(teapot);
    let expected = "shadow rays: yes (objects[0] is Bézier patches, which can shadow itself)";
    assert_eq!(reason, expected);
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("tri.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let mesh = format!(
        r#"{{"type": "mesh", "file": "{}", "material": "mgo"}}"#,
        path(&obj)
    );
    let reason = shadow_reason(&mesh);
    let expected = "shadow rays: yes (objects[0] is a mesh, which can shadow itself)";
    assert_eq!(reason, expected);
    let sphere = r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}"#;
    assert!(shadow_reason(sphere).starts_with("shadow rays: none"));
    let two = format!("{sphere}, {sphere}");
    let reason = shadow_reason(&two);
    assert_eq!(
        reason,
        "shadow rays: yes (2 objects, which can shadow each other)"
    );
}

#[test]
fn bench_reports_sensible_digits_and_counts() {
    let out = with_stdin(&["bench", "-", "--runs", "2"], SPHERE.as_bytes());
    assert!(out.status.success(), "{}", stderr(&out));
    let line = stdout(&out);
    assert!(line.starts_with("probe: 1 frame × 4 models, "), "{line}");
    // Three significant digits: "158", "4.31", "0.207", never "0" or "54.0787".
    let shades = line
        .split(" million")
        .next()
        .unwrap()
        .rsplit(' ')
        .next()
        .unwrap();
    let digits = shades
        .chars()
        .filter(char::is_ascii_digit)
        .collect::<String>();
    let significant = digits.trim_start_matches('0');
    assert!(
        shades.parse::<f64>().unwrap() > 0.0
            && significant.len() <= 3.max(shades.split('.').next().unwrap().len()),
        "{line}"
    );
}

#[test]
fn a_timeline_takes_the_model_labels_lobe_takes() {
    let timeline = SPHERE.replace(
        "\"resolution\"",
        r#""models": ["torrance-sparrow-d1-schlick", "phong"], "resolution""#,
    );
    let out = with_stdin(&["check", "-"], timeline.as_bytes());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("models: torrance-sparrow-d1-schlick, phong"),
        "{}",
        stdout(&out)
    );
}

/// One frame is "1 frame" and one sample "1 sample" in the summary (it
/// said "1 frames").
#[test]
fn the_summary_counts_in_words_that_agree() {
    let out = with_stdin(&["check", "-"], SPHERE.as_bytes());
    assert!(out.status.success(), "{}", stderr(&out));
    let first = stdout(&out).lines().next().unwrap_or_default().to_owned();
    assert!(
        first.starts_with("probe: 1 frame at ") && first.contains("1 sample per pixel"),
        "{first}"
    );
}
