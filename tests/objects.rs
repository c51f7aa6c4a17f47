//! The paper's objects end to end: the teapot's silhouette has no holes,
//! meshes and transforms load from a timeline and round-trip, and textured
//! shininess renders without NaN or black dots.

use hilight::film::Framebuffers;
use hilight::plan::SequencePlan;
use hilight::scene::{self, Scene};
use hilight::trace::Renderer;
use hilight::trace::build;
use std::io::Write;

fn timeline(objects: &str, resolution: u32) -> String {
    format!(
        r#"{{"name": "objects", "frames": 2, "resolution": [{resolution}, {resolution}], "samples": 1,
  "camera": {{"type": "orthographic", "eye": [0, 2.5, 5], "target": [0, 0, 0], "height": 4.4}},
  "objects": [{objects}],
  "lights": [{{"keys": [{{"frame": 1, "azimuth": 30, "elevation": 30}}]}}],
  "models": ["lambert", "torrance-sparrow"], "output": {{"png": true, "exr": false}}}}"#
    )
}

const TEAPOT: &str = r#"{"type": "bezier", "builtin": "teapot",
  "transform": {"rotate": [-90, 0, 0], "scale": 0.6, "translate": [-0.16, -1.15, 0]},
  "material": "aluminum"}"#;

fn render(scene: &Scene) -> (Vec<f32>, Vec<glam::Vec3>) {
    let plan = SequencePlan::new(scene).unwrap();
    let renderer = Renderer::new(scene, &build(scene).unwrap(), plan);
    let frame = renderer.plan().frame(scene, 1);
    let film = Framebuffers::rendered(&renderer, &frame);
    (film.alpha, film.color)
}

/// Background regions not connected to the image's border (4-connected),
/// by size: pinholes and closed cracks inside the object's mask.
fn enclosed_regions(mask: &[bool], side: usize) -> Vec<usize> {
    let mut label = vec![usize::MAX; mask.len()];
    let mut sizes = Vec::new();
    for start in 0..mask.len() {
        if mask[start] || label[start] != usize::MAX {
            continue;
        }
        let (mut stack, mut size, mut touches_border) = (vec![start], 0, false);
        label[start] = sizes.len();
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % side, i / side);
            touches_border |= x == 0 || y == 0 || x == side - 1 || y == side - 1;
            let neighbours = [
                (x > 0, i.wrapping_sub(1)),
                (x + 1 < side, i + 1),
                (y > 0, i.wrapping_sub(side)),
                (y + 1 < side, i + side),
            ];
            for (ok, j) in neighbours {
                if ok && !mask[j] && label[j] == usize::MAX {
                    label[j] = sizes.len();
                    stack.push(j);
                }
            }
        }
        sizes.push(if touches_border { 0 } else { size });
    }
    sizes.into_iter().filter(|&s| s > 0).collect()
}

#[test]
fn the_teapot_silhouette_has_no_holes_and_no_nan() {
    // 200² pixels, one sample each: a crack at a patch seam would let pixel
    // centres through, as background pixels enclosed by the teapot.
    let side = 200;
    let scene = scene::parse(&timeline(TEAPOT, side as u32), "teapot.json").unwrap();
    let (alpha, color) = render(&scene);
    let mask: Vec<bool> = alpha.iter().map(|&a| a > 0.0).collect();
    let covered = mask.iter().filter(|&&m| m).count();
    assert!(
        covered > side * side / 5,
        "the teapot covers only {covered} pixels"
    );
    // The handle's opening is the one large enclosed region; anything
    // small would be a pinhole or a crack at a patch seam.
    let mut regions = enclosed_regions(&mask, side);
    regions.sort_unstable();
    assert!(
        regions.last().is_some_and(|&s| s > 200),
        "the handle's opening is missing: {regions:?}"
    );
    assert_eq!(
        regions.len(),
        1,
        "holes inside the teapot (pixels per region): {regions:?}"
    );
    assert!(color.iter().all(|c| c.is_finite()));
}

#[test]
fn a_mesh_with_a_transform_loads_renders_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("quad.obj");
    let mut file = std::fs::File::create(&obj).unwrap();
    file.write_all(b"v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n").unwrap();
    let object = format!(
        r#"{{"type": "mesh", "file": "{}", "transform": {{"axis": [1, 0, 0], "angle": -30, "scale": [1.5, 1, 1]}},
           "material": {{"preset": "mgo", "roughness_texture": {{"pattern": "checker", "scale": 4}}}}}}"#,
        obj.display()
    );
    let scene = scene::parse(&timeline(&object, 64), "mesh.json").unwrap();
    let text = serde_json::to_string(&scene.resolved_json()).unwrap();
    assert_eq!(
        scene::parse(&text, "resolved.json").unwrap(),
        scene,
        "{text}"
    );
    let (alpha, color) = render(&scene);
    assert!(alpha.iter().filter(|&&a| a > 0.0).count() > 500);
    assert!(color.iter().all(|c| c.is_finite()));
}

#[test]
fn a_zero_minimum_shininess_texture_renders_without_nan_or_black_dots() {
    // c3 = 1e-4 (the least allowed) with a texture that is 0 on half the squares.
    let sphere = r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1,
        "material": {"preset": "aluminum", "c3": 0.0001, "roughness_texture": {"pattern": "checker", "scale": 8}}}"#;
    let scene = scene::parse(&timeline(sphere, 64), "c3.json").unwrap();
    let (alpha, color) = render(&scene);
    for (pixel, a) in alpha.iter().enumerate() {
        let (lambert, torrance_sparrow) = (color[2 * pixel], color[2 * pixel + 1]);
        assert!(
            torrance_sparrow.is_finite(),
            "pixel {pixel}: {torrance_sparrow}"
        );
        // The same diffuse part plus a specular part ≥ 0: a NaN turned to 0,
        // or a negative D, would be a black dot darker than Lambert.
        if *a == 1.0 {
            assert!(torrance_sparrow.x >= lambert.x - 1e-6, "pixel {pixel}");
        }
    }
}

#[test]
fn bad_object_keys_name_their_path() {
    let cases = [
        (
            r#"{"type": "mesh", "material": "mgo"}"#,
            "objects[0].file",
            "needs `file`",
        ),
        (
            r#"{"type": "mesh", "file": "/no/such.obj", "material": "mgo"}"#,
            "objects[0].file",
            "cannot read",
        ),
        (
            r#"{"type": "bezier", "builtin": "kettle", "material": "mgo"}"#,
            "objects[0].builtin",
            "kettle",
        ),
        (
            r#"{"type": "bezier", "material": "mgo"}"#,
            "objects[0]",
            "`builtin`",
        ),
        (
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "transform": {"scale": [1, 2, 1]}, "material": "mgo"}"#,
            "objects[0].transform.scale",
            "same scale",
        ),
        (
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "transform": {"rotate": [1, 0, 0], "axis": [0, 1, 0], "angle": 3}, "material": "mgo"}"#,
            "objects[0].transform.axis",
            "not both",
        ),
        // A transform that carries a quadric past the 32-bit floats (the
        // orthographic sphere's kernel panicked on its NaN centre).
        (
            r#"{"type": "sphere", "center": [0, 3e38, 0], "radius": 1, "transform": {"translate": [0, 3e38, 0]}, "material": "mgo"}"#,
            "objects[0].transform",
            "32-bit",
        ),
        (
            r#"{"type": "sphere", "center": [3e37, 0, 0], "radius": 1, "transform": {"scale": 100}, "material": "mgo"}"#,
            "objects[0].transform",
            "32-bit",
        ),
        (
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1e-30, "transform": {"scale": 1e-20}, "material": "mgo"}"#,
            "objects[0].transform",
            "32-bit",
        ),
        (
            r#"{"type": "torus", "center": [0, 0, 0], "axis": [0, 1, 0], "major_radius": 3e38, "minor_radius": 1, "transform": {"scale": 2}, "material": "mgo"}"#,
            "objects[0].transform",
            "32-bit",
        ),
        (
            r#"{"type": "plane", "point": [0, -3e38, 0], "normal": [0, 1, 0], "transform": {"translate": [0, -3e38, 0]}, "material": "mgo"}"#,
            "objects[0].transform",
            "32-bit",
        ),
        (
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"roughness_texture": {"pattern": "plaid"}}}"#,
            "objects[0].material.roughness_texture.pattern",
            "plaid",
        ),
        (
            r#"{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"roughness_texture": {"pattern": "image"}}}"#,
            "objects[0].material.roughness_texture.file",
            "needs `file`",
        ),
    ];
    for (object, path, message) in cases {
        // Keys are checked when the timeline is read; the files it names
        // when the geometry is built, before anything renders.
        let error = match scene::parse(&timeline(object, 8), "bad.json") {
            Err(error) => error.to_string(),
            Ok(scene) => build(&scene).unwrap_err().to_string(),
        };
        assert!(
            error.contains(path) && error.contains(message),
            "{object}\n→ {error}"
        );
    }
}

#[test]
fn an_image_file_drives_the_shininess() {
    // A 2×2 checker PNG: black and white texels, read as t = 0 and t = 1.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("checker.png");
    image::GrayImage::from_raw(2, 2, vec![0, 255, 255, 0])
        .unwrap()
        .save(&png)
        .unwrap();
    let sphere = format!(
        r#"{{"type": "sphere", "center": [0, 0, 0], "radius": 1,
            "material": {{"preset": "aluminum", "roughness_texture": {{"pattern": "image", "file": "{}"}}}}}}"#,
        png.display()
    );
    let scene = scene::parse(&timeline(&sphere, 48), "image.json").unwrap();
    let geometry = build(&scene).unwrap();
    let texture = geometry.texture(0).unwrap();
    let centres = [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)];
    let texels: Vec<f32> = centres
        .iter()
        .map(|&(u, v)| texture.value(glam::Vec2::new(u, v)))
        .collect();
    assert!(texels.iter().all(|&t| t == 0.0 || t == 1.0), "{texels:?}");
    assert_eq!(
        texels.iter().filter(|&&t| t == 1.0).count(),
        2,
        "{texels:?}"
    );
    // Bilinear between texel centres, and the render stays finite.
    let between = texture.value(glam::Vec2::new(0.5, 0.25));
    assert!((between - 0.5).abs() < 1e-6, "{between}");
    let (_, color) = render(&scene);
    assert!(color.iter().all(|c| c.is_finite()));
    // A file that is not there is an error naming it and its key, when the
    // geometry is built.
    let missing = sphere.replace("checker.png", "missing.png");
    let scene = scene::parse(&timeline(&missing, 48), "image.json").unwrap();
    let error = build(&scene).unwrap_err().to_string();
    assert!(
        error.contains("missing.png")
            && error.contains("objects[0].material.roughness_texture.file"),
        "{error}"
    );
}

/// `verify` reads the timeline the manifest holds and never the files it
/// names, so it works from any working directory; it used to fail with exit
/// 2 ("cannot read tri.obj") away from the directory the mesh was found in.
#[test]
fn verify_of_a_mesh_render_works_from_another_directory() {
    let dir = tempfile::tempdir().unwrap();
    let mut obj = std::fs::File::create(dir.path().join("tri.obj")).unwrap();
    writeln!(obj, "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3").unwrap();
    let mesh = r#"{"type": "mesh", "file": "tri.obj", "material": "mgo"}"#;
    std::fs::write(dir.path().join("mesh.json"), timeline(mesh, 16)).unwrap();
    let hilight = env!("CARGO_BIN_EXE_hilight");
    let render = std::process::Command::new(hilight)
        .args(["render", "mesh.json", "--out"])
        .arg(dir.path().join("out"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        render.status.success(),
        "{}",
        String::from_utf8_lossy(&render.stderr)
    );
    let elsewhere = tempfile::tempdir().unwrap();
    let verify = std::process::Command::new(hilight)
        .arg("verify")
        .arg(dir.path().join("out"))
        .current_dir(elsewhere.path())
        .output()
        .unwrap();
    assert!(
        verify.status.success(),
        "{}",
        String::from_utf8_lossy(&verify.stderr)
    );
}

/// The files a timeline names are relative to the timeline's directory, as
/// in pbrt and Mitsuba, not to the working directory: `check` and `render`
/// of a timeline in another directory find its mesh and texture.
#[test]
fn files_are_found_next_to_the_timeline() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    let mut obj = std::fs::File::create(scenes.join("tri.obj")).unwrap();
    writeln!(obj, "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3").unwrap();
    image::GrayImage::from_raw(2, 2, vec![0, 255, 255, 0])
        .unwrap()
        .save(scenes.join("checker.png"))
        .unwrap();
    let objects = r#"{"type": "mesh", "file": "tri.obj", "material": "mgo"},
        {"type": "sphere", "center": [0, 0, -3], "radius": 1,
         "material": {"preset": "aluminum", "roughness_texture": {"pattern": "image", "file": "checker.png"}}}"#;
    std::fs::write(scenes.join("mesh.json"), timeline(objects, 16)).unwrap();
    let hilight = env!("CARGO_BIN_EXE_hilight");
    let elsewhere = tempfile::tempdir().unwrap();
    for command in ["check", "render"] {
        let mut run = std::process::Command::new(hilight);
        run.arg(command).arg(scenes.join("mesh.json"));
        if command == "render" {
            run.arg("--out").arg(dir.path().join("out"));
        }
        let output = run.current_dir(elsewhere.path()).output().unwrap();
        assert!(
            output.status.success(),
            "{command}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    // A file that is not there is named with the directory it was looked for in.
    std::fs::remove_file(scenes.join("tri.obj")).unwrap();
    let output = std::process::Command::new(hilight)
        .arg("check")
        .arg(scenes.join("mesh.json"))
        .current_dir(elsewhere.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("objects[0].file")
            && stderr.contains(&*scenes.join("tri.obj").to_string_lossy()),
        "{stderr}"
    );
}

/// A sphere over a plane, everything (camera included) scaled by `k`, then
/// moved `x` along the x axis.
fn sphere_over_plane(k: f64, x: f64) -> Scene {
    let json = format!(
        r#"{{"name": "scaled", "frames": 1, "resolution": [64, 64], "samples": 1,
  "camera": {{"type": "orthographic", "eye": [{x}, {e1}, {e2}], "target": [{x}, 0, 0], "height": {h}}},
  "objects": [{{"type": "sphere", "center": [{x}, 0, 0], "radius": {k}, "material": "mgo"}},
              {{"type": "plane", "point": [{x}, {p}, 0], "normal": [0, 1, 0], "material": "mgo"}}],
  "lights": [{{"keys": [{{"frame": 1, "azimuth": 30, "elevation": 50}}]}}],
  "models": ["lambert"], "output": {{"png": true, "exr": false}}}}"#,
        e1 = 2.5 * k,
        e2 = 5.0 * k,
        h = 4.4 * k,
        p = -1.2 * k,
    );
    scene::parse(&json, "scaled.json").unwrap()
}

/// Shadow rays started 1e-4 (or 1e-4 · |P| past 1) off the surface
/// whatever the scene's size: a scene a ten-thousandth of a unit across
/// lost most of its shadows, and one 10⁵ from the origin all its cast
/// shadows (they started 10 units off). Scaled down, or moved away, a
/// scene's frame is its frame at full size, at the origin, to within what
/// f32 resolves there.
#[test]
fn a_scene_scaled_down_or_moved_away_keeps_its_shadows() {
    let (_, full) = render(&sphere_over_plane(1.0, 0.0));
    let shadowed = |color: &[glam::Vec3]| color.iter().filter(|c| c.x < 0.06).count();
    // The plane under the sphere, lit by the ambient alone.
    assert!(shadowed(&full) > 100, "{} shadowed pixels", shadowed(&full));
    // 10⁵ from the origin, f32 resolves 0.008: the sphere's outline
    // moves by a pixel here and there (64 pixels span 4.4).
    for (k, x, share) in [
        (1e-2, 0.0, 0.005),
        (1e-4, 0.0, 0.005),
        (1e-6, 0.0, 0.005),
        (1.0, 1e5, 0.01),
    ] {
        let (_, small) = render(&sphere_over_plane(k, x));
        let differ = (full.iter().zip(&small))
            .filter(|(a, b)| (**a - **b).abs().max_element() > 0.01)
            .count();
        assert!(
            differ as f64 <= share * full.len() as f64,
            "scale {k}, at {x}: {differ} of {} pixels differ; {} shadowed, {} at full size",
            full.len(),
            shadowed(&small),
            shadowed(&full)
        );
    }
}

/// A unit sphere (alone, or with a torus before it or a plane under it:
/// `objects`), seen by an orthographic camera from `eye`, at `samples`.
fn seen_from(eye: [f64; 3], samples: &str, objects: &str) -> Scene {
    let json = format!(
        r#"{{"name": "far", "frames": 1, "resolution": [64, 64] {samples},
  "camera": {{"type": "orthographic", "eye": {eye:?}, "target": [0, 0, 0], "height": 2.5}},
  "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}} {objects}],
  "lights": [{{"keys": [{{"frame": 1, "azimuth": 60, "elevation": 20}}]}}],
  "models": ["lambert", "torrance-sparrow"], "output": {{"png": true, "exr": false}}}}"#
    );
    scene::parse(&json, "far.json").unwrap()
}

/// An orthographic camera's rays started at its eye: past about 10⁷ from
/// the target f32 could not place them a pixel apart (off by 0.026 at
/// 10¹⁵; at 10¹⁹ a flat half disc). Where the eye is, along its line of
/// sight, does not change what an orthographic camera sees.
#[test]
fn an_orthographic_eye_at_any_distance_sees_the_same_frame() {
    let torus = r#", {"type": "torus", "center": [0.5, 0.5, 1.2], "axis": [1, 0, 0],
        "major_radius": 0.4, "minor_radius": 0.1, "material": "mgo"}"#;
    let plane =
        r#", {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "mgo"}"#;
    for (samples, objects) in [
        ("", ""),
        (r#", "samples": 4"#, ""),
        ("", torus),
        ("", plane),
    ] {
        for direction in [[0.0, 0.0, 1.0], [0.3, 0.5, 0.8]] {
            let at = |d: f64| direction.map(|c| c * d);
            let (near_alpha, near) = render(&seen_from(at(5.0), samples, objects));
            for d in [1e4, 1e7, 1e15, 1e19, 1e30] {
                let (alpha, color) = render(&seen_from(at(d), samples, objects));
                let off = (color.iter().zip(&near))
                    .map(|(a, b)| (*a - *b).abs().max_element())
                    .chain(alpha.iter().zip(&near_alpha).map(|(a, b)| (a - b).abs()))
                    .fold(0.0, f32::max);
                assert!(
                    off < 1e-3,
                    "{samples:?} {objects:?} from {direction:?} at {d}: off by {off}"
                );
            }
        }
    }
}
