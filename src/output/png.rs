//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Encoder, Framebuffers};
use glam::Vec3;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// One model's pixels of one row of the framebuffer (`models` colours a
/// pixel) tone-mapped into `out`, 3 bytes a pixel.
fn row_rgb8(row: &[Vec3], models: usize, model: usize, encoder: &Encoder, out: &mut [u8]) {
    let colors = row.chunks_exact(models).map(|pixel| pixel[model]);
    for (out, color) in out.chunks_exact_mut(3).zip(colors) {
        out.copy_from_slice(&encoder.apply(color));
    }
}

/// The tone-mapped RGB8 image of one model (`encoder` from
/// [`ToneMap::encoder`](crate::film::ToneMap::encoder)); black if there is
/// no such model.
pub fn model_rgb8(film: &Framebuffers, model: usize, encoder: &Encoder) -> Vec<u8> {
    let pixels = film.width as usize * film.height as usize;
    let mut rgb = vec![0; pixels * 3];
    if model < film.models {
        row_rgb8(&film.color, film.models, model, encoder, &mut rgb);
    }
    rgb
}

/// The tone-mapped RGB8 images of every model, a row at a time: the row
/// (24 KB at 512 pixels and 4 models) stays in cache for its models, so the
/// framebuffer (12 MB) is read from memory once, not once per model, which
/// is what a model's pass on its own waits on.
pub fn models_rgb8(film: &Framebuffers, encoder: &Encoder) -> Vec<Vec<u8>> {
    let (width, models) = (film.width as usize, film.models);
    let pixels = width * film.height as usize;
    // Each image zeroed on its own, not cloned from a first one:
    // `vec![image; models]` copies 768 KB a model for nothing.
    let mut images: Vec<Vec<u8>> = (0..models).map(|_| vec![0; pixels * 3]).collect();
    for (y, row) in film.color.chunks_exact(width * models).enumerate() {
        for (model, image) in images.iter_mut().enumerate() {
            let out = &mut image[y * width * 3..(y + 1) * width * 3];
            row_rgb8(row, models, model, encoder, out);
        }
    }
    images
}

/// Write an RGB8 image as PNG: each row stored as its difference to the
/// row above (`Up`), deflated at zlib level 1. For a 512² frame that is
/// 0.7 ms and 65 KB, against 1.0 ms and 84 KB for `Fast` with the adaptive
/// filter; the default level's files are smaller still but take 9× as
/// long (docs/speed.md).
pub fn write_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> image::ImageResult<()> {
    let mut file = BufWriter::new(File::create(path)?);
    PngEncoder::new_with_quality(&mut file, CompressionType::Level(1), FilterType::Up)
        .write_image(rgb, width, height, ExtendedColorType::Rgb8)?;
    // Dropping a BufWriter discards the error of its last write: a PNG cut
    // short by a full disk would pass for complete and be renamed into place.
    file.flush()?;
    Ok(())
}

/// Decode the PNG at `path` (so that a damaged file is an error) and
/// return its width and height.
pub fn read_size(path: &Path) -> image::ImageResult<(u32, u32)> {
    let image = image::open(path)?;
    Ok((image.width(), image.height()))
}

/// The last 12 bytes of every PNG: its empty IEND chunk.
const IEND: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];

/// Whether the file at `path` ends with a PNG's IEND chunk, as every PNG
/// written whole does: one cut short or with bytes appended (which decoders
/// ignore) does not.
pub fn ends_cleanly(path: &Path) -> std::io::Result<bool> {
    use std::io::{Read, Seek, SeekFrom};
    let mut file = File::open(path)?;
    if file.metadata()?.len() < IEND.len() as u64 {
        return Ok(false);
    }
    file.seek(SeekFrom::End(-(IEND.len() as i64)))?;
    let mut tail = [0; IEND.len()];
    file.read_exact(&mut tail)?;
    Ok(tail == IEND)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::ToneMap;

    #[test]
    fn every_models_image_is_that_models_own() {
        let mut film = Framebuffers::new(5, 3, 3);
        for (i, c) in film.color.iter_mut().enumerate() {
            *c = Vec3::new(i as f32 / 45.0, 0.5, 1.0 - i as f32 / 45.0);
        }
        let encoder = ToneMap::default().encoder();
        let images = models_rgb8(&film, &encoder);
        assert_eq!(images.len(), 3);
        for (model, image) in images.iter().enumerate() {
            assert_eq!(*image, model_rgb8(&film, model, &encoder));
            // Pixel (4, 2) of this model, by hand from its index.
            let color = film.pixel(model, 4, 2);
            assert_eq!(
                image[(2 * 5 + 4) * 3..][..3],
                ToneMap::default().apply(color)
            );
        }
        assert_eq!(model_rgb8(&film, 3, &encoder), vec![0; 45]);
    }
}
