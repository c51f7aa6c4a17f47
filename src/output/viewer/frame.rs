//! One frame of one part as the viewer page reads it: a script beside the
//! page that hands the frame's linear values to it.
//!
//! A page opened from `file://` may load scripts beside it but may neither
//! `fetch()` files nor read back the pixels of images it loads (Chromium
//! treats every local file as another origin), so the values travel as
//! text in a script: `hilight.frame({...header...}, "BASE64")`.
//!
//! The payload is the EXR's own samples, bit for bit (the same conversion,
//! `crate::output::exr::append_samples`), so that the page's readout is
//! the EXR's value: planes of 16-bit words (a half, or a float's low then
//! high word), the coverage first, then each model's R, G and B, or one
//! plane for a model whose three are equal everywhere (a grey model under
//! white light, the common case, a third of the data). The words go
//! through OpenEXR's ZIP predictor and zlib, which the page undoes with
//! the browser's own `DecompressionStream`.

use crate::film::Framebuffers;
use crate::output::exr::{append_samples, zip_predict};
use crate::scene::ExrPrecision;
use base64::Engine;
use flate2::{Compression, write::ZlibEncoder};
use serde::Serialize;
use std::io::Write;

/// zlib's level for the viewer's data, as for the EXR frames: on frame 22
/// of the default sequence zlib-rs level 2 makes 48 KB in 1.5 ms, level 6
/// 44 KB in 8.8 ms, level 1 72 KB.
const LEVEL: u32 = 2;

/// The header of a frame script.
#[derive(Serialize)]
struct Header<'a> {
    /// The part (variant) index in the page's list.
    part: usize,
    frame: u32,
    /// `half` or `float`.
    precision: &'a str,
    /// Planes per model: 1 (grey) or 3.
    channels: Vec<u8>,
}

/// The script of `frame` of part `part` from `film`.
pub fn script(film: &Framebuffers, part: usize, frame: u32, precision: ExrPrecision) -> String {
    let mut words = Vec::new();
    append_samples(&film.alpha, precision, &mut words);
    let pixels = film.alpha.len();
    let mut channels = Vec::with_capacity(film.models);
    let mut plane = vec![0.0_f32; pixels];
    for model in 0..film.models {
        let mut planes: [Vec<u16>; 3] = Default::default();
        for (component, out) in planes.iter_mut().enumerate() {
            let values = film
                .color
                .chunks_exact(film.models)
                .map(|p| p[model][component]);
            for (v, value) in plane.iter_mut().zip(values) {
                *v = value;
            }
            append_samples(&plane, precision, out);
        }
        let grey = planes[0] == planes[1] && planes[0] == planes[2];
        channels.push(if grey { 1 } else { 3 });
        let kept = if grey { &planes[..1] } else { &planes[..] };
        kept.iter().for_each(|p| words.extend_from_slice(p));
    }
    let header = Header {
        part,
        frame,
        precision: precision.name(),
        channels,
    };
    let mut predicted = Vec::new();
    zip_predict(&words, &mut predicted);
    let mut zlib = ZlibEncoder::new(Vec::new(), Compression::new(LEVEL));
    // Writing into a Vec cannot fail.
    let compressed = zlib
        .write_all(&predicted)
        .and_then(|()| zlib.finish())
        .unwrap_or_default();
    let data = base64::engine::general_purpose::STANDARD.encode(compressed);
    let header = serde_json::to_string(&header).unwrap_or_default();
    format!("hilight.frame({header},\"{data}\");\n")
}

/// The frame number of a complete frame script, None if `text` is not one
/// (say, truncated by a full disk).
pub fn frame_number(text: &str) -> Option<u32> {
    let (header, rest) = text.strip_prefix("hilight.frame(")?.split_once("},\"")?;
    let header = format!("{header}}}");
    let data = rest.strip_suffix("\");\n")?;
    let valid = data
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b"+/=".contains(&b));
    let header: serde_json::Value = serde_json::from_str(&header).ok()?;
    let frame = header["frame"]
        .as_u64()
        .and_then(|f| u32::try_from(f).ok())?;
    valid.then_some(frame)
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::read::ZlibDecoder;
    use glam::Vec3;
    use std::io::Read;

    /// The words of a script's payload, undoing what the page undoes.
    fn words_of(script: &str) -> (serde_json::Value, Vec<u16>) {
        let (header, rest) = script
            .strip_prefix("hilight.frame(")
            .and_then(|s| s.split_once("},\""))
            .unwrap();
        let header = format!("{header}}}");
        let data = rest.strip_suffix("\");\n").unwrap();
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap();
        let mut predicted = Vec::new();
        ZlibDecoder::new(&bytes[..])
            .read_to_end(&mut predicted)
            .unwrap();
        let n = predicted.len() / 2;
        let mut raw = predicted.clone();
        for i in 1..raw.len() {
            raw[i] = raw[i - 1].wrapping_add(predicted[i] ^ 0x80);
        }
        let words = (0..n)
            .map(|i| u16::from_le_bytes([raw[i], raw[n + i]]))
            .collect();
        (serde_json::from_str(&header).unwrap(), words)
    }

    #[test]
    fn the_payload_is_the_exr_samples_with_grey_models_in_one_plane() {
        let mut film = Framebuffers::new(3, 2, 2);
        for (i, pixel) in film.color.chunks_exact_mut(2).enumerate() {
            let v = i as f32 * 0.37 + 0.001;
            pixel[0] = Vec3::splat(v);
            pixel[1] = Vec3::new(v, 2.0 * v, 70000.0);
        }
        film.alpha
            .iter_mut()
            .enumerate()
            .for_each(|(i, a)| *a = i as f32 / 5.0);
        let (header, words) = words_of(&script(&film, 1, 7, ExrPrecision::Half));
        assert_eq!(header["channels"], serde_json::json!([1, 3]));
        assert_eq!(
            (header["part"].as_u64(), header["frame"].as_u64()),
            (Some(1), Some(7))
        );
        assert_eq!(words.len(), 6 * (1 + 1 + 3));
        let half = |v: f32| half::f16::from_f32(v).to_bits();
        assert_eq!(words[5], half(1.0));
        assert_eq!(words[6 + 4], half(4.0 * 0.37 + 0.001));
        // Red of model 1 at pixel 2, and its blue clamped to the half maximum as in the EXR.
        assert_eq!(words[12 + 2], half(2.0 * 0.37 + 0.001));
        assert_eq!(words[24 + 5], half::f16::MAX.to_bits());
    }

    #[test]
    fn a_truncated_script_has_no_frame_number() {
        let text = script(&Framebuffers::new(2, 2, 1), 0, 12, ExrPrecision::Half);
        assert_eq!(frame_number(&text), Some(12));
        assert_eq!(frame_number(&text[..text.len() - 4]), None);
        assert_eq!(frame_number(&text.replace("hilight.frame", "x")), None);
    }

    #[test]
    fn float_frames_keep_every_bit() {
        let mut film = Framebuffers::new(1, 1, 1);
        film.color[0] = Vec3::new(0.1, 1e-30, 3.0e38);
        film.alpha[0] = 1.0;
        let (header, words) = words_of(&script(&film, 0, 1, ExrPrecision::Float));
        assert_eq!(header["precision"], "float");
        let float =
            |i: usize| f32::from_bits(u32::from(words[i]) | (u32::from(words[i + 1]) << 16));
        assert_eq!(
            [float(0), float(2), float(4), float(6)],
            [1.0, 0.1, 1e-30, 3.0e38]
        );
    }
}
