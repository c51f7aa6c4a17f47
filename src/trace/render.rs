//! Tracing and shading one frame: one primary hit per sample, shaded with
//! every model (trace once, shade N times), bands of rows in parallel.

use super::camera::RayGenerator;
use super::ray::Ray;
use super::sampling::{pixel_hash, sample_offset};
use super::shapes::Shape;
use super::texture::textured_lobe;
use super::world::{World, WorldHit};
use crate::brdf::{Geometry, lambert};
use crate::film::Framebuffers;
use crate::plan::{FrameLight, FramePlan, SequencePlan};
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

    /// Render one frame into framebuffers (one per model).
    pub fn render(&self, frame: &FramePlan) -> Framebuffers {
        let (width, height) = (self.scene.width, self.scene.height);
        let models = self.plan.labels.len();
        let mut film = Framebuffers::new(width, height, models);
        let row = width as usize * models;
        film.color
            .par_chunks_mut(row * BAND_ROWS)
            .zip(film.alpha.par_chunks_mut(width as usize * BAND_ROWS))
            .enumerate()
            .for_each(|(band, (color, alpha))| {
                for (dy, (color, alpha)) in color
                    .chunks_mut(row)
                    .zip(alpha.chunks_mut(width as usize))
                    .enumerate()
                {
                    let y = (band * BAND_ROWS + dy) as u32;
                    for x in 0..width {
                        let pixel = &mut color[x as usize * models..(x as usize + 1) * models];
                        alpha[x as usize] = self.pixel(frame, x, y, pixel);
                    }
                }
            });
        film
    }

    /// Trace pixel (x, y): its models' mean radiance into `out`, its coverage returned.
    pub fn pixel(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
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
            if let Some(hit) = self.world.nearest(&ray, 0.0) {
                self.shade(frame, &hit, &ray, out);
                hits += 1;
            }
        }
        let weight = 1.0 / samples as f32;
        out.iter_mut().for_each(|v| *v *= weight);
        hits as f32 * weight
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
        for (out, shader) in out.iter_mut().zip(shaders) {
            *out += shader.ambient();
        }
        // Texture-mapped shininess (Figure 8): this hit's texel, if any.
        let texel = (self.scene.objects[hit.object].roughness_texture.as_ref())
            .map(|texture| texture.value(hit.hit.uv));
        for light in &frame.lights {
            let Some((l, radiance)) = self.incident(light, hit.hit.point, n) else {
                continue;
            };
            let geometry = Geometry::from_unit(n, l, e, l + e);
            let d = lambert(geometry.n_dot_l);
            for (m, (out, shader)) in out.iter_mut().zip(shaders).enumerate() {
                let f = match &light.fresnel {
                    Some(table) => table[hit.object][m],
                    None => shader.lobe.fresnel(&geometry),
                };
                let lobe = texel.map_or(shader.lobe, |t| textured_lobe(shader.lobe, t));
                let s = lobe.specular(&geometry, f);
                *out += radiance * shader.reflected(d, s);
            }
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
