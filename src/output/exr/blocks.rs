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
    /// One channel of one scan line in the file's sample type.
    line: Vec<u16>,
    /// The predicted bytes of a ZIP block.
    predicted: Predicted,
    /// zlib's state (its allocation is a quarter of a megabyte).
    deflate: Compress,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch {
            planes: Vec::new(),
            line: Vec::new(),
            predicted: Predicted::default(),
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

/// Each channel's samples of each scan line `index` covers, in the
/// file's order (for each line, each channel in turn), handed to `visit`;
/// each line's colour is split into `planes` once.
fn each_channel_line(
    film: &Framebuffers,
    channels: &[(String, Source)],
    index: BlockIndex,
    planes: &mut Vec<f32>,
    mut visit: impl FnMut(&[f32]),
) {
    let width = film.width as usize;
    let first = index.pixel_position.y();
    for y in first..first + index.pixel_size.height() {
        split_row(film, y, planes);
        for &(_, source) in channels {
            visit(match source {
                Source::Alpha => &film.alpha[y * width..(y + 1) * width],
                Source::Color { model, component } => {
                    let plane = (model * 3 + component) * width;
                    &planes[plane..plane + width]
                }
            });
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
    let mut words = Vec::with_capacity(words_of(channels, index, precision));
    let mut saturated = 0;
    each_channel_line(film, channels, index, &mut scratch.planes, |values| {
        saturated += append_samples(values, precision, &mut words);
    });
    (words, saturated)
}

/// The number of 16-bit words of the block `index` covers.
fn words_of(channels: &[(String, Source)], index: BlockIndex, precision: ExrPrecision) -> usize {
    let words_per_sample = match precision {
        ExrPrecision::Half => 1,
        ExrPrecision::Float => 2,
    };
    index.pixel_size.area() * channels.len() * words_per_sample
}

/// The little-endian bytes of `words`.
fn bytes(words: &[u16]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// OpenEXR's ZIP predictor, fed a run of words at a time: the bytes at
/// even offsets of the words' little-endian stream (each word's low byte),
/// then those at odd offsets (the high bytes), each stored as its
/// difference to the one before plus 128 (mod 256). The two halves are
/// kept apart while they grow, so that a block is predicted a channel's
/// line at a time, straight from the conversion, and every byte is written
/// once (no zeroed buffer, no words of the whole block).
#[derive(Default)]
struct Predicted {
    /// The low bytes' differences.
    low: Vec<u8>,
    /// The high bytes' differences; the first is against the last low byte,
    /// known only at the end ([`Predicted::finish`]).
    high: Vec<u8>,
    /// The last word pushed.
    previous: u16,
}

impl Predicted {
    /// Start a stream of `words` words.
    fn start(&mut self, words: usize) {
        self.low.clear();
        self.high.clear();
        self.low.reserve(words);
        self.high.reserve(words);
        // A low byte of 128 before the first makes its difference the byte
        // itself, as the format stores it.
        self.previous = 0x80;
    }

    /// The next `words` of the stream.
    fn push(&mut self, words: &[u16]) {
        let (Some(&first), Some(&last)) = (words.first(), words.last()) else {
            return;
        };
        let delta = |byte: u16, previous: u16| (byte as u8).wrapping_sub(previous as u8) ^ 0x80;
        self.low.push(delta(first, self.previous));
        self.high.push(delta(first >> 8, self.previous >> 8));
        // The rest as pairs of neighbours in two shifted slices, so that
        // each half's loop vectorises (a chained iterator does not).
        let pairs = || words[1..].iter().zip(words);
        (self.low).extend(pairs().map(|(&word, &previous)| delta(word, previous)));
        (self.high).extend(pairs().map(|(&word, &previous)| delta(word >> 8, previous >> 8)));
        self.previous = last;
    }

    /// The predicted stream, in its two halves.
    fn finish(&mut self) -> [&[u8]; 2] {
        // The first high byte follows the last low byte in the stream; it
        // was taken against the high byte of `start`'s 0x80, which is 0.
        if let Some(first) = self.high.first_mut() {
            let byte = *first ^ 0x80;
            *first = byte.wrapping_sub(self.previous as u8) ^ 0x80;
        }
        [&self.low, &self.high]
    }
}

/// OpenEXR's ZIP predictor over the bytes of `words`, into `out`: the
/// bytes at even offsets (each word's low byte), then those at odd offsets
/// (the high bytes), each stored as its difference to the one before plus
/// 128 (mod 256).
pub fn zip_predict(words: &[u16], out: &mut Vec<u8>) {
    let mut predicted = Predicted::default();
    predicted.start(words.len());
    predicted.push(words);
    out.clear();
    predicted
        .finish()
        .iter()
        .for_each(|half| out.extend_from_slice(half));
}

/// `halves`, a predicted stream, as a zlib stream, or None where that is
/// not shorter than the raw bytes (OpenEXR then stores the block raw).
fn deflate(halves: [&[u8]; 2], zlib: &mut Compress) -> Option<Vec<u8>> {
    let raw_length = halves[0].len() + halves[1].len();
    zlib.reset();
    let mut out = Vec::with_capacity(raw_length);
    // With `out` as long as the raw bytes, the stream either ends within it
    // or is not worth storing. The halves go in one after the other, which
    // gives the bytes of one call on the two joined.
    let ended = (zlib.compress_vec(halves[0], &mut out, FlushCompress::None))
        .and_then(|_| zlib.compress_vec(halves[1], &mut out, FlushCompress::Finish));
    match ended {
        Ok(Status::StreamEnd) if out.len() < raw_length => Some(out),
        _ => None,
    }
}

/// The scan lines `index` covers as a ZIP block's bytes: converted and
/// predicted a channel's line at a time, then deflated; the raw bytes
/// where deflating does not shrink them. And the number of samples
/// clamped.
fn zip_block(
    film: &Framebuffers,
    channels: &[(String, Source)],
    index: BlockIndex,
    precision: ExrPrecision,
    scratch: &mut Scratch,
) -> (Vec<u8>, usize) {
    let Scratch {
        planes,
        line,
        predicted,
        deflate: zlib,
    } = scratch;
    predicted.start(words_of(channels, index, precision));
    let mut saturated = 0;
    each_channel_line(film, channels, index, planes, |values| {
        line.clear();
        saturated += append_samples(values, precision, line);
        predicted.push(line);
    });
    let bytes = deflate(predicted.finish(), zlib).unwrap_or_else(|| {
        // Rare (noise): gathered again rather than kept, so that the
        // common case never holds the block's words.
        bytes(&gather(film, channels, index, precision, scratch).0)
    });
    (bytes, saturated)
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
    let (chunk, saturated) = match headers[0].compression {
        Compression::ZIP1 | Compression::ZIP16 => {
            let (bytes, saturated) = zip_block(film, channels, index, precision, scratch);
            let block = CompressedScanLineBlock {
                // Frames are at most 8192 lines high (scene::validate::MAX_SIDE).
                y_coordinate: index.pixel_position.y() as i32,
                compressed_pixels_le: bytes,
            };
            let compressed_block = CompressedBlock::ScanLine(block);
            let chunk = Chunk {
                layer_index: 0,
                compressed_block,
            };
            (chunk, saturated)
        }
        // The crate's blocks are native endian; on a big-endian machine the
        // little-endian bytes gathered here would be wrong for it.
        _ if cfg!(target_endian = "little") => {
            let (words, saturated) = gather(film, channels, index, precision, scratch);
            let data = bytes(&words);
            let chunk = UncompressedBlock { index, data }.compress_to_chunk(headers)?;
            (chunk, saturated)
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

    /// `words` predicted and deflated as a ZIP block is.
    fn zip(words: &[u16], scratch: &mut Scratch) -> Option<Vec<u8>> {
        scratch.predicted.start(words.len());
        scratch.predicted.push(words);
        deflate(scratch.predicted.finish(), &mut scratch.deflate)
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
    fn the_predictor_fed_in_pieces_is_the_predictor_of_the_whole() {
        let words: Vec<u16> = (0..1000).map(|i| crate::math::mix(i) as u16).collect();
        let mut whole = Vec::new();
        zip_predict(&words, &mut whole);
        let mut predicted = Predicted::default();
        for pieces in [vec![1000], vec![1, 999], vec![3, 0, 500, 497], vec![999, 1]] {
            predicted.start(words.len());
            let mut rest = &words[..];
            for length in pieces {
                let (piece, after) = rest.split_at(length);
                predicted.push(piece);
                rest = after;
            }
            assert_eq!(predicted.finish().concat(), whole);
        }
    }

    /// A ZIP block is what deflating the predictor's output of the
    /// block's gathered words in one call gives (the encoder before the
    /// block was predicted a line at a time), or those words raw where
    /// that is not shorter: smooth and noisy blocks, half and float, one
    /// model and two, a last block of 5 lines.
    #[test]
    fn zip_blocks_are_the_bytes_of_the_whole_block_deflated_at_once() {
        // Finite half floats of random bits (an exponent of all ones, which
        // is infinity or NaN, made 15): what deflate cannot shrink.
        let random = |i: usize| {
            let bits = crate::math::mix(i as u64) as u16;
            let bits = if bits & 0x7c00 == 0x7c00 {
                bits & !0x4000
            } else {
                bits
            };
            f16::from_bits(bits).to_f32()
        };
        let (mut scratch, mut raw) = (Scratch::default(), 0);
        for models in [1, 2] {
            let labels: Vec<String> = (0..models).map(|m| format!("model{m}")).collect();
            let channels = channels(&labels);
            let mut film = Framebuffers::new(37, 21, models);
            // Smooth values first, noise after; the last block's coverage is
            // noise too, so that with one model (the models share the
            // coverage, which two copies of would let deflate shrink) it is
            // stored raw in half floats.
            for (i, c) in film.color.iter_mut().enumerate() {
                *c = match i < 300 * models {
                    true => glam::Vec3::new(i as f32 * 0.01, 0.5, i as f32 * 0.0025),
                    false => glam::Vec3::new(random(3 * i), random(3 * i + 1), random(3 * i + 2)),
                };
            }
            film.color[5] = glam::Vec3::new(70000.0, 1e30, HALF_MAX);
            for (i, a) in film.alpha.iter_mut().enumerate() {
                *a = if i < 16 * 37 {
                    (i % 3) as f32 / 2.0
                } else {
                    random(i + 5000)
                };
            }
            for precision in [ExrPrecision::Half, ExrPrecision::Float] {
                for y in (0..21).step_by(16) {
                    let index = BlockIndex {
                        layer: 0,
                        pixel_position: exr::math::Vec2(0, y),
                        pixel_size: exr::math::Vec2(37, 16.min(21 - y)),
                        level: exr::math::Vec2(0, 0),
                    };
                    let (words, saturated) =
                        gather(&film, &channels, index, precision, &mut scratch);
                    let mut predicted = Vec::new();
                    zip_predict(&words, &mut predicted);
                    let mut once = Compress::new(flate2::Compression::new(ZIP_LEVEL), true);
                    let mut expected = Vec::with_capacity(predicted.len());
                    let status =
                        once.compress_vec(&predicted, &mut expected, FlushCompress::Finish);
                    if !matches!(status, Ok(Status::StreamEnd)) || expected.len() >= predicted.len()
                    {
                        expected = bytes(&words);
                        raw += 1;
                    }
                    let block = zip_block(&film, &channels, index, precision, &mut scratch);
                    let at = format!("{models} models, {precision:?}, line {y}");
                    assert_eq!(block, (expected, saturated), "{at}");
                }
            }
        }
        assert!(raw > 0, "a noisy block is stored raw");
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
