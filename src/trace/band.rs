//! The kernels' output: a band of rows of a frame, every model's linear RGB
//! and each pixel's coverage, as plain slices that the film hands out (the
//! film may import trace; trace does not know the film).

use glam::Vec3;

/// Rows per band, the parallel work item of a frame: small enough to
/// balance two cores, large enough that scheduling costs nothing.
pub const BAND_ROWS: usize = 8;

/// Rows `first_row..` of a frame: `color` pixel-major, index
/// (row·width + x)·models + model, and `coverage` index row·width + x, rows
/// counted from the band's first. Every value is overwritten by a render.
#[derive(Debug)]
pub struct Band<'a> {
    /// The frame row of the band's first row.
    pub first_row: u32,
    /// Pixels per row.
    pub width: u32,
    /// Models per pixel.
    pub models: usize,
    /// Every model's linear RGB.
    pub color: &'a mut [Vec3],
    /// The fraction of each pixel's samples that hit an object (alpha).
    pub coverage: &'a mut [f32],
}

impl Band<'_> {
    /// The same rows, borrowed for a shorter while.
    pub fn reborrow(&mut self) -> Band<'_> {
        Band {
            first_row: self.first_row,
            width: self.width,
            models: self.models,
            color: &mut *self.color,
            coverage: &mut *self.coverage,
        }
    }

    /// Each row of the band: its frame row, its models' RGB, its coverage.
    pub fn rows(&mut self) -> impl Iterator<Item = (u32, &mut [Vec3], &mut [f32])> {
        let width = self.width as usize;
        let first_row = self.first_row;
        let rows =
            (self.color.chunks_mut(width * self.models)).zip(self.coverage.chunks_mut(width));
        rows.enumerate()
            .map(move |(dy, (color, coverage))| (first_row + dy as u32, color, coverage))
    }
}
