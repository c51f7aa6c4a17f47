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
