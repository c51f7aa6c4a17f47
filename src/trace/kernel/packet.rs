//! The orthographic-sphere kernel (the paper's case: one sphere, the eye
//! and every light at infinity): 8 pixels per SIMD packet, without the
//! object list, the shadow test, the (u, v) or a per-pixel F, each lane the
//! general kernel's arithmetic so that each pixel is the same to the bit.

use super::coverage::Disc;
use super::crescent::Crescent;
use super::general::filtered_reflected;
use super::visibility::RingRow;
use super::{Renderer, reflected};
use crate::brdf::{F32x8, F64x4, Geometry, HalfVector, LobeTerms, M32x8, Real, TermsUsed, Vector3};
use crate::plan::{CRESCENT_STEPS, FramePlan};
use crate::scene::SpecularFilter;
use crate::trace::footprint::{sphere_normal_variance, sphere_variance_scale};
use crate::trace::ray::Ray;
use crate::trace::sampling::pixel_hash;
use crate::trace::shapes::{sphere_candidate, sphere_roots};
use glam::Vec3;

/// SIMD lanes per packet: pixels traced and shaded together.
pub(super) const LANES: usize = 8;

/// One sample of a packet's pixels: the sphere's unit normal in each lane
/// whose ray hits it (0 elsewhere), and which lanes hit, bit `i` for lane
/// `i`: what the trace-once cache keeps ([`super::visibility`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct PacketSample {
    normal: [[f32; LANES]; 3],
    pub(super) hit: u8,
}

impl PacketSample {
    /// A sample whose first lane alone hit, at the unit `normal`.
    #[inline(always)]
    fn one(normal: Vec3) -> PacketSample {
        PacketSample::of([normal])
    }

    /// A sample whose first lanes (at most 8) hit, at the unit `normals`.
    #[inline(always)]
    fn of(normals: impl IntoIterator<Item = Vec3>) -> PacketSample {
        let mut sample = PacketSample {
            normal: [[0.0; LANES]; 3],
            hit: 0,
        };
        for (i, normal) in normals.into_iter().take(LANES).enumerate() {
            for (axis, value) in sample.normal.iter_mut().zip(normal.to_array()) {
                axis[i] = value;
            }
            sample.hit |= 1 << i;
        }
        sample
    }

    /// 1 in each lane that hit, 0 elsewhere.
    #[inline(always)]
    fn hits(&self) -> F32x8 {
        F32x8::new(std::array::from_fn(|i| f32::from(self.hit >> i & 1)))
    }
}

/// The one sphere of the orthographic-sphere kernel, traced a packet at a
/// time; nothing of it depends on the frame.
pub(super) struct Sphere<'r> {
    renderer: &'r Renderer<'r>,
    center: Vec3,
    radius: f32,
}

/// A light of the orthographic-sphere kernel: its per-frame constants in
/// every lane.
struct PacketLight<'r> {
    /// Its index in the frame.
    index: usize,
    l: Vector3<F32x8>,
    half: HalfVector<F32x8>,
    radiance: Vector3<F32x8>,
    /// F of each model.
    fresnel: &'r [f32],
}

/// The orthographic-sphere kernel's per-frame constants: E, each model's
/// ambient part, and each light's L, H, radiance and F (for the one
/// object).
pub(super) struct OrthographicSphere<'r> {
    sphere: Sphere<'r>,
    frame: &'r FramePlan,
    eye: Vector3<F32x8>,
    ambient: Vec<Vector3<F32x8>>,
    lights: Vec<PacketLight<'r>>,
    /// The lobe terms the sphere's models use.
    terms: TermsUsed,
    /// Where the lobes are filtered over the footprint: the ray direction
    /// and the hit point's change per pixel, the same in every pixel.
    footprint: Option<(Vector3<F32x8>, [Vector3<F32x8>; 2])>,
}

impl<'r> OrthographicSphere<'r> {
    pub(super) fn new(
        renderer: &'r Renderer<'r>,
        frame: &'r FramePlan,
        center: Vec3,
        radius: f32,
    ) -> Self {
        let eye = Vector3::splat(-renderer.plan.basis.forward);
        let lights = frame
            .lights
            .iter()
            .enumerate()
            // The kernel is chosen only where every light is at infinity, so
            // every light has its F hoisted; a light without one is no light.
            .filter_map(|(index, light)| {
                let fresnel = light.fresnel.as_ref()?.first()?.as_slice();
                let l = Vector3::splat(light.direction);
                Some(PacketLight {
                    index,
                    l,
                    half: HalfVector::new(l, eye),
                    radiance: Vector3::splat(light.radiance),
                    fresnel,
                })
            })
            .collect();
        let footprint = (renderer.plan.specular_filter == SpecularFilter::Footprint).then(|| {
            let (width, height) = (renderer.scene.width, renderer.scene.height);
            let changes = renderer.rays.differentials(0.0, 0.0, width, height).origin;
            let forward = Vector3::splat(renderer.plan.basis.forward);
            (forward, changes.map(Vector3::splat))
        });
        let ambient = (renderer.plan.shaders[0].iter())
            .map(|shader| Vector3::splat(shader.ambient()))
            .collect();
        OrthographicSphere {
            sphere: Sphere::new(renderer, center, radius),
            frame,
            eye,
            ambient,
            lights,
            terms: renderer.plan.terms[0],
            footprint,
        }
    }

    /// Pixels (x0, y) to (x0 + 7, y), or as many as `coverage` holds, into
    /// `out` and `coverage`, whatever they held overwritten: each lane
    /// the same hit as the general kernel's (the same f32 ray, the same f64
    /// sphere solution) and the same arithmetic, so the same pixel to the
    /// bit, without the object list, the shadow test, the (u, v) or a
    /// per-pixel F. Each sample traced, or taken from `cached` (the
    /// packet's samples traced earlier). Inlined, like everything it calls,
    /// into the row that [`Level::run`](crate::math::simd::Level::run) compiles
    /// for the CPU's level.
    #[inline(always)]
    fn packet(
        &self,
        (x0, y): (u32, u32),
        out: &mut [Vec3],
        coverage: &mut [f32],
        cached: Option<&[PacketSample]>,
        scratch: &mut Scratch,
    ) {
        let Scratch { sums, traced } = scratch;
        let samples = self.sphere.renderer.samples();
        let packet = match cached {
            Some(cached) => cached,
            None => {
                let hashes = self.sphere.hashes(self.frame.seed, x0, y);
                traced.clear();
                traced.extend(
                    (0..samples).map(|k| (self.sphere).trace(&hashes, x0, y, k, coverage.len())),
                );
                traced.as_slice()
            }
        };
        // A packet no sample hits (a third of the paper's frame) is black
        // and transparent, as shading it would leave it, without shading.
        if packet.iter().all(|sample| sample.hit == 0) {
            out.fill(Vec3::ZERO);
            coverage.fill(0.0);
            return;
        }
        sums.clear();
        sums.extend(self.ambient.iter().map(|_| Vector3::splat(Vec3::ZERO)));
        let mut hits = F32x8::ZERO;
        for sample in packet {
            hits = hits + sample.hits();
            self.shade(sample, samples, Part::All, sums);
        }
        // The mean, weighed as `average` weighs a scalar pixel's values.
        let count = F32x8::splat(samples as f32);
        if samples > 1 {
            let weight = F32x8::ONE / count;
            sums.iter_mut().for_each(|sum| *sum = *sum * weight);
        }
        store(sums, out);
        let lanes = coverage.len();
        coverage.copy_from_slice(&(hits / count).to_array()[..lanes]);
    }
}

/// Which part of its pixels' radiance a packet of samples gives.
#[derive(Clone, Copy)]
enum Part<'c> {
    /// The ambient and every light: samples over the pixels' squares.
    All,
    /// The ambient and every light but those of `crescents`, which are
    /// integrated along their crescents apart: a refined pixel's square.
    Square { crescents: &'c [Crescent] },
    /// Frame light `light` alone, each lane's value times its `weight`:
    /// samples along that light's crescent ([`Crescent::samples`]).
    Crescent { light: usize, weight: F32x8 },
}

/// Samples of one pixel along a light's crescent, 8 a packet.
pub(super) struct AlongCrescent {
    light: usize,
    sample: PacketSample,
    weight: F32x8,
}

impl OrthographicSphere<'_> {
    /// Add every model's radiance at each lane of `sample` that hit, one of
    /// `cells` samples of its pixel, into `sums`: the `part` asked for, its
    /// ambient, then each light that lights some lane, in the scalar
    /// kernel's order (a light that lights no lane would add 0, and no sum
    /// is −0, so leaving it out changes no bit).
    #[inline(always)]
    fn shade(&self, sample: &PacketSample, cells: u32, part: Part, sums: &mut [Vector3<F32x8>]) {
        let hit = sample.hits().eq(F32x8::ONE);
        if !hit.any() {
            return;
        }
        let shaders = &self.sphere.renderer.plan.shaders[0];
        if !matches!(part, Part::Crescent { .. }) {
            for (sum, ambient) in sums.iter_mut().zip(&self.ambient) {
                *sum = *sum + masked(hit, *ambient);
            }
        }
        let [nx, ny, nz] = sample.normal.map(F32x8::new);
        let n = Vector3::new(nx, ny, nz);
        // The general kernel's σ² for the sphere, lane by lane.
        let sigma2 = self.footprint.map(|(d, changes)| {
            let scale = sphere_variance_scale(self.sphere.radius, cells);
            sphere_normal_variance(n, d, changes, F32x8::splat(scale))
        });
        for light in &self.lights {
            let weight = match part {
                Part::All => None,
                Part::Square { crescents } => {
                    if crescents.iter().any(|c| c.light() == light.index) {
                        continue;
                    }
                    None
                }
                Part::Crescent {
                    light: only,
                    weight,
                } => {
                    if only != light.index {
                        continue;
                    }
                    Some(weight)
                }
            };
            let lit = hit & n.dot(light.l).gt(F32x8::ZERO);
            if !lit.any() {
                continue;
            }
            let geometry = Geometry::from_unit(n, light.l, self.eye, &light.half);
            let terms = LobeTerms::new(&geometry, self.terms);
            for ((shader, sum), &f) in shaders.iter().zip(sums.iter_mut()).zip(light.fresnel) {
                let f = F32x8::splat(f);
                let (g, lobe) = (&geometry, shader.lobe);
                let contribution = match sigma2 {
                    None => reflected(g, &terms, shader, lobe, f),
                    Some(sigma2) => filtered_reflected(g, &terms, shader, lobe, f, sigma2),
                };
                let value = times(light.radiance, contribution);
                let value = weight.map_or(value, |weight| value * weight);
                *sum = *sum + masked(lit, value);
            }
        }
    }

    /// Pixel (x, y) at `n` stratified samples placed by `hash`, 8 a packet
    /// (an adaptive render's refinement), traced or taken from `cached`
    /// (the same packets traced earlier), written into `out`: each model's
    /// radiance, the mean over the samples that hit times the pixel's
    /// `exact` coverage. Where none hit, the one sample at the unit normal
    /// `sliver()` gives, if any, is shaded instead, as one of `n`. The
    /// lights of `crescents` are left to the samples `along` their
    /// crescents, whose weighted sums are added.
    #[inline(always)]
    fn supersampled(
        &self,
        (x, y): (u32, u32),
        (hash, n): (u64, u32),
        (cached, exact): (Option<&[PacketSample]>, f32),
        sliver: impl FnOnce() -> Option<Vec3>,
        (crescents, along): (&[Crescent], &[AlongCrescent]),
        out: &mut [Vec3],
    ) {
        let zero = Vector3::splat(Vec3::ZERO);
        // The crescents' sums only where a light has one in this pixel.
        let (mut sums, mut along_sums) = (vec![zero; out.len()], Vec::new());
        let mut hits = 0;
        let mut sliver = Some(sliver);
        let (mut k0, mut next) = (0, 0);
        let (steps_w, steps_t) = CRESCENT_STEPS;
        // One loop and one call of `shade` for all three kinds of sample,
        // so that the shading, inlined into every SIMD level's copy, is
        // compiled once a level.
        loop {
            let square = Part::Square { crescents };
            let (sample, part, cells) = if k0 < n {
                let sample = match cached {
                    Some(samples) => samples[k0 as usize / LANES],
                    None => self.sphere.trace_samples((x, y), (hash, k0, n)),
                };
                k0 += LANES as u32;
                (sample, square, n)
            } else if let Some(normal) = sliver.take().and_then(|sliver| {
                // Asked once, after the square's samples, and only where
                // none of them hit.
                if hits == 0 { sliver() } else { None }
            }) {
                (PacketSample::one(normal), square, n)
            } else if let Some(packet) = along.get(next) {
                next += 1;
                let (light, weight) = (packet.light, packet.weight);
                (
                    packet.sample,
                    Part::Crescent { light, weight },
                    steps_w * steps_t,
                )
            } else {
                break;
            };
            let sums = match part {
                Part::Crescent { .. } => {
                    along_sums.resize(out.len(), zero);
                    &mut along_sums
                }
                _ => {
                    hits += sample.hit.count_ones();
                    &mut sums
                }
            };
            self.shade(&sample, cells, part, sums);
        }
        let weight = if hits > 0 { exact / hits as f32 } else { 0.0 };
        let total = |sum: &Vector3<F32x8>| {
            let [x, y, z] = [sum.x, sum.y, sum.z].map(|lanes| lanes.to_array().iter().sum());
            Vec3::new(x, y, z)
        };
        for (out, sum) in out.iter_mut().zip(&sums) {
            *out = total(sum) * weight;
        }
        for (out, sum) in out.iter_mut().zip(&along_sums) {
            *out += total(sum);
        }
    }
}

/// The refined pixels of one row of an adaptive render in the
/// orthographic-sphere kernel, compiled for the CPU's SIMD level like
/// [`PacketRow`]: each pixel of `pixels` at `samples` samples, its exact
/// coverage (in `coverage`) kept, its radiance the mean over the samples
/// that hit times that coverage, and the lights of `crescents` integrated
/// along their crescents.
pub(super) struct RefinedRow<'a, 'r> {
    pub sphere: &'a OrthographicSphere<'r>,
    pub y: u32,
    pub pixels: &'a [u32],
    pub samples: u32,
    pub color: &'a mut [Vec3],
    pub coverage: &'a [f32],
    /// The row's silhouette ring from the trace-once cache.
    pub ring: Option<&'a RingRow>,
    /// The sphere's silhouette, for a sliver no sample hits and the
    /// crescents' samples.
    pub disc: &'a Disc,
    /// The frame's lights whose crescents are thin ([`Crescent::of`]).
    pub crescents: &'a [Crescent],
}

impl pulp::NullaryFnOnce for RefinedRow<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let models = self.color.len() / self.coverage.len();
        let seed = self.sphere.frame.seed;
        let (mut points, mut along) = (Vec::new(), Vec::new());
        for &x in self.pixels {
            let out = &mut self.color[x as usize * models..][..models];
            let hash = pixel_hash(seed, x, self.y);
            let cached = self.ring.and_then(|ring| ring.samples(x, self.samples));
            let exact = self.coverage[x as usize];
            // A sliver between the samples, along an edge of the pixel as
            // much as in a corner (one 13 % covered was missed by all 16),
            // is shaded at one normal of it rather than left black.
            let sliver = || (exact > 0.0).then(|| self.disc.sliver_normal(x, self.y));
            along.clear();
            for crescent in self.crescents {
                points.clear();
                crescent.samples(self.disc, (x, self.y), &mut points);
                along.extend(points.chunks(LANES).map(|chunk| {
                    let mut weight = [0.0; LANES];
                    for (lane, (_, w)) in weight.iter_mut().zip(chunk) {
                        *lane = *w;
                    }
                    AlongCrescent {
                        light: crescent.light(),
                        sample: PacketSample::of(chunk.iter().map(|(n, _)| *n)),
                        weight: F32x8::new(weight),
                    }
                }));
            }
            let samples = (hash, self.samples);
            let crescents = (self.crescents, &along[..]);
            (self.sphere).supersampled(
                (x, self.y),
                samples,
                (cached, exact),
                sliver,
                crescents,
                out,
            );
        }
    }
}

/// One row of the orthographic-sphere kernel's packets, compiled for the
/// CPU's SIMD level by [`Level::run`](crate::math::simd::Level::run): a [`pulp::NullaryFnOnce`] rather than
/// a closure, because its `call` can be `#[inline(always)]` into the level's
/// clone and a closure's cannot.
pub(super) struct PacketRow<'a, 'r> {
    pub sphere: &'a OrthographicSphere<'r>,
    pub y: u32,
    pub color: &'a mut [Vec3],
    pub coverage: &'a mut [f32],
    /// The row's packets traced earlier, `samples` a packet.
    pub cached: Option<&'a [PacketSample]>,
    /// The worker's buffers.
    pub buffer: &'a mut RowBuffer,
}

/// What a worker of the packet kernel reuses from row to row: a row laid
/// out in L1 before its copy into the framebuffer, and a packet's sums
/// and traced samples.
#[derive(Default)]
pub(super) struct RowBuffer {
    color: Vec<Vec3>,
    coverage: Vec<f32>,
    scratch: Scratch,
}

impl pulp::NullaryFnOnce for PacketRow<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let renderer = self.sphere.sphere.renderer;
        let models = renderer.plan.labels.len();
        let samples = renderer.samples() as usize;
        // The row is laid out in L1 first, and the framebuffer takes it in
        // one copy: written a packet at a time, its stores stalled the row
        // (each line fetched before it was overwritten), and a row's copy
        // is long enough for the CPU to write whole lines. Every packet
        // overwrites its part, so the buffer, the worker's from row to
        // row, is not cleared (clearing and allocating it for every row
        // was 15 % of a cached frame).
        let RowBuffer {
            color,
            coverage,
            scratch,
        } = self.buffer;
        color.resize(self.color.len(), Vec3::ZERO);
        coverage.resize(self.coverage.len(), 0.0);
        let packets = (color.chunks_mut(LANES * models)).zip(coverage.chunks_mut(LANES));
        for (p, (out, coverage)) in packets.enumerate() {
            let cached = (self.cached).map(|row| &row[p * samples..(p + 1) * samples]);
            let x0 = (p * LANES) as u32;
            (self.sphere).packet((x0, self.y), out, coverage, cached, scratch);
        }
        self.color.copy_from_slice(color);
        self.coverage.copy_from_slice(coverage);
    }
}

impl<'r> Sphere<'r> {
    pub(super) fn new(renderer: &'r Renderer<'r>, center: Vec3, radius: f32) -> Self {
        Sphere {
            renderer,
            center,
            radius,
        }
    }

    /// The [`pixel_hash`](crate::trace::sampling::pixel_hash) of each pixel
    /// of the packet at (x0, y) under `seed`.
    #[inline(always)]
    pub(super) fn hashes(&self, seed: u64, x0: u32, y: u32) -> [u64; LANES] {
        let mut hashes = [0; LANES];
        for (x, hash) in (x0..).zip(&mut hashes) {
            *hash = self.renderer.hash(seed, x, y);
        }
        hashes
    }

    /// Sample `k` of the packet at (x0, y), whose pixels' hashes are
    /// `hashes`, in its first `lanes` lanes (the rest lie past the row).
    #[inline(always)]
    pub(super) fn trace(
        &self,
        hashes: &[u64; LANES],
        x0: u32,
        y: u32,
        k: u32,
        lanes: usize,
    ) -> PacketSample {
        let n = self.renderer.samples();
        let rays: [Ray; LANES] =
            std::array::from_fn(|i| self.renderer.sample_ray(hashes[i], x0 + i as u32, y, k, n));
        self.sample(&rays, lanes)
    }

    /// The hits of `rays` in their first `lanes` lanes.
    #[inline(always)]
    fn sample(&self, rays: &[Ray; LANES], lanes: usize) -> PacketSample {
        let mut sample = PacketSample {
            normal: [[0.0; LANES]; 3],
            hit: 0,
        };
        for (i, n) in self.normals(rays).into_iter().enumerate().take(lanes) {
            let Some(n) = n else { continue };
            (
                sample.normal[0][i],
                sample.normal[1][i],
                sample.normal[2][i],
            ) = (n.x, n.y, n.z);
            sample.hit |= 1 << i;
        }
        sample
    }

    /// Samples `k0..k0 + 8` of `n` of pixel (x, y), placed by `hash`, as
    /// the lanes of one packet (those past `n` left out).
    #[inline(always)]
    pub(super) fn trace_samples(
        &self,
        (x, y): (u32, u32),
        (hash, k0, n): (u64, u32, u32),
    ) -> PacketSample {
        let rays: [Ray; LANES] = std::array::from_fn(|i| {
            let k = (k0 + i as u32).min(n - 1);
            self.renderer.sample_ray(hash, x, y, k, n)
        });
        self.sample(&rays, LANES.min((n - k0) as usize))
    }

    /// Every ray of the packet passes the sphere by at least 0.1% of its
    /// radius (in f32, whose rounding is a thousand times smaller): then
    /// the f64 roots would find no hit either.
    #[inline(always)]
    fn all_miss(&self, rays: &[Ray; LANES]) -> bool {
        let margin = 1.002 * self.radius * self.radius;
        rays.iter().all(|ray| {
            let f = ray.origin - self.center;
            let perp = f - ray.dir * f.dot(ray.dir);
            perp.length_squared() > margin
        })
    }

    /// The sphere's unit normal where each ray of the packet hits it (None
    /// for a miss), as [`sphere_candidate`] gives it: the roots four rays at
    /// a time in f64 lanes with its arithmetic, and for a lane whose nearer
    /// root it would not take (a ray starting inside the sphere, or at a
    /// distance past f32's range) its own answer.
    #[inline(always)]
    fn normals(&self, rays: &[Ray; LANES]) -> [Option<Vec3>; LANES] {
        let center = Vector3::<F64x4>::splat(self.center);
        let radius = F64x4::splat(f64::from(self.radius));
        // Orthographic: every ray has the camera's direction.
        let dir = Vector3::<F64x4>::splat(rays[0].dir);
        let mut normals = [None; LANES];
        if self.all_miss(rays) {
            return normals;
        }
        for (quad, rays) in normals.chunks_mut(4).zip(rays.chunks(4)) {
            let lane =
                |c: fn(&Ray) -> f32| F64x4::new(std::array::from_fn(|i| f64::from(c(&rays[i]))));
            let origin = Vector3::new(
                lane(|r| r.origin.x),
                lane(|r| r.origin.y),
                lane(|r| r.origin.z),
            );
            let ([near, _], meets) = sphere_roots(center, radius, origin, dir);
            let point = origin + dir * near;
            let outward = point - center;
            let rcp = F64x4::ONE / outward.length_squared().sqrt();
            let normal = outward * rcp;
            let meets = meets.to_array();
            let (near, rcp) = (near.to_array(), rcp.to_array());
            let [px, py, pz, nx, ny, nz] =
                [point.x, point.y, point.z, normal.x, normal.y, normal.z].map(F64x4::to_array);
            for (i, out) in quad.iter_mut().enumerate() {
                if !meets[i] {
                    continue;
                }
                let t = near[i] as f32;
                let point = Vec3::new(px[i] as f32, py[i] as f32, pz[i] as f32);
                *out = if t > 0.0
                    && t < f32::INFINITY
                    && point.is_finite()
                    && rcp[i].is_finite()
                    && rcp[i] > 0.0
                {
                    Some(Vec3::new(nx[i] as f32, ny[i] as f32, nz[i] as f32))
                } else {
                    sphere_candidate(self.center, self.radius, &rays[i], 0.0, f32::INFINITY)
                        .map(|hit| hit.normal.as_vec3())
                };
            }
        }
        normals
    }
}

/// A packet row's working space, reused from packet to packet: each model's
/// radiance summed over lights and samples, and the packet's samples where
/// they are traced.
#[derive(Default)]
struct Scratch {
    sums: Vec<Vector3<F32x8>>,
    traced: Vec<PacketSample>,
}

/// Each model's sums into `out`, pixel-major (lane i's model m at
/// `out[i · models + m]`), for as many lanes as `out` holds.
#[inline(always)]
fn store(sums: &[Vector3<F32x8>], out: &mut [Vec3]) {
    for (i, pixel) in out.chunks_exact_mut(sums.len()).enumerate() {
        for (value, sum) in pixel.iter_mut().zip(sums) {
            *value = Vec3::new(sum.x.0[i], sum.y.0[i], sum.z.0[i]);
        }
    }
}

/// `v` where `mask` is set, 0 elsewhere.
#[inline(always)]
fn masked(mask: M32x8, v: Vector3<F32x8>) -> Vector3<F32x8> {
    let zero = F32x8::ZERO;
    Vector3::new(
        F32x8::select(mask, v.x, zero),
        F32x8::select(mask, v.y, zero),
        F32x8::select(mask, v.z, zero),
    )
}

/// The componentwise product.
#[inline(always)]
pub(super) fn times(a: Vector3<F32x8>, b: Vector3<F32x8>) -> Vector3<F32x8> {
    Vector3::new(a.x * b.x, a.y * b.y, a.z * b.z)
}
