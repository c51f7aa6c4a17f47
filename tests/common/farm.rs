//! The farm recipes of docs/farm.md, taken from the page itself so that the
//! tests run what the page says, and what makes their output comparable
//! with a single-process render.

use std::path::{Path, PathBuf};

/// The fenced block after `<!-- recipe:NAME -->` in docs/farm.md.
pub fn recipe(name: &str) -> String {
    let page = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/farm.md");
    let text = std::fs::read_to_string(&page).unwrap();
    let marker = format!("<!-- recipe:{name} -->\n");
    let after = text
        .split_once(&marker)
        .unwrap_or_else(|| panic!("docs/farm.md has no `{}`", marker.trim()))
        .1;
    let fence = after.strip_prefix("```sh\n").unwrap_or_else(|| {
        panic!(
            "docs/farm.md: a ```sh block must follow `{}`",
            marker.trim()
        )
    });
    let (block, _) = fence.split_once("\n```\n").unwrap();
    format!("{block}\n")
}

/// PATH with the directory of the `hilight` under test first, as a farm
/// node finds `hilight` on its PATH.
pub fn path_with_hilight() -> std::ffi::OsString {
    let binary = Path::new(env!("CARGO_BIN_EXE_hilight"));
    let mut dirs = vec![binary.parent().unwrap().to_path_buf()];
    dirs.extend(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    ));
    std::env::join_paths(dirs).unwrap()
}

/// A 24-frame, 64×64 orbit of a sphere over a plane (shadows), named
/// `farm`, at `samples` a pixel, written to `path`.
pub fn farm_timeline(path: &Path, samples: u32) -> PathBuf {
    let json = format!(
        r#"{{"name": "farm", "frames": 24, "resolution": [64, 64], "samples": {samples},
 "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}},
             {{"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "mgo"}}],
 "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}, {{"frame": 24, "azimuth": 300}}]}}]}}"#
    );
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, json).unwrap();
    path.to_path_buf()
}

/// A manifest without what differs from one run to the next: the timings,
/// each frame's render and write times, and whether a frame was resumed.
pub fn normalized_manifest(path: &Path) -> serde_json::Value {
    let text = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut manifest: serde_json::Value = serde_json::from_slice(&text).unwrap();
    manifest.as_object_mut().unwrap().remove("timings");
    for frame in manifest["frames"].as_array_mut().unwrap() {
        let frame = frame.as_object_mut().unwrap();
        for run_specific in ["render_ms", "write_ms", "resumed"] {
            frame.remove(run_specific);
        }
    }
    manifest
}
