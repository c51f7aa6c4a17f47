//! The GNU parallel recipe of docs/farm.md, run as it stands: four shards
//! as separate processes, then merge and verify, give the bytes of one
//! single-process render.

mod common;

use common::farm::*;
use common::*;
use std::process::Command;

/// Whether GNU parallel is on the PATH (moreutils has another `parallel`).
fn gnu_parallel_missing() -> Option<String> {
    match Command::new("parallel").arg("--version").output() {
        Ok(output) if String::from_utf8_lossy(&output.stdout).starts_with("GNU parallel") => None,
        Ok(_) => Some("`parallel` is not GNU parallel (apt-get install parallel)".into()),
        Err(error) => Some(format!(
            "GNU parallel is not installed (apt-get install parallel): {error}"
        )),
    }
}

#[test]
fn the_gnu_parallel_recipe_gives_one_run_s_bytes() {
    if let Some(why) = gnu_parallel_missing() {
        return unavailable(&why);
    }
    let work = tempfile::tempdir().unwrap();
    // The recipe renders sequences/default.json into out/default: here a
    // small timeline under that name.
    let timeline = farm_timeline(&work.path().join("sequences/default.json"), 16);
    let reference = work.path().join("reference");
    let single = render(&timeline, &reference, &[]);
    assert!(single.status.success(), "{}", stderr(&single));

    let recipe = recipe("parallel");
    let run = Command::new("bash")
        .args(["-euo", "pipefail", "-c", &recipe])
        .current_dir(work.path())
        .env("PATH", path_with_hilight())
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{recipe}\n{}{}",
        String::from_utf8_lossy(&run.stdout),
        stderr(&run)
    );
    let out = work.path().join("out/default");
    for k in 1..=4 {
        let shard = out.join(format!("manifest.shard-{k}-of-4.json"));
        assert!(shard.is_file(), "{} is missing", shard.display());
    }
    assert_same_files(&output_files(&out), &output_files(&reference));
    assert_eq!(
        normalized_manifest(&out.join("manifest.json")),
        normalized_manifest(&reference.join("manifest.json"))
    );
}
