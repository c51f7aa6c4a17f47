//! Writing frames: multi-layer EXR, PNG per model, the manifest; file names.
//!
//! Every file is written under a temporary name in its own directory and
//! renamed into place when complete, so an interrupted render never leaves a
//! truncated file under a final name.

pub(crate) mod chart;
pub(crate) mod differences_plot;
pub mod exr;
pub mod frame;
pub(crate) mod layout;
pub(crate) mod lobe_plot;
pub(crate) mod metrics;
pub mod movie;
pub mod png;
pub(crate) mod text;
pub(crate) mod viewer;

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// Write a file through `write` at a temporary name beside `path`, then
/// rename it into place (atomic on one file system).
pub fn write_atomically<E: From<io::Error>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent)?;
    }
    let temporary = temporary_name(path);
    match write(&temporary) {
        Ok(()) => Ok(fs::rename(&temporary, path)?),
        Err(error) => {
            // The partial file is useless; its removal failing changes nothing.
            let _ = fs::remove_file(&temporary);
            Err(error)
        }
    }
}

/// The final file name a temporary name made by [`write_atomically`]
/// (`.NAME.PID.tmp`) stands for, or None if `name` is not one.
pub fn temporary_target(name: &str) -> Option<&str> {
    let (target, pid) = name
        .strip_prefix('.')?
        .strip_suffix(".tmp")?
        .rsplit_once('.')?;
    (!target.is_empty() && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
        .then_some(target)
}

/// `dir/.name.PID.tmp`: hidden, in the same directory so that rename is atomic,
/// and with an extension no reader of the sequence picks up.
fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_map_back_to_their_targets() {
        let path = Path::new("out/exr/orbit.0001.exr");
        let temporary = temporary_name(path);
        let name = temporary.file_name().unwrap().to_str().unwrap();
        assert_eq!(temporary_target(name), Some("orbit.0001.exr"));
        for other in [
            "orbit.0001.exr",
            ".orbit.0001.exr.tmp",
            ".x.12a.tmp",
            "..1.tmp",
        ] {
            assert_eq!(temporary_target(other), None, "{other}");
        }
    }
}
