//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Encoder, Framebuffers};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// The tone-mapped RGB8 image of one model (`encoder` from
/// [`ToneMap::encoder`](crate::film::ToneMap::encoder)).
pub fn model_rgb8(film: &Framebuffers, model: usize, encoder: &Encoder) -> Vec<u8> {
    let pixels = film.width as usize * film.height as usize;
    let mut rgb = vec![0; pixels * 3];
    if model < film.models {
        let colors = film
            .color
            .chunks_exact(film.models)
            .map(|pixel| pixel[model]);
        for (out, color) in rgb.chunks_exact_mut(3).zip(colors) {
            out.copy_from_slice(&encoder.apply(color));
        }
    }
    rgb
}

/// Write an RGB8 image as PNG: each row stored as its difference to the
/// row above (`Up`), deflated at zlib level 1. For a 512² frame that is
/// 0.7 ms and 65 KB, against 1.0 ms and 84 KB for `Fast` with the adaptive
/// filter; the default level's files are smaller still but take 9× as
/// long (docs/speed.md).
pub fn write_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> image::ImageResult<()> {
    let file = BufWriter::new(File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Level(1), FilterType::Up).write_image(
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
