//! Multi-layer EXR frames: one layer per model, channels `MODEL.R`,
//! `MODEL.G`, `MODEL.B`, `MODEL.A`, linear values exactly as shaded, and the
//! render's parameters as header attributes.

use crate::film::Framebuffers;
use crate::scene::ExrPrecision;
use exr::prelude::*;
use half::slice::HalfFloatSliceExt;
use std::path::Path;

/// The largest finite half float.
pub const HALF_MAX: f32 = 65504.0;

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

/// One plane of samples in the file's precision. Half floats are clamped to
/// [`HALF_MAX`] (the clamped count added to `saturated`) and converted a
/// slice at a time, which uses the CPU's F16C instructions where it has them.
fn samples(mut values: Vec<f32>, precision: ExrPrecision, saturated: &mut usize) -> FlatSamples {
    match precision {
        ExrPrecision::Float => FlatSamples::F32(values),
        ExrPrecision::Half => {
            for v in values.iter_mut().filter(|v| **v > HALF_MAX) {
                *saturated += 1;
                *v = HALF_MAX;
            }
            let mut halves = vec![f16::ZERO; values.len()];
            halves.convert_from_f32_slice(&values);
            FlatSamples::F16(halves)
        }
    }
}

/// The R, G and B planes of one model, gathered in one pass over the
/// pixel-major framebuffer.
fn planes(film: &Framebuffers, model: usize) -> [Vec<f32>; 3] {
    let pixels = film.width as usize * film.height as usize;
    let mut planes = [(); 3].map(|_| Vec::with_capacity(pixels));
    for rgb in film.color.iter().skip(model).step_by(film.models) {
        for (plane, value) in planes.iter_mut().zip(rgb.to_array()) {
            plane.push(value);
        }
    }
    planes
}

/// Write `film` to `path`, one layer per entry of `labels`, with `attributes`
/// (name, value) in the header. Compression: ZIP in blocks of 16 lines.
pub fn write(
    path: &Path,
    film: &Framebuffers,
    labels: &[String],
    precision: ExrPrecision,
    attributes: &[(String, String)],
) -> exr::error::Result<ExrReport> {
    let mut saturated = 0;
    let mut channels = Vec::with_capacity(labels.len() * 4);
    // Coverage is the same for every model: convert it once, copy it per layer.
    let alpha = samples(film.alpha.clone(), precision, &mut saturated);
    for (model, label) in labels.iter().enumerate() {
        for (plane, suffix) in planes(film, model).into_iter().zip(["R", "G", "B"]) {
            let values = samples(plane, precision, &mut saturated);
            channels.push(AnyChannel::new(
                format!("{label}.{suffix}").as_str(),
                values,
            ));
        }
        channels.push(AnyChannel::new(
            format!("{label}.A").as_str(),
            alpha.clone(),
        ));
    }
    let size = (film.width as usize, film.height as usize);
    let layer = Layer::new(
        size,
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(SmallVec::from_vec(channels)),
    );
    let mut image = Image::from_layer(layer);
    for (name, value) in attributes {
        image
            .attributes
            .other
            .insert(text(name), AttributeValue::Text(text(value)));
    }
    image.write().to_file(path)?;
    Ok(ExrReport { saturated })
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
