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
//!
//! In the general kernel the pixels an adaptive render refines do move
//! with the light (highlights, terminators, shadow edges), but most are
//! refined in frame after frame (silhouettes, creases), and a pixel's
//! refined samples hit the same surfaces in every frame. So each refined
//! pixel's hits are kept as the first frame that refines it traces them
//! ([`RefinedHits`]), within what the budget leaves, and every later frame
//! shades them without tracing.

use super::Renderer;
use super::general::Surface;
use super::packet::{LANES, PacketSample, Sphere};
use crate::plan::{
    self, FramePlan, GENERAL_SAMPLE_BYTES, Kernel, PACKET_SAMPLE_BYTES, PARTIAL_SAMPLES,
    REFINED_SAMPLES, VISIBILITY_BUDGET_BYTES,
};
use crate::scene::Sampling;
use crate::trace::sampling::pixel_hash;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, PoisonError, RwLock};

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
    /// An adaptive render's refined pixels in the general kernel, kept as
    /// frames trace them.
    refined: Option<RefinedHits>,
}

/// The hits of the refined samples of each pixel an adaptive render has
/// refined so far in the general kernel, in sample order, misses left out:
/// what [`Renderer::trace`] gives for them, so that shading them is
/// shading the traced samples, to the bit. Filled by whichever frame first
/// refines a pixel, while the bytes kept stay within `free`.
#[derive(Debug)]
pub(super) struct RefinedHits {
    /// `rows[y]`: the kept pixels of row y by x.
    rows: Vec<RwLock<HashMap<u32, Arc<[Surface]>>>>,
    /// The bytes that may still be kept.
    free: AtomicU64,
    /// The pixels kept.
    pixels: AtomicU64,
}

impl RefinedHits {
    /// Room for `rows` rows and at most `bytes` bytes.
    fn new(rows: u32, bytes: u64) -> RefinedHits {
        RefinedHits {
            rows: (0..rows).map(|_| RwLock::default()).collect(),
            free: AtomicU64::new(bytes),
            pixels: AtomicU64::new(0),
        }
    }

    /// The refined hits of pixel (x, y): those kept, or those `trace`
    /// gives, kept if they fit.
    pub fn get_or_trace(
        &self,
        (x, y): (u32, u32),
        trace: impl FnOnce() -> Vec<Surface>,
    ) -> Arc<[Surface]> {
        let row = &self.rows[y as usize];
        // A panic elsewhere leaves the map as it was: every entry whole.
        if let Some(hits) = row.read().unwrap_or_else(PoisonError::into_inner).get(&x) {
            return Arc::clone(hits);
        }
        let hits: Arc<[Surface]> = trace().into();
        let bytes = kept_bytes(hits.len());
        let reserved = self
            .free
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |free| {
                free.checked_sub(bytes)
            })
            .is_ok();
        if reserved {
            let mut row = row.write().unwrap_or_else(PoisonError::into_inner);
            match row.entry(x) {
                // Another frame traced it meanwhile: the same hits.
                std::collections::hash_map::Entry::Occupied(_) => {
                    self.free.fetch_add(bytes, Ordering::Relaxed);
                }
                std::collections::hash_map::Entry::Vacant(entry) => {
                    entry.insert(Arc::clone(&hits));
                    self.pixels.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
        hits
    }

    /// The pixels whose refined hits are kept.
    pub fn pixels(&self) -> u64 {
        self.pixels.load(Ordering::Relaxed)
    }
}

/// The bytes a kept pixel of `hits` hits takes: the hits, the Arc's two
/// counts and the map's entry (its key, the pointer and length, and the
/// table's control byte, rounded up).
fn kept_bytes(hits: usize) -> u64 {
    let entry = size_of::<(u32, Arc<[Surface]>)>() + 2 * size_of::<usize>() + 8;
    (hits * size_of::<Surface>() + entry) as u64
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
    /// Every pixel's hits, pixel after pixel.
    pub fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }

    /// The hits of pixel `x`.
    pub fn pixel(&self, x: usize) -> &[Surface] {
        &self.surfaces[self.range(x)]
    }

    /// Where the hits of pixel `x` are in [`RowHits::surfaces`].
    pub fn range(&self, x: usize) -> std::ops::Range<usize> {
        let start = x.checked_sub(1).map_or(0, |before| self.ends[before]);
        start as usize..self.ends[x] as usize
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
        let (mut ring, mut refined) = (None, None);
        match (renderer.plan.kernel, renderer.plan.sampling) {
            (Kernel::OrthographicSphere { center, radius }, Sampling::Adaptive) => {
                ring = Some(ring_rows(
                    renderer,
                    &Sphere::new(renderer, center, radius),
                    seed,
                ));
            }
            (Kernel::General | Kernel::GeneralF64, Sampling::Adaptive) => {
                // What the budget leaves after the first samples at most.
                let taken = match renderer.plan.visibility {
                    plan::Visibility::Cached { bytes } => bytes,
                    plan::Visibility::PerFrame(_) => VISIBILITY_BUDGET_BYTES,
                };
                let free = VISIBILITY_BUDGET_BYTES.saturating_sub(taken);
                refined = Some(RefinedHits::new(height, free));
            }
            _ => {}
        }
        Visibility {
            seed,
            hits,
            ring,
            refined,
        }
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

    /// The general kernel's kept refined hits, if `frame` places its
    /// refined samples where they were traced.
    pub fn refined_hits(&self, frame: &FramePlan) -> Option<&RefinedHits> {
        self.refined.as_ref().filter(|_| frame.seed == self.seed)
    }

    /// The pixels whose refined hits the general kernel keeps.
    pub fn refined_pixels_kept(&self) -> u64 {
        self.refined.as_ref().map_or(0, RefinedHits::pixels)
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
fn ring_rows(renderer: &Renderer, sphere: &Sphere, seed: u64) -> Vec<RingRow> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Hits told apart by their object.
    fn hits(objects: std::ops::Range<u32>) -> Vec<Surface> {
        (objects.map(|object| {
            let mut hit = Surface::default();
            hit.object = object;
            hit
        }))
        .collect()
    }

    #[test]
    fn refined_hits_are_kept_while_they_fit_and_traced_once() {
        // Room for a pixel of 3 hits and one of none, not for one more hit.
        let room = kept_bytes(3) + kept_bytes(0);
        let kept = RefinedHits::new(2, room + kept_bytes(1) - 1);
        assert_eq!(&*kept.get_or_trace((4, 1), || hits(0..3)), &hits(0..3)[..]);
        assert_eq!(&*kept.get_or_trace((4, 0), Vec::new), &[]);
        // Not kept: traced again every time, and no other pixel's.
        assert_eq!(&*kept.get_or_trace((5, 1), || hits(7..8)), &hits(7..8)[..]);
        assert_eq!(&*kept.get_or_trace((5, 1), || hits(8..9)), &hits(8..9)[..]);
        assert_eq!(kept.pixels(), 2);
        // Kept: never traced again.
        let never = || -> Vec<Surface> { panic!("traced again") };
        assert_eq!(&*kept.get_or_trace((4, 1), never), &hits(0..3)[..]);
        assert_eq!(&*kept.get_or_trace((4, 0), never), &[]);
        // A kept pixel of no hits is no hit in every frame; with no room
        // at all, nothing is kept.
        let full = RefinedHits::new(1, 0);
        assert_eq!(&*full.get_or_trace((0, 0), Vec::new), &[]);
        assert_eq!(full.pixels(), 0);
    }
}
