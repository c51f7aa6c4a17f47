//! The general kernel: any scene, one sample at a time, every object
//! intersected, shadow rays where the plan says something can shadow, and L
//! and F per sample where a light or the eye is not at infinity.

use super::consensus::Consensus;
use super::{Renderer, average, reflected};
use crate::brdf::{
    Geometry, HalfVector, LobeTerms, Real, Scalar, Shader, SpecularLobe, Vector3,
    filtered_specular, lambert,
};
use crate::math::length_any_size;
use crate::plan::{FrameLight, FramePlan};
use crate::scene::SpecularFilter;
use crate::trace::footprint::normal_variance;
use crate::trace::ray::{Ray, Segment};
use crate::trace::sampling::sample_offset;
use crate::trace::texture::textured_lobe;
use crate::trace::world::WorldHit;
use glam::Vec3;

/// How far along the normal a shadow ray from `point` starts off the
/// surface it leaves, in a scene of `size` ([`World::size`]): 10⁻⁴ of the
/// point's distance from the origin, but at least 10⁻⁴ of the lesser of 1
/// and the scene's size, at most 10⁻⁴ of the scene's size, and at least
/// 16 of f32's steps at the point. So a scene a thousandth of a unit across keeps its shadows
/// as at full size (a fixed 10⁻⁴ was a tenth of it), one 10⁵ from the
/// origin keeps its own (10⁻⁴ · |P| was 10 units), and the rounding of
/// the hit point never puts the ray's start inside the surface. Where the
/// scene is at least 1 across and the point within its size of the
/// origin, as in every shipped sequence, this is 10⁻⁴ · max(|P|, 1).
///
/// [`World::size`]: crate::trace::world::World::size
pub(super) fn shadow_offset(point: Vec3, size: f32) -> f32 {
    // A scene of one point (or a size that is not a number) has no size.
    let size = if size > 0.0 { size } else { f32::MIN_POSITIVE };
    let distance = length_any_size(point);
    let relative = 1e-4 * distance.clamp(size.min(1.0), size);
    // f32's step at a coordinate of at most `distance` is at most 2⁻²³ of it.
    relative.max(distance * 2f32.powi(-19))
}

/// The answers of [`Renderer::shadows`], taken in order as shading casts
/// the same rays.
pub(super) type Answers<'a> = std::slice::Iter<'a, bool>;

/// What shading needs of one sample's hit, none of which depends on the
/// light: what the trace-once cache keeps ([`super::visibility`]).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(test, derive(Default, PartialEq))]
pub(super) struct Surface {
    /// The hit point.
    pub(super) point: Vec3,
    /// The unit normal, turned towards the eye where the object is seen
    /// from either side.
    pub(super) n: Vec3,
    /// The unit direction to the eye.
    pub(super) e: Vec3,
    /// The texel of a roughness texture at the hit's (u, v), if any.
    texel: Option<f32>,
    /// The object hit.
    pub(super) object: u32,
    /// The variance of the normal over the sample's footprint, where the
    /// plan filters the lobes over it (else 0).
    normal_variance: f32,
}

impl Renderer<'_> {
    /// Trace pixel (x, y) in the general kernel: its models' mean radiance
    /// written into `out`, its coverage returned.
    pub fn pixel(&self, frame: &FramePlan, x: u32, y: u32, out: &mut [Vec3]) -> f32 {
        self.pixel_in::<f32>(frame, x, y, out)
    }

    /// [`Renderer::pixel`] shading in `R`: the mean over the pixel's
    /// stratified samples.
    pub(super) fn pixel_in<R: Scalar>(
        &self,
        frame: &FramePlan,
        x: u32,
        y: u32,
        out: &mut [Vec3],
    ) -> f32 {
        out.fill(Vec3::ZERO);
        let samples = self.samples();
        let hash = self.hash(frame.seed, x, y);
        let mut hits = 0u32;
        for k in 0..samples {
            if let Some(surface) = self.trace(hash, x, y, (k, samples)) {
                self.shade::<R>(
                    frame,
                    &surface,
                    &mut |_, ray, to| self.blocked(ray, to),
                    out,
                );
                hits += 1;
            }
        }
        average(out, hits, samples)
    }

    /// [`Renderer::pixel_in`] from the pixel's hits traced earlier (those of
    /// its samples that hit, in sample order): the same sums in the same
    /// order, the shadow rays answered by `answers` ([`Renderer::shadows`]).
    pub(super) fn shade_pixel<R: Scalar>(
        &self,
        frame: &FramePlan,
        surfaces: &[Surface],
        answers: &mut Answers,
        out: &mut [Vec3],
    ) -> f32 {
        self.shade_all::<R>(frame, surfaces, answers, out);
        average(out, surfaces.len() as u32, self.samples())
    }

    /// `out` set to the sum of [`Renderer::shade`] over `surfaces`, in
    /// order, the shadow rays answered by `answers`.
    pub(super) fn shade_all<R: Scalar>(
        &self,
        frame: &FramePlan,
        surfaces: &[Surface],
        answers: &mut Answers,
        out: &mut [Vec3],
    ) {
        out.fill(Vec3::ZERO);
        let mut answered =
            |_, _: &Ray, _: f32| *answers.next().expect("an answer for each shadow ray");
        for surface in surfaces {
            self.shade::<R>(frame, surface, &mut answered, out);
        }
    }

    /// Whether the shadow rays that shading `surfaces` in order casts
    /// (surface by surface, light by light) are blocked, in that order:
    /// [`Renderer::blocked`]'s answers, the rays walking the scene's trees
    /// in packets, except towards the lights `known` shows reaching them.
    /// Only the sequence of rays is shading's: [`Renderer::incident`] makes
    /// them, here as when it traces them one by one.
    pub(super) fn shadows(
        &self,
        frame: &FramePlan,
        surfaces: &[Surface],
        known: Consensus,
    ) -> Vec<bool> {
        if self.plan.shadows.is_none() {
            return Vec::new();
        }
        self.facing(frame, surfaces, known, |_, _, _, _| {})
    }

    /// `facing(sample, light, l, radiance)` for each (sample, light) pair of
    /// `surfaces` whose sample faces the light, in shading's order, with the
    /// direction to the light and the radiance arriving; returns whether
    /// the shadow ray each of them casts is blocked, in the same order
    /// (none where the plan casts no shadows): [`Renderer::shadows`]'s
    /// answers, from one call of [`Renderer::incident`] a pair. The rays
    /// towards a light `known` shows reaching the samples are not cast, and
    /// answered unblocked.
    pub(super) fn facing(
        &self,
        frame: &FramePlan,
        surfaces: &[Surface],
        known: Consensus,
        mut facing: impl FnMut(usize, usize, Vec3, Vec3),
    ) -> Vec<bool> {
        let mut segments = Vec::new();
        // Whether each pair's ray is cast (only with `known`).
        let mut cast_rays = Vec::new();
        for (s, surface) in surfaces.iter().enumerate() {
            for (j, light) in frame.lights.iter().enumerate() {
                let reaches = known.reaches(j);
                let mut cast = |&ray: &Ray, t_max: f32| {
                    if !reaches {
                        segments.push(Segment {
                            ray,
                            t_min: 0.0,
                            t_max,
                        });
                    }
                    if !known.is_none() {
                        cast_rays.push(!reaches);
                    }
                    false
                };
                if let Some((l, radiance)) =
                    self.incident(light, surface.point, surface.n, &mut cast)
                {
                    facing(s, j, l, radiance);
                }
            }
        }
        let mut answers = Vec::with_capacity(segments.len());
        (self.world).occluded_each(self.level, &segments, &mut answers);
        if known.is_none() {
            return answers;
        }
        let mut traced = answers.into_iter();
        (cast_rays.into_iter())
            .map(|cast| cast && traced.next().expect("a cast ray's answer"))
            .collect()
    }

    /// Whether anything lies on the shadow ray `ray` before `distance`.
    pub(super) fn blocked(&self, ray: &Ray, distance: f32) -> bool {
        self.world.occluded(ray, 0.0, distance)
    }

    /// The hit of sample `k` of `n` of pixel (x, y), whose [`pixel_hash`]
    /// is `hash`, or None for a miss.
    ///
    /// [`pixel_hash`]: crate::trace::sampling::pixel_hash
    pub(super) fn trace(&self, hash: u64, x: u32, y: u32, (k, n): (u32, u32)) -> Option<Surface> {
        let ray = self.sample_ray(hash, x, y, k, n);
        let hit = self.world.nearest(&ray, 0.0)?;
        let mut surface = self.surface(&hit, &ray);
        if self.plan.specular_filter == SpecularFilter::Footprint {
            let (dx, dy) = sample_offset(hash, k, n);
            let at = (x as f32 + dx, y as f32 + dy);
            let size = (self.scene.width, self.scene.height);
            let scene = (&self.world, &self.rays, size);
            surface.normal_variance = normal_variance(scene, &hit, &ray, at, n);
        }
        Some(surface)
    }

    /// What shading needs of `hit`, which `ray` found.
    fn surface(&self, hit: &WorldHit, ray: &Ray) -> Surface {
        let e = -ray.dir;
        let mut n = hit.hit.normal;
        if self.two_sided[hit.object] && n.dot(e) < 0.0 {
            // Planes, meshes and patches are seen from either side; closed shapes keep their outward normal.
            n = -n;
        }
        Surface {
            point: hit.hit.point,
            n,
            e,
            // Texture-mapped shininess (Figure 8): this hit's texel, if any.
            texel: (self.textures[hit.object].as_ref()).map(|texture| texture.value(hit.hit.uv)),
            object: hit.object as u32,
            normal_variance: 0.0,
        }
    }

    /// Add every model's radiance at `surface` into `out`, shading in `R`;
    /// `occluded(light, ray, distance)` says whether a shadow ray towards
    /// light `light` (its index in the frame) is blocked.
    pub(super) fn shade<R: Scalar>(
        &self,
        frame: &FramePlan,
        surface: &Surface,
        occluded: &mut impl FnMut(usize, &Ray, f32) -> bool,
        out: &mut [Vec3],
    ) {
        let object = surface.object as usize;
        let shaders = &self.plan.shaders[object];
        let filter = self.plan.specular_filter == SpecularFilter::Footprint;
        let sigma2 = filter.then_some(surface.normal_variance);
        add_ambient(shaders, out);
        for (j, light) in frame.lights.iter().enumerate() {
            let mut occluded = |ray: &Ray, to| occluded(j, ray, to);
            let Some((l, radiance)) = self.incident(light, surface.point, surface.n, &mut occluded)
            else {
                continue;
            };
            let fresnel = light.fresnel.as_ref().map(|table| table[object].as_slice());
            let (n, l, e) = (
                Vector3::splat(surface.n),
                Vector3::splat(l),
                Vector3::splat(surface.e),
            );
            let geometry = Geometry::<R>::from_unit(n, l, e, &HalfVector::new(l, e));
            let terms = LobeTerms::new(&geometry, self.plan.terms[object]);
            let at = (surface.texel, sigma2);
            add_light((&geometry, &terms), shaders, fresnel, at, radiance, out);
        }
    }

    /// The direction to `light` from `point` and the radiance arriving there,
    /// or None when the light is below the surface or, where the plan casts
    /// shadows, `occluded` says the shadow ray is blocked.
    #[inline]
    pub(super) fn incident(
        &self,
        light: &FrameLight,
        point: Vec3,
        n: Vec3,
        occluded: &mut impl FnMut(&Ray, f32) -> bool,
    ) -> Option<(Vec3, Vec3)> {
        let (l, distance, radiance) = match light.position {
            None => (light.direction, f32::INFINITY, light.radiance),
            Some(position) => {
                let to_light = position - point;
                // Past about 1.8e19 the squares overflow f32, and ∞ would
                // make the direction 0.
                let distance = length_any_size(to_light);
                // Inverse-square falloff, 1 at the light's distance from the target.
                let falloff = (light.distance / distance).powi(2);
                (to_light / distance, distance, light.radiance * falloff)
            }
        };
        if n.dot(l) <= 0.0 {
            return None;
        }
        if self.plan.shadows.is_some() {
            let offset = shadow_offset(point, self.scene_size);
            let shadow = Ray {
                origin: point + offset * n,
                dir: l,
            };
            if occluded(&shadow, distance) {
                return None;
            }
        }
        Some((l, radiance))
    }
}

/// Add every model's ambient part into `out`.
#[inline]
pub(super) fn add_ambient(shaders: &[Shader], out: &mut [Vec3]) {
    for (out, shader) in out.iter_mut().zip(shaders) {
        *out += shader.ambient();
    }
}

/// Add every model's diffuse and specular parts for one light into `out`;
/// `fresnel[model]` where F is constant over the frame, `texel` where a
/// roughness texture drives the shininess, `sigma2` where the lobes are
/// widened over the sample's footprint.
#[inline]
fn add_light<R: Scalar>(
    (geometry, terms): (&Geometry<R>, &LobeTerms<R>),
    shaders: &[Shader],
    fresnel: Option<&[f32]>,
    (texel, sigma2): (Option<f32>, Option<f32>),
    radiance: Vec3,
    out: &mut [Vec3],
) {
    for (m, (out, shader)) in out.iter_mut().zip(shaders).enumerate() {
        let f = match fresnel {
            Some(row) => R::splat(row[m]),
            None => shader.lobe.fresnel(geometry),
        };
        let lobe = texel.map_or(shader.lobe, |t| textured_lobe(shader.lobe, t));
        let v = match sigma2 {
            None => reflected(geometry, terms, shader, lobe, f),
            Some(sigma2) => filtered_reflected(geometry, terms, shader, lobe, f, R::splat(sigma2)),
        };
        *out += radiance * Vec3::new(v.x.to_f32(), v.y.to_f32(), v.z.to_f32());
    }
}

/// [`reflected`] with the lobe widened by the footprint's variance `sigma2`
/// (`specular_filter: "footprint"`).
#[inline(always)]
pub(super) fn filtered_reflected<R: Real>(
    geometry: &Geometry<R>,
    terms: &LobeTerms<R>,
    shader: &Shader,
    lobe: SpecularLobe,
    f: R,
    sigma2: R,
) -> Vector3<R> {
    let s = filtered_specular(&lobe, geometry, terms, f, sigma2);
    shader.reflected(lambert(geometry.n_dot_l), s)
}

#[cfg(test)]
mod tests {
    use super::shadow_offset;
    use glam::Vec3;

    /// The offset at a distance `d` from the origin along x.
    fn at(d: f32, size: f32) -> f32 {
        shadow_offset(Vec3::new(d, 0.0, 0.0), size)
    }

    #[test]
    fn the_shadow_offset_of_a_unit_scene_is_what_it_always_was() {
        // 10⁻⁴ · max(|P|, 1), to the bit, within the scene's size of the
        // origin; only planes (no size) keep it at every distance.
        for (d, size) in [
            (0.0, 2.4),
            (0.5, 2.4),
            (1.0, 2.4),
            (2.0, 2.4),
            (50.0, f32::INFINITY),
        ] {
            assert_eq!(at(d, size), 1e-4 * d.max(1.0), "|P| {d}, size {size}");
        }
        // A diagonal point: the length is the distance.
        let p = Vec3::new(1.2, -0.7, 0.4);
        assert_eq!(shadow_offset(p, 3.0), 1e-4 * p.length());
    }

    #[test]
    fn the_shadow_offset_follows_a_small_or_far_scene() {
        // A scene 2e-6 across at the origin: 10⁻⁴ of its size, not 10⁻⁴.
        assert_eq!(at(1e-6, 2e-6), 1e-4 * 2e-6);
        assert_eq!(at(0.0, 2e-6), 1e-4 * 2e-6);
        // 10⁵ from the origin, 2.4 across: 16 steps of f32 there (2⁻¹⁹ ·
        // 10⁵ = 0.19), not 10 units.
        assert_eq!(at(1e5, 2.4), 1e5 * 2f32.powi(-19));
        // A thousandth across, 1 from the origin: 16 steps at 1.
        assert_eq!(at(1.0, 1e-3), 2f32.powi(-19));
        // No size, or a size that is not a number: still positive.
        for size in [0.0, f32::NAN] {
            assert!(at(1.0, size) > 0.0 && at(0.0, size) > 0.0, "size {size}");
        }
    }

    #[test]
    fn the_shadow_ray_starts_off_the_surface_at_every_distance() {
        // The start moves by at least 8 of f32's steps along the normal,
        // from 10⁻³⁰ to 10³⁰ from the origin, whatever the scene's size.
        for e in -30..=30 {
            let d = 10f32.powi(e);
            for size in [1e-6, 1.0, 1e6, f32::INFINITY] {
                let offset = at(d, size);
                let start = d + offset;
                let step = d.next_up() - d;
                assert!(
                    offset.is_finite() && start - d >= 8.0 * step,
                    "|P| {d}, size {size}"
                );
            }
        }
    }
}
