//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Encoder, Framebuffers, Rows};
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

/// `rows` tone-mapped into the same rows of every model's RGB8 image
/// (`images[model]` holds those rows alone; whatever they held is
/// overwritten), a pixel at a time for every model: the row (24 KB at 512
/// pixels and 4 models) is read once, from cache. Black (+0 in every
/// component) is code 0 under every tone map, so a pixel black in every
/// model (the background, a third of the bench orbit's frame) is written
/// as zeros without a lookup; the test stops at the first value that is
/// not 0, which for a lit pixel is its first.
pub fn rows_rgb8(rows: Rows, encoder: &Encoder, images: &mut [&mut [u8]]) {
    let (width, models) = (rows.width, rows.models);
    let is_black = |c: &Vec3| (c.x.to_bits() | c.y.to_bits() | c.z.to_bits()) == 0;
    for (row, y) in rows.color.chunks_exact(width * models).zip(0..) {
        for (pixel, x) in row.chunks_exact(models).zip(0..) {
            let at = (y * width + x) * 3;
            if pixel.iter().all(is_black) {
                images
                    .iter_mut()
                    .for_each(|image| image[at..at + 3].fill(0));
            } else {
                for (image, &color) in images.iter_mut().zip(pixel) {
                    image[at..at + 3].copy_from_slice(&encoder.apply(color));
                }
            }
        }
    }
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
    use rayon::prelude::*;

    /// Every model's rows, tone-mapped together in blocks of rows of any
    /// height into images that held other bytes, are that model's image by
    /// itself, pixel by pixel: on a gradient with black pixels (a black
    /// row, a row black but for one value in its last pixel, a run with a
    /// −0, runs across a row's end), under a tone map that brightens.
    #[test]
    fn every_models_image_is_that_models_own() {
        let (width, height) = (21, 7);
        let mut film = Framebuffers::new(width, height, 3);
        for (i, c) in film.color.iter_mut().enumerate() {
            *c = Vec3::new(i as f32 / 441.0, 0.5, 1.0 - i as f32 / 441.0);
        }
        let row = |y: usize| y * width as usize * 3..(y + 1) * width as usize * 3;
        film.color[row(0)].fill(Vec3::ZERO);
        film.color[row(1)].fill(Vec3::ZERO);
        film.color[row(2).end - 1].y = 1e-3;
        film.color[row(3)][..30].fill(Vec3::ZERO);
        film.color[row(3)][4].z = -0.0;
        film.color[row(5).end - 6..row(6).start + 6].fill(Vec3::ZERO);
        for tone in [
            ToneMap::default(),
            ToneMap {
                exposure: 30.0,
                ..ToneMap::default()
            },
        ] {
            let encoder = tone.encoder();
            let alone: Vec<Vec<u8>> = (0..3).map(|m| model_rgb8(&film, m, &encoder)).collect();
            for lines in [1, 3, 7] {
                let mut images = vec![vec![7; 21 * 7 * 3]; 3];
                let mut parts: Vec<_> = (images.iter_mut())
                    .map(|i| i.chunks_mut(lines * 63))
                    .collect();
                let mut copy = film.clone();
                for block in copy.row_blocks(lines).collect::<Vec<_>>() {
                    let mut rows: Vec<&mut [u8]> =
                        parts.iter_mut().flat_map(|p| p.next()).collect();
                    rows_rgb8(block.rows(), &encoder, &mut rows);
                }
                assert_eq!(images, alone, "{tone:?}, blocks of {lines} rows");
            }
            for (model, image) in alone.iter().enumerate() {
                // Pixel (4, 2) of this model, by hand from its index.
                let color = film.pixel(model, 4, 2);
                assert_eq!(image[(2 * 21 + 4) * 3..][..3], tone.apply(color));
            }
            assert_eq!(tone.apply(Vec3::ZERO), [0; 3], "black is code 0");
        }
        let encoder = ToneMap::default().encoder();
        assert_eq!(model_rgb8(&film, 3, &encoder), vec![0; 21 * 7 * 3]);
    }
}
