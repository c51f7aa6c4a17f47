//! Every specialised kernel gives the general kernel's pixels, to the bit,
//! on every shipped sequence (issue: "plan each scene down to what it requires").

use hilight::film::Framebuffers;
use hilight::plan::{Kernel, SequencePlan};
use hilight::scene;
use hilight::trace::Renderer;
use hilight::trace::build;

#[test]
fn specialised_kernels_match_the_general_one_on_every_sequence() {
    let mut specialised = 0;
    for entry in std::fs::read_dir("sequences").unwrap() {
        let path = entry.unwrap().path();
        let mut scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        // Adaptive sampling's exact silhouette coverage exists only in the
        // packet kernel, so there the kernels differ by design (tests/adaptive.rs
        // measures both against the reference); at one sample, the pass
        // adaptive sampling starts from, they must agree to the bit.
        if scene.samples == scene::Sampling::Adaptive {
            scene.samples = scene::Sampling::Stratified(1);
        }
        let plan = SequencePlan::new(&scene).unwrap();
        if plan.kernel == Kernel::General {
            continue;
        }
        specialised += 1;
        let fast = Renderer::new(&scene, &build(&scene).unwrap(), plan);
        let general = Renderer::new(
            &scene,
            &build(&scene).unwrap(),
            SequencePlan::general(&scene).unwrap(),
        );
        for frame in [1, scene.frames.div_ceil(2), scene.frames] {
            let a = Framebuffers::rendered(&fast, &fast.plan().frame(&scene, frame));
            let b = Framebuffers::rendered(&general, &general.plan().frame(&scene, frame));
            assert_eq!(
                a.alpha,
                b.alpha,
                "{}: coverage, frame {frame}",
                path.display()
            );
            // The packet kernel repeats the general kernel's arithmetic lane
            // by lane, so its pixels are the same to the bit (the issue asks
            // for 1e-6 relative).
            let differing = (a.color.iter().zip(&b.color))
                .filter(|(x, y)| x != y)
                .count();
            assert_eq!(
                differing,
                0,
                "{}: frame {frame}: {differing} pixel values differ",
                path.display()
            );
        }
    }
    assert!(
        specialised >= 4,
        "the sphere sequences get the specialised kernel"
    );
}

/// The packet kernel at what the shipped sequences do not reach: a width
/// that leaves a partial packet, 5 samples, two lights (one grazing, one
/// behind), very shiny and very dull facets, D1, D2 and Schlick.
#[test]
fn packets_match_the_general_kernel_at_the_edges() {
    for material in [
        r#""aluminum""#,
        r#"{"preset": "mgo", "c3": 0.001}"#,
        r#"{"preset": "mgo", "c3": 0.7}"#,
    ] {
        let json = format!(
            r#"{{
            "name": "edges", "frames": 2, "resolution": [37, 11], "samples": 5,
            "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2.05}},
            "objects": [{{"type": "sphere", "center": [0.1, 0, 0], "radius": 1, "material": {material}}}],
            "lights": [
              {{"type": "directional", "keys": [{{"frame": 1, "azimuth": 89.9, "elevation": 0}}, {{"frame": 2, "azimuth": 60, "elevation": 5}}]}},
              {{"type": "directional", "intensity": 0.5, "keys": [{{"frame": 1, "azimuth": 180, "elevation": 1}}]}}
            ],
            "models": ["lambert", "phong", "blinn-phong", "torrance-sparrow",
                       {{"model": "torrance-sparrow", "distribution": "d1", "fresnel": "schlick"}},
                       {{"model": "torrance-sparrow", "distribution": "d2"}}],
            "output": {{"dir": "out/edges", "exr": "half", "png": false}}
        }}"#
        );
        let scene = scene::parse(&json, "edges.json").unwrap_or_else(|e| panic!("{e}"));
        let plan = SequencePlan::new(&scene).unwrap();
        assert_ne!(plan.kernel, Kernel::General, "{material}");
        let fast = Renderer::new(&scene, &build(&scene).unwrap(), plan);
        let general = Renderer::new(
            &scene,
            &build(&scene).unwrap(),
            SequencePlan::general(&scene).unwrap(),
        );
        for frame in 1..=2 {
            let a = Framebuffers::rendered(&fast, &fast.plan().frame(&scene, frame));
            let b = Framebuffers::rendered(&general, &general.plan().frame(&scene, frame));
            assert_eq!(a.alpha, b.alpha, "{material}: coverage, frame {frame}");
            assert!(
                a.alpha.iter().any(|&c| c > 0.0 && c < 1.0),
                "partly covered pixels"
            );
            assert_eq!(a.color, b.color, "{material}: frame {frame}");
            assert!(a.color.iter().all(|c| c.is_finite()));
        }
    }
}

/// A scene's plan computes the lobe terms of its models and no others, and
/// each model's pixels are the same to the bit whatever models share the
/// render (the terms computed once for all of them are each model's own),
/// in the packet kernel and the general one, with and without the footprint
/// filter.
#[test]
fn each_model_renders_the_same_bits_whatever_models_share_its_terms() {
    use hilight::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec, TermsUsed};
    let spec = |label: &str| ModelSpec::from_label(label, Distribution::D3, FresnelKind::Exact);
    let all: Vec<ModelSpec> = [
        "lambert",
        "phong",
        "blinn-phong",
        "torrance-sparrow",
        "torrance-sparrow-d1",
        "torrance-sparrow-d2-schlick",
    ]
    .map(|label| spec(label).unwrap())
    .to_vec();
    let mut scene = scene::load(std::path::Path::new("sequences/bench-orbit.json")).unwrap();
    (scene.width, scene.height) = (96, 96);
    for filter in [
        scene::SpecularFilter::None,
        scene::SpecularFilter::Footprint,
    ] {
        scene.specular_filter = filter;
        for general in [false, true] {
            let render = |models: &[ModelSpec]| {
                let scene = scene::Scene {
                    models: models.to_vec(),
                    ..scene.clone()
                };
                let plan = match general {
                    false => SequencePlan::new(&scene).unwrap(),
                    true => SequencePlan::general(&scene).unwrap(),
                };
                let terms = plan.terms.clone();
                let lines = plan.explain();
                let renderer = Renderer::new(&scene, &build(&scene).unwrap(), plan);
                let frame = Framebuffers::rendered(&renderer, &renderer.plan().frame(&scene, 7));
                (frame, terms, lines)
            };
            let (together, terms, _) = render(&all);
            assert_eq!(
                terms[0].names(),
                ["ln cos α", "ln R·E", "α", "G/(N·E)"],
                "every term, for the six models"
            );
            for (m, model) in all.iter().enumerate() {
                let (alone, terms, lines) = render(std::slice::from_ref(model));
                assert_eq!(
                    terms,
                    [TermsUsed::of([&model
                        .lobe(&scene.objects[0].material)
                        .unwrap()])]
                );
                if model.kind == ModelKind::Lambert {
                    let line = "lobe terms: none (no model has a specular lobe)";
                    assert!(lines.iter().any(|l| l == line), "{lines:?}");
                }
                let differing = (alone.color.iter())
                    .zip(together.color.iter().skip(m).step_by(all.len()))
                    .filter(|(a, b)| {
                        a.to_array().map(f32::to_bits) != b.to_array().map(f32::to_bits)
                    })
                    .count();
                assert_eq!(differing, 0, "{model} ({filter:?}, general {general})");
                assert!(alone.color.iter().all(|v| v.is_finite()));
            }
        }
    }
}
