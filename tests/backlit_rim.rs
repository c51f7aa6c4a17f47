//! The rim of an orthographic sphere lit from behind (docs/sampling.md,
//! "The lit crescent"): the lit part of the disc is a crescent between the
//! silhouette and the terminator's ellipse, far thinner than a pixel as the
//! light nears the back. Here each pixel's exact value is integrated in
//! f64, independently of the renderer's kernels, and the adaptive default
//! is held to it.

use glam::DVec3;
use hilight::brdf::{Geometry, HalfVector, Shader, Vector3, lambert};
use hilight::film::Framebuffers;
use hilight::plan::{FrameLight, SequencePlan};
use hilight::scene::{self, Scene};
use hilight::trace::{Renderer, build};

/// A unit sphere at the origin seen orthographically (view height 2.5) in a
/// `size`² frame, lit by one directional light from (`azimuth`,
/// `elevation`) degrees, the four default models, the default sampling.
fn backlit(material: &str, (azimuth, elevation): (f32, f32), size: u32) -> Scene {
    let json = format!(
        r#"{{
        "name": "backlit", "frames": 1, "resolution": [{size}, {size}], "ambient": 0.05,
        "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5}},
        "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "{material}"}}],
        "lights": [{{"type": "directional", "keys": [{{"frame": 1, "azimuth": {azimuth}, "elevation": {elevation}}}]}}]
    }}"#
    );
    scene::parse(&json, "backlit.json").unwrap_or_else(|e| panic!("{e}"))
}

/// What the reference needs of a scene: the disc in pixels (centre and
/// radius), the light, and each model's shader.
struct Setup {
    centre: f64,
    radius: f64,
    light: FrameLight,
    shaders: Vec<Shader>,
}

impl Setup {
    fn of(scene: &Scene) -> Setup {
        let plan = SequencePlan::new(scene).unwrap();
        let light = plan.frame(scene, 1).lights[0].clone();
        Setup {
            centre: 0.5 * f64::from(scene.width),
            radius: f64::from(scene.width) / 2.5,
            light,
            shaders: plan.shaders[0].clone(),
        }
    }

    /// Each model's diffuse and specular radiance at the disc point (u, v)
    /// (unit disc, u right, v up; the camera looks along −z, so the normal
    /// is (u, v, √(1 − u² − v²))), 0 where the light is below the surface:
    /// the renderer's formulas, in f64.
    fn direct(&self, u: f64, v: f64, out: &mut [DVec3]) {
        let w = (1.0 - u * u - v * v).max(0.0).sqrt();
        let n = DVec3::new(u, v, w);
        let l = self.light.direction.as_dvec3();
        if n.dot(l) <= 0.0 {
            return;
        }
        let vector = |a: DVec3| Vector3::new(a.x, a.y, a.z);
        let (n, l, e) = (vector(n), vector(l), vector(DVec3::Z));
        let geometry = Geometry::<f64>::from_unit(n, l, e, &HalfVector::new(l, e));
        let radiance = self.light.radiance.as_dvec3();
        for (out, shader) in out.iter_mut().zip(&self.shaders) {
            let f = shader.lobe.fresnel(&geometry);
            let s = shader.lobe.specular(&geometry, f);
            let value = shader.reflected(lambert(geometry.n_dot_l), s);
            *out += radiance * DVec3::new(value.x, value.y, value.z);
        }
    }

    /// Pixel (x, y)'s square in unit-disc coordinates: u from `u0` to `u1`,
    /// v from `v0` to `v1`.
    fn square(&self, x: u32, y: u32) -> (f64, f64, f64, f64) {
        let u = |px: f64| (px - self.centre) / self.radius;
        let v = |py: f64| (self.centre - py) / self.radius;
        let (x, y) = (f64::from(x), f64::from(y));
        (u(x), u(x + 1.0), v(y + 1.0), v(y))
    }

    /// Pixel (x, y)'s mean radiance, brute force: an n×n grid of points.
    fn brute_force(&self, (x, y): (u32, u32), n: u32) -> Vec<DVec3> {
        let (u0, u1, v0, v1) = self.square(x, y);
        let mut sums = vec![DVec3::ZERO; self.shaders.len()];
        for i in 0..n * n {
            let u = u0 + (u1 - u0) * (f64::from(i % n) + 0.5) / f64::from(n);
            let v = v0 + (v1 - v0) * (f64::from(i / n) + 0.5) / f64::from(n);
            if u * u + v * v < 1.0 {
                self.direct(u, v, &mut sums);
                for (sum, shader) in sums.iter_mut().zip(&self.shaders) {
                    *sum += shader.ambient().as_dvec3();
                }
            }
        }
        sums.iter().map(|s| *s / f64::from(n * n)).collect()
    }

    /// Pixel (x, y)'s mean radiance: the ambient part over its share of the
    /// disc (an n×n grid, where the disc crosses it), and the light's over
    /// its share of the lit crescent, integrated along the crescent.
    ///
    /// With a = −L·E > 0 the light is behind the sphere, and the lit points
    /// of the disc are those outside the ellipse of semi-axes a (along the
    /// light's direction in the image, e1) and 1 (along e2, across it), on
    /// the light's side: p = t·√(1 − w²)·e1 + w·e2 with w ∈ (−1, 1),
    /// t ∈ (a, 1), and dA = √(1 − w²) dw dt. For each w the points are a
    /// segment along e1, which the pixel's square clips exactly; the
    /// midpoint rule takes `strata` = (w, t) steps of it.
    fn along_crescent(&self, (x, y): (u32, u32), (nw, nt): (u32, u32)) -> Vec<DVec3> {
        let models = self.shaders.len();
        let (u0, u1, v0, v1) = self.square(x, y);
        // The ambient part.
        let corners = [(u0, v0), (u0, v1), (u1, v0), (u1, v1)];
        let inside = corners.iter().filter(|(u, v)| u * u + v * v < 1.0).count();
        let coverage = match inside {
            4 => 1.0,
            0 if !(u0..u1).contains(&0.0) && !(v0..v1).contains(&0.0) => 0.0,
            _ => {
                let n = 256;
                let count = (0..n * n)
                    .filter(|i| {
                        let u = u0 + (u1 - u0) * (f64::from(i % n) + 0.5) / f64::from(n);
                        let v = v0 + (v1 - v0) * (f64::from(i / n) + 0.5) / f64::from(n);
                        u * u + v * v < 1.0
                    })
                    .count();
                count as f64 / f64::from(n * n)
            }
        };
        let mut sums: Vec<DVec3> = (self.shaders.iter())
            .map(|s| s.ambient().as_dvec3() * coverage)
            .collect();
        let l = self.light.direction.as_dvec3();
        let a = -l.z;
        assert!(a > 0.0, "lit from behind");
        let across = l.x.hypot(l.y);
        let e1 = if across > 0.0 {
            (l.x / across, l.y / across)
        } else {
            (1.0, 0.0)
        };
        let e2 = (-e1.1, e1.0);
        let ws = corners.map(|(u, v)| u * e2.0 + v * e2.1);
        let w_lo = ws.iter().copied().fold(f64::INFINITY, f64::min).max(-1.0);
        let w_hi = ws
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
            .min(1.0);
        if w_hi <= w_lo {
            return sums;
        }
        let dw = (w_hi - w_lo) / f64::from(nw);
        let pixel_area = 1.0 / (self.radius * self.radius);
        let mut direct = vec![DVec3::ZERO; models];
        for i in 0..nw {
            let w = w_lo + dw * (f64::from(i) + 0.5);
            let c = (1.0 - w * w).sqrt();
            // p(t) = (t·c·e1 + w·e2): clip t to the square in u and in v.
            let (mut t0, mut t1) = (a, 1.0);
            for (lo, hi, along, offset) in
                [(u0, u1, c * e1.0, w * e2.0), (v0, v1, c * e1.1, w * e2.1)]
            {
                if along.abs() < 1e-300 {
                    if !(lo..=hi).contains(&offset) {
                        t1 = t0;
                    }
                    continue;
                }
                let (ta, tb) = ((lo - offset) / along, (hi - offset) / along);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
            if t1 <= t0 {
                continue;
            }
            let dt = (t1 - t0) / f64::from(nt);
            for j in 0..nt {
                let t = t0 + dt * (f64::from(j) + 0.5);
                let (p1, p2) = (t * c, w);
                let (u, v) = (p1 * e1.0 + p2 * e2.0, p1 * e1.1 + p2 * e2.1);
                direct.fill(DVec3::ZERO);
                self.direct(u, v, &mut direct);
                for (sum, d) in sums.iter_mut().zip(&direct) {
                    *sum += *d * (c * dw * dt / pixel_area);
                }
            }
        }
        sums
    }
}

/// The pixels whose square may hold part of the crescent: some of it at a
/// distance of at least a from the disc's centre (every lit point is).
fn near_the_rim(setup: &Setup, size: u32) -> Vec<(u32, u32)> {
    let a = -f64::from(setup.light.direction.z);
    (0..size)
        .flat_map(|y| (0..size).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let (u0, u1, v0, v1) = setup.square(x, y);
            let far = u0.abs().max(u1.abs()).hypot(v0.abs().max(v1.abs()));
            far >= a
        })
        .collect()
}

#[test]
fn the_reference_along_the_crescent_is_the_brute_force_mean() {
    // Light 9° from the back, 128 px: the crescent is 0.6 pixels wide at
    // most, which a 1024² grid in each pixel resolves.
    let scene = backlit("mgo", (171.0, 0.0), 128);
    let setup = Setup::of(&scene);
    let pixels: Vec<(u32, u32)> = near_the_rim(&setup, 128)
        .into_iter()
        .filter(|&(x, y)| {
            let values = setup.along_crescent((x, y), (64, 16));
            values[3].x > 0.05
        })
        .step_by(7)
        .take(12)
        .collect();
    assert!(pixels.len() >= 8, "{pixels:?}");
    for pixel in pixels {
        let along = setup.along_crescent(pixel, (256, 32));
        let brute = setup.brute_force(pixel, 1024);
        for (model, (a, b)) in along.iter().zip(&brute).enumerate() {
            let error = (*a - *b).abs().max_element() / b.max_element().max(1.0);
            assert!(
                error < 2e-3,
                "{pixel:?}, model {model}: along the crescent {a}, brute force {b}"
            );
        }
    }
}

/// The adaptive default's frame of `scene`.
fn adaptive(scene: &Scene) -> Framebuffers {
    let renderer = Renderer::new(
        scene,
        &build(scene).unwrap(),
        SequencePlan::new(scene).unwrap(),
    );
    Framebuffers::rendered(&renderer, &renderer.plan().frame(scene, 1))
}

#[test]
fn a_rim_lit_from_behind_is_within_a_tenth_of_its_exact_value() {
    // Light 4° to ½° from the back: the crescent 0.24 to 0.004 pixels wide
    // at 128 px. The adaptive default's 36 samples in a rim pixel hit it
    // rarely, each hit taken as 1/36 of the pixel: Torrance-Sparrow was off
    // by 0.47 to 0.99 of max(1, value), a few pixels too bright with black
    // gaps between them. Either side of the width where the crescent is
    // integrated along itself (2 pixels: 16.1° from the back at 128 px),
    // the two ways agree with the exact value.
    let mut worst = Vec::new();
    for (material, light, size) in [
        ("mgo", (176.0, 0.0), 128),
        ("mgo", (178.0, 1.0), 128),
        ("aluminum", (179.5, 0.0), 96),
        ("mgo", (172.0, 3.0), 64),
        ("mgo", (164.5, 0.0), 128),
        ("mgo", (163.5, 0.0), 128),
    ] {
        let scene = backlit(material, light, size);
        let setup = Setup::of(&scene);
        let film = adaptive(&scene);
        let models = film.models;
        let mut errors = vec![0f64; models];
        for (x, y) in near_the_rim(&setup, size) {
            let exact = setup.along_crescent((x, y), (256, 16));
            let i = (y * size + x) as usize;
            for (model, exact) in exact.iter().enumerate() {
                let got = film.color[i * models + model].as_dvec3();
                assert!(got.is_finite(), "{got} at ({x}, {y})");
                let error = (got - *exact).abs().max_element() / exact.max_element().max(1.0);
                errors[model] = errors[model].max(error);
            }
        }
        println!("{material} {light:?} {size}²: worst errors {errors:.3?}");
        worst.push((material, light, errors));
    }
    for (material, light, errors) in worst {
        for (model, error) in errors.iter().enumerate() {
            assert!(
                *error <= 0.1,
                "{material} {light:?}: model {model}: {error}"
            );
        }
    }
}
