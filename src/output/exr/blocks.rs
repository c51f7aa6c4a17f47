//! A frame's blocks of scan lines: gathered from the pixel-major
//! framebuffer into the file's byte layout, then compressed.
//!
//! ZIP blocks are encoded here rather than by the `exr` crate, which
//! deflates at miniz_oxide's fixed level 4 after copying each block three
//! times: the same OpenEXR ZIP format (bytes split into even and odd
//! halves, each byte stored as its difference to the previous one plus
//! 128, zlib) with zlib-rs at [`ZIP_LEVEL`] writes a 512² 4-model frame in
//! a quarter of the CPU time for files a quarter larger (docs/speed.md).
//! Every other compression is the crate's.

use crate::film::Framebuffers;
use crate::scene::ExrPrecision;
use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
use exr::block::{BlockIndex, UncompressedBlock};
use exr::meta::Headers;
use exr::prelude::{Compression, f16};
use flate2::{Compress, FlushCompress, Status};
use half::slice::{HalfBitsSliceExt, HalfFloatSliceExt};

/// The largest finite half float.
pub const HALF_MAX: f32 = 65504.0;

/// zlib's level for ZIP blocks: level 2 is zlib-rs's fast match finder with
/// dynamic Huffman codes; 1 (static codes) makes files 1.5× as large, 4 to
/// 6 make them 24–32% smaller for 1.5–2.4× the deflate time, which the
/// end-to-end goal cannot spare (docs/speed.md).
pub const ZIP_LEVEL: u32 = 2;

/// Where a channel's samples come from in the framebuffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Component 0, 1 or 2 (R, G, B) of a model's colour.
    Color {
        /// The model's index in the framebuffer.
        model: usize,
        /// 0, 1 or 2.
        component: usize,
    },
    /// The coverage plane every model shares.
    Alpha,
}

/// The file's channels with their sources, sorted by name as OpenEXR
/// requires.
pub fn channels(labels: &[String]) -> Vec<(String, Source)> {
    let mut list: Vec<(String, Source)> = (labels.iter().enumerate())
        .flat_map(|(model, label)| {
            let color = ["R", "G", "B"]
                .into_iter()
                .enumerate()
                .map(move |(component, c)| {
                    (format!("{label}.{c}"), Source::Color { model, component })
                });
            color.chain([(format!("{label}.A"), Source::Alpha)])
        })
        .collect();
    list.sort_by(|a, b| a.0.as_bytes().cmp(b.0.as_bytes()));
    list
}

/// Buffers one worker reuses from block to block.
pub struct Scratch {
    /// One scan line as planes: `planes[(model·3 + component)·width + x]`.
    planes: Vec<f32>,
    /// The predicted bytes of a ZIP block.
    predicted: Vec<u8>,
    /// zlib's state (its allocation is a quarter of a megabyte).
    deflate: Compress,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch {
            planes: Vec::new(),
            predicted: Vec::new(),
            deflate: Compress::new(flate2::Compression::new(ZIP_LEVEL), true),
        }
    }
}

/// Scan line `y` of the pixel-major colour as planes, one per model and
/// component, in one sequential pass over the row.
fn split_row(film: &Framebuffers, y: usize, planes: &mut Vec<f32>) {
    let (width, models) = (film.width as usize, film.models);
    planes.resize(width * models * 3, 0.0);
    let row = &film.color[y * width * models..(y + 1) * width * models];
    for (model, rgb) in planes.chunks_exact_mut(3 * width).enumerate() {
        let (r, gb) = rgb.split_at_mut(width);
        let (g, b) = gb.split_at_mut(width);
        let colors = row.chunks_exact(models).map(|pixel| pixel[model]);
        for (((r, g), b), color) in r.iter_mut().zip(g).zip(b).zip(colors) {
            (*r, *g, *b) = (color.x, color.y, color.z);
        }
    }
}

/// `values` appended to `words` in the file's sample type as 16-bit words
/// of the little-endian byte stream: a half per word, or a float's low then
/// high half. Half floats are clamped to [`HALF_MAX`] (returned: how many
/// were) and converted a slice at a time, with the CPU's F16C instructions
/// where it has them.
pub(crate) fn append_samples(
    values: &[f32],
    precision: ExrPrecision,
    words: &mut Vec<u16>,
) -> usize {
    match precision {
        ExrPrecision::Float => {
            let split = |v: &f32| [v.to_bits() as u16, (v.to_bits() >> 16) as u16];
            words.extend(values.iter().flat_map(split));
            0
        }
        ExrPrecision::Half => {
            // Counted in u32 lanes, which vectorise four to a register.
            let above = values.iter().map(|v| u32::from(*v > HALF_MAX)).sum::<u32>();
            let saturated = above as usize;
            let start = words.len();
            words.resize(start + values.len(), 0);
            let halves: &mut [f16] = words[start..].reinterpret_cast_mut();
            halves.convert_from_f32_slice(values);
            // Converting first and clamping after keeps the conversion one
            // pass: above HALF_MAX a value rounds to HALF_MAX itself or, from
            // 65520 on, to infinity, which becomes HALF_MAX here.
            if saturated > 0 {
                for h in halves.iter_mut().filter(|h| **h == f16::INFINITY) {
                    *h = f16::MAX;
                }
            }
            saturated
        }
    }
}

/// The scan lines `index` covers (for each line, each channel's samples in
/// turn) as 16-bit words of the file's little-endian bytes, and the number
/// of samples clamped.
pub(super) fn gather(
    film: &Framebuffers,
    channels: &[(String, Source)],
    index: BlockIndex,
    precision: ExrPrecision,
    scratch: &mut Scratch,
) -> (Vec<u16>, usize) {
    let words_per_sample = match precision {
        ExrPrecision::Half => 1,
        ExrPrecision::Float => 2,
    };
    let width = film.width as usize;
    let mut words = Vec::with_capacity(index.pixel_size.area() * channels.len() * words_per_sample);
    let mut saturated = 0;
    let first = index.pixel_position.y();
    for y in first..first + index.pixel_size.height() {
        split_row(film, y, &mut scratch.planes);
        for &(_, source) in channels {
            let values = match source {
                Source::Alpha => &film.alpha[y * width..(y + 1) * width],
                Source::Color { model, component } => {
                    let plane = (model * 3 + component) * width;
                    &scratch.planes[plane..plane + width]
                }
            };
            saturated += append_samples(values, precision, &mut words);
        }
    }
    (words, saturated)
}

/// The little-endian bytes of `words`.
fn bytes(words: &[u16]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// OpenEXR's ZIP predictor over the bytes of `words`: the bytes at even
/// offsets (each word's low byte), then those at odd offsets (the high
/// bytes), each stored as its difference to the one before plus 128
/// (mod 256).
pub fn zip_predict(words: &[u16], out: &mut Vec<u8>) {
    let n = words.len();
    out.clear();
    out.resize(2 * n, 0);
    let (Some(&first), Some(&last)) = (words.first(), words.last()) else {
        return;
    };
    let (low, high) = out.split_at_mut(n);
    let delta = |byte: u16, previous: u16| (byte as u8).wrapping_sub(previous as u8) ^ 0x80;
    low[0] = first as u8;
    high[0] = delta(first >> 8, last);
    // Pairs of neighbours as two shifted slices, so that the loop vectorises.
    let pairs = words[1..].iter().zip(&words[..n - 1]);
    for ((l, h), (&word, &previous)) in low[1..].iter_mut().zip(&mut high[1..]).zip(pairs) {
        *l = delta(word, previous);
        *h = delta(word >> 8, previous >> 8);
    }
}

/// `words` as a zlib stream after [`zip_predict`], or None where that is
/// not shorter than the raw bytes (OpenEXR then stores the block raw).
fn zip(words: &[u16], scratch: &mut Scratch) -> Option<Vec<u8>> {
    zip_predict(words, &mut scratch.predicted);
    let raw_length = scratch.predicted.len();
    let deflate = &mut scratch.deflate;
    deflate.reset();
    let mut out = Vec::with_capacity(raw_length);
    // With `out` as long as the raw bytes, the stream either ends in one
    // call or is not worth storing.
    match deflate.compress_vec(&scratch.predicted, &mut out, FlushCompress::Finish) {
        Ok(Status::StreamEnd) if out.len() < raw_length => Some(out),
        _ => None,
    }
}

/// The scan lines `index` covers, compressed into a chunk of the file, and
/// the number of samples clamped on the way.
pub fn compress(
    film: &Framebuffers,
    channels: &[(String, Source)],
    headers: &Headers,
    index: BlockIndex,
    precision: ExrPrecision,
    scratch: &mut Scratch,
) -> exr::error::Result<(Chunk, usize)> {
    let (words, saturated) = gather(film, channels, index, precision, scratch);
    let chunk = match headers[0].compression {
        Compression::ZIP1 | Compression::ZIP16 => Chunk {
            layer_index: 0,
            compressed_block: CompressedBlock::ScanLine(CompressedScanLineBlock {
                // Frames are at most 8192 lines high (scene::validate::MAX_SIDE).
                y_coordinate: index.pixel_position.y() as i32,
                compressed_pixels_le: zip(&words, scratch).unwrap_or_else(|| bytes(&words)),
            }),
        },
        // The crate's blocks are native endian; on a big-endian machine the
        // little-endian bytes gathered above would be wrong for it.
        _ if cfg!(target_endian = "little") => {
            let data = bytes(&words);
            UncompressedBlock { index, data }.compress_to_chunk(headers)?
        }
        _ => {
            let message = "EXR writing on a big-endian machine";
            return Err(exr::error::Error::NotSupported(message.into()));
        }
    };
    Ok((chunk, saturated))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_predictor_splits_bytes_and_stores_differences() {
        let mut out = Vec::new();
        // Bytes (little endian) 10 200 | 12 201 | 15 3: even offsets 10, 12,
        // 15, odd 200, 201, 3 → 10, then 12−10+128, 15−12+128,
        // 200−15+128 (mod 256), 201−200+128, 3−201+128 (mod 256).
        zip_predict(&[0xC80A, 0xC90C, 0x030F], &mut out);
        assert_eq!(out, vec![10, 130, 131, 57, 129, 186]);
        zip_predict(&[], &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn zip_gives_up_on_what_it_cannot_shrink() {
        let mut scratch = Scratch::default();
        let noise: Vec<u16> = (0..4096).map(|i| crate::math::mix(i) as u16).collect();
        assert_eq!(zip(&noise, &mut scratch), None);
        let smooth: Vec<u16> = (0..4096).map(|i| (i / 16) as u16).collect();
        let packed = zip(&smooth, &mut scratch).unwrap();
        assert!(packed.len() < 1000, "{}", packed.len());
        // A zlib stream: CMF 0x78, and the check bits of the header.
        assert_eq!(packed[0], 0x78);
        assert_eq!(u16::from_be_bytes([packed[0], packed[1]]) % 31, 0);
    }

    #[test]
    fn channels_are_sorted_by_name_with_their_sources() {
        let list = channels(&["phong".into(), "lambert".into()]);
        let names: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "lambert.A",
                "lambert.B",
                "lambert.G",
                "lambert.R",
                "phong.A",
                "phong.B",
                "phong.G",
                "phong.R"
            ]
        );
        assert_eq!(list[0].1, Source::Alpha);
        assert_eq!(
            list[3].1,
            Source::Color {
                model: 1,
                component: 0
            }
        );
    }
}
