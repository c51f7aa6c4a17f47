use super::*;

fn teapot() -> PatchSurface {
    PatchSurface::new(&parse_bpt(TEAPOT_BPT).unwrap(), &Transform::default())
}

/// Angle between unit vectors in degrees, sign-blind (orientation is free).
fn angle_deg(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b).abs()).to_degrees()
}

/// (u, v) on a 9×9 grid strictly inside the patch.
fn samples() -> impl Iterator<Item = (f64, f64)> {
    (1..10).flat_map(|i| (1..10).map(move |j| (i as f64 / 10.0, j as f64 / 10.0)))
}

#[test]
fn the_teapot_has_32_patches_and_a_fine_enough_grid() {
    let surface = teapot();
    assert_eq!(surface.patches().len(), 32);
    assert!(
        (GRID_RANGE.0..GRID_RANGE.1).contains(&surface.grid()),
        "{}",
        surface.grid()
    );
    assert_eq!(surface.triangle_count(), 32 * 2 * surface.grid().pow(2));
}

#[test]
fn bernstein_derivatives_match_finite_differences() {
    let patch = teapot().patches()[5];
    let (u, v, h) = (0.3, 0.7, 1e-6);
    let s = patch.eval(u, v);
    let du = (patch.eval(u + h, v).point - patch.eval(u - h, v).point) / (2.0 * h);
    let dv = (patch.eval(u, v + h).point - patch.eval(u, v - h).point) / (2.0 * h);
    assert!((s.du - du).length() < 1e-7 && (s.dv - dv).length() < 1e-7);
}

/// Rays aimed at known points of every patch (along the normal, from just
/// outside) recover the point's (u, v) and normal: the patch's, to < 1e-3°,
/// where the flat tessellation alone would be off by up to a few degrees.
#[test]
fn rays_at_known_points_recover_uv_and_normal() {
    let surface = teapot();
    let (mut worst_uv, mut worst_deg, mut checked) = (0f64, 0f64, 0);
    for (index, patch) in surface.patches().iter().enumerate() {
        for (u, v) in samples() {
            let Some(n) = patch.normal(u, v) else {
                continue;
            };
            let p = patch.eval(u, v).point;
            let ray = Ray {
                origin: (p + 1e-3 * n).as_vec3(),
                dir: (-n).as_vec3(),
            };
            let hit = surface
                .intersect(&ray, 0.0, f32::INFINITY)
                .expect("the ray hits");
            if (hit.point.as_dvec3() - p).length() > 1e-4 {
                continue; // another part of the teapot is in the way (there is none this close)
            }
            let uv = DVec3::new(hit.uv.x.into(), hit.uv.y.into(), 0.0);
            worst_uv = worst_uv.max((uv - DVec3::new(u, v, 0.0)).length());
            worst_deg = worst_deg.max(angle_deg(hit.normal.as_dvec3(), n));
            checked += 1;
            assert!(hit.uv.x >= 0.0 && hit.uv.x <= 1.0, "patch {index}");
        }
    }
    eprintln!("{checked} points: uv within {worst_uv:.1e}, normal within {worst_deg:.1e}°");
    assert!(checked > 32 * 70, "only {checked} points checked");
    assert!(worst_uv < 2e-5, "uv off by {worst_uv}");
    assert!(worst_deg < 1e-3, "normal off by {worst_deg}°");
}

/// (u, v) at 41 points along each edge of a patch, and across its middle.
fn edge_samples(k: usize) -> [(f64, f64); 5] {
    let s = k as f64 / 40.0;
    [(s, 0.0), (s, 1.0), (0.0, s), (1.0, s), (s, 0.5)]
}

/// Rays aimed at points sampled on every seam between patches and across
/// every patch, along the normal and from alternating sides, all hit
/// something at or before the point: the tessellation has no cracks. (The
/// teapot's open boundaries, its opening, the lid's rim, the spout's tip
/// and the handle's ends, are left out: an f32 ray aimed at an open edge
/// may pass it on the outside.)
#[test]
fn rays_aimed_at_every_seam_all_hit() {
    let surface = teapot();
    let patches = surface.patches();
    let edge_points: Vec<(usize, DVec3)> = (patches.iter().enumerate())
        .flat_map(|(i, patch)| {
            (0..=40).flat_map(move |k| {
                edge_samples(k)[..4]
                    .iter()
                    .map(move |&(u, v)| (i, patch.eval(u, v).point))
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    let on_seam = |index: usize, p: DVec3| {
        edge_points
            .iter()
            .any(|&(j, q)| j != index && (p - q).length() < 1e-9)
    };
    let (mut missed, mut aimed) = (Vec::new(), 0);
    for (index, patch) in patches.iter().enumerate() {
        for k in 0..=40 {
            for (side, (u, v)) in edge_samples(k).into_iter().enumerate() {
                let p = patch.eval(u, v).point;
                if side < 4 && !on_seam(index, p) {
                    continue;
                }
                aimed += 1;
                let n = patch.normal(u, v).unwrap();
                let sign = if (k + side) % 2 == 0 { 1.0 } else { -1.0 };
                let dir = -sign * n;
                let origin = p - 2.0 * dir;
                let ray = Ray {
                    origin: origin.as_vec3(),
                    dir: dir.as_vec3(),
                };
                if surface.intersect(&ray, 0.0, 2.0 + 1e-3).is_none() {
                    missed.push((index, u, v));
                }
            }
        }
    }
    assert!(aimed > 4000, "only {aimed} rays aimed");
    assert!(
        missed.is_empty(),
        "{} rays missed: {:?}",
        missed.len(),
        &missed[..missed.len().min(10)]
    );
}

#[test]
fn collapsed_edges_have_finite_normals() {
    let surface = teapot();
    for patch in surface.patches() {
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            for (u, v) in [(0.0, s), (1.0, s), (s, 0.0), (s, 1.0)] {
                let n = patch.normal(u, v).expect("every teapot edge has a normal");
                assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-12);
            }
        }
    }
    // Straight down onto the lid's knob and up into the bottom's centre.
    for (origin, dir) in [
        (Vec3::new(0.0, 0.0, 5.0), -Vec3::Z),
        (Vec3::new(0.0, 0.0, -5.0), Vec3::Z),
    ] {
        let hit = surface
            .intersect(&Ray { origin, dir }, 0.0, f32::INFINITY)
            .unwrap();
        assert!(
            hit.normal.is_finite() && hit.normal.z.abs() > 0.999,
            "{hit:?}"
        );
    }
}

#[test]
fn shadow_rays_leaving_the_surface_are_not_blocked_by_it() {
    let surface = teapot();
    let mut blocked = 0;
    for patch in &surface.patches()[4..12] {
        for (u, v) in samples() {
            let Some(n) = patch.normal(u, v) else {
                continue;
            };
            let p = patch.eval(u, v).point;
            // The body is convex-ish outward; leave along the normal, tilted.
            let out = if p.dot(n) > 0.0 { n } else { -n };
            let ray = Ray {
                origin: (p + 1e-4 * out).as_vec3(),
                dir: out.as_vec3(),
            };
            // Only the surface it leaves could block it this close (the handle
            // and spout join the body further than 1e-3 away from any sample).
            blocked += usize::from(surface.occludes(&ray, 0.0, 1e-3));
        }
    }
    assert_eq!(blocked, 0);
}

/// The shadow answer with the control-hull shortcut is the exact one,
/// Newton's on every triangle hit, on shadow rays from points all over the
/// teapot towards lights all around it, and on bounded intervals (the
/// shortcut must then hold at both ends); and the shortcut decides many of
/// the blocked rays.
#[test]
fn shadow_answers_with_the_hull_shortcut_are_newtons() {
    let surface = teapot();
    let exact = |ray: &Ray, t_max: f32| {
        (surface.triangles).walk(ray, 0.0, t_max, true, |hit, t_max| {
            surface
                .refine(ray, &hit, 0.0, t_max)
                .map(|found| found.t as f32)
        })
    };
    let (mut blocked, mut by_hull, mut rays) = (0, 0, 0);
    for (index, patch) in surface.patches().iter().enumerate() {
        for (u, v) in samples() {
            let Some(n) = patch.normal(u, v) else {
                continue;
            };
            let p = patch.eval(u, v).point;
            for k in 0..12 {
                let azimuth = (k as f64 + 0.37 * index as f64) * std::f64::consts::TAU / 12.0;
                let elevation: f64 = [0.2, 0.6, 1.1][k % 3];
                let light = DVec3::new(
                    elevation.cos() * azimuth.cos(),
                    elevation.cos() * azimuth.sin(),
                    elevation.sin(),
                );
                let out = if n.dot(light) > 0.0 { n } else { -n };
                let ray = Ray {
                    origin: (p + 1e-4 * p.length().max(1.0) * out).as_vec3(),
                    dir: light.as_vec3(),
                };
                let t_max = if k % 4 == 0 { 0.8 } else { f32::INFINITY };
                let answer = surface.occludes(&ray, 0.0, t_max);
                assert_eq!(answer, exact(&ray, t_max), "ray {ray:?}, t_max {t_max}");
                rays += 1;
                blocked += usize::from(answer);
                let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
                by_hull += usize::from(
                    answer
                        && (surface.triangles).walk(&ray, 0.0, t_max, true, |hit, t_max| {
                            let patch = surface.facets[hit.id as usize].patch as usize;
                            surface
                                .hull_within(patch, o, d, 0.0, t_max)
                                .then_some(hit.t)
                        }),
                );
            }
        }
    }
    assert!(
        blocked > rays / 10 && by_hull > blocked / 4,
        "{blocked} of {rays} rays blocked, {by_hull} by the hull: the test would prove little"
    );
}

#[test]
fn bpt_errors_name_the_problem() {
    let err = |text: &str| parse_bpt(text).unwrap_err().0;
    assert!(err("").contains("ends before the number"));
    assert!(err("1\n2 3").contains("only bicubic"));
    assert!(err("1\n3 3\n0 0 0").contains("control point 1 of patch 0"));
    assert!(err("1\n3 3\n0 0 x").contains("`x`"));
    assert!(err("0").contains("whole number"));
}

/// The OBJ written for the peers is the grid the intersection is seeded
/// from, loads as a mesh, and shades with the patches' normals: a ray at a
/// patch point hits the mesh there, with the mesh's interpolated normal
/// within a fraction of a degree of the patch's own.
#[test]
fn the_grid_written_as_obj_is_the_teapot_with_its_normals() {
    let surface = teapot();
    let cells = surface.grid();
    let grid = Grid::new(surface.patches(), cells);
    assert_eq!(grid.faces.len(), surface.triangle_count());
    assert_eq!(grid.positions.len(), 32 * (cells + 1).pow(2));
    let mut obj = tempfile::NamedTempFile::new().unwrap();
    grid.write_obj(surface.patches(), &mut obj).unwrap();
    let mesh = super::super::mesh::Mesh::load(obj.path(), &Transform::default()).unwrap();
    assert_eq!(mesh.triangle_count(), surface.triangle_count());
    let (mut worst_deg, mut checked) = (0f64, 0);
    for patch in surface.patches() {
        for (u, v) in samples() {
            let Some(n) = patch.normal(u, v) else {
                continue;
            };
            let p = patch.eval(u, v).point;
            let ray = Ray {
                origin: (p + 1e-2 * n).as_vec3(),
                dir: (-n).as_vec3(),
            };
            let hit = mesh.intersect(&ray, 0.0, f32::INFINITY).unwrap();
            if (hit.point.as_dvec3() - p).length() > 1e-3 {
                continue; // another part of the teapot is in the way
            }
            worst_deg = worst_deg.max(angle_deg(hit.normal.as_dvec3(), n));
            checked += 1;
        }
    }
    assert!(checked > 32 * 70, "only {checked} points checked");
    assert!(worst_deg < 0.5, "the mesh's normal is off by {worst_deg}°");
}

/// Shadow rays from neighbouring points of the surface towards one light,
/// as a frame casts them, answer in packets as each alone, Newton's
/// refinement of the triangles around their origins included.
#[test]
fn shadow_rays_in_packets_answer_as_each_alone() {
    let surface = teapot();
    let (mut blocked, mut rays) = (0, 0);
    for (index, patch) in surface.patches().iter().enumerate() {
        let azimuth = index as f64 * 0.9;
        let light = DVec3::new(0.8 * azimuth.cos(), 0.8 * azimuth.sin(), 0.6);
        let segments: Vec<Segment> = samples()
            .filter_map(|(u, v)| {
                let n = patch.normal(u, v)?;
                let p = patch.eval(u, v).point;
                let out = if n.dot(light) > 0.0 { n } else { -n };
                let ray = Ray {
                    origin: (p + 1e-4 * p.length().max(1.0) * out).as_vec3(),
                    dir: light.as_vec3(),
                };
                let t_max = if rays % 3 == 0 { 0.8 } else { f32::INFINITY };
                Some(Segment {
                    ray,
                    t_min: 0.0,
                    t_max,
                })
            })
            .collect();
        for packet in segments.chunks(PACKET) {
            let open = if index % 4 == 0 {
                0b0111_1101
            } else {
                u32::MAX
            };
            let answers = surface.occludes_packet(packet, open);
            for (k, s) in packet.iter().enumerate() {
                let alone = open & (1 << k) != 0 && surface.occludes(&s.ray, s.t_min, s.t_max);
                assert_eq!(answers & (1 << k) != 0, alone, "patch {index}, {s:?}");
                blocked += usize::from(alone);
                rays += 1;
            }
            assert_eq!(answers >> packet.len(), 0, "a lane with no ray");
        }
    }
    assert!(blocked > 100 && blocked + 100 < rays, "{blocked} of {rays}");
}
