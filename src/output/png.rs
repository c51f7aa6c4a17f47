//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Framebuffers, ToneMap};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// The tone-mapped RGB8 image of one model.
pub fn model_rgb8(film: &Framebuffers, model: usize, tone: ToneMap) -> Vec<u8> {
    let pixels = film.width as usize * film.height as usize;
    let encoder = tone.encoder();
    let mut rgb = vec![0; pixels * 3];
    let colors = film.color.iter().skip(model).step_by(film.models);
    for (out, pixel) in rgb.chunks_exact_mut(3).zip(colors) {
        out.copy_from_slice(&encoder.apply(*pixel));
    }
    rgb
}

/// Write an RGB8 image as PNG with fast compression (1 ms for 512², a
/// third of the default's size gain is not worth 9× the time in a sequence).
pub fn write_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> image::ImageResult<()> {
    let file = BufWriter::new(File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Fast, FilterType::Adaptive).write_image(
        rgb,
        width,
        height,
        ExtendedColorType::Rgb8,
    )
}

/// Decode the PNG at `path` (so that a damaged file is an error) and
/// return its width and height.
pub fn read_size(path: &Path) -> image::ImageResult<(u32, u32)> {
    let image = image::open(path)?;
    Ok((image.width(), image.height()))
}
