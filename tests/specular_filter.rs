//! `specular_filter: "footprint"` (docs/sampling.md): the timeline key, the
//! two kernels' agreement with it on, the identity where the normal does not
//! vary, no NaN or Inf at the grazing rim, and what it buys on a highlight
//! narrower than a pixel.

mod common;

use common::{run, stderr};
use hilight::film::Framebuffers;
use hilight::plan::{Kernel, SequencePlan};
use hilight::scene::{self, Scene, SpecularFilter};
use hilight::trace::{Renderer, build};

/// A sphere timeline with `extra` top-level keys and `material`.
fn sphere(extra: &str, material: &str, light: &str) -> String {
    format!(
        r#"{{"name": "filter", "frames": 1, "resolution": [48, 40], {extra}
        "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.2}},
        "objects": [{{"type": "sphere", "center": [0.05, 0, 0], "radius": 1, "material": {material}}}],
        "lights": [{{"type": "directional", "keys": [{{"frame": 1, {light}}}]}}],
        "models": ["lambert", "phong", "blinn-phong", "torrance-sparrow",
                   {{"model": "torrance-sparrow", "distribution": "d1"}},
                   {{"model": "torrance-sparrow", "distribution": "d2", "fresnel": "schlick"}}],
        "output": {{"dir": "out/filter", "png": false}}}}"#
    )
}

fn render(scene: &Scene, plan: SequencePlan) -> Framebuffers {
    let renderer = Renderer::new(scene, &build(scene).unwrap(), plan);
    Framebuffers::rendered(&renderer, &renderer.plan().frame(scene, 1))
}

#[test]
fn a_bad_filter_name_exits_2_naming_the_key() {
    let json = sphere(
        r#""specular_filter": "gaussian","#,
        r#""mgo""#,
        r#""azimuth": 30"#,
    );
    let error = scene::parse(&json, "filter.json").unwrap_err().to_string();
    assert!(error.contains("specular_filter"), "{error}");
    assert!(error.contains("none, footprint"), "{error}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("filter.json");
    std::fs::write(&file, &json).unwrap();
    let out = run(&["check", common::path(&file)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("specular_filter"), "{}", stderr(&out));
    for bad in [r#""specular_filter": 1,"#, r#""specular_filter": null,"#] {
        let json = sphere(bad, r#""mgo""#, r#""azimuth": 30"#);
        let error = scene::parse(&json, "filter.json").unwrap_err().to_string();
        assert!(error.contains("specular_filter"), "{bad}: {error}");
    }
}

#[test]
fn the_filter_is_off_by_default_and_explained_when_on() {
    let off = scene::parse(&sphere("", r#""mgo""#, r#""azimuth": 30"#), "f.json").unwrap();
    assert_eq!(off.specular_filter, SpecularFilter::None);
    let json = sphere(
        r#""specular_filter": "footprint","#,
        r#""mgo""#,
        r#""azimuth": 30"#,
    );
    let on = scene::parse(&json, "f.json").unwrap();
    assert_eq!(on.specular_filter, SpecularFilter::Footprint);
    let lines = SequencePlan::new(&on).unwrap().explain();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("specular filter: footprint")),
        "{lines:?}"
    );
    let lines = SequencePlan::new(&off).unwrap().explain();
    assert!(
        lines.iter().any(|l| l == "specular filter: none"),
        "{lines:?}"
    );
}

/// The packet kernel and the general one, at 1, 3 and adaptive samples,
/// with the filter on: the same pixels to the bit (and none NaN or Inf),
/// the light grazing (the rim, where the footprint's derivatives blow up).
#[test]
fn both_kernels_filter_to_the_same_bits() {
    for material in [
        r#""aluminum""#,
        r#"{"preset": "mgo", "c3": 0.01}"#,
        r#"{"preset": "mgo", "c1": 4000}"#,
    ] {
        for samples in ["1", "3"] {
            let extra = format!(r#""specular_filter": "footprint", "samples": {samples},"#);
            let json = sphere(&extra, material, r#""azimuth": 165, "elevation": 3"#);
            let scene = scene::parse(&json, "f.json").unwrap_or_else(|e| panic!("{e}"));
            let plan = SequencePlan::new(&scene).unwrap();
            assert!(matches!(plan.kernel, Kernel::OrthographicSphere { .. }));
            let fast = render(&scene, plan);
            let general = render(&scene, SequencePlan::general(&scene).unwrap());
            assert_eq!(fast.alpha, general.alpha, "{material} {samples}");
            assert_eq!(fast.color, general.color, "{material} {samples}");
            assert!(fast.color.iter().all(|c| c.is_finite()), "{material}");
            let unfiltered = Scene {
                specular_filter: SpecularFilter::None,
                ..scene.clone()
            };
            let plain = render(&unfiltered, SequencePlan::new(&unfiltered).unwrap());
            assert_ne!(plain.color, fast.color, "the filter changes the rim");
        }
    }
}

/// Adaptive sampling with the filter: every value finite in both kernels
/// (whose silhouettes differ by design: the packet kernel's coverage is
/// exact), and the general kernel's refined pixels filtered over their
/// 16 cells.
#[test]
fn adaptive_sampling_and_the_filter_combine() {
    let extra = r#""specular_filter": "footprint", "samples": "adaptive","#;
    let json = sphere(
        extra,
        r#"{"preset": "mgo", "c1": 4000}"#,
        r#""azimuth": 160"#,
    );
    let scene = scene::parse(&json, "f.json").unwrap();
    for plan in [SequencePlan::new(&scene), SequencePlan::general(&scene)] {
        let film = render(&scene, plan.unwrap());
        assert!(film.color.iter().all(|c| c.is_finite()));
    }
}

/// A plane's normal does not vary: with the filter on, the frame is the
/// unfiltered one to the bit, in every model (the widening's identity at
/// σ² = 0), under a perspective camera too.
#[test]
fn a_plane_is_unchanged_by_the_filter() {
    for camera in [
        r#"{"type": "orthographic", "eye": [0, 2, 5], "target": [0, 0, 0], "height": 3}"#,
        r#"{"type": "perspective", "eye": [0, 2, 5], "target": [0, 0, 0], "fov_deg": 50}"#,
    ] {
        let json = |filter: &str| {
            format!(
                r#"{{"name": "plane", "frames": 1, "resolution": [24, 20], "samples": 2, {filter}
                "camera": {camera},
                "objects": [{{"type": "plane", "point": [0, -0.5, 0], "normal": [0, 1, 0], "material": {{"preset": "aluminum", "c1": 300}}}}],
                "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 0, "elevation": 20}}]}}],
                "models": ["phong", "blinn-phong", "torrance-sparrow", "torrance-sparrow-d1", "torrance-sparrow-d2"],
                "output": {{"dir": "out/plane", "png": false}}}}"#
            )
        };
        let on = scene::parse(&json(r#""specular_filter": "footprint","#), "p.json").unwrap();
        let off = scene::parse(&json(""), "p.json").unwrap();
        let a = render(&on, SequencePlan::new(&on).unwrap());
        let b = render(&off, SequencePlan::new(&off).unwrap());
        assert!(b.color.iter().any(|c| c.max_element() > 0.0));
        assert_eq!(a.color, b.color, "{camera}");
    }
}

/// A highlight much narrower than a sample's footprint: c1 = 20000 (α² ≈
/// 1e-4) on a 36-pixel sphere, whose footprint at 1 sample has σ² ≈ 5e-4
/// at the centre. One sample finds the peak or misses it; the filtered
/// sample sees about the lobe's mean over the pixel. With the light at six
/// places (the highlight falling on and between pixel centres), the
/// material without ambient or diffuse part (so that only the highlight's
/// error is counted) and on the pixels the disc covers with a pixel to
/// spare (at the silhouette the error is the coverage's, which no lobe
/// changes): against 256 samples unfiltered, the filtered 1-sample frames'
/// summed error is below 0.6 of the unfiltered ones' in every model with
/// a highlight (about 0.3 in Phong and Blinn-Phong; D3's heavy tail,
/// widened as a whole, is raised by α'²/α² far from the peak, where the
/// normal's variance does not reach), and the filter's own bias (the
/// filtered 256-sample frames' error) below a tenth of that.
#[test]
fn the_filter_brings_one_sample_closer_to_the_reference_on_a_sub_pixel_highlight() {
    let frame = |extra: &str, light: &str| {
        let material = r#"{"preset": "aluminum", "c1": 20000, "pa": 0, "pd": 0}"#;
        let scene = scene::parse(&sphere(extra, material, light), "f.json").unwrap();
        render(&scene, SequencePlan::new(&scene).unwrap())
    };
    let models = 6;
    let [mut plain, mut filtered, mut bias] = [[0.0f64; 6]; 3];
    for (azimuth, elevation) in [(15, 10), (19, 12), (23, 8), (27, 15), (31, 11), (35, 13)] {
        let light = format!(r#""azimuth": {azimuth}, "elevation": {elevation}"#);
        let reference = frame(r#""samples": 256,"#, &light);
        let interior = interior_pixels(&reference);
        assert!(interior.len() > 600, "{} interior pixels", interior.len());
        // Summed |error| of model m over the interior, into `sums`.
        let add = |film: &Framebuffers, sums: &mut [f64; 6]| {
            for (m, sum) in sums.iter_mut().enumerate() {
                *sum += (interior.iter())
                    .map(|&i| {
                        let (a, b) = (film.color[i * models + m], reference.color[i * models + m]);
                        f64::from((a - b).abs().element_sum())
                    })
                    .sum::<f64>();
            }
        };
        add(&frame(r#""samples": 1,"#, &light), &mut plain);
        let filter = r#""specular_filter": "footprint","#;
        add(
            &frame(&format!(r#""samples": 1, {filter}"#), &light),
            &mut filtered,
        );
        add(
            &frame(&format!(r#""samples": 256, {filter}"#), &light),
            &mut bias,
        );
    }
    for m in 1..models {
        let (plain, filtered, bias) = (plain[m], filtered[m], bias[m]);
        eprintln!(
            "model {m}: interior |error| 1 spp {plain:.3}, filtered {filtered:.3}, bias {bias:.4}"
        );
    }
    for m in 1..models {
        let (plain, filtered, bias) = (plain[m], filtered[m], bias[m]);
        assert!(
            filtered < 0.6 * plain,
            "model {m}: {filtered} against {plain}"
        );
        assert!(
            bias < 0.1 * filtered,
            "model {m}: {bias} against {filtered}"
        );
    }
}

/// The pixels whose 3×3 neighbourhood every one of `film`'s samples hit:
/// the interior, a pixel away from the silhouette.
fn interior_pixels(film: &Framebuffers) -> Vec<usize> {
    let (w, h) = (film.width as usize, film.height as usize);
    let covered = |x: usize, y: usize| film.alpha[y * w + x] == 1.0;
    (1..h - 1)
        .flat_map(|y| (1..w - 1).map(move |x| (x, y)))
        .filter(|&(x, y)| (0..3).all(|j| (0..3).all(|i| covered(x + i - 1, y + j - 1))))
        .map(|(x, y)| y * w + x)
        .collect()
}

/// Texture-mapped shininess (Figure 8) goes through the filter like the
/// material's own: a checker at scale 0.5 is 0 over the whole of uv's
/// [0, 1]², so the texture sets c3 = c_min everywhere and the textured
/// sphere, filtered, is the plain sphere filtered (to f32's rounding: the
/// textured D3 is computed in another form), while the filter itself
/// changes the highlight.
#[test]
fn the_textured_shininess_is_filtered() {
    let render_with = |texture: &str, extra: &str| {
        let json = format!(
            r#"{{"name": "textured", "frames": 1, "resolution": [48, 40], "samples": 1, {extra}
            "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.2}},
            "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                "material": {{"preset": "aluminum", "c3": 0.01 {texture}}}}}],
            "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 20, "elevation": 10}}]}}],
            "models": ["lambert", "torrance-sparrow"],
            "output": {{"dir": "out/textured", "png": false}}}}"#
        );
        let scene = scene::parse(&json, "t.json").unwrap_or_else(|e| panic!("{e}"));
        render(&scene, SequencePlan::new(&scene).unwrap())
    };
    let texture = r#", "roughness_texture": {"pattern": "checker", "scale": 0.5}"#;
    let filter = r#""specular_filter": "footprint","#;
    let textured = render_with(texture, filter);
    let plain = render_with("", filter);
    let unfiltered = render_with("", "");
    assert_eq!(textured.alpha, plain.alpha);
    let mut changed = 0.0f32;
    for ((t, p), u) in (textured.color.iter())
        .zip(&plain.color)
        .zip(&unfiltered.color)
    {
        let tolerance = 1e-5 * p.max_element() + 1e-7;
        assert!(
            (*t - *p).abs().max_element() <= tolerance,
            "{t} against {p}"
        );
        changed = changed.max((*p - *u).abs().max_element());
    }
    // The check above is not vacuous: the filter moves the highlight by
    // hundreds of times its tolerance.
    assert!(
        changed > 1e-3,
        "the filter changes the highlight by {changed}"
    );
}
