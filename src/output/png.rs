//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Framebuffers, ToneMap};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// The tone-mapped RGB8 image of one model.
pub fn model_rgb8(film: &Framebuffers, model: usize, tone: ToneMap) -> Vec<u8> {
    let pixels = film.width as usize * film.height as usize;
    let mut rgb = Vec::with_capacity(pixels * 3);
    for pixel in film.color.iter().skip(model).step_by(film.models) {
        rgb.extend_from_slice(&tone.apply(*pixel));
    }
    rgb
}

/// Write an RGB8 image as PNG with fast compression (1 ms for 512², a
/// third of the default's size gain is not worth 9× the time in a sequence).
pub fn write_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> image::ImageResult<()> {
    let mut file = BufWriter::new(File::create(path)?);
    PngEncoder::new_with_quality(&mut file, CompressionType::Fast, FilterType::Adaptive)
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
