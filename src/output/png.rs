//! 8-bit sRGB PNG frames, one per model.

use crate::film::{Encoder, Framebuffers};
use glam::Vec3;
use libdeflater::{CompressionLvl, Compressor, crc32};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// libdeflate's level for the image data, chosen in `cargo bench --bench
/// output` (docs/speed.md, "PNG settings").
pub const PNG_LEVEL: i32 = 1;

/// [`PNG_LEVEL`] as libdeflate's type (a level outside its range fails the build).
const PNG_COMPRESSION: CompressionLvl = match CompressionLvl::new(PNG_LEVEL) {
    Ok(level) => level,
    Err(_) => panic!("PNG_LEVEL is not one of libdeflate's levels"),
};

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
    let mut images = vec![vec![0; pixels * 3]; models];
    for (y, row) in film.color.chunks_exact(width * models).enumerate() {
        for (model, image) in images.iter_mut().enumerate() {
            let out = &mut image[y * width * 3..(y + 1) * width * 3];
            row_rgb8(row, models, model, encoder, out);
        }
    }
    images
}

/// Write an RGB8 image as PNG ([`encode_rgb8`]).
pub fn write_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> image::ImageResult<()> {
    let png = encode_rgb8(width, height, rgb, &mut Compressor::new(PNG_COMPRESSION))?;
    let mut file = BufWriter::new(File::create(path)?);
    file.write_all(&png)?;
    // Dropping a BufWriter discards the error of its last write: a PNG cut
    // short by a full disk would pass for complete and be renamed into place.
    file.flush()?;
    Ok(())
}

/// An RGB8 image (`width`×`height`, rows top down, 3 bytes a pixel) as a
/// standard PNG: 8-bit RGB, not interlaced, every row stored as its
/// difference to the row above (filter `Up`: the framebuffer's smooth
/// shading leaves mostly small differences), the filtered rows deflated
/// by libdeflate at [`PNG_LEVEL`] into one IDAT chunk.
pub fn encode_rgb8(
    width: u32,
    height: u32,
    rgb: &[u8],
    compressor: &mut Compressor,
) -> io::Result<Vec<u8>> {
    let row = 3 * width as usize;
    if width == 0 || height == 0 || rgb.len() != row * height as usize {
        // PNG has no empty images.
        let message = format!("{} bytes are not a {width}×{height} RGB8 image", rgb.len());
        return Err(io::Error::new(io::ErrorKind::InvalidInput, message));
    }
    /// The filter type byte that opens a row filtered with `Up`.
    const UP: u8 = 2;
    let mut filtered = Vec::with_capacity((row + 1) * height as usize);
    let mut above: &[u8] = &vec![0; row];
    for pixels in rgb.chunks_exact(row) {
        filtered.push(UP);
        filtered.extend(pixels.iter().zip(above).map(|(x, b)| x.wrapping_sub(*b)));
        above = pixels;
    }
    let mut zlib = vec![0; compressor.zlib_compress_bound(filtered.len())];
    // The bound is libdeflate's worst case, so the stream always fits.
    let length = (compressor.zlib_compress(&filtered, &mut zlib)).map_err(io::Error::other)?;
    zlib.truncate(length);
    let mut header = Vec::with_capacity(13);
    header.extend(width.to_be_bytes());
    header.extend(height.to_be_bytes());
    // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
    header.extend([8, 2, 0, 0, 0]);
    let mut png = Vec::with_capacity(zlib.len() + 64);
    png.extend(SIGNATURE);
    chunk(&mut png, b"IHDR", &header);
    chunk(&mut png, b"IDAT", &zlib);
    chunk(&mut png, b"IEND", &[]);
    Ok(png)
}

/// The 8 bytes every PNG opens with.
const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1A, b'\n'];

/// Append a PNG chunk: its length, type, data and the CRC-32 of type and data.
fn chunk(png: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    png.extend((data.len() as u32).to_be_bytes());
    let start = png.len();
    png.extend(kind);
    png.extend(data);
    let crc = crc32(&png[start..]);
    png.extend(crc.to_be_bytes());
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

    #[test]
    fn encoded_pngs_decode_to_their_pixels() {
        let mut compressor = Compressor::new(PNG_COMPRESSION);
        for (width, height) in [(1, 1), (7, 5), (64, 3)] {
            let rgb: Vec<u8> = (0..3 * width * height)
                .map(|i| (i * 37 % 251) as u8)
                .collect();
            let png = encode_rgb8(width, height, &rgb, &mut compressor).unwrap();
            assert_eq!(png[png.len() - IEND.len()..], IEND);
            let decoded = image::load_from_memory(&png).unwrap().to_rgb8();
            assert_eq!(decoded.dimensions(), (width, height));
            assert_eq!(decoded.into_raw(), rgb, "{width}×{height}");
        }
        let short = encode_rgb8(2, 2, &[0; 11], &mut compressor).unwrap_err();
        assert!(short.to_string().contains("2×2"), "{short}");
        assert!(encode_rgb8(0, 0, &[], &mut compressor).is_err());
    }
}
