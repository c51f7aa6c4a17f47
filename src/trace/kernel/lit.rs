//! The general kernel's rows of cached hits, shaded eight lit samples at
//! a time in SIMD lanes.
//!
//! A row whose hits were traced once ([`super::visibility`]) is shaded in
//! three steps:
//! 1. the pairs of a sample and a light it faces are found, and their
//!    shadow rays answered in packets ([`Renderer::facing`]);
//! 2. each (sample, light) pair the light reaches is shaded with every
//!    model, eight pairs of one object to a packet of [`F32x8`] lanes, at
//!    the CPU's SIMD level;
//! 3. each pixel's sums are made in the scalar order: a sample's ambient,
//!    then its lights, sample after sample.
//!
//! The lanes do the scalar shading's operations ([`crate::math::F32x8`]), so
//! each pair's value, and so each pixel, has the bits that
//! [`Renderer::shade_pixel`] gives it. Rows with a roughness texture or
//! lobes widened over the footprint ([`Renderer::shades_in_lanes`]) and the
//! f64 kernel shade one sample at a time.

use super::consensus::{Consensus, Shadowed};
use super::general::{Surface, add_ambient};
use super::packet::times;
use super::visibility::RowHits;
use super::{Renderer, average, reflected};
use crate::brdf::{Geometry, HalfVector, LobeTerms, SpecularLobe, Vector3};
use crate::math::F32x8;
use crate::plan::FramePlan;
use crate::scene::SpecularFilter;
use glam::Vec3;
use std::ops::Range;

/// Pairs shaded together.
const LANES: usize = 8;

/// A sample a light reaches: the sample's index in its row, the light's in
/// the frame, the unit direction to the light and the radiance arriving.
#[derive(Clone, Copy, Debug)]
struct Lit {
    surface: u32,
    light: u32,
    l: Vec3,
    radiance: Vec3,
}

impl Renderer<'_> {
    /// Whether the general kernel's cached rows are shaded in lanes: no
    /// object has a roughness texture (whose lobe changes from sample to
    /// sample) and the lobes are not widened over the footprint.
    pub(super) fn shades_in_lanes(&self) -> bool {
        self.plan.specular_filter != SpecularFilter::Footprint
            && self.textures.iter().all(Option::is_none)
    }

    /// Every pixel of `row` into `color` (its models' radiance) and
    /// `coverage`: what [`Renderer::shade_pixel`] gives each, shaded in lanes;
    /// into `shadowed`, if given, each pixel's [`Shadowed`] rays.
    pub(super) fn shade_row_in_lanes(
        &self,
        frame: &FramePlan,
        row: &RowHits,
        (color, coverage): (&mut [Vec3], &mut [f32]),
        shadowed: Option<&mut [Shadowed]>,
    ) {
        let pixels = |x| row.range(x);
        self.shade_in_lanes(
            frame,
            (row.surfaces(), Consensus::NONE),
            pixels,
            self.samples(),
            (color, coverage, shadowed),
        );
    }

    /// Pixels of `samples` samples each into `color` (their models'
    /// radiance) and `coverage`, pixel x's hits being `surfaces[pixels(x)]`
    /// in sample order, the shadow rays towards the lights `known` shows
    /// reaching them not cast: what [`Renderer::shade_all`] and [`average`]
    /// give each, shaded in lanes. Into `shadowed`, if given, each pixel's
    /// [`Shadowed`] rays.
    pub(super) fn shade_in_lanes(
        &self,
        frame: &FramePlan,
        (surfaces, known): (&[Surface], Consensus),
        pixels: impl Fn(usize) -> Range<usize>,
        samples: u32,
        (color, coverage, shadowed): (&mut [Vec3], &mut [f32], Option<&mut [Shadowed]>),
    ) {
        let mut facing = Vec::new();
        let blocked = self.facing(frame, surfaces, known, |s, j, l, radiance| {
            let (surface, light) = (s as u32, j as u32);
            facing.push(Lit {
                surface,
                light,
                l,
                radiance,
            });
        });
        // Each sample's rays, for the adaptive decision's neighbours.
        let mut rays = (shadowed.as_ref()).map(|_| vec![Shadowed::default(); surfaces.len()]);
        if let Some(rays) = &mut rays {
            for (pair, &blocked) in facing.iter().zip(&blocked) {
                rays[pair.surface as usize].add(pair.light as usize, blocked);
            }
        }
        // With shadows, each facing pair cast one shadow ray, in order.
        let lit: Vec<Lit> = if blocked.is_empty() {
            facing
        } else {
            (facing.into_iter().zip(blocked))
                .filter_map(|(pair, blocked)| (!blocked).then_some(pair))
                .collect()
        };
        let models = self.plan.labels.len();
        let mut values = vec![Vec3::ZERO; lit.len() * models];
        let pairs = Pairs {
            renderer: self,
            frame,
            surfaces,
        };
        self.level.run(LitPackets {
            pairs,
            lit: &lit,
            values: &mut values,
        });
        let mut next = 0;
        for (x, (out, coverage)) in color.chunks_mut(models).zip(coverage).enumerate() {
            out.fill(Vec3::ZERO);
            let range = pixels(x);
            for s in range.clone() {
                add_ambient(&self.plan.shaders[surfaces[s].object as usize], out);
                while lit.get(next).is_some_and(|pair| pair.surface as usize == s) {
                    for (out, value) in out.iter_mut().zip(&values[next * models..]) {
                        *out += *value;
                    }
                    next += 1;
                }
            }
            *coverage = average(out, range.len() as u32, samples);
        }
        if let (Some(shadowed), Some(rays)) = (shadowed, rays) {
            for (x, shadowed) in shadowed.iter_mut().enumerate() {
                *shadowed = pixels(x).fold(Shadowed::default(), |all, s| all.union(rays[s]));
            }
        }
    }
}

/// Step 2 of [`Renderer::shade_row_in_lanes`], compiled for a SIMD level by
/// [`Level::run`](crate::math::simd::Level::run) (a [`pulp::NullaryFnOnce`],
/// whose `call` can be inlined into the level's clone, down to the
/// models' lanes): every pair's radiance by each model, pair-major.
struct LitPackets<'a> {
    pairs: Pairs<'a>,
    lit: &'a [Lit],
    values: &'a mut [Vec3],
}

/// What shading a pair needs beyond the pair: the frame and the row's samples.
struct Pairs<'a> {
    renderer: &'a Renderer<'a>,
    frame: &'a FramePlan,
    surfaces: &'a [Surface],
}

impl pulp::NullaryFnOnce for LitPackets<'_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let models = self.pairs.renderer.plan.labels.len();
        let object = |pair: &Lit| self.pairs.surfaces[pair.surface as usize].object;
        let mut start = 0;
        while start < self.lit.len() {
            // A packet's pairs share an object, and so its models.
            let first = object(&self.lit[start]);
            let count = (self.lit[start..].iter().take(LANES))
                .take_while(|pair| object(pair) == first)
                .count();
            let pairs = &self.lit[start..start + count];
            let values = &mut self.values[start * models..(start + count) * models];
            self.pairs.packet(pairs, first as usize, values);
            start += count;
        }
    }
}

impl Pairs<'_> {
    /// `pairs` (at most [`LANES`], on object `object`) shaded by each
    /// model into `values`, pair-major.
    #[inline(always)]
    fn packet(&self, pairs: &[Lit], object: usize, values: &mut [Vec3]) {
        // Lanes past the pairs repeat the last: valid input, results unused.
        let pair = |i: usize| &pairs[i.min(pairs.len() - 1)];
        let surface = |i: usize| &self.surfaces[pair(i).surface as usize];
        let lanes = |of: &dyn Fn(usize) -> Vec3| {
            let v: [Vec3; LANES] = std::array::from_fn(of);
            Vector3::new(
                F32x8::new(v.map(|v| v.x)),
                F32x8::new(v.map(|v| v.y)),
                F32x8::new(v.map(|v| v.z)),
            )
        };
        let n = lanes(&|i| surface(i).n);
        let e = lanes(&|i| surface(i).e);
        let l = lanes(&|i| pair(i).l);
        let radiance = lanes(&|i| pair(i).radiance);
        let geometry = Geometry::from_unit(n, l, e, &HalfVector::new(l, e));
        // F for the frame, per light and model, where the plan hoisted it.
        let tables: [Option<&[f32]>; LANES] = std::array::from_fn(|i| {
            let light = &self.frame.lights[pair(i).light as usize];
            light.fresnel.as_ref().map(|table| table[object].as_slice())
        });
        let terms = LobeTerms::new(&geometry, self.renderer.plan.terms[object]);
        let models = values.len() / pairs.len();
        for (m, shader) in self.renderer.plan.shaders[object].iter().enumerate() {
            let f = fresnel(shader.lobe, &geometry, &tables, m);
            let value = reflected(&geometry, &terms, shader, shader.lobe, f);
            let value = times(radiance, value);
            for (i, out) in values.chunks_exact_mut(models).enumerate() {
                out[m] = Vec3::new(value.x.0[i], value.y.0[i], value.z.0[i]);
            }
        }
    }
}

/// Model `m`'s F in each lane: the frame's where `tables` holds it, else
/// the lobe's at the lane's geometry, as the scalar shading takes it.
#[inline(always)]
fn fresnel(
    lobe: SpecularLobe,
    geometry: &Geometry<F32x8>,
    tables: &[Option<&[f32]>; LANES],
    m: usize,
) -> F32x8 {
    let computed = if tables.iter().all(Option::is_some) {
        F32x8::ZERO
    } else {
        lobe.fresnel(geometry)
    };
    F32x8::new(std::array::from_fn(|i| {
        tables[i].map_or(computed.0[i], |row| row[m])
    }))
}
