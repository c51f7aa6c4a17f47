//! The general kernel: any scene, one sample at a time, every object
//! intersected, shadow rays where the plan says something can shadow, and L
//! and F per sample where a light or the eye is not at infinity.

use super::{Renderer, average, reflected};
use crate::brdf::{Geometry, HalfVector, Scalar, Shader, Vector3};
use crate::plan::{FrameLight, FramePlan};
use crate::trace::ray::Ray;
use crate::trace::texture::textured_lobe;
use crate::trace::world::WorldHit;
use glam::Vec3;

/// Shadow rays start this far (relative to the hit's distance from the
/// origin, at least 1) along the normal, off the surface they leave.
const SHADOW_OFFSET: f32 = 1e-4;

impl Renderer<'_> {
    /// Trace pixel (x, y) in the general kernel: its models' mean radiance
    /// written into `out`, its coverage returned.
    pub fn pixel(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        self.pixel_in::<f32>(frame, x, y, out)
    }

    /// [`Renderer::pixel`] shading in `R`.
    pub(super) fn pixel_in<R: Scalar>(
        &self,
        frame: &FramePlan,
        x: u32,
        y: u32,
        out: &mut [Vec3],
    ) -> f32 {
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
