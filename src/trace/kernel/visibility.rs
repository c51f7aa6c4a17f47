//! The trace-once cache (issue 14): when the camera and the objects are
//! static and every frame puts its samples in the same places, every frame
//! has the same primary visibility. It is traced once per sequence (per
//! process, so per shard), keeping what shading needs of each sample that
//! hit; each frame then only shades it, with the shadow rays the plan
//! requires. The plan decides ([`crate::plan::Visibility`]), within a
//! memory budget.
//!
//! A frame shaded from the cache is the same to the bit as one traced: the
//! cache holds what the kernels' own trace returns, and the same shading
//! functions take it in the same order (`tests/visibility.rs`).
//!
//! An adaptive render of the orthographic sphere refines every pixel its
//! silhouette crosses, in every frame, and the silhouette does not move:
//! the cache also keeps those pixels' refined samples ([`RingRow`]), at
//! both of the counts a frame may give them.

use super::Renderer;
use super::general::Surface;
use super::packet::{LANES, PacketSample, Sphere};
use crate::plan::{
    FramePlan, GENERAL_SAMPLE_BYTES, Kernel, PACKET_SAMPLE_BYTES, PARTIAL_SAMPLES, REFINED_SAMPLES,
};
use crate::scene::Sampling;
use crate::trace::sampling::pixel_hash;
use rayon::prelude::*;

// The plan's budget counts these sizes.
const _: () = assert!(size_of::<Surface>() as u64 <= GENERAL_SAMPLE_BYTES);
const _: () = assert!(size_of::<PacketSample>() as u64 <= PACKET_SAMPLE_BYTES);

/// Every sample's primary hit of a frame, row by row.
#[derive(Debug)]
pub(super) struct Visibility {
    /// The seed the sample positions were placed with.
    seed: u64,
    hits: Hits,
    /// `ring[y]`: an adaptive render's refined samples of the sphere's
    /// silhouette in row y.
    ring: Option<Vec<RingRow>>,
}

/// The pixels of a row that the orthographic sphere's silhouette crosses,
/// each with its refined samples: [`REFINED_SAMPLES`], then
/// [`PARTIAL_SAMPLES`], 8 a packet, as the refinement traces them.
#[derive(Debug)]
pub(super) struct RingRow {
    /// The pixels' x, ascending.
    pixels: Vec<u32>,
    /// Their exact coverage.
    coverage: Vec<f32>,
    samples: Vec<PacketSample>,
}

/// The packets of `n` samples of one pixel.
const fn packets(n: u32) -> usize {
    n.div_ceil(LANES as u32) as usize
}

/// The packets a pixel of the ring keeps.
const RING_PACKETS: usize = packets(REFINED_SAMPLES) + packets(PARTIAL_SAMPLES);

// The plan's budget counts them.
const _: () = assert!(RING_PACKETS as u64 == crate::plan::RING_PACKETS);

impl RingRow {
    /// Each pixel's x and exact coverage.
    pub fn pixels(&self) -> impl Iterator<Item = (u32, f32)> + '_ {
        self.pixels
            .iter()
            .copied()
            .zip(self.coverage.iter().copied())
    }

    /// Pixel `x`'s `n` refined samples, if the ring holds them.
    pub fn samples(&self, x: u32, n: u32) -> Option<&[PacketSample]> {
        let i = self.pixels.binary_search(&x).ok()?;
        let pixel = &self.samples[i * RING_PACKETS..][..RING_PACKETS];
        let (refined, partial) = pixel.split_at(packets(REFINED_SAMPLES));
        match n {
            REFINED_SAMPLES => Some(refined),
            PARTIAL_SAMPLES => Some(partial),
            _ => None,
        }
    }
}

/// A row's hits, in the form the kernel that traced them shades.
#[derive(Debug)]
enum Hits {
    /// The general kernel's: `rows[y]`.
    General(Vec<RowHits>),
    /// The orthographic-sphere kernel's: `rows[y][packet · samples + k]`.
    Packet(Vec<Vec<PacketSample>>),
}

/// One row's hits in the general kernel: the hits of each pixel in sample
/// order, pixel after pixel, misses left out.
#[derive(Debug)]
pub(super) struct RowHits {
    surfaces: Vec<Surface>,
    /// `ends[x]`: one past pixel x's last hit in `surfaces`.
    ends: Vec<u32>,
}

impl RowHits {
    /// The hits of pixel `x`.
    pub fn pixel(&self, x: usize) -> &[Surface] {
        let start = x.checked_sub(1).map_or(0, |before| self.ends[before]);
        &self.surfaces[start as usize..self.ends[x] as usize]
    }
}

impl Visibility {
    /// Trace every sample of a frame of `renderer`'s scene once, with the
    /// kernel its plan chose.
    pub fn trace(renderer: &Renderer) -> Visibility {
        let scene = renderer.scene;
        let (width, height, seed) = (scene.width, scene.height, scene.seed);
        let samples = renderer.samples();
        let hits = match renderer.plan.kernel {
            Kernel::General | Kernel::GeneralF64 => Hits::General(
                (0..height)
                    .into_par_iter()
                    .map(|y| {
                        let mut row = RowHits {
                            surfaces: Vec::new(),
                            ends: Vec::with_capacity(width as usize),
                        };
                        for x in 0..width {
                            let hash = renderer.hash(seed, x, y);
                            let traced = (0..samples)
                                .filter_map(|k| renderer.trace(hash, x, y, (k, samples)));
                            row.surfaces.extend(traced);
                            row.ends.push(row.surfaces.len() as u32);
                        }
                        row.surfaces.shrink_to_fit();
                        row
                    })
                    .collect(),
            ),
            Kernel::OrthographicSphere { center, radius } => {
                let sphere = &Sphere::new(renderer, center, radius);
                Hits::Packet(
                    (0..height)
                        .into_par_iter()
                        .map(|y| {
                            (0..width)
                                .step_by(LANES)
                                .flat_map(|x0| {
                                    let lanes = LANES.min((width - x0) as usize);
                                    let hashes = sphere.hashes(seed, x0, y);
                                    (0..samples)
                                        .map(move |k| sphere.trace(&hashes, x0, y, k, lanes))
                                })
                                .collect()
                        })
                        .collect(),
                )
            }
        };
        let ring = match (renderer.plan.kernel, renderer.plan.sampling) {
            (Kernel::OrthographicSphere { center, radius }, Sampling::Adaptive) => {
                Some(ring(renderer, &Sphere::new(renderer, center, radius), seed))
            }
            _ => None,
        };
        Visibility { seed, hits, ring }
    }

    /// `frame` places its samples where the cache's were traced: one sample
    /// is the pixel's centre whatever the seed.
    pub fn places(&self, frame: &FramePlan, samples: u32) -> bool {
        samples == 1 || frame.seed == self.seed
    }

    /// Row `y`'s silhouette ring, whose pixels do not depend on the frame.
    pub fn ring_pixels(&self, y: u32) -> Option<&RingRow> {
        self.ring.as_ref()?.get(y as usize)
    }

    /// Row `y`'s silhouette ring, if `frame` places its refined samples
    /// where the cache's were traced.
    pub fn ring_row(&self, frame: &FramePlan, y: u32) -> Option<&RingRow> {
        self.ring_pixels(y).filter(|_| frame.seed == self.seed)
    }

    /// Row `y`'s hits, traced by the general kernel.
    pub fn general_row(&self, y: u32) -> Option<&RowHits> {
        match &self.hits {
            Hits::General(rows) => rows.get(y as usize),
            Hits::Packet(_) => None,
        }
    }

    /// Row `y`'s packets, traced by the orthographic-sphere kernel.
    pub fn packet_row(&self, y: u32) -> Option<&[PacketSample]> {
        match &self.hits {
            Hits::Packet(rows) => rows.get(y as usize).map(Vec::as_slice),
            Hits::General(_) => None,
        }
    }
}

/// Every row's [`RingRow`] of the sphere, its samples placed by `seed`:
/// the pixels an adaptive render's first pass flags partial
/// ([`super::coverage::Disc::partial`]).
fn ring(renderer: &Renderer, sphere: &Sphere, seed: u64) -> Vec<RingRow> {
    let disc = renderer
        .silhouette()
        .expect("the orthographic sphere's silhouette");
    let width = renderer.scene.width;
    (0..renderer.scene.height)
        .into_par_iter()
        .map(|y| {
            let mut row = RingRow {
                pixels: Vec::new(),
                coverage: Vec::new(),
                samples: Vec::new(),
            };
            for x0 in (0..width).step_by(LANES) {
                let lanes = LANES.min((width - x0) as usize);
                let centres = sphere.trace(&[0; LANES], x0, y, 0, lanes);
                for (i, x) in (x0..x0 + lanes as u32).enumerate() {
                    let Some(exact) = disc.partial(x, y, centres.hit >> i & 1 != 0) else {
                        continue;
                    };
                    let hash = pixel_hash(seed, x, y);
                    row.pixels.push(x);
                    row.coverage.push(exact);
                    for n in [REFINED_SAMPLES, PARTIAL_SAMPLES] {
                        let traced = (0..n)
                            .step_by(LANES)
                            .map(|k0| sphere.trace_samples((x, y), (hash, k0, n)));
                        row.samples.extend(traced);
                    }
                }
            }
            row
        })
        .collect()
}
