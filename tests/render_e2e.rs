//! End to end: a small timeline rendered into a temporary directory, its
//! EXRs read back and compared with the models' own functions.

mod common;

use glam::{DVec3, Vec3};
use hilight::brdf::{Geometry, Material, ModelKind, ModelSpec, Shader, intensity, lambert};
use hilight::scene::{self, Scene};
use hilight::sequence::{RenderOptions, render_sequence};
use std::collections::HashMap;
use std::path::Path;

/// 65×65 so that pixel (32, 32) looks exactly at the sphere's centre (N = E).
fn timeline(dir: &Path, samples: u32, objects: &str) -> String {
    format!(
        r#"{{
  "name": "probe", "frames": 3, "fps": 24, "resolution": [65, 65], "samples": {samples},
  "ambient": 0.05,
  "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2.5}},
  "objects": [{objects}],
  "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 30, "elevation": 20}},
                                              {{"frame": 3, "azimuth": 90, "elevation": 20}}]}}],
  "models": ["lambert", "phong", "blinn-phong", "torrance-sparrow"],
  "output": {{"dir": "{}", "exr": "float", "png": true}}
}}"#,
        dir.display()
    )
}

const SPHERE: &str =
    r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}"#;

/// Every channel of an EXR by name, and its header's text attributes.
fn read_exr(path: &Path) -> (HashMap<String, Vec<f32>>, HashMap<String, String>) {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("EXR reads back");
    let layer = &image.layer_data[0];
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect();
    // Custom attributes may be read as the file's or as the layer's header.
    let attributes = image
        .attributes
        .other
        .iter()
        .chain(&layer.attributes.other)
        .filter_map(|(name, value)| match value {
            exr::meta::attribute::AttributeValue::Text(text) => {
                Some((name.to_string(), text.to_string()))
            }
            _ => None,
        })
        .collect();
    (channels, attributes)
}

/// The expected intensity of a white-lit grey-free material (aluminum, white).
fn expected(spec: ModelSpec, n: Vec3, l: Vec3, e: Vec3) -> f32 {
    let mut material = Material::preset("aluminum").unwrap();
    material.pa = 0.05;
    let shader = Shader::new(spec, material).unwrap();
    let geometry = Geometry::new(n, l, e).unwrap();
    let s = shader.lobe.eval(&geometry).s;
    let m = shader.material;
    intensity(m.pa, m.pd, m.ps, lambert(geometry.n_dot_l), s)
}

fn light_at(scene: &Scene, frame: u32) -> Vec3 {
    scene.lights[0]
        .track
        .direction_at(frame as f32, &scene.camera.basis())
}

#[test]
fn sphere_pixels_match_the_models_to_1e5() {
    let dir = tempfile::tempdir().unwrap();
    let json = timeline(dir.path(), 1, SPHERE);
    let scene = scene::parse(&json, "probe.json").unwrap();
    let summary = render_sequence(
        &scene,
        &RenderOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(summary.frames, 3);
    for frame in 1..=3 {
        let (channels, attributes) =
            read_exr(&dir.path().join(format!("exr/probe.{frame:04}.exr")));
        assert_eq!(channels.len(), 16, "four layers of RGBA");
        let header: serde_json::Value = serde_json::from_str(&attributes["hilight"]).unwrap();
        assert_eq!(header["frame"], frame);
        assert_eq!(
            header["models"],
            serde_json::json!(["lambert", "phong", "blinn-phong", "torrance-sparrow"])
        );
        let l = light_at(&scene, frame);
        // Pixels (i, j) → orthographic offsets → the unit sphere's analytic normal.
        for (i, j) in [(32, 32), (40, 30), (20, 45), (48, 14), (32, 8)] {
            let x = ((i as f64 + 0.5) / 65.0 - 0.5) * 2.5;
            let y = (0.5 - (j as f64 + 0.5) / 65.0) * 2.5;
            let n = DVec3::new(x, y, (1.0 - x * x - y * y).sqrt()).as_vec3();
            for kind in ModelKind::ALL {
                let want = expected(ModelSpec::new(kind), n, l, Vec3::Z);
                let got = channels[&format!("{}.R", kind.name())][j * 65 + i];
                assert!(
                    (got - want).abs() <= 1e-5 * want.max(1.0),
                    "{kind:?} frame {frame} pixel ({i},{j}): {got} vs {want}"
                );
                assert_eq!(channels[&format!("{}.A", kind.name())][j * 65 + i], 1.0);
            }
        }
        // The background is black and transparent.
        assert_eq!(channels["torrance-sparrow.R"][0], 0.0);
        assert_eq!(channels["torrance-sparrow.A"][0], 0.0);
    }
    for model in ["lambert", "phong", "blinn-phong", "torrance-sparrow"] {
        for frame in 1..=3 {
            let png =
                image::open(dir.path().join(format!("png/{model}/probe.{frame:04}.png"))).unwrap();
            assert_eq!((png.width(), png.height()), (65, 65));
        }
    }
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["frames"].as_array().unwrap().len(), 3);
    assert_eq!(
        manifest["shadow_rays"], false,
        "one sphere cannot shadow itself"
    );
}

#[test]
fn exrs_are_identical_whatever_the_thread_count() {
    let plane = r#"{"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "mgo"}"#;
    let objects = format!("{SPHERE}, {plane}");
    let render = |threads: usize| {
        let dir = tempfile::tempdir().unwrap();
        let scene = scene::parse(&timeline(dir.path(), 4, &objects), "probe.json").unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            render_sequence(
                &scene,
                &RenderOptions {
                    quiet: true,
                    ..Default::default()
                },
            )
        })
        .unwrap();
        (1..=3)
            .map(|f| std::fs::read(dir.path().join(format!("exr/probe.{f:04}.exr"))).unwrap())
            .collect::<Vec<_>>()
    };
    assert!(
        render(1) == render(3),
        "EXR bytes differ between 1 and 3 threads"
    );
}

#[test]
fn exr_files_are_readable_by_openexr_and_openimageio_tools() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene::parse(&timeline(dir.path(), 1, SPHERE), "probe.json").unwrap();
    render_sequence(
        &scene,
        &RenderOptions {
            quiet: true,
            frames: Some(hilight::sequence::FrameRanges::range(2, 2)),
            ..Default::default()
        },
    )
    .unwrap();
    let exr = dir.path().join("exr/probe.0002.exr");
    for (tool, args) in [("exrheader", vec![]), ("iinfo", vec!["-v"])] {
        match std::process::Command::new(tool)
            .args(&args)
            .arg(&exr)
            .output()
        {
            Err(_) => common::unavailable(&format!(
                "{tool} is not installed (apt-get install openexr openimageio-tools)"
            )),
            Ok(out) => {
                let text = String::from_utf8_lossy(&out.stdout);
                assert!(
                    out.status.success(),
                    "{tool} failed: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
                assert!(
                    text.contains("torrance-sparrow.R"),
                    "{tool} lists the layers:\n{text}"
                );
            }
        }
    }
}
