//! Bicubic Bézier patches (Blinn 1977 renders such surfaces), among them
//! the Utah teapot, intersected exactly through a fine tessellation.
//!
//! The method: every patch is tessellated into a uniform grid of
//! triangles (the same grid on every patch of a set, so shared patch edges
//! give identical vertices and the tessellation has no cracks) held in one
//! BVH. A ray's triangle hit seeds Newton's iteration on the exact ray–patch
//! equation `o + t·d = S(u, v)` from the triangle's interpolated (u, v);
//! the point, the normal `S_u × S_v` and (u, v) of the hit are the patch's,
//! not the triangle's. The grid is chosen so that the triangles stay within
//! [`CHORD_TOLERANCE`] of the surface; it only seeds the iteration and
//! bounds how far the silhouette may shrink. Newton's result is accepted
//! when it converges inside the patch; otherwise (rare: near a collapsed
//! edge) the triangle's point is kept, with the patch's normal at its (u, v).
//!
//! Collapsed edges (the teapot's lid top and bottom centre, where a whole
//! row of control points is one point) have S_u × S_v = 0: the normal there
//! is taken a hair (1e-6 in u and v) inside the patch, where it is defined
//! and within 1e-4° of its limit.
//!
//! Orientation follows S_u × S_v, which a patch set need not keep
//! consistent: the renderer shades patches from both sides.
//!
//! # Patch files (BPT)
//!
//! Text: the number of patches, then for each patch its degrees `3 3` and
//! its 16 control points `x y z`, row by row (4 rows of 4; the row index is
//! u, the column v). Whitespace and line breaks are free; `#` starts a
//! comment that runs to the end of the line. `assets/teapot.bpt` is one.

use super::bvh::{Aabb, PACKET};
use super::ray::{Hit, Ray, Segment};
use super::triangle::{TriangleHit, Triangles};
use crate::math::transform::Transform;
use crate::scene::PatchSource;
use glam::{DVec3, Vec2, Vec3};

mod grid;
pub use grid::Grid;

/// Newell's 32-patch Utah teapot (1975), z up, in BPT form.
pub const TEAPOT_BPT: &str = include_str!("../../assets/teapot.bpt");

/// The tessellation keeps within this fraction of the patch set's bounding
/// diagonal of the surface (a bound from the control net's second
/// differences).
pub const CHORD_TOLERANCE: f64 = 2e-4;
/// Grid cells per patch side, at least and at most.
pub const GRID_RANGE: (usize, usize) = (4, 64);
/// Newton iterations at most.
const NEWTON_STEPS: usize = 8;

/// The patches of a patch set: the built-in teapot ([`TEAPOT_BPT`]) or a
/// BPT file, read with the size limit of [`crate::input::BPT_LIMIT`].
pub fn load_patches(source: &PatchSource) -> Result<Vec<Patch>, PatchError> {
    match source {
        PatchSource::Teapot => parse_bpt(TEAPOT_BPT),
        PatchSource::File(path) => {
            let text = crate::input::read_text(path, crate::input::BPT_LIMIT, "a BPT file")
                .map_err(|e| PatchError(e.to_string()))?;
            parse_bpt(&text).map_err(|e| PatchError(format!("{}: {}", path.display(), e.0)))
        }
    }
}

/// One bicubic patch: `points[i][j]`, i along u, j along v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// The 4×4 control points.
    pub points: [[DVec3; 4]; 4],
}

/// A patch's point and first derivatives at (u, v).
#[derive(Clone, Copy, Debug)]
pub struct PatchPoint {
    /// S(u, v).
    pub point: DVec3,
    /// ∂S/∂u.
    pub du: DVec3,
    /// ∂S/∂v.
    pub dv: DVec3,
}

/// The cubic Bernstein polynomials and their derivatives at t.
fn bernstein(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * (s - 2.0 * t),
            3.0 * t * (2.0 * s - t),
            3.0 * t * t,
        ],
    )
}

impl Patch {
    /// S, S_u and S_v at (u, v).
    pub fn eval(&self, u: f64, v: f64) -> PatchPoint {
        let ((bu, dbu), (bv, dbv)) = (bernstein(u), bernstein(v));
        let mut out = PatchPoint {
            point: DVec3::ZERO,
            du: DVec3::ZERO,
            dv: DVec3::ZERO,
        };
        for (i, row) in self.points.iter().enumerate() {
            // Sum along v first: on a shared edge (u = 0 or 1) the other
            // rows get weight exactly 0, so neighbours evaluate bit-identically.
            let (mut along, mut along_dv) = (DVec3::ZERO, DVec3::ZERO);
            for (j, p) in row.iter().enumerate() {
                along += bv[j] * *p;
                along_dv += dbv[j] * *p;
            }
            out.point += bu[i] * along;
            out.du += dbu[i] * along;
            out.dv += bu[i] * along_dv;
        }
        out
    }

    /// The unit normal S_u × S_v at (u, v); at a collapsed edge, a hair
    /// inside the patch. None where the patch has no normal at all.
    pub fn normal(&self, u: f64, v: f64) -> Option<DVec3> {
        self.normal_at(&self.eval(u, v), u, v, self.size())
    }

    /// [`Patch::normal`] at (u, v) from `at` = S(u, v) already evaluated
    /// there and the patch's [`Patch::size`], so that a hit reuses Newton's
    /// last evaluation.
    fn normal_at(&self, at: &PatchPoint, u: f64, v: f64, size: f64) -> Option<DVec3> {
        // |S_u × S_v| is compared with the patch's size squared: on a
        // collapsed edge a derivative is 0 up to rounding (~1e-16 of the
        // size), whose cross product would point anywhere.
        let defined = |s: &PatchPoint| {
            let n = s.du.cross(s.dv);
            (n.length() > 1e-10 * size * size).then(|| n.normalize())
        };
        let inside = |x: f64| x.clamp(1e-6, 1.0 - 1e-6);
        defined(at).or_else(|| defined(&self.eval(inside(u), inside(v))))
    }

    /// The diagonal of the control points' box.
    fn size(&self) -> f64 {
        let (lo, hi) = (self.points.iter().flatten())
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        (hi - lo).length()
    }

    /// A bound on the distance between the patch and its uniform grid of
    /// n×n cells, each split into two triangles: (h²/8)·(M_uu + 2·M_uv + M_vv)
    /// with h = 1/n and M the bounds on the second derivatives from the
    /// control net (6·|Δ²|, 9·|ΔuΔv|).
    fn chord_error(&self, n: usize) -> f64 {
        let p = &self.points;
        let (mut uu, mut vv, mut uv) = (0f64, 0f64, 0f64);
        for k in 0..2 {
            for (a, row) in p.iter().enumerate() {
                uu = uu.max((p[k + 2][a] - 2.0 * p[k + 1][a] + p[k][a]).length());
                vv = vv.max((row[k + 2] - 2.0 * row[k + 1] + row[k]).length());
            }
        }
        for pair in p.windows(2) {
            for j in 0..3 {
                let twist = pair[1][j + 1] - pair[1][j] - pair[0][j + 1] + pair[0][j];
                uv = uv.max(twist.length());
            }
        }
        let h = 1.0 / n as f64;
        h * h / 8.0 * (6.0 * uu + 18.0 * uv + 6.0 * vv)
    }
}

/// Why a patch set could not be read.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{0}")]
pub struct PatchError(pub String);

/// Parse a BPT text (see the module doc).
pub fn parse_bpt(text: &str) -> Result<Vec<Patch>, PatchError> {
    let mut tokens = text
        .lines()
        .map(|line| line.split('#').next().unwrap_or(""))
        .flat_map(str::split_whitespace);
    let mut next = |what: &str| {
        let token = tokens
            .next()
            .ok_or_else(|| PatchError(format!("the file ends before {what}")))?;
        token
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| PatchError(format!("`{token}` is not a finite number ({what})")))
    };
    let count = next("the number of patches")?;
    if count < 1.0 || count.fract() != 0.0 || count > 1e6 {
        return Err(PatchError(format!(
            "the number of patches must be a whole number in 1..=1000000, not {count}"
        )));
    }
    let mut patches = Vec::with_capacity(count as usize);
    for index in 0..count as usize {
        let degrees = (next(&format!("patch {index}'s degrees"))?, next("")?);
        if degrees != (3.0, 3.0) {
            return Err(PatchError(format!(
                "patch {index} has degrees {} {}: only bicubic patches (3 3) are supported",
                degrees.0, degrees.1
            )));
        }
        let mut points = [[DVec3::ZERO; 4]; 4];
        for (k, point) in points.iter_mut().flatten().enumerate() {
            let what = format!("control point {k} of patch {index}");
            *point = DVec3::new(next(&what)?, next(&what)?, next(&what)?);
        }
        patches.push(Patch { points });
    }
    // More patches than the count declares, or any other text, means the
    // file is not what its count says: refused rather than half read.
    if let Some(token) = tokens.next() {
        return Err(PatchError(format!(
            "`{token}` after the last of the {count} patches the file declares: \
             the count (the first number) must match the patches given"
        )));
    }
    Ok(patches)
}

/// Which patch a tessellation triangle comes from, and its corners' (u, v).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Facet {
    patch: u32,
    uv: [Vec2; 3],
}

/// A set of patches ready to intersect.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchSurface {
    patches: Vec<Patch>,
    /// Each patch's [`Patch::size`], which every normal compares with.
    sizes: Vec<f64>,
    facets: Vec<Facet>,
    triangles: Triangles,
    grid: usize,
}

impl PatchSurface {
    /// The patches transformed by `transform` (affine maps commute with
    /// Bézier evaluation, so the control points are transformed) and
    /// tessellated.
    pub fn new(patches: &[Patch], transform: &Transform) -> PatchSurface {
        let matrix = transform.matrix();
        let patches: Vec<Patch> = (patches.iter())
            .map(|p| Patch {
                points: p.points.map(|row| row.map(|q| matrix.transform_point3(q))),
            })
            .collect();
        let hull = control_box(&patches);
        let diagonal = (hull.max - hull.min).as_dvec3().length();
        let tolerance = CHORD_TOLERANCE * diagonal.max(f64::MIN_POSITIVE);
        let cells = (GRID_RANGE.0..GRID_RANGE.1)
            .find(|&n| patches.iter().all(|p| p.chord_error(n) <= tolerance))
            .unwrap_or(GRID_RANGE.1);
        let grid = Grid::new(&patches, cells);
        let corners: Vec<[Vec3; 3]> = (grid.faces.iter())
            .map(|face| face.map(|i| grid.positions[i as usize]))
            .collect();
        let facets = (grid.faces.iter().enumerate())
            .map(|(index, face)| Facet {
                patch: grid.patch_of_face(index) as u32,
                uv: face.map(|i| grid.uvs[i as usize]),
            })
            .collect();
        PatchSurface {
            triangles: Triangles::new(&corners),
            sizes: patches.iter().map(Patch::size).collect(),
            patches,
            facets,
            grid: cells,
        }
    }

    /// Grid cells per patch side of the tessellation.
    pub fn grid(&self) -> usize {
        self.grid
    }

    /// The patches (transformed).
    pub fn patches(&self) -> &[Patch] {
        &self.patches
    }

    /// How many triangles seed the intersection.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The box of every control point, which holds the surface (the convex
    /// hull property); the tessellation's may leave out a chord's bulge.
    pub fn bounds(&self) -> Aabb {
        control_box(&self.patches)
    }

    /// Nearest hit with t in (t_min, t_max): the patch's point, normal and
    /// (u, v).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut nearest = None;
        self.triangles.walk(ray, t_min, t_max, false, |hit, t_max| {
            let found = self.refine(ray, &hit, t_min, t_max)?;
            nearest = Some((hit, found));
            Some(found.t as f32)
        });
        nearest.map(|(hit, found)| self.surface_at(&hit, &found))
    }

    /// Whether the surface lies on the ray with t in (t_min, t_max): the
    /// first refined hit in range ends the walk, and no hit's point or
    /// normal is computed.
    ///
    /// A triangle hit in range is refused only when Newton's iteration
    /// converges on the patch outside (t_min, t_max) (if it does not
    /// converge, the triangle's own t stands). So where the whole patch,
    /// its control points' hull, lies within the range along the ray, the
    /// answer is yes without the iteration: the same answer as the
    /// refinement's, sooner (the teapot's shadows fall from one patch onto
    /// another, mostly).
    pub fn occludes(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
        self.triangles.walk(ray, t_min, t_max, true, |hit, t_max| {
            self.blocks(ray, (o, d), &hit, t_min, t_max)
                .then_some(hit.t)
        })
    }

    /// [`PatchSurface::occludes`] for each of `segments` whose bit is set
    /// in `open`, the rays walking together: the mask of those blocked.
    #[inline(always)]
    pub fn occludes_packet(&self, segments: &[Segment], open: u32) -> u32 {
        let mut rays = [(DVec3::ZERO, DVec3::ZERO); PACKET];
        for (f64s, s) in rays.iter_mut().zip(segments) {
            *f64s = (s.ray.origin.as_dvec3(), s.ray.dir.as_dvec3());
        }
        self.triangles.any_packet(segments, open, |k, hit, t_max| {
            let Segment { ray, t_min, .. } = &segments[k];
            self.blocks(ray, rays[k], &hit, *t_min, t_max)
        })
    }

    /// Whether the patch of triangle hit `hit` lies on `ray` (o and d in
    /// f64) within (t_min, t_max), as [`PatchSurface::occludes`] decides.
    fn blocks(
        &self,
        ray: &Ray,
        (o, d): (DVec3, DVec3),
        hit: &TriangleHit,
        t_min: f32,
        t_max: f32,
    ) -> bool {
        let patch = self.facets[hit.id as usize].patch as usize;
        self.hull_within(patch, o, d, t_min, t_max) || self.refine(ray, hit, t_min, t_max).is_some()
    }

    /// Whether every t at which the ray o + t·d could meet `patch`, as
    /// [`newton`] accepts a hit, is within (t_min, t_max) once rounded to
    /// f32. Newton's hit has |o + t·d − S(u, v)| ≤ 1e-12·(1 + |S|) with
    /// (u, v) within 1e-9 of the patch, so t·|d|² = (S − o)·d + r·d with S
    /// within 1e-9·6·size of the control points' hull (|S_u|, |S_v| ≤
    /// 3·size): t·|d|² lies within `margin` of the range of (p − o)·d over
    /// the control points p, with a margin 10⁻⁷·(1 + size + |o| + max |p|)·|d|,
    /// above those errors and the rounding of these sums by orders of
    /// magnitude.
    fn hull_within(&self, patch: usize, o: DVec3, d: DVec3, t_min: f32, t_max: f32) -> bool {
        let (mut lo, mut hi, mut farthest) = (f64::INFINITY, f64::NEG_INFINITY, 0f64);
        for p in self.patches[patch].points.iter().flatten() {
            let along = (*p - o).dot(d);
            lo = lo.min(along);
            hi = hi.max(along);
            farthest = farthest.max(p.length_squared());
        }
        let length_squared = d.length_squared();
        let scale = 1.0 + self.sizes[patch] + o.length() + farthest.sqrt();
        let margin = 1e-7 * scale * length_squared.sqrt();
        let (first, last) = (
            (lo - margin) / length_squared,
            (hi + margin) / length_squared,
        );
        // Rounding to f32 is monotonic: every t in [first, last] rounds
        // into the range if both ends do.
        (first as f32) > t_min && (last as f32) < t_max
    }

    /// The patch hit seeded by a triangle hit, if within (t_min, t_max).
    fn refine(&self, ray: &Ray, hit: &TriangleHit, t_min: f32, t_max: f32) -> Option<Refined> {
        let facet = &self.facets[hit.id as usize];
        let patch = &self.patches[facet.patch as usize];
        let [a, b, c] = facet.uv;
        let seed = ((1.0 - hit.b1 - hit.b2) * a + hit.b1 * b + hit.b2 * c).as_dvec2();
        let found = newton(patch, ray, f64::from(hit.t), seed.x, seed.y).unwrap_or(Refined {
            t: f64::from(hit.t),
            u: seed.x.clamp(0.0, 1.0),
            v: seed.y.clamp(0.0, 1.0),
            at: None,
        });
        let t32 = found.t as f32;
        (t32 > t_min && t32 < t_max).then_some(found)
    }

    /// The hit's point, normal and (u, v) on the patch of the triangle hit
    /// that `found` refined.
    fn surface_at(&self, hit: &TriangleHit, found: &Refined) -> Hit {
        let facet = &self.facets[hit.id as usize];
        let patch = &self.patches[facet.patch as usize];
        let (u, v) = (found.u, found.v);
        let at = found.at.unwrap_or_else(|| patch.eval(u, v));
        let normal = patch
            .normal_at(&at, u, v, self.sizes[facet.patch as usize])
            .unwrap_or_else(|| triangle_normal(patch, facet));
        Hit {
            t: found.t as f32,
            point: at.point.as_vec3(),
            normal: normal.as_vec3(),
            uv: Vec2::new(u as f32, v as f32),
        }
    }
}

/// A ray–patch hit: the ray's t, the patch's (u, v), and S there if
/// Newton's last step evaluated it at exactly this (u, v).
#[derive(Clone, Copy, Debug)]
struct Refined {
    t: f64,
    u: f64,
    v: f64,
    at: Option<PatchPoint>,
}

/// The box of every control point (the convex hull property: it holds the surface).
fn control_box(patches: &[Patch]) -> Aabb {
    let points: Vec<Vec3> = patches
        .iter()
        .flat_map(|p| p.points.iter().flatten().map(|q| q.as_vec3()))
        .collect();
    Aabb::of(&points)
}

/// The flat normal of a facet's patch corners (where the patch has none).
fn triangle_normal(patch: &Patch, facet: &Facet) -> DVec3 {
    let [a, b, c] = facet
        .uv
        .map(|uv| patch.eval(uv.x.into(), uv.y.into()).point);
    (b - a).cross(c - a).normalize_or(DVec3::Z)
}

/// Solve o + t·d = S(u, v) by Newton's method from (t, u, v), in f64: the
/// hit once the residual is below 1e-12 of the point's size with (u, v) in
/// the patch, None if it does not converge there. Seeded from the
/// tessellation, it converges in two or three steps; the evaluation that
/// finds the residual small is returned with the hit, which saves the
/// hit's point and normal two more (docs/speed.md).
fn newton(patch: &Patch, ray: &Ray, mut t: f64, mut u: f64, mut v: f64) -> Option<Refined> {
    let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    for _ in 0..NEWTON_STEPS {
        let s = patch.eval(u, v);
        let residual = o + t * d - s.point;
        if residual.length() <= 1e-12 * (1.0 + s.point.length()) {
            let inside = |x: f64| (-1e-9..=1.0 + 1e-9).contains(&x);
            if !(inside(u) && inside(v)) {
                return None;
            }
            let (cu, cv) = (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0));
            // Clamped onto the edge, S must be evaluated again there.
            let at = (cu == u && cv == v).then_some(s);
            return Some(Refined {
                t,
                u: cu,
                v: cv,
                at,
            });
        }
        // J·(Δt, Δu, Δv) = −residual with J = [d, −S_u, −S_v], by Cramer's rule.
        let (c1, c2, rhs) = (-s.du, -s.dv, -residual);
        let det = d.dot(c1.cross(c2));
        if det.abs() <= 1e-300 {
            return None;
        }
        t += rhs.dot(c1.cross(c2)) / det;
        u += d.dot(rhs.cross(c2)) / det;
        v += d.dot(c1.cross(rhs)) / det;
        if !(u.is_finite()
            && v.is_finite()
            && (-0.5..=1.5).contains(&u)
            && (-0.5..=1.5).contains(&v))
        {
            return None;
        }
    }
    None
}

#[cfg(test)]
mod tests;
