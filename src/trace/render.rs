//! Tracing and shading one frame: one primary hit per sample, shaded with
//! every model (trace once, shade N times), bands of rows in parallel.

use super::build::Geometry as Built;
use super::camera::RayGenerator;
use super::ray::Ray;
use super::sampling::{pixel_hash, sample_offset};
use super::shapes::{sphere_candidate, sphere_roots};
use super::texture::{Texture, textured_lobe};
use super::world::{World, WorldHit};
use crate::brdf::{
    F32x8, F64x4, Geometry, HalfVector, M32x8, Real, Scalar, Shader, SpecularLobe, Vector3, lambert,
};
use crate::film::Framebuffers;
use crate::math::simd::Level;
use crate::plan::{FrameLight, FramePlan, Kernel, SequencePlan};
use crate::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;

/// Rows per parallel work item: small enough to balance two cores, large
/// enough that scheduling costs nothing.
const BAND_ROWS: usize = 8;

/// Shadow rays start this far (relative to the hit's distance from the
/// origin, at least 1) along the normal, off the surface they leave.
const SHADOW_OFFSET: f32 = 1e-4;

/// Everything needed to render any frame of a scene.
#[derive(Debug)]
pub struct Renderer<'s> {
    scene: &'s Scene,
    plan: SequencePlan,
    world: World,
    rays: RayGenerator,
    two_sided: Vec<bool>,
    /// Each object's roughness texture, if any.
    textures: Vec<Option<Texture>>,
    /// The SIMD level the packet kernel runs at.
    level: Level,
}

impl<'s> Renderer<'s> {
    /// Prepare `scene`, whose objects `built` holds as geometry
    /// ([`super::build::build`]), for rendering.
    pub fn new(scene: &'s Scene, built: &Built, plan: SequencePlan) -> Renderer<'s> {
        Renderer {
            two_sided: scene.objects.iter().map(|o| o.shape.two_sided()).collect(),
            textures: (0..scene.objects.len())
                .map(|object| built.texture(object).cloned())
                .collect(),
            world: World::new(built.shapes().to_vec()),
            rays: RayGenerator::new(&scene.camera, scene.width, scene.height),
            scene,
            plan,
            level: Level::current(),
        }
    }

    /// The sequence plan.
    pub fn plan(&self) -> &SequencePlan {
        &self.plan
    }

    /// New framebuffers of this scene's size, one per model, for
    /// [`Renderer::render_into`].
    pub fn framebuffers(&self) -> Framebuffers {
        Framebuffers::new(self.scene.width, self.scene.height, self.plan.labels.len())
    }

    /// Render one frame into new framebuffers (one per model), with the
    /// kernel the plan chose.
    pub fn render(&self, frame: &FramePlan) -> Framebuffers {
        let mut film = self.framebuffers();
        self.render_into(frame, &mut film);
        film
    }

    /// Render one frame over `film` (from [`Renderer::framebuffers`]),
    /// every value overwritten, so that a sequence reuses its buffers
    /// ([`crate::film::Pool`]).
    pub fn render_into(&self, frame: &FramePlan, film: &mut Framebuffers) {
        let models = self.plan.labels.len();
        match self.plan.kernel {
            Kernel::General => self.render_with(film, |y, color, alpha| {
                for (x, (out, alpha)) in color.chunks_mut(models).zip(alpha).enumerate() {
                    *alpha = self.pixel(frame, x as u32, y, out);
                }
            }),
            Kernel::GeneralF64 => self.render_with(film, |y, color, alpha| {
                for (x, (out, alpha)) in color.chunks_mut(models).zip(alpha).enumerate() {
                    *alpha = self.pixel_in::<f64>(frame, x as u32, y, out);
                }
            }),
            Kernel::OrthographicSphere { center, radius } => {
                let sphere = OrthographicSphere::new(self, frame, center, radius);
                self.render_with(film, |y, color, alpha| {
                    let row = PacketRow {
                        sphere: &sphere,
                        y,
                        color,
                        alpha,
                    };
                    self.level.run(row)
                })
            }
        }
    }

    /// Fill `film` by calling `row(y, models' radiance, coverage)` for every
    /// row, which overwrites the row's values, bands of rows in parallel.
    fn render_with(
        &self,
        film: &mut Framebuffers,
        row: impl Fn(u32, &mut [Vec3], &mut [f32]) + Sync,
    ) {
        let width = self.scene.width;
        let models = self.plan.labels.len();
        assert_eq!(
            (film.width, film.height, film.models),
            (width, self.scene.height, models),
            "framebuffers of another scene"
        );
        let row_len = width as usize * models;
        film.color
            .par_chunks_mut(row_len * BAND_ROWS)
            .zip(film.alpha.par_chunks_mut(width as usize * BAND_ROWS))
            .enumerate()
            .for_each(|(band, (color, alpha))| {
                let rows = color
                    .chunks_mut(row_len)
                    .zip(alpha.chunks_mut(width as usize));
                for (dy, (color, alpha)) in rows.enumerate() {
                    row((band * BAND_ROWS + dy) as u32, color, alpha);
                }
            });
    }

    /// Trace pixel (x, y) in the general kernel: its models' mean radiance
    /// written into `out`, its coverage returned.
    pub fn pixel(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        self.pixel_in::<f32>(frame, x, y, out)
    }

    /// [`Renderer::pixel`] shading in `R`.
    fn pixel_in<R: Scalar>(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        out.fill(Vec3::ZERO);
        self.supersample(frame, x, y, out, |ray, out| {
            let hit = self.world.nearest(ray, 0.0)?;
            self.shade::<R>(frame, &hit, ray, out);
            Some(())
        })
    }

    /// Average `trace(ray, out)` over the pixel's stratified samples; `trace`
    /// adds into `out` and returns None for a miss.
    #[inline]
    fn supersample(
        &self,
        frame: &FramePlan,
        x: u32,
        y: u32,
        out: &mut [Vec3],
        mut trace: impl FnMut(&Ray, &mut [Vec3]) -> Option<()>,
    ) -> f32 {
        let samples = self.scene.samples;
        let hash = self.hash(frame, x, y);
        let mut hits = 0u32;
        for k in 0..samples {
            if trace(&self.sample_ray(hash, x, y, k), out).is_some() {
                hits += 1;
            }
        }
        average(out, hits, samples)
    }

    /// The [`pixel_hash`] of pixel (x, y), which places its samples; one
    /// sample is the pixel's centre and needs none.
    #[inline]
    fn hash(&self, frame: &FramePlan, x: u32, y: u32) -> u64 {
        if self.scene.samples == 1 {
            0
        } else {
            pixel_hash(frame.seed, x, y)
        }
    }

    /// The ray of sample `k` of pixel (x, y), whose [`pixel_hash`] is `hash`.
    #[inline]
    fn sample_ray(&self, hash: u64, x: u32, y: u32, k: u32) -> Ray {
        let samples = self.scene.samples;
        let (dx, dy) = sample_offset(hash, k, samples);
        let (width, height) = (self.scene.width, self.scene.height);
        self.rays.ray(x as f32 + dx, y as f32 + dy, width, height)
    }

    /// Add every model's radiance at `hit` into `out`, shading in `R`.
    fn shade<R: Scalar>(&self, frame: &FramePlan, hit: &WorldHit, ray: &Ray, out: &mut [Vec3]) {
        let shaders = &self.plan.shaders[hit.object];
        let e = -ray.dir;
        let mut n = hit.hit.normal;
        if self.two_sided[hit.object] && n.dot(e) < 0.0 {
            // Planes, meshes and patches are seen from either side; closed shapes keep their outward normal.
            n = -n;
        }
        add_ambient(shaders, out);
        // Texture-mapped shininess (Figure 8): this hit's texel, if any.
        let texel = (self.textures[hit.object].as_ref()).map(|texture| texture.value(hit.hit.uv));
        for light in &frame.lights {
            let Some((l, radiance)) = self.incident(light, hit.hit.point, n) else {
                continue;
            };
            let fresnel = light
                .fresnel
                .as_ref()
                .map(|table| table[hit.object].as_slice());
            let (n, l, e) = (Vector3::splat(n), Vector3::splat(l), Vector3::splat(e));
            let geometry = Geometry::<R>::from_unit(n, l, e, &HalfVector::new(l, e));
            add_light(&geometry, shaders, fresnel, texel, radiance, out);
        }
    }

    /// The direction to `light` from `point` and the radiance arriving there,
    /// or None when the light is below the surface or shadowed.
    #[inline]
    fn incident(&self, light: &FrameLight, point: Vec3, n: Vec3) -> Option<(Vec3, Vec3)> {
        let (l, distance, radiance) = match light.position {
            None => (light.direction, f32::INFINITY, light.radiance),
            Some(position) => {
                let to_light = position - point;
                let distance = to_light.length();
                // Inverse-square falloff, 1 at the light's distance from the target.
                let falloff = (light.distance / distance).powi(2);
                (to_light / distance, distance, light.radiance * falloff)
            }
        };
        if n.dot(l) <= 0.0 {
            return None;
        }
        if self.plan.casts_shadows {
            let offset = SHADOW_OFFSET * point.length().max(1.0);
            let shadow = Ray {
                origin: point + offset * n,
                dir: l,
            };
            if self.world.occluded(&shadow, 0.0, distance) {
                return None;
            }
        }
        Some((l, radiance))
    }
}

/// The mean of `samples` samples summed in `out`, `hits` of which hit:
/// `out` divided by `samples`, and the coverage returned.
#[inline]
fn average(out: &mut [Vec3], hits: u32, samples: u32) -> f32 {
    if samples > 1 {
        let weight = 1.0 / samples as f32;
        out.iter_mut().for_each(|v| *v *= weight);
    }
    hits as f32 / samples as f32
}

/// Add every model's ambient part into `out`.
#[inline]
fn add_ambient(shaders: &[Shader], out: &mut [Vec3]) {
    for (out, shader) in out.iter_mut().zip(shaders) {
        *out += shader.ambient();
    }
}

/// Add every model's diffuse and specular parts for one light into `out`;
/// `fresnel[model]` where F is constant over the frame, `texel` where a
/// roughness texture drives the shininess.
#[inline]
fn add_light<R: Scalar>(
    geometry: &Geometry<R>,
    shaders: &[Shader],
    fresnel: Option<&[f32]>,
    texel: Option<f32>,
    radiance: Vec3,
    out: &mut [Vec3],
) {
    for (m, (out, shader)) in out.iter_mut().zip(shaders).enumerate() {
        let f = match fresnel {
            Some(row) => R::splat(row[m]),
            None => shader.lobe.fresnel(geometry),
        };
        let lobe = texel.map_or(shader.lobe, |t| textured_lobe(shader.lobe, t));
        let v = reflected(geometry, shader, lobe, f);
        *out += radiance * Vec3::new(v.x.to_f32(), v.y.to_f32(), v.z.to_f32());
    }
}

/// One model's diffuse and specular parts for a white light of intensity 1
/// at `geometry` (one point or a packet), with F given.
#[inline(always)]
fn reflected<R: Real>(
    geometry: &Geometry<R>,
    shader: &Shader,
    lobe: SpecularLobe,
    f: R,
) -> Vector3<R> {
    shader.reflected(lambert(geometry.n_dot_l), lobe.specular(geometry, f))
}

/// SIMD lanes per packet: pixels traced and shaded together.
const LANES: usize = 8;

/// A light of the orthographic-sphere kernel: its per-frame constants in
/// every lane.
struct PacketLight<'r> {
    l: Vector3<F32x8>,
    half: HalfVector<F32x8>,
    radiance: Vector3<F32x8>,
    /// F of each model.
    fresnel: &'r [f32],
}

/// The orthographic-sphere kernel's per-frame constants: E, and each light's
/// L, H, radiance and F (for the one object).
struct OrthographicSphere<'r> {
    renderer: &'r Renderer<'r>,
    frame: &'r FramePlan,
    center: Vec3,
    radius: f32,
    eye: Vector3<F32x8>,
    lights: Vec<PacketLight<'r>>,
}

impl<'r> OrthographicSphere<'r> {
    fn new(renderer: &'r Renderer<'r>, frame: &'r FramePlan, center: Vec3, radius: f32) -> Self {
        let eye = Vector3::splat(-renderer.plan.basis.forward);
        let lights = frame
            .lights
            .iter()
            // The kernel is chosen only where every light is at infinity, so
            // every light has its F hoisted; a light without one is no light.
            .filter_map(|light| {
                let fresnel = light.fresnel.as_ref()?.first()?.as_slice();
                let l = Vector3::splat(light.direction);
                Some(PacketLight {
                    l,
                    half: HalfVector::new(l, eye),
                    radiance: Vector3::splat(light.radiance),
                    fresnel,
                })
            })
            .collect();
        OrthographicSphere {
            renderer,
            frame,
            center,
            radius,
            eye,
            lights,
        }
    }

    /// Pixels (x0, y) to (x0 + 7, y), or as many as `alpha` holds: each lane
    /// the same hit as the general kernel's (the same f32 ray, the same f64
    /// sphere solution) and the same arithmetic, so the same pixel to the
    /// bit, without the object list, the shadow test, the (u, v) or a
    /// per-pixel F. Inlined, like everything it calls, into the row that
    /// [`Level::run`] compiles for the CPU's level.
    #[inline(always)]
    fn packet(&self, x0: u32, y: u32, out: &mut [Vec3], alpha: &mut [f32], scratch: &mut Scratch) {
        let renderer = self.renderer;
        let shaders = &renderer.plan.shaders[0];
        let models = shaders.len();
        let samples = renderer.scene.samples;
        let hashes: [u64; LANES] =
            std::array::from_fn(|i| renderer.hash(self.frame, x0 + i as u32, y));
        let mut hits = [0u32; LANES];
        let Scratch { sums, lit } = scratch;
        sums.clear();
        sums.resize(models, Vector3::splat(Vec3::ZERO));
        for k in 0..samples {
            let rays: [Ray; LANES] =
                std::array::from_fn(|i| renderer.sample_ray(hashes[i], x0 + i as u32, y, k));
            let mut normal = [[0f32; LANES]; 3];
            let mut hit = [0f32; LANES];
            let normals = self.normals(&rays);
            for (i, n) in normals.into_iter().enumerate().take(alpha.len()) {
                let Some(n) = n else { continue };
                (normal[0][i], normal[1][i], normal[2][i]) = (n.x, n.y, n.z);
                hit[i] = 1.0;
                hits[i] += 1;
            }
            let hit = F32x8::new(hit).eq(F32x8::ONE);
            if !hit.any() {
                continue;
            }
            let [nx, ny, nz] = normal.map(F32x8::new);
            let n = Vector3::new(nx, ny, nz);
            lit.clear();
            lit.extend(self.lights.iter().map(|light| {
                let geometry = Geometry::from_unit(n, light.l, self.eye, &light.half);
                (geometry, hit & geometry.n_dot_l.gt(F32x8::ZERO))
            }));
            for (m, (shader, sum)) in shaders.iter().zip(sums.iter_mut()).enumerate() {
                // The scalar kernel's sums in its order: ambient, then each
                // lit light (adding 0 where a lane has none changes nothing).
                *sum = *sum + masked(hit, Vector3::splat(shader.ambient()));
                for (light, (geometry, lit)) in self.lights.iter().zip(lit.iter()) {
                    let f = F32x8::splat(light.fresnel[m]);
                    let contribution = reflected(geometry, shader, shader.lobe, f);
                    *sum = *sum + masked(*lit, times(light.radiance, contribution));
                }
            }
        }
        for (m, sum) in sums.iter().enumerate() {
            let [x, y, z] = [sum.x, sum.y, sum.z].map(F32x8::to_array);
            for (i, pixel) in out.chunks_mut(models).enumerate() {
                pixel[m] = Vec3::new(x[i], y[i], z[i]);
            }
        }
        for ((pixel, alpha), hits) in out.chunks_mut(models).zip(alpha).zip(hits) {
            *alpha = average(pixel, hits, samples);
        }
    }
}

/// One row of the orthographic-sphere kernel's packets, compiled for the
/// CPU's SIMD level by [`Level::run`]: a [`pulp::NullaryFnOnce`] rather than
/// a closure, because its `call` can be `#[inline(always)]` into the level's
/// clone and a closure's cannot.
struct PacketRow<'a, 'r> {
    sphere: &'a OrthographicSphere<'r>,
    y: u32,
    color: &'a mut [Vec3],
    alpha: &'a mut [f32],
}

impl pulp::NullaryFnOnce for PacketRow<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let models = self.sphere.renderer.plan.labels.len();
        let mut scratch = Scratch::default();
        let packets = (self.color.chunks_mut(LANES * models)).zip(self.alpha.chunks_mut(LANES));
        for (p, (out, alpha)) in packets.enumerate() {
            (self.sphere).packet((p * LANES) as u32, self.y, out, alpha, &mut scratch);
        }
    }
}

impl OrthographicSphere<'_> {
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
/// radiance summed over lights and samples, and each light's geometry with
/// the lanes it lights.
#[derive(Default)]
struct Scratch {
    sums: Vec<Vector3<F32x8>>,
    lit: Vec<(Geometry<F32x8>, M32x8)>,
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
fn times(a: Vector3<F32x8>, b: Vector3<F32x8>) -> Vector3<F32x8> {
    Vector3::new(a.x * b.x, a.y * b.y, a.z * b.z)
}
