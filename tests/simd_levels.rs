//! One binary gives the same bytes at every SIMD level (issue 13): a small
//! sequence through the packet kernel (exp, ln and atan2 in every model,
//! partial packets, several samples), rendered with each level this CPU has
//! forced by HILIGHT_SIMD, EXR and PNG compared byte for byte.

mod common;

use common::{hilight, output_files, path, stderr};
use hilight::math::simd::{ENV_VAR, Level};
use std::path::Path;

/// Packet-kernel work for every model of the paper (D1, D2 and D3, exact
/// and Schlick F), 37 pixels a row so that the last packet is partial.
const TIMELINE: &str = r#"{
  "name": "levels", "frames": 3, "resolution": [37, 21], "samples": 3,
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2.2},
  "objects": [{"type": "sphere", "center": [0.05, 0, 0], "radius": 1, "material": {"preset": "mgo", "c3": 0.05}}],
  "lights": [
    {"type": "directional", "keys": [{"frame": 1, "azimuth": 80, "elevation": 5}, {"frame": 3, "azimuth": -30, "elevation": 40}]},
    {"type": "directional", "intensity": 0.4, "keys": [{"frame": 1, "azimuth": 170, "elevation": 2}]}
  ],
  "models": ["lambert", "phong", "blinn-phong", "torrance-sparrow",
             {"model": "torrance-sparrow", "distribution": "d1", "fresnel": "schlick"},
             {"model": "torrance-sparrow", "distribution": "d2"}],
  "output": {"dir": "out/levels", "exr": "float", "png": true}
}"#;

/// At the baseline, glibc is also told to hide AVX, AVX2, FMA and AVX-512
/// (GLIBC_TUNABLES), so that its libm (`sinf` and `cosf` of the lights'
/// angles, say) takes the code it takes on a CPU without them.
fn render_at(level: Level, timeline: &Path, out: &Path) {
    let mut command = hilight(&["render", path(timeline), "--out", path(out), "--quiet"]);
    command.env(ENV_VAR, level.name());
    if level == Level::Baseline {
        command.env(
            "GLIBC_TUNABLES",
            "glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-FMA4,-AVX512F,-AVX512VL,-AVX512DQ,-AVX512BW",
        );
    }
    let output = command.output().unwrap();
    assert!(
        output.status.success(),
        "{}: {}",
        level.name(),
        stderr(&output)
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["timings"]["simd"], level.name());
    assert_eq!(manifest["hilight_version"], env!("CARGO_PKG_VERSION"));
}

#[test]
fn every_level_writes_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let timeline = dir.path().join("levels.json");
    std::fs::write(&timeline, TIMELINE).unwrap();
    let levels = Level::available();
    if levels.len() == 1 {
        println!(
            "only {} on this CPU: nothing to compare it with",
            levels[0].name()
        );
    }
    let mut reference = None;
    for &level in &levels {
        let out = dir.path().join(level.name());
        render_at(level, &timeline, &out);
        let files = output_files(&out);
        assert!(
            files
                .keys()
                .any(|f| f.extension().is_some_and(|e| e == "exr"))
        );
        assert!(
            files
                .keys()
                .any(|f| f.extension().is_some_and(|e| e == "png"))
        );
        let (first, expected) = reference.get_or_insert_with(|| (level, files.clone()));
        assert_eq!(
            files.keys().collect::<Vec<_>>(),
            expected.keys().collect::<Vec<_>>()
        );
        for (name, bytes) in expected.iter() {
            assert!(
                &files[name] == bytes,
                "{}: {} differs from {}",
                name.display(),
                level.name(),
                first.name()
            );
        }
    }
}

#[test]
fn an_unknown_or_unavailable_level_is_bad_input() {
    let output = hilight(&["render", "sequences/default.json", "--quiet"])
        .env(ENV_VAR, "mmx")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains(ENV_VAR), "{}", stderr(&output));
    if let Some(missing) = Level::ALL.iter().find(|l| !l.is_available()) {
        let output = hilight(&["render", "sequences/default.json", "--quiet"])
            .env(ENV_VAR, missing.name())
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
        assert!(stderr(&output).contains("lacks"), "{}", stderr(&output));
    }
}
