//! A frame's files made in one pass over its rows: each block of rows is
//! clamped to finite values, tone-mapped into the PNG images and gathered
//! and compressed into its EXR blocks by one rayon task, while the rows are
//! in cache, rather than in one pass over the whole framebuffer (13 MB at
//! 512², 4 models) for each of the three. The bytes are those of the three
//! passes one after the other, on any number of threads: each block's
//! bytes depend on its own pixels alone.

use super::exr::{Block, FrameEncoder, Scratch};
use super::png;
use crate::film::{Encoder, Framebuffers};
use rayon::prelude::*;

/// Rows a task at least: 16 rows of a 512-pixel, 4-model frame are 400 KB
/// of colour, which stay in the L2 cache from the clamp to the EXR block.
const PASS_ROWS: usize = 16;

/// What [`encode`] made of a frame.
pub struct Encoded {
    /// Colour values [`crate::film::clamp_to_finite`] would change, changed.
    pub clamped: usize,
    /// The EXR's blocks, top down, for [`FrameEncoder::finish`].
    pub exr_blocks: Vec<Block>,
    /// Each model's tone-mapped RGB8 image (none without a tone map).
    pub images: Vec<Vec<u8>>,
}

/// Clamp `film` to finite values ([`crate::film::clamp_to_finite`]) and
/// encode it in blocks of rows: the EXR's blocks with `exr`, and with
/// `tone` every model's RGB8 image, into `images` (an earlier frame's, so
/// that a frame does not allocate and zero its images: whatever they hold
/// is overwritten; empty, or fewer, are allocated).
pub fn encode(
    film: &mut Framebuffers,
    exr: Option<&FrameEncoder>,
    tone: Option<&Encoder>,
    mut images: Vec<Vec<u8>>,
) -> exr::error::Result<Encoded> {
    let (width, height) = (film.width as usize, film.height as usize);
    // Whole EXR blocks a task: a task of ZIP's 16 lines is one block,
    // of one-line blocks sixteen, of PIZ's 32 lines one.
    let exr_lines = exr.map_or(1, FrameEncoder::lines);
    let lines = exr_lines * PASS_ROWS.div_ceil(exr_lines);
    let models = if tone.is_some() { film.models } else { 0 };
    images.resize_with(models, Vec::new);
    for image in &mut images {
        image.resize(width * height * 3, 0);
    }
    // Each task's rows of every image.
    let mut parts: Vec<_> = (images.iter_mut())
        .map(|image| image.chunks_mut(lines * width * 3))
        .collect();
    let image_rows: Vec<Vec<&mut [u8]>> = (0..height.div_ceil(lines))
        .map(|_| parts.iter_mut().flat_map(Iterator::next).collect())
        .collect();
    let tasks: Vec<(usize, Vec<Block>)> = (film.row_blocks(lines))
        .zip(image_rows)
        .map_init(Scratch::default, |scratch, (mut block, mut images)| {
            let clamped = block.clamp_to_finite();
            let rows = block.rows();
            if let Some(tone) = tone {
                png::rows_rgb8(rows, tone, &mut images);
            }
            let blocks = match exr {
                Some(exr) => exr.encode(rows, scratch)?,
                None => Vec::new(),
            };
            Ok((clamped, blocks))
        })
        .collect::<exr::error::Result<_>>()?;
    let clamped = tasks.iter().map(|(clamped, _)| clamped).sum();
    let exr_blocks = tasks.into_iter().flat_map(|(_, blocks)| blocks).collect();
    Ok(Encoded {
        clamped,
        exr_blocks,
        images,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::{MAX_RADIANCE, ToneMap, clamp_to_finite};
    use crate::math::mix;
    use crate::output::exr;
    use crate::scene::ExrPrecision;
    use ::exr::prelude::Compression;
    use glam::Vec3;

    /// A 37×45 frame of 2 models (45 rows: two whole blocks of 16 and 13
    /// over, one and a part of PIZ's 32): smooth values with NaN, ±∞,
    /// values past [`MAX_RADIANCE`] and past half's range at the first and
    /// last pixels of the rows either side of every block edge and of the
    /// last row.
    fn film() -> Framebuffers {
        let (width, height, models) = (37, 45, 2);
        let mut film = Framebuffers::new(width, height, models);
        for (i, c) in film.color.iter_mut().enumerate() {
            let noise = (mix(i as u64) >> 40) as f32 / (1u64 << 24) as f32;
            *c = Vec3::new(i as f32 * 1e-4, 0.5 + noise * 0.1, 2.0 * noise);
        }
        for (i, a) in film.alpha.iter_mut().enumerate() {
            *a = (i % 5) as f32 / 4.0;
        }
        let specials = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            MAX_RADIANCE.next_up(),
            f32::MAX,
            70000.0,
            -2.0,
        ];
        let mut next = specials.iter().cycle();
        for y in [0, 15, 16, 17, 31, 32, 33, 44] {
            for x in [0, width as usize - 1] {
                for model in 0..models {
                    let pixel = (y * width as usize + x) * models + model;
                    film.color[pixel] =
                        Vec3::new(*next.next().unwrap(), 1.0, *next.next().unwrap());
                }
            }
        }
        film
    }

    fn labels() -> Vec<String> {
        vec!["lambert".to_string(), "phong".to_string()]
    }

    /// The files of `film` made by the three passes one after the other:
    /// the clamp, the EXR, each model's image; and the clamp's count.
    fn separately(
        film: &Framebuffers,
        compression: Compression,
        precision: ExrPrecision,
        tone: &ToneMap,
        path: &std::path::Path,
    ) -> (usize, Vec<u8>, Vec<Vec<u8>>) {
        let mut film = film.clone();
        let clamped = clamp_to_finite(&mut film);
        exr::write(path, &film, &labels(), precision, compression, &[]).unwrap();
        let encoder = tone.encoder();
        let images = (0..film.models).map(|m| png::model_rgb8(&film, m, &encoder));
        (clamped, std::fs::read(path).unwrap(), images.collect())
    }

    /// The same in one pass on a pool of `threads`.
    fn fused(
        film: &Framebuffers,
        compression: Compression,
        precision: ExrPrecision,
        tone: &ToneMap,
        threads: usize,
        path: &std::path::Path,
    ) -> (usize, Vec<u8>, Vec<Vec<u8>>) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut film = film.clone();
        let exr = FrameEncoder::new(&film, &labels(), precision, compression, &[]);
        let encoder = tone.encoder();
        // Images of another frame, to be overwritten.
        let images = vec![vec![9; 3 * film.color.len() / film.models]; 3];
        let encoded =
            pool.install(|| encode(&mut film, Some(&exr), Some(&encoder), images).unwrap());
        exr.finish(encoded.exr_blocks, path).unwrap();
        let bytes = std::fs::read(path).unwrap();
        (encoded.clamped, bytes, encoded.images)
    }

    #[test]
    fn one_pass_gives_the_bytes_of_the_passes_one_after_the_other() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame.exr");
        let compressions = [Compression::ZIP16, Compression::ZIP1, Compression::PIZ];
        let tones = [
            ToneMap::default(),
            ToneMap {
                exposure: 1.5,
                curve: crate::scene::Curve::Filmic,
            },
        ];
        let film = film();
        for compression in compressions {
            for precision in [ExrPrecision::Half, ExrPrecision::Float] {
                for tone in &tones {
                    let expected = separately(&film, compression, precision, tone, &path);
                    // 64 specials placed, 5 of every 7 out of range: 9·5 + 1.
                    assert_eq!(expected.0, 46, "the specials clamped");
                    for threads in [1, 2, 3] {
                        let at =
                            format!("{compression:?} {precision:?} {tone:?}, {threads} threads");
                        let got = fused(&film, compression, precision, tone, threads, &path);
                        assert_eq!(got.0, expected.0, "{at}: clamped");
                        assert!(got.1 == expected.1, "{at}: the EXR's bytes");
                        assert!(got.2 == expected.2, "{at}: the images");
                    }
                }
            }
        }
    }

    #[test]
    fn without_files_the_pass_still_clamps_the_frame() {
        let mut film = film();
        let mut expected = film.clone();
        let clamped = clamp_to_finite(&mut expected);
        let encoded = encode(&mut film, None, None, vec![vec![0; 9]]).unwrap();
        assert_eq!(encoded.clamped, clamped);
        assert!(encoded.exr_blocks.is_empty() && encoded.images.is_empty());
        let bits = |f: &Framebuffers| -> Vec<u32> {
            (f.color.iter())
                .flat_map(|c| c.to_array().map(f32::to_bits))
                .collect()
        };
        assert_eq!(bits(&film), bits(&expected));
    }
}
