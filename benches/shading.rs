//! Criterion benches of the renderer's hot paths: each model's shading kernel
//! (ns per shade, through the public brdf API, one point at a time in f32
//! and eight at a time in f32x8 lanes), ray–sphere and ray–torus hits
//! (ns per ray) and one whole 256² frame of `sequences/bench-orbit.json`
//! (both kernels). Run with `cargo bench --bench shading`; the figures are
//! quoted in docs/speed.md.
//!
//! Inputs are built once outside the timed loops, so the benches measure
//! shading and intersection, not setup. Measurement times are kept short so
//! that the whole file runs in a couple of minutes on two cores.

use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main,
};
use glam::Vec3;
use hilight::brdf::{
    Distribution, F32x8, FresnelKind, Geometry, HalfVector, Material, ModelKind, ModelSpec,
    Vector3, lambert,
};
use hilight::film::Framebuffers;
use hilight::plan::{Kernel, SequencePlan};
use hilight::trace::Ray;
use hilight::trace::Renderer;
use hilight::trace::build;
use hilight::trace::{Shape, sphere_candidate};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// Points per shading bench: enough to defeat branch-pattern learning, few
/// enough (64 kB of geometry) to stay in L2.
const SHADES: usize = 1024;
/// Rays per intersection bench (a 64×64 grid).
const RAY_SIDE: usize = 64;

fn short<'c>(c: &'c mut Criterion, name: &str) -> BenchmarkGroup<'c, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    group
}

/// The geometries of a 32×32 grid of points on the visible hemisphere of a
/// unit sphere seen along −z, lit from azimuth 45°, elevation 10° (the
/// bench orbit's light); points off the disc are mapped onto its rim, so
/// every entry is a real surface point, about a third of them unlit.
fn geometries() -> (Vec<Geometry>, Vec<Geometry<F32x8>>) {
    let e = Vec3::Z;
    let (az, el) = (45f32.to_radians(), 10f32.to_radians());
    let l = Vec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
    let side = (SHADES as f32).sqrt() as usize;
    let normals: Vec<Vec3> = (0..SHADES)
        .map(|k| {
            let s = |c: usize| 2.0 * (c as f32 + 0.5) / side as f32 - 1.0;
            let (x, y) = (s(k % side), s(k / side));
            let r2 = (x * x + y * y).min(0.999);
            let xy = glam::Vec2::new(x, y).normalize_or_zero() * r2.sqrt();
            Vec3::new(xy.x, xy.y, (1.0 - r2).sqrt()).normalize()
        })
        .collect();
    let (l1, e1) = (Vector3::from(l), Vector3::from(e));
    let half = HalfVector::new(l1, e1);
    let points = (normals.iter())
        .map(|&n| Geometry::from_unit(n.into(), l1, e1, &half))
        .collect();
    let (l8, e8) = (Vector3::splat(l), Vector3::splat(e));
    let half = HalfVector::new(l8, e8);
    let packets = (normals.chunks(8))
        .map(|n| {
            let lanes = |c: fn(&Vec3) -> f32| F32x8::new(std::array::from_fn(|i| c(&n[i])));
            let n = Vector3::new(lanes(|v| v.x), lanes(|v| v.y), lanes(|v| v.z));
            Geometry::from_unit(n, l8, e8, &half)
        })
        .collect();
    (points, packets)
}

fn shading(c: &mut Criterion) {
    let (geometries, packets) = geometries();
    let material = Material::preset("aluminum").expect("aluminum is a preset");
    let mut group = short(c, "shade");
    group.throughput(Throughput::Elements(SHADES as u64));
    group.bench_function("lambert", |b| {
        b.iter(|| {
            black_box(&geometries)
                .iter()
                .map(|g| lambert(g.n_dot_l))
                .sum::<f32>()
        })
    });
    let mut specs = vec![
        ModelSpec::new(ModelKind::Phong),
        ModelSpec::new(ModelKind::BlinnPhong),
    ];
    for distribution in Distribution::ALL {
        for fresnel in [FresnelKind::Exact, FresnelKind::Schlick] {
            specs.push(ModelSpec {
                kind: ModelKind::TorranceSparrow,
                distribution,
                fresnel,
            });
        }
    }
    for spec in specs {
        let lobe = spec.lobe(&material).expect("aluminum's shininess converts");
        // F per shade, as the general kernel computes it where L or E is not
        // at infinity (the models without F return 1 at no cost).
        group.bench_function(BenchmarkId::new("per-pixel F", spec.label()), |b| {
            b.iter(|| {
                black_box(&geometries)
                    .iter()
                    .map(|g| lobe.specular(g, lobe.fresnel(g)))
                    .sum::<f32>()
            })
        });
        group.bench_function(BenchmarkId::new("per-pixel F, f32x8", spec.label()), |b| {
            b.iter(|| {
                black_box(&packets)
                    .iter()
                    .map(|g| lobe.specular(g, lobe.fresnel(g)))
                    .fold(F32x8::ZERO, |sum, s| sum + s)
            })
        });
    }
    // F hoisted out (light and eye at infinity: one F per frame).
    let ts = ModelSpec::new(ModelKind::TorranceSparrow)
        .lobe(&material)
        .expect("aluminum's shininess converts");
    let f = ts.fresnel(&geometries[0]);
    group.bench_function(BenchmarkId::new("hoisted F", "torrance-sparrow"), |b| {
        b.iter(|| {
            black_box(&geometries)
                .iter()
                .map(|g| ts.specular(g, f))
                .sum::<f32>()
        })
    });
    let f8 = F32x8::splat(f);
    group.bench_function(
        BenchmarkId::new("hoisted F, f32x8", "torrance-sparrow"),
        |b| {
            b.iter(|| {
                black_box(&packets)
                    .iter()
                    .map(|g| ts.specular(g, f8))
                    .fold(F32x8::ZERO, |sum, s| sum + s)
            })
        },
    );
    group.finish();
}

/// Orthographic rays along `dir` on a grid over [−extent, extent]² about
/// the origin, starting 10 units back.
fn rays(extent: f32, dir: Vec3) -> Vec<Ray> {
    let dir = dir.normalize();
    let (u, v) = dir.any_orthonormal_pair();
    (0..RAY_SIDE * RAY_SIDE)
        .map(|k| {
            let s = |c: usize| (2.0 * (c as f32 + 0.5) / RAY_SIDE as f32 - 1.0) * extent;
            Ray {
                origin: s(k % RAY_SIDE) * u + s(k / RAY_SIDE) * v - 10.0 * dir,
                dir,
            }
        })
        .collect()
}

fn intersection(c: &mut Criterion) {
    let sphere = Shape::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    let torus = Shape::Torus {
        center: Vec3::ZERO,
        axis: Vec3::new(0.0, 1.0, 0.3).normalize(),
        major_radius: 1.0,
        minor_radius: 0.4,
    };
    // The sphere's grid is its bounding square (π/4 ≈ 79% hit); the torus
    // is seen obliquely so that rays cross the hole and graze the tube.
    let sphere_rays = rays(1.0, Vec3::new(0.0, 0.0, -1.0));
    let torus_rays = rays(1.4, Vec3::new(0.1, -0.5, -1.0));
    let mut group = short(c, "hit");
    group.throughput(Throughput::Elements((RAY_SIDE * RAY_SIDE) as u64));
    group.bench_function("sphere intersect", |b| {
        b.iter(|| {
            black_box(&sphere_rays)
                .iter()
                .filter(|r| sphere.intersect(r, 0.0, f32::INFINITY).is_some())
                .count()
        })
    });
    group.bench_function("sphere_candidate", |b| {
        b.iter(|| {
            black_box(&sphere_rays)
                .iter()
                .filter(|r| sphere_candidate(Vec3::ZERO, 1.0, r, 0.0, f32::INFINITY).is_some())
                .count()
        })
    });
    group.bench_function("torus intersect", |b| {
        b.iter(|| {
            black_box(&torus_rays)
                .iter()
                .filter(|r| torus.intersect(r, 0.0, f32::INFINITY).is_some())
                .count()
        })
    });
    group.finish();
}

/// One 256² frame of the bench orbit (4 models, 1 sample), both kernels,
/// rendered with the renderer's own parallelism (bands of rows on rayon).
fn frame(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences/bench-orbit.json");
    let mut scene = hilight::scene::load(&path).expect("the bench orbit loads");
    (scene.width, scene.height) = (256, 256);
    let specialised = SequencePlan::new(&scene).expect("the bench orbit plans");
    let mut general = specialised.clone();
    general.kernel = Kernel::General;
    let mut group = short(c, "frame 256² bench-orbit");
    group.throughput(Throughput::Elements(256 * 256));
    for (name, plan) in [("specialised", specialised), ("general", general)] {
        let renderer = Renderer::new(&scene, &build(&scene).unwrap(), plan);
        // Frame 7: the light at 45° azimuth, a typical highlight.
        let frame = renderer.plan().frame(&scene, 7);
        group.bench_function(name, |b| {
            b.iter(|| Framebuffers::rendered(&renderer, black_box(&frame)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: the plotters backend needs system fonts this machine lacks,
    // and the figures are read from the text report.
    config = Criterion::default().without_plots();
    targets = shading, intersection, frame
}
criterion_main!(benches);
