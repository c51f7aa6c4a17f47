//! `hilight lobe`, run as a binary: the CSV's shape and values, and the PNG.

use hilight::brdf::fresnel_dielectric;
use std::process::{Command, Output};

fn hilight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hilight"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Run `hilight lobe ARGS` with the CSV on stdout; its header and rows.
fn lobe_csv(args: &[&str]) -> (Vec<String>, Vec<Vec<f32>>) {
    let mut all = vec!["lobe"];
    all.extend_from_slice(args);
    let out = hilight(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|line| line.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn row_at(rows: &[Vec<f32>], exit_column: usize, exit: f32) -> &[f32] {
    rows.iter().find(|r| r[exit_column] == exit).unwrap()
}

#[test]
fn default_csv_has_both_incidences_and_models() {
    let (header, rows) = lobe_csv(&[]);
    assert_eq!(
        header,
        [
            "incidence_deg",
            "exit_deg",
            "blinn-phong",
            "torrance-sparrow"
        ]
    );
    // 181 steps of 1° plus ±89.5, ±89.9, ±89.99, for each of 30° and 70°.
    assert_eq!(rows.len(), 2 * 187);
    assert!(
        rows.iter()
            .all(|r| r.len() == 4 && r.iter().all(|v| v.is_finite()))
    );
    for (incidence, block) in [30.0, 70.0].iter().zip(rows.chunks(187)) {
        assert!(block.iter().all(|r| r[0] == *incidence));
        assert_eq!((block[0][1], block[186][1]), (-90.0, 90.0));
        assert!(block.windows(2).all(|w| w[0][1] < w[1][1]));
        for grazing in [-89.99, -89.9, -89.5, 89.5, 89.9, 89.99] {
            assert!(block.iter().any(|r| r[1] == grazing), "{grazing}");
        }
    }
}

#[test]
fn one_incidence_has_no_incidence_column() {
    let (header, rows) = lobe_csv(&["--incidence", "30", "--models", "phong", "--step", "2"]);
    assert_eq!(header, ["exit_deg", "phong"]);
    assert_eq!(rows.len(), 91 + 6);
    assert_eq!((rows[0][0], rows[rows.len() - 1][0]), (-90.0, 90.0));
}

#[test]
fn mirror_direction_hand_worked() {
    // θe = θi = 30°: H = N, D = 1, G = 1, so Torrance-Sparrow's s is
    // F(cos 30°)/cos 30° and Blinn-Phong's is 1.
    let (_, rows) = lobe_csv(&["--incidence", "30"]);
    let row = row_at(&rows, 0, 30.0);
    let cos = 30f32.to_radians().cos();
    assert!((row[1] - (0.6 * cos + 0.4)).abs() < 1e-5, "{row:?}");
    let ts = 0.6 * cos + 0.4 * fresnel_dielectric(cos, 200.0) / cos;
    assert!((row[2] - ts).abs() < 1e-5, "{row:?} against {ts}");
}

#[test]
fn lambert_is_a_half_circle() {
    let (_, rows) = lobe_csv(&[
        "--incidence",
        "30,70",
        "--models",
        "lambert",
        "--material",
        "mgo",
    ]);
    for row in rows {
        let expected = 0.333 * row[0].to_radians().cos();
        assert!((row[2] - expected).abs() < 1e-6, "{row:?}");
    }
}

#[test]
fn torrance_sparrow_grows_towards_grazing_exit_at_70_degrees() {
    let (_, rows) = lobe_csv(&["--incidence", "70", "--models", "torrance-sparrow"]);
    let at = |exit: f32| row_at(&rows, 0, exit)[1];
    assert!(at(80.0) > at(70.0) && at(89.0) > at(80.0) && at(89.99) > at(89.0));
    // At exactly 90° the eye is in the surface plane: only the diffuse part is left.
    assert!((at(90.0) - 0.6 * 70f32.to_radians().cos()).abs() < 1e-6);
}

#[test]
fn files_are_written_and_the_png_is_a_picture() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("lobe.csv"), dir.path().join("lobe.png"));
    let out = hilight(&[
        "lobe",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("incidence_deg,exit_deg,blinn-phong,torrance-sparrow\n"));
    let image = image::open(&png).unwrap().to_rgb8();
    assert_eq!(image.dimensions(), (1800, 500));
    let inked = image.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    assert!(inked > 10_000, "only {inked} non-white pixels");
    // The curves' colours (blue and red) are there.
    let has = |f: fn(&[u8; 3]) -> bool| image.pixels().any(|p| f(&p.0));
    assert!(has(|[r, g, b]| *b > 150 && *r < 80 && *g < 150));
    assert!(has(|[r, g, b]| *r > 180 && *g < 80 && *b < 80));
}

#[test]
fn one_panel_is_900_by_500() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("one.png");
    let out = hilight(&["lobe", "--incidence", "45", "--png", png.to_str().unwrap()]);
    assert!(out.status.success());
    assert_eq!(
        image::open(&png).unwrap().to_rgb8().dimensions(),
        (900, 500)
    );
}

#[test]
fn bad_requests_exit_2_and_unwritable_files_exit_1() {
    for args in [
        &["lobe", "--incidence", "95"][..],
        &["lobe", "--models", "cook-torrance"],
        &["lobe", "--step", "0"],
        &["lobe", "--models", "phong,phong"],
    ] {
        let out = hilight(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: "));
    }
    let out = hilight(&["lobe", "--png", "/nonexistent-dir/lobe.png"]);
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn flags_with_no_effect_exit_2_naming_them() {
    for (args, flag) in [
        (&["lobe", "--pa", "0.5"][..], "--pa"),
        (
            &["lobe", "--models", "phong", "--fresnel", "schlick"],
            "--fresnel",
        ),
        (
            &["lobe", "--models", "lambert,phong", "--ior", "3"],
            "--ior",
        ),
    ] {
        let out = hilight(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(flag) && stderr.contains("no effect"),
            "{stderr}"
        );
    }
}

#[test]
fn labels_name_the_torrance_sparrow_choices() {
    let (header, _) = lobe_csv(&[
        "--models",
        "torrance-sparrow-d1-schlick,phong",
        "--incidence",
        "30",
    ]);
    assert_eq!(header, ["exit_deg", "torrance-sparrow-d1-schlick", "phong"]);
}
