//! The timeline loader: the documented example and defaults, the sample
//! sequences, the resolved form's round trip, direction interpolation, and
//! every invalid fixture's JSON path and message.

use glam::Vec3;
use hilight::brdf::{Distribution, FresnelKind, Material, ModelKind, ModelSpec, Shininess};
use hilight::scene::Shape;
use hilight::scene::{
    Basis, Camera, DirectionKey, DirectionTrack, ExrPrecision, Interpolation, LightKind,
    Projection, Sampling, Scene, TimelineError, load, parse,
};
use hilight::scene::{angles_to_vector, smoothstep};
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

fn fixture(kind: &str, name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(kind)
        .join(name)
}

fn json_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

fn close(a: f32, b: f32, tolerance: f32) -> bool {
    (a - b).abs() <= tolerance
}

fn assert_vec_close(a: Vec3, b: Vec3, what: &str) {
    assert!((a - b).length() < 1e-5, "{what}: {a} vs {b}");
}

#[test]
fn the_documented_example_parses_as_written() {
    let scene = load(&fixture("valid", "example.json")).unwrap();
    assert_eq!(scene.name, "orbit");
    assert_eq!((scene.frames, scene.fps), (48, 24.0));
    assert_eq!(
        (scene.width, scene.height, scene.samples),
        (512, 512, Sampling::Stratified(1))
    );
    assert_eq!((scene.seed, scene.seed_per_frame), (0, false));
    let camera = Camera {
        projection: Projection::Orthographic { height: 2.5 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
    };
    assert_eq!(scene.camera, camera);
    assert_eq!(scene.objects.len(), 1);
    let sphere = Shape::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    assert_eq!(scene.objects[0].shape, sphere);
    let aluminum = Material {
        pa: 0.05,
        ..Material::preset("aluminum").unwrap()
    };
    assert_eq!(scene.objects[0].material, aluminum);
    let light = &scene.lights[0];
    assert_eq!(
        (light.kind, light.intensity, light.color),
        (LightKind::Directional, 1.0, Vec3::ONE)
    );
    let keys = [
        (
            1.0,
            DirectionKey::Angles {
                azimuth: 0.0,
                elevation: 0.0,
            },
        ),
        (
            48.0,
            DirectionKey::Angles {
                azimuth: 360f32.to_radians(),
                elevation: 0.0,
            },
        ),
    ];
    assert_eq!(light.track.keys, keys);
    assert_eq!(light.track.interpolation, Interpolation::Linear);
    assert_eq!(scene.models, ModelKind::ALL.map(ModelSpec::new).to_vec());
    assert_eq!(scene.output.dir, PathBuf::from("out/orbit"));
    assert_eq!(
        (scene.output.exr, scene.output.png),
        (Some(ExrPrecision::Half), true)
    );
    assert_eq!(scene.output.exposure, 0.0);
}

#[test]
fn defaults_are_as_documented() {
    let scene = load(&fixture("valid", "minimal.json")).unwrap();
    assert_eq!(
        (scene.fps, scene.width, scene.height, scene.samples),
        (24.0, 512, 512, Sampling::Adaptive)
    );
    assert_eq!((scene.seed, scene.seed_per_frame), (0, false));
    let camera = Camera {
        projection: Projection::Orthographic { height: 2.5 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
    };
    assert_eq!(scene.camera, camera);
    // A material object without a preset: pa = ambient (0), pd 1, ps 0, ior 1.5.
    let material = Material {
        pa: 0.0,
        pd: 1.0,
        ps: 0.0,
        ior: 1.5,
        shininess: Shininess::Beta(20f32.to_radians()),
        color: Vec3::ONE,
        specular_color: Vec3::ONE,
    };
    assert_eq!(scene.objects[0].material, material);
    let light = &scene.lights[0];
    assert_eq!(
        (light.kind, light.intensity, light.color),
        (LightKind::Directional, 1.0, Vec3::ONE)
    );
    let key = DirectionKey::Angles {
        azimuth: 90f32.to_radians(),
        elevation: 0.0,
    };
    assert_eq!(light.track.keys, [(1.0, key)]);
    assert_eq!(light.track.interpolation, Interpolation::Linear);
    assert_eq!(scene.models, ModelKind::ALL.map(ModelSpec::new).to_vec());
    assert_eq!(scene.output.dir, PathBuf::from("out/minimal"));
    assert_eq!(
        (scene.output.exr, scene.output.png),
        (Some(ExrPrecision::Half), true)
    );
}

#[test]
fn the_base_material_is_beta_10_degrees() {
    let json = r#"{"name": "m", "frames": 1, "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}],
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"ps": 0.5}}]}"#;
    let scene = parse(json, "m.json").unwrap();
    let material = scene.objects[0].material;
    assert_eq!((material.pd, material.ps, material.ior), (1.0, 0.5, 1.5));
    assert_eq!(material.shininess, Shininess::Beta(10f32.to_radians()));
}

#[test]
fn every_key_is_read() {
    let scene = load(&fixture("valid", "everything.json")).unwrap();
    assert_eq!(
        (scene.frames, scene.fps, scene.width, scene.height),
        (30, 30.0, 320, 240)
    );
    assert_eq!(
        (scene.samples, scene.seed, scene.seed_per_frame),
        (Sampling::Stratified(16), 42, true)
    );
    assert_eq!(
        scene.camera.projection,
        Projection::Perspective { fov_deg: 35.0 }
    );
    let Shape::Plane { normal, .. } = scene.objects[0].shape else {
        panic!("not a plane")
    };
    assert_eq!(normal, Vec3::Y);
    let floor = scene.objects[0].material;
    assert_eq!(
        (floor.pa, floor.pd, floor.color),
        (0.0, 0.333, Vec3::splat(0.5))
    );
    let torus = scene.objects[1].material;
    assert_eq!(
        (torus.pa, torus.ior, torus.shininess),
        (0.1, 20.0, Shininess::C1(80.0))
    );
    assert_eq!(torus.specular_color, Vec3::new(1.0, 0.8, 0.4));
    assert_eq!(scene.objects[2].material.shininess, Shininess::C2(6.0));
    let point = &scene.lights[0];
    assert_eq!(point.kind, LightKind::Point { distance: 8.0 });
    assert_eq!(point.track.interpolation, Interpolation::Slerp);
    assert_eq!(point.track.keys[1].0, 15.5);
    let DirectionKey::Vector(first) = point.track.keys[0].1 else {
        panic!("not a vector key")
    };
    assert_vec_close(
        first,
        Vec3::new(0.0, 1.0, 1.0).normalize(),
        "normalised direction",
    );
    assert_eq!(scene.lights[1].track.interpolation, Interpolation::Slerp);
    let labels: Vec<String> = scene.models.iter().map(ModelSpec::label).collect();
    let expected = [
        "blinn-phong",
        "torrance-sparrow-d1-schlick",
        "torrance-sparrow-d2-one",
        "torrance-sparrow",
    ];
    assert_eq!(labels, expected);
    assert_eq!(scene.models[1].distribution, Distribution::D1);
    assert_eq!(scene.models[1].fresnel, FresnelKind::Schlick);
    assert_eq!(scene.output.dir, PathBuf::from("renders/everything"));
    assert_eq!(
        (scene.output.exr, scene.output.png),
        (Some(ExrPrecision::Float), false)
    );
    assert_eq!(scene.output.exposure, -0.5);
}

fn sequences() -> Vec<PathBuf> {
    json_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences"))
}

#[test]
fn every_sequence_loads_and_is_modest() {
    let files = sequences();
    assert!(files.len() >= 5, "{files:?}");
    for path in files {
        let scene = load(&path).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_str().unwrap();
        assert_eq!(scene.name, stem, "{}", path.display());
        assert_eq!(scene.output.dir, Path::new("out").join(stem));
        assert!(
            scene.width <= 512 && scene.height <= 512 && scene.frames <= 96,
            "{stem}"
        );
        assert!(!scene.summary().is_empty());
    }
}

#[test]
fn the_default_orbit_passes_front_edge_and_behind() {
    let scene =
        load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences/default.json")).unwrap();
    let summary = scene.summary();
    assert!(
        summary.contains("48 frames at 24 fps (2.00 s), 512×512"),
        "{summary}"
    );
    assert!(
        summary.contains("models: lambert, phong, blinn-phong, torrance-sparrow"),
        "{summary}"
    );
    assert!(
        summary.contains("sphere at [0, 0, 0], radius 1; material aluminum, pa 0.05"),
        "{summary}"
    );
    assert!(summary.contains("edge-lit from frame"), "{summary}");
    assert!(summary.contains("front-lit from frame 1 "), "{summary}");
    let (_, elevation) = scene.lights[0].track.angles_at(20.0, &scene.camera.basis());
    assert!(close(elevation, 10f32.to_radians(), 1e-6));
}

#[test]
fn the_edge_sweeps_end_edge_lit() {
    for name in ["aluminum-edge-vs-front", "mgo-edge-vs-front"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("sequences/{name}.json"));
        let scene = load(&path).unwrap();
        let track = &scene.lights[0].track;
        assert_eq!(track.interpolation, Interpolation::Smooth);
        let basis = scene.camera.basis();
        let (first, _) = track.angles_at(1.0, &basis);
        let (last, _) = track.angles_at(scene.frames as f32, &basis);
        assert!(close(first.to_degrees(), 10.0, 1e-4) && close(last.to_degrees(), 165.0, 1e-4));
        assert!(scene.summary().contains("edge-lit from frame"));
    }
}

fn round_trip(scene: &Scene, what: &str) {
    let text = serde_json::to_string_pretty(&scene.resolved_json()).unwrap();
    let mut back = parse(&text, "resolved.json").unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
    // The directory files are read from is where the timeline was, not
    // part of what it says.
    back.base_dir.clone_from(&scene.base_dir);
    for (variant, original) in back.variants.iter_mut().zip(&scene.variants) {
        variant.scene.base_dir.clone_from(&original.scene.base_dir);
    }
    assert_eq!(&back, scene, "{what}:\n{text}");
}

#[test]
fn resolved_json_parses_back_to_the_same_scene() {
    let valid = json_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/valid"));
    for path in sequences().into_iter().chain(valid) {
        round_trip(&load(&path).unwrap(), &path.display().to_string());
    }
}

#[test]
fn resolved_json_writes_short_numbers() {
    let scene = load(&fixture("valid", "example.json")).unwrap();
    let text = scene.resolved_json().to_string();
    assert!(text.contains(r#""pa":0.05,"#), "{text}");
    assert!(text.contains(r#""azimuth":360.0"#), "{text}");
}

// ---- interpolation -------------------------------------------------------

fn basis() -> Basis {
    Camera {
        projection: Projection::Orthographic { height: 2.5 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
    }
    .basis()
}

fn angles(azimuth_deg: f32, elevation_deg: f32) -> DirectionKey {
    DirectionKey::Angles {
        azimuth: azimuth_deg.to_radians(),
        elevation: elevation_deg.to_radians(),
    }
}

fn track(keys: &[(f32, DirectionKey)], interpolation: Interpolation) -> DirectionTrack {
    DirectionTrack {
        keys: keys.to_vec(),
        interpolation,
    }
}

#[test]
fn a_full_orbit_is_behind_at_its_midpoint() {
    let orbit = track(
        &[(1.0, angles(0.0, 0.0)), (49.0, angles(360.0, 0.0))],
        Interpolation::Linear,
    );
    let (azimuth, elevation) = orbit.angles_at(25.0, &basis());
    assert!(close(azimuth, PI, 1e-6) && elevation == 0.0, "{azimuth}");
    // From behind: towards −z, away from the viewer at +z.
    assert_vec_close(orbit.direction_at(25.0, &basis()), Vec3::NEG_Z, "midpoint");
    let (quarter, _) = orbit.angles_at(13.0, &basis());
    assert!(close(quarter, FRAC_PI_2, 1e-6));
    let (three_quarters, _) = orbit.angles_at(37.0, &basis());
    assert!(
        close(three_quarters, -FRAC_PI_2, 1e-5),
        "wrapped into (−π, π]"
    );
}

#[test]
fn frames_outside_the_keys_hold_the_end_keys() {
    let keys = [(5.0, angles(10.0, 20.0)), (10.0, angles(80.0, -30.0))];
    for interpolation in [
        Interpolation::Linear,
        Interpolation::Smooth,
        Interpolation::Slerp,
    ] {
        let t = track(&keys, interpolation);
        let b = basis();
        let first = angles_to_vector(10f32.to_radians(), 20f32.to_radians(), &b);
        let last = angles_to_vector(80f32.to_radians(), -30f32.to_radians(), &b);
        for frame in [1.0, 4.5, 5.0] {
            assert_vec_close(t.direction_at(frame, &b), first, "before");
        }
        for frame in [10.0, 11.0, 1000.0] {
            assert_vec_close(t.direction_at(frame, &b), last, "after");
        }
        let (azimuth, elevation) = t.angles_at(1.0, &b);
        assert!(
            close(azimuth, 10f32.to_radians(), 1e-6) && close(elevation, 20f32.to_radians(), 1e-6)
        );
    }
}

#[test]
fn smooth_easing_is_smoothstep_with_zero_slope_at_the_keys() {
    let keys = [
        (1.0, angles(0.0, 0.0)),
        (11.0, angles(100.0, 0.0)),
        (21.0, angles(50.0, 40.0)),
    ];
    let smooth = track(&keys, Interpolation::Smooth);
    let b = basis();
    for step in 0..=20 {
        let frame = 1.0 + step as f32 * 0.5;
        let expected = 100.0 * smoothstep((frame - 1.0) / 10.0);
        let (azimuth, _) = smooth.angles_at(frame, &b);
        assert!(close(azimuth.to_degrees(), expected, 1e-3), "frame {frame}");
    }
    let azimuth_at = |frame: f32| smooth.angles_at(frame, &b).0.to_degrees();
    let h = 1e-2;
    for key in [1.0, 11.0, 21.0] {
        let before = (azimuth_at(key) - azimuth_at(key - h)) / h;
        let after = (azimuth_at(key + h) - azimuth_at(key)) / h;
        assert!(
            before.abs() < 0.05 && after.abs() < 0.05,
            "key {key}: {before}, {after}"
        );
    }
    // Linear has the full slope there: 10° per frame.
    let linear = track(&keys, Interpolation::Linear);
    let slope = (linear.angles_at(1.0 + h, &b).0 - linear.angles_at(1.0, &b).0).to_degrees() / h;
    assert!(close(slope, 10.0, 0.05), "{slope}");
}

#[test]
fn slerp_keeps_unit_length_and_passes_through_the_keys() {
    let b = basis();
    let keys = [
        (1.0, angles(0.0, 0.0)),
        (
            10.0,
            DirectionKey::Vector(Vec3::new(1.0, 1.0, 0.0).normalize()),
        ),
        (20.0, angles(150.0, -20.0)),
    ];
    let t = track(&keys, Interpolation::Slerp);
    for (frame, key) in keys {
        let expected = hilight::scene::key_vector(key, &b);
        assert_vec_close(t.direction_at(frame, &b), expected, "at a key");
    }
    let mut previous = t.direction_at(1.0, &b);
    for step in 1..=190 {
        let direction = t.direction_at(1.0 + step as f32 * 0.1, &b);
        assert!(close(direction.length(), 1.0, 1e-5), "unit length");
        // Constant angular speed within a span: small, even steps.
        assert!(direction.angle_between(previous) < 0.02);
        previous = direction;
    }
    // Halfway between two keys, the angle to each is the same.
    let (a, c) = (Vec3::Z, Vec3::new(1.0, 1.0, 0.0).normalize());
    let half = t.direction_at(5.5, &b);
    assert!(close(half.angle_between(a), half.angle_between(c), 1e-5));
}

#[test]
fn light_from_angles_matches_the_formula() {
    let b = basis();
    let cases = [
        ((0.0, 0.0), -b.forward),
        ((90.0, 0.0), b.right),
        ((180.0, 0.0), b.forward),
        ((0.0, 90.0), b.up),
        ((37.0, 90.0), b.up),
    ];
    for ((azimuth, elevation), expected) in cases {
        let track = track(&[(1.0, angles(azimuth, elevation))], Interpolation::Linear);
        assert_vec_close(
            track.direction_at(1.0, &b),
            expected,
            &format!("az {azimuth} el {elevation}"),
        );
    }
    // With this camera: −f = +z (towards the viewer), r = +x, u = +y.
    assert_vec_close(-b.forward, Vec3::Z, "−f");
    assert_vec_close(b.right, Vec3::X, "r");
    let (az, el) = (30f32.to_radians(), 20f32.to_radians());
    let formula = el.cos() * (az.cos() * -b.forward + az.sin() * b.right) + el.sin() * b.up;
    assert_vec_close(angles_to_vector(az, el, &b), formula, "general");
}

#[test]
fn vector_keys_give_their_angles() {
    let b = basis();
    let t = track(
        &[(
            1.0,
            DirectionKey::Vector(Vec3::new(1.0, 1.0, 0.0).normalize()),
        )],
        Interpolation::Slerp,
    );
    let (azimuth, elevation) = t.angles_at(1.0, &b);
    assert!(close(azimuth, FRAC_PI_2, 1e-6) && close(elevation, PI / 4.0, 1e-6));
}

// ---- invalid timelines ---------------------------------------------------

/// (fixture, the JSON path of the first error, a phrase of its message).
const INVALID: &[(&str, &str, &str)] = &[
    ("missing-frames.json", "frames", "missing key `frames`"),
    (
        "radius-string.json",
        "objects[0].radius",
        r#"invalid type: string "1", expected f32"#,
    ),
    (
        "unknown-key.json",
        "lights[0].keys[1].azimut",
        "did you mean `azimuth`?",
    ),
    (
        "unknown-model.json",
        "models[1]",
        "unknown model `cook-torrance` (valid: lambert, phong, blinn-phong, torrance-sparrow)",
    ),
    (
        "unknown-preset.json",
        "objects[0].material",
        "unknown material preset `gold` (valid: aluminum, mgo)",
    ),
    (
        "two-shininess.json",
        "objects[0].material.c3",
        "`c1` and `c3` both give the shininess",
    ),
    (
        "c3-dull-with-phong.json",
        "objects[0].material.c3",
        "for model phong: c3 = 0.9 has no half-falloff angle",
    ),
    (
        "eye-equals-target.json",
        "camera.eye",
        "`eye` equals `target`",
    ),
    (
        "keys-out-of-order.json",
        "lights[0].keys[2].frame",
        "key frames must strictly increase",
    ),
    (
        "key-past-end.json",
        "lights[0].keys[1].frame",
        "60 is out of range: it must be within the frames 1..=48",
    ),
    (
        "zero-normal.json",
        "objects[1].normal",
        "must be a non-zero vector",
    ),
    (
        "unknown-object-type.json",
        "objects[0].type",
        "unknown object type `cube` (valid: sphere, plane, torus, mesh, bezier)",
    ),
    ("nothing-to-write.json", "output", "nothing to write"),
    // `check` passed it, and `render` failed on the file name (exit 1).
    ("nul-in-dir.json", "output.dir", "a NUL character"),
    (
        "radius-overflow.json",
        "objects[0].radius",
        "inf is not a finite number",
    ),
    (
        "light-overflow.json",
        "lights[0].intensity",
        "it must be in 0..=1e6",
    ),
    (
        "duplicate-models.json",
        "models[2]",
        "duplicates models[1] (label `torrance-sparrow`)",
    ),
    ("bad-name.json", "name", "only letters, digits"),
    (
        "elevation-out-of-range.json",
        "lights[0].keys[0].elevation",
        "in [−90, 90]",
    ),
    (
        "mixed-keys.json",
        "lights[0].keys[1]",
        "mixes angle and direction keys",
    ),
    (
        "unknown-interpolation.json",
        "lights[0].interpolate",
        "unknown interpolation `smoth`; did you mean `smooth`?",
    ),
    (
        "up-parallel.json",
        "camera.up",
        "parallel to the view direction",
    ),
    (
        "vector-keys-linear.json",
        "lights[0].interpolate",
        "use `slerp`",
    ),
    (
        "sphere-with-normal.json",
        "objects[0].normal",
        "`normal` does not apply to a sphere",
    ),
    (
        "slerp-opposite.json",
        "lights[0].keys[1]",
        "slerp between opposite directions is ambiguous",
    ),
    (
        "beta-too-dull-for-phong.json",
        "objects[0].material.beta",
        "for model phong: beta = 50° is too dull for phong",
    ),
    (
        "many-errors.json",
        "fps",
        "0 is out of range: it must be in 0.01..=1000",
    ),
    (
        "distribution-on-phong.json",
        "models[0].distribution",
        "`distribution` does not apply to phong",
    ),
    (
        "resolution-too-large.json",
        "resolution",
        "8192×8192 pixels × 4 models need 3.25 GiB of framebuffers per frame (at most 1 GiB; a render holds one frame per thread)",
    ),
    (
        "samples-zero.json",
        "samples",
        "0 is out of range: it must be in 1..=1024",
    ),
    (
        "negative-pd.json",
        "objects[0].material.pd",
        "pd = -0.5 is out of range: it must be in [0, ∞)",
    ),
    (
        "negative-colour.json",
        "objects[0].material.color[1]",
        "colour components must be in 0..=1e6",
    ),
    (
        "c3-zero.json",
        "objects[0].material.c3",
        "c3 = 0 is out of range: it must be in [1e-4, 1]",
    ),
    (
        "beta-90.json",
        "objects[0].material.beta",
        "beta = 90 is out of range: it must be in [0.00057°, 90°)",
    ),
    (
        "ior-below-one.json",
        "objects[0].material.ior",
        "ior = 0.5 is out of range: it must be in [1, 1e6]",
    ),
    (
        "frames-zero.json",
        "frames",
        "0 is out of range: it must be in 1..=100000",
    ),
    ("empty-objects.json", "objects", "needs at least one object"),
    ("empty-lights.json", "lights", "needs at least one light"),
    (
        "torus-minor-radius-zero.json",
        "objects[0].minor_radius",
        "0 is out of range: it must be > 0",
    ),
    (
        "key-frame-zero.json",
        "lights[0].keys[0].frame",
        "0 is out of range: it must be within the frames 1..=10",
    ),
    (
        "negative-intensity.json",
        "lights[0].intensity",
        "-1 is out of range: it must be in 0..=1e6",
    ),
    (
        "fov-180.json",
        "camera.fov_deg",
        "180 is out of range: it must be in (0, 180)",
    ),
    (
        "frames-not-integer.json",
        "frames",
        "invalid type: floating point `2.5`, expected u32",
    ),
    (
        "deep-nesting.json",
        "objects[0].material",
        "invalid type: sequence, expected a name (string) or an object",
    ),
];

/// (fixture, line, column, a phrase of the message): files that are not JSON.
const SYNTAX: &[(&str, usize, usize, &str)] = &[
    ("syntax-error.json", 4, 3, "expected `,` or `}`"),
    ("huge-number.json", 6, 14, "number out of range"),
    ("truncated.json", 10, 63, "EOF while parsing a string"),
];

fn invalid(name: &str) -> TimelineError {
    match load(&fixture("invalid", name)) {
        Ok(_) => panic!("{name} loaded"),
        Err(error) => error,
    }
}

#[test]
fn every_invalid_fixture_names_its_path_and_problem() {
    for &(name, path, phrase) in INVALID {
        let error = invalid(name);
        let first = error.errors()[0];
        let TimelineError::Invalid {
            origin,
            path: found,
            message,
        } = first
        else {
            panic!("{name}: not an Invalid error: {error}");
        };
        assert_eq!(origin, name);
        assert_eq!(found, path, "{name}: {error}");
        assert!(
            message.contains(phrase),
            "{name}: `{message}` lacks `{phrase}`"
        );
        assert_eq!(first.to_string(), format!("{name}: {path}: {message}"));
    }
}

#[test]
fn every_invalid_fixture_is_listed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/invalid");
    for path in json_files(&dir) {
        let name = path.file_name().unwrap().to_str().unwrap();
        assert!(
            SYNTAX.iter().any(|(n, ..)| *n == name) || INVALID.iter().any(|(n, ..)| *n == name),
            "{name} is in neither INVALID nor SYNTAX"
        );
    }
    assert!(INVALID.len() + SYNTAX.len() >= 30);
}

#[test]
fn every_file_that_is_not_json_names_its_line_and_column() {
    for &(name, line, column, phrase) in SYNTAX {
        let error = invalid(name);
        let TimelineError::Syntax {
            line: found_line,
            column: found_column,
            message,
            ..
        } = &error
        else {
            panic!("{name}: not a syntax error: {error}");
        };
        assert_eq!(
            (*found_line, *found_column),
            (line, column),
            "{name}: {error}"
        );
        assert!(
            message.contains(phrase),
            "{name}: `{message}` lacks `{phrase}`"
        );
        assert!(
            error
                .to_string()
                .starts_with(&format!("{name}:{line}:{column}: ")),
            "{error}"
        );
    }
}

#[test]
fn a_syntax_error_gives_line_column_and_a_caret() {
    let error = invalid("syntax-error.json");
    let TimelineError::Syntax {
        origin,
        line,
        column,
        message,
        line_text,
    } = &error
    else {
        panic!("not a syntax error: {error}");
    };
    assert_eq!(
        (origin.as_str(), *line, *column),
        ("syntax-error.json", 4, 3)
    );
    assert!(message.contains("expected `,` or `}`"), "{message}");
    assert_eq!(line_text, r#"  "objects": []"#);
    let expected = "syntax-error.json:4:3: expected `,` or `}`\n  \"objects\": []\n  ^";
    assert_eq!(error.to_string(), expected);
}

#[test]
fn unknown_keys_list_the_valid_ones() {
    let error = invalid("unknown-key.json");
    let message = error.to_string();
    assert!(message.contains("unknown key `azimut`"), "{message}");
    assert!(
        message.contains("valid keys: frame, azimuth, elevation, direction"),
        "{message}"
    );
}

#[test]
fn all_semantic_errors_are_reported_at_once() {
    let error = invalid("many-errors.json");
    let paths: Vec<String> = error
        .errors()
        .iter()
        .map(|e| match e {
            TimelineError::Invalid { path, .. } => path.clone(),
            other => panic!("{other}"),
        })
        .collect();
    let expected = [
        "fps",
        "objects[0].radius",
        "objects[0].material.pd",
        "lights[0].intensity",
        "samples",
    ];
    let mut sorted = paths.clone();
    sorted.sort();
    let mut expected_sorted = expected.map(String::from).to_vec();
    expected_sorted.sort();
    assert_eq!(sorted, expected_sorted, "{error}");
    assert!(matches!(error, TimelineError::Many(_)));
    assert!(error.to_string().starts_with("5 errors:\n"), "{error}");
}

/// Each error's path and message, sorted by path.
fn paths_and_messages(error: &TimelineError) -> Vec<(String, String)> {
    let mut found: Vec<(String, String)> = (error.errors().iter())
        .map(|e| match e {
            TimelineError::Invalid { path, message, .. } => (path.clone(), message.clone()),
            other => panic!("{other}"),
        })
        .collect();
    found.sort();
    found
}

const ONE_LIGHT: &str = r#""lights": [{"keys": [{"frame": 1, "azimuth": 0}]}]"#;

#[test]
fn unknown_keys_and_semantic_errors_are_reported_at_once() {
    // Issue 12's example, which took three runs.
    let json = format!(
        r#"{{"name": "t", "frames": 1, "resoluton": [64, 64], {ONE_LIGHT},
           "objects": [{{"type": "sphere", "centre": [0, 0, 0], "radius": 1, "material": "aluminium"}}]}}"#
    );
    let error = parse(&json, "three.json").unwrap_err();
    let found = paths_and_messages(&error);
    let paths: Vec<&str> = found.iter().map(|(p, _)| p.as_str()).collect();
    assert_eq!(
        paths,
        [
            "objects[0].center",
            "objects[0].centre",
            "objects[0].material",
            "resoluton"
        ],
        "{error}"
    );
    for (path, hint) in [
        ("resoluton", "did you mean `resolution`?"),
        ("objects[0].centre", "did you mean `center`?"),
        ("objects[0].material", "did you mean `aluminum`?"),
    ] {
        let (_, message) = found.iter().find(|(p, _)| p == path).unwrap();
        assert!(message.contains(hint), "{path}: {message}");
    }
    assert!(error.to_string().starts_with("4 errors:\n"), "{error}");
}

#[test]
fn type_errors_and_missing_keys_are_reported_at_once() {
    let json = r#"{"name": "t", "frames": "ten", "fps": "fast",
        "lights": [{"keys": [{"azimuth": 0}]}],
        "objects": [{"type": "sphere", "center": [0, "0", 0], "radius": [1], "material": "mgo"}]}"#;
    let error = parse(json, "types.json").unwrap_err();
    let found = paths_and_messages(&error);
    let expected = [
        ("fps", r#"invalid type: string "fast", expected f32"#),
        ("frames", r#"invalid type: string "ten", expected u32"#),
        (
            "lights[0].keys[0].frame",
            "missing key `frame`: it is required",
        ),
        (
            "objects[0].center[1]",
            r#"invalid type: string "0", expected f32"#,
        ),
        ("objects[0].radius", "invalid type: sequence, expected f32"),
    ];
    let expected: Vec<(String, String)> = (expected.iter())
        .map(|(p, m)| (p.to_string(), m.to_string()))
        .collect();
    // The values put in their place are not judged: no "frames: 0 is out of range".
    assert_eq!(found, expected, "{error}");
}

#[test]
fn every_null_is_reported() {
    let json = format!(
        r#"{{"name": "t", "frames": 1, "fps": null, "seed": null, {ONE_LIGHT},
           "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}]}}"#
    );
    let error = parse(&json, "nulls.json").unwrap_err();
    let paths: Vec<String> = paths_and_messages(&error)
        .into_iter()
        .map(|(p, _)| p)
        .collect();
    assert_eq!(paths, ["fps", "seed"], "{error}");
}

#[test]
fn a_byte_order_mark_is_allowed() {
    let json = format!(
        "\u{feff}{{\"name\": \"t\", \"frames\": 1, {ONE_LIGHT}, \"objects\": \
         [{{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 1, \"material\": \"mgo\"}}], \
         \"variants\": [{{\"name\": \"v\", \"override\": {{\"ambient\": 0.1}}}}]}}"
    );
    let scene = parse(&json, "bom.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.variants.len(), 1);
}

#[test]
fn a_model_label_names_its_choices_as_in_lobe() {
    let json = format!(
        r#"{{"name": "t", "frames": 1, {ONE_LIGHT},
           "models": ["torrance-sparrow-d1-schlick", "torrance-sparrow-d2", "blinn-phong"],
           "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}]}}"#
    );
    let scene = parse(&json, "labels.json").unwrap_or_else(|e| panic!("{e}"));
    let labels: Vec<String> = scene.models.iter().map(ModelSpec::label).collect();
    assert_eq!(
        labels,
        [
            "torrance-sparrow-d1-schlick",
            "torrance-sparrow-d2",
            "blinn-phong"
        ]
    );
    let spec = scene.models[0];
    assert_eq!(
        (spec.distribution, spec.fresnel),
        (Distribution::D1, FresnelKind::Schlick)
    );
    let bad = json.replace("torrance-sparrow-d2", "torrance-sparrow-d4");
    let error = parse(&bad, "labels.json").unwrap_err();
    assert_eq!(error.path(), Some("models[1]"), "{error}");
}

#[test]
fn a_missing_file_is_an_io_error() {
    let error = load(Path::new("no/such/timeline.json")).unwrap_err();
    assert!(matches!(error, TimelineError::Io { .. }));
    assert!(
        error
            .to_string()
            .starts_with("cannot read no/such/timeline.json: ")
    );
}

#[test]
fn a_shininess_every_model_cannot_use_is_fine_for_the_models_that_can() {
    // c3 = 0.9 has no β, but Lambert and Torrance-Sparrow with D3 need none.
    let json = r#"{"name": "dull", "frames": 1, "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}],
        "models": ["lambert", "torrance-sparrow"],
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"c3": 0.9}}]}"#;
    assert!(parse(json, "dull.json").is_ok());
}

// ---- the format's documentation ------------------------------------------

fn read(relative: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)).unwrap()
}

/// docs/timeline.md holds the format between these markers, generated from
/// the module doc of src/scene/raw.rs.
const BEGIN: &str = "<!-- timeline-format:begin (generated from the module doc of src/scene/raw.rs by \
                     tests/timeline.rs; to regenerate: HILIGHT_WRITE_DOCS=1 cargo test --release --test timeline) -->\n";
const END: &str = "<!-- timeline-format:end -->";

/// docs/timeline.md's timeline-format section: between its markers.
fn documented_timeline_section() -> String {
    let doc = read("docs/timeline.md");
    let begin = doc
        .find(BEGIN)
        .expect("docs/timeline.md lacks its begin marker")
        + BEGIN.len();
    let end = doc
        .find(END)
        .expect("docs/timeline.md lacks its end marker");
    doc[begin..end].to_string()
}

/// The format section of src/scene/raw.rs's module doc, with its headings
/// nested one level deeper (outside code), as docs/timeline.md holds it.
fn raw_module_timeline_section() -> String {
    let source = read("src/scene/raw.rs");
    let doc: Vec<String> = source
        .lines()
        .map_while(|line| line.strip_prefix("//!"))
        .map(|line| line.strip_prefix(' ').unwrap_or(line).to_string())
        .collect();
    let doc = doc.join("\n");
    let format = &doc[doc.find("# The timeline format").unwrap()..];
    let mut fence = false;
    let nested: Vec<String> = format
        .lines()
        .map(|line| {
            fence ^= line.starts_with("```");
            let heading = !fence && line.starts_with('#');
            if heading {
                format!("#{line}")
            } else {
                line.to_string()
            }
        })
        .collect();
    format!("{}\n", nested.join("\n").trim_end())
}

#[test]
fn docs_timeline_md_documents_the_format_of_the_raw_module() {
    let expected = raw_module_timeline_section();
    if std::env::var_os("HILIGHT_WRITE_DOCS").is_some() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/timeline.md");
        let doc = read("docs/timeline.md");
        let begin = doc.find(BEGIN).unwrap() + BEGIN.len();
        let end = doc.find(END).unwrap();
        let regenerated = format!("{}{expected}{}", &doc[..begin], &doc[end..]);
        std::fs::write(&path, regenerated).unwrap();
    }
    assert_eq!(
        documented_timeline_section(),
        expected,
        "docs/timeline.md differs from src/scene/raw.rs: regenerate it with \
         HILIGHT_WRITE_DOCS=1 cargo test --release --test timeline"
    );
}

#[test]
fn the_documentation_example_loads() {
    let doc = documented_timeline_section();
    let start = doc.find("```json\n").unwrap() + "```json\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let scene = parse(&doc[start..end], "docs/timeline.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.name, "orbit");
}

proptest::proptest! {
    #[test]
    fn every_interpolation_gives_a_unit_direction(
        az0 in -720.0f32..720.0, el0 in -90.0f32..90.0,
        az1 in -720.0f32..720.0, el1 in -90.0f32..90.0,
        frame in 0.0f32..30.0, which in 0usize..3,
    ) {
        let interpolation = [Interpolation::Linear, Interpolation::Smooth, Interpolation::Slerp][which];
        let t = track(&[(2.0, angles(az0, el0)), (20.0, angles(az1, el1))], interpolation);
        let b = basis();
        let direction = t.direction_at(frame, &b);
        proptest::prop_assert!((direction.length() - 1.0).abs() < 1e-5, "{direction}");
        let (azimuth, elevation) = t.angles_at(frame, &b);
        proptest::prop_assert!(azimuth > -PI - 1e-6 && azimuth <= PI + 1e-6);
        proptest::prop_assert!(elevation.abs() <= FRAC_PI_2 + 1e-6);
    }
}

/// A sphere lit along `direction`, seen by a camera with `up`, turned about
/// `axis` (JSON arrays).
fn oriented(direction: &str, up: &str, axis: &str) -> String {
    format!(
        r#"{{"name": "t", "frames": 1, "resolution": [8, 8],
        "camera": {{"eye": [0, 0, 5], "target": [0, 0, 0], "up": {up}}},
        "lights": [{{"keys": [{{"frame": 1, "direction": {direction}}}]}}],
        "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo",
                      "transform": {{"axis": {axis}, "angle": 30}}}}]}}"#
    )
}

#[test]
fn huge_and_tiny_vectors_are_directions_like_any_other() {
    // Fault injection: past about 1.8e19 the length overflowed and below
    // 1e-12 it was taken for zero, so these were refused as zero vectors.
    let unit = parse(&oriented("[1, 0, 1]", "[0, 1, 0]", "[0, 0, 1]"), "u.json").unwrap();
    for (direction, up, axis) in [
        ("[1e-25, 0, 1e-25]", "[0, 1e-30, 0]", "[0, 0, 1e-20]"),
        ("[3e30, 0, 3e30]", "[0, 2e25, 0]", "[0, 0, 1e38]"),
        ("[1e-44, 0, 1e-44]", "[0, 1e-45, 0]", "[0, 0, 3e38]"),
    ] {
        let json = oriented(direction, up, axis);
        let scene = parse(&json, "v.json").unwrap_or_else(|e| panic!("{direction}: {e}"));
        let (basis, expected) = (scene.camera.basis(), unit.camera.basis());
        for (got, want) in [
            (basis.forward, expected.forward),
            (basis.right, expected.right),
            (basis.up, expected.up),
            (
                scene.lights[0].track.direction_at(1.0, &basis),
                unit.lights[0].track.direction_at(1.0, &expected),
            ),
        ] {
            assert!(
                got.is_finite() && (got - want).length() < 1e-6,
                "{direction}: {got} {want}"
            );
        }
        assert_eq!(
            format!("{:.5?}", scene.objects[0].shape),
            format!("{:.5?}", unit.objects[0].shape),
            "{axis}"
        );
    }
    // Zero is still refused, named by its key.
    let zero = parse(&oriented("[0, 0, 0]", "[0, 1, 0]", "[0, 0, 1]"), "z.json").unwrap_err();
    let found = paths_and_messages(&zero);
    assert_eq!(found.len(), 1, "{zero}");
    assert_eq!(found[0].0, "lights[0].keys[0].direction");
    assert!(found[0].1.contains("non-zero"), "{zero}");
}

#[test]
fn a_scale_of_the_wrong_type_says_what_it_takes() {
    // It said "data did not match any variant of untagged enum RawScale".
    let json = oriented("[1, 0, 1]", "[0, 1, 0]", "[0, 0, 1]")
        .replace(r#""angle": 30"#, r#""angle": 30, "scale": "big""#);
    let error = parse(&json, "s.json").unwrap_err();
    let found = paths_and_messages(&error);
    assert_eq!(found.len(), 1, "{error}");
    assert_eq!(found[0].0, "objects[0].transform.scale");
    assert_eq!(found[0].1, "expected a number or [x, y, z]", "{error}");
    assert!(!error.to_string().contains("Raw"), "{error}");
}

#[test]
fn an_eye_too_close_or_too_far_for_f32_says_so() {
    let camera = |eye: &str, target: &str| {
        oriented("[1, 0, 1]", "[0, 1, 0]", "[0, 0, 1]").replace(
            r#""eye": [0, 0, 5], "target": [0, 0, 0]"#,
            &format!(r#""eye": {eye}, "target": {target}"#),
        )
    };
    // 5 apart at 10⁸ from the origin, where f32's step is 8: it said
    // "`eye` equals `target`".
    let near = parse(&camera("[1e8, 0, 5]", "[1e8, 0, 0]"), "n.json").unwrap_err();
    let found = paths_and_messages(&near);
    assert_eq!(found[0].0, "camera.eye", "{near}");
    assert!(found[0].1.contains("below f32's precision"), "{near}");
    // Their difference overflowed to infinity and passed: a NaN basis.
    let far = parse(&camera("[0, 0, 3e38]", "[0, 0, -3e38]"), "f.json").unwrap_err();
    let found = paths_and_messages(&far);
    assert_eq!(found[0].0, "camera.eye", "{far}");
    assert!(found[0].1.contains("overflows"), "{far}");
    // 10¹⁹ away, whose square overflows, is a view like any other.
    let scene = parse(&camera("[0, 0, 1e19]", "[0, 0, 0]"), "ok.json").unwrap();
    assert_eq!(scene.camera.basis().forward, -Vec3::Z);
}
