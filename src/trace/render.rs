//! Tracing and shading one frame: one primary hit per sample, shaded with
//! every model (trace once, shade N times), bands of rows in parallel.

use super::camera::RayGenerator;
use super::ray::Ray;
use super::sampling::{pixel_hash, sample_offset};
use super::shapes::{Shape, sphere_candidate};
use super::texture::textured_lobe;
use super::world::{World, WorldHit};
use crate::brdf::{Geometry, HalfVector, Shader, lambert};
use crate::film::Framebuffers;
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
}

impl<'s> Renderer<'s> {
    /// Prepare `scene` for rendering.
    pub fn new(scene: &'s Scene, plan: SequencePlan) -> Renderer<'s> {
        let shapes: Vec<Shape> = scene.objects.iter().map(|o| o.shape.clone()).collect();
        Renderer {
            two_sided: shapes.iter().map(Shape::two_sided).collect(),
            world: World::new(shapes),
            rays: RayGenerator::new(&scene.camera, scene.width, scene.height),
            scene,
            plan,
        }
    }

    /// The sequence plan.
    pub fn plan(&self) -> &SequencePlan {
        &self.plan
    }

    /// Framebuffers of this scene's size, one per model, for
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

    /// Render one frame over `film` (from [`Renderer::framebuffers`]), so
    /// that a sequence reuses its buffers instead of paging in new ones
    /// every frame.
    pub fn render_into(&self, frame: &FramePlan, film: &mut Framebuffers) {
        match self.plan.kernel {
            Kernel::General => self.render_with(film, |x, y, out| self.pixel(frame, x, y, out)),
            Kernel::OrthographicSphere { center, radius } => {
                let sphere = OrthographicSphere::new(self, frame, center, radius);
                self.render_with(film, |x, y, out| sphere.pixel(x, y, out))
            }
        }
    }

    /// Fill `film` by calling `pixel(x, y, models' radiance)` for every
    /// pixel (its radiance zeroed first), bands of rows in parallel; `pixel`
    /// returns the coverage.
    fn render_with(
        &self,
        film: &mut Framebuffers,
        pixel: impl Fn(u32, u32, &mut [Vec3]) -> f32 + Sync,
    ) {
        let width = self.scene.width;
        let models = self.plan.labels.len();
        assert_eq!(
            (film.width, film.height, film.models),
            (width, self.scene.height, models),
            "framebuffers of another scene"
        );
        let row = width as usize * models;
        film.color
            .par_chunks_mut(row * BAND_ROWS)
            .zip(film.alpha.par_chunks_mut(width as usize * BAND_ROWS))
            .enumerate()
            .for_each(|(band, (color, alpha))| {
                let rows = color.chunks_mut(row).zip(alpha.chunks_mut(width as usize));
                for (dy, (color, alpha)) in rows.enumerate() {
                    let y = (band * BAND_ROWS + dy) as u32;
                    for (x, (out, alpha)) in color.chunks_mut(models).zip(alpha).enumerate() {
                        out.fill(Vec3::ZERO);
                        *alpha = pixel(x as u32, y, out);
                    }
                }
            });
    }

    /// Trace pixel (x, y) in the general kernel: its models' mean radiance
    /// into `out`, its coverage returned.
    pub fn pixel(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        self.supersample(frame, x, y, out, |ray, out| {
            let hit = self.world.nearest(ray, 0.0)?;
            self.shade(frame, &hit, ray, out);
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
        trace: impl Fn(&Ray, &mut [Vec3]) -> Option<()>,
    ) -> f32 {
        let samples = self.scene.samples;
        let hash = pixel_hash(frame.seed, x, y);
        let mut hits = 0u32;
        for k in 0..samples {
            let (dx, dy) = sample_offset(hash, k, samples);
            let ray = self.rays.ray(
                x as f32 + dx,
                y as f32 + dy,
                self.scene.width,
                self.scene.height,
            );
            if trace(&ray, out).is_some() {
                hits += 1;
            }
        }
        if samples > 1 {
            let weight = 1.0 / samples as f32;
            out.iter_mut().for_each(|v| *v *= weight);
        }
        hits as f32 / samples as f32
    }

    /// Add every model's radiance at `hit` into `out`.
    fn shade(&self, frame: &FramePlan, hit: &WorldHit, ray: &Ray, out: &mut [Vec3]) {
        let shaders = &self.plan.shaders[hit.object];
        let e = -ray.dir;
        let mut n = hit.hit.normal;
        if self.two_sided[hit.object] && n.dot(e) < 0.0 {
            // Planes, meshes and patches are seen from either side; closed shapes keep their outward normal.
            n = -n;
        }
        add_ambient(shaders, out);
        // Texture-mapped shininess (Figure 8): this hit's texel, if any.
        let texel = (self.scene.objects[hit.object].roughness_texture.as_ref())
            .map(|texture| texture.value(hit.hit.uv));
        for light in &frame.lights {
            let Some((l, radiance)) = self.incident(light, hit.hit.point, n) else {
                continue;
            };
            let fresnel = light
                .fresnel
                .as_ref()
                .map(|table| table[hit.object].as_slice());
            let geometry = Geometry::from_unit(n, l, e, &HalfVector::new(l, e));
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
fn add_light(
    geometry: &Geometry,
    shaders: &[Shader],
    fresnel: Option<&[f32]>,
    texel: Option<f32>,
    radiance: Vec3,
    out: &mut [Vec3],
) {
    let d = lambert(geometry.n_dot_l);
    for (m, (out, shader)) in out.iter_mut().zip(shaders).enumerate() {
        let f = match fresnel {
            Some(row) => row[m],
            None => shader.lobe.fresnel(geometry),
        };
        let lobe = texel.map_or(shader.lobe, |t| textured_lobe(shader.lobe, t));
        *out += radiance * shader.reflected(d, lobe.specular(geometry, f));
    }
}

/// The orthographic-sphere kernel's per-frame constants: E, and each light's
/// L, H, radiance and F (for the one object).
struct OrthographicSphere<'r> {
    renderer: &'r Renderer<'r>,
    frame: &'r FramePlan,
    center: Vec3,
    radius: f32,
    eye: Vec3,
    lights: Vec<(Vec3, HalfVector, Vec3, &'r [f32])>,
}

impl<'r> OrthographicSphere<'r> {
    fn new(renderer: &'r Renderer<'r>, frame: &'r FramePlan, center: Vec3, radius: f32) -> Self {
        let eye = -renderer.plan.basis.forward;
        let lights = frame
            .lights
            .iter()
            // The kernel is chosen only where every light is at infinity, so
            // every light has its F hoisted; a light without one is no light.
            .filter_map(|light| {
                let fresnel = light.fresnel.as_ref()?.first()?.as_slice();
                let l = light.direction;
                Some((l, HalfVector::new(l, eye), light.radiance, fresnel))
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

    /// The same hit as the general kernel's (the same f32 ray, the same f64
    /// sphere solution), shaded by the same functions, without the object
    /// list, the shadow test, the (u, v) or a per-pixel F.
    fn pixel(&self, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        let shaders = &self.renderer.plan.shaders[0];
        self.renderer
            .supersample(self.frame, x, y, out, |ray, out| {
                let hit = sphere_candidate(self.center, self.radius, ray, 0.0, f32::INFINITY)?;
                let n = hit.normal.as_vec3();
                add_ambient(shaders, out);
                for (l, half, radiance, fresnel) in &self.lights {
                    let (l, radiance) = (*l, *radiance);
                    if n.dot(l) > 0.0 {
                        let geometry = Geometry::from_unit(n, l, self.eye, half);
                        add_light(&geometry, shaders, Some(fresnel), None, radiance, out);
                    }
                }
                Some(())
            })
    }
}
