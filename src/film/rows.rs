//! Runs of whole rows of a frame's buffers, for the writers: a frame's files
//! are made a block of rows at a time, while the block is in cache, rather
//! than in one pass over the whole framebuffer per file or step.

use super::Framebuffers;
use super::finite::clamp_colors_to_finite;
use glam::Vec3;
use rayon::prelude::*;

/// Consecutive whole rows of a frame, read-only: their colours (pixel-major,
/// `models` a pixel, as in [`Framebuffers::color`]) and their coverage.
#[derive(Clone, Copy, Debug)]
pub struct Rows<'a> {
    /// The frame's row of the first of them.
    pub first: usize,
    /// Pixels a row.
    pub width: usize,
    /// Models a pixel.
    pub models: usize,
    /// Their colours.
    pub color: &'a [Vec3],
    /// Their coverage.
    pub alpha: &'a [f32],
}

impl<'a> Rows<'a> {
    /// How many rows.
    pub fn count(&self) -> usize {
        self.alpha.len() / self.width.max(1)
    }

    /// The colours of the frame's row `y` (one of these).
    pub fn color_row(&self, y: usize) -> &'a [Vec3] {
        let length = self.width * self.models;
        &self.color[(y - self.first) * length..][..length]
    }

    /// The coverage of the frame's row `y` (one of these).
    pub fn alpha_row(&self, y: usize) -> &'a [f32] {
        &self.alpha[(y - self.first) * self.width..][..self.width]
    }
}

/// Consecutive whole rows of a frame whose colours may still be clamped
/// ([`RowsMut::clamp_to_finite`]), as [`Framebuffers::row_blocks`] hands
/// them out.
#[derive(Debug)]
pub struct RowsMut<'a> {
    first: usize,
    width: usize,
    models: usize,
    color: &'a mut [Vec3],
    alpha: &'a [f32],
}

impl RowsMut<'_> {
    /// Clamp these rows' colours as [`super::clamp_to_finite`] clamps a
    /// frame's; how many values changed.
    pub fn clamp_to_finite(&mut self) -> usize {
        clamp_colors_to_finite(self.color)
    }

    /// The rows, to read.
    pub fn rows(&self) -> Rows<'_> {
        Rows {
            first: self.first,
            width: self.width,
            models: self.models,
            color: self.color,
            alpha: self.alpha,
        }
    }
}

impl Framebuffers {
    /// Every row, to read.
    pub fn rows(&self) -> Rows<'_> {
        Rows {
            first: 0,
            width: self.width as usize,
            models: self.models,
            color: &self.color,
            alpha: &self.alpha,
        }
    }

    /// The frame in blocks of `lines` rows from the top (the last may have
    /// fewer), in parallel.
    pub fn row_blocks(&mut self, lines: usize) -> impl IndexedParallelIterator<Item = RowsMut<'_>> {
        let (width, models) = (self.width as usize, self.models);
        let pixels = width * lines.max(1);
        (self.color.par_chunks_mut(pixels * models))
            .zip(self.alpha.par_chunks(pixels))
            .enumerate()
            .map(move |(block, (color, alpha))| RowsMut {
                first: block * lines,
                width,
                models,
                color,
                alpha,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_the_frame_in_order_with_a_short_last_one() {
        let mut film = Framebuffers::new(3, 7, 2);
        for (i, c) in film.color.iter_mut().enumerate() {
            *c = Vec3::splat(i as f32);
        }
        for (i, a) in film.alpha.iter_mut().enumerate() {
            *a = i as f32;
        }
        let whole = film.clone();
        let blocks: Vec<(usize, usize, Vec<Vec3>, Vec<f32>)> = (film.row_blocks(3))
            .map(|block| {
                let rows = block.rows();
                (
                    rows.first,
                    rows.count(),
                    rows.color.to_vec(),
                    rows.alpha.to_vec(),
                )
            })
            .collect();
        let shape: Vec<(usize, usize)> = blocks.iter().map(|b| (b.0, b.1)).collect();
        assert_eq!(shape, [(0, 3), (3, 3), (6, 1)]);
        let color: Vec<Vec3> = blocks.iter().flat_map(|b| b.2.clone()).collect();
        let alpha: Vec<f32> = blocks.iter().flat_map(|b| b.3.clone()).collect();
        assert_eq!((color, alpha), (whole.color.clone(), whole.alpha.clone()));
        // Rows by the frame's own row numbers.
        let all = whole.rows();
        assert_eq!(all.count(), 7);
        assert_eq!(all.color_row(4), &whole.color[4 * 6..5 * 6]);
        assert_eq!(all.alpha_row(6), &whole.alpha[18..21]);
        let mut film = whole.clone();
        let blocks: Vec<RowsMut> = film.row_blocks(3).collect();
        assert_eq!(blocks[1].rows().color_row(4), all.color_row(4));
        assert_eq!(blocks[1].rows().alpha_row(5), all.alpha_row(5));
    }
}
