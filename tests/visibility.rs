//! The trace-once cache (issue 14): frames shaded from a visibility traced
//! once per sequence are the frames traced every time, to the bit, on every
//! shipped sequence and each of its variants; and the plan caches only
//! where it may.

use hilight::film::Framebuffers;
use hilight::plan::{PerFrame, SequencePlan, Visibility};
use hilight::scene::{self, Sampling, Scene};
use hilight::trace::Renderer;
use hilight::trace::build;

/// Every value of a frame, as bits (so that -0 and 0 differ).
fn bits(film: &Framebuffers) -> (Vec<[u32; 3]>, Vec<u32>) {
    let color = film.color.iter().map(|c| c.to_array().map(f32::to_bits));
    (
        color.collect(),
        film.alpha.iter().map(|a| a.to_bits()).collect(),
    )
}

/// `scene` at a quarter of its size (at least 24 pixels a side, and a width
/// that leaves a partial packet).
fn small(scene: &Scene) -> Scene {
    Scene {
        width: (scene.width / 4).max(24) + 3,
        height: (scene.height / 4).max(24),
        ..scene.clone()
    }
}

/// The first, middle and last frames of `scene` cached and traced every
/// frame give the same bits.
fn assert_cached_equals_traced(scene: &Scene, name: &str) {
    let plan = SequencePlan::new(scene).unwrap();
    assert!(
        matches!(plan.visibility, Visibility::Cached { .. }),
        "{name}: {:?}",
        plan.visibility
    );
    let built = build(scene).unwrap_or_else(|e| panic!("{name}: {e}"));
    let cached = Renderer::new(scene, &built, plan.clone());
    let traced = Renderer::new(scene, &built, plan.traced_per_frame());
    // One set of buffers over the frames, as a sequence reuses them.
    let mut film = Framebuffers::for_renderer(&cached);
    for frame in [1, scene.frames.div_ceil(2), scene.frames] {
        film.render(&cached, &cached.plan().frame(scene, frame));
        let expected = Framebuffers::rendered(&traced, &traced.plan().frame(scene, frame));
        assert!(
            film.alpha.iter().any(|&a| a > 0.0),
            "{name}: an empty frame"
        );
        let (color, coverage) = bits(&film);
        let (expected_color, expected_coverage) = bits(&expected);
        assert!(
            coverage == expected_coverage,
            "{name}: frame {frame}: coverage differs"
        );
        let differing = (color.iter().zip(&expected_color))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "{name}: frame {frame}: {differing} pixels differ"
        );
    }
}

#[test]
fn cached_frames_are_the_traced_frames_on_every_shipped_sequence() {
    let mut checked = 0;
    for entry in std::fs::read_dir("sequences").unwrap() {
        let path = entry.unwrap().path();
        let scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = path.display().to_string();
        assert_cached_equals_traced(&small(&scene), &name);
        for variant in &scene.variants {
            let name = format!("{name}, variant {}", variant.name);
            assert_cached_equals_traced(&small(&variant.scene), &name);
        }
        checked += 1;
    }
    assert!(checked >= 9, "{checked} sequences");
}

/// The general kernel, shadows, a texture, a point light and several
/// samples: what the shipped sphere sequences do not all reach.
#[test]
fn cached_frames_are_the_traced_frames_with_shadows_textures_and_samples() {
    let json = r#"{
        "name": "cache", "frames": 3, "resolution": [29, 17], "samples": 5, "seed": 9,
        "camera": {"type": "perspective", "eye": [0, 1, 6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40},
        "objects": [
          {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"},
          {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "mgo"}
        ],
        "lights": [
          {"type": "point", "distance": 8, "keys": [{"frame": 1, "azimuth": -60, "elevation": 30}, {"frame": 3, "azimuth": 60, "elevation": 50}]},
          {"type": "directional", "intensity": 0.4, "keys": [{"frame": 1, "azimuth": 170, "elevation": 5}]}
        ],
        "models": ["lambert", "phong", "torrance-sparrow"],
        "output": {"dir": "out/cache", "exr": "half", "png": false}
    }"#;
    let scene = scene::parse(json, "cache.json").unwrap_or_else(|e| panic!("{e}"));
    assert!(SequencePlan::new(&scene).unwrap().shadows.is_some());
    assert_cached_equals_traced(&scene, "cache.json");
}

/// An adaptive render in the general kernel keeps each refined pixel's
/// hits as the first frame that refines it traces them: frames shaded from
/// them, in any order and again, are the frames traced every time.
#[test]
fn kept_refined_samples_give_the_traced_frames_in_any_order() {
    let json = r#"{
        "name": "kept", "frames": 5, "resolution": [43, 31],
        "camera": {"type": "orthographic", "eye": [0, 3, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2.6},
        "objects": [
          {"type": "torus", "center": [0, 0, 0], "axis": [0, 1, 0], "major_radius": 0.8, "minor_radius": 0.35, "material": "aluminum"}
        ],
        "lights": [
          {"type": "directional", "keys": [{"frame": 1, "azimuth": -70, "elevation": 20}, {"frame": 5, "azimuth": 80, "elevation": 40}]}
        ],
        "models": ["lambert", "blinn-phong", "torrance-sparrow"],
        "output": {"dir": "out/kept", "exr": "half", "png": false}
    }"#;
    let scene = scene::parse(json, "kept.json").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.samples, Sampling::Adaptive);
    let plan = SequencePlan::new(&scene).unwrap();
    assert!(plan.shadows.is_some(), "a torus shadows itself");
    assert!(
        (plan.explain().iter()).any(|line| line.contains("each refined pixel's samples are kept")),
        "{:?}",
        plan.explain()
    );
    let built = build(&scene).unwrap();
    let cached = Renderer::new(&scene, &built, plan.clone());
    let traced = Renderer::new(&scene, &built, plan.traced_per_frame());
    let mut kept = Vec::new();
    for frame in [3, 1, 5, 3, 2] {
        let film = Framebuffers::rendered(&cached, &cached.plan().frame(&scene, frame));
        let expected = Framebuffers::rendered(&traced, &traced.plan().frame(&scene, frame));
        assert!(bits(&film) == bits(&expected), "frame {frame} differs");
        kept.push(cached.refined_pixels_kept());
    }
    assert_eq!(
        traced.refined_pixels_kept(),
        0,
        "the uncached path keeps none"
    );
    // The first frame keeps every pixel it refines; the next keep those the
    // earlier did not refine (frame 1, with the light elsewhere, some), and
    // frame 3 again keeps none.
    assert!(kept[0] > 0 && kept[0] < kept[1], "{kept:?}");
    assert!(kept.windows(2).all(|k| k[0] <= k[1]), "{kept:?}");
    assert_eq!(kept[3], kept[2], "{kept:?}");
    // Each pixel kept was traced once, where every frame that refined it
    // would have traced it again.
    assert!(
        2 * kept[4] < cached.refined_pixels(),
        "refined {} over the frames, {kept:?} kept",
        cached.refined_pixels()
    );
}

#[test]
fn the_plan_traces_every_frame_where_samples_move_or_the_cache_is_too_large() {
    let orbit = scene::load("sequences/bench-orbit.json".as_ref()).unwrap();
    let plan = SequencePlan::new(&orbit).unwrap();
    // 512² in 8-pixel packets of 100 bytes.
    assert_eq!(
        plan.visibility,
        Visibility::Cached {
            bytes: 512 * 64 * 100
        }
    );
    assert!(
        (plan.explain().iter()).any(|line| line.starts_with("visibility: traced once")),
        "{:?}",
        plan.explain()
    );
    // Adaptive, it keeps the silhouette ring's refined samples too: 2 + 5
    // packets for each of at most 8r + 4 pixels, r = 512 / 2.2 pixels.
    let adaptive = Scene {
        samples: Sampling::Adaptive,
        ..orbit.clone()
    };
    assert_eq!(
        SequencePlan::new(&adaptive).unwrap().visibility,
        Visibility::Cached {
            bytes: (512 * 64 + 1865 * 7) * 100
        }
    );
    let moving = Scene {
        samples: Sampling::Stratified(4),
        seed_per_frame: true,
        ..orbit.clone()
    };
    let plan = SequencePlan::new(&moving).unwrap();
    assert_eq!(
        plan.visibility,
        Visibility::PerFrame(PerFrame::MovingSamples)
    );
    assert!((plan.explain().iter()).any(|line| line.contains("seed_per_frame")));
    // 2048² at 16 samples: 1.6 GB in the packet kernel's cache, 3.2 GB in the general one's.
    let large = Scene {
        width: 2048,
        height: 2048,
        samples: Sampling::Stratified(16),
        ..orbit
    };
    for plan in [
        SequencePlan::new(&large).unwrap(),
        SequencePlan::general(&large).unwrap(),
    ] {
        let Visibility::PerFrame(PerFrame::OverBudget { bytes }) = plan.visibility else {
            panic!("{:?}", plan.visibility)
        };
        assert!(bytes > hilight::plan::VISIBILITY_BUDGET_BYTES);
        assert!((plan.explain().iter()).any(|line| line.contains("over the 256 MiB budget")));
    }
}
