//! Tracing and shading one frame: one primary hit per sample, shaded with
//! every model (trace once, shade N times), bands of rows in parallel.
//!
//! Two kernels compute the same pixels to the bit: `general.rs` (any scene,
//! one sample at a time) and `packet.rs` (the paper's orthographic sphere,
//! 8 pixels per SIMD packet). The plan chooses ([`Kernel`]), and whether
//! the frames share one trace of the primary visibility (`visibility.rs`,
//! [`crate::plan::Visibility`]).

mod adaptive;
mod consensus;
mod coverage;
mod crescent;
mod decision;
mod general;
mod lit;
mod narrow;
mod packet;
mod visibility;

use super::band::Band;
use super::build::Geometry as Built;
use super::camera::RayGenerator;
use super::ray::Ray;
use super::sampling::{pixel_hash, sample_offset};
use super::texture::Texture;
use super::world::World;
use crate::brdf::{Geometry, LobeTerms, Real, Scalar, Shader, SpecularLobe, Vector3, lambert};
use crate::math::simd::Level;
use crate::plan::{self, FramePlan, Kernel, SequencePlan};
use crate::scene::{Sampling, Scene};
use consensus::Consensus;
use glam::Vec3;
use packet::{OrthographicSphere, PacketRow, RowBuffer};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use visibility::Visibility;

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
    /// Every frame's primary visibility, traced once, where the plan says so.
    visibility: Option<Visibility>,
    /// The pixels an adaptive render refined, over the frames.
    refined: AtomicU64,
    /// The scene's size ([`World::size`]), which shadow rays' offsets are
    /// relative to ([`general::shadow_offset`]).
    scene_size: f32,
    /// Each row's pixels of objects whose image is narrow, which an
    /// adaptive render refines ([`narrow`]).
    narrow: Vec<Vec<u32>>,
}

impl<'s> Renderer<'s> {
    /// Prepare `scene`, whose objects `built` holds as geometry
    /// ([`super::build::build`]), for rendering and, where the plan caches
    /// the visibility, trace it (the one-time trace of a sequence).
    pub fn new(scene: &'s Scene, built: &Built, plan: SequencePlan) -> Renderer<'s> {
        let cached = matches!(plan.visibility, plan::Visibility::Cached { .. });
        let world = World::new(built.shapes().to_vec());
        let rays = RayGenerator::new(&scene.camera, scene.width, scene.height, built.shapes());
        let mut renderer = Renderer {
            scene_size: world.size(),
            narrow: narrow::narrow_object_pixels(
                built.shapes(),
                &rays,
                (scene.width, scene.height),
            ),
            two_sided: scene.objects.iter().map(|o| o.shape.two_sided()).collect(),
            textures: (0..scene.objects.len())
                .map(|object| built.texture(object).cloned())
                .collect(),
            world,
            rays,
            scene,
            plan,
            level: Level::current(),
            visibility: None,
            refined: AtomicU64::new(0),
        };
        if cached {
            renderer.visibility = Some(Visibility::trace(&renderer));
        }
        renderer
    }

    /// The sequence plan.
    pub fn plan(&self) -> &SequencePlan {
        &self.plan
    }

    /// The frame's width and height in pixels and its number of models:
    /// the size of what [`Renderer::render_bands`] fills.
    pub fn size(&self) -> (u32, u32, usize) {
        (self.scene.width, self.scene.height, self.plan.labels.len())
    }

    /// Render one frame into `bands` (which together cover the frame), with
    /// the kernel the plan chose, every value overwritten, bands in
    /// parallel.
    pub fn render_bands<'b>(
        &self,
        frame: &FramePlan,
        bands: impl ParallelIterator<Item = Band<'b>>,
    ) {
        let cached =
            (self.visibility.as_ref()).filter(|cached| cached.places(frame, self.samples()));
        match self.plan.sampling {
            Sampling::Stratified(_) => self.render_pass(frame, cached, bands),
            Sampling::Adaptive => self.render_adaptive(frame, cached, bands),
        }
    }

    /// The pixels an adaptive render refined (beyond their first sample), in
    /// every frame rendered so far.
    pub fn refined_pixels(&self) -> u64 {
        self.refined.load(Ordering::Relaxed)
    }

    /// The pixels whose refined samples' hits the trace-once cache keeps
    /// (the general kernel's adaptive render), each traced once for every
    /// frame that refines it.
    pub fn refined_pixels_kept(&self) -> u64 {
        (self.visibility.as_ref()).map_or(0, Visibility::refined_pixels_kept)
    }

    /// Every pixel of `bands` at [`Renderer::samples`] samples, with the
    /// kernel the plan chose: a stratified render, or an adaptive one's
    /// first pass.
    fn render_pass<'b>(
        &self,
        frame: &FramePlan,
        cached: Option<&Visibility>,
        bands: impl ParallelIterator<Item = Band<'b>>,
    ) {
        match self.plan.kernel {
            Kernel::General => {
                let lanes = self.shades_in_lanes();
                self.render_general::<f32>(frame, cached, lanes, bands)
            }
            Kernel::GeneralF64 => self.render_general::<f64>(frame, cached, false, bands),
            Kernel::OrthographicSphere { center, radius } => {
                let sphere = OrthographicSphere::new(self, frame, center, radius);
                self.render_with(bands, RowBuffer::default, |buffer, y, color, coverage| {
                    let row = PacketRow {
                        sphere: &sphere,
                        y,
                        color,
                        coverage,
                        cached: cached.and_then(|cached| cached.packet_row(y)),
                        buffer,
                    };
                    self.level.run(row)
                })
            }
        }
    }

    /// [`Renderer::render_bands`] in the general kernel shading in `R`,
    /// each pixel traced, or shaded from its hits in `cached` (in SIMD
    /// lanes with `lanes`, [`Renderer::shade_row_in_lanes`]).
    fn render_general<'b, R: Scalar>(
        &self,
        frame: &FramePlan,
        cached: Option<&Visibility>,
        lanes: bool,
        bands: impl ParallelIterator<Item = Band<'b>>,
    ) {
        let models = self.plan.labels.len();
        self.render_with(
            bands,
            || (),
            |_, y, color, coverage| {
                let row = cached.and_then(|cached| cached.general_row(y));
                if let (Some(row), true) = (row, lanes) {
                    return self.shade_row_in_lanes(frame, row, (color, coverage), None);
                }
                let pixels = color.chunks_mut(models).zip(coverage).enumerate();
                match row {
                    Some(row) => {
                        let answers = self.shadows(frame, row.surfaces(), Consensus::NONE);
                        let mut answers = answers.iter();
                        for (x, (out, coverage)) in pixels {
                            *coverage =
                                self.shade_pixel::<R>(frame, row.pixel(x), &mut answers, out);
                        }
                    }
                    None => {
                        for (x, (out, coverage)) in pixels {
                            *coverage = self.pixel_in::<R>(frame, x as u32, y, out);
                        }
                    }
                }
            },
        );
    }

    /// Call `row(state, y, models' radiance, coverage)` for every row of
    /// `bands`, which overwrites the row's values, bands in parallel; each
    /// worker's `state` (made by `init`) is reused from row to row.
    fn render_with<'b, S>(
        &self,
        bands: impl ParallelIterator<Item = Band<'b>>,
        init: impl Fn() -> S + Sync + Send,
        row: impl Fn(&mut S, u32, &mut [Vec3], &mut [f32]) + Sync,
    ) {
        let (width, height, models) = self.size();
        bands.for_each_init(init, |state, mut band| {
            let rows = band.coverage.len() / width as usize;
            assert!(
                band.width == width
                    && band.models == models
                    && band.first_row as usize + rows <= height as usize,
                "a band of another scene's frame"
            );
            for (y, color, coverage) in band.rows() {
                row(state, y, color, coverage);
            }
        });
    }

    /// The samples every pixel gets (an adaptive render's first pass: the
    /// centre).
    #[inline]
    fn samples(&self) -> u32 {
        self.plan.sampling.per_pixel()
    }

    /// The [`pixel_hash`] of pixel (x, y) under `seed`, which places its
    /// [`Renderer::samples`] samples; one sample is the pixel's centre and
    /// needs none.
    #[inline]
    fn hash(&self, seed: u64, x: u32, y: u32) -> u64 {
        if self.samples() == 1 {
            0
        } else {
            pixel_hash(seed, x, y)
        }
    }

    /// The ray of sample `k` of `n` of pixel (x, y), whose [`pixel_hash`] is
    /// `hash`.
    #[inline]
    fn sample_ray(&self, hash: u64, x: u32, y: u32, k: u32, n: u32) -> Ray {
        let (dx, dy) = sample_offset(hash, k, n);
        let (width, height) = (self.scene.width, self.scene.height);
        self.rays.ray(x as f32 + dx, y as f32 + dy, width, height)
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

/// One model's diffuse and specular parts for a white light of intensity 1
/// at `geometry` (one point or a packet), with its lobe terms (computed
/// once for every model) and F given.
#[inline(always)]
fn reflected<R: Real>(
    geometry: &Geometry<R>,
    terms: &LobeTerms<R>,
    shader: &Shader,
    lobe: SpecularLobe,
    f: R,
) -> Vector3<R> {
    let s = lobe.specular_with(geometry, terms, f);
    shader.reflected(lambert(geometry.n_dot_l), s)
}
