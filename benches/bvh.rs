//! Criterion benches of the triangle BVH, one thread: hilight's binned-SAH
//! BVH against `obvhs`'s compressed wide BVH (CWBVH, 8 children a node,
//! traversed 4 boxes at a time in SIMD) on the same triangles and rays,
//! nearest hits and any-hit shadow queries; and the Utah teapot's whole
//! intersection (BVH, then Newton's iteration on the patch), whose
//! difference from its triangles alone is what the refinement costs.
//! Run with `cargo bench --bench bvh`; the figures are quoted in
//! docs/speed.md ("BVH"). Each group times one pass over its rays.
//!
//! The objects: the teapot's tessellation (32 patches, 160 000 triangles)
//! and a 100 000-triangle torus mesh. The rays: a 256² orthographic grid
//! over each object, tilted off the axes (coherent, as primary rays are),
//! and from every hit one shadow ray towards a directional light (as the
//! renderer casts them).

use criterion::{
    BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime,
};
use glam::{Vec2, Vec3, Vec3A};
use hilight::math::transform::Transform;
use hilight::trace::Mesh;
use hilight::trace::Ray;
use hilight::trace::Triangles;
use hilight::trace::bezier::{Grid, PatchSurface, TEAPOT_BPT, parse_bpt};
use obvhs::cwbvh::{CwBvh, builder::build_cwbvh_from_tris};
use obvhs::ray::RayHit;
use obvhs::triangle::Triangle;
use std::f32::consts::TAU;
use std::hint::black_box;
use std::time::Duration;

/// A torus of `n`×`n` quads (2n² triangles), radii 1 and 0.4, axis z.
fn torus(n: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (TAU * i as f32 / n as f32, TAU * j as f32 / n as f32);
            let r = 1.0 + 0.4 * b.cos();
            positions.push(Vec3::new(r * a.cos(), r * a.sin(), 0.4 * b.sin()));
        }
    }
    let at = |i: usize, j: usize| ((i % n) * n + j % n) as u32;
    let faces = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .flat_map(|(i, j)| {
            [
                [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
            ]
        })
        .collect();
    (positions, faces)
}

/// Orthographic rays on a `side`² grid over [−extent, extent]² around
/// `center`, tilted so that they are not axis-aligned.
fn primary_rays(side: usize, extent: f32, center: Vec3) -> Vec<Ray> {
    let dir = Vec3::new(0.2, -0.3, -1.0).normalize();
    (0..side * side)
        .map(|k| {
            let (x, y) = ((k % side) as f32, (k / side) as f32);
            let s = |c: f32| (2.0 * (c + 0.5) / side as f32 - 1.0) * extent;
            Ray {
                origin: center + Vec3::new(s(x), s(y), 0.0) - 10.0 * dir,
                dir,
            }
        })
        .collect()
}

/// From every hit of `rays` (by `hit`: point and normal), a ray towards the
/// light at `light`, leaving a hair off the surface on the light's side.
fn shadow_rays(rays: &[Ray], light: Vec3, hit: impl Fn(&Ray) -> Option<(Vec3, Vec3)>) -> Vec<Ray> {
    let light = light.normalize();
    (rays.iter().filter_map(hit))
        .map(|(point, normal)| {
            let normal = if normal.dot(light) < 0.0 {
                -normal
            } else {
                normal
            };
            Ray {
                origin: point + 1e-4 * point.length().max(1.0) * normal,
                dir: light,
            }
        })
        .collect()
}

/// One object's triangles in both BVHs.
struct Both {
    ours: Triangles,
    theirs: CwBvh,
    /// obvhs's triangles in its leaf order.
    triangles: Vec<Triangle>,
}

impl Both {
    fn new(corners: &[[Vec3; 3]]) -> Both {
        let triangles: Vec<Triangle> = (corners.iter())
            .map(|c| Triangle {
                v0: c[0].into(),
                v1: c[1].into(),
                v2: c[2].into(),
            })
            .collect();
        let theirs = build_cwbvh_from_tris(
            &triangles,
            obvhs::BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        let triangles = (theirs.primitive_indices.iter())
            .map(|&i| triangles[i as usize])
            .collect();
        Both {
            ours: Triangles::new(corners),
            theirs,
            triangles,
        }
    }

    fn ours_nearest(&self, ray: &Ray) -> f32 {
        (self.ours.nearest(ray, 0.0, f32::INFINITY)).map_or(f32::INFINITY, |h| h.t)
    }

    fn theirs_nearest(&self, ray: &Ray) -> f32 {
        let ray = obvhs_ray(ray);
        let mut hit = RayHit::none();
        self.theirs
            .ray_traverse(ray, &mut hit, |ray, id| self.triangles[id].intersect(ray));
        hit.t
    }

    fn ours_occluded(&self, ray: &Ray) -> bool {
        (self.ours).walk(ray, 0.0, f32::INFINITY, true, |hit, _| Some(hit.t))
    }

    fn theirs_occluded(&self, ray: &Ray) -> bool {
        let ray = obvhs_ray(ray);
        !(self.theirs).ray_traverse_miss(ray, |ray, id| self.triangles[id].intersect(ray))
    }
}

fn obvhs_ray(ray: &Ray) -> obvhs::ray::Ray {
    obvhs::ray::Ray::new_inf(Vec3A::from(ray.origin), Vec3A::from(ray.dir))
}

fn bench_group<'c>(c: &'c mut Criterion, name: &str) -> BenchmarkGroup<'c, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    group
}

/// Time `query` over every ray, as one pass.
fn pass<T>(rays: &[Ray], query: impl Fn(&Ray) -> T) -> impl FnMut() {
    move || {
        for ray in rays {
            black_box(query(black_box(ray)));
        }
    }
}

fn bvh(c: &mut Criterion) {
    let patches = parse_bpt(TEAPOT_BPT).expect("the teapot parses");
    let teapot = PatchSurface::new(&patches, &Transform::default());
    let grid = Grid::new(teapot.patches(), teapot.grid());
    let corners = |positions: &[Vec3], faces: &[[u32; 3]]| -> Vec<[Vec3; 3]> {
        (faces.iter())
            .map(|f| f.map(|i| positions[i as usize]))
            .collect()
    };
    let teapot_triangles = Both::new(&corners(&grid.positions, &grid.faces));
    let (positions, faces) = torus(224);
    let torus_triangles = Both::new(&corners(&positions, &faces));
    let torus_mesh = Mesh::new(
        positions,
        faces,
        None,
        None::<Vec<Vec2>>,
        &Transform::default(),
    )
    .expect("a valid torus");
    let light = Vec3::new(0.5, 0.3, 1.0);
    let teapot_rays = primary_rays(256, 3.6, Vec3::new(0.25, 0.0, 1.5));
    let teapot_shadows = shadow_rays(&teapot_rays, light, |r| {
        (teapot.intersect(r, 0.0, f32::INFINITY)).map(|h| (h.point, h.normal))
    });
    let torus_rays = primary_rays(256, 1.5, Vec3::ZERO);
    let torus_shadows = shadow_rays(&torus_rays, light, |r| {
        (torus_mesh.intersect(r, 0.0, f32::INFINITY)).map(|h| (h.point, h.normal))
    });
    for (name, both, rays, shadows) in [
        (
            "teapot triangles",
            &teapot_triangles,
            &teapot_rays,
            &teapot_shadows,
        ),
        (
            "torus triangles",
            &torus_triangles,
            &torus_rays,
            &torus_shadows,
        ),
    ] {
        let occluded = shadows.iter().filter(|r| both.ours_occluded(r)).count();
        let agree = shadows
            .iter()
            .filter(|r| both.ours_occluded(r) == both.theirs_occluded(r));
        eprintln!(
            "{name}: {} primary rays, {} shadow rays ({occluded} occluded; the BVHs agree on {})",
            rays.len(),
            shadows.len(),
            agree.count()
        );
        let mut group = bench_group(c, &format!("{name}, nearest, {} rays", rays.len()));
        group.bench_function("hilight BVH", |b| {
            b.iter(pass(rays, |r| both.ours_nearest(r)))
        });
        group.bench_function("obvhs CWBVH", |b| {
            b.iter(pass(rays, |r| both.theirs_nearest(r)))
        });
        group.finish();
        let mut group = bench_group(
            c,
            &format!("{name}, any hit, {} shadow rays", shadows.len()),
        );
        group.bench_function("hilight BVH", |b| {
            b.iter(pass(shadows, |r| both.ours_occluded(r)))
        });
        group.bench_function("obvhs CWBVH", |b| {
            b.iter(pass(shadows, |r| both.theirs_occluded(r)))
        });
        group.finish();
    }
    let mut group = bench_group(c, &format!("teapot patches, {} rays", teapot_rays.len()));
    group.bench_function("nearest triangle only", |b| {
        b.iter(pass(&teapot_rays, |r| teapot_triangles.ours_nearest(r)))
    });
    group.bench_function("nearest, Newton on the patch", |b| {
        b.iter(pass(&teapot_rays, |r| {
            teapot.intersect(r, 0.0, f32::INFINITY)
        }))
    });
    group.bench_function("shadow rays, any hit, Newton on the patch", |b| {
        b.iter(pass(&teapot_shadows, |r| {
            teapot.occludes(r, 0.0, f32::INFINITY)
        }))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: the plotters backend needs system fonts this machine lacks.
    config = Criterion::default().without_plots();
    targets = bvh
}
criterion_main!(benches);
