//! What a render claims of its output directory before it writes: an
//! advisory lock, so that two renders into one directory at once cannot
//! lose each other's manifest entries, and the folders it writes into,
//! which must be real folders inside the directory (a symbolic link in
//! their place would put the frames elsewhere).

use crate::error::{Error, Result};
use std::collections::BTreeSet;
use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

/// The lock on one manifest of an output directory, held while it lives
/// (the system releases it when the process ends, however it ends).
#[derive(Debug)]
pub struct Claim {
    _lock: File,
}

/// Lock `manifest` (`manifest.json`, or a shard's own) through the hidden
/// file `.MANIFEST.lock` beside it, without waiting: shards, each with its
/// own manifest, render into one directory at once, but two renders of the
/// same manifest cannot. A render that finds it locked stops with
/// [`Error::Busy`] (exit 1: retry once the other render is done).
pub fn lock(manifest: &Path) -> Result<Claim> {
    let name = manifest.file_name().map(|n| n.to_string_lossy());
    let path = manifest.with_file_name(format!(".{}.lock", name.unwrap_or_default()));
    let io = |source| Error::Io {
        path: path.clone(),
        source,
    };
    let file = (OpenOptions::new().create(true).truncate(false).write(true))
        .open(&path)
        .map_err(io)?;
    match file.try_lock() {
        Ok(()) => Ok(Claim { _lock: file }),
        Err(TryLockError::WouldBlock) => Err(Error::Busy(format!(
            "another hilight process is rendering {} into {} (it holds {}): wait for it to \
             finish, or render into another directory with --out DIR",
            manifest
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into()),
            manifest.parent().unwrap_or(Path::new(".")).display(),
            path.display()
        ))),
        Err(TryLockError::Error(source)) => Err(io(source)),
    }
}

/// Lock every manifest of `dir`, without waiting: `manifest.json`, and each
/// shard's that a shard ever locked there (its lock file is there), for
/// `hilight movie DIR`, which reads every frame and writes the whole
/// sequence's movies: no render of any part of `dir` may run meanwhile.
pub fn lock_all(dir: &Path) -> Result<Vec<Claim>> {
    let mut manifests = vec![dir.join("manifest.json")];
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut shards: Vec<PathBuf> = (entries.filter_map(std::result::Result::ok))
        .filter_map(|entry| {
            let name = entry.file_name().into_string().ok()?;
            let manifest = name.strip_prefix('.')?.strip_suffix(".lock")?;
            super::shard::is_shard_manifest(manifest).then(|| dir.join(manifest))
        })
        .collect();
    shards.sort();
    manifests.extend(shards);
    manifests.iter().map(|manifest| lock(manifest)).collect()
}

/// Refuse to write through a symbolic link: every folder between `dir` and
/// each of `files` must be a real directory, or not there yet (bad input,
/// naming the link, otherwise).
pub fn check_folders(dir: &Path, files: &[PathBuf]) -> Result<()> {
    let folders: BTreeSet<&Path> = files.iter().filter_map(|f| f.parent()).collect();
    let mut checked = BTreeSet::new();
    for folder in folders {
        let Ok(inside) = folder.strip_prefix(dir) else {
            continue;
        };
        let mut path = dir.to_path_buf();
        for part in inside.components() {
            path.push(part);
            if !checked.insert(path.clone()) {
                continue;
            }
            if path.symlink_metadata().is_ok_and(|m| m.is_symlink()) {
                return Err(Error::Input(format!(
                    "{} is a symbolic link: hilight writes only inside {}, so it does not \
                     follow links there; remove the link",
                    path.display(),
                    dir.display()
                )));
            }
        }
    }
    Ok(())
}
