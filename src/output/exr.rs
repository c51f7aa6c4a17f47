//! Multi-layer EXR frames: one layer per model, channels `MODEL.R`,
//! `MODEL.G`, `MODEL.B`, `MODEL.A`, linear values exactly as shaded, and the
//! render's parameters as header attributes.
//!
//! Frames are written through the `exr` crate's block API rather than its
//! image API: each block of scan lines is gathered straight from the
//! pixel-major framebuffer into the file's byte layout, converted and
//! compressed by one rayon task, so a frame costs one pass over its pixels
//! and the compression, which runs on the render's own thread pool (the
//! image API builds a new pool for every file).

mod blocks;

pub(crate) use blocks::append_samples;
pub use blocks::{HALF_MAX, Scratch, ZIP_LEVEL, zip_predict};

use crate::film::{Framebuffers, Rows};
use crate::scene::ExrPrecision;
use blocks::Source;
use exr::block::BlockIndex;
use exr::block::chunk::Chunk;
use exr::block::writer::ChunksWriter;
use exr::meta::header::{Header, LayerAttributes};
use exr::meta::{BlockDescription, Headers};
use exr::prelude::*;
use rayon::prelude::*;
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::Path;

/// The compression of hilight's EXR frames: ZIP in blocks of 16 lines,
/// deflated at [`ZIP_LEVEL`] (docs/speed.md compares the choices).
pub const DEFAULT_COMPRESSION: Compression = Compression::ZIP16;

/// What writing a frame found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExrReport {
    /// Samples above [`HALF_MAX`], clamped to it in a half-float file.
    pub saturated: usize,
}

/// A header attribute as UTF-8 text (OpenEXR stores attribute text as bytes).
fn text(value: &str) -> Text {
    Text::from_bytes_unchecked(value.as_bytes().into())
}

/// The one header of a `width`×`height` frame's file: no layer name, scan
/// lines top down.
fn header(
    (width, height): (usize, usize),
    channels: &[(String, Source)],
    precision: ExrPrecision,
    compression: Compression,
    attributes: &[(String, String)],
) -> Header {
    let sample_type = match precision {
        ExrPrecision::Half => SampleType::F16,
        ExrPrecision::Float => SampleType::F32,
    };
    let descriptions = (channels.iter())
        .map(|(name, _)| ChannelDescription::named(text(name), sample_type))
        .collect();
    let mut header = Header::new(Text::default(), (width, height), descriptions)
        .with_encoding(
            compression,
            BlockDescription::ScanLines,
            LineOrder::Increasing,
        )
        .with_attributes(LayerAttributes::default());
    for (name, value) in attributes {
        let value = AttributeValue::Text(text(value));
        header.shared_attributes.other.insert(text(name), value);
    }
    header
}

/// The blocks of `lines` scan lines that cover `rows`, top down (the last
/// block of a frame may have fewer lines). `rows` must start at a block.
fn block_indices(rows: Rows, lines: usize) -> impl Iterator<Item = BlockIndex> {
    let (first, end, width) = (rows.first, rows.first + rows.count(), rows.width);
    (first..end).step_by(lines).map(move |y| BlockIndex {
        layer: 0,
        pixel_position: Vec2(0, y),
        pixel_size: Vec2(width, lines.min(end - y)),
        level: Vec2(0, 0),
    })
}

/// One compressed block of a frame's file and the samples clamped in it.
pub type Block = (Chunk, usize);

/// What every block of one frame's file shares: its header, its channels
/// and where their samples come from. A frame is encoded a block at a time
/// ([`FrameEncoder::encode`], in any order and on any thread: each block's
/// bytes depend on its pixels alone), then written whole
/// ([`FrameEncoder::finish`]).
pub struct FrameEncoder {
    channels: Vec<(String, Source)>,
    headers: Headers,
    precision: ExrPrecision,
    lines: usize,
}

impl FrameEncoder {
    /// The file of a `film`-sized frame with one layer per entry of
    /// `labels`, with `attributes` (name, value) in the header, its blocks
    /// compressed with `compression` ([`DEFAULT_COMPRESSION`] unless there
    /// is a reason).
    pub fn new(
        film: &Framebuffers,
        labels: &[String],
        precision: ExrPrecision,
        compression: Compression,
        attributes: &[(String, String)],
    ) -> FrameEncoder {
        let channels = blocks::channels(labels);
        let size = (film.width as usize, film.height as usize);
        let header = header(size, &channels, precision, compression, attributes);
        FrameEncoder {
            channels,
            headers: SmallVec::from_vec(vec![header]),
            precision,
            lines: compression.scan_lines_per_block(),
        }
    }

    /// The scan lines of a block: `rows` given to [`FrameEncoder::encode`]
    /// start at a multiple of it.
    pub fn lines(&self) -> usize {
        self.lines
    }

    /// The blocks that cover `rows`, compressed, top down, with `scratch`'s
    /// buffers.
    pub fn encode(&self, rows: Rows, scratch: &mut Scratch) -> exr::error::Result<Vec<Block>> {
        debug_assert_eq!(rows.first % self.lines, 0, "rows start at a block");
        (block_indices(rows, self.lines))
            .map(|index| {
                let (channels, headers) = (&self.channels, &self.headers);
                blocks::compress(rows, channels, headers, index, self.precision, scratch)
            })
            .collect()
    }

    /// The file of every block of the frame, top down, written to `path`.
    pub fn finish(self, blocks: Vec<Block>, path: &Path) -> exr::error::Result<ExrReport> {
        let saturated = blocks.iter().map(|(_, s)| s).sum();
        let file = BufWriter::new(File::create(path)?);
        exr::block::write(file, self.headers, true, |_, writer| {
            for (index, (chunk, _)) in blocks.into_iter().enumerate() {
                writer.write_chunk(index, chunk)?;
            }
            Ok(())
        })?;
        Ok(ExrReport { saturated })
    }
}

/// Write `film` to `path`, one layer per entry of `labels`, with `attributes`
/// (name, value) in the header, its blocks gathered and compressed with
/// `compression` ([`DEFAULT_COMPRESSION`] unless there is a reason) as
/// rayon tasks: on the render's own pool, where they fill the cores a
/// frame's tracing leaves idle. The file is deterministic: each block's
/// bytes depend on its pixels alone. A render writes its frames a block of
/// rows at a time instead, together with their other files
/// ([`super::frame`]), to the same bytes.
pub fn write(
    path: &Path,
    film: &Framebuffers,
    labels: &[String],
    precision: ExrPrecision,
    compression: Compression,
    attributes: &[(String, String)],
) -> exr::error::Result<ExrReport> {
    let encoder = FrameEncoder::new(film, labels, precision, compression, attributes);
    let rows = film.rows();
    let indices: Vec<BlockIndex> = block_indices(rows, encoder.lines).collect();
    let blocks: Vec<Block> = indices
        .into_par_iter()
        .map_init(Scratch::default, |scratch, index| {
            let (channels, headers) = (&encoder.channels, &encoder.headers);
            blocks::compress(rows, channels, headers, index, precision, scratch)
        })
        .collect::<exr::error::Result<_>>()?;
    encoder.finish(blocks, path)
}

/// The predicted bytes ([`zip_predict`]) of every 16-line ZIP block of
/// `film`, what the deflater compresses: for benches that compare
/// deflaters on a real frame.
pub fn zip_inputs(film: &Framebuffers, labels: &[String], precision: ExrPrecision) -> Vec<Vec<u8>> {
    let channels = blocks::channels(labels);
    let mut scratch = Scratch::default();
    let lines = Compression::ZIP16.scan_lines_per_block();
    (block_indices(film.rows(), lines))
        .map(|index| {
            let (words, _) = blocks::gather(film.rows(), &channels, index, precision, &mut scratch);
            let mut predicted = Vec::new();
            zip_predict(&words, &mut predicted);
            predicted
        })
        .collect()
}

/// The text attribute `name` among `attributes`.
fn find_text<'a>(
    mut attributes: impl Iterator<Item = (&'a Text, &'a AttributeValue)>,
    name: &str,
) -> Option<String> {
    attributes.find_map(|(key, value)| match value {
        AttributeValue::Text(text) if key == name => Some(text.to_string()),
        _ => None,
    })
}

/// The text attribute `name` of the EXR at `path`, from its header alone
/// (cheap: no pixel is decoded).
pub fn read_text_attribute(path: &Path, name: &str) -> exr::error::Result<Option<String>> {
    let meta = exr::meta::MetaData::read_from_file(path, false)?;
    let attributes = (meta.headers.iter()).flat_map(|h| {
        h.own_attributes
            .other
            .iter()
            .chain(&h.shared_attributes.other)
    });
    Ok(find_text(attributes, name))
}

/// The channel names [`write()`] gives a frame of `labels`, sorted.
pub fn channel_names(labels: &[String]) -> Vec<String> {
    (blocks::channels(labels).into_iter())
        .map(|(name, _)| name)
        .collect()
}

/// What a frame's header says, and how its bytes end, read without
/// decoding a pixel (cheap enough for `--resume` to check every frame).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameHeader {
    /// Width and height in pixels.
    pub size: (usize, usize),
    /// The channel names.
    pub channels: Vec<String>,
    /// The requested text attribute.
    pub attribute: Option<String>,
    /// Bytes after the end of the last block: 0 in a file as written.
    pub trailing: u64,
}

/// The header of the single-part scan-line EXR at `path` (as [`write()`]
/// makes them) with its text attribute `name`, and where its last block
/// ends: a file cut short is an error.
pub fn read_header(path: &Path, name: &str) -> exr::error::Result<FrameHeader> {
    use exr::io::PeekRead;
    use std::io::{Read, Seek, SeekFrom};
    let mut file = BufReader::new(File::open(path)?);
    let length = file.get_ref().metadata()?.len();
    let mut read = PeekRead::new(&mut file);
    exr::meta::magic_number::validate_exr(&mut read)?;
    let requirements = exr::meta::Requirements::read(&mut read)?;
    let headers = Header::read_all(&mut read, &requirements, false)?;
    let tables = exr::meta::MetaData::read_offset_tables(&mut read, &headers)?;
    let (Some(header), 1) = (headers.first(), headers.len()) else {
        return Err(Error::Invalid("not a single-part file".into()));
    };
    // A block is its first line (i32), its byte count (u32) and its bytes;
    // the block at the largest offset ends the file.
    let last =
        (tables.iter().flatten().copied().max()).ok_or(Error::Invalid("no blocks".into()))?;
    file.seek(SeekFrom::Start(last.saturating_add(4)))?;
    let mut count = [0; 4];
    file.read_exact(&mut count)?;
    let end = last + 8 + u64::from(u32::from_le_bytes(count));
    if end > length {
        return Err(Error::Invalid(
            "cut short: its last block ends past the file's end".into(),
        ));
    }
    let attributes = (header.own_attributes.other.iter()).chain(&header.shared_attributes.other);
    Ok(FrameHeader {
        size: (header.layer_size.0, header.layer_size.1),
        channels: (header.channels.list.iter())
            .map(|c| c.name.to_string())
            .collect(),
        attribute: find_text(attributes, name),
        trailing: length - end,
    })
}

/// What [`read_whole`] found in a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExrContents {
    /// Width and height in pixels.
    pub size: (usize, usize),
    /// The channel names.
    pub channels: Vec<String>,
    /// The requested text attribute.
    pub attribute: Option<String>,
}

/// Decode every pixel of the EXR at `path` (so that a damaged file is an
/// error), and return its size, channels and text attribute `name`.
pub fn read_whole(path: &Path, name: &str) -> exr::error::Result<ExrContents> {
    let image = read_all_flat_layers_from_file(path)?;
    let layer = image.layer_data.first();
    let attributes =
        (image.attributes.other.iter()).chain(layer.into_iter().flat_map(|l| &l.attributes.other));
    let attribute = find_text(attributes, name);
    Ok(ExrContents {
        size: layer.map_or((0, 0), |l| (l.size.0, l.size.1)),
        channels: layer
            .map(|l| {
                l.channel_data
                    .list
                    .iter()
                    .map(|c| c.name.to_string())
                    .collect()
            })
            .unwrap_or_default(),
        attribute,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::mix;
    use glam::Vec3;

    /// 37×21 (a last block of 5 lines under ZIP's 16) with smooth values,
    /// noise (which ZIP cannot shrink: such blocks are stored raw), values
    /// above HALF_MAX and an infinity; two models.
    fn film(noise: bool) -> Framebuffers {
        let mut film = Framebuffers::new(37, 21, 2);
        for (i, c) in film.color.iter_mut().enumerate() {
            let smooth = i as f32 * 0.01;
            let random = (mix(i as u64) >> 40) as f32 / (1u64 << 24) as f32 * 4.0;
            *c = Vec3::new(if noise { random } else { smooth }, 0.5, smooth * 0.25);
        }
        film.color[5] = Vec3::new(70000.0, f32::INFINITY, HALF_MAX);
        for (i, a) in film.alpha.iter_mut().enumerate() {
            *a = (i % 3) as f32 / 2.0;
        }
        film
    }

    /// Each channel of the file at `path` by name.
    fn read(path: &Path) -> std::collections::HashMap<String, Vec<f32>> {
        let image = read_all_flat_layers_from_file(path).unwrap();
        let layer = &image.layer_data[0];
        let channels = layer.channel_data.list.iter();
        channels
            .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
            .collect()
    }

    #[test]
    fn every_lossless_compression_reads_back_the_values_written() {
        let dir = tempfile::tempdir().unwrap();
        let labels = ["lambert".to_string(), "phong".to_string()];
        let compressions = [
            Compression::ZIP16,
            Compression::ZIP1,
            Compression::Uncompressed,
            Compression::RLE,
            Compression::PIZ,
        ];
        for noise in [false, true] {
            let film = film(noise);
            for compression in compressions {
                for precision in [ExrPrecision::Half, ExrPrecision::Float] {
                    let path = dir.path().join("frame.exr");
                    let report = write(&path, &film, &labels, precision, compression, &[]).unwrap();
                    let channels = read(&path);
                    assert_eq!(channels.len(), 8);
                    // 70000 and ∞ are clamped in half; HALF_MAX itself is not.
                    let clamped = usize::from(precision == ExrPrecision::Half) * 2;
                    assert_eq!(report.saturated, clamped, "{compression:?} {precision:?}");
                    let kept = |v: f32| match precision {
                        ExrPrecision::Half => f16::from_f32(v.min(HALF_MAX)).to_f32(),
                        ExrPrecision::Float => v,
                    };
                    for (model, label) in labels.iter().enumerate() {
                        for (component, suffix) in ["R", "G", "B"].into_iter().enumerate() {
                            let got = &channels[&format!("{label}.{suffix}")];
                            let want = (film.color.iter().skip(model).step_by(2))
                                .map(|c| kept(c[component]));
                            assert!(
                                got.iter().copied().eq(want),
                                "{compression:?} {label}.{suffix}"
                            );
                        }
                        let alpha = film.alpha.iter().map(|&a| kept(a));
                        assert!(channels[&format!("{label}.A")].iter().copied().eq(alpha));
                    }
                }
            }
        }
    }

    #[test]
    fn the_header_carries_the_attributes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame.exr");
        let attributes = [("hilight".to_string(), r#"{"frame": 3}"#.to_string())];
        let labels = ["lambert".to_string(), "phong".to_string()];
        write(
            &path,
            &film(false),
            &labels,
            ExrPrecision::Half,
            DEFAULT_COMPRESSION,
            &attributes,
        )
        .unwrap();
        let text = read_text_attribute(&path, "hilight").unwrap();
        assert_eq!(text.as_deref(), Some(r#"{"frame": 3}"#));
        let contents = read_whole(&path, "hilight").unwrap();
        assert_eq!(contents.size, (37, 21));
        assert_eq!(contents.channels[0], "lambert.A");
    }
}
