//! Variants, comparison grids and movies, end to end: timelines parsed,
//! rendered into a temporary directory, and the files read back.

mod common;

use hilight::compare::{ComparePlan, false_colour};
use hilight::compare::{GAP, LABEL_HEIGHT, TITLE_HEIGHT};
use hilight::output::movie::{self, FrameSequence};
use hilight::scene::{self, CompareRows, Scene};
use hilight::sequence::{RenderOptions, render_sequence};
use std::path::Path;
use std::process::Command;

/// A 3-frame timeline of 32×24 cells with two variants and `extra` keys.
fn timeline(dir: &Path, material: &str, models: &str, compare: &str) -> String {
    format!(
        r#"{{
  "name": "cmp", "frames": 3, "fps": 12, "resolution": [32, 24], "ambient": 0.05,
  "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {material}}}],
  "lights": [{{"keys": [{{"frame": 1, "azimuth": 150}}, {{"frame": 3, "azimuth": 170}}]}}],
  "models": {models},
  "variants": [
    {{"name": "edge lit", "override": {{}}}},
    {{"name": "front lit", "override": {{"lights": [{{"keys": [{{"frame": 1, "azimuth": 10}}]}}]}}}}
  ],
  "compare": {compare},
  "output": {{"dir": "{}", "exr": false, "png": true}}
}}"#,
        dir.display()
    )
}

const MODELS: &str = r#"["blinn-phong", "torrance-sparrow"]"#;
const DIFFERENCE: &str =
    r#"{"difference": ["blinn-phong", "torrance-sparrow"], "contact_frames": 2}"#;

fn parse(json: &str) -> Scene {
    scene::parse(json, "cmp.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_variant_overrides_exactly_what_it_names() {
    let scene = parse(&timeline(Path::new("o"), r#""mgo""#, MODELS, DIFFERENCE));
    let base = Scene {
        variants: Vec::new(),
        compare: None,
        ..scene.clone()
    };
    assert_eq!(scene.variants.len(), 2);
    // The empty override is the base itself.
    assert_eq!(scene.variants[0].scene, base);
    // The second changes the lights and nothing else.
    let front = &scene.variants[1].scene;
    assert_ne!(front.lights, base.lights);
    assert_eq!(
        Scene {
            lights: base.lights.clone(),
            ..front.clone()
        },
        base
    );
    // A material override replaces the objects (arrays replace as a whole).
    let json = timeline(Path::new("o"), r#""mgo""#, MODELS, "{}").replace(
        r#"{"name": "edge lit", "override": {}}"#,
        r#"{"name": "aluminum", "override": {"objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}]}}"#,
    );
    let scene = parse(&json);
    let aluminum = &scene.variants[0].scene;
    assert_ne!(aluminum.objects, base.objects);
    assert_eq!(
        Scene {
            objects: base.objects.clone(),
            ..aluminum.clone()
        },
        base
    );
}

#[test]
fn errors_inside_a_variant_name_the_variant_and_the_path() {
    let json = timeline(Path::new("o"), r#""mgo""#, MODELS, "{}")
        .replace(r#""azimuth": 10}"#, r#""azimuth": 10, "elevation": 95}"#);
    let error = scene::parse(&json, "cmp.json").unwrap_err().to_string();
    assert!(
        error.contains(
            r#"cmp.json, variant "front lit" (variants[1]): lights[0].keys[0].elevation"#
        ),
        "{error}"
    );
    let json = timeline(Path::new("o"), r#""mgo""#, MODELS, "{}")
        .replace(r#""override": {}"#, r#""override": {"frames": 9}"#);
    let error = scene::parse(&json, "cmp.json").unwrap_err();
    assert_eq!(error.path(), Some("variants[0].override.frames"), "{error}");
    let json = timeline(Path::new("o"), r#""mgo""#, MODELS, "{}").replace("front lit", "Edge  Lit");
    let error = scene::parse(&json, "cmp.json").unwrap_err();
    assert_eq!(error.path(), Some("variants[1].name"), "{error}");
    let json = timeline(
        Path::new("o"),
        r#""mgo""#,
        MODELS,
        r#"{"difference": ["phong", "blinn-phong"]}"#,
    );
    let error = scene::parse(&json, "cmp.json").unwrap_err();
    assert_eq!(error.path(), Some("compare.difference[0]"), "{error}");
}

#[test]
fn variants_and_compare_round_trip_through_the_resolved_json() {
    let scene = parse(&timeline(Path::new("o"), r#""mgo""#, MODELS, DIFFERENCE));
    let text = scene.resolved_json().to_string();
    assert_eq!(parse(&text), scene);
    let patch = &scene.resolved_json()["variants"][1]["override"];
    let keys: Vec<&String> = patch.as_object().unwrap().keys().collect();
    assert_eq!(keys, ["lights"], "the patch names only what differs");
}

#[test]
fn the_grid_defaults_to_rows_of_variants_and_can_be_transposed() {
    let scene = parse(&timeline(Path::new("o"), r#""mgo""#, MODELS, DIFFERENCE));
    assert_eq!(scene.compare.unwrap().rows, CompareRows::Variants);
    let plan = ComparePlan::new(&scene).unwrap();
    let shape: Vec<usize> = plan.cells.iter().map(Vec::len).collect();
    assert_eq!(shape, [3, 3]);
    assert_eq!(plan.cells[1][2].title, "|blinn-phong − torrance-sparrow|");
    assert_eq!(plan.cells[1][0].subtitle, "front lit");
    let compare = r#"{"rows": "models", "difference": ["blinn-phong", "torrance-sparrow"]}"#;
    let scene = parse(&timeline(Path::new("o"), r#""mgo""#, MODELS, compare));
    let plan = ComparePlan::new(&scene).unwrap();
    let shape: Vec<usize> = plan.cells.iter().map(Vec::len).collect();
    assert_eq!(shape, [2, 2, 2]);
    assert_eq!(plan.cells[1][0].title, "torrance-sparrow");
    assert_eq!(plan.cells[2][1].subtitle, "front lit");
}

fn render(json: &str) -> hilight::sequence::RenderSummary {
    let options = RenderOptions {
        quiet: true,
        ..Default::default()
    };
    render_sequence(&parse(json), &options).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn compare_frames_have_labels_and_the_movie_plays() {
    let dir = tempfile::tempdir().unwrap();
    let summary = render(&timeline(dir.path(), r#""mgo""#, MODELS, DIFFERENCE));
    assert_eq!(summary.frames, 3);
    for variant in ["edge-lit", "front-lit"] {
        for model in ["blinn-phong", "torrance-sparrow"] {
            let png = dir
                .path()
                .join(format!("variants/{variant}/png/{model}/cmp.0002.png"));
            assert!(png.is_file(), "{}", png.display());
        }
        assert!(
            dir.path()
                .join(format!("variants/{variant}/manifest.json"))
                .is_file()
        );
    }
    let frame = image::open(dir.path().join("png/compare/cmp.0002.png"))
        .unwrap()
        .to_rgb8();
    // 3 columns of 32 and 2 rows of 24, title, labels and a footer.
    let width = GAP + 3 * (32 + GAP);
    assert_eq!(frame.width(), width);
    assert_eq!(
        frame.height(),
        TITLE_HEIGHT + 2 * (LABEL_HEIGHT + 24 + GAP) + 46
    );
    // Every label strip holds text: light pixels on its dark background.
    for row in 0..2 {
        for column in 0..3 {
            let (x0, y0) = (
                GAP + column * (32 + GAP),
                TITLE_HEIGHT + row * (LABEL_HEIGHT + 24 + GAP),
            );
            let inked = (x0..x0 + 32)
                .flat_map(|x| (y0..y0 + LABEL_HEIGHT).map(move |y| (x, y)))
                .filter(|&(x, y)| frame.get_pixel(x, y).0[0] > 120)
                .count();
            assert!(inked > 20, "label ({row}, {column}) is empty: {inked}");
        }
    }
    let contact = image::open(dir.path().join("cmp-contact.png")).unwrap();
    assert_eq!(contact.width(), GAP + 2 * (32 + GAP), "two contact frames");
    let mp4 = dir.path().join("cmp-compare.mp4");
    let gif = dir.path().join("cmp-compare.gif");
    match movie::find_program("ffprobe").filter(|_| mp4.exists()) {
        Some(ffprobe) => {
            let out = Command::new(ffprobe)
                .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
                .args([
                    "-show_entries",
                    "stream=nb_read_frames,width,height,pix_fmt",
                ])
                .args(["-of", "csv=p=0"])
                .arg(&mp4)
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            // yuv420p needs even sides: ffmpeg pads the odd height by one.
            let height = frame.height().div_ceil(2) * 2;
            assert_eq!(text.trim(), format!("{width},{height},yuv420p,3"));
        }
        None if gif.exists() => assert_eq!(gif_frames(&gif), 3),
        None => panic!(
            "neither an MP4 with ffprobe nor a GIF: {:?}",
            summary.movies
        ),
    }
}

fn gif_frames(path: &Path) -> usize {
    use image::AnimationDecoder;
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let decoder = image::codecs::gif::GifDecoder::new(file).unwrap();
    decoder.into_frames().collect_frames().unwrap().len()
}

#[test]
fn without_ffmpeg_the_movie_is_a_gif_of_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    render(&timeline(dir.path(), r#""mgo""#, MODELS, "{}"));
    let frames = FrameSequence {
        pattern: dir.path().join("png/compare/cmp.%04d.png"),
        first: 1,
        last: 3,
        fps: 12.0,
    };
    let written = movie::encode(&frames, None, &dir.path().join("fallback")).unwrap();
    assert_eq!(written, dir.path().join("fallback.gif"));
    assert_eq!(gif_frames(&written), 3);
}

#[test]
fn the_difference_of_two_models_that_agree_is_zero() {
    // With ps = 0, Lambert and Blinn-Phong are both pa + pd·max(0, N·L).
    let dir = tempfile::tempdir().unwrap();
    let material = r#"{"preset": "mgo", "ps": 0}"#;
    let compare = r#"{"difference": ["lambert", "blinn-phong"], "contact_frames": 0}"#;
    render(&timeline(
        dir.path(),
        material,
        r#"["lambert", "blinn-phong"]"#,
        compare,
    ));
    let frame = image::open(dir.path().join("png/compare/cmp.0003.png"))
        .unwrap()
        .to_rgb8();
    let zero = false_colour(0.0, 1.0);
    for row in 0..2 {
        let (x0, y0) = (
            GAP + 2 * (32 + GAP),
            TITLE_HEIGHT + row * (LABEL_HEIGHT + 24 + GAP) + LABEL_HEIGHT,
        );
        for y in y0..y0 + 24 {
            for x in x0..x0 + 32 {
                assert_eq!(frame.get_pixel(x, y).0, zero, "({x}, {y})");
            }
        }
    }
    assert!(!dir.path().join("cmp-contact.png").exists());
}

/// Frames of a movie: ffprobe's count for an MP4, the image crate's for a GIF.
fn movie_frames(path: &Path) -> usize {
    if path.extension().is_some_and(|e| e == "gif") {
        return gif_frames(path);
    }
    let Some(ffprobe) = movie::find_program("ffprobe") else {
        common::unavailable(&format!(
            "no ffprobe to count the frames of {}",
            path.display()
        ));
        return 0;
    };
    let out = Command::new(ffprobe)
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames", "-of", "csv=p=0"])
        .arg(path)
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).trim().parse().unwrap()
}

#[test]
fn a_lobe_sweep_is_one_frame_per_degree() {
    use hilight::brdf::{Material, ModelKind, ModelSpec};
    use hilight::inspect::lobe::{LobeRequest, LobeSpec};
    let dir = tempfile::tempdir().unwrap();
    let request = LobeRequest {
        spec: LobeSpec {
            material: Material::preset("mgo").unwrap(),
            models: vec![ModelSpec::new(ModelKind::TorranceSparrow)],
            incidences_deg: Vec::new(),
            step_deg: 5.0,
        },
        title: "mgo".into(),
        csv: None,
        png: None,
    };
    let report = hilight::inspect::sweep::run(&request, (87, 89), dir.path(), 12.0).unwrap();
    assert_eq!(report.frames, 3);
    for frame in 1..=3 {
        assert!(
            dir.path()
                .join(format!("png/lobe/lobe.{frame:04}.png"))
                .is_file()
        );
    }
    let frames = movie_frames(&report.movie);
    assert!(frames == 3 || (frames == 0 && report.ffmpeg), "{frames}");
}

#[test]
fn the_lobe_inset_lies_over_each_rows_first_cell() {
    // The same grid with and without the inset: only the lower right
    // quarter of each row's first cell changes, to the plot's light paper.
    let frame = |compare: &str| {
        let dir = tempfile::tempdir().unwrap();
        let json =
            timeline(dir.path(), r#""mgo""#, MODELS, compare).replace("[32, 24]", "[128, 96]");
        render(&json);
        image::open(dir.path().join("png/compare/cmp.0002.png"))
            .unwrap()
            .to_rgb8()
    };
    let plain = frame(r#"{"contact_frames": 0}"#);
    let inset = frame(r#"{"contact_frames": 0, "lobe_inset": true}"#);
    assert_eq!(plain.dimensions(), inset.dimensions());
    let plan =
        ComparePlan::new(&parse(&timeline(Path::new("x"), r#""mgo""#, MODELS, "{}"))).unwrap();
    let layout = plan.layout(128, 96);
    for row in 0..2 {
        let cell = layout.cell(row, 0);
        let (x, y) = (cell.x + cell.width - 8, cell.y + cell.height - 4);
        let paper = inset.get_pixel(x, y);
        assert!(paper.0.iter().all(|&c| c > 200), "row {row}: {paper:?}");
        assert_ne!(plain.get_pixel(x, y), paper, "row {row}");
        // The second cell is untouched.
        let other = layout.cell(row, 1);
        let (x, y) = (other.x + other.width - 8, other.y + other.height - 4);
        assert_eq!(plain.get_pixel(x, y), inset.get_pixel(x, y), "row {row}");
    }
}

#[test]
fn the_movie_is_made_again_from_the_frames_on_disk() {
    let dir = tempfile::tempdir().unwrap();
    let summary = render(&timeline(dir.path(), r#""mgo""#, MODELS, DIFFERENCE));
    let movie = summary.movies.first().unwrap().clone();
    std::fs::remove_file(&movie).unwrap();
    let hilight = env!("CARGO_BIN_EXE_hilight");
    let run = Command::new(hilight)
        .arg("movie")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    if movie_frames(&movie) > 0 {
        assert_eq!(movie_frames(&movie), 3);
    }
    // With a grid frame missing it says which to render, exit 2.
    std::fs::remove_file(dir.path().join("png/compare/cmp.0002.png")).unwrap();
    let run = Command::new(hilight)
        .arg("movie")
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--frames 2"), "{stderr}");
}
