//! Adaptive sampling (issue 15): within a tenth of the supersampled f64
//! reference on the orthographic sphere, edge-lit and front-lit; samples
//! added only at silhouettes and highlights; the same bits for any thread
//! count, band split or trace-once cache; finite at the extremes.

use hilight::film::Framebuffers;
use hilight::plan::{Kernel, SequencePlan};
use hilight::scene::{self, Sampling, Scene};
use hilight::trace::build;
use hilight::trace::{Band, Renderer};
use rayon::prelude::*;

/// An orthographic sphere of `radius` at `center` in a `size`² frame of
/// view height 2.5, lit from (`azimuth`, `elevation`), rendered with
/// `models` (a `"models"` key after a comma, or nothing: the four) and the
/// default sampling.
fn sphere(material: &str, light: (f32, f32), size: u32, models: &str) -> Scene {
    sphere_at(material, light, size, models, ([0.0, 0.0, 0.0], 1.0))
}

/// [`sphere`] at `center` of `radius`, `material` given as JSON.
fn sphere_at(
    material: &str,
    (azimuth, elevation): (f32, f32),
    size: u32,
    models: &str,
    (center, radius): ([f32; 3], f32),
) -> Scene {
    let json = format!(
        r#"{{
        "name": "adaptive", "frames": 1, "resolution": [{size}, {size}], "ambient": 0.05,
        "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5}},
        "objects": [{{"type": "sphere", "center": {center:?}, "radius": {radius}, "material": {material}}}],
        "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": {azimuth}, "elevation": {elevation}}}]}}]
        {models}
    }}"#
    );
    scene::parse(&json, "adaptive.json").unwrap_or_else(|e| panic!("{e}"))
}

const MGO: &str = r#""mgo""#;
const ALUMINUM: &str = r#""aluminum""#;

fn render(scene: &Scene, plan: SequencePlan) -> Framebuffers {
    let renderer = Renderer::new(scene, &build(scene).unwrap(), plan);
    Framebuffers::rendered(&renderer, &renderer.plan().frame(scene, 1))
}

/// The reference: 16×16 stratified samples per pixel (a box filter),
/// shaded in f64.
fn reference(scene: &Scene) -> Framebuffers {
    let scene = Scene {
        samples: Sampling::Stratified(256),
        ..scene.clone()
    };
    render(&scene, SequencePlan::general_f64(&scene).unwrap())
}

/// The worst error of each model against `reference`, as a fraction of
/// max(1, reference value), over every pixel and channel.
fn worst_errors(film: &Framebuffers, reference: &Framebuffers) -> Vec<f32> {
    let models = film.models;
    let mut worst = vec![0f32; models];
    for (i, (a, b)) in film.color.iter().zip(&reference.color).enumerate() {
        let error = (*a - *b).abs() / b.abs().max(glam::Vec3::ONE);
        worst[i % models] = worst[i % models].max(error.max_element());
    }
    worst
}

/// Every value's bits.
fn bits(film: &Framebuffers) -> Vec<u32> {
    (film.color.iter().flat_map(|c| c.to_array()))
        .chain(film.alpha.iter().copied())
        .map(f32::to_bits)
        .collect()
}

#[test]
fn adaptive_frames_are_within_a_tenth_of_the_supersampled_reference() {
    // The issue's targets: MgO edge-lit and aluminum front-lit at 160–192 px.
    // The light at 165° is docs/tradeoff/mgo-edge-160.json's last frame,
    // whose Phong rim pixel (a silhouette pixel half covered) was 0.1001
    // off with 16 samples in it.
    let frames = [
        (MGO, (160.0, 0.0), 176),
        (MGO, (165.0, 0.0), 160),
        (ALUMINUM, (20.0, 10.0), 160),
    ];
    for (material, light, size) in frames {
        let scene = sphere(material, light, size, "");
        assert_eq!(scene.samples, Sampling::Adaptive, "the default");
        let reference = reference(&scene);
        let adaptive = worst_errors(
            &render(&scene, SequencePlan::new(&scene).unwrap()),
            &reference,
        );
        let one = Scene {
            samples: Sampling::Stratified(1),
            ..scene.clone()
        };
        let centre = worst_errors(&render(&one, SequencePlan::new(&one).unwrap()), &reference);
        println!("{material} {light:?} {size}²: 1 spp {centre:.3?}, adaptive {adaptive:.3?}");
        for (model, error) in adaptive.iter().enumerate() {
            assert!(
                *error <= 0.1,
                "{material}: model {model}: worst error {error} (1 spp: {})",
                centre[model]
            );
        }
    }
}

#[test]
fn no_sliver_of_the_rim_is_left_black() {
    // Frame 3 of docs/tradeoff/mgo-edge-160.json: the light near the eye
    // makes the rim the terminator. Pixel (37, 31) is 4.8 % covered, its
    // centre off the disc; the rim point nearest it faces away from the
    // light, the rest of its sliver towards it. Judged by the rim point
    // alone it got the 16 samples of an unlit pixel, which all missed the
    // sliver, and was black where the reference is lit; one frame earlier
    // it was lit, so the rim flickered.
    let scene = sphere(
        MGO,
        (13.312_238, 9.786_307),
        160,
        r#", "models": ["lambert"]"#,
    );
    let adaptive = render(&scene, SequencePlan::new(&scene).unwrap());
    let reference = reference(&scene);
    let pixel = 31 * 160 + 37;
    let (value, expected) = (adaptive.color[pixel].x, reference.color[pixel].x);
    assert!(
        expected > 0.002,
        "the reference's sliver is lit: {expected}"
    );
    assert!(
        (value - expected).abs() < 0.5 * expected,
        "the sliver: {value}, the reference {expected}"
    );
    // Nor is any other pixel the reference shows lit left black: slivers
    // along a pixel's edge (one of 13 %, at the bottom, unlit but for the
    // ambient term) fell between all 16 samples.
    let black: Vec<usize> = (0..adaptive.color.len())
        .filter(|&i| reference.color[i].x > 0.002 && adaptive.color[i].x == 0.0)
        .collect();
    assert!(
        black.is_empty(),
        "black where the reference is lit: {black:?}"
    );
}

/// The pixels an adaptive render changed from the 1-sample render: the
/// refined ones (the rest are the 1-sample render's pixels to the bit).
fn refined_pixels(scene: &Scene) -> Vec<(u32, u32)> {
    let adaptive = render(scene, SequencePlan::new(scene).unwrap());
    let one = Scene {
        samples: Sampling::Stratified(1),
        ..scene.clone()
    };
    let centre = render(&one, SequencePlan::new(&one).unwrap());
    let models = adaptive.models;
    (0..scene.height)
        .flat_map(|y| (0..scene.width).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let i = (y * scene.width + x) as usize;
            let color = |f: &Framebuffers| f.color[i * models..(i + 1) * models].to_vec();
            adaptive.alpha[i] != centre.alpha[i] || color(&adaptive) != color(&centre)
        })
        .collect()
}

#[test]
fn refinement_adds_samples_only_at_the_silhouette_and_the_highlight() {
    // 160 px over a view of 2.5: the unit sphere's disc has a radius of 64
    // pixels, centred on the frame's centre.
    let distance = |(x, y): (u32, u32)| {
        let (dx, dy) = (x as f32 + 0.5 - 80.0, y as f32 + 0.5 - 80.0);
        (dx * dx + dy * dy).sqrt()
    };
    // Lambert lit from the front: flat inside, so only the rim (where N·L
    // falls to 0 steeply) is refined, none of the background.
    let lambert = sphere(MGO, (0.0, 0.0), 160, r#", "models": ["lambert"]"#);
    let refined = refined_pixels(&lambert);
    assert!(
        refined.iter().all(|&p| (60.0..65.5).contains(&distance(p))),
        "{refined:?}"
    );
    // The silhouette ring crosses about 2·(2π·64)/√2 pixels.
    assert!(refined.len() > 500, "{} refined", refined.len());
    assert!(refined.len() < 160 * 160 / 20, "{} refined", refined.len());

    // A narrow Torrance-Sparrow highlight four times as bright as the
    // diffuse, lit from 20° right: refined around the highlight's centre
    // (where N is halfway to the light, 10° right: 11 pixels right of the
    // centre) as well as at the rim and the terminator.
    let material = r#"{"preset": "mgo", "c3": 0.05, "ps": 4}"#;
    let phong = sphere(
        material,
        (20.0, 0.0),
        160,
        r#", "models": ["torrance-sparrow"]"#,
    );
    let refined = refined_pixels(&phong);
    let highlight = |&(x, y): &(u32, u32)| (x as f32 - 91.0).hypot(y as f32 - 80.0) < 20.0;
    assert!(refined.iter().any(highlight), "the highlight is refined");
    assert!(
        refined.iter().all(|p| highlight(p) || distance(*p) > 40.0),
        "nothing between the highlight and the rim: {refined:?}"
    );
    let renderer = Renderer::new(
        &phong,
        &build(&phong).unwrap(),
        SequencePlan::new(&phong).unwrap(),
    );
    Framebuffers::rendered(&renderer, &renderer.plan().frame(&phong, 1));
    assert_eq!(
        renderer.refined_pixels(),
        refined.len() as u64,
        "the count reported"
    );
}

/// `film` rendered by `renderer` in bands of `rows` rows.
fn render_in_bands(renderer: &Renderer, scene: &Scene, rows: usize) -> Framebuffers {
    let mut film = Framebuffers::for_renderer(renderer);
    let (width, models) = (film.width, film.models);
    let pixels = width as usize * rows;
    let bands = (film.color.par_chunks_mut(pixels * models))
        .zip(film.alpha.par_chunks_mut(pixels))
        .enumerate()
        .map(|(band, (color, coverage))| Band {
            first_row: (band * rows) as u32,
            width,
            models,
            color,
            coverage,
        });
    renderer.render_bands(&renderer.plan().frame(scene, 1), bands);
    film
}

/// Two spheres and a plane seen in perspective (the general kernel, with
/// shadows and object edges).
fn general_scene() -> Scene {
    let json = r#"{
        "name": "general", "frames": 1, "resolution": [61, 47],
        "camera": {"type": "perspective", "eye": [0, 1, 5], "target": [0, 0, 0], "fov_deg": 40},
        "objects": [
            {"type": "sphere", "center": [-0.6, 0, 0], "radius": 0.6, "material": "aluminum"},
            {"type": "sphere", "center": [0.7, 0.1, 0.5], "radius": 0.4, "material": "mgo"},
            {"type": "plane", "point": [0, -0.6, 0], "normal": [0, 1, 0], "material": "mgo"}
        ],
        "lights": [{"type": "directional", "keys": [{"frame": 1, "azimuth": 40, "elevation": 30}]}]
    }"#;
    scene::parse(json, "general.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_same_bits_for_any_thread_count_band_split_or_cache() {
    let general = general_scene();
    assert_eq!(SequencePlan::new(&general).unwrap().kernel, Kernel::General);
    let edge_lit = sphere(MGO, (165.0, 0.0), 45, "");
    // Samples placed elsewhere than the cache's silhouette ring was traced.
    let moving = Scene {
        seed_per_frame: true,
        name: "moving samples".into(),
        ..edge_lit.clone()
    };
    for scene in [general, edge_lit, moving] {
        let plan = SequencePlan::new(&scene).unwrap();
        let built = build(&scene).unwrap();
        let cached = Renderer::new(&scene, &built, plan.clone());
        let traced = Renderer::new(&scene, &built, plan.traced_per_frame());
        let expected = bits(&render_in_bands(&cached, &scene, 8));
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for rows in [1, 5, 8, 1000] {
                for renderer in [&cached, &traced] {
                    let film = pool.install(|| render_in_bands(renderer, &scene, rows));
                    assert!(
                        bits(&film) == expected,
                        "{}: {threads} threads, bands of {rows} rows",
                        scene.name
                    );
                }
            }
        }
        assert!(
            cached.refined_pixels() > 0,
            "{}: nothing refined",
            scene.name
        );
    }
}

#[test]
fn the_general_kernel_refines_object_and_shadow_edges() {
    let scene = general_scene();
    let refined = refined_pixels(&scene);
    let all = (scene.width * scene.height) as usize;
    assert!(refined.len() > 40, "{} refined", refined.len());
    assert!(
        refined.len() < all / 2,
        "{} of {all} refined",
        refined.len()
    );
}

#[test]
fn extremes_stay_finite_and_covered_exactly() {
    let cases = [
        // A sphere smaller than a pixel (a pixel is 2.5/40 = 0.0625 wide),
        // one larger than the frame, a grazing light and one behind.
        ((MGO, (90.0, 0.0)), ([0.013, 0.02, 0.0], 0.02)),
        ((ALUMINUM, (30.0, 10.0)), ([0.0, 0.0, -30.0], 20.0)),
        ((MGO, (179.9, 0.0)), ([0.1, -0.05, 0.0], 1.0)),
        ((ALUMINUM, (89.99, 89.0)), ([0.0, 0.0, 0.0], 1.0)),
    ];
    for ((material, light), (center, radius)) in cases {
        let scene = sphere_at(material, light, 40, "", (center, radius));
        let film = render(&scene, SequencePlan::new(&scene).unwrap());
        assert!(
            film.color.iter().all(|c| c.is_finite()),
            "{center:?} {radius}"
        );
        assert!(film.alpha.iter().all(|a| (0.0..=1.0).contains(a)));
        // The coverage sums to the disc's area in pixels (clipped by the frame).
        let pixel = 2.5 / 40.0;
        let disc = std::f32::consts::PI * (radius / pixel).powi(2);
        let total: f32 = film.alpha.iter().sum();
        assert!(
            (total - disc.min(1600.0)).abs() < 1e-3 * disc.min(1600.0) + 1e-4,
            "{center:?} {radius}: coverage {total}, disc {disc}"
        );
    }
}

#[test]
fn samples_takes_a_count_or_adaptive() {
    let with = |samples: &str| {
        let json = format!(
            r#"{{"name": "s", "frames": 1, "samples": {samples},
                "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
                "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 0}}]}}]}}"#
        );
        scene::parse(&json, "s.json")
    };
    assert_eq!(with(r#""adaptive""#).unwrap().samples, Sampling::Adaptive);
    assert_eq!(with("4").unwrap().samples, Sampling::Stratified(4));
    for (bad, says) in [
        (r#""adaptiv""#, "did you mean `adaptive`"),
        ("0", "out of range"),
        ("-3", "out of range"),
        ("1025", "out of range"),
        ("2.5", "samples"),
    ] {
        let message = with(bad).unwrap_err().to_string();
        assert!(
            message.contains("samples") && message.contains(says),
            "{bad}: {message}"
        );
    }
}

/// The teapot of `sequences/teapot-orbit.json` at its 20th frame (the
/// light from behind on the left, 30° up), 512² at `samples`, Blinn-Phong.
fn teapot_lit_from_behind(samples: &str) -> Scene {
    let json = format!(
        r#"{{
        "name": "teapot", "frames": 1, "resolution": [512, 512], "ambient": 0.05 {samples},
        "camera": {{"type": "orthographic", "eye": [0, 2.5, 5], "target": [0, 0, 0], "height": 4.4}},
        "objects": [{{"type": "bezier", "builtin": "teapot",
            "transform": {{"rotate": [-90, 0, 0], "scale": 0.6, "translate": [-0.16, -1.15, 0]}},
            "material": "aluminum"}}],
        "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": 145.53, "elevation": 30}}]}}],
        "models": ["blinn-phong"]
    }}"#
    );
    scene::parse(&json, "teapot.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_lit_lip_narrower_than_a_pixel_is_refined_where_the_centres_miss_it() {
    // Rows 250 to 275 hold the body's lip under the lid: a lit line
    // narrower than a pixel between the lid and the body, both in shadow
    // there, so that centres either side of it have the same value. Only
    // the turn of the normal between them tells that something lies
    // between. Before that test, 26 of these rows' pixels whose centre is
    // off the 64-sample mean by more than 0.02 of max(1, value) were left
    // at their centre (the line was drawn dashed); with it, 2 are.
    let rows = 250..276;
    let adaptive = teapot_lit_from_behind("");
    assert_eq!(
        SequencePlan::new(&adaptive).unwrap().kernel,
        Kernel::General
    );
    let adaptive = render(&adaptive, SequencePlan::new(&adaptive).unwrap());
    let centre = teapot_lit_from_behind(r#", "samples": 1"#);
    let centre = render(&centre, SequencePlan::new(&centre).unwrap());
    let mean = teapot_lit_from_behind(r#", "samples": 64"#);
    let renderer = Renderer::new(
        &mean,
        &build(&mean).unwrap(),
        SequencePlan::new(&mean).unwrap(),
    );
    let mut film = Framebuffers::for_renderer(&renderer);
    let pixels = 512 * rows.start as usize..512 * rows.end as usize;
    let band = Band {
        first_row: rows.start,
        width: 512,
        models: 1,
        color: &mut film.color[pixels.clone()],
        coverage: &mut film.alpha[pixels.clone()],
    };
    renderer.render_bands(&renderer.plan().frame(&mean, 1), rayon::iter::once(band));
    let off = |i: usize| {
        let (a, b) = (centre.color[i], film.color[i]);
        ((a - b).abs() / b.abs().max(glam::Vec3::ONE)).max_element() > 0.02
    };
    let lit = (pixels.clone()).filter(|&i| film.color[i].max_element() > 0.07);
    assert!(lit.count() > 100, "the lip is not in these rows");
    let missed: Vec<(usize, usize)> = (pixels.clone())
        .filter(|&i| off(i) && adaptive.color[i] == centre.color[i])
        .map(|i| (i % 512, i / 512))
        .collect();
    assert!(missed.len() <= 8, "{} missed: {missed:?}", missed.len());
}

/// A sphere of `radius` at `center` seen by a perspective camera 5 from
/// the origin (view height 3.64 there, 32 pixels: 0.114 a pixel), with
/// `objects` beside it, lit brightly enough that leaving it out is an
/// error of more than 0.1.
fn small_sphere(samples: &str, (center, radius): ([f32; 3], f32), objects: &str) -> Scene {
    let json = format!(
        r#"{{
        "name": "small", "frames": 1, "resolution": [32, 32], "ambient": 0.05 {samples},
        "camera": {{"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "fov_deg": 40}},
        "objects": [{{"type": "sphere", "center": {center:?}, "radius": {radius}, "material": "mgo"}} {objects}],
        "lights": [{{"type": "directional", "intensity": 3, "keys": [{{"frame": 1, "azimuth": 20, "elevation": 30}}]}}],
        "models": ["lambert"]
    }}"#
    );
    scene::parse(&json, "small.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn an_object_between_the_centres_is_refined_and_seen() {
    // The image's centre is a corner of 4 pixels, whose centres are 0.08
    // from it at the origin's distance: a sphere of radius 0.07 there is
    // between them. Adaptive sampling left it out (no centre sees it, so
    // no neighbour differs); the pixels of an object whose image is
    // narrower than 2 pixels are refined whatever their centres see.
    let alone = ([0.0, 0.0, 0.0], 0.07);
    // Between 4 centres 1 in front of the origin (0.091 a pixel there),
    // before a wall that every centre sees: the same.
    let corner = 2.0 * 0.022_748 * 4.0;
    let before_a_wall = ([corner, -corner, 1.0], 0.05);
    let wall = r#", {"type": "sphere", "center": [0, 0, -60], "radius": 50, "material": "mgo"}"#;
    for (sphere, objects) in [(alone, ""), (before_a_wall, wall)] {
        let scene = small_sphere("", sphere, objects);
        let plan = SequencePlan::new(&scene).unwrap();
        assert_eq!(plan.kernel, Kernel::General);
        let adaptive = render(&scene, plan);
        let worst = worst_errors(&adaptive, &reference(&scene))[0];
        assert!(worst <= 0.1, "{sphere:?}: off the reference by {worst}");
        // Its pixels alone are refined: its image's box is 2 by 2 pixels
        // or less, each side widened to whole pixels.
        let refined = refined_pixels(&scene);
        assert!(
            !refined.is_empty() && refined.len() <= 9,
            "{sphere:?}: refined {refined:?}"
        );
    }
}
