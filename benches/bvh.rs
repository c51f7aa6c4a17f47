//! BVH speed: rays per second (one thread) on the Utah teapot (tessellation
//! BVH + Newton refinement on the patches) and on a 100k-triangle torus
//! mesh. Run with `cargo bench --bench bvh`; the figures are quoted in
//! docs/objects.md.

use glam::{Vec2, Vec3};
use hilight::math::transform::Transform;
use hilight::trace::bezier::{PatchSurface, TEAPOT_BPT, parse_bpt};
use hilight::trace::mesh::Mesh;
use hilight::trace::ray::{Hit, Ray};
use std::f32::consts::TAU;
use std::time::Instant;

/// A torus of `n`×`n` quads (2n² triangles), radii 1 and 0.4, axis z.
fn torus(n: usize) -> Mesh {
    let mut positions = Vec::new();
    let mut uvs = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (TAU * i as f32 / n as f32, TAU * j as f32 / n as f32);
            let r = 1.0 + 0.4 * b.cos();
            positions.push(Vec3::new(r * a.cos(), r * a.sin(), 0.4 * b.sin()));
            uvs.push(Vec2::new(i as f32 / n as f32, j as f32 / n as f32));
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
    Mesh::new(positions, faces, None, Some(uvs), &Transform::default()).expect("a valid torus")
}

/// Orthographic rays on a `side`² grid over [−extent, extent]², tilted so
/// that they are not axis-aligned.
fn rays(side: usize, extent: f32, center: Vec3) -> Vec<Ray> {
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

fn measure(name: &str, rays: &[Ray], intersect: impl Fn(&Ray) -> Option<Hit>) {
    let start = Instant::now();
    let hits = rays.iter().filter(|r| intersect(r).is_some()).count();
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{name}: {:.2} Mrays/s ({} rays, {:.0}% hit, {:.3} s)",
        rays.len() as f64 / seconds / 1e6,
        rays.len(),
        100.0 * hits as f64 / rays.len() as f64,
        seconds
    );
}

fn main() {
    let start = Instant::now();
    let patches = parse_bpt(TEAPOT_BPT).expect("the teapot parses");
    let teapot = PatchSurface::new(&patches, &Transform::default());
    println!(
        "teapot: {} patches, grid {}, {} triangles, built in {:.1} ms",
        patches.len(),
        teapot.grid(),
        teapot.triangle_count(),
        start.elapsed().as_secs_f64() * 1e3
    );
    let start = Instant::now();
    let mesh = torus(224);
    println!(
        "torus mesh: {} triangles, built in {:.1} ms",
        mesh.triangle_count(),
        start.elapsed().as_secs_f64() * 1e3
    );
    let teapot_rays = rays(1024, 3.6, Vec3::new(0.25, 0.0, 1.5));
    let torus_rays = rays(1024, 1.5, Vec3::ZERO);
    for _ in 0..2 {
        measure("teapot (BVH + Newton on the patch)", &teapot_rays, |r| {
            teapot.intersect(r, 0.0, f32::INFINITY)
        });
        measure("torus mesh (100k triangles)", &torus_rays, |r| {
            mesh.intersect(r, 0.0, f32::INFINITY)
        });
    }
}
