//! Reading a frame's EXR back with the exr crate, independently of the
//! renderer's own code.

use std::collections::BTreeMap;
use std::path::Path;

/// Every channel of the EXR at `path` by name (`MODEL.R`, ...), and its size.
pub fn channels(path: &Path) -> (BTreeMap<String, Vec<f32>>, (usize, usize)) {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("EXR reads back");
    let layer = &image.layer_data[0];
    let channels = (layer.channel_data.list.iter())
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect();
    (channels, (layer.size.0, layer.size.1))
}

/// The text of the string attribute `name` of the EXR at `path`'s header.
pub fn header_attribute(path: &Path, name: &str) -> String {
    let meta = exr::meta::MetaData::read_from_file(path, false).expect("EXR header reads back");
    let attribute = meta.headers[0]
        .own_attributes
        .other
        .iter()
        .find(|(key, _)| key.as_slice() == name.as_bytes());
    match attribute {
        Some((_, exr::meta::attribute::AttributeValue::Text(text))) => text.to_string(),
        other => panic!("{name} is not a text attribute: {other:?}"),
    }
}
