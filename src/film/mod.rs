//! Framebuffers and the conversion of linear values to display values.

mod buckets;
mod differences;
mod finite;
mod rows;
mod tonemap;

pub use differences::{ModelDifference, differences};
pub use finite::{MAX_RADIANCE, clamp_to_finite};
pub use rows::{Rows, RowsMut};
pub use tonemap::{Encoder, FILMIC_KNEE, ToneMap, encode_srgb8};

use crate::plan::FramePlan;
use crate::trace::{BAND_ROWS, Band, Renderer};
use glam::Vec3;
use rayon::prelude::*;
use std::sync::Mutex;

/// One frame's linear radiance for every model, sharing one coverage plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Framebuffers {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Number of models.
    pub models: usize,
    /// Linear RGB, pixel-major: index (y·width + x)·models + model.
    pub color: Vec<Vec3>,
    /// Fraction of each pixel's samples that hit an object (alpha).
    pub alpha: Vec<f32>,
}

/// Framebuffers that frames have finished with, so that a sequence pages in
/// one set per frame in flight rather than 12 MB (512², 4 models) per frame.
/// Their old values stay in them: a renderer overwrites every one.
#[derive(Debug)]
pub struct Pool<T = Framebuffers> {
    free: Mutex<Vec<T>>,
}

impl<T> Default for Pool<T> {
    fn default() -> Pool<T> {
        Pool {
            free: Mutex::new(Vec::new()),
        }
    }
}

impl<T> Pool<T> {
    /// Buffers a frame has given back, if any.
    pub fn take(&self) -> Option<T> {
        // A frame that panicked holding the lock left the list intact.
        let mut free = self
            .free
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        free.pop()
    }

    /// Give `film` back for a later frame.
    pub fn give(&self, film: T) {
        let mut free = self
            .free
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        free.push(film);
    }
}

impl Framebuffers {
    /// Black, transparent buffers.
    pub fn new(width: u32, height: u32, models: usize) -> Framebuffers {
        let pixels = width as usize * height as usize;
        Framebuffers {
            width,
            height,
            models,
            color: vec![Vec3::ZERO; pixels * models],
            alpha: vec![0.0; pixels],
        }
    }

    /// Black, transparent buffers of the size `renderer` renders.
    pub fn for_renderer(renderer: &Renderer) -> Framebuffers {
        let (width, height, models) = renderer.size();
        Framebuffers::new(width, height, models)
    }

    /// One frame rendered into new framebuffers.
    pub fn rendered(renderer: &Renderer, frame: &FramePlan) -> Framebuffers {
        let mut film = Framebuffers::for_renderer(renderer);
        film.render(renderer, frame);
        film
    }

    /// Render one frame over these buffers, every value overwritten, so
    /// that a sequence reuses its buffers ([`Pool`]).
    pub fn render(&mut self, renderer: &Renderer, frame: &FramePlan) {
        assert_eq!(
            (self.width, self.height, self.models),
            renderer.size(),
            "framebuffers of another scene"
        );
        renderer.render_bands(frame, self.bands());
    }

    /// The buffers as bands of [`BAND_ROWS`] rows for the kernels, in
    /// parallel.
    pub fn bands(&mut self) -> impl IndexedParallelIterator<Item = Band<'_>> {
        let (width, models) = (self.width, self.models);
        let pixels = width as usize * BAND_ROWS;
        (self.color.par_chunks_mut(pixels * models))
            .zip(self.alpha.par_chunks_mut(pixels))
            .enumerate()
            .map(move |(band, (color, coverage))| Band {
                first_row: (band * BAND_ROWS) as u32,
                width,
                models,
                color,
                coverage,
            })
    }

    /// The linear RGB of `model` at pixel (x, y).
    pub fn pixel(&self, model: usize, x: u32, y: u32) -> Vec3 {
        self.color[(y as usize * self.width as usize + x as usize) * self.models + model]
    }
}
