//! Adaptive sampling (`samples: "adaptive"`, issue 15): every pixel's
//! centre first, then [`REFINED_SAMPLES`] stratified samples in the pixels
//! that need them, in three passes over the frame:
//!
//! 1. The first pass: each pixel's centre, traced (or taken from the
//!    trace-once cache) and shaded with every model, as at 1 sample; what
//!    the centre hit is kept (the object, or the background). On the
//!    orthographic sphere the pixel's coverage is the silhouette disc's
//!    exact area in it ([`Disc`]).
//! 2. The decision, from the first pass only: a pixel is refined where its
//!    centre hit another object than one of its 8 neighbours' or faces
//!    another set of lights (N·L > 0 for the first 7: the terminator), a
//!    silhouette, one object in front of another, a light's terminator;
//!    on the sphere, where the disc covers it partly, and where the
//!    terminator crosses a neighbour of a pixel of the disc (the normal of
//!    a centre off the disc taken at the rim's nearest point, so that a
//!    lit crescent thinner than a pixel is found); and where, for some
//!    model, its value differs from a horizontal or vertical neighbour's
//!    with the same hit by more than [`REFINE_TOLERANCE`](crate::plan::REFINE_TOLERANCE) of max(1, either
//!    value): narrow highlights, the grazing rim, shadow and texture edges;
//!    in the general kernel, also where its normal turns from such a
//!    neighbour's by more than [`REFINE_TURN_COS`](crate::plan::REFINE_TURN_COS)
//!    allows, where a lit feature narrower than a pixel can hide between
//!    two centres.
//! 3. The refinement: those pixels traced again at [`REFINED_SAMPLES`]
//!    stratified samples (the general kernel's per-sample path; on the
//!    sphere, 8 samples of a pixel per SIMD packet). With the exact
//!    coverage, the samples give only the shading: the mean over the
//!    samples that hit, times the exact area. A pixel the silhouette
//!    crosses that faces a light (at its centre's normal or at any of its
//!    corners', [`Disc::normals_across`]) gets [`PARTIAL_SAMPLES`]: only
//!    its samples inside the disc count, and a grazing highlight there
//!    varies fastest. A light so near the back that its lit crescent is
//!    thinner than [`THIN_CRESCENT_PIXELS`](crate::plan::THIN_CRESCENT_PIXELS)
//!    is integrated along the crescent instead ([`Crescent`]). In the
//!    general kernel, the samples cast no shadow
//!    rays towards a light that the centres around them all saw reaching
//!    them ([`consensus`]).
//!
//! Every first-pass value is a function of its pixel alone, so the decision
//! and the refined values are too: a frame has the same bits for any
//! thread count and any split into bands (a pixel's neighbours are read
//! from the whole frame's first pass, not from its band's).

use super::consensus::{Consensus, Shadowed, consensus};
use super::coverage::Disc;
use super::crescent::Crescent;
use super::decision::refined_pixels;
use super::general::Surface;
use super::packet::{OrthographicSphere, RefinedRow};
use super::visibility::{RefinedHits, Visibility};
use super::{Renderer, average};
use crate::brdf::Scalar;
use crate::plan::{FramePlan, Kernel, PARTIAL_SAMPLES, REFINED_SAMPLES};
use crate::scene::Projection;
use crate::trace::band::Band;
use crate::trace::ray::Ray;
use crate::trace::sampling::pixel_hash;
use glam::Vec3;
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// What a pixel's centre hit: the background.
pub(super) const MISS: u32 = 0;

/// The flag of a pixel the sphere's silhouette covers partly (or whose
/// centre's hit disagrees with the exact coverage): always refined.
pub(super) const PARTIAL: u32 = 1 << 31;

/// The lights whose N·L > 0 a hit records, one bit each above the object.
pub(super) const LIT_LIGHTS: usize = 7;

/// The bit of the first light in a hit.
const LIT_SHIFT: u32 = 24;

/// The lights' bits in a hit, shifted down by [`LIT_SHIFT`].
const LIT_MASK: u32 = (1 << LIT_LIGHTS) - 1;

/// What a centre hit: `object` + 1 (below 2²⁴) and which of the first
/// [`LIT_LIGHTS`] lights, `towards` each of them, face its normal `n`.
fn hit_of(object: u32, towards: impl Iterator<Item = Vec3>, n: Vec3) -> u32 {
    let lit = (towards.take(LIT_LIGHTS).enumerate())
        .filter(|(_, l)| n.dot(*l) > 0.0)
        .fold(0, |bits, (i, _)| bits | 1 << i);
    (object + 1).min((1 << LIT_SHIFT) - 1) | lit << LIT_SHIFT
}

/// One row of the first pass, what the decision reads of it.
#[derive(Clone, Copy)]
pub(super) struct FirstRow<'a> {
    /// Every model's r + g + b at each pixel's centre.
    pub(super) sums: &'a [f32],
    /// What each centre hit ([`hit_of`], [`MISS`], with [`PARTIAL`]).
    pub(super) hits: &'a [u32],
    /// Each centre's normal (any where it missed), in the general kernel;
    /// the orthographic sphere's kernel has none, since off its refined
    /// ring its normals turn by less than
    /// [`REFINE_TURN_COS`](crate::plan::REFINE_TURN_COS) allows between
    /// neighbours (docs/sampling.md).
    pub(super) normals: Option<&'a [Vec3]>,
    /// Each centre's shadow rays, in the general kernel.
    pub(super) shadowed: Option<&'a [Shadowed]>,
}

impl Renderer<'_> {
    /// [`Renderer::render_bands`] with adaptive sampling (the module's
    /// three passes).
    pub(super) fn render_adaptive<'b>(
        &self,
        frame: &FramePlan,
        cached: Option<&Visibility>,
        bands: impl ParallelIterator<Item = Band<'b>>,
    ) {
        let (width, height, models) = self.size();
        let mut bands: Vec<Band<'b>> = bands.collect();
        bands.sort_unstable_by_key(|band| band.first_row);
        let mut hits: Vec<Vec<u32>> = (bands.iter())
            .map(|band| vec![MISS; band.coverage.len()])
            .collect();
        let mut sums: Vec<Vec<f32>> = vec![Vec::new(); bands.len()];
        let disc = self.silhouette();
        let mut normals: Vec<Vec<Vec3>> = (bands.iter())
            .map(|band| match disc {
                Some(_) => Vec::new(),
                None => vec![Vec3::ZERO; band.coverage.len()],
            })
            .collect();
        let mut shadowed: Vec<Vec<Shadowed>> = (bands.iter())
            .map(|band| match disc {
                Some(_) => Vec::new(),
                None => vec![Shadowed::default(); band.coverage.len()],
            })
            .collect();
        (bands
            .par_iter_mut()
            .zip(&mut hits)
            .zip(&mut sums)
            .zip(&mut normals)
            .zip(&mut shadowed))
        .for_each(|((((band, hits), sums), normals), shadowed)| {
            let centres = (&mut hits[..], &mut normals[..], &mut shadowed[..]);
            self.first_pass(frame, cached, disc.as_ref(), band, centres);
            *sums = band.color.iter().map(|v| v.element_sum()).collect();
        });

        let mut rows: Vec<FirstRow> = Vec::with_capacity(height as usize);
        let bands_rows = sums.iter().zip(&hits).zip(&normals).zip(&shadowed);
        for (((sums, hits), normals), shadowed) in bands_rows {
            let width = width as usize;
            for (y, (sums, hits)) in sums
                .chunks(width * models)
                .zip(hits.chunks(width))
                .enumerate()
            {
                let general = disc.is_none();
                rows.push(FirstRow {
                    sums,
                    hits,
                    normals: general.then(|| &normals[y * width..][..width]),
                    shadowed: general.then(|| &shadowed[y * width..][..width]),
                });
            }
        }
        assert_eq!(
            rows.len(),
            height as usize,
            "bands that do not cover the frame"
        );
        let exact = disc.is_some();
        let mut refine = refined_pixels(&rows, models, exact);
        if !exact {
            // The sphere's exact coverage sees it at any size.
            for (refine, narrow) in refine.iter_mut().zip(&self.narrow) {
                if !narrow.is_empty() {
                    refine.extend(narrow);
                    refine.sort_unstable();
                    refine.dedup();
                }
            }
        }

        let sphere = match self.plan.kernel {
            Kernel::OrthographicSphere { center, radius } => {
                Some(OrthographicSphere::new(self, frame, center, radius))
            }
            _ => None,
        };
        let crescents: Vec<Crescent> = match &disc {
            Some(disc) => (frame.lights.iter().enumerate())
                .filter_map(|(j, light)| Crescent::of(disc, j, light.direction))
                .collect(),
            None => Vec::new(),
        };
        bands.par_iter_mut().for_each(|band| {
            for (y, color, coverage) in band.rows() {
                let pixels = &refine[y as usize];
                if let (Some(sphere), Some(disc)) = (&sphere, &disc) {
                    // A lit pixel the silhouette crosses: the grazing
                    // highlight varies fastest there, and only its samples
                    // inside the disc count.
                    let hits = rows[y as usize].hits;
                    let (partial, whole): (Vec<u32>, Vec<u32>) = pixels.iter().partition(|&&x| {
                        coverage[x as usize] < 1.0 && hits[x as usize] >> LIT_SHIFT & LIT_MASK != 0
                    });
                    for (pixels, samples) in
                        [(&whole, REFINED_SAMPLES), (&partial, PARTIAL_SAMPLES)]
                    {
                        let row = RefinedRow {
                            sphere,
                            y,
                            pixels,
                            samples,
                            color: &mut *color,
                            coverage,
                            ring: cached.and_then(|cached| cached.ring_row(frame, y)),
                            disc,
                            crescents: &crescents,
                        };
                        self.level.run(row);
                    }
                    continue;
                }
                let kept = cached.and_then(|cached| cached.refined_hits(frame));
                // Shaded in lanes from the cache only, as the stratified
                // rows are: the frames traced every time, shaded one sample
                // at a time, are what the cached frames are tested against.
                let lanes = kept.is_some() && self.shades_in_lanes();
                let narrow = &self.narrow[y as usize];
                for &x in pixels {
                    let out = &mut color[x as usize * models..][..models];
                    let known = match narrow.binary_search(&x) {
                        // The centres around saw something else.
                        Ok(_) => Consensus::NONE,
                        Err(_) => consensus(&rows, (x, y)),
                    };
                    coverage[x as usize] = match self.plan.kernel {
                        Kernel::GeneralF64 => {
                            self.refined::<f64>(frame, (x, y), (kept, known), false, out)
                        }
                        _ => self.refined::<f32>(frame, (x, y), (kept, known), lanes, out),
                    };
                }
            }
        });
        let refined: usize = refine.iter().map(Vec::len).sum();
        self.refined.fetch_add(refined as u64, Ordering::Relaxed);
    }

    /// The orthographic sphere's silhouette, where the plan chose its kernel.
    pub(super) fn silhouette(&self) -> Option<Disc> {
        let Kernel::OrthographicSphere { center, radius } = self.plan.kernel else {
            return None;
        };
        let Projection::Orthographic { height } = self.scene.camera.projection else {
            return None;
        };
        let size = (self.scene.width, self.scene.height);
        Some(Disc::new(&self.rays, height, size, center, radius))
    }

    /// The first pass over `band`: each pixel's centre, what it hit written
    /// into `hits`; on the sphere (`disc`), the exact coverage, elsewhere
    /// the centres' normals into `normals` and their shadow rays into
    /// `shadowed`.
    fn first_pass(
        &self,
        frame: &FramePlan,
        cached: Option<&Visibility>,
        disc: Option<&Disc>,
        band: &mut Band,
        (hits, normals, shadowed): (&mut [u32], &mut [Vec3], &mut [Shadowed]),
    ) {
        let width = band.width as usize;
        let Some(disc) = disc else {
            let centres = (hits, normals, shadowed);
            return match self.plan.kernel {
                Kernel::GeneralF64 => {
                    self.first_pass_general::<f64>(frame, cached, false, band, centres)
                }
                _ => {
                    let lanes = self.shades_in_lanes();
                    self.first_pass_general::<f32>(frame, cached, lanes, band, centres)
                }
            };
        };
        self.render_pass(frame, cached, rayon::iter::once(band.reborrow()));
        // The sphere's lights are at infinity.
        let towards: Vec<Vec3> = frame.lights.iter().map(|light| light.direction).collect();
        let columns: Vec<f64> = (0..width as u32).map(|x| disc.column(x)).collect();
        // A partly covered pixel faces a light where any of its part of
        // the disc does.
        let partial_hit = |x: u32, y| {
            (disc.normals_across(x, y).into_iter())
                .fold(0, |bits, n| bits | hit_of(0, towards.iter().copied(), n))
        };
        let rows = band.coverage.chunks_mut(width).zip(hits.chunks_mut(width));
        for (dy, (coverage, hits)) in rows.enumerate() {
            let y = band.first_row + dy as u32;
            // Away from the silhouette, the centre's coverage is exact.
            let v = disc.row(y);
            for ((&coverage, own), &u) in coverage.iter().zip(hits.iter_mut()).zip(&columns) {
                *own = if coverage > 0.0 {
                    hit_of(0, towards.iter().copied(), disc.normal_of(u, v))
                } else {
                    MISS
                };
            }
            let partial: Vec<(u32, f32)> = match cached.and_then(|cached| cached.ring_pixels(y)) {
                Some(ring) => ring.pixels().collect(),
                None => (0..width as u32)
                    .filter_map(|x| Some((x, disc.partial(x, y, coverage[x as usize] > 0.0)?)))
                    .collect(),
            };
            for (x, exact) in partial {
                hits[x as usize] = partial_hit(x, y) | PARTIAL;
                coverage[x as usize] = exact;
            }
        }
    }

    /// The general kernel's first pass, shading in `R`: [`Renderer::pixel_in`]
    /// at 1 sample, keeping what each centre hit, its normal and its shadow
    /// rays; the rows in `cached` shaded in lanes with `lanes`
    /// ([`Renderer::shade_in_lanes`]).
    fn first_pass_general<R: Scalar>(
        &self,
        frame: &FramePlan,
        cached: Option<&Visibility>,
        lanes: bool,
        band: &mut Band,
        (hits, normals, shadowed): (&mut [u32], &mut [Vec3], &mut [Shadowed]),
    ) {
        let (width, models) = (band.width as usize, band.models);
        let rows = band
            .rows()
            .zip(hits.chunks_mut(width))
            .zip(normals.chunks_mut(width))
            .zip(shadowed.chunks_mut(width));
        for ((((y, color, coverage), hits), normals), shadowed) in rows {
            let row = cached.and_then(|cached| cached.general_row(y));
            if let (Some(row), true) = (row, lanes) {
                // At one sample a pixel, the first pass's, a cached row
                // holds each pixel's centre alone.
                self.shade_row_in_lanes(frame, row, (color, coverage), Some(&mut *shadowed));
            }
            let pixels = color
                .chunks_mut(models)
                .zip(coverage)
                .zip(hits)
                .zip(normals)
                .zip(shadowed);
            for (x, ((((out, coverage), hit), normal), shadowed)) in pixels.enumerate() {
                let surface = match row {
                    Some(row) => row.pixel(x).first().copied(),
                    None => self.trace(0, x as u32, y, (0, 1)),
                };
                if row.is_none() || !lanes {
                    out.fill(Vec3::ZERO);
                    if let Some(surface) = &surface {
                        let mut cast = |light, ray: &Ray, to| {
                            let blocked = self.blocked(ray, to);
                            shadowed.add(light, blocked);
                            blocked
                        };
                        self.shade::<R>(frame, surface, &mut cast, out);
                    }
                    *coverage = if surface.is_some() { 1.0 } else { 0.0 };
                }
                *normal = surface.map_or(Vec3::ZERO, |s| s.n);
                *hit = surface.map_or(MISS, |s| {
                    let towards = (frame.lights.iter())
                        .map(|light| light.position.map_or(light.direction, |p| p - s.point));
                    hit_of(s.object, towards, s.n)
                });
            }
        }
    }

    /// Pixel (x, y) at [`REFINED_SAMPLES`] stratified samples in the
    /// general kernel, shading in `R`: its models' radiance written into
    /// `out`, its coverage returned. The samples' hits are taken from
    /// `kept` where an earlier frame traced them, and kept there if not;
    /// they are shaded in lanes with `lanes` ([`Renderer::shade_in_lanes`]).
    /// Their shadow rays towards the lights `known` shows reaching the pixel
    /// are not cast ([`consensus`]).
    fn refined<R: Scalar>(
        &self,
        frame: &FramePlan,
        (x, y): (u32, u32),
        (kept, known): (Option<&RefinedHits>, Consensus),
        lanes: bool,
        out: &mut [Vec3],
    ) -> f32 {
        let trace = || {
            let hash = pixel_hash(frame.seed, x, y);
            (0..REFINED_SAMPLES)
                .filter_map(|k| self.trace(hash, x, y, (k, REFINED_SAMPLES)))
                .collect::<Vec<_>>()
        };
        let hits: Arc<[Surface]> = match kept {
            Some(kept) => kept.get_or_trace((x, y), trace),
            None => trace().into(),
        };
        if lanes {
            let mut coverage = [0.0];
            let one_pixel = |_| 0..hits.len();
            self.shade_in_lanes(
                frame,
                (&hits, known),
                one_pixel,
                REFINED_SAMPLES,
                (out, &mut coverage, None),
            );
            return coverage[0];
        }
        let answers = self.shadows(frame, &hits, known);
        self.shade_all::<R>(frame, &hits, &mut answers.iter(), out);
        average(out, hits.len() as u32, REFINED_SAMPLES)
    }
}
